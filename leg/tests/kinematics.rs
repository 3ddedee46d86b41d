//! Kinematics against finite differences, IK round trips and unwrapping.

use std::f64::consts::PI;

use proptest::prelude::*;
use quadleg_leg::kinematics::{fk, ik, ik_near, jacobian, jdot_qdot, unwrap_to, wrap_pi};
use quadleg_leg::{Error, Leg, Mat3, Vec3};

fn numeric_jacobian(leg: &Leg, q: &Vec3) -> Mat3 {
    let h = 1e-6;
    let mut j = Mat3::zeros();
    for i in 0..3 {
        let mut dq = Vec3::zeros();
        dq[i] = h;
        j.set_column(i, &((fk(leg, &(q + dq)) - fk(leg, &(q - dq))) / (2.0 * h)));
    }
    j
}

/// Joint angles on the branch that the IK returns: knee positive, and the leg hanging
/// (its reach l2 c2 + l3 c23 along x1 negative, so that r < 0).
fn branch_angles() -> impl Strategy<Value = Vec3> {
    (-1.0..1.0f64, -PI..PI, 0.05..(PI - 0.05))
        .prop_map(|(a, b, c)| Vec3::new(a, b, c))
        .prop_filter("the leg hangs", |q| {
            let leg = Leg::default();
            leg.l2() * q.y.cos() + leg.l3() * (q.y + q.z).cos() < -0.01
        })
}

fn any_angles() -> impl Strategy<Value = Vec3> {
    (-6.0..6.0f64, -6.0..6.0f64, -6.0..6.0f64).prop_map(|(a, b, c)| Vec3::new(a, b, c))
}

proptest! {
    #[test]
    fn jacobian_matches_finite_differences(q in any_angles()) {
        let leg = Leg::default();
        let err = (jacobian(&leg, &q) - numeric_jacobian(&leg, &q)).abs().max();
        prop_assert!(err < 1e-8, "max |J − J_fd| = {err:e}");
    }

    #[test]
    fn jdot_qdot_matches_finite_differences(q in any_angles(), qd in any_angles()) {
        // d/dt (J(q(t)) q̇) at fixed q̇ along q(t) = q + t q̇.
        let leg = Leg::default();
        let h = 1e-6;
        let fd = (jacobian(&leg, &(q + qd * h)) * qd - jacobian(&leg, &(q - qd * h)) * qd)
            / (2.0 * h);
        let err = (jdot_qdot(&leg, &q, &qd) - fd).abs().max();
        prop_assert!(err < 1e-6 * (1.0 + fd.abs().max()), "error {err:e}");
    }

    #[test]
    fn fk_of_ik_is_identity_across_the_workspace(q in branch_angles()) {
        let leg = Leg::default();
        let p = fk(&leg, &q);
        let q_back = ik(&leg, &p).expect("every FK point is reachable");
        let err = (fk(&leg, &q_back) - p).norm();
        prop_assert!(err < 1e-12, "|FK(IK(p)) − p| = {err:e}");
        // The IK returns the same branch it was given, up to whole turns.
        let dq = unwrap_to(&q_back, &q) - q;
        prop_assert!(dq.norm() < 1e-9, "branch changed by {dq:?}");
    }

    #[test]
    fn wrap_pi_lands_in_the_half_open_interval(a in -100.0..100.0f64) {
        let w = wrap_pi(a);
        prop_assert!(w > -PI && w <= PI);
        let turns = (a - w) / (2.0 * PI);
        prop_assert!((turns - turns.round()).abs() < 1e-9);
    }
}

#[test]
fn ik_of_the_paper_start_point() {
    let leg = Leg::default();
    let p = Vec3::new(-0.65, 0.12, -0.10);
    let q = ik(&leg, &p).unwrap();
    assert!(q.x.abs() < 1e-12, "the hip does not turn at y = l1: {q:?}");
    assert!(q.z > 0.0, "knee-positive branch");
    assert!((fk(&leg, &q) - p).norm() < 1e-12);
}

#[test]
fn ik_unwraps_through_pi() {
    // A foot swinging forward under the hip: z crosses 0 with r < 0, so atan2(z, r)
    // jumps from −π to +π. The unwrapped θ2 must stay continuous.
    let leg = Leg::default();
    let mut previous = ik(&leg, &Vec3::new(-0.6, 0.12, -0.05)).unwrap();
    let mut raw_jumped = false;
    let mut raw_previous = previous;
    for i in 1..=100 {
        let z = -0.05 + 0.1 * f64::from(i) / 100.0;
        let p = Vec3::new(-0.6, 0.12, z);
        let raw = ik(&leg, &p).unwrap();
        raw_jumped |= (raw.y - raw_previous.y).abs() > PI;
        raw_previous = raw;
        let q = ik_near(&leg, &p, &previous).unwrap();
        assert!(
            (q - previous).abs().max() < 0.05,
            "unwrapped IK jumped at z = {z}: {previous:?} → {q:?}"
        );
        assert!((fk(&leg, &q) - p).norm() < 1e-12);
        previous = q;
    }
    assert!(
        raw_jumped,
        "the test path must cross the ±π cut of the raw IK"
    );
}

#[test]
fn unreachable_points_are_errors_not_nans() {
    let leg = Leg::default();
    for p in [
        Vec3::new(-2.0, 0.0, 0.0),  // beyond l2 + l3
        Vec3::new(0.0, 0.05, 0.0),  // inside the hip offset
        Vec3::new(-0.1, 0.12, 0.8), // far along z
        Vec3::new(f64::NAN, 0.0, 0.0),
    ] {
        match ik(&leg, &p) {
            Err(Error::Unreachable { .. }) => {}
            other => panic!("{p:?} gave {other:?}"),
        }
    }
    let message = ik(&leg, &Vec3::new(-2.0, 0.0, 0.0))
        .unwrap_err()
        .to_string();
    assert!(message.contains("out of the leg's reach"), "{message}");
}
