//! The leg as a URDF robot: typed structs built from the one [`Leg`] definition
//! (docs/model.md §1), which the ROS 2 view reads for its frames and
//! `quadleg-gen` writes as `urdf/quadleg_leg.urdf` (serde only here; the XML
//! writer is the generator's).
//!
//! The frames are the model's, one URDF link per frame:
//! - `base_link` is {0}, the hip (x0 up, y0 lateral, z0 fore-aft);
//! - `joint1` puts `link1` = {1} at the origin of {0}, turning about z;
//! - `joint2` puts `link2` = {2} = {1} · Rot_x(+π/2) · Trans_z(−l1), that is at
//!   (0, l1, 0) in {1} with roll π/2, turning about z2;
//! - `joint3` puts `link3` = {3} = {2} · Trans_x(l2), turning about z3;
//! - `foot_joint` (fixed) puts `foot` at {3} · Trans_x(l3).
//!
//! Each link is a slender rod: its COM `com` along the rod, its inertia tensor
//! about the COM the transverse `inertia` about both axes across the rod and
//! [`AXIAL_INERTIA`] along it. See `docs/visualize.md`.

use std::f64::consts::{FRAC_PI_2, TAU};

use serde::{Deserialize, Serialize};

use crate::Leg;

/// The robot's name in the URDF.
pub const ROBOT: &str = "quadleg_leg";

/// The URDF's links, root first: {0}, {1}, {2}, {3} and the foot.
pub const LINKS: [&str; 5] = ["base_link", "link1", "link2", "link3", "foot"];

/// The URDF's revolute joints, in the order of q; then the foot's fixed joint.
pub const JOINTS: [&str; 3] = ["joint1", "joint2", "joint3"];

/// The fixed joint from `link3` to `foot`.
pub const FOOT_JOINT: &str = "foot_joint";

/// A rod's inertia about its own axis, kg·m²: zero, as docs/model.md §1 says.
///
/// The rods are the model's, not an approximation of them, so the URDF's mass
/// matrix is the project's exactly. A simulator that demands strictly positive
/// principal moments would need a tiny value here instead.
pub const AXIAL_INERTIA: f64 = 0.0;

/// URDF requires limits on a revolute joint; the model has none. These bound
/// nothing the model does: ±2π rad (the study's unwrapped θ2 reaches −3.9 rad),
/// 20 N·m (the real-time plant's default torque limit; the study's peak is
/// 8.6 N·m) and 20 rad/s (the study's fastest joint turns at 6.5 rad/s).
pub const JOINT_LIMIT: Limit = Limit {
    lower: -TAU,
    upper: TAU,
    effort: 20.0,
    velocity: 20.0,
};

/// The radius of each link's visual cylinder, and of the foot's sphere, m.
/// Geometry for the eye only: it carries no mass.
const RADII: [f64; 3] = [0.020, 0.015, 0.012];
const FOOT_RADIUS: f64 = 0.018;

/// `<robot>`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename = "robot")]
pub struct Robot {
    #[serde(rename = "@name")]
    pub name: String,
    #[serde(default)]
    pub material: Vec<Material>,
    #[serde(default)]
    pub link: Vec<Link>,
    #[serde(default)]
    pub joint: Vec<Joint>,
}

/// A named colour, declared once at the top and referred to by name.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Material {
    #[serde(rename = "@name")]
    pub name: String,
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub color: Option<Color>,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Color {
    #[serde(rename = "@rgba")]
    pub rgba: String,
}

/// `<link>`: a body with its inertia and its look, or a bare frame.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Link {
    #[serde(rename = "@name")]
    pub name: String,
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub inertial: Option<Inertial>,
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub visual: Option<Visual>,
}

/// `<origin xyz rpy>`: a translation, then fixed-axis roll, pitch and yaw.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Origin {
    #[serde(rename = "@xyz")]
    pub xyz: String,
    #[serde(rename = "@rpy")]
    pub rpy: String,
}

impl Origin {
    fn new(xyz: [f64; 3], rpy: [f64; 3]) -> Self {
        Self {
            xyz: triple(xyz),
            rpy: triple(rpy),
        }
    }
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Inertial {
    pub origin: Origin,
    pub mass: Mass,
    pub inertia: Inertia,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Mass {
    #[serde(rename = "@value")]
    pub value: f64,
}

/// The inertia tensor about the COM, in the link's frame.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Inertia {
    #[serde(rename = "@ixx")]
    pub ixx: f64,
    #[serde(rename = "@ixy")]
    pub ixy: f64,
    #[serde(rename = "@ixz")]
    pub ixz: f64,
    #[serde(rename = "@iyy")]
    pub iyy: f64,
    #[serde(rename = "@iyz")]
    pub iyz: f64,
    #[serde(rename = "@izz")]
    pub izz: f64,
}

impl Inertia {
    fn diagonal([ixx, iyy, izz]: [f64; 3]) -> Self {
        Self {
            ixx,
            ixy: 0.0,
            ixz: 0.0,
            iyy,
            iyz: 0.0,
            izz,
        }
    }
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Visual {
    pub origin: Origin,
    pub geometry: Geometry,
    pub material: Material,
}

/// One shape: a cylinder (along its own z) or a sphere.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Geometry {
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub cylinder: Option<Cylinder>,
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub sphere: Option<Sphere>,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Cylinder {
    #[serde(rename = "@radius")]
    pub radius: f64,
    #[serde(rename = "@length")]
    pub length: f64,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Sphere {
    #[serde(rename = "@radius")]
    pub radius: f64,
}

/// `<joint>`: a revolute joint about its frame's z, or the foot's fixed joint.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Joint {
    #[serde(rename = "@name")]
    pub name: String,
    #[serde(rename = "@type")]
    pub kind: String,
    pub origin: Origin,
    pub parent: LinkRef,
    pub child: LinkRef,
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub axis: Option<Axis>,
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub limit: Option<Limit>,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct LinkRef {
    #[serde(rename = "@link")]
    pub link: String,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Axis {
    #[serde(rename = "@xyz")]
    pub xyz: String,
}

/// `<limit>`: see [`JOINT_LIMIT`].
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Limit {
    #[serde(rename = "@lower")]
    pub lower: f64,
    #[serde(rename = "@upper")]
    pub upper: f64,
    #[serde(rename = "@effort")]
    pub effort: f64,
    #[serde(rename = "@velocity")]
    pub velocity: f64,
}

/// Three numbers as URDF writes a vector: "x y z", each in shortest round-trip form.
fn triple(v: [f64; 3]) -> String {
    format!("{} {} {}", v[0], v[1], v[2])
}

/// One colour per link, so the three rods can be told apart; the foot's own.
const COLORS: [(&str, &str); 4] = [
    ("hip", "0.839 0.153 0.157 1"),
    ("thigh", "0.122 0.467 0.706 1"),
    ("shank", "0.173 0.627 0.173 1"),
    ("foot", "0.2 0.2 0.2 1"),
];

fn material(i: usize) -> Material {
    Material {
        name: COLORS[i].0.into(),
        color: None,
    }
}

/// The robot as typed structs: what [`urdf`] serialises.
pub fn robot(leg: &Leg) -> Robot {
    let [k1, k2, k3] = leg.links;
    let zero = [0.0; 3];
    // Link 1's rod runs along y1; links 2 and 3 run along their x.
    let along_y = |l: f64| [0.0, l, 0.0];
    let along_x = |l: f64| [l, 0.0, 0.0];
    // A cylinder lies along its own z: roll −π/2 turns it onto y, pitch +π/2 onto x.
    let onto_y = [-FRAC_PI_2, 0.0, 0.0];
    let onto_x = [0.0, FRAC_PI_2, 0.0];
    let roll = [FRAC_PI_2, 0.0, 0.0];
    let rod = |i: usize, com: [f64; 3], mid: [f64; 3], onto: [f64; 3], tensor: [f64; 3]| Link {
        name: LINKS[i + 1].into(),
        inertial: Some(Inertial {
            origin: Origin::new(com, zero),
            mass: Mass {
                value: leg.links[i].mass,
            },
            inertia: Inertia::diagonal(tensor),
        }),
        visual: Some(Visual {
            origin: Origin::new(mid, onto),
            geometry: Geometry {
                cylinder: Some(Cylinder {
                    radius: RADII[i],
                    length: leg.links[i].length,
                }),
                sphere: None,
            },
            material: material(i),
        }),
    };
    let (a, i1, i2, i3) = (AXIAL_INERTIA, k1.inertia, k2.inertia, k3.inertia);
    let links = vec![
        Link {
            name: LINKS[0].into(),
            inertial: None,
            visual: None,
        },
        rod(
            0,
            along_y(k1.com),
            along_y(k1.length / 2.0),
            onto_y,
            [i1, a, i1],
        ),
        rod(
            1,
            along_x(k2.com),
            along_x(k2.length / 2.0),
            onto_x,
            [a, i2, i2],
        ),
        rod(
            2,
            along_x(k3.com),
            along_x(k3.length / 2.0),
            onto_x,
            [a, i3, i3],
        ),
        Link {
            name: LINKS[4].into(),
            inertial: None,
            visual: Some(Visual {
                origin: Origin::new(zero, zero),
                geometry: Geometry {
                    cylinder: None,
                    sphere: Some(Sphere {
                        radius: FOOT_RADIUS,
                    }),
                },
                material: material(3),
            }),
        },
    ];
    let joint = |name: &str, kind: &str, i: usize, xyz: [f64; 3], rpy: [f64; 3]| Joint {
        name: name.into(),
        kind: kind.into(),
        origin: Origin::new(xyz, rpy),
        parent: LinkRef {
            link: LINKS[i].into(),
        },
        child: LinkRef {
            link: LINKS[i + 1].into(),
        },
        axis: (kind == "revolute").then(|| Axis {
            xyz: triple([0.0, 0.0, 1.0]),
        }),
        limit: (kind == "revolute").then_some(JOINT_LIMIT),
    };
    let joints = vec![
        joint(JOINTS[0], "revolute", 0, zero, zero),
        // {1} · Rot_x(π/2) · Trans_z(−l1) = Trans(0, l1, 0) · Rot_x(π/2).
        joint(JOINTS[1], "revolute", 1, along_y(k1.length), roll),
        joint(JOINTS[2], "revolute", 2, along_x(k2.length), zero),
        joint(FOOT_JOINT, "fixed", 3, along_x(k3.length), zero),
    ];
    Robot {
        name: ROBOT.into(),
        material: COLORS
            .iter()
            .map(|(name, rgba)| Material {
                name: (*name).into(),
                color: Some(Color {
                    rgba: (*rgba).into(),
                }),
            })
            .collect(),
        link: links,
        joint: joints,
    }
}
