//! One closed loop of controller and embedded plant, tick by tick (docs/model.md §4–5).
//!
//! The study and the FMU's embedded mode both drive this type, so their numbers agree
//! bit for bit.

use std::cell::Cell;

use quadleg_leg::kinematics::{fk, ik};
use quadleg_leg::{Leg, Plant, State, Vec3};
use serde::{Deserialize, Serialize};

use crate::Error;
use crate::config::{Config, PathConfig};
use crate::control::{AnyController, Command, Controller, ControllerKind};
use crate::metrics::Metrics;
use crate::path::Path;
use crate::port::{Advanced, PlantPort};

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
    /// The torque the controller computed from this sample: its command τ_k (zero
    /// before it is computed). With `io_delay` = 0 it is held over [t_k, t_{k+1}];
    /// with `io_delay` = 1, over [t_{k+1}, t_{k+2}] (see [`ClosedLoop::applied`]).
    pub tau: Vec3,
    pub kp: Vec3,
    pub kd: Vec3,
}

/// Controller, plant port and metrics, stepping together on the control grid.
///
/// This is the one control tick: the study, and the FMU in every plant mode, go
/// through [`ClosedLoop::tick`]; only the port differs.
///
/// **I/O delay** (`Config::io_delay`). With 0, τ_k, computed from the sample at
/// t_k, is handed to the port and held over [t_k, t_{k+1}]. With 1, the port holds
/// τ_{k−1} over [t_k, t_{k+1}], and zero over the first period: a robot's
/// computation delay, or a Jacobi co-simulation master, which gives the plant the
/// controller's output from the step before. The controller still computes τ_k from
/// the sample at t_k, and [`Sample::tau`] is still τ_k, the command; the metrics
/// take the torque actually held (the energy is each period's work under it).
/// Every port gets the delay: the embedded and shm plants hold the delayed torque;
/// a port measured from outside ignores the torque, so there `io_delay` = 1 says
/// that the host applies `tau` one period late, and the energy counts it so.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ClosedLoop<P = Plant> {
    pub period: f64,
    /// The nominal leg, for the foot's kinematics.
    pub leg: Leg,
    pub path: Path,
    pub port: P,
    pub controller: AnyController,
    pub metrics: Metrics,
    /// The latest sample: at t_k, before its torque is known.
    pub sample: Sample,
    /// Whether `sample` has been observed; false while a port awaits its measurement.
    pub observed: bool,
    /// Control periods between a torque's sample and the period it is held over (0 or 1).
    pub io_delay: u32,
    /// With `io_delay` = 1, the torque computed at the last tick, to be held over
    /// the next period; zero before the first tick. Unused with `io_delay` = 0.
    pub pending: Vec3,
    /// The torque the port held over the last period (zero before the first tick).
    pub applied: Vec3,
}

/// Checks that the leg can reach the desired path at every control instant.
///
/// SMC needs IK(p_d(t)) at each tick; for TJ and ATJ an unreachable target is a
/// broken scenario all the same. Failing here names the instant before anything runs.
///
/// The answer depends on the leg, the path and the period only, and a map's
/// thousands of runs share them: each thread remembers the last inputs that
/// passed, and a run with the same ones is not checked again.
pub fn check_path_reachable(config: &Config) -> Result<(), Error> {
    // The ticks follow from the path's duration and the period.
    type Checked = (Leg, PathConfig, f64);
    thread_local! {
        static PASSED: Cell<Option<Checked>> = const { Cell::new(None) };
    }
    let inputs = (config.leg, config.path, config.control_period);
    if PASSED.get() == Some(inputs) {
        return Ok(());
    }
    check_every_tick(config)?;
    PASSED.set(Some(inputs));
    Ok(())
}

fn check_every_tick(config: &Config) -> Result<(), Error> {
    let path = Path::new(&config.path);
    for k in 0..=config.ticks() {
        let t = k as f64 * config.control_period;
        ik(&config.leg, &path.eval(t).p)
            .map_err(|e| Error::Config(format!("the desired path at t = {t} s: {e}")))?;
    }
    Ok(())
}

/// The initial joint state q(0) = IK(p_start + Δ) (docs/model.md §5).
pub fn initial_joints(config: &Config) -> Result<Vec3, Error> {
    let p0 = config.path.start + config.initial_deviation;
    ik(&config.leg, &p0)
        .map_err(|e| Error::Config(format!("the initial foot position p_start + Δ: {e}")))
}

impl ClosedLoop<Plant> {
    /// Validates `config`, places the embedded leg at rest at p_start + Δ and
    /// observes t_0.
    pub fn new(config: &Config, kind: ControllerKind) -> Result<Self, Error> {
        Self::with_port(config, kind, |config| {
            let q0 = initial_joints(config)?;
            Ok(Plant::new(&config.leg, &config.plant, q0)?)
        })
    }
}

impl<P: PlantPort> ClosedLoop<P> {
    /// Validates `config`, builds the port from it, and observes t_0 if the port
    /// already knows the state there.
    pub fn with_port(
        config: &Config,
        kind: ControllerKind,
        port: impl FnOnce(&Config) -> Result<P, Error>,
    ) -> Result<Self, Error> {
        config.validate()?;
        check_path_reachable(config)?;
        let port = port(config)?;
        let mut this = Self {
            period: config.control_period,
            leg: config.leg,
            path: Path::new(&config.path),
            port,
            controller: AnyController::new(kind, config),
            metrics: Metrics::default(),
            sample: Sample::default(),
            observed: false,
            io_delay: config.io_delay,
            pending: Vec3::zeros(),
            applied: Vec3::zeros(),
        };
        if this.port.measured_at_start() {
            this.observe(0);
        }
        Ok(this)
    }

    /// Takes the port's state as the sample at t_k.
    fn observe(&mut self, k: u64) {
        let t = k as f64 * self.period;
        let State { q, qd } = self.port.measure();
        let p = fk(&self.leg, &q);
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
        self.observed = true;
    }

    /// One control period: observe t_k if the port's state arrived from outside,
    /// τ_k from the sample at t_k, the port holds τ_k (or, with `io_delay` = 1,
    /// τ_{k−1}) to t_{k+1}, and observe t_{k+1} when the port already knows it.
    ///
    /// Returns the completed sample at t_k, now with its torque τ_k and gains.
    #[inline]
    pub fn tick(&mut self) -> Result<Sample, Error> {
        if !self.observed {
            self.observe(self.sample.k);
        }
        let mut done = self.sample;
        let Command { tau, kp, kd } = self.controller.step(done.t, &done.q, &done.qd)?;
        let applied = match self.io_delay {
            0 => tau,
            _ => std::mem::replace(&mut self.pending, tau),
        };
        self.metrics.apply(&applied);
        let advanced = self.port.advance(&applied, self.period)?;
        self.applied = applied;
        (done.tau, done.kp, done.kd) = (tau, kp, kd);
        match advanced {
            Advanced::Measured => self.observe(done.k + 1),
            Advanced::Awaiting => {
                self.sample = Sample {
                    k: done.k + 1,
                    t: (done.k + 1) as f64 * self.period,
                    ..Sample::default()
                };
                self.observed = false;
            }
        }
        Ok(done)
    }

    /// Observes the current instant if the port's state arrived from outside
    /// since the last tick: after the last tick, before the summary, as the
    /// embedded port observes t_f within its last tick.
    pub fn settle(&mut self) {
        if !self.observed {
            self.observe(self.sample.k);
        }
    }

    pub fn time(&self) -> f64 {
        self.sample.t
    }
}
