//! `quadleg-run`: a real-time FMI 2.0 master. It loads a controller FMU, runs one
//! instance per leg with plant = external, and closes each loop over iceoryx2
//! against a plant that keeps its own time (`quadleg-plant --real-time`, or a
//! hardware driver speaking protocol 2 of `docs/ipc.md`). It is the hardware
//! interface, as a ros2_control controller manager is.

pub mod check;
pub mod cli;
pub mod control_loop;
pub mod error;
pub mod faults;
pub mod fmu;
pub mod leg;
pub mod locate;
pub mod runner;
pub mod start;
pub mod stats;
pub mod status;

pub use cli::{Cli, MAX_LEGS, Wake};
