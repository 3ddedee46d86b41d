//! The leg's links and joints as the URDF names them, and the link frames at q
//! (the transforms a robot_state_publisher would put on `/tf`).
//!
//! The frames are docs/model.md §1's, which reproduce the project's forward
//! kinematics exactly:
//! - {1} = {0} · Rot_z(θ1);
//! - {2} = {1} · Rot_x(+π/2) · Trans_z(−l1) · Rot_z(θ2);
//! - {3} = {2} · Trans_x(l2) · Rot_z(θ3);
//! - foot = {3} · Trans_x(l3).

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use quadleg_leg::Leg;

/// The URDF's links, root first: the base frame {0}, the links {1}, {2}, {3}
/// and the foot; and its revolute joints, in the order of q, q̇ and τ.
pub use quadleg_leg::urdf::{JOINTS, LINKS};

/// The frame every point (p, p_d) is expressed in: {0}.
pub const BASE: &str = LINKS[0];

/// One parent → child transform: the child's origin and orientation in the parent.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LinkTransform {
    /// Index into [`LINKS`] of the parent and of the child.
    pub parent: usize,
    pub child: usize,
    pub translation: [f64; 3],
    /// x, y, z, w (the order of `geometry_msgs/Quaternion`).
    pub rotation: [f64; 4],
}

impl LinkTransform {
    fn new(parent: usize, iso: Isometry3<f64>) -> Self {
        let t = iso.translation.vector;
        let r = iso.rotation.coords; // i, j, k, w
        Self {
            parent,
            child: parent + 1,
            translation: [t.x, t.y, t.z],
            rotation: [r.x, r.y, r.z, r.w],
        }
    }

    pub fn isometry(&self) -> Isometry3<f64> {
        let [x, y, z, w] = self.rotation;
        Isometry3::from_parts(
            Translation3::from(Vector3::from(self.translation)),
            UnitQuaternion::new_unchecked(nalgebra::Quaternion::new(w, x, y, z)),
        )
    }
}

/// The four transforms base → link1 → link2 → link3 → foot at joint angles `q`.
pub fn link_transforms(leg: &Leg, q: &[f64; 3]) -> [LinkTransform; 4] {
    let z = |angle: f64| UnitQuaternion::from_axis_angle(&Vector3::z_axis(), angle);
    let x90 = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::FRAC_PI_2);
    let along_x = |l: f64| Translation3::new(l, 0.0, 0.0);
    [
        LinkTransform::new(0, Isometry3::from_parts(Translation3::identity(), z(q[0]))),
        // Rot_x(π/2) · Trans_z(−l1) puts joint 2 at (0, l1, 0) in {1}.
        LinkTransform::new(
            1,
            Isometry3::from_parts(Translation3::new(0.0, leg.l1(), 0.0), x90 * z(q[1])),
        ),
        LinkTransform::new(2, Isometry3::from_parts(along_x(leg.l2()), z(q[2]))),
        LinkTransform::new(
            3,
            Isometry3::from_parts(along_x(leg.l3()), UnitQuaternion::identity()),
        ),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;
    use quadleg_leg::Vec3;
    use quadleg_leg::kinematics::{Trig, arm_point, fk};

    fn chain(ts: &[LinkTransform]) -> Isometry3<f64> {
        ts.iter()
            .fold(Isometry3::identity(), |acc, t| acc * t.isometry())
    }

    /// Composed, the transforms put the foot where the project's FK does, and
    /// link 2's and 3's origins where its arm points are, at random q.
    #[test]
    fn frames_reproduce_the_kinematics() {
        let leg = Leg::default();
        let mut seed = 0x2545_f491_4f6c_dd1d_u64;
        let mut uniform = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64 * 2.0 * std::f64::consts::PI
                - std::f64::consts::PI
        };
        for _ in 0..200 {
            let q = [uniform(), uniform(), uniform()];
            let ts = link_transforms(&leg, &q);
            let foot = chain(&ts).translation.vector;
            let want = fk(&leg, &Vec3::from(q));
            assert!((foot - want).norm() < 1e-12, "q = {q:?}: {foot} vs {want}");
            let trig = Trig::new(&Vec3::from(q));
            let knee = chain(&ts[..3]).translation.vector;
            let want = arm_point(leg.l1(), leg.l2(), 0.0, &trig);
            assert!((knee - want).norm() < 1e-12);
            for t in &ts {
                let r = t.rotation;
                let n = r.iter().map(|x| x * x).sum::<f64>();
                assert!((n - 1.0).abs() < 1e-12);
            }
        }
    }

    /// Each transform is the URDF joint's origin times its rotation by q about
    /// its axis (what robot_state_publisher computes), joint by joint.
    #[test]
    fn transforms_are_the_urdfs_joints() {
        let leg = Leg::default();
        let robot = quadleg_leg::urdf::robot(&leg);
        let three = |s: &str| -> Vector3<f64> {
            let v: Vec<f64> = s.split_whitespace().map(|x| x.parse().unwrap()).collect();
            Vector3::new(v[0], v[1], v[2])
        };
        let q = [0.3, -2.7, 1.1];
        let ts = link_transforms(&leg, &q);
        assert_eq!(robot.joint.len(), ts.len());
        for (i, (joint, t)) in robot.joint.iter().zip(&ts).enumerate() {
            assert_eq!(
                (joint.parent.link.as_str(), joint.child.link.as_str()),
                (LINKS[t.parent], LINKS[t.child])
            );
            let rpy = three(&joint.origin.rpy);
            let mut want = Isometry3::from_parts(
                Translation3::from(three(&joint.origin.xyz)),
                UnitQuaternion::from_euler_angles(rpy.x, rpy.y, rpy.z),
            );
            if let Some(axis) = &joint.axis {
                assert_eq!(joint.name, JOINTS[i]);
                let axis = nalgebra::Unit::new_normalize(three(&axis.xyz));
                want *= UnitQuaternion::from_axis_angle(&axis, q[i]);
            }
            let got = t.isometry();
            assert!((got.translation.vector - want.translation.vector).norm() < 1e-15);
            assert!(
                got.rotation.angle_to(&want.rotation) < 1e-12,
                "{}",
                joint.name
            );
        }
    }

    #[test]
    fn names_chain_root_to_foot() {
        let ts = link_transforms(&Leg::default(), &[0.1, 0.2, 0.3]);
        let pairs: Vec<_> = ts
            .iter()
            .map(|t| (LINKS[t.parent], LINKS[t.child]))
            .collect();
        assert_eq!(
            pairs,
            [
                ("base_link", "link1"),
                ("link1", "link2"),
                ("link2", "link3"),
                ("link3", "foot")
            ]
        );
    }
}
