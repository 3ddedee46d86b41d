//! The plant side of one control tick: one trait, one implementation per coupling.
//!
//! [`crate::ClosedLoop`] observes, runs the controller and hands the torque to its
//! port; the port is whatever holds the leg. The embedded RK4 plant and a plant
//! measured from outside live here; the FMU adds a plant in another process over
//! iceoryx2, and a real-time runner adds one that keeps its own clock.

use quadleg_fmi::Enumeration;
use quadleg_leg::{Plant, State, Vec3};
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

/// Where the leg's plant runs: the FMU's `plant` enumeration, which picks the
/// port. Hosts such as the real-time runner set it by this one definition.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum PlantMode {
    Embedded = 1,
    External = 2,
    /// In a `quadleg-plant` process (or a hardware driver), over iceoryx2.
    Shm = 3,
}

impl Enumeration for PlantMode {
    const TYPE_NAME: &'static str = "PlantMode";
    const DESCRIPTION: &'static str = "Where the leg's plant runs";
    fn all() -> &'static [Self] {
        &[Self::Embedded, Self::External, Self::Shm]
    }
    fn code(self) -> i32 {
        self as i32
    }
    fn item_name(self) -> &'static str {
        match self {
            Self::Embedded => "embedded",
            Self::External => "external",
            Self::Shm => "shm",
        }
    }
    fn item_description(self) -> &'static str {
        match self {
            Self::Embedded => "inside the FMU: the paper's closed loop, no inputs needed",
            Self::External => "outside: the FMU is a pure controller from q_meas, qd_meas to tau",
            Self::Shm => {
                "in a quadleg-plant process or a hardware driver, in lock-step over iceoryx2 shared memory"
            }
        }
    }
}
