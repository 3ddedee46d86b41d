//! The FMU's variable table: the one definition of every variable's name, value
//! reference, type, causality, start value, unit and meaning, and of where its value
//! lives. `modelDescription.xml` is generated from it.
//!
//! Value references are the 1-based positions in this table: add new variables at
//! the end so existing references stay stable.

use std::sync::OnceLock;

use quadleg_plant::{Link, Vec3};

use super::View;
use super::links::ShmSettings;
use crate::config::Config;
use crate::fmi2::description::{
    Causality, EnumType, ModelInfo, Start, Unit, VarType, Variability, Variable,
};

/// Where a variable's value lives.
#[derive(Clone, Copy)]
pub enum Binding {
    Param(fn(&mut Config) -> &mut f64),
    ParamVec(fn(&mut Config) -> &mut Vec3, usize),
    LinkParam(fn(&mut Link) -> &mut f64, usize),
    Substeps,
    Controller,
    Plant,
    Shm(fn(&mut ShmSettings) -> &mut f64),
    Leg,
    Telemetry,
    Input(Input, usize),
    Output(fn(&View) -> f64),
    OutputVec(fn(&View) -> Vec3, usize),
}

#[derive(Clone, Copy, PartialEq, Eq)]
pub enum Input {
    Q,
    Qd,
}

/// The values a Real parameter may take, beyond being finite.
#[derive(Clone, Copy, PartialEq, Eq)]
pub enum Domain {
    Any,
    NonNegative,
    Positive,
    /// Mass uncertainty: the masses (1 + u) must stay positive.
    AboveMinusOne,
}

pub struct Entry {
    pub var: Variable,
    pub binding: Binding,
    pub domain: Domain,
}

pub const LOG_CATEGORIES: [(&str, &str); 3] = [
    (
        "logStatusError",
        "Errors: bad arguments, illegal call sequences, failed steps. Always logged.",
    ),
    ("logStatusWarning", "Warnings and discards. Always logged."),
    ("logCalls", "Every FMI call, when debug logging is on."),
];

fn units() -> Vec<Unit> {
    let u = |name, kg, m, s, rad, display: &[(&'static str, f64)]| Unit {
        name,
        kg,
        m,
        s,
        rad,
        display: display.to_vec(),
    };
    let deg = 180.0 / std::f64::consts::PI;
    vec![
        u("1", 0, 0, 0, 0, &[("%", 100.0)]),
        u("m", 0, 1, 0, 0, &[("mm", 1000.0)]),
        u("s", 0, 0, 1, 0, &[("ms", 1000.0)]),
        u("1/s", 0, 0, -1, 0, &[]),
        u("kg", 1, 0, 0, 0, &[("g", 1000.0)]),
        u("kg.m2", 1, 2, 0, 0, &[]),
        u("m/s2", 0, 1, -2, 0, &[]),
        u("rad", 0, 0, 0, 1, &[("deg", deg)]),
        u("rad/s", 0, 0, -1, 1, &[("deg/s", deg)]),
        u("rad/s2", 0, 0, -2, 1, &[("deg/s2", deg)]),
        u("N.m", 1, 2, -2, 0, &[]),
        u("J", 1, 2, -2, 0, &[]),
        u("N/m", 1, 0, -2, 0, &[]),
        u("N.s/m", 1, 0, -1, 0, &[]),
        u("N/m3", 1, -2, -2, 0, &[]),
        u("N.s3/m3", 1, -2, 1, 0, &[]),
    ]
}

fn enums() -> Vec<EnumType> {
    vec![
        EnumType {
            name: "Controller",
            description: "The trajectory-tracking controller",
            items: vec![
                (
                    "SMC",
                    1,
                    "sliding mode control in joint space (paper eqs. 3-11)",
                ),
                ("TJ", 2, "transpose Jacobian (paper eq. 12)"),
                ("ATJ", 3, "adaptive transpose Jacobian (paper eqs. 16-25)"),
            ],
        },
        EnumType {
            name: "PlantMode",
            description: "Where the leg's plant runs",
            items: vec![
                (
                    "embedded",
                    1,
                    "inside the FMU: the paper's closed loop, no inputs needed",
                ),
                (
                    "external",
                    2,
                    "outside: the FMU is a pure controller from q_meas, qd_meas to tau",
                ),
            ],
        },
    ]
}

/// Builds the table; `table()` keeps it.
struct Builder {
    entries: Vec<Entry>,
    defaults: Config,
}

const AXES: [&str; 3] = ["x", "y", "z"];

/// Causality and start value of a Real.
#[derive(Clone, Copy)]
enum Role {
    Parameter(f64),
    Input,
    Output,
}

/// A variable with no start value, unit or range yet.
fn plain(name: String, var_type: VarType, causality: Causality, description: String) -> Variable {
    let variability = match causality {
        Causality::Parameter => Variability::Fixed,
        Causality::Input | Causality::Output => match var_type {
            VarType::Real => Variability::Continuous,
            _ => Variability::Discrete,
        },
    };
    Variable {
        name,
        value_reference: 0,
        var_type,
        causality,
        variability,
        start: None,
        unit: None,
        display_unit: None,
        min: None,
        max: None,
        description,
    }
}

impl Builder {
    /// Appends `var` with the next value reference; a Real's domain sets its `min`.
    fn push(&mut self, mut var: Variable, domain: Domain, binding: Binding) {
        var.value_reference = self.entries.len() as u32 + 1;
        if var.var_type == VarType::Real {
            var.min = match domain {
                Domain::NonNegative | Domain::Positive => Some(0.0),
                Domain::AboveMinusOne => Some(-1.0),
                Domain::Any => None,
            };
        }
        self.entries.push(Entry {
            var,
            binding,
            domain,
        });
    }

    /// A Real with unit `(unit, display unit)`; `role` gives causality and start value.
    fn real(
        &mut self,
        name: String,
        role: Role,
        (unit, display): (&'static str, Option<&'static str>),
        domain: Domain,
        description: String,
        binding: Binding,
    ) {
        let (causality, start) = match role {
            Role::Parameter(x) => (Causality::Parameter, Some(Start::Real(x))),
            Role::Input => (Causality::Input, Some(Start::Real(0.0))),
            Role::Output => (Causality::Output, None),
        };
        let var = Variable {
            start,
            unit: Some(unit),
            display_unit: display,
            ..plain(name, VarType::Real, causality, description)
        };
        self.push(var, domain, binding);
    }

    fn param(
        &mut self,
        name: &str,
        unit: &'static str,
        display: Option<&'static str>,
        domain: Domain,
        description: &str,
        get: fn(&mut Config) -> &mut f64,
    ) {
        let start = *get(&mut self.defaults);
        self.real(
            name.into(),
            Role::Parameter(start),
            (unit, display),
            domain,
            description.into(),
            Binding::Param(get),
        );
    }

    /// A 3-vector parameter as `name[1]`, `name[2]`, `name[3]`; `what(i)` describes element i.
    fn param3(
        &mut self,
        name: &str,
        unit: &'static str,
        display: Option<&'static str>,
        domain: Domain,
        what: impl Fn(usize) -> String,
        get: fn(&mut Config) -> &mut Vec3,
    ) {
        for i in 0..3 {
            let start = get(&mut self.defaults)[i];
            self.real(
                format!("{name}[{}]", i + 1),
                Role::Parameter(start),
                (unit, display),
                domain,
                what(i),
                Binding::ParamVec(get, i),
            );
        }
    }

    fn link3(
        &mut self,
        name: &str,
        unit: &'static str,
        display: Option<&'static str>,
        what: &str,
        get: fn(&mut Link) -> &mut f64,
    ) {
        for i in 0..3 {
            let start = *get(&mut self.defaults.leg.links[i]);
            let description = format!(
                "{what} of link {} (nominal; the plant scales masses and inertias by 1 + mass_uncertainty)",
                i + 1
            );
            self.real(
                format!("leg.{name}[{}]", i + 1),
                Role::Parameter(start),
                (unit, display),
                Domain::Positive,
                description,
                Binding::LinkParam(get, i),
            );
        }
    }

    fn integer(
        &mut self,
        name: &str,
        var_type: VarType,
        start: i32,
        description: &str,
        binding: Binding,
    ) {
        let var = Variable {
            start: Some(Start::Integer(start)),
            ..plain(
                name.into(),
                var_type,
                Causality::Parameter,
                description.into(),
            )
        };
        self.push(var, Domain::Any, binding);
    }

    fn text(&mut self, name: &str, start: &str, description: &str, binding: Binding) {
        let var = Variable {
            start: Some(Start::String(start.into())),
            ..plain(
                name.into(),
                VarType::String,
                Causality::Parameter,
                description.into(),
            )
        };
        self.push(var, Domain::Any, binding);
    }

    fn flag(&mut self, name: &str, start: bool, description: &str, binding: Binding) {
        let var = Variable {
            start: Some(Start::Boolean(start)),
            ..plain(
                name.into(),
                VarType::Boolean,
                Causality::Parameter,
                description.into(),
            )
        };
        self.push(var, Domain::Any, binding);
    }

    fn shm(
        &mut self,
        name: &str,
        domain: Domain,
        description: &str,
        get: fn(&mut ShmSettings) -> &mut f64,
    ) {
        let start = *get(&mut ShmSettings::default());
        self.real(
            name.into(),
            Role::Parameter(start),
            ("s", Some("ms")),
            domain,
            description.into(),
            Binding::Shm(get),
        );
    }

    fn output(
        &mut self,
        name: &str,
        unit: &'static str,
        display: Option<&'static str>,
        description: &str,
        get: fn(&View) -> f64,
    ) {
        self.real(
            name.into(),
            Role::Output,
            (unit, display),
            Domain::Any,
            description.into(),
            Binding::Output(get),
        );
    }

    fn output3(
        &mut self,
        name: &str,
        unit: &'static str,
        display: Option<&'static str>,
        what: impl Fn(usize) -> String,
        get: fn(&View) -> Vec3,
    ) {
        for i in 0..3 {
            self.real(
                format!("{name}[{}]", i + 1),
                Role::Output,
                (unit, display),
                Domain::Any,
                what(i),
                Binding::OutputVec(get, i),
            );
        }
    }

    fn input3(
        &mut self,
        name: &str,
        unit: &'static str,
        display: &'static str,
        what: &str,
        input: Input,
    ) {
        for i in 0..3 {
            let description = format!("{what} of joint {} (used when plant = external)", i + 1);
            self.real(
                format!("{name}[{}]", i + 1),
                Role::Input,
                (unit, Some(display)),
                Domain::Any,
                description,
                Binding::Input(input, i),
            );
        }
    }
}

fn joint(what: &'static str) -> impl Fn(usize) -> String {
    move |i| format!("{what} of joint {}", i + 1)
}

fn axis(what: &'static str) -> impl Fn(usize) -> String {
    move |i| format!("{what}, {} component", AXES[i])
}

fn build() -> Vec<Entry> {
    use Domain::*;
    let mut b = Builder {
        entries: Vec::new(),
        defaults: Config::default(),
    };
    b.integer(
        "controller",
        VarType::Enumeration("Controller"),
        3,
        "The controller: SMC = 1, TJ = 2, ATJ = 3",
        Binding::Controller,
    );
    b.integer("plant", VarType::Enumeration("PlantMode"), 1, "Where the plant runs: embedded = 1 (inside the FMU) or external = 2 (inputs q_meas, qd_meas)", Binding::Plant);
    b.param(
        "control_period",
        "s",
        Some("ms"),
        Positive,
        "Control period T: the controller runs every T with zero-order hold",
        |c| &mut c.control_period,
    );
    b.integer(
        "plant_substeps",
        VarType::Integer,
        10,
        "RK4 substeps of the embedded plant per control period (at least 1)",
        Binding::Substeps,
    );
    b.param("mass_uncertainty", "1", Some("%"), AboveMinusOne, "Mass uncertainty u: the embedded plant's masses and inertias are nominal x (1 + u); SMC keeps the nominal model", |c| &mut c.plant.mass_uncertainty);
    b.param3(
        "deviation",
        "m",
        Some("mm"),
        Any,
        axis("Initial foot deviation from the path start, p(0) = p_start + deviation"),
        |c| &mut c.initial_deviation,
    );
    b.param3(
        "gravity",
        "m/s2",
        None,
        Any,
        axis("Gravitational acceleration in the base frame (x points up)"),
        |c| &mut c.leg.gravity,
    );
    b.link3("mass", "kg", Some("g"), "Mass", |l| &mut l.mass);
    b.link3("length", "m", Some("mm"), "Length", |l| &mut l.length);
    b.link3(
        "com",
        "m",
        Some("mm"),
        "Distance from the joint to the centre of mass",
        |l| &mut l.com,
    );
    b.link3(
        "inertia",
        "kg.m2",
        None,
        "Transverse inertia about the centre of mass",
        |l| &mut l.inertia,
    );
    b.param3(
        "path.start",
        "m",
        Some("mm"),
        Any,
        axis("Desired foot position at t = 0"),
        |c| &mut c.path.start,
    );
    b.param3(
        "path.lift_direction",
        "1",
        None,
        Any,
        axis("Direction of the step height (normalised)"),
        |c| &mut c.path.lift_direction,
    );
    b.param3(
        "path.step_direction",
        "1",
        None,
        Any,
        axis("Direction of the step length (normalised)"),
        |c| &mut c.path.step_direction,
    );
    b.param(
        "path.step_length",
        "m",
        Some("mm"),
        NonNegative,
        "Step length S of the semi-ellipse",
        |c| &mut c.path.step_length,
    );
    b.param(
        "path.step_height",
        "m",
        Some("mm"),
        NonNegative,
        "Step height H of the semi-ellipse",
        |c| &mut c.path.step_height,
    );
    b.param(
        "path.accel_time",
        "s",
        None,
        Positive,
        "Acceleration time t_a of the trapezoidal time law (eq. 28)",
        |c| &mut c.path.accel_time,
    );
    b.param(
        "path.acceleration",
        "m/s2",
        None,
        Positive,
        "Acceleration a of the trapezoidal time law (eq. 28)",
        |c| &mut c.path.acceleration,
    );
    b.param(
        "path.duration",
        "s",
        None,
        Positive,
        "Duration t_f of the step; a whole number of control periods",
        |c| &mut c.path.duration,
    );
    b.param3(
        "tj.Kp",
        "N/m",
        None,
        NonNegative,
        axis("TJ proportional gain K_p"),
        |c| &mut c.tj.kp,
    );
    b.param3(
        "tj.Kd",
        "N.s/m",
        None,
        NonNegative,
        axis("TJ derivative gain K_d"),
        |c| &mut c.tj.kd,
    );
    b.param3(
        "atj.Gamma_PP",
        "N/m3",
        None,
        NonNegative,
        axis("ATJ proportional adaptation rate Gamma_PP (eq. 19)"),
        |c| &mut c.atj.gamma_pp,
    );
    b.param3(
        "atj.Gamma_PI",
        "N/m3",
        None,
        NonNegative,
        axis("ATJ integral adaptation rate Gamma_PI (eqs. 20, 24)"),
        |c| &mut c.atj.gamma_pi,
    );
    b.param3(
        "atj.Gamma_dP",
        "N.s3/m3",
        None,
        NonNegative,
        axis("ATJ proportional adaptation rate Gamma_dP (eq. 21)"),
        |c| &mut c.atj.gamma_dp,
    );
    b.param3(
        "atj.Gamma_dI",
        "N.s3/m3",
        None,
        NonNegative,
        axis("ATJ integral adaptation rate Gamma_dI (eq. 22)"),
        |c| &mut c.atj.gamma_di,
    );
    b.param(
        "atj.delta_P",
        "1/s",
        None,
        NonNegative,
        "ATJ leakage delta_P of K_PI (eq. 20)",
        |c| &mut c.atj.delta_p,
    );
    b.param(
        "atj.delta_d",
        "1/s",
        None,
        NonNegative,
        "ATJ leakage delta_d of K_dI (eq. 22)",
        |c| &mut c.atj.delta_d,
    );
    b.param3(
        "atj.Kp_init",
        "N/m",
        None,
        NonNegative,
        axis("ATJ initial K_PI"),
        |c| &mut c.atj.kp_init,
    );
    b.param3(
        "atj.Kd_init",
        "N.s/m",
        None,
        NonNegative,
        axis("ATJ initial K_dI"),
        |c| &mut c.atj.kd_init,
    );
    b.param(
        "atj.omega_n",
        "rad/s",
        None,
        Positive,
        "Natural frequency of ATJ's reference model (eq. 25)",
        |c| &mut c.atj.omega_n,
    );
    b.param(
        "atj.zeta",
        "1",
        None,
        Positive,
        "Damping ratio of ATJ's reference model (eq. 25)",
        |c| &mut c.atj.zeta,
    );
    b.param3(
        "smc.lambda",
        "1/s",
        None,
        Positive,
        joint("SMC sliding-surface slope lambda"),
        |c| &mut c.smc.lambda,
    );
    b.param3(
        "smc.eta",
        "rad/s2",
        None,
        NonNegative,
        joint("SMC reaching rate eta"),
        |c| &mut c.smc.eta,
    );
    b.param3(
        "smc.F_un",
        "rad/s2",
        None,
        NonNegative,
        joint("SMC uncertainty bound F_un; the switching gain is K = eta + F_un"),
        |c| &mut c.smc.uncertainty_bound,
    );
    b.param(
        "smc.Phi",
        "rad/s",
        None,
        Positive,
        "SMC boundary layer Phi of tanh(s / Phi)",
        |c| &mut c.smc.boundary_layer,
    );
    b.input3("q_meas", "rad", "deg", "Measured angle", Input::Q);
    b.input3(
        "qd_meas",
        "rad/s",
        "deg/s",
        "Measured angular velocity",
        Input::Qd,
    );
    b.output3(
        "tau",
        "N.m",
        None,
        joint("Torque held over the step just completed"),
        |v| v.sample.tau,
    );
    b.output3(
        "q",
        "rad",
        Some("deg"),
        joint("Angle at the current communication point"),
        |v| v.sample.q,
    );
    b.output3(
        "qd",
        "rad/s",
        Some("deg/s"),
        joint("Angular velocity at the current communication point"),
        |v| v.sample.qd,
    );
    b.output3("p", "m", Some("mm"), axis("Foot position FK(q)"), |v| {
        v.sample.p
    });
    b.output3(
        "p_d",
        "m",
        Some("mm"),
        axis("Desired foot position on the path"),
        |v| v.sample.p_d,
    );
    b.output3("e", "m", Some("mm"), axis("Tracking error p_d - p"), |v| {
        v.sample.e
    });
    b.output3(
        "rmse",
        "m",
        Some("mm"),
        axis("Root mean square of e since t = 0 (eq. 26, trapezoid)"),
        |v| v.summary.rmse,
    );
    b.output(
        "rmse_norm",
        "m",
        Some("mm"),
        "Euclidean norm of the three RMSE components",
        |v| v.summary.rmse_norm,
    );
    b.output(
        "energy",
        "J",
        None,
        "Control energy since t = 0: sum of |tau' dq| per period (eq. 27)",
        |v| v.summary.energy,
    );
    b.output3(
        "Kp",
        "N/m",
        None,
        axis("Proportional gain used for tau (ATJ adapts it; zero for SMC)"),
        |v| v.sample.kp,
    );
    b.output3(
        "Kd",
        "N.s/m",
        None,
        axis("Derivative gain used for tau (ATJ adapts it; zero for SMC)"),
        |v| v.sample.kd,
    );
    // Added for plant = shm; appended to keep earlier value references stable.
    b.text(
        "leg",
        "leg0",
        "The leg whose iceoryx2 services to use: quadleg/<leg>/plant/* and quadleg/<leg>/telemetry",
        Binding::Leg,
    );
    b.flag("telemetry", false, "Publish a telemetry sample every tick on quadleg/<leg>/telemetry (always on when plant = shm)", Binding::Telemetry);
    b.shm(
        "shm_timeout",
        Positive,
        "How long a step waits for the plant process before it fails (plant = shm)",
        |s| &mut s.timeout,
    );
    b.shm(
        "shm_spin",
        NonNegative,
        "How long a step busy-spins for the plant's answer before it blocks (plant = shm)",
        |s| &mut s.spin,
    );
    b.entries
}

/// The table, built once.
pub fn table() -> &'static [Entry] {
    static TABLE: OnceLock<Vec<Entry>> = OnceLock::new();
    TABLE.get_or_init(build)
}

/// The table's entry for a variable the generic layer already resolved.
pub fn entry(var: &Variable) -> &'static Entry {
    &table()[var.value_reference as usize - 1]
}

/// The description the generic layer and `modelDescription.xml` use.
pub fn info() -> &'static ModelInfo {
    static INFO: OnceLock<ModelInfo> = OnceLock::new();
    INFO.get_or_init(|| {
        let defaults = Config::default();
        ModelInfo {
            model_name: "QuadLegController",
            model_identifier: "QuadLegController",
            description: "SMC, TJ and ATJ trajectory tracking for a 3-DOF quadruped leg (Shojaei, Rahmanei and Sadati), with an optional embedded RK4 plant",
            version: env!("CARGO_PKG_VERSION"),
            generation_tool: format!("quadleg {}", env!("CARGO_PKG_VERSION")),
            log_categories: LOG_CATEGORIES.to_vec(),
            units: units(),
            enums: enums(),
            default_experiment: (0.0, defaults.path.duration, defaults.control_period),
            variables: table().iter().map(|e| e.var.clone()).collect(),
        }
    })
}
