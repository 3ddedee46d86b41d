//! `urdf/quadleg_leg.urdf` is generated from the one `Leg`: the committed copy must
//! be what `urdf::urdf` writes for the nominal leg (`cargo xtask generate`, or
//! `QUADLEG_REGENERATE=1` on this test, rewrites a stale copy). Read back, its
//! joints and inertias are docs/model.md §1's. Pinocchio and `check_urdf` check it again
//! from Python (`tests/python/test_urdf.py`).

use std::f64::consts::PI;
use std::path::Path;

use nalgebra::{Isometry3, Rotation3, Translation3, UnitQuaternion};
use quadleg_gen::urdf::{self, Joint, LINKS, Origin, Robot};
use quadleg_leg::dynamics::com_positions;
use quadleg_leg::kinematics::fk;
use quadleg_leg::{Leg, Vec3};

const PATH: &str = "urdf/quadleg_leg.urdf";

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR")).parent().unwrap()
}

#[test]
fn the_committed_urdf_is_current() {
    let generated = urdf::urdf(&Leg::default());
    let file = root().join(PATH);
    let committed = std::fs::read_to_string(&file).unwrap_or_default();
    if std::env::var_os("QUADLEG_REGENERATE").is_some() {
        if committed != generated {
            std::fs::create_dir_all(file.parent().unwrap()).unwrap();
            std::fs::write(&file, &generated).unwrap();
            eprintln!("regenerated {PATH}");
        }
        return;
    }
    assert!(
        committed == generated,
        "{PATH} is stale: run `cargo xtask generate` and commit it"
    );
}

fn numbers(s: &str) -> Vec3 {
    let v: Vec<f64> = s.split_whitespace().map(|x| x.parse().unwrap()).collect();
    Vec3::new(v[0], v[1], v[2])
}

/// URDF's origin: translate, then rotate by fixed-axis roll, pitch, yaw.
fn pose(o: &Origin) -> Isometry3<f64> {
    let rpy = numbers(&o.rpy);
    Isometry3::from_parts(
        Translation3::from(numbers(&o.xyz)),
        UnitQuaternion::from_rotation_matrix(&Rotation3::from_euler_angles(rpy.x, rpy.y, rpy.z)),
    )
}

fn joint<'a>(robot: &'a Robot, child: &str) -> &'a Joint {
    robot.joint.iter().find(|j| j.child.link == child).unwrap()
}

/// The pose of every link in {0} at q, composed from the URDF's joints.
fn link_poses(robot: &Robot, q: &Vec3) -> Vec<Isometry3<f64>> {
    let mut poses = vec![Isometry3::identity()];
    for (i, name) in LINKS.iter().enumerate().skip(1) {
        let j = joint(robot, name);
        assert_eq!(j.parent.link, LINKS[i - 1]);
        let mut p = poses[i - 1] * pose(&j.origin);
        if let Some(axis) = &j.axis {
            let turn = nalgebra::Unit::new_normalize(numbers(&axis.xyz));
            p *= UnitQuaternion::from_axis_angle(&turn, q[i - 1]);
        }
        poses.push(p);
    }
    poses
}

fn seeded(n: usize) -> Vec<Vec3> {
    let mut seed = 0x9e37_79b9_7f4a_7c15_u64;
    let mut uniform = || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed >> 11) as f64 / (1u64 << 53) as f64 * 2.0 * PI - PI
    };
    (0..n)
        .map(|_| Vec3::new(uniform(), uniform(), uniform()))
        .collect()
}

#[test]
fn the_urdf_reads_back_as_the_model() {
    let leg = Leg::default();
    // The text as written: the committed copy is that text (the test above).
    let robot = urdf::parse(&urdf::urdf(&leg)).unwrap();
    assert_eq!(robot, urdf::robot(&leg), "it reads back as written");
    let kinds: Vec<&str> = robot.joint.iter().map(|j| j.kind.as_str()).collect();
    assert_eq!(kinds, ["revolute", "revolute", "revolute", "fixed"]);
    for q in seeded(200) {
        let poses = link_poses(&robot, &q);
        let foot = poses[4].translation.vector;
        assert!((foot - fk(&leg, &q)).abs().max() < 1e-15, "foot at {q:?}");
        // Each link's COM, from its inertial origin, where the dynamics puts it.
        for (i, com) in com_positions(&leg, &q).iter().enumerate() {
            let link = &robot.link[i + 1];
            let inertial = link.inertial.as_ref().unwrap();
            let at = poses[i + 1] * nalgebra::Point3::from(numbers(&inertial.origin.xyz));
            assert!((at.coords - com).abs().max() < 1e-15, "{} COM", link.name);
            assert_eq!(inertial.mass.value, leg.links[i].mass);
        }
    }
}

/// Each rod's tensor: the transverse inertia about both axes across it, the axial
/// one along it, and the rod along its cylinder.
#[test]
fn every_link_is_its_slender_rod() {
    let leg = Leg::default();
    let robot = urdf::robot(&leg);
    let a = urdf::AXIAL_INERTIA;
    for (i, link) in robot.link[1..4].iter().enumerate() {
        let inertia = &link.inertial.as_ref().unwrap().inertia;
        let diag = [inertia.ixx, inertia.iyy, inertia.izz];
        let k = leg.links[i].inertia;
        let expected = if i == 0 { [k, a, k] } else { [a, k, k] };
        assert_eq!(diag, expected, "{}", link.name);
        assert_eq!([inertia.ixy, inertia.ixz, inertia.iyz], [0.0; 3]);
        let visual = link.visual.as_ref().unwrap();
        let cylinder = visual.geometry.cylinder.as_ref().unwrap();
        assert_eq!(cylinder.length, leg.links[i].length);
        // The cylinder's own z, turned by its rpy, lies along the rod.
        let along = pose(&visual.origin).rotation * Vec3::z();
        let rod = if i == 0 { Vec3::y() } else { Vec3::x() };
        assert!((along - rod).abs().max() < 1e-15, "{}", link.name);
    }
}

#[test]
fn the_effort_limit_is_the_real_time_plants() {
    use quadleg_plant::realtime::DEFAULT_TORQUE_LIMIT;
    assert!(
        DEFAULT_TORQUE_LIMIT
            .iter()
            .all(|l| *l == urdf::JOINT_LIMIT.effort)
    );
}
