//! One grid point's run and its row of the results table.

use std::panic::{AssertUnwindSafe, catch_unwind};

use serde::Serialize;

use super::scenario::{MapScenario, Point};
use crate::batch::{self, Ended, Kernel};
use crate::config::Config;
use crate::control::ControllerKind;
use crate::metrics::Summary;
use crate::sim::ClosedLoop;

/// How a run ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Status {
    Ok,
    /// A tick failed after the run started (in the FMU, its doStep failed): the
    /// state or the torque blew up. A result, not an error.
    Diverged,
    /// The run could not start (in the FMU, setup or initialization failed), for
    /// example an initial foot position the leg cannot reach.
    Failed,
}

impl Status {
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Ok => "ok",
            Self::Diverged => "diverged",
            Self::Failed => "failed",
        }
    }
}

/// A run's numbers: NaN throughout unless the run finished.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Outcome {
    pub rmse: [f64; 3],
    pub rmse_norm: f64,
    pub energy: f64,
    pub overshoot: [f64; 3],
    pub peak_torque: [f64; 3],
}

impl Outcome {
    pub const NAN: Self = Self {
        rmse: [f64::NAN; 3],
        rmse_norm: f64::NAN,
        energy: f64::NAN,
        overshoot: [f64::NAN; 3],
        peak_torque: [f64::NAN; 3],
    };

    fn of(s: &Summary) -> Self {
        let arr = |v: nalgebra::Vector3<f64>| [v.x, v.y, v.z];
        Self {
            rmse: arr(s.rmse),
            rmse_norm: s.rmse_norm,
            energy: s.energy,
            overshoot: arr(s.overshoot),
            peak_torque: arr(s.peak_torque),
        }
    }
}

/// One row of the table.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Row {
    pub point: Point,
    pub status: Status,
    pub outcome: Outcome,
    /// Empty for a finished run; what went wrong otherwise.
    pub message: String,
}

/// Runs `point` on the scenario's model `base` with the point's values applied.
pub fn run_point(scenario: &MapScenario, base: &Config, point: Point) -> Row {
    run(&scenario.config_for(base, &point), point)
}

/// How the map runs its grid.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Engine {
    /// One run at a time: the FMU's form of the model.
    Scalar,
    /// Four runs in lock-step (`quadleg_core::batch`), with this kernel.
    Batched(Kernel),
}

impl Default for Engine {
    /// Batched, in AVX2 registers where the CPU has them.
    fn default() -> Self {
        Self::Batched(Kernel::detect())
    }
}

/// Runs `points` (each with its config) with `engine`, rows in their order.
/// Batched runs are each the bits, status and message of [`run`]'s. Should the
/// model panic inside a batch, that batch's points run again one by one, so
/// that only the point that panics says so.
pub fn run_many(points: Vec<(Config, Point)>, engine: Engine) -> Vec<Row> {
    let Engine::Batched(kernel) = engine else {
        return points.into_iter().map(|(c, p)| run(&c, p)).collect();
    };
    let runs: Vec<(&Config, ControllerKind)> =
        points.iter().map(|(c, p)| (c, p.controller)).collect();
    let ended = catch_unwind(AssertUnwindSafe(|| {
        batch::run_all(&runs, kernel, |_, _| ())
    }));
    let Ok(ended) = ended else {
        return points.into_iter().map(|(c, p)| run(&c, p)).collect();
    };
    points
        .into_iter()
        .zip(ended)
        .map(|((_, point), ended)| {
            let (status, outcome, message) = match ended {
                Ended::Failed(e) => (Status::Failed, Outcome::NAN, e.to_string()),
                Ended::Diverged(e) => (Status::Diverged, Outcome::NAN, e.to_string()),
                Ended::Finished(l) => {
                    (Status::Ok, Outcome::of(&l.metrics.summary()), String::new())
                }
            };
            Row {
                point,
                status,
                outcome,
                message,
            }
        })
        .collect()
}

/// Runs one point over the path's duration, as the study runs a case, keeping
/// only the summary. A panic in the model is a row too, not a lost map: failed
/// before the run started, diverged after.
pub fn run(config: &Config, point: Point) -> Row {
    let started = std::cell::Cell::new(false);
    let ended = catch_unwind(AssertUnwindSafe(|| {
        let mut sim = match ClosedLoop::new(config, point.controller) {
            Ok(sim) => sim,
            Err(e) => return (Status::Failed, Outcome::NAN, e.to_string()),
        };
        started.set(true);
        for _ in 0..config.ticks() {
            if let Err(e) = sim.tick() {
                return (Status::Diverged, Outcome::NAN, e.to_string());
            }
        }
        (
            Status::Ok,
            Outcome::of(&sim.metrics.summary()),
            String::new(),
        )
    }));
    let (status, outcome, message) = ended.unwrap_or_else(|panic| {
        let what = panic
            .downcast_ref::<&str>()
            .map(|s| (*s).to_owned())
            .or_else(|| panic.downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "a panic".into());
        let status = if started.get() {
            Status::Diverged
        } else {
            Status::Failed
        };
        (status, Outcome::NAN, format!("the model panicked: {what}"))
    });
    Row {
        point,
        status,
        outcome,
        message,
    }
}
