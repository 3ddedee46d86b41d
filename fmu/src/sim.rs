//! One closed loop of controller and embedded plant, tick by tick (MODEL.md §4–5).
//!
//! The study and the FMU's embedded mode both drive this type, so their numbers agree
//! bit for bit.

use quadleg_plant::kinematics::{fk, ik};
use quadleg_plant::{Plant, Vec3};
use serde::{Deserialize, Serialize};

use crate::Error;
use crate::config::Config;
use crate::control::{AnyController, Command, Controller, ControllerKind};
use crate::metrics::Metrics;
use crate::path::Path;

/// Everything known about the loop at one control instant t_k.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Sample {
    pub k: u64,
    pub t: f64,
    pub q: Vec3,
    pub qd: Vec3,
    /// Foot position FK(q).
    pub p: Vec3,
    /// The original desired path p_d(t).
    pub p_d: Vec3,
    /// e = p_d − p.
    pub e: Vec3,
    /// The torque computed at t_k and held until t_{k+1} (zero before it is computed).
    pub tau: Vec3,
    pub kp: Vec3,
    pub kd: Vec3,
}

/// Controller, plant and metrics, stepping together on the control grid.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ClosedLoop {
    pub period: f64,
    pub path: Path,
    pub plant: Plant,
    pub controller: AnyController,
    pub metrics: Metrics,
    /// The latest sample: at t_k, before its torque is known.
    pub sample: Sample,
}

/// Checks that the leg can reach the desired path at every control instant.
///
/// SMC needs IK(p_d(t)) at each tick; for TJ and ATJ an unreachable target is a
/// broken scenario all the same. Failing here names the instant before anything runs.
pub fn check_path_reachable(config: &Config) -> Result<(), Error> {
    let path = Path::new(&config.path);
    for k in 0..=config.ticks() {
        let t = k as f64 * config.control_period;
        ik(&config.leg, &path.eval(t).p)
            .map_err(|e| Error::Config(format!("the desired path at t = {t} s: {e}")))?;
    }
    Ok(())
}

/// The initial joint state q(0) = IK(p_start + Δ) (MODEL.md §5).
pub fn initial_joints(config: &Config) -> Result<Vec3, Error> {
    let p0 = config.path.start + config.initial_deviation;
    ik(&config.leg, &p0)
        .map_err(|e| Error::Config(format!("the initial foot position p_start + Δ: {e}")))
}

impl ClosedLoop {
    /// Validates `config`, places the leg at rest at p_start + Δ and observes t_0.
    pub fn new(config: &Config, kind: ControllerKind) -> Result<Self, Error> {
        config.validate()?;
        check_path_reachable(config)?;
        let q0 = initial_joints(config)?;
        let mut this = Self {
            period: config.control_period,
            path: Path::new(&config.path),
            plant: Plant::new(&config.leg, &config.plant, q0)?,
            controller: AnyController::new(kind, config),
            metrics: Metrics::default(),
            sample: Sample::default(),
        };
        this.observe(0);
        Ok(this)
    }

    fn observe(&mut self, k: u64) {
        let t = k as f64 * self.period;
        let (q, qd) = (self.plant.state.q, self.plant.state.qd);
        let p = fk(&self.plant.leg, &q);
        let p_d = self.path.eval(t).p;
        let e = p_d - p;
        self.metrics.observe(t, &e, &q);
        self.sample = Sample {
            k,
            t,
            q,
            qd,
            p,
            p_d,
            e,
            ..Sample::default()
        };
    }

    /// One control period: τ_k from the sample at t_k, RK4 to t_{k+1}, observe t_{k+1}.
    ///
    /// Returns the completed sample at t_k, now with its torque and gains.
    #[inline]
    pub fn tick(&mut self) -> Result<Sample, Error> {
        self.tick_with(|plant, tau, period| {
            plant.advance(tau, period).map(|_| ()).map_err(Error::from)
        })
    }

    /// [`Self::tick`] with the plant advanced by `advance`, which must leave the new
    /// joint state in `plant.state`: the embedded RK4, or a plant in another process.
    #[inline]
    pub fn tick_with(
        &mut self,
        advance: impl FnOnce(&mut Plant, &Vec3, f64) -> Result<(), Error>,
    ) -> Result<Sample, Error> {
        let mut done = self.sample;
        let Command { tau, kp, kd } = self.controller.step(done.t, &done.q, &done.qd)?;
        self.metrics.apply(&tau);
        advance(&mut self.plant, &tau, self.period)?;
        (done.tau, done.kp, done.kd) = (tau, kp, kd);
        self.observe(done.k + 1);
        Ok(done)
    }

    pub fn time(&self) -> f64 {
        self.sample.t
    }
}
