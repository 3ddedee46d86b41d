//! The reference path and the metrics, on signals with known answers.

use std::f64::consts::PI;

use quadleg_core::config::PathConfig;
use quadleg_core::metrics::Metrics;
use quadleg_core::path::{Path, TimeLaw};
use quadleg_leg::Vec3;

#[test]
fn time_law_matches_eq28() {
    let law = TimeLaw {
        accel_time: 0.5,
        acceleration: 0.1,
        duration: 3.0,
    };
    assert!((law.total() - 0.125).abs() < 1e-15);
    assert_eq!(law.eval(0.0), (0.0, 0.0, 0.1), "s̈(0) = a: right-continuous");
    assert_eq!(law.eval(-1e-9), (0.0, 0.0, 0.0), "before 0 the path waits");
    let (s, sd, sdd) = law.eval(0.25);
    assert!((s - 0.5 * 0.1 * 0.0625).abs() < 1e-15 && (sd - 0.025).abs() < 1e-15 && sdd == 0.1);
    let (s, sd, sdd) = law.eval(1.5);
    assert!((s - (0.05 * 1.5 - 0.0025 / 0.2)).abs() < 1e-15 && sd == 0.05 && sdd == 0.0);
    let (s, sd, _) = law.eval(3.0);
    assert!((s - 0.125).abs() < 1e-15 && sd.abs() < 1e-15);
    // Continuity of s and ṡ at the corners, and the derivatives by finite differences.
    for t in [0.5, 2.5, 0.13, 1.1, 2.77] {
        let h = 1e-7;
        let (a, b) = (law.eval(t - h), law.eval(t + h));
        assert!(
            (b.0 - a.0).abs() < 1e-7 && (b.1 - a.1).abs() < 1e-7,
            "t = {t}"
        );
        assert!(((b.0 - a.0) / (2.0 * h) - law.eval(t).1).abs() < 1e-6);
    }
}

/// docs/model.md §3: at each breakpoint the piecewise values are those of the interval
/// that begins there.
#[test]
fn the_time_law_is_right_continuous_at_its_four_breakpoints() {
    let law = TimeLaw {
        accel_time: 0.5,
        acceleration: 0.1,
        duration: 3.0,
    };
    let (a, v) = (0.1, 0.05);
    for (t, sd, sdd) in [(0.0, 0.0, a), (0.5, v, 0.0), (2.5, v, -a), (3.0, 0.0, 0.0)] {
        let (_, got_sd, got_sdd) = law.eval(t);
        assert_eq!(got_sdd, sdd, "s̈({t})");
        assert!((got_sd - sd).abs() < 1e-15, "ṡ({t}) = {got_sd}");
        // The value just after the breakpoint agrees; just before, s̈ is the old one.
        assert_eq!(law.eval(t + 1e-12).2, sdd, "s̈({t}+)");
    }
    assert_eq!(law.eval(0.5 - 1e-12).2, a);
    assert_eq!(law.eval(2.5 - 1e-12).2, 0.0);
    assert_eq!(law.eval(3.0 - 1e-12).2, -a);
    // The control grid hits all four exactly at the default T = 1 ms.
    for k in [0u32, 500, 2500, 3000] {
        let t = f64::from(k) * 1e-3;
        assert!([0.0, 0.5, 2.5, 3.0].contains(&t), "{t}");
    }
}

#[test]
fn path_is_the_semi_ellipse_with_exact_derivatives() {
    let path = Path::new(&PathConfig::default());
    let start = Vec3::new(-0.65, 0.12, -0.10);
    assert!((path.eval(0.0).p - start).norm() < 1e-15);
    assert!((path.eval(3.0).p - Vec3::new(-0.65, 0.12, 0.10)).norm() < 1e-12);
    // Halfway in s (t = 1.5 by symmetry), the foot is at the top: H above, S/2 forward.
    assert!((path.eval(1.5).p - Vec3::new(-0.55, 0.12, 0.0)).norm() < 1e-12);
    for t in [0.2, 0.5, 0.9, 1.5, 2.2, 2.9] {
        let h = 1e-6;
        let (a, c) = (path.eval(t - h), path.eval(t + h));
        let r = path.eval(t);
        // s̈ jumps at t_a, which limits the central difference there to about 1e-7.
        assert!(
            ((c.p - a.p) / (2.0 * h) - r.v).norm() < 1e-6,
            "ṗ_d at t = {t}"
        );
        if (t - 0.5).abs() > 1e-3 {
            assert!(
                ((c.v - a.v) / (2.0 * h) - r.a).norm() < 1e-6,
                "p̈_d at t = {t}"
            );
        }
        let phi = PI * (1.0 - path.time_law.eval(t).0 / 0.125);
        assert!((r.p.x - (-0.65 + 0.1 * phi.sin())).abs() < 1e-15);
    }
}

fn run(
    metrics: &mut Metrics,
    n: usize,
    dt: f64,
    e: impl Fn(f64) -> Vec3,
    q: impl Fn(f64) -> Vec3,
    tau: Vec3,
) {
    for k in 0..=n {
        let t = k as f64 * dt;
        metrics.observe(t, &e(t), &q(t));
        if k < n {
            metrics.apply(&tau);
        }
    }
}

#[test]
fn rmse_of_a_constant_error_is_that_error() {
    let mut m = Metrics::default();
    let c = Vec3::new(0.003, -0.004, 0.0);
    run(&mut m, 3000, 1e-3, |_| c, |_| Vec3::zeros(), Vec3::zeros());
    let s = m.summary();
    assert!((s.rmse - c.abs()).norm() < 1e-15);
    assert!((s.rmse_norm - 0.005).abs() < 1e-15);
}

#[test]
fn rmse_of_a_ramp_is_its_trapezoid_integral() {
    // e(t) = t on [0, 3]: the exact RMS is √3; the trapezoid rule adds T²/6 to the mean square.
    let mut m = Metrics::default();
    let dt = 1e-3;
    run(
        &mut m,
        3000,
        dt,
        |t| Vec3::new(t, 0.0, 0.0),
        |_| Vec3::zeros(),
        Vec3::zeros(),
    );
    let expected = (3.0 + dt * dt / 6.0f64).sqrt();
    assert!(
        (m.rmse().x - expected).abs() < 1e-12,
        "{} vs {expected}",
        m.rmse().x
    );
}

#[test]
fn energy_sums_the_work_of_each_held_torque() {
    // τ = (2, 0, 1) held while q moves linearly: E = Σ|τᵀΔq| = |τᵀ(q_N − q_0)|.
    let mut m = Metrics::default();
    let rate = Vec3::new(0.5, 7.0, -0.25);
    run(
        &mut m,
        1000,
        1e-3,
        |_| Vec3::zeros(),
        |t| rate * t,
        Vec3::new(2.0, 0.0, 1.0),
    );
    assert!((m.energy() - 0.75).abs() < 1e-12, "{}", m.energy());
    // Negative work counts as positive: |τᵀ Δq|.
    let mut m = Metrics::default();
    run(
        &mut m,
        1000,
        1e-3,
        |_| Vec3::zeros(),
        |t| -rate * t,
        Vec3::new(2.0, 0.0, 1.0),
    );
    assert!((m.energy() - 0.75).abs() < 1e-12);
}

#[test]
fn overshoot_peak_torque_and_settled_error() {
    // e_x starts at +1 mm and swings to −0.3 mm; e_y starts negative and never crosses;
    // e_z starts at exactly zero, which has no side to overshoot.
    let mut m = Metrics::default();
    let e = |t: f64| {
        Vec3::new(
            1e-3 * (1.0 - 1.3 * (t / 0.5).min(1.0)),
            -2e-3 * (1.0 - t / 2.0),
            1e-3 * t,
        )
    };
    let mut k = 0;
    while k <= 1000 {
        let t = k as f64 * 1e-3;
        m.observe(t, &e(t), &Vec3::zeros());
        m.apply(&Vec3::new(-3.0 * t, 1.0, 0.5));
        k += 1;
    }
    let s = m.summary();
    assert!((s.overshoot.x - 0.3e-3).abs() < 1e-15, "{}", s.overshoot.x);
    assert_eq!(s.overshoot.y, 0.0);
    assert_eq!(s.overshoot.z, 0.0);
    assert!((s.peak_torque - Vec3::new(3.0, 1.0, 0.5)).norm() < 1e-12);
    // After 0.2 s, |e_x| peaks at the start of the window: 1 mm·(1 − 1.3·0.4) = 0.48 mm ... or
    // at the end (0.3 mm); |e_y| is largest at 0.2 s: 2 mm·0.9.
    assert!(
        (s.max_error_after_settle.x - 0.48e-3).abs() < 1e-12,
        "{}",
        s.max_error_after_settle.x
    );
    assert!((s.max_error_after_settle.y - 1.8e-3).abs() < 1e-12);
    assert!((s.max_error_after_settle.z - 1e-3).abs() < 1e-12);
}
