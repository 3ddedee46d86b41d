//! Forward and inverse kinematics, the Jacobian and J̇q̇ (docs/model.md §1, paper eqs. 1 and 14).
//!
//! All functions are pure functions of `(leg, q, q̇)`.

use std::f64::consts::{PI, TAU};

use crate::error::Error;
use crate::lanes::Real;
use crate::math;
use crate::{Leg, Mat3, Vec3};

/// The sines and cosines every kinematic and dynamic term is built from, in
/// `f64` or in lanes ([`Real`]).
#[derive(Clone, Copy, Debug)]
pub struct Trig<T = f64> {
    pub s1: T,
    pub c1: T,
    pub s2: T,
    pub c2: T,
    pub s3: T,
    pub c3: T,
    pub s23: T,
    pub c23: T,
}

impl Trig {
    #[inline]
    pub fn new(q: &Vec3) -> Self {
        Self::of([q.x, q.y, q.z])
    }
}

impl<T: Real> Trig<T> {
    /// Three `sin_cos` calls; θ2+θ3 comes from the angle-sum identities.
    #[inline(always)]
    pub fn of([q1, q2, q3]: [T; 3]) -> Self {
        let (s1, c1) = math::sin_cos_of(q1);
        let (s2, c2) = math::sin_cos_of(q2);
        let (s3, c3) = math::sin_cos_of(q3);
        Self {
            s1,
            c1,
            s2,
            c2,
            s3,
            c3,
            s23: s2 * c3 + c2 * s3,
            c23: c2 * c3 - s2 * s3,
        }
    }
}

/// A point carried by the leg: `offset` along y1, then `a` along link 2 and `b` along link 3.
///
/// The foot is `(l1, l2, l3)`; link 2's COM is `(l1, lc2, 0)`, link 3's `(l1, l2, lc3)` and
/// link 1's `(lc1, 0, 0)`. One formula (paper eq. 1) serves them all.
#[inline]
pub fn arm_point(offset: f64, a: f64, b: f64, t: &Trig) -> Vec3 {
    let reach = a * t.c2 + b * t.c23;
    Vec3::new(
        -offset * t.s1 + t.c1 * reach,
        offset * t.c1 + t.s1 * reach,
        a * t.s2 + b * t.s23,
    )
}

/// ∂[`arm_point`]/∂q (paper eq. 14 for the foot).
#[inline]
pub fn arm_jacobian(offset: f64, a: f64, b: f64, t: &Trig) -> Mat3 {
    let [r0, r1, r2] = arm_jacobian_of(offset, a, b, t);
    Mat3::new(
        r0[0], r0[1], r0[2], r1[0], r1[1], r1[2], r2[0], r2[1], r2[2],
    )
}

/// [`arm_jacobian`] in any [`Real`], by rows: the dynamics' gravity term takes
/// it in lanes.
#[inline(always)]
pub fn arm_jacobian_of<T: Real>(offset: T, a: T, b: T, t: &Trig<T>) -> [[T; 3]; 3] {
    let reach = a * t.c2 + b * t.c23;
    let height = a * t.s2 + b * t.s23;
    let b3 = b * t.s23;
    [
        [-offset * t.c1 - t.s1 * reach, -t.c1 * height, -t.c1 * b3],
        [-offset * t.s1 + t.c1 * reach, -t.s1 * height, -t.s1 * b3],
        [T::splat(0.0), reach, b * t.c23],
    ]
}

/// The foot Jacobian from the sines and cosines of q, which FK or J̇q̇ take too.
#[inline]
pub fn jacobian_at(leg: &Leg, t: &Trig) -> Mat3 {
    arm_jacobian(leg.l1(), leg.l2(), leg.l3(), t)
}

/// Foot position p = FK(q) in {0}.
#[inline]
pub fn fk(leg: &Leg, q: &Vec3) -> Vec3 {
    arm_point(leg.l1(), leg.l2(), leg.l3(), &Trig::new(q))
}

/// The foot Jacobian J(q) = ∂p/∂q.
#[inline]
pub fn jacobian(leg: &Leg, q: &Vec3) -> Mat3 {
    jacobian_at(leg, &Trig::new(q))
}

/// FK(q) and J(q) from one set of sines and cosines: what TJ and ATJ need
/// each tick, the bits of [`fk`] and [`jacobian`].
#[inline]
pub fn fk_and_jacobian(leg: &Leg, q: &Vec3) -> (Vec3, Mat3) {
    let t = Trig::new(q);
    (
        arm_point(leg.l1(), leg.l2(), leg.l3(), &t),
        jacobian_at(leg, &t),
    )
}

/// J̇(q, q̇) q̇: the foot acceleration when q̈ = 0, so that p̈ = J q̈ + J̇ q̇.
pub fn jdot_qdot(leg: &Leg, q: &Vec3, qd: &Vec3) -> Vec3 {
    jdot_qdot_at(leg, &Trig::new(q), qd)
}

/// [`jdot_qdot`] from the sines and cosines of q, which J takes too.
#[inline]
pub fn jdot_qdot_at(leg: &Leg, t: &Trig, qd: &Vec3) -> Vec3 {
    let (l1, l2, l3) = (leg.l1(), leg.l2(), leg.l3());
    let (w1, w2, w23) = (qd.x, qd.y, qd.y + qd.z);
    let reach = l2 * t.c2 + l3 * t.c23;
    let reach_rate = -(l2 * t.s2 * w2 + l3 * t.s23 * w23);
    let reach_acc = -(l2 * t.c2 * w2 * w2 + l3 * t.c23 * w23 * w23);
    let height_acc = -(l2 * t.s2 * w2 * w2 + l3 * t.s23 * w23 * w23);
    Vec3::new(
        l1 * t.s1 * w1 * w1 - t.c1 * reach * w1 * w1 - 2.0 * t.s1 * w1 * reach_rate
            + t.c1 * reach_acc,
        -l1 * t.c1 * w1 * w1 - t.s1 * reach * w1 * w1
            + 2.0 * t.c1 * w1 * reach_rate
            + t.s1 * reach_acc,
        height_acc,
    )
}

/// How far past the workspace boundary the IK still clamps instead of failing.
///
/// Points on the boundary itself (a straight knee) round to just past it.
const REACH_TOLERANCE: f64 = 1e-9;

/// Analytic inverse kinematics on the hanging, knee-positive branch (docs/model.md §1).
///
/// The angles come straight from `atan2`/`acos`; use [`ik_near`] along a path.
pub fn ik(leg: &Leg, p: &Vec3) -> Result<Vec3, Error> {
    if !(p.x.is_finite() && p.y.is_finite() && p.z.is_finite()) {
        return Err(Error::Unreachable {
            point: *p,
            reason: "the point is not finite",
        });
    }
    let (l1, l2, l3) = (leg.l1(), leg.l2(), leg.l3());
    let radial_sq = p.x * p.x + p.y * p.y - l1 * l1;
    if radial_sq < 0.0 {
        return Err(Error::Unreachable {
            point: *p,
            reason: "it lies inside the hip offset cylinder (x² + y² < l1²)",
        });
    }
    let r = -radial_sq.sqrt();
    let theta1 = math::atan2(p.y, p.x) - math::atan2(l1, r);
    let cos3 = (r * r + p.z * p.z - l2 * l2 - l3 * l3) / (2.0 * l2 * l3);
    if !(-1.0 - REACH_TOLERANCE..=1.0 + REACH_TOLERANCE).contains(&cos3) {
        return Err(Error::Unreachable {
            point: *p,
            reason: if cos3 > 1.0 {
                "it is farther than l2 + l3 from the hip"
            } else {
                "it is closer than |l2 − l3| to the hip"
            },
        });
    }
    let theta3 = math::acos(cos3.clamp(-1.0, 1.0));
    let (s3, c3) = math::sin_cos(theta3);
    let theta2 = math::atan2(p.z, r) - math::atan2(l3 * s3, l2 + l3 * c3);
    Ok(Vec3::new(theta1, theta2, theta3))
}

/// IK unwrapped to `previous`: each angle moves by less than π from it.
pub fn ik_near(leg: &Leg, p: &Vec3, previous: &Vec3) -> Result<Vec3, Error> {
    Ok(unwrap_to(&ik(leg, p)?, previous))
}

/// Shifts each angle of `q` by a multiple of 2π so that `q − reference` lies in (−π, π].
pub fn unwrap_to(q: &Vec3, reference: &Vec3) -> Vec3 {
    q.zip_map(reference, |a, r| r + wrap_pi(a - r))
}

/// An angle reduced into (−π, π].
pub fn wrap_pi(angle: f64) -> f64 {
    let wrapped = angle - TAU * ((angle + PI) / TAU).floor();
    // `floor` puts exactly +π at −π; the half-open interval wants +π.
    if wrapped == -PI { PI } else { wrapped }
}
