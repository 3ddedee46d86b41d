//! The reference foot path: paper eq. 28's trapezoidal time law driving a semi-ellipse
//! (docs/model.md §3).

use std::f64::consts::PI;

use quadleg_leg::Vec3;
use serde::{Deserialize, Serialize};

use crate::config::PathConfig;

/// The desired foot position, velocity and acceleration at one instant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Reference {
    pub p: Vec3,
    pub v: Vec3,
    pub a: Vec3,
}

/// s(t), ṡ(t) and s̈(t) of paper eq. 28.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct TimeLaw {
    pub accel_time: f64,
    pub acceleration: f64,
    pub duration: f64,
}

impl TimeLaw {
    /// Cruise speed v = a·t_a.
    pub fn cruise_speed(&self) -> f64 {
        self.acceleration * self.accel_time
    }

    /// s_f = v·t_f − v²/a, the value of s at t_f.
    pub fn total(&self) -> f64 {
        let v = self.cruise_speed();
        v * self.duration - v * v / self.acceleration
    }

    /// (s, ṡ, s̈) at time t; before 0 the path waits at its start, from t_f on at
    /// its end.
    ///
    /// At a breakpoint (0, t_a, t_f − t_a, t_f) each value is right-continuous: it
    /// is the value of the interval that begins there, the one a zero-order-hold
    /// torque computed at that instant acts over (docs/model.md §3). So s̈(0) = a,
    /// s̈(t_a) = 0, s̈(t_f − t_a) = −a and s̈(t_f) = 0. s and ṡ are continuous, so
    /// only s̈ depends on the rule.
    pub fn eval(&self, t: f64) -> (f64, f64, f64) {
        let (a, ta, tf) = (self.acceleration, self.accel_time, self.duration);
        let v = self.cruise_speed();
        if t < 0.0 {
            (0.0, 0.0, 0.0)
        } else if t < ta {
            (0.5 * a * t * t, a * t, a)
        } else if t < tf - ta {
            (v * t - v * v / (2.0 * a), v, 0.0)
        } else if t < tf {
            let r = t - tf;
            (v * tf - v * v / a - 0.5 * a * r * r, -a * r, -a)
        } else {
            (self.total(), 0.0, 0.0)
        }
    }
}

/// The semi-elliptical step p_d(t) = p_start + H sin φ u_lift + (S/2)(1 + cos φ) u_step.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Path {
    pub time_law: TimeLaw,
    pub start: Vec3,
    /// Unit vectors: the configured directions, normalised.
    pub lift: Vec3,
    pub step: Vec3,
    pub height: f64,
    pub length: f64,
}

impl Path {
    /// Builds the path; `config` must have been validated (non-zero directions).
    pub fn new(config: &PathConfig) -> Self {
        Self {
            time_law: TimeLaw {
                accel_time: config.accel_time,
                acceleration: config.acceleration,
                duration: config.duration,
            },
            start: config.start,
            lift: config.lift_direction.normalize(),
            step: config.step_direction.normalize(),
            height: config.step_height,
            length: config.step_length,
        }
    }

    /// p_d, ṗ_d and p̈_d at time t, exact derivatives of the closed form.
    pub fn eval(&self, t: f64) -> Reference {
        let (s, sd, sdd) = self.time_law.eval(t);
        let sf = self.time_law.total();
        let phi = PI * (1.0 - s / sf);
        let phi_d = -PI * sd / sf;
        let phi_dd = -PI * sdd / sf;
        let (sin, cos) = quadleg_leg::math::sin_cos(phi);
        let (h, half) = (self.height, 0.5 * self.length);
        Reference {
            p: self.start + self.lift * (h * sin) + self.step * (half * (1.0 + cos)),
            v: self.lift * (h * cos * phi_d) - self.step * (half * sin * phi_d),
            a: self.lift * (h * (cos * phi_dd - sin * phi_d * phi_d))
                - self.step * (half * (sin * phi_dd + cos * phi_d * phi_d)),
        }
    }
}
