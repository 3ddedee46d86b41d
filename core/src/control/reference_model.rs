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
    let e = expm(&augmented(omega_n, zeta, period));
    (
        Matrix2::new(e[(0, 0)], e[(0, 1)], e[(1, 0)], e[(1, 1)]),
        Vector2::new(e[(0, 2)], e[(1, 2)]),
    )
}

/// [[A, B], [0, 0]]·T for one axis: A = [[0, 1], [−ω_n², −2ζω_n]], B = [0, ω_n²].
fn augmented(omega_n: f64, zeta: f64, period: f64) -> Matrix3<f64> {
    let w2 = omega_n * omega_n;
    #[rustfmt::skip]
    let m = Matrix3::new(
        0.0, 1.0, 0.0,
        -w2, -2.0 * zeta * omega_n, w2,
        0.0, 0.0, 0.0,
    );
    m * period
}

/// e^A by scaling and squaring a Taylor series: A/2^s with ‖A/2^s‖₁ ≤ 1/2, its
/// series to the 18th power (the rest is below 2⁻¹⁹/19! ≈ 1.6e-23 of e^‖·‖, far
/// under an ulp), then squared s times. Only +, × and ÷, in a fixed order, so
/// every platform gets the same bits; nalgebra's Padé `exp` chooses its degree
/// and scale with the C library's `pow` and `log2`.
fn expm(a: &Matrix3<f64>) -> Matrix3<f64> {
    let norm = (0..3)
        .map(|j| a.column(j).iter().map(|x| x.abs()).sum::<f64>())
        .fold(0.0, f64::max);
    // An infinite or NaN entry (a huge ω_n) has no exponential to compute:
    // NaN, which the run then reports, rather than halving forever.
    if !norm.is_finite() {
        return Matrix3::from_element(f64::NAN);
    }
    // Halving is exact: the scaled matrix carries A's bits.
    let (mut scaled, mut squarings) = (*a, 0);
    let mut scaled_norm = norm;
    while scaled_norm > 0.5 {
        scaled *= 0.5;
        scaled_norm *= 0.5;
        squarings += 1;
    }
    let mut term = Matrix3::identity();
    let mut sum = term;
    for k in 1..=18 {
        term = term * scaled / k as f64;
        sum += term;
    }
    for _ in 0..squarings {
        sum = sum * sum;
    }
    sum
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

#[cfg(test)]
mod tests {
    use super::*;

    /// The closed form of an underdamped axis (ζ < 1) at a ZOH step of T.
    fn closed_form(omega_n: f64, zeta: f64, t: f64) -> (Matrix2<f64>, Vector2<f64>) {
        let wd = omega_n * (1.0 - zeta * zeta).sqrt();
        let (s, c) = (wd * t).sin_cos();
        let e = (-zeta * omega_n * t).exp();
        let k = zeta * omega_n / wd;
        let phi = Matrix2::new(
            e * (c + k * s),
            e * s / wd,
            -e * omega_n * omega_n * s / wd,
            e * (c - k * s),
        );
        let gamma = Vector2::new(1.0 - e * (c + k * s), e * omega_n * omega_n * s / wd);
        (phi, gamma)
    }

    #[test]
    fn the_series_gives_the_closed_form_and_nalgebras_pade() {
        for (omega_n, zeta, t) in [
            (30.0, 0.7, 0.001),
            (5.0, 0.2, 0.01),
            (80.0, 0.95, 0.02),
            (10.0, 0.5, 1.0),
        ] {
            let (phi, gamma) = discretise(omega_n, zeta, t);
            let (want_phi, want_gamma) = closed_form(omega_n, zeta, t);
            let scale = omega_n * omega_n;
            assert!(
                (phi - want_phi).abs().max() <= 1e-14 * scale,
                "{omega_n} {zeta} {t}"
            );
            assert!(
                (gamma - want_gamma).abs().max() <= 1e-14 * scale,
                "{omega_n} {zeta} {t}"
            );
            let a = augmented(omega_n, zeta, t);
            assert!((expm(&a) - a.exp()).abs().max() <= 1e-14 * scale);
        }
    }

    #[test]
    fn a_matrix_too_large_to_exponentiate_is_nan_not_a_hang() {
        let (phi, gamma) = discretise(1e200, 0.7, 0.001);
        assert!(phi.iter().chain(gamma.iter()).all(|x| x.is_nan()));
        let finite_but_huge = expm(&(Matrix3::identity() * 1e300));
        assert!(finite_but_huge[(0, 0)].is_infinite() || finite_but_huge[(0, 0)].is_nan());
    }

    #[test]
    fn a_zero_matrix_is_the_identity_and_a_scalar_is_exp() {
        assert_eq!(expm(&Matrix3::zeros()), Matrix3::identity());
        // Three squarings, each doubling the series' rounding: a few ulps.
        let e = expm(&(Matrix3::identity() * 3.0));
        assert!((e[(0, 0)] - 3f64.exp()).abs() <= 32.0 * f64::EPSILON * 3f64.exp());
        assert_eq!(e[(0, 1)], 0.0);
    }
}
