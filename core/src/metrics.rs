//! The paper's evaluation criteria on the control grid (docs/model.md §6), accumulated online
//! so that the same code serves a finished study run and a live FMU.

use quadleg_leg::Vec3;
use serde::{Deserialize, Serialize};

/// "Max |e_i| after the first 0.2 s" (docs/model.md §6).
pub const SETTLE_TIME: f64 = 0.2;

/// Running metrics: feed every sample with [`Metrics::observe`] and every held torque
/// with [`Metrics::apply`].
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Metrics {
    first: Option<Sample0>,
    last_t: f64,
    last_e: Vec3,
    last_q: Vec3,
    /// ∫ e_i² dt by the trapezoid rule.
    integral_sq: Vec3,
    energy: f64,
    /// The torque held since the last observation, if any.
    held: Option<Vec3>,
    /// max_k(−sign(e_i,0) e_i,k), before clipping at zero.
    overshoot: Vec3,
    peak_torque: Vec3,
    max_error_settled: Vec3,
}

#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
struct Sample0 {
    t: f64,
    sign: Vec3,
}

/// A run's metrics at one instant: what `summary.json` and the FMU report.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    pub rmse: Vec3,
    pub rmse_norm: f64,
    pub energy: f64,
    pub overshoot: Vec3,
    pub peak_torque: Vec3,
    pub max_error_after_settle: Vec3,
}

/// sign(x) with sign(0) = 0, unlike `f64::signum`.
fn sign(x: f64) -> f64 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        0.0
    }
}

impl Metrics {
    /// Records the tracking error `e` = p_d − FK(q) and the joints `q` at time `t`.
    #[inline]
    pub fn observe(&mut self, t: f64, e: &Vec3, q: &Vec3) {
        match self.first {
            None => {
                self.first = Some(Sample0 {
                    t,
                    sign: e.map(sign),
                });
                self.overshoot = Vec3::zeros();
            }
            Some(_) => {
                let dt = t - self.last_t;
                self.integral_sq +=
                    (self.last_e.component_mul(&self.last_e) + e.component_mul(e)) * (0.5 * dt);
                if let Some(tau) = self.held.take() {
                    self.energy += tau.dot(&(q - self.last_q)).abs();
                }
            }
        }
        let first = self.first.expect("set above");
        let beyond = -first.sign.component_mul(e);
        self.overshoot = self.overshoot.sup(&beyond);
        if t - first.t >= SETTLE_TIME - 1e-12 {
            self.max_error_settled = self.max_error_settled.sup(&e.abs());
        }
        self.last_t = t;
        self.last_e = *e;
        self.last_q = *q;
    }

    /// Records the torque held from the last observation until the next: the one
    /// the plant applies, which with an I/O delay is not the command just computed.
    /// The energy is each period's work under it, and the peak torque its maximum.
    #[inline]
    pub fn apply(&mut self, tau: &Vec3) {
        self.peak_torque = self.peak_torque.sup(&tau.abs());
        self.held = Some(*tau);
    }

    /// The time covered so far.
    pub fn elapsed(&self) -> f64 {
        self.first.map_or(0.0, |f| self.last_t - f.t)
    }

    /// RMSE per axis over the time so far (eq. 26); at the first sample, |e_0|.
    pub fn rmse(&self) -> Vec3 {
        let elapsed = self.elapsed();
        if elapsed > 0.0 {
            (self.integral_sq / elapsed).map(f64::sqrt)
        } else {
            self.last_e.abs()
        }
    }

    pub fn energy(&self) -> f64 {
        self.energy
    }

    pub fn summary(&self) -> Summary {
        let rmse = self.rmse();
        Summary {
            rmse,
            rmse_norm: rmse.norm(),
            energy: self.energy,
            overshoot: self.overshoot.map(|x| x.max(0.0)),
            peak_torque: self.peak_torque,
            max_error_after_settle: self.max_error_settled,
        }
    }
}
