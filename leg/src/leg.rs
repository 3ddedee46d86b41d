//! The leg's parameters: docs/model.md §1, Table I, and gravity.

use serde::{Deserialize, Serialize};

use crate::Vec3;
use crate::error::{Error, require_each, require_finite, require_positive};

/// One slender link: mass, length, COM distance from its joint, and its transverse inertia.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Link {
    /// Mass in kg.
    pub mass: f64,
    /// Length in m, joint to next joint (or to the foot).
    pub length: f64,
    /// Distance from the joint to the centre of mass, in m.
    pub com: f64,
    /// Inertia about the COM across the rod, in kg·m² (zero along the rod).
    pub inertia: f64,
}

/// The whole leg: three links and gravity in the base frame {0} (x0 points up).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Leg {
    /// Hip (1), thigh (2) and shank (3). A scenario may give fewer entries, and
    /// fewer fields in each: what it omits keeps Table I's value, position by position.
    #[serde(deserialize_with = "links_over_defaults")]
    pub links: [Link; 3],
    /// Gravitational acceleration in {0}, m/s².
    pub gravity: Vec3,
}

/// A link as a scenario may write it: any field may be left out.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct PartialLink {
    mass: Option<f64>,
    length: Option<f64>,
    com: Option<f64>,
    inertia: Option<f64>,
}

/// Up to three partial links, laid over Table I's, from a file a person wrote. A
/// binary format (an FMU state) holds exactly what was serialised: three links.
fn links_over_defaults<'de, D: serde::Deserializer<'de>>(d: D) -> Result<[Link; 3], D::Error> {
    if !d.is_human_readable() {
        return <[Link; 3]>::deserialize(d);
    }
    let given: Vec<PartialLink> = Deserialize::deserialize(d)?;
    if given.len() > 3 {
        return Err(serde::de::Error::invalid_length(
            given.len(),
            &"at most 3 links",
        ));
    }
    let mut links = Leg::default().links;
    for (link, p) in links.iter_mut().zip(given) {
        link.mass = p.mass.unwrap_or(link.mass);
        link.length = p.length.unwrap_or(link.length);
        link.com = p.com.unwrap_or(link.com);
        link.inertia = p.inertia.unwrap_or(link.inertia);
    }
    Ok(links)
}

impl Default for Leg {
    /// The paper's Table I, with g = (−9.81, 0, 0).
    fn default() -> Self {
        let rod = |mass: f64, length: f64, com: f64, inertia: f64| Link {
            mass,
            length,
            com,
            inertia,
        };
        Self {
            links: [
                rod(0.10, 0.12, 0.060, 1.20e-4),
                rod(0.30, 0.36, 0.180, 3.24e-3),
                rod(0.15, 0.36, 0.175, 1.62e-3),
            ],
            gravity: Vec3::new(-9.81, 0.0, 0.0),
        }
    }
}

impl Leg {
    /// The same leg with every mass and inertia scaled by `1 + u` (docs/model.md §2).
    ///
    /// Lengths and COM distances stay: the uncertainty is in mass only.
    pub fn with_mass_uncertainty(&self, u: f64) -> Result<Self, Error> {
        require_finite("mass_uncertainty", u)?;
        if u <= -1.0 {
            return Err(Error::InvalidParameter {
                name: "mass_uncertainty".into(),
                value: u,
                reason: "must be greater than -1 (masses must stay positive)",
            });
        }
        let mut leg = *self;
        for link in &mut leg.links {
            link.mass *= 1.0 + u;
            link.inertia *= 1.0 + u;
        }
        Ok(leg)
    }

    /// Rejects NaN, infinities and non-physical values, naming the culprit.
    ///
    /// Allocates only on failure: the plant process validates every reset.
    pub fn validate(&self) -> Result<(), Error> {
        for (i, link) in self.links.iter().enumerate() {
            for (field, value) in [
                ("mass", link.mass),
                ("length", link.length),
                ("com", link.com),
                ("inertia", link.inertia),
            ] {
                if !(value.is_finite() && value > 0.0) {
                    return require_positive(&format!("leg.links[{}].{field}", i + 1), value);
                }
            }
        }
        if self.gravity.iter().all(|g| g.is_finite()) {
            Ok(())
        } else {
            require_each("leg.gravity", &self.gravity, require_finite)
        }
    }

    /// Hip offset l1.
    pub fn l1(&self) -> f64 {
        self.links[0].length
    }
    /// Thigh length l2.
    pub fn l2(&self) -> f64 {
        self.links[1].length
    }
    /// Shank length l3.
    pub fn l3(&self) -> f64 {
        self.links[2].length
    }
}

/// Where the study's foot path starts, p_start (docs/model.md §3), in m, in {0}.
pub const NOMINAL_START: [f64; 3] = [-0.65, 0.12, -0.10];

/// The study's nominal initial foot deviation Δ from p_start (docs/model.md §5), in m.
pub const NOMINAL_DEVIATION: [f64; 3] = [0.020, 0.004, -0.012];

/// q(0) = IK(p_start + Δ) with the nominal values: where the study's runs start,
/// and so where a real-time plant process puts its leg unless told otherwise.
pub fn nominal_initial_joints(leg: &Leg) -> Result<Vec3, Error> {
    crate::kinematics::ik(
        leg,
        &(Vec3::from(NOMINAL_START) + Vec3::from(NOMINAL_DEVIATION)),
    )
}
