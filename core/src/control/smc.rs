//! Sliding mode control in joint space (paper eqs. 3–11; docs/model.md §4).

use quadleg_leg::dynamics::inverse_dynamics;
use quadleg_leg::kinematics::{Trig, ik_near, jacobian_at, jdot_qdot_at};
use quadleg_leg::{Leg, Vec3};
use serde::{Deserialize, Serialize};

use super::{Command, Controller};
use crate::Error;
use crate::config::SmcConfig;
use crate::path::Path;

/// The joint-space reference (q_d, q̇_d, q̈_d) at one instant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointReference {
    pub q: Vec3,
    pub qd: Vec3,
    pub qdd: Vec3,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Smc {
    /// The nominal model M̂, Ĉ, Ĝ: never the plant's uncertain one.
    pub leg: Leg,
    pub path: Path,
    pub cfg: SmcConfig,
    /// The last q_d, which the next IK solution is unwrapped to.
    pub last_qd: Option<Vec3>,
}

impl Smc {
    pub fn new(leg: Leg, path: Path, cfg: SmcConfig) -> Self {
        Self {
            leg,
            path,
            cfg,
            last_qd: None,
        }
    }

    /// q_d = IK(p_d) unwrapped to `near`; q̇_d = J⁻¹ṗ_d; q̈_d = J⁻¹(p̈_d − J̇q̇_d).
    pub fn joint_reference(&self, t: f64, near: &Vec3) -> Result<JointReference, Error> {
        let r = self.path.eval(t);
        let q = ik_near(&self.leg, &r.p, near)?;
        let trig = Trig::new(&q);
        let j_inv = jacobian_at(&self.leg, &trig)
            .try_inverse()
            .ok_or_else(|| Error::Control {
                controller: "SMC",
                t,
                reason: format!("the Jacobian is singular at q_d = {:?}", q.as_slice()),
            })?;
        let qd = j_inv * r.v;
        let qdd = j_inv * (r.a - jdot_qdot_at(&self.leg, &trig, &qd));
        Ok(JointReference { q, qd, qdd })
    }

    /// τ = M̂(q)(q̈_d − λ q̃˙ − K ⊙ tanh(s/Φ)) + Ĉ(q, q̇) q̇ + Ĝ(q).
    pub fn law(&self, reference: &JointReference, q: &Vec3, qd: &Vec3) -> Vec3 {
        let q_err = q - reference.q;
        let qd_err = qd - reference.qd;
        let s = qd_err + self.cfg.lambda.component_mul(&q_err);
        let switching = (s / self.cfg.boundary_layer).map(quadleg_leg::math::tanh);
        let qdd = reference.qdd
            - self.cfg.lambda.component_mul(&qd_err)
            - self.cfg.switching_gain().component_mul(&switching);
        inverse_dynamics(&self.leg, q, qd, &qdd)
    }
}

impl Controller for Smc {
    fn step(&mut self, t: f64, q: &Vec3, qd: &Vec3) -> Result<Command, Error> {
        // The first reference is unwrapped to the measured joints, so both share a branch.
        let reference = self.joint_reference(t, &self.last_qd.unwrap_or(*q))?;
        self.last_qd = Some(reference.q);
        Ok(Command {
            tau: self.law(&reference, q, qd),
            kp: Vec3::zeros(),
            kd: Vec3::zeros(),
        })
    }
}
