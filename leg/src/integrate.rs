//! The plant: classical RK4 under a zero-order-hold torque (docs/model.md §2).

use serde::{Deserialize, Serialize};

use crate::dynamics::forward_dynamics;
use crate::error::{Error, require_positive};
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

    fn is_finite(&self) -> bool {
        self.q.iter().chain(self.qd.iter()).all(|x| x.is_finite())
    }
}

/// One classical RK4 step of length `h` with the torque held.
#[inline]
pub fn rk4_step(leg: &Leg, s: &State, tau: &Vec3, h: f64) -> Result<State, Error> {
    let f = |q: &Vec3, qd: &Vec3| forward_dynamics(leg, q, qd, tau);
    let a1 = f(&s.q, &s.qd)?;
    let (q2, v2) = (s.q + s.qd * (h / 2.0), s.qd + a1 * (h / 2.0));
    let a2 = f(&q2, &v2)?;
    let (q3, v3) = (s.q + v2 * (h / 2.0), s.qd + a2 * (h / 2.0));
    let a3 = f(&q3, &v3)?;
    let (q4, v4) = (s.q + v3 * h, s.qd + a3 * h);
    let a4 = f(&q4, &v4)?;
    let next = State {
        q: s.q + (s.qd + v2 * 2.0 + v3 * 2.0 + v4) * (h / 6.0),
        qd: s.qd + (a1 + a2 * 2.0 + a3 * 2.0 + a4) * (h / 6.0),
    };
    if next.is_finite() {
        Ok(next)
    } else {
        Err(Error::Diverged("the joint state became non-finite"))
    }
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
        require_positive("control period", period)?;
        if !tau.iter().all(|x| x.is_finite()) {
            return Err(Error::InvalidParameter {
                name: "tau".into(),
                value: tau.iter().copied().find(|x| !x.is_finite()).unwrap_or(0.0),
                reason: "the torque must be finite",
            });
        }
        let h = period / f64::from(self.substeps);
        let mut s = self.state;
        for _ in 0..self.substeps {
            s = rk4_step(&self.leg, &s, tau, h)?;
        }
        self.state = s;
        Ok(s)
    }
}
