//! The plant: classical RK4 under a zero-order-hold torque (docs/model.md §2).

use serde::{Deserialize, Serialize};

use crate::dynamics::{NOT_DEFINITE, Params, forward_dynamics_of};
use crate::error::{Error, require_positive};
use crate::lanes::Real;
use crate::{Leg, Vec3};

/// The leg's joint state (q, q̇).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct State {
    pub q: Vec3,
    pub qd: Vec3,
}

impl State {
    /// At rest in configuration `q`.
    pub fn at_rest(q: Vec3) -> Self {
        Self {
            q,
            qd: Vec3::zeros(),
        }
    }
}

/// One classical RK4 step of length `h` with the torque held.
#[inline]
pub fn rk4_step(leg: &Leg, s: &State, tau: &Vec3, h: f64) -> Result<State, Error> {
    rk4_step_with(&Params::of(leg), s, tau, h)
}

/// [`rk4_step`] with the leg's [`Params`] computed already.
#[inline]
pub fn rk4_step_with(p: &Params, s: &State, tau: &Vec3, h: f64) -> Result<State, Error> {
    let arr = |v: &Vec3| [v.x, v.y, v.z];
    match rk4_of(p, arr(&s.q), arr(&s.qd), arr(tau), h) {
        (_, _, Step::NotDefinite) => Err(NOT_DEFINITE),
        (_, _, Step::NotFinite) => Err(NOT_FINITE),
        (q, qd, Step::Ok) => Ok(State {
            q: q.into(),
            qd: qd.into(),
        }),
    }
}

/// Why a run stops when its state is no longer a number.
pub const NOT_FINITE: Error = Error::Diverged("the joint state became non-finite");

/// How one RK4 step of one lane ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Step {
    Ok,
    /// An evaluation of the dynamics met a mass matrix that is not positive definite.
    NotDefinite,
    /// The new state is NaN or infinite.
    NotFinite,
}

/// One RK4 step in every lane: the new (q, q̇), and per lane whether every
/// evaluation was definite and whether the result is finite.
///
/// Plain functions, not closures, all the way down: a closure may be left
/// out of line, and a call out of an AVX2 kernel costs more than the step.
#[inline(always)]
pub fn rk4_lanes<T: Real>(
    p: &Params<T>,
    q: [T; 3],
    qd: [T; 3],
    tau: [T; 3],
    h: T,
) -> ([T; 3], [T; 3], T::Mask, T::Mask) {
    let half = h / T::splat(2.0);
    let (a1, ok1) = forward_dynamics_of(p, q, qd, tau);
    let (q2, v2) = (axpy(q, qd, half), axpy(qd, a1, half));
    let (a2, ok2) = forward_dynamics_of(p, q2, v2, tau);
    let (q3, v3) = (axpy(q, v2, half), axpy(qd, a2, half));
    let (a3, ok3) = forward_dynamics_of(p, q3, v3, tau);
    let (q4, v4) = (axpy(q, v3, h), axpy(qd, a3, h));
    let (a4, ok4) = forward_dynamics_of(p, q4, v4, tau);
    let sixth = h / T::splat(6.0);
    let next_q = axpy(q, weighted(qd, v2, v3, v4), sixth);
    let next_qd = axpy(qd, weighted(a1, a2, a3, a4), sixth);
    let finite = next_q[0].finite()
        & next_q[1].finite()
        & next_q[2].finite()
        & next_qd[0].finite()
        & next_qd[1].finite()
        & next_qd[2].finite();
    (next_q, next_qd, ok1 & ok2 & ok3 & ok4, finite)
}

/// x + a·s.
#[inline(always)]
fn axpy<T: Real>(x: [T; 3], a: [T; 3], s: T) -> [T; 3] {
    [x[0] + a[0] * s, x[1] + a[1] * s, x[2] + a[2] * s]
}

/// k1 + 2 k2 + 2 k3 + k4, in that order.
#[inline(always)]
fn weighted<T: Real>(k1: [T; 3], k2: [T; 3], k3: [T; 3], k4: [T; 3]) -> [T; 3] {
    let two = T::splat(2.0);
    let sum = |i: usize| k1[i] + k2[i] * two + k3[i] * two + k4[i];
    [sum(0), sum(1), sum(2)]
}

/// [`rk4_lanes`] for one run.
#[inline]
fn rk4_of(
    p: &Params,
    q: [f64; 3],
    qd: [f64; 3],
    tau: [f64; 3],
    h: f64,
) -> ([f64; 3], [f64; 3], Step) {
    let (q, qd, definite, finite) = rk4_lanes(p, q, qd, tau, h);
    let step = if !definite {
        Step::NotDefinite
    } else if !finite {
        Step::NotFinite
    } else {
        Step::Ok
    };
    (q, qd, step)
}

/// How the plant integrates and how far it differs from the nominal leg.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PlantConfig {
    /// RK4 substeps per control period (`plant_substeps`).
    pub substeps: u32,
    /// Mass uncertainty u: the plant's masses and inertias are nominal × (1 + u).
    pub mass_uncertainty: f64,
}

impl PlantConfig {
    /// The most RK4 substeps per control period: it bounds the work of one tick.
    pub const MAX_SUBSTEPS: u32 = 100;
}

impl Default for PlantConfig {
    fn default() -> Self {
        Self {
            substeps: 10,
            mass_uncertainty: 0.0,
        }
    }
}

impl PlantConfig {
    pub fn validate(&self) -> Result<(), Error> {
        if !(1..=Self::MAX_SUBSTEPS).contains(&self.substeps) {
            return Err(Error::InvalidParameter {
                name: "plant.substeps".into(),
                value: f64::from(self.substeps),
                reason: "must lie in [1, 100]",
            });
        }
        // Leg::with_mass_uncertainty names a bad u.
        Leg::default()
            .with_mass_uncertainty(self.mass_uncertainty)
            .map(|_| ())
    }
}

/// The simulated leg: the true (possibly uncertain) parameters and the joint state.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Plant {
    /// The plant's own parameters, after mass uncertainty.
    pub leg: Leg,
    pub substeps: u32,
    pub state: State,
}

impl Plant {
    /// A plant of the `nominal` leg with `config`'s uncertainty, at rest in `q0`.
    pub fn new(nominal: &Leg, config: &PlantConfig, q0: Vec3) -> Result<Self, Error> {
        nominal.validate()?;
        config.validate()?;
        Ok(Self {
            leg: nominal.with_mass_uncertainty(config.mass_uncertainty)?,
            substeps: config.substeps,
            state: State::at_rest(q0),
        })
    }

    /// Holds `tau` for `period` seconds, in `substeps` RK4 steps of `period / substeps`.
    #[inline]
    pub fn advance(&mut self, tau: &Vec3, period: f64) -> Result<State, Error> {
        let h = self.substep(tau, period)?;
        let params = Params::of(&self.leg);
        let mut s = self.state;
        for _ in 0..self.substeps {
            s = rk4_step_with(&params, &s, tau, h)?;
        }
        self.state = s;
        Ok(s)
    }

    /// The RK4 step that holding `tau` for `period` takes, once both are
    /// checked: the batched plant checks each lane the same way.
    #[inline]
    pub fn substep(&self, tau: &Vec3, period: f64) -> Result<f64, Error> {
        require_positive("control period", period)?;
        if !tau.iter().all(|x| x.is_finite()) {
            return Err(Error::InvalidParameter {
                name: "tau".into(),
                value: tau.iter().copied().find(|x| !x.is_finite()).unwrap_or(0.0),
                reason: "the torque must be finite",
            });
        }
        Ok(period / f64::from(self.substeps))
    }
}
