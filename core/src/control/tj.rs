//! Transpose Jacobian control (paper eq. 12): model-free, no gravity compensation.

use quadleg_leg::kinematics::fk_and_jacobian;
use quadleg_leg::{Leg, Mat3, Vec3};
use serde::{Deserialize, Serialize};

use super::{Command, Controller};
use crate::Error;
use crate::config::TjConfig;
use crate::path::Path;

/// τ = Jᵀ (K_d ⊙ ė + K_p ⊙ e), with diagonal gains as vectors.
#[inline]
pub fn transpose_jacobian_law(j: &Mat3, e: &Vec3, ed: &Vec3, kp: &Vec3, kd: &Vec3) -> Vec3 {
    j.tr_mul(&(kd.component_mul(ed) + kp.component_mul(e)))
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Tj {
    pub leg: Leg,
    pub path: Path,
    pub gains: TjConfig,
}

impl Tj {
    pub fn new(leg: Leg, path: Path, gains: TjConfig) -> Self {
        Self { leg, path, gains }
    }
}

impl Controller for Tj {
    fn step(&mut self, t: f64, q: &Vec3, qd: &Vec3) -> Result<Command, Error> {
        let (p, j) = fk_and_jacobian(&self.leg, q);
        let reference = self.path.eval(t);
        let e = reference.p - p;
        let ed = reference.v - j * qd;
        let (kp, kd) = (self.gains.kp, self.gains.kd);
        Ok(Command {
            tau: transpose_jacobian_law(&j, &e, &ed, &kp, &kd),
            kp,
            kd,
        })
    }
}
