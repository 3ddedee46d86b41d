//! The FMU's variables, declared once: name, type, causality, unit, range, meaning,
//! and where the value lives. `modelDescription.xml`, the start values and every
//! check the generic layer makes come from this table; the parameters' names and
//! ranges come from [`crate::config::params`].
//!
//! Value references are the 1-based positions in this table: add new variables at
//! the end so existing references stay stable.

use std::sync::OnceLock;

use quadleg_fmi::{Access, Bound, Causality, EnumType, ModelInfo, Range, Value, Variable};
use quadleg_leg::Vec3;
use quadleg_msgs::LegName;

use super::links::ShmSettings;
use super::{LegController, PlantMode, View};
use crate::ControllerKind;
use crate::config::Config;
use crate::config::params;
use quadleg_core::fmu::{self, real};

type Fmu = LegController;
type Var = Variable<Fmu>;

const AXES: [&str; 3] = ["x", "y", "z"];

pub use quadleg_core::fmu::DEFAULT_STEP_TICKS;

fn config(m: &mut Fmu) -> &mut Config {
    &mut m.config
}

/// The FMU variables of one scenario parameter, from the one table.
fn param(key: &str) -> Vec<Var> {
    fmu::param(key, config)
}

fn input3(
    name: &str,
    unit: &'static str,
    display: &'static str,
    what: &str,
    get: fn(&mut LegController) -> &mut Vec3,
) -> Vec<Var> {
    (0..3)
        .map(|i| {
            Var::new(
                format!("{name}[{}]", i + 1),
                Causality::Input,
                format!("{what} of joint {} (used when plant = external)", i + 1),
                Value::Real(
                    real(unit, Some(display), Range::ANY),
                    Access::read_write(move |m: &mut Fmu| get(m)[i], move |m, v| get(m)[i] = v),
                ),
            )
            .element(
                name,
                i,
                3,
                format!("{what} of each joint (used when plant = external)"),
            )
        })
        .collect()
}

fn output(
    name: &str,
    unit: &'static str,
    display: Option<&'static str>,
    description: &str,
    get: fn(&View) -> f64,
) -> Var {
    Var::new(
        name,
        Causality::Output,
        description,
        Value::Real(
            real(unit, display, Range::ANY),
            Access::read(move |m: &mut Fmu| Ok(get(&m.view()?))),
        ),
    )
}

/// Per-axis or per-joint descriptions of a 3-vector output.
enum Per {
    Axis,
    Joint,
}

fn output3(
    name: &str,
    unit: &'static str,
    display: Option<&'static str>,
    what: &str,
    per: Per,
    get: fn(&View) -> Vec3,
) -> Vec<Var> {
    let describe = |i: usize| match per {
        Per::Axis => format!("{}, {} component", what, AXES[i]),
        Per::Joint => format!("{what} of joint {}", i + 1),
    };
    fmu::output3(name, unit, display, what, describe, move |m: &mut Fmu| {
        Ok(get(&m.view()?))
    })
}

fn shm(name: &str, range: Range, description: &str, get: fn(&mut ShmSettings) -> &mut f64) -> Var {
    Var::new(
        name,
        Causality::Parameter,
        description,
        Value::Real(
            real("s", Some("ms"), range),
            Access::read_write(
                move |m: &mut Fmu| *get(&mut m.shm),
                move |m, v| *get(&mut m.shm) = v,
            ),
        ),
    )
}

fn build() -> Vec<Var> {
    use Per::{Axis, Joint};
    let mut v = vec![
        Var::new(
            "controller",
            Causality::Parameter,
            "The controller",
            Value::enumeration::<ControllerKind>(
                |m: &mut Fmu| m.controller,
                |m, k| m.controller = k,
            ),
        ),
        Var::new(
            "plant",
            Causality::Parameter,
            "Where the plant runs",
            Value::enumeration::<PlantMode>(|m: &mut Fmu| m.plant, |m, p| m.plant = p),
        ),
    ];
    for key in [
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
        "path.lift_direction",
        "path.step_direction",
        "path.step_length",
        "path.step_height",
        "path.accel_time",
        "path.acceleration",
        "path.duration",
        "tj.kp",
        "tj.kd",
        "atj.gamma_pp",
        "atj.gamma_pi",
        "atj.gamma_dp",
        "atj.gamma_di",
        "atj.delta_p",
        "atj.delta_d",
        "atj.kp_init",
        "atj.kd_init",
        "atj.omega_n",
        "atj.zeta",
        "smc.lambda",
        "smc.eta",
        "smc.uncertainty_bound",
        "smc.boundary_layer",
    ] {
        v.extend(param(key));
    }
    v.extend(input3("q_meas", "rad", "deg", "Measured angle", |m| {
        &mut m.inputs.q
    }));
    v.extend(input3(
        "qd_meas",
        "rad/s",
        "deg/s",
        "Measured angular velocity",
        |m| &mut m.inputs.qd,
    ));
    v.extend(output3(
        "tau",
        "N.m",
        None,
        "Torque the controller computed at the start of the step just completed (with io_delay = 1 the plant holds it over the next period)",
        Joint,
        |v| v.sample.tau,
    ));
    v.extend(output3(
        "q",
        "rad",
        Some("deg"),
        "Angle at the current communication point",
        Joint,
        |v| v.sample.q,
    ));
    v.extend(output3(
        "qd",
        "rad/s",
        Some("deg/s"),
        "Angular velocity at the current communication point",
        Joint,
        |v| v.sample.qd,
    ));
    v.extend(output3(
        "p",
        "m",
        Some("mm"),
        "Foot position FK(q)",
        Axis,
        |v| v.sample.p,
    ));
    v.extend(output3(
        "p_d",
        "m",
        Some("mm"),
        "Desired foot position on the path",
        Axis,
        |v| v.sample.p_d,
    ));
    v.extend(output3(
        "e",
        "m",
        Some("mm"),
        "Tracking error p_d - p",
        Axis,
        |v| v.sample.e,
    ));
    v.extend(output3(
        "rmse",
        "m",
        Some("mm"),
        "Root mean square of e since t = 0 (eq. 26, trapezoid)",
        Axis,
        |v| v.summary.rmse,
    ));
    v.push(output(
        "rmse_norm",
        "m",
        Some("mm"),
        "Euclidean norm of the three RMSE components",
        |v| v.summary.rmse_norm,
    ));
    v.push(output(
        "energy",
        "J",
        None,
        "Control energy since t = 0: sum of |tau' dq| per period (eq. 27)",
        |v| v.summary.energy,
    ));
    v.extend(output3(
        "Kp",
        "N/m",
        None,
        "Proportional gain used for tau (ATJ adapts it; zero for SMC)",
        Axis,
        |v| v.sample.kp,
    ));
    v.extend(output3(
        "Kd",
        "N.s/m",
        None,
        "Derivative gain used for tau (ATJ adapts it; zero for SMC)",
        Axis,
        |v| v.sample.kd,
    ));
    // Added for plant = shm; appended to keep earlier value references stable.
    v.push(Var::new(
        "leg",
        Causality::Parameter,
        "The leg whose iceoryx2 services to use: quadleg/<leg>/plant/* and quadleg/<leg>/telemetry",
        Value::String(
            Access::read_write(|m: &mut Fmu| m.shm.leg.clone(), |m, s| m.shm.leg = s)
                .checked(|s: &String| LegName::new(s).map(|_| ()).map_err(|e| e.to_string())),
        ),
    ));
    v.push(Var::new(
        "telemetry",
        Causality::Parameter,
        "Publish a telemetry sample every tick on quadleg/<leg>/telemetry (always on when plant = shm)",
        Value::Boolean(Access::read_write(|m: &mut Fmu| m.shm.telemetry, |m, b| m.shm.telemetry = b)),
    ));
    let at_most = |max: f64| Range {
        min: Some(Bound {
            value: 0.0,
            inclusive: false,
        }),
        max: Some(Bound {
            value: max,
            inclusive: true,
        }),
    };
    v.push(shm(
        "shm_timeout",
        at_most(60.0),
        "How long a step waits for the plant process before it fails (plant = shm)",
        |s| &mut s.timeout,
    ));
    v.push(shm(
        "shm_spin",
        Range {
            min: Some(Bound {
                value: 0.0,
                inclusive: true,
            }),
            max: Some(Bound {
                value: 1.0,
                inclusive: true,
            }),
        },
        "How long a step busy-spins for the plant's answer before it blocks (plant = shm)",
        |s| &mut s.spin,
    ));
    // Added for bounded work and visible telemetry loss.
    v.push(fmu::max_step_ticks(|m: &mut Fmu| &mut m.max_step_ticks));
    v.push(Var::new(
        "telemetry_failures",
        Causality::Output,
        "Telemetry samples that could not be published since instantiation (the first failure is also logged as a warning)",
        Value::Integer(
            Range::ANY,
            Access::read(|m: &mut Fmu| Ok(i32::try_from(m.telemetry_failures).unwrap_or(i32::MAX))),
        ),
    ));
    // Added for the torque's I/O delay; appended to keep earlier value references stable.
    v.extend(param("io_delay"));
    // Added for the robustness map, which reads a run's whole summary from the FMU.
    v.extend(output3(
        "overshoot",
        "m",
        Some("mm"),
        "Overshoot since t = 0: how far the foot passed the path on the side opposite its initial error, zero when it did not (docs/model.md §6)",
        Axis,
        |v| v.summary.overshoot,
    ));
    v.extend(output3(
        "peak_torque",
        "N.m",
        None,
        "Largest |tau| applied since t = 0",
        Joint,
        |v| v.summary.peak_torque,
    ));
    v
}

/// The description the generic layer and `modelDescription.xml` use.
pub fn info() -> &'static ModelInfo<LegController> {
    static INFO: OnceLock<ModelInfo<LegController>> = OnceLock::new();
    INFO.get_or_init(|| {
        let header = fmu::header(
            "QuadLegController",
            "SMC, TJ and ATJ trajectory tracking for a 3-DOF quadruped leg (Shojaei, Rahmanei and Sadati), with an optional embedded RK4 plant",
            vec![EnumType::of::<ControllerKind>(), EnumType::of::<PlantMode>()],
        );
        ModelInfo::new(header, build())
    })
}

/// Every scenario parameter appears in the FMU, under the names the table gives.
pub fn parameters_are_all_variables() -> Result<(), String> {
    let info = info();
    for p in params::PARAMS {
        for name in p.fmi_names() {
            if !info.variables.iter().any(|v| v.name == name) {
                return Err(format!(
                    "parameter `{}` has no FMU variable `{name}`",
                    p.key
                ));
            }
        }
    }
    Ok(())
}
