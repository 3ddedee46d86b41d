//! Each control law against its equation on hand-computed cases, and SMC's tracking.

use std::f64::consts::FRAC_PI_2;

use nalgebra::{Matrix2, Vector2};
use quadleg_core::config::{AtjConfig, Config, PathConfig, SmcConfig, TjConfig};
use quadleg_core::control::reference_model::{ReferenceModel, discretise};
use quadleg_core::control::{AdaptiveGains, Atj, Controller, Smc, Tj};
use quadleg_core::path::Path;
use quadleg_core::{ClosedLoop, ControllerKind};
use quadleg_leg::dynamics::{inverse_dynamics, mass_matrix};
use quadleg_leg::kinematics::{fk, ik};
use quadleg_leg::{Leg, Vec3};

fn close(a: &Vec3, b: &Vec3, tol: f64) -> bool {
    (a - b).abs().max() <= tol
}

/// The leg stretched straight along −z0 (q = (0, −π/2, 0)), where J is easy by hand:
/// J = [[−l1, l2 + l3, l3], [0, 0, 0], [0, 0, 0]].
fn straight() -> Vec3 {
    Vec3::new(0.0, -FRAC_PI_2, 0.0)
}

fn path_starting_at(start: Vec3) -> Path {
    Path::new(&PathConfig {
        start,
        ..PathConfig::default()
    })
}

#[test]
fn tj_law_on_a_hand_computed_case() {
    let leg = Leg::default();
    // p = FK(straight) = (0, l1, −(l2 + l3)) = (0, 0.12, −0.72); the path starts 10 mm above.
    let p = fk(&leg, &straight());
    assert!(close(&p, &Vec3::new(0.0, 0.12, -0.72), 1e-15));
    let mut tj = Tj::new(
        leg,
        path_starting_at(Vec3::new(0.01, 0.12, -0.72)),
        TjConfig::default(),
    );
    // e = (0.01, 0, 0), ė = 0 at t = 0 with the leg at rest: τ = Jᵀ K_p e = 7 · (−0.12, 0.72, 0.36).
    let cmd = tj.step(0.0, &straight(), &Vec3::zeros()).unwrap();
    assert!(
        close(&cmd.tau, &Vec3::new(-0.84, 5.04, 2.52), 1e-12),
        "{}",
        cmd.tau
    );
    // A joint rate adds K_d ė with ė = −J q̇: q̇ = (0, 1, 0) gives ṗ = (0.72, 0, 0).
    let cmd = tj
        .step(0.0, &straight(), &Vec3::new(0.0, 1.0, 0.0))
        .unwrap();
    let expected = Vec3::new(-0.12, 0.72, 0.36) * (700.0 * 0.01 - 7.0 * 0.72);
    assert!(
        close(&cmd.tau, &expected, 1e-12),
        "{} vs {expected}",
        cmd.tau
    );
    assert_eq!((cmd.kp, cmd.kd), (Vec3::repeat(700.0), Vec3::repeat(7.0)));
}

#[test]
fn atj_gain_update_on_a_hand_computed_case() {
    let cfg = AtjConfig::default();
    let mut gains = AdaptiveGains {
        kp_integral: cfg.kp_init,
        kd_integral: cfg.kd_init,
    };
    let (e, ed, t) = (Vec3::new(0.01, 0.0, -0.02), Vec3::new(0.1, 0.0, 0.0), 1e-3);
    let (kp, kd) = gains.update(&cfg, &e, &ed, t);
    // K_PI,x = (20000·1e-4·1e-3 + 700)/(1 + 0.04e-3); K_p,x = 20000·1e-4 + K_PI,x.
    let kpi_x = (20000.0 * 1e-4 * 1e-3 + 700.0) / (1.0 + 0.04e-3);
    let kpi_z = (40000.0 * 4e-4 * 1e-3 + 700.0) / (1.0 + 0.04e-3);
    let kpi_y = 700.0 / (1.0 + 0.04e-3);
    assert!(
        close(&kp, &Vec3::new(2.0 + kpi_x, kpi_y, 16.0 + kpi_z), 1e-10),
        "{kp}"
    );
    let kdi_x = (300.0 * 0.01 * 1e-3 + 7.0) / (1.0 + 0.04e-3);
    let kdi = 7.0 / (1.0 + 0.04e-3);
    assert!(close(&kd, &Vec3::new(3.0 + kdi_x, kdi, kdi), 1e-12), "{kd}");
}

#[test]
fn atj_recursion_equals_eq24() {
    // Eq. 24 as printed: K(t) = eᵀΓe·Δt/(1 + δΔt) + K(t − Δt)/(1 + δΔt), per axis.
    let cfg = AtjConfig::default();
    let mut gains = AdaptiveGains {
        kp_integral: cfg.kp_init,
        kd_integral: cfg.kd_init,
    };
    let (mut kpi, mut kdi) = (cfg.kp_init, cfg.kd_init);
    let dt = 1e-3;
    for k in 0..2000 {
        let x = f64::from(k) * dt;
        let e = Vec3::new(0.01 * (3.0 * x).sin(), -0.004 * x, 0.02 * (-x).exp());
        let ed = Vec3::new(0.03 * (3.0 * x).cos(), -0.004, -0.02 * (-x).exp());
        for i in 0..3 {
            kpi[i] = e[i] * cfg.gamma_pi[i] * e[i] * (dt / (1.0 + cfg.delta_p * dt))
                + kpi[i] * (1.0 / (1.0 + cfg.delta_p * dt));
            kdi[i] = ed[i] * cfg.gamma_di[i] * ed[i] * (dt / (1.0 + cfg.delta_d * dt))
                + kdi[i] * (1.0 / (1.0 + cfg.delta_d * dt));
        }
        let (kp, kd) = gains.update(&cfg, &e, &ed, dt);
        assert!(
            close(&gains.kp_integral, &kpi, 1e-9) && close(&gains.kd_integral, &kdi, 1e-11),
            "tick {k}"
        );
        assert!(close(
            &kp,
            &(cfg.gamma_pp.component_mul(&e.component_mul(&e)) + kpi),
            1e-9
        ));
        assert!(close(
            &kd,
            &(cfg.gamma_dp.component_mul(&ed.component_mul(&ed)) + kdi),
            1e-11
        ));
    }
}

#[test]
fn reference_model_is_the_exact_zoh_discretisation() {
    // For a held unit step, the discrete samples equal the continuous step response.
    let (wn, zeta, t) = (100.0, 0.9, 1e-3);
    let mut model = ReferenceModel::at_rest(wn, zeta, t, Vec3::zeros());
    let wd = wn * (1.0 - zeta * zeta).sqrt();
    for k in 1..=200 {
        model.advance(&Vec3::new(1.0, -2.0, 0.0));
        let tk = f64::from(k) * t;
        let decay = (-zeta * wn * tk).exp();
        let x = 1.0 - decay * ((wd * tk).cos() + zeta * wn / wd * (wd * tk).sin());
        let v = decay * wn * wn / wd * (wd * tk).sin();
        assert!((model.position.x - x).abs() < 1e-12, "k = {k}");
        assert!((model.velocity.x - v).abs() < 1e-9, "k = {k}");
        assert!((model.position.y + 2.0 * x).abs() < 1e-12);
        assert_eq!(model.position.z, 0.0);
    }
    // Γ = A⁻¹(Φ − I)B, checked with the inverse the code avoids.
    let (phi, gamma) = discretise(wn, zeta, t);
    let a = Matrix2::new(0.0, 1.0, -wn * wn, -2.0 * zeta * wn);
    let b = Vector2::new(0.0, wn * wn);
    let direct = a.try_inverse().unwrap() * (phi - Matrix2::identity()) * b;
    assert!((gamma - direct).abs().max() < 1e-12);
}

#[test]
fn atj_errors_are_taken_against_the_reference_model() {
    let leg = Leg::default();
    let q = ik(&leg, &Vec3::new(-0.63, 0.124, -0.112)).unwrap();
    let mut atj = Atj::new(
        leg,
        Path::new(&PathConfig::default()),
        AtjConfig::default(),
        1e-3,
    );
    // The reference starts at the measured foot, so the first error and torque vanish
    // although the path starts 20 mm away.
    let first = atj.step(0.0, &q, &Vec3::zeros()).unwrap();
    assert!(first.tau.norm() < 1e-12, "{}", first.tau);
    let reference = atj.reference.expect("started on the first tick");
    // It started at the measured foot at rest and took one step towards p_d(0).
    let foot = fk(&leg, &q);
    let (phi, gamma) = discretise(100.0, 0.9, 1e-3);
    let target = Path::new(&PathConfig::default()).eval(0.0).p;
    for i in 0..3 {
        let x = phi * Vector2::new(foot[i], 0.0) + gamma * target[i];
        assert!(
            (reference.position[i] - x.x).abs() < 1e-15
                && (reference.velocity[i] - x.y).abs() < 1e-12
        );
    }
    // After one tick it has moved towards p_d(0).
    let second = atj.step(1e-3, &q, &Vec3::zeros()).unwrap();
    assert!(second.tau.norm() > 0.0);
}

#[test]
fn smc_law_matches_eq8() {
    let leg = Leg::default();
    let smc = Smc::new(leg, Path::new(&PathConfig::default()), SmcConfig::default());
    let q_d = ik(&leg, &Vec3::new(-0.65, 0.12, -0.10)).unwrap();
    let reference = smc.joint_reference(0.7, &q_d).unwrap();
    // On the surface (q = q_d, q̇ = q̇_d), τ is the nominal inverse dynamics of q̈_d.
    let on = smc.law(&reference, &reference.q, &reference.qd);
    let id = inverse_dynamics(&leg, &reference.q, &reference.qd, &reference.qdd);
    assert!(close(&on, &id, 1e-12));
    // 0.01 rad off in θ1 only: s = λ q̃ = (0.1, 0, 0), so τ gains −M(q)·(K tanh(0.1/0.05), 0, 0).
    let q = reference.q + Vec3::new(0.01, 0.0, 0.0);
    let off = smc.law(&reference, &q, &reference.qd);
    let expected = inverse_dynamics(&leg, &q, &reference.qd, &reference.qdd)
        - mass_matrix(&leg, &q) * Vec3::new(10.0 * 2.0f64.tanh(), 0.0, 0.0);
    assert!(close(&off, &expected, 1e-12), "{off} vs {expected}");
}

#[test]
fn smc_reference_derivatives_match_the_path() {
    // q̇_d and q̈_d are the time derivatives of q_d(t) = IK(p_d(t)).
    let leg = Leg::default();
    let smc = Smc::new(leg, Path::new(&PathConfig::default()), SmcConfig::default());
    let start = ik(&leg, &PathConfig::default().start).unwrap();
    for t in [0.3, 1.0, 1.7, 2.6] {
        let h = 1e-5;
        let (a, b, c) = (
            smc.joint_reference(t - h, &start).unwrap(),
            smc.joint_reference(t, &start).unwrap(),
            smc.joint_reference(t + h, &start).unwrap(),
        );
        let (qa, qc) = (
            quadleg_leg::kinematics::unwrap_to(&a.q, &b.q),
            quadleg_leg::kinematics::unwrap_to(&c.q, &b.q),
        );
        assert!(
            close(&b.qd, &((qc - qa) / (2.0 * h)), 1e-7),
            "q̇_d at t = {t}"
        );
        assert!(
            close(&b.qdd, &((c.qd - a.qd) / (2.0 * h)), 1e-5),
            "q̈_d at t = {t}"
        );
    }
}

/// The worst tracking error of SMC on the nominal leg from zero initial error.
fn smc_worst_error(control_period: f64) -> f64 {
    let config = Config {
        initial_deviation: Vec3::zeros(),
        control_period,
        ..Config::default()
    };
    let mut sim = ClosedLoop::new(&config, ControllerKind::SMC).unwrap();
    let mut worst: f64 = 0.0;
    for _ in 0..config.ticks() {
        worst = worst.max(sim.tick().unwrap().e.norm());
    }
    worst.max(sim.sample.e.norm())
}

#[test]
fn smc_with_a_perfect_model_and_no_initial_error_tracks_within_a_micrometre() {
    // With M̂ = M, Ĉ = C, Ĝ = G the only error left is the zero-order hold: τ is held
    // for T while the reference moves on, so the error is first order in T. At the
    // default T = 1 ms it peaks at about 1.6 µm (docs/study.md); at T = 0.5 ms it is
    // inside 1 µm, and halving T again halves it, which rules out any model mismatch.
    let (half, quarter) = (smc_worst_error(5e-4), smc_worst_error(2.5e-4));
    assert!(half < 1e-6, "max |e| = {half:e} m at T = 0.5 ms");
    let order = (half / quarter).log2();
    assert!(
        (0.9..1.1).contains(&order),
        "error order in T: {order} ({half:e} → {quarter:e})"
    );
    let default = smc_worst_error(1e-3);
    assert!(default < 2e-6, "max |e| = {default:e} m at T = 1 ms");
}

#[test]
fn smc_keeps_the_nominal_model_under_mass_uncertainty() {
    let mut config = Config::default();
    config.plant.mass_uncertainty = 0.25;
    let sim = ClosedLoop::new(&config, ControllerKind::SMC).unwrap();
    let quadleg_core::AnyController::Smc(smc) = &sim.controller else {
        panic!("an SMC controller")
    };
    assert_eq!(smc.leg, Leg::default());
    assert!((sim.port.leg.links[1].mass - 0.3 * 1.25).abs() < 1e-15);
}

#[test]
fn tj_and_atj_track_the_nominal_path() {
    // A sanity bound, not a tuned one: the foot stays within 2 cm of the path after 0.2 s.
    for kind in [ControllerKind::TJ, ControllerKind::ATJ, ControllerKind::SMC] {
        let config = Config::default();
        let mut sim = ClosedLoop::new(&config, kind).unwrap();
        for _ in 0..config.ticks() {
            sim.tick().unwrap();
        }
        let s = sim.metrics.summary();
        assert!(
            s.max_error_after_settle.max() < 0.02,
            "{kind}: {:?}",
            s.max_error_after_settle
        );
        assert!(s.energy > 0.0 && s.energy.is_finite());
    }
}

#[test]
fn controller_names_parse_and_unknown_ones_are_named() {
    assert_eq!(
        "atj".parse::<ControllerKind>().unwrap(),
        ControllerKind::ATJ
    );
    let err = "PID".parse::<ControllerKind>().unwrap_err().to_string();
    assert!(
        err.contains("unknown controller `PID`") && err.contains("SMC, TJ, ATJ"),
        "{err}"
    );
}
