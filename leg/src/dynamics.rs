//! Swing-phase rigid-body dynamics M(q) q̈ + C(q, q̇) q̇ + G(q) = τ (paper eq. 2).
//!
//! Derived in closed form by Lagrange's method for the bodies of docs/model.md §1 (see
//! `docs/dynamics.md`). M depends on θ2 and θ3 only, so ∂M/∂θ1 = 0 and the Coriolis
//! terms follow from the two partials ∂M/∂θ2 and ∂M/∂θ3.

use crate::error::Error;
use crate::kinematics::{Trig, arm_jacobian, arm_point};
use crate::{Leg, Mat3, Vec3};

/// M(q), ∂M/∂θ2 and ∂M/∂θ3 at one configuration.
#[derive(Clone, Copy, Debug)]
pub struct MassTerms {
    pub m: Mat3,
    pub dm_dq2: Mat3,
    pub dm_dq3: Mat3,
}

/// The mass matrix and its partials, sharing one set of sines and cosines.
#[inline]
pub fn mass_terms(leg: &Leg, t: &Trig) -> MassTerms {
    let [k1, k2, k3] = leg.links;
    let (l1, l2) = (k1.length, k2.length);
    let (m2, m3) = (k2.mass, k3.mass);
    let (lc2, lc3) = (k2.com, k3.com);
    let (i2, i3) = (k2.inertia, k3.inertia);

    // Link 3's COM reach and height in {1}, and the thigh's effective inertia.
    let a3 = l2 * t.c2 + lc3 * t.c23;
    let b3 = l2 * t.s2 + lc3 * t.s23;
    let thigh = i2 + m2 * lc2 * lc2;
    let knee = m3 * l2 * lc3;

    let m11 = k1.mass * k1.com * k1.com
        + k1.inertia
        + (m2 + m3) * l1 * l1
        + thigh * t.c2 * t.c2
        + i3 * t.c23 * t.c23
        + m3 * a3 * a3;
    let m12 = l1 * (m2 * lc2 * t.s2 + m3 * b3);
    let m13 = m3 * l1 * lc3 * t.s23;
    let m22 = thigh + i3 + m3 * (l2 * l2 + lc3 * lc3) + 2.0 * knee * t.c3;
    let m23 = i3 + m3 * lc3 * lc3 + knee * t.c3;
    let m33 = i3 + m3 * lc3 * lc3;

    let d2_11 = -2.0 * (thigh * t.c2 * t.s2 + i3 * t.c23 * t.s23 + m3 * a3 * b3);
    let d2_12 = l1 * (m2 * lc2 * t.c2 + m3 * a3);
    let d23_13 = m3 * l1 * lc3 * t.c23;
    let d3_11 = -2.0 * (i3 * t.c23 * t.s23 + m3 * lc3 * a3 * t.s23);
    let d3_23 = -knee * t.s3;

    MassTerms {
        m: Mat3::new(m11, m12, m13, m12, m22, m23, m13, m23, m33),
        dm_dq2: Mat3::new(d2_11, d2_12, d23_13, d2_12, 0.0, 0.0, d23_13, 0.0, 0.0),
        dm_dq3: Mat3::new(
            d3_11,
            d23_13,
            d23_13,
            d23_13,
            2.0 * d3_23,
            d3_23,
            d23_13,
            d3_23,
            0.0,
        ),
    }
}

/// The mass matrix M(q).
pub fn mass_matrix(leg: &Leg, q: &Vec3) -> Mat3 {
    mass_terms(leg, &Trig::new(q)).m
}

/// The Coriolis/centrifugal vector C(q, q̇) q̇ = Ṁ q̇ − ½ ∂(q̇ᵀ M q̇)/∂q.
#[inline]
pub fn bias_from(terms: &MassTerms, qd: &Vec3) -> Vec3 {
    let m_dot = terms.dm_dq2 * qd.y + terms.dm_dq3 * qd.z;
    let half_grad = 0.5
        * Vec3::new(
            0.0,
            qd.dot(&(terms.dm_dq2 * qd)),
            qd.dot(&(terms.dm_dq3 * qd)),
        );
    m_dot * qd - half_grad
}

/// C(q, q̇) q̇.
pub fn coriolis(leg: &Leg, q: &Vec3, qd: &Vec3) -> Vec3 {
    bias_from(&mass_terms(leg, &Trig::new(q)), qd)
}

/// The Coriolis matrix C(q, q̇) from Christoffel symbols of the first kind.
///
/// This particular factorisation makes Ṁ − 2C skew-symmetric; `coriolis` is C q̇.
pub fn coriolis_matrix(leg: &Leg, q: &Vec3, qd: &Vec3) -> Mat3 {
    let terms = mass_terms(leg, &Trig::new(q));
    let partial = |i: usize| match i {
        0 => Mat3::zeros(),
        1 => terms.dm_dq2,
        _ => terms.dm_dq3,
    };
    let d = [partial(0), partial(1), partial(2)];
    Mat3::from_fn(|k, j| {
        (0..3)
            .map(|i| 0.5 * (d[i][(k, j)] + d[j][(k, i)] - d[k][(i, j)]) * qd[i])
            .sum()
    })
}

/// The gravity torque G(q) = ∂U/∂q = −Σ mᵢ Jcᵢᵀ g.
///
/// [`arm_jacobian`] is linear in its three lengths, so the mass-weighted sum of the
/// three COM Jacobians is one Jacobian of the mass-weighted lengths.
#[inline]
pub fn gravity_from(leg: &Leg, t: &Trig) -> Vec3 {
    let [k1, k2, k3] = leg.links;
    let offset = k1.mass * k1.com + (k2.mass + k3.mass) * k1.length;
    let thigh = k2.mass * k2.com + k3.mass * k2.length;
    let shank = k3.mass * k3.com;
    -arm_jacobian(offset, thigh, shank, t).tr_mul(&leg.gravity)
}

/// G(q).
pub fn gravity(leg: &Leg, q: &Vec3) -> Vec3 {
    gravity_from(leg, &Trig::new(q))
}

/// The positions of the three link COMs in {0}.
pub fn com_positions(leg: &Leg, q: &Vec3) -> [Vec3; 3] {
    let t = Trig::new(q);
    let [k1, k2, k3] = leg.links;
    let l1 = k1.length;
    [
        arm_point(k1.com, 0.0, 0.0, &t),
        arm_point(l1, k2.com, 0.0, &t),
        arm_point(l1, k2.length, k3.com, &t),
    ]
}

/// Potential energy U(q) = −Σ mᵢ gᵀ pcᵢ, zero at the hip.
pub fn potential_energy(leg: &Leg, q: &Vec3) -> f64 {
    com_positions(leg, q)
        .iter()
        .zip(&leg.links)
        .map(|(p, link)| -link.mass * leg.gravity.dot(p))
        .sum()
}

/// Kinetic energy T = ½ q̇ᵀ M q̇.
pub fn kinetic_energy(leg: &Leg, q: &Vec3, qd: &Vec3) -> f64 {
    0.5 * qd.dot(&(mass_matrix(leg, q) * qd))
}

/// q̈ = M⁻¹ (τ − C q̇ − G): the forward dynamics.
#[inline]
pub fn forward_dynamics(leg: &Leg, q: &Vec3, qd: &Vec3, tau: &Vec3) -> Result<Vec3, Error> {
    let t = Trig::new(q);
    let terms = mass_terms(leg, &t);
    let rhs = tau - bias_from(&terms, qd) - gravity_from(leg, &t);
    let chol = terms
        .m
        .cholesky()
        .ok_or(Error::Diverged("the mass matrix is not positive definite"))?;
    Ok(chol.solve(&rhs))
}

/// τ = M q̈ + C q̇ + G: the inverse dynamics, with the given model.
pub fn inverse_dynamics(leg: &Leg, q: &Vec3, qd: &Vec3, qdd: &Vec3) -> Vec3 {
    let t = Trig::new(q);
    let terms = mass_terms(leg, &t);
    terms.m * qdd + bias_from(&terms, qd) + gravity_from(leg, &t)
}
