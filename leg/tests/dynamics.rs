//! Properties every correct rigid-body model has (docs/model.md §1), checked on the closed form.

use std::f64::consts::FRAC_PI_2;

use nalgebra::{Isometry3, Matrix3, Point3, Rotation3, Translation3, Vector3};
use proptest::prelude::*;
use quadleg_leg::dynamics::{
    coriolis, coriolis_matrix, forward_dynamics, gravity, inverse_dynamics, kinetic_energy,
    mass_matrix, potential_energy,
};
use quadleg_leg::integrate::rk4_step;
use quadleg_leg::kinematics::fk;
use quadleg_leg::{Leg, Mat3, State, Vec3};

/// The bodies exactly as docs/model.md builds them, frame by frame, with no closed form.
struct Bodies {
    frames: [Isometry3<f64>; 3],
    foot: Point3<f64>,
}

fn bodies(leg: &Leg, q: &Vec3) -> Bodies {
    let rz = |a: f64| {
        Isometry3::from_parts(
            Translation3::identity(),
            Rotation3::from_axis_angle(&Vector3::z_axis(), a).into(),
        )
    };
    let rx = |a: f64| {
        Isometry3::from_parts(
            Translation3::identity(),
            Rotation3::from_axis_angle(&Vector3::x_axis(), a).into(),
        )
    };
    let tx = |d: f64| Isometry3::translation(d, 0.0, 0.0);
    let tz = |d: f64| Isometry3::translation(0.0, 0.0, d);
    let f1 = rz(q.x);
    let f2 = f1 * rx(FRAC_PI_2) * tz(-leg.l1()) * rz(q.y);
    let f3 = f2 * tx(leg.l2()) * rz(q.z);
    let foot = f3 * Point3::new(leg.l3(), 0.0, 0.0);
    Bodies {
        frames: [f1, f2, f3],
        foot,
    }
}

/// Each link's COM in its own frame, and its body-frame inertia tensor.
fn link_body(leg: &Leg, i: usize) -> (Point3<f64>, Matrix3<f64>) {
    let link = leg.links[i];
    match i {
        0 => (
            Point3::new(0.0, link.com, 0.0),
            Matrix3::from_diagonal(&Vector3::new(link.inertia, 0.0, link.inertia)),
        ),
        _ => (
            Point3::new(link.com, 0.0, 0.0),
            Matrix3::from_diagonal(&Vector3::new(0.0, link.inertia, link.inertia)),
        ),
    }
}

/// Σ ½ m |v_c|² + ½ ωᵀ I ω, with velocities from finite differences of the frames.
fn kinetic_energy_from_links(leg: &Leg, q: &Vec3, qd: &Vec3) -> f64 {
    let h = 1e-6;
    let (ahead, behind, here) = (
        bodies(leg, &(q + qd * h)),
        bodies(leg, &(q - qd * h)),
        bodies(leg, q),
    );
    (0..3)
        .map(|i| {
            let (com, inertia) = link_body(leg, i);
            let v = (ahead.frames[i] * com - behind.frames[i] * com) / (2.0 * h);
            let r = here.frames[i].rotation.to_rotation_matrix().into_inner();
            let r_dot = (ahead.frames[i].rotation.to_rotation_matrix().into_inner()
                - behind.frames[i].rotation.to_rotation_matrix().into_inner())
                / (2.0 * h);
            let w_hat = r_dot * r.transpose();
            let w = Vector3::new(w_hat[(2, 1)], w_hat[(0, 2)], w_hat[(1, 0)]);
            let inertia_world = r * inertia * r.transpose();
            0.5 * leg.links[i].mass * v.norm_squared() + 0.5 * w.dot(&(inertia_world * w))
        })
        .sum()
}

fn angles() -> impl Strategy<Value = Vec3> {
    (-3.0..3.0f64, -4.0..4.0f64, -3.0..3.0f64).prop_map(|(a, b, c)| Vec3::new(a, b, c))
}

fn rates() -> impl Strategy<Value = Vec3> {
    (-5.0..5.0f64, -5.0..5.0f64, -5.0..5.0f64).prop_map(|(a, b, c)| Vec3::new(a, b, c))
}

/// A leg with different, random-ish parameters, so no property holds by a coincidence of Table I.
fn odd_leg() -> Leg {
    let mut leg = Leg::default();
    leg.links[0].mass = 0.23;
    leg.links[1].com = 0.11;
    leg.links[2].inertia = 2.7e-3;
    leg.gravity = Vec3::new(-9.81, 1.3, -0.7);
    leg
}

proptest! {
    #[test]
    fn frames_reproduce_eq1(q in angles()) {
        let leg = Leg::default();
        let err = (bodies(&leg, &q).foot.coords - fk(&leg, &q)).norm();
        prop_assert!(err < 1e-14, "frames and eq. 1 differ by {err:e}");
    }

    #[test]
    fn mass_matrix_is_symmetric_positive_definite(q in angles()) {
        for leg in [Leg::default(), odd_leg()] {
            let m = mass_matrix(&leg, &q);
            prop_assert!((m - m.transpose()).abs().max() == 0.0);
            let eig = m.symmetric_eigenvalues();
            prop_assert!(eig.min() > 0.0, "eigenvalues {eig:?}");
        }
    }

    #[test]
    fn kinetic_energy_equals_the_sum_over_links(q in angles(), qd in rates()) {
        for leg in [Leg::default(), odd_leg()] {
            let closed = kinetic_energy(&leg, &q, &qd);
            let links = kinetic_energy_from_links(&leg, &q, &qd);
            prop_assert!((closed - links).abs() < 1e-8 * (1.0 + links), "{closed} vs {links}");
        }
    }

    #[test]
    fn m_dot_minus_two_c_is_skew_symmetric(q in angles(), qd in rates()) {
        let leg = odd_leg();
        let h = 1e-6;
        let m_dot = (mass_matrix(&leg, &(q + qd * h)) - mass_matrix(&leg, &(q - qd * h))) / (2.0 * h);
        let n = m_dot - 2.0 * coriolis_matrix(&leg, &q, &qd);
        prop_assert!((n + n.transpose()).abs().max() < 1e-7, "N + Nᵀ = {}", n + n.transpose());
    }

    #[test]
    fn coriolis_matrix_times_rate_is_the_bias(q in angles(), qd in rates()) {
        let leg = odd_leg();
        let err = (coriolis_matrix(&leg, &q, &qd) * qd - coriolis(&leg, &q, &qd)).abs().max();
        prop_assert!(err < 1e-12);
    }

    #[test]
    fn gravity_is_the_gradient_of_potential_energy(q in angles()) {
        for leg in [Leg::default(), odd_leg()] {
            let h = 1e-6;
            let grad = Vec3::from_fn(|i, _| {
                let mut dq = Vec3::zeros();
                dq[i] = h;
                (potential_energy(&leg, &(q + dq)) - potential_energy(&leg, &(q - dq))) / (2.0 * h)
            });
            let err = (gravity(&leg, &q) - grad).abs().max();
            prop_assert!(err < 1e-8, "G − ∂U/∂q = {err:e}");
        }
    }

    #[test]
    fn euler_lagrange_residual_vanishes(q in angles(), qd in rates(), tau in rates()) {
        // d/dt ∂T/∂q̇ − ∂T/∂q + ∂U/∂q = τ along the forward-dynamics solution,
        // with every derivative of the Lagrangian taken numerically.
        let leg = odd_leg();
        let qdd = forward_dynamics(&leg, &q, &qd, &tau).unwrap();
        let h = 1e-5;
        let momentum = |q: &Vec3, qd: &Vec3| mass_matrix(&leg, q) * qd;
        let dp_dt = (momentum(&(q + qd * h + qdd * (h * h / 2.0)), &(qd + qdd * h))
            - momentum(&(q - qd * h + qdd * (h * h / 2.0)), &(qd - qdd * h)))
            / (2.0 * h);
        let dt_dq = Vec3::from_fn(|i, _| {
            let mut dq = Vec3::zeros();
            dq[i] = h;
            (kinetic_energy(&leg, &(q + dq), &qd) - kinetic_energy(&leg, &(q - dq), &qd)) / (2.0 * h)
        });
        let residual = dp_dt - dt_dq + gravity(&leg, &q) - tau;
        prop_assert!(residual.abs().max() < 1e-5 * (1.0 + tau.abs().max()), "residual {residual}");
    }

    #[test]
    fn inverse_dynamics_inverts_forward_dynamics(q in angles(), qd in rates(), tau in rates()) {
        let leg = odd_leg();
        let qdd = forward_dynamics(&leg, &q, &qd, &tau).unwrap();
        let err = (inverse_dynamics(&leg, &q, &qd, &qdd) - tau).abs().max();
        prop_assert!(err < 1e-10);
    }
}

fn total_energy(leg: &Leg, s: &State) -> f64 {
    kinetic_energy(leg, &s.q, &s.qd) + potential_energy(leg, &s.q)
}

fn passive_run(leg: &Leg, start: State, h: f64, duration: f64) -> (State, f64) {
    let e0 = total_energy(leg, &start);
    let mut s = start;
    let mut drift: f64 = 0.0;
    for _ in 0..(duration / h).round() as usize {
        s = rk4_step(leg, &s, &Vec3::zeros(), h).unwrap();
        drift = drift.max((total_energy(leg, &s) - e0).abs());
    }
    (s, drift)
}

#[test]
fn passive_leg_conserves_energy_to_fourth_order() {
    let leg = Leg::default();
    let start = State {
        q: Vec3::new(0.4, -2.6, 1.1),
        qd: Vec3::new(1.0, -2.0, 3.0),
    };
    let scale = total_energy(&leg, &start)
        .abs()
        .max(kinetic_energy(&leg, &start.q, &start.qd));
    let (_, drift_coarse) = passive_run(&leg, start, 1e-3, 2.0);
    let (_, drift_fine) = passive_run(&leg, start, 5e-4, 2.0);
    assert!(
        drift_coarse / scale < 1e-6,
        "relative energy drift {:e} at h = 1 ms",
        drift_coarse / scale
    );
    // Halving h must cut the drift by about 2⁴ = 16 (RK4 is not symplectic, so drift ∝ h⁴).
    let ratio = drift_coarse / drift_fine;
    assert!(
        (10.0..24.0).contains(&ratio),
        "drift ratio {ratio} for h → h/2"
    );
}

#[test]
fn rk4_converges_at_fourth_order() {
    let leg = Leg::default();
    let start = State {
        q: Vec3::new(0.2, -2.9, 0.9),
        qd: Vec3::new(-1.0, 2.0, -1.5),
    };
    let tau = Vec3::new(0.05, -0.3, 0.2);
    let run = |n: usize| {
        let h = 0.4 / n as f64;
        (0..n).fold(start, |s, _| rk4_step(&leg, &s, &tau, h).unwrap())
    };
    let reference = run(6400);
    let error = |n: usize| {
        let s = run(n);
        ((s.q - reference.q).norm_squared() + (s.qd - reference.qd).norm_squared()).sqrt()
    };
    let (e1, e2, e3) = (error(50), error(100), error(200));
    let order1 = (e1 / e2).log2();
    let order2 = (e2 / e3).log2();
    assert!(
        (3.6..4.4).contains(&order1) && (3.6..4.4).contains(&order2),
        "observed orders {order1}, {order2}"
    );
}

#[test]
fn mass_uncertainty_scales_m_and_g_but_not_geometry() {
    let leg = Leg::default();
    let heavy = leg.with_mass_uncertainty(0.25).unwrap();
    let q = Vec3::new(0.1, -3.0, 0.8);
    let m: Mat3 = mass_matrix(&leg, &q);
    assert!((mass_matrix(&heavy, &q) - m * 1.25).abs().max() < 1e-15);
    assert!((gravity(&heavy, &q) - gravity(&leg, &q) * 1.25).abs().max() < 1e-14);
    assert_eq!(fk(&heavy, &q), fk(&leg, &q));
    assert!(leg.with_mass_uncertainty(-1.0).is_err());
    assert!(leg.with_mass_uncertainty(f64::NAN).is_err());
}
