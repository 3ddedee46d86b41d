//! ATJ's ideal reference model G(s) = ω_n² / (s² + 2ζω_n s + ω_n²) (paper eq. 25),
//! one per Cartesian axis, discretised exactly for a zero-order-hold input.

use nalgebra::{Matrix2, Matrix3, Vector2};
use quadleg_leg::Vec3;
use serde::{Deserialize, Serialize};

/// x_{k+1} = Φ x_k + Γ u_k for the state x = (position, velocity) of each axis.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ReferenceModel {
    pub phi: Matrix2<f64>,
    pub gamma: Vector2<f64>,
    /// Filtered position x′ of each axis.
    pub position: Vec3,
    /// Filtered velocity x′˙ of each axis.
    pub velocity: Vec3,
}

/// Φ = e^{AT} and Γ = A⁻¹(Φ − I)B, computed together as one exponential of the
/// augmented matrix [[A, B], [0, 0]]·T (Van Loan), which needs no inverse of A.
pub fn discretise(omega_n: f64, zeta: f64, period: f64) -> (Matrix2<f64>, Vector2<f64>) {
    let w2 = omega_n * omega_n;
    #[rustfmt::skip]
    let augmented = Matrix3::new(
        0.0, 1.0, 0.0,
        -w2, -2.0 * zeta * omega_n, w2,
        0.0, 0.0, 0.0,
    ) * period;
    let e = augmented.exp();
    (
        Matrix2::new(e[(0, 0)], e[(0, 1)], e[(1, 0)], e[(1, 1)]),
        Vector2::new(e[(0, 2)], e[(1, 2)]),
    )
}

impl ReferenceModel {
    /// At rest at `position`: the reference starts where the foot is (docs/model.md §4).
    pub fn at_rest(omega_n: f64, zeta: f64, period: f64, position: Vec3) -> Self {
        let (phi, gamma) = discretise(omega_n, zeta, period);
        Self {
            phi,
            gamma,
            position,
            velocity: Vec3::zeros(),
        }
    }

    /// Moves every axis one period ahead under the held input `target`.
    #[inline]
    pub fn advance(&mut self, target: &Vec3) {
        for i in 0..3 {
            let x = self.phi * Vector2::new(self.position[i], self.velocity[i])
                + self.gamma * target[i];
            self.position[i] = x.x;
            self.velocity[i] = x.y;
        }
    }
}
