//! The leg's parameters as a CONFIGURE request carries them, and back.

use quadleg_leg::{Error, Leg, Link, PlantConfig, Vec3};
use quadleg_msgs::PlantParams;

/// The plant's numbers from a CONFIGURE request, checked: the leg's own
/// error names the first number out of its range.
pub fn leg_from(params: &PlantParams) -> Result<(Leg, PlantConfig), Error> {
    let link = |i: usize| Link {
        mass: params.mass[i],
        length: params.length[i],
        com: params.com[i],
        inertia: params.inertia[i],
    };
    let leg = Leg {
        links: [link(0), link(1), link(2)],
        gravity: Vec3::from(params.gravity),
    };
    let config = PlantConfig {
        substeps: params.substeps,
        mass_uncertainty: params.mass_uncertainty,
    };
    leg.validate()?;
    config.validate()?;
    Ok((leg, config))
}

/// The CONFIGURE parameters for a nominal leg and plant configuration.
pub fn params_of(leg: &Leg, config: &PlantConfig) -> PlantParams {
    let pick = |f: fn(&Link) -> f64| [f(&leg.links[0]), f(&leg.links[1]), f(&leg.links[2])];
    PlantParams {
        mass: pick(|l| l.mass),
        length: pick(|l| l.length),
        com: pick(|l| l.com),
        inertia: pick(|l| l.inertia),
        gravity: [leg.gravity.x, leg.gravity.y, leg.gravity.z],
        mass_uncertainty: config.mass_uncertainty,
        substeps: config.substeps,
        reserved: 0,
    }
}
