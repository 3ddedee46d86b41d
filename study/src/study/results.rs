//! A finished study's numbers, and lookups into them by (controller, deviation, mass).

use serde::{Deserialize, Serialize};

use crate::control::ControllerKind;
use crate::metrics::Summary;
use crate::sim::Sample;

/// One run's identity and metrics, as `summary.json` lists it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RunRecord {
    pub controller: ControllerKind,
    pub deviation_mm: [f64; 3],
    pub mass_uncertainty: f64,
    pub rmse: [f64; 3],
    pub rmse_norm: f64,
    pub energy: f64,
    pub overshoot: [f64; 3],
    pub peak_torque: [f64; 3],
    pub max_error_after_settle: [f64; 3],
    /// The per-run time series, relative to the output directory.
    pub csv: String,
}

impl RunRecord {
    pub fn new(
        controller: ControllerKind,
        deviation_mm: [f64; 3],
        mass_uncertainty: f64,
        s: &Summary,
    ) -> Self {
        let arr = |v: nalgebra::Vector3<f64>| [v.x, v.y, v.z];
        let csv = format!(
            "runs/{controller}_dev_{}_{}_{}mm_mass_{}pct.csv",
            deviation_mm[0],
            deviation_mm[1],
            deviation_mm[2],
            (mass_uncertainty * 100.0).round()
        );
        Self {
            controller,
            deviation_mm,
            mass_uncertainty,
            rmse: arr(s.rmse),
            rmse_norm: s.rmse_norm,
            energy: s.energy,
            overshoot: arr(s.overshoot),
            peak_torque: arr(s.peak_torque),
            max_error_after_settle: arr(s.max_error_after_settle),
            csv,
        }
    }

    /// ‖overshoot‖, the number claim 1 compares.
    pub fn overshoot_norm(&self) -> f64 {
        self.overshoot.iter().map(|x| x * x).sum::<f64>().sqrt()
    }
}

/// A run with its time series, kept in memory for the figures.
#[derive(Clone, Debug)]
pub struct Run {
    pub record: RunRecord,
    pub samples: Vec<Sample>,
}

/// The study's shape and its records: what the claims and the report read.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct StudyResults {
    pub controllers: Vec<ControllerKind>,
    pub nominal_deviation_mm: [f64; 3],
    pub deviation_sweep_mm: Vec<[f64; 3]>,
    pub mass_sweep: Vec<f64>,
    pub runs: Vec<RunRecord>,
}

fn same(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-12 * (1.0 + a.abs().max(b.abs()))
}

impl StudyResults {
    /// The run of `controller` at `deviation_mm` and mass uncertainty `u`, if it was made.
    pub fn find(
        &self,
        controller: ControllerKind,
        deviation_mm: [f64; 3],
        u: f64,
    ) -> Option<&RunRecord> {
        self.runs.iter().find(|r| {
            r.controller == controller
                && same(r.mass_uncertainty, u)
                && r.deviation_mm
                    .iter()
                    .zip(&deviation_mm)
                    .all(|(a, b)| same(*a, *b))
        })
    }

    /// The nominal run (nominal deviation, u = 0).
    pub fn nominal(&self, controller: ControllerKind) -> Option<&RunRecord> {
        self.find(controller, self.nominal_deviation_mm, 0.0)
    }

    /// The deviation sweep of one controller, in sweep order.
    pub fn deviation_series(&self, controller: ControllerKind) -> Option<Vec<&RunRecord>> {
        self.deviation_sweep_mm
            .iter()
            .map(|d| self.find(controller, *d, 0.0))
            .collect()
    }

    /// The mass sweep of one controller, in sweep order.
    pub fn mass_series(&self, controller: ControllerKind) -> Option<Vec<&RunRecord>> {
        self.mass_sweep
            .iter()
            .map(|u| self.find(controller, self.nominal_deviation_mm, *u))
            .collect()
    }
}
