//! The plant FMU's variables, declared once: parameters from the one parameter
//! table (the same names, units and ranges as the controller FMU's, so one SSP
//! parameter set fits both), the torque input and the state outputs.
//!
//! Value references are the 1-based positions in this table: add new variables at
//! the end so existing references stay stable.

use std::sync::OnceLock;

use quadleg_core::config::Config;
use quadleg_core::fmu::{self, param, real};
use quadleg_fmi::{Access, Causality, ModelInfo, Range, Value, Variable};
use quadleg_leg::Vec3;

use super::{LegPlant, View};

type Var = Variable<LegPlant>;

/// The scenario parameters the plant reads: the leg, the integrator, the control
/// period (a step holds the torque for whole periods) and the initial foot position.
pub const PARAMETERS: [&str; 10] = [
    "control_period",
    "plant.substeps",
    "plant.mass_uncertainty",
    "initial_deviation",
    "leg.gravity",
    "leg.links.mass",
    "leg.links.length",
    "leg.links.com",
    "leg.links.inertia",
    "path.start",
];

fn config(m: &mut LegPlant) -> &mut Config {
    &mut m.config
}

fn output3(
    name: &str,
    unit: &'static str,
    display: &'static str,
    what: &str,
    get: fn(&View) -> Vec3,
) -> Vec<Var> {
    let describe = |i: usize| format!("{what}, joint {}", i + 1);
    fmu::output3(
        name,
        unit,
        Some(display),
        what,
        describe,
        move |m: &mut LegPlant| Ok(get(&m.view()?)),
    )
}

fn build() -> Vec<Var> {
    let mut v: Vec<Var> = (0..3)
        .map(|i| {
            Var::new(
                format!("tau[{}]", i + 1),
                Causality::Input,
                format!(
                    "Torque of joint {}, held over the next communication step",
                    i + 1
                ),
                Value::Real(
                    real("N.m", None, Range::ANY),
                    Access::read_write(move |m: &mut LegPlant| m.tau[i], move |m, x| m.tau[i] = x),
                ),
            )
            .element(
                "tau",
                i,
                3,
                "Joint torques, held over the next communication step",
            )
        })
        .collect();
    v.extend(output3(
        "q",
        "rad",
        "deg",
        "Angle at the current communication point",
        |v| v.q,
    ));
    v.extend(output3(
        "qd",
        "rad/s",
        "deg/s",
        "Angular velocity at the current communication point",
        |v| v.qd,
    ));
    let mut p = output3("p", "m", "mm", "Foot position FK(q)", |v| v.p);
    for (i, var) in p.iter_mut().enumerate() {
        var.description = format!("Foot position FK(q), {} component", ["x", "y", "z"][i]);
    }
    v.extend(p);
    for key in PARAMETERS {
        v.extend(param(key, config));
    }
    v.push(fmu::max_step_ticks(|m: &mut LegPlant| {
        &mut m.max_step_ticks
    }));
    v
}

/// The description the generic layer and `modelDescription.xml` use.
pub fn info() -> &'static ModelInfo<LegPlant> {
    static INFO: OnceLock<ModelInfo<LegPlant>> = OnceLock::new();
    INFO.get_or_init(|| {
        let header = fmu::header(
            "QuadLegPlant",
            "The 3-DOF quadruped leg of Shojaei, Rahmanei and Sadati: rigid-body dynamics integrated by RK4 under a held joint torque",
            Vec::new(),
        );
        ModelInfo::new(header, build())
    })
}
