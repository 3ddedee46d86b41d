//! The three trajectory-tracking controllers behind one interface (docs/model.md §4).
//!
//! A controller sees only what a real one would: the time and the measured joint
//! state. It owns its copy of the path and, for SMC, the nominal model.

mod atj;
pub mod reference_model;
mod smc;
mod tj;

use std::fmt;
use std::str::FromStr;

use quadleg_leg::Vec3;
use serde::{Deserialize, Serialize};

pub use atj::{AdaptiveGains, Atj};
pub use smc::Smc;
pub use tj::{Tj, transpose_jacobian_law};

use crate::Error;
use crate::config::Config;
use crate::path::Path;
use quadleg_fmi::Enumeration;

/// What a controller outputs each tick: the torque and the Cartesian gains it used.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Command {
    pub tau: Vec3,
    /// Proportional gains K_p (zero for SMC, which has none).
    pub kp: Vec3,
    /// Derivative gains K_d (zero for SMC).
    pub kd: Vec3,
}

/// One control law: measured (t, q, q̇) in, torque out.
pub trait Controller {
    /// Computes τ_k from the measurement at t_k, and advances any internal state to t_{k+1}.
    fn step(&mut self, t: f64, q: &Vec3, qd: &Vec3) -> Result<Command, Error>;
}

/// Which controller to run; the names are the paper's.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[repr(i32)]
pub enum ControllerKind {
    // The codes are the one definition of the FMU's `controller` enumeration and of
    // telemetry's `controller` field; everything else is generated from them.
    SMC = 1,
    TJ = 2,
    ATJ = 3,
}

impl ControllerKind {
    pub const ALL: [Self; 3] = [Self::SMC, Self::TJ, Self::ATJ];

    /// The number that stands for the controller in the FMU's `controller`
    /// enumeration and in telemetry: SMC = 1, TJ = 2, ATJ = 3.
    pub fn code(self) -> i32 {
        self as i32
    }

    pub fn name(self) -> &'static str {
        match self {
            Self::SMC => "SMC",
            Self::TJ => "TJ",
            Self::ATJ => "ATJ",
        }
    }
}

impl fmt::Display for ControllerKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for ControllerKind {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self, Error> {
        Self::ALL
            .into_iter()
            .find(|k| k.name().eq_ignore_ascii_case(s))
            .ok_or_else(|| {
                Error::Config(format!(
                    "unknown controller `{s}`: expected one of SMC, TJ, ATJ"
                ))
            })
    }
}

/// The FMU shows the controller as an enumeration whose items are these variants.
impl Enumeration for ControllerKind {
    const TYPE_NAME: &'static str = "Controller";
    const DESCRIPTION: &'static str = "The trajectory-tracking controller";
    fn all() -> &'static [Self] {
        &Self::ALL
    }
    fn code(self) -> i32 {
        Self::code(self)
    }
    fn item_name(self) -> &'static str {
        self.name()
    }
    fn item_description(self) -> &'static str {
        match self {
            Self::SMC => "sliding mode control in joint space (paper eqs. 3-11)",
            Self::TJ => "transpose Jacobian (paper eq. 12)",
            Self::ATJ => "adaptive transpose Jacobian (paper eqs. 16-25)",
        }
    }
}

/// Any of the three, by value: cloneable and serialisable, so a run's state can be saved.
// There is one per loop, held by value so that saving a loop's state is a plain clone.
#[allow(clippy::large_enum_variant)]
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum AnyController {
    Smc(Smc),
    Tj(Tj),
    Atj(Atj),
}

impl AnyController {
    /// A fresh controller of `kind`, configured from `config` (which must be valid).
    pub fn new(kind: ControllerKind, config: &Config) -> Self {
        let path = Path::new(&config.path);
        match kind {
            ControllerKind::SMC => Self::Smc(Smc::new(config.leg, path, config.smc)),
            ControllerKind::TJ => Self::Tj(Tj::new(config.leg, path, config.tj)),
            ControllerKind::ATJ => Self::Atj(Atj::new(
                config.leg,
                path,
                config.atj,
                config.control_period,
            )),
        }
    }

    pub fn kind(&self) -> ControllerKind {
        match self {
            Self::Smc(_) => ControllerKind::SMC,
            Self::Tj(_) => ControllerKind::TJ,
            Self::Atj(_) => ControllerKind::ATJ,
        }
    }
}

impl Controller for AnyController {
    #[inline]
    fn step(&mut self, t: f64, q: &Vec3, qd: &Vec3) -> Result<Command, Error> {
        match self {
            Self::Smc(c) => c.step(t, q, qd),
            Self::Tj(c) => c.step(t, q, qd),
            Self::Atj(c) => c.step(t, q, qd),
        }
    }
}
