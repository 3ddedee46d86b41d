//! Adaptive transpose Jacobian (paper eqs. 16–25, read per axis; docs/model.md §4).

use quadleg_leg::kinematics::fk_and_jacobian;
use quadleg_leg::{Leg, Vec3};
use serde::{Deserialize, Serialize};

use super::reference_model::ReferenceModel;
use super::{Command, Controller, transpose_jacobian_law};
use crate::Error;
use crate::config::AtjConfig;
use crate::path::Path;

/// The integral parts K_PI and K_dI of the adaptive gains.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct AdaptiveGains {
    pub kp_integral: Vec3,
    pub kd_integral: Vec3,
}

impl AdaptiveGains {
    /// One tick of eq. 24 for both gains, then K = Γ_P e² + K_I. Returns (K_p, K_d).
    #[inline]
    pub fn update(&mut self, cfg: &AtjConfig, e: &Vec3, ed: &Vec3, period: f64) -> (Vec3, Vec3) {
        let e2 = e.component_mul(e);
        let ed2 = ed.component_mul(ed);
        self.kp_integral = (cfg.gamma_pi.component_mul(&e2) * period + self.kp_integral)
            / (1.0 + cfg.delta_p * period);
        self.kd_integral = (cfg.gamma_di.component_mul(&ed2) * period + self.kd_integral)
            / (1.0 + cfg.delta_d * period);
        (
            cfg.gamma_pp.component_mul(&e2) + self.kp_integral,
            cfg.gamma_dp.component_mul(&ed2) + self.kd_integral,
        )
    }
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Atj {
    pub leg: Leg,
    pub path: Path,
    pub cfg: AtjConfig,
    pub period: f64,
    pub gains: AdaptiveGains,
    /// None until the first tick, which starts it at the measured foot position.
    pub reference: Option<ReferenceModel>,
}

impl Atj {
    pub fn new(leg: Leg, path: Path, cfg: AtjConfig, period: f64) -> Self {
        Self {
            leg,
            path,
            cfg,
            period,
            gains: AdaptiveGains {
                kp_integral: cfg.kp_init,
                kd_integral: cfg.kd_init,
            },
            reference: None,
        }
    }
}

impl Controller for Atj {
    fn step(&mut self, t: f64, q: &Vec3, qd: &Vec3) -> Result<Command, Error> {
        let (p, j) = fk_and_jacobian(&self.leg, q);
        let (omega_n, zeta, period) = (self.cfg.omega_n, self.cfg.zeta, self.period);
        let reference = self
            .reference
            .get_or_insert_with(|| ReferenceModel::at_rest(omega_n, zeta, period, p));
        let e = reference.position - p;
        let ed = reference.velocity - j * qd;
        reference.advance(&self.path.eval(t).p);
        let (kp, kd) = self.gains.update(&self.cfg, &e, &ed, self.period);
        Ok(Command {
            tau: transpose_jacobian_law(&j, &e, &ed, &kp, &kd),
            kp,
            kd,
        })
    }
}
