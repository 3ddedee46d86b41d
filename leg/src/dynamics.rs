//! Swing-phase rigid-body dynamics M(q) q̈ + C(q, q̇) q̇ + G(q) = τ (paper eq. 2).
//!
//! Derived in closed form by Lagrange's method for the bodies of docs/model.md §1 (see
//! `docs/dynamics.md`). M depends on θ2 and θ3 only, so ∂M/∂θ1 = 0 and the Coriolis
//! terms follow from the two partials ∂M/∂θ2 and ∂M/∂θ3.
//!
//! The equations are written once, over [`Real`]: the scalar functions below
//! and the batched plant (`crate::batch`) run the same operations in the same
//! order, so a lane of a batch computes the bits of the scalar run. They skip
//! what is known to be zero: the partials of M are sparse, and the solve is an
//! LDLᵀ factorisation with one reciprocal per pivot and no square root.

use crate::error::Error;
use crate::kinematics::{Trig, arm_jacobian_of, arm_point};
use crate::lanes::{Lanes4, Real};
use crate::{Leg, Mat3, Vec3};

/// The leg as the equations read it: products of its parameters that do not
/// depend on the state, computed once per plant, in `f64`, lane by lane.
#[derive(Clone, Copy, Debug)]
pub struct Params<T = f64> {
    /// m1·lc1² + I1 + (m2 + m3)·l1², M11's constant part.
    m11_0: T,
    /// I2 + m2·lc2²: the thigh's inertia about its joint.
    thigh: T,
    i3: T,
    m3: T,
    l1: T,
    l2: T,
    lc3: T,
    m2lc2: T,
    m3lc3: T,
    m3l1lc3: T,
    /// m3·l2·lc3, and twice it.
    knee: T,
    knee2: T,
    /// M22's constant part, and I3 + m3·lc3² (M33, M23's constant part).
    m22_0: T,
    m33: T,
    /// The mass-weighted lengths of the gravity term's one Jacobian.
    g_offset: T,
    g_thigh: T,
    g_shank: T,
    gravity: [T; 3],
}

impl Params {
    pub fn of(leg: &Leg) -> Self {
        let [k1, k2, k3] = leg.links;
        let (l1, l2) = (k1.length, k2.length);
        let (m2, m3) = (k2.mass, k3.mass);
        let (lc2, lc3) = (k2.com, k3.com);
        let (i2, i3) = (k2.inertia, k3.inertia);
        let thigh = i2 + m2 * lc2 * lc2;
        let knee = m3 * l2 * lc3;
        Self {
            m11_0: k1.mass * k1.com * k1.com + k1.inertia + (m2 + m3) * l1 * l1,
            thigh,
            i3,
            m3,
            l1,
            l2,
            lc3,
            m2lc2: m2 * lc2,
            m3lc3: m3 * lc3,
            m3l1lc3: m3 * l1 * lc3,
            knee,
            knee2: 2.0 * knee,
            m22_0: thigh + i3 + m3 * (l2 * l2 + lc3 * lc3),
            m33: i3 + m3 * lc3 * lc3,
            g_offset: k1.mass * k1.com + (k2.mass + k3.mass) * k1.length,
            g_thigh: k2.mass * k2.com + k3.mass * k2.length,
            g_shank: k3.mass * k3.com,
            gravity: [leg.gravity.x, leg.gravity.y, leg.gravity.z],
        }
    }
}

impl<T: Lanes4> Params<T> {
    /// Four legs' parameters side by side, one per lane.
    #[inline(always)]
    pub fn gather(of: &[Params; 4]) -> Self {
        let pick = |f: fn(&Params) -> f64| T::load(of.each_ref().map(f));
        Self {
            m11_0: pick(|p| p.m11_0),
            thigh: pick(|p| p.thigh),
            i3: pick(|p| p.i3),
            m3: pick(|p| p.m3),
            l1: pick(|p| p.l1),
            l2: pick(|p| p.l2),
            lc3: pick(|p| p.lc3),
            m2lc2: pick(|p| p.m2lc2),
            m3lc3: pick(|p| p.m3lc3),
            m3l1lc3: pick(|p| p.m3l1lc3),
            knee: pick(|p| p.knee),
            knee2: pick(|p| p.knee2),
            m22_0: pick(|p| p.m22_0),
            m33: pick(|p| p.m33),
            g_offset: pick(|p| p.g_offset),
            g_thigh: pick(|p| p.g_thigh),
            g_shank: pick(|p| p.g_shank),
            gravity: [
                pick(|p| p.gravity[0]),
                pick(|p| p.gravity[1]),
                pick(|p| p.gravity[2]),
            ],
        }
    }
}

/// M(q)'s six distinct entries and the non-zero entries of ∂M/∂θ2 and ∂M/∂θ3.
#[derive(Clone, Copy, Debug)]
pub struct Terms<T = f64> {
    pub m11: T,
    pub m12: T,
    pub m13: T,
    pub m22: T,
    pub m23: T,
    pub m33: T,
    /// ∂M11/∂θ2 and ∂M12/∂θ2 (= ∂M21/∂θ2).
    pub d2_11: T,
    pub d2_12: T,
    /// ∂M13/∂θ2 = ∂M13/∂θ3 = ∂M12/∂θ3.
    pub d23_13: T,
    /// ∂M11/∂θ3, and ∂M23/∂θ3 (half of ∂M22/∂θ3).
    pub d3_11: T,
    pub d3_23: T,
}

/// The mass matrix and its partials, sharing one set of sines and cosines.
#[inline(always)]
pub fn terms<T: Real>(p: &Params<T>, t: &Trig<T>) -> Terms<T> {
    let two = T::splat(2.0);
    // Link 3's COM reach and height in {1}.
    let a3 = p.l2 * t.c2 + p.lc3 * t.c23;
    let b3 = p.l2 * t.s2 + p.lc3 * t.s23;
    Terms {
        m11: p.m11_0 + p.thigh * t.c2 * t.c2 + p.i3 * t.c23 * t.c23 + p.m3 * a3 * a3,
        m12: p.l1 * (p.m2lc2 * t.s2 + p.m3 * b3),
        m13: p.m3l1lc3 * t.s23,
        m22: p.m22_0 + p.knee2 * t.c3,
        m23: p.m33 + p.knee * t.c3,
        m33: p.m33,
        d2_11: -two * (p.thigh * t.c2 * t.s2 + p.i3 * t.c23 * t.s23 + p.m3 * a3 * b3),
        d2_12: p.l1 * (p.m2lc2 * t.c2 + p.m3 * a3),
        d23_13: p.m3l1lc3 * t.c23,
        d3_11: -two * (p.i3 * t.c23 * t.s23 + p.m3lc3 * a3 * t.s23),
        d3_23: -p.knee * t.s3,
    }
}

/// C(q, q̇) q̇ = Ṁ q̇ − ½ ∂(q̇ᵀ M q̇)/∂q, with the zero partials left out.
#[inline(always)]
pub fn bias<T: Real>(d: &Terms<T>, [w1, w2, w3]: [T; 3]) -> [T; 3] {
    let half = T::splat(0.5);
    [
        (d.d2_11 * w2 + d.d3_11 * w3) * w1
            + (d.d2_12 * w2 + d.d23_13 * w3) * w2
            + d.d23_13 * (w2 + w3) * w3,
        d.d3_23 * (T::splat(2.0) * w2 + w3) * w3 - half * d.d2_11 * w1 * w1,
        -(half * d.d3_11 * w1 * w1 + d.d3_23 * w2 * w2),
    ]
}

/// The gravity torque G(q) = ∂U/∂q = −Σ mᵢ Jcᵢᵀ g.
///
/// [`arm_jacobian_of`] is linear in its three lengths, so the mass-weighted
/// sum of the three COM Jacobians is one Jacobian of the mass-weighted lengths.
#[inline(always)]
pub fn gravity_of<T: Real>(p: &Params<T>, t: &Trig<T>) -> [T; 3] {
    let j = arm_jacobian_of(p.g_offset, p.g_thigh, p.g_shank, t);
    let [gx, gy, gz] = p.gravity;
    let column = |c: usize| -(j[0][c] * gx + j[1][c] * gy + j[2][c] * gz);
    [column(0), column(1), column(2)]
}

/// q̈ = M⁻¹ (τ − C q̇ − G) in every lane, and where M was positive definite.
///
/// M = L D Lᵀ with a unit lower triangular L: one reciprocal per pivot; M is
/// positive definite exactly when the three pivots are positive.
#[inline(always)]
pub fn forward_dynamics_of<T: Real>(
    p: &Params<T>,
    q: [T; 3],
    qd: [T; 3],
    tau: [T; 3],
) -> ([T; 3], T::Mask) {
    let t = Trig::of(q);
    let m = terms(p, &t);
    let c = bias(&m, qd);
    let g = gravity_of(p, &t);
    // Written out, not `map`ped: a closure call would leave the vector registers.
    let rhs = [
        tau[0] - c[0] - g[0],
        tau[1] - c[1] - g[1],
        tau[2] - c[2] - g[2],
    ];
    let one = T::splat(1.0);
    let d1 = m.m11;
    let r1 = one / d1;
    let (l21, l31) = (m.m12 * r1, m.m13 * r1);
    let d2 = m.m22 - l21 * m.m12;
    let e32 = m.m23 - l31 * m.m12;
    let r2 = one / d2;
    let l32 = e32 * r2;
    let d3 = m.m33 - l31 * m.m13 - l32 * e32;
    let r3 = one / d3;
    let zero = T::splat(0.0);
    let definite = d1.gt(zero) & d2.gt(zero) & d3.gt(zero);
    let y2 = rhs[1] - l21 * rhs[0];
    let y3 = rhs[2] - l31 * rhs[0] - l32 * y2;
    let x3 = y3 * r3;
    let x2 = y2 * r2 - l32 * x3;
    let x1 = rhs[0] * r1 - l21 * x2 - l31 * x3;
    ([x1, x2, x3], definite)
}

/// Why a run stops when M is not positive definite.
pub const NOT_DEFINITE: Error = Error::Diverged("the mass matrix is not positive definite");

fn arr(v: &Vec3) -> [f64; 3] {
    [v.x, v.y, v.z]
}

/// M(q), ∂M/∂θ2 and ∂M/∂θ3 at one configuration, as matrices.
#[derive(Clone, Copy, Debug)]
pub struct MassTerms {
    pub m: Mat3,
    pub dm_dq2: Mat3,
    pub dm_dq3: Mat3,
}

/// The mass matrix and its partials as matrices, for the Christoffel symbols.
pub fn mass_terms(leg: &Leg, t: &Trig) -> MassTerms {
    let d = terms(&Params::of(leg), t);
    MassTerms {
        m: Mat3::new(
            d.m11, d.m12, d.m13, d.m12, d.m22, d.m23, d.m13, d.m23, d.m33,
        ),
        dm_dq2: Mat3::new(
            d.d2_11, d.d2_12, d.d23_13, d.d2_12, 0.0, 0.0, d.d23_13, 0.0, 0.0,
        ),
        dm_dq3: Mat3::new(
            d.d3_11,
            d.d23_13,
            d.d23_13,
            d.d23_13,
            2.0 * d.d3_23,
            d.d3_23,
            d.d23_13,
            d.d3_23,
            0.0,
        ),
    }
}

/// The mass matrix M(q).
pub fn mass_matrix(leg: &Leg, q: &Vec3) -> Mat3 {
    mass_terms(leg, &Trig::new(q)).m
}

/// C(q, q̇) q̇.
pub fn coriolis(leg: &Leg, q: &Vec3, qd: &Vec3) -> Vec3 {
    bias(&terms(&Params::of(leg), &Trig::new(q)), arr(qd)).into()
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

/// G(q).
pub fn gravity(leg: &Leg, q: &Vec3) -> Vec3 {
    gravity_of(&Params::of(leg), &Trig::new(q)).into()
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
    forward_dynamics_with(&Params::of(leg), q, qd, tau)
}

/// [`forward_dynamics`] with the leg's [`Params`] computed already.
#[inline]
pub fn forward_dynamics_with(p: &Params, q: &Vec3, qd: &Vec3, tau: &Vec3) -> Result<Vec3, Error> {
    match forward_dynamics_of(p, arr(q), arr(qd), arr(tau)) {
        (qdd, true) => Ok(qdd.into()),
        (_, false) => Err(NOT_DEFINITE),
    }
}

/// τ = M q̈ + C q̇ + G: the inverse dynamics, with the given model.
pub fn inverse_dynamics(leg: &Leg, q: &Vec3, qd: &Vec3, qdd: &Vec3) -> Vec3 {
    let p = Params::of(leg);
    let t = Trig::new(q);
    let m = terms(&p, &t);
    let c = bias(&m, arr(qd));
    let g = gravity_of(&p, &t);
    let [a1, a2, a3] = arr(qdd);
    Vec3::new(
        m.m11 * a1 + m.m12 * a2 + m.m13 * a3 + c[0] + g[0],
        m.m12 * a1 + m.m22 * a2 + m.m23 * a3 + c[1] + g[1],
        m.m13 * a1 + m.m23 * a2 + m.m33 * a3 + c[2] + g[2],
    )
}
