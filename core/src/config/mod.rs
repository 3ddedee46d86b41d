//! Every docs/model.md parameter as one serde struct, with the model's defaults.
//!
//! A scenario file overrides any subset of these fields; unknown keys are errors,
//! and [`Config::validate`] rejects NaN, infinities and out-of-range values by name.

use quadleg_leg::{Leg, PlantConfig, Vec3};
use serde::{Deserialize, Serialize};

use crate::Error;

pub mod params;

/// One closed-loop run's parameters.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Config {
    /// Control period T in s (zero-order hold).
    pub control_period: f64,
    /// Control periods between the sample a torque is computed from and the period
    /// it is held over: 0 or 1 ([`crate::ClosedLoop`] applies it).
    ///
    /// - 0: τ_k, computed from the sample at t_k, is held over [t_k, t_{k+1}].
    /// - 1: the torque held over [t_k, t_{k+1}] is τ_{k−1}, and zero over the first
    ///   period: a robot's computation delay, or a Jacobi co-simulation master
    ///   (libcosim), which hands the plant the controller's output from the step
    ///   before (zero before its first step).
    ///
    /// A scenario's negative value is refused by its range, like any other.
    #[serde(with = "io_delay")]
    pub io_delay: u32,
    /// Initial foot deviation Δ from the path's start, in m (docs/model.md §5).
    pub initial_deviation: Vec3,
    /// The nominal leg; the controllers' model and, scaled by the uncertainty, the plant.
    pub leg: Leg,
    pub plant: PlantConfig,
    pub path: PathConfig,
    pub tj: TjConfig,
    pub atj: AtjConfig,
    pub smc: SmcConfig,
}

impl Default for Config {
    fn default() -> Self {
        Self {
            control_period: 1e-3,
            io_delay: 0,
            initial_deviation: Vec3::from(quadleg_leg::leg::NOMINAL_DEVIATION),
            leg: Leg::default(),
            plant: PlantConfig::default(),
            path: PathConfig::default(),
            tj: TjConfig::default(),
            atj: AtjConfig::default(),
            smc: SmcConfig::default(),
        }
    }
}

/// The trapezoidal time law (paper eq. 28) and the semi-ellipse (docs/model.md §3).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PathConfig {
    /// Where the foot should be at t = 0, in m.
    pub start: Vec3,
    /// Unit direction of the step's height.
    pub lift_direction: Vec3,
    /// Unit direction of the step's length.
    pub step_direction: Vec3,
    /// Step length S in m.
    pub step_length: f64,
    /// Step height H in m.
    pub step_height: f64,
    /// Acceleration time t_a in s.
    pub accel_time: f64,
    /// Acceleration a of the time law, in m/s² (of the path parameter s).
    pub acceleration: f64,
    /// Duration t_f in s; also the length of a run.
    pub duration: f64,
}

impl Default for PathConfig {
    fn default() -> Self {
        Self {
            start: Vec3::from(quadleg_leg::leg::NOMINAL_START),
            lift_direction: Vec3::x(),
            step_direction: Vec3::z(),
            step_length: 0.20,
            step_height: 0.10,
            accel_time: 0.5,
            acceleration: 0.1,
            duration: 3.0,
        }
    }
}

/// Transpose Jacobian (paper eq. 12).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct TjConfig {
    pub kp: Vec3,
    pub kd: Vec3,
}

impl Default for TjConfig {
    fn default() -> Self {
        Self {
            kp: Vec3::repeat(700.0),
            kd: Vec3::repeat(7.0),
        }
    }
}

/// Adaptive transpose Jacobian (paper eqs. 16–25, per axis).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct AtjConfig {
    pub gamma_pp: Vec3,
    pub gamma_pi: Vec3,
    pub gamma_dp: Vec3,
    pub gamma_di: Vec3,
    pub delta_p: f64,
    pub delta_d: f64,
    /// K_PI at t = 0.
    pub kp_init: Vec3,
    /// K_dI at t = 0.
    pub kd_init: Vec3,
    /// Reference model natural frequency ω_n, rad/s.
    pub omega_n: f64,
    /// Reference model damping ratio ζ.
    pub zeta: f64,
}

impl Default for AtjConfig {
    fn default() -> Self {
        let gamma_p = Vec3::new(20000.0, 20000.0, 40000.0);
        let gamma_d = Vec3::new(300.0, 3000.0, 200.0);
        Self {
            gamma_pp: gamma_p,
            gamma_pi: gamma_p,
            gamma_dp: gamma_d,
            gamma_di: gamma_d,
            delta_p: 0.04,
            delta_d: 0.04,
            kp_init: Vec3::repeat(700.0),
            kd_init: Vec3::repeat(7.0),
            omega_n: 100.0,
            zeta: 0.9,
        }
    }
}

/// Sliding mode control (paper eqs. 3–11, with eq. 8's signs made consistent).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SmcConfig {
    /// Sliding-surface slope λ (diagonal).
    pub lambda: Vec3,
    /// Reaching rate η.
    pub eta: Vec3,
    /// Uncertainty bound F_un; the switching gain is K = η + F_un.
    pub uncertainty_bound: Vec3,
    /// Boundary-layer width Φ of tanh(s/Φ).
    pub boundary_layer: f64,
}

impl Default for SmcConfig {
    fn default() -> Self {
        Self {
            lambda: Vec3::repeat(10.0),
            eta: Vec3::repeat(10.0),
            uncertainty_bound: Vec3::zeros(),
            boundary_layer: 0.05,
        }
    }
}

impl SmcConfig {
    /// The switching gain K = η + F_un (paper eq. 11 at equality).
    pub fn switching_gain(&self) -> Vec3 {
        self.eta + self.uncertainty_bound
    }
}

/// `io_delay` read as any integer, so that a negative one is refused by the
/// parameter's range, in the same words as [`Config::validate`], instead of by the
/// type ("expected u32"). Written as an i64 too, so that every format (postcard in
/// the FMU's state) reads back what it wrote.
mod io_delay {
    use serde::{Deserialize, Deserializer, Serialize, Serializer, de::Error as _};

    use super::params::Param;

    #[allow(clippy::trivially_copy_pass_by_ref)] // serde's `with` passes a reference
    pub fn serialize<S: Serializer>(value: &u32, s: S) -> Result<S::Ok, S::Error> {
        i64::from(*value).serialize(s)
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<u32, D::Error> {
        let value = i64::deserialize(d)?;
        u32::try_from(value).map_err(|_| {
            let p = Param::by_key("io_delay");
            D::Error::custom(format!(
                "invalid parameter `{}` = {value}: must lie in {}",
                p.key, p.range
            ))
        })
    }
}

impl Config {
    /// The number of control periods in one run, N = t_f / T.
    pub fn ticks(&self) -> u64 {
        (self.path.duration / self.control_period).round() as u64
    }

    /// Checks every field against its range in [`params::PARAMS`], then the rules
    /// that join fields; the error names the first bad one.
    pub fn validate(&self) -> Result<(), Error> {
        for p in params::PARAMS {
            for (name, value) in p.values(self) {
                if !value.is_finite() {
                    return Err(Error::Parameter {
                        name: name.to_string(),
                        value: value.to_string(),
                        reason: "must be a finite number".into(),
                    });
                }
                if !p.range.contains(value) {
                    return Err(Error::Parameter {
                        name: name.to_string(),
                        value: quadleg_fmi::Number(value).to_string(),
                        reason: format!("must lie in {}", p.range),
                    });
                }
            }
        }
        self.path.validate_joins()?;
        let periods = self.path.duration / self.control_period;
        if (periods - periods.round()).abs() > 1e-6 * periods.max(1.0) {
            return Err(Error::Config(format!(
                "path.duration = {} s is not a whole number of control periods of {} s",
                self.path.duration, self.control_period
            )));
        }
        if periods.round() > params::MAX_RUN_TICKS as f64 {
            return Err(Error::Config(format!(
                "path.duration / control_period = {periods} control periods; a run may have at most {}",
                params::MAX_RUN_TICKS
            )));
        }
        Ok(())
    }
}

impl PathConfig {
    /// The rules that join the path's fields; each field's own range is in
    /// [`params::PARAMS`].
    fn validate_joins(&self) -> Result<(), Error> {
        for (name, v) in [
            ("path.lift_direction", self.lift_direction),
            ("path.step_direction", self.step_direction),
        ] {
            if v.norm() == 0.0 {
                return Err(Error::Config(format!("{name} must not be the zero vector")));
            }
        }
        if self.duration < 2.0 * self.accel_time {
            return Err(Error::Config(format!(
                "path.duration = {} s must be at least twice path.accel_time = {} s",
                self.duration, self.accel_time
            )));
        }
        Ok(())
    }
}
