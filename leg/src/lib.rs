//! The quadruped leg of Shojaei, Rahmanei & Sadati as plain data and pure functions.
//!
//! Everything here follows docs/model.md §1–2 exactly: [`leg`] holds the parameters,
//! [`kinematics`] and [`dynamics`] are pure functions of `(leg, q, q̇)`, and
//! [`integrate`] advances the leg under a held torque with classical RK4, and
//! [`math`] is every transcendental function they call, the same bits everywhere.
//! Nothing allocates on the heap per step, and nothing here does I/O or has a
//! feature: every product links the same science.

pub mod batch;
pub mod dynamics;
pub mod error;
pub mod integrate;
pub mod kinematics;
pub mod lanes;
pub mod leg;
pub mod math;
pub mod urdf;

pub use error::Error;
pub use integrate::{Plant, PlantConfig, State};
pub use leg::{Leg, Link};

/// The numeric type of every vector in the model: fixed-size, stack-allocated.
pub type Vec3 = nalgebra::Vector3<f64>;
/// The numeric type of every 3×3 matrix in the model.
pub type Mat3 = nalgebra::Matrix3<f64>;
