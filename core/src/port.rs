//! The plant side of one control tick: one trait, one implementation per coupling.
//!
//! [`crate::ClosedLoop`] observes, runs the controller and hands the torque to its
//! port; the port is whatever holds the leg. The embedded RK4 plant and a plant
//! measured from outside live here; the FMU adds a plant in another process over
//! iceoryx2, and a real-time runner adds one that keeps its own clock.

use quadleg_plant::{Plant, State, Vec3};
use serde::{Deserialize, Serialize};

use crate::Error;

/// What a port knows after it applied a torque.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Advanced {
    /// The state at the next control instant is known now: observe it.
    Measured,
    /// It arrives from outside before the next tick (the FMU's inputs).
    Awaiting,
}

/// One plant coupling.
pub trait PlantPort {
    /// The joint state at the current control instant.
    fn measure(&self) -> State;

    /// Whether [`Self::measure`] holds the state now, before any torque was applied.
    /// A port measured from outside says false until its first measurement.
    fn measured_at_start(&self) -> bool {
        true
    }

    /// Holds `tau` over one control period.
    fn advance(&mut self, tau: &Vec3, period: f64) -> Result<Advanced, Error>;
}

/// The embedded plant: RK4 inside the process.
impl PlantPort for Plant {
    #[inline]
    fn measure(&self) -> State {
        self.state
    }

    #[inline]
    fn advance(&mut self, tau: &Vec3, period: f64) -> Result<Advanced, Error> {
        Plant::advance(self, tau, period)?;
        Ok(Advanced::Measured)
    }
}

/// A plant someone else simulates or drives: the host sets each measurement
/// before the tick that uses it, and applies the torque itself.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Measured {
    pub state: State,
}

impl PlantPort for Measured {
    #[inline]
    fn measure(&self) -> State {
        self.state
    }

    fn measured_at_start(&self) -> bool {
        false
    }

    #[inline]
    fn advance(&mut self, _tau: &Vec3, _period: f64) -> Result<Advanced, Error> {
        Ok(Advanced::Awaiting)
    }
}
