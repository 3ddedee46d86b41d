//! The one table of tunable parameters: for each, its scenario key, its FMU
//! variable, unit, range and meaning. [`super::Config::validate`], the FMU's
//! variables and `docs/parameters.md` all read it, so a name or a range is written
//! once.
//!
//! The FMU names differ from the scenario keys where the paper's symbols read
//! better in a block mask (`smc.Phi` for `smc.boundary_layer`); this table is the
//! one place that maps them.

use std::fmt::Write as _;

use quadleg_fmi::{Bound, Range};
use quadleg_leg::{Link, PlantConfig, Vec3};

use super::Config;

/// Where a parameter's value lives in a [`Config`].
#[derive(Clone, Copy)]
pub enum Field {
    Real(fn(&mut Config) -> &mut f64),
    /// Three values along x, y, z: `name[1]` to `name[3]`.
    Vec3(fn(&mut Config) -> &mut Vec3),
    /// Three values, one per joint: `name[1]` to `name[3]`.
    Joints(fn(&mut Config) -> &mut Vec3),
    /// One value per link, `name[1]` to `name[3]`.
    Link(fn(&mut Link) -> &mut f64),
    /// A whole number.
    Count(fn(&mut Config) -> &mut u32),
}

/// One parameter.
#[derive(Clone, Copy)]
pub struct Param {
    /// The key in a scenario's `[model]` table; for links, the field of each link.
    pub key: &'static str,
    /// The FMU variable's name (without `[i]` for vectors).
    pub fmi: &'static str,
    pub unit: &'static str,
    pub display_unit: Option<&'static str>,
    pub range: Range,
    pub description: &'static str,
    pub field: Field,
}

const fn closed(value: f64) -> Option<Bound> {
    Some(Bound {
        value,
        inclusive: true,
    })
}

const fn open(value: f64) -> Option<Bound> {
    Some(Bound {
        value,
        inclusive: false,
    })
}

const ANY: Range = Range::ANY;
const POSITIVE: Range = Range {
    min: open(0.0),
    max: None,
};
const NON_NEGATIVE: Range = Range {
    min: closed(0.0),
    max: None,
};

/// The most control periods one run may have: it bounds initialization, which
/// checks every tick of the path, to well under a second.
pub const MAX_RUN_TICKS: u64 = 4_000_000;

/// The longest path, s.
pub const MAX_DURATION: f64 = 3600.0;

const fn p(
    key: &'static str,
    fmi: &'static str,
    (unit, display_unit): (&'static str, Option<&'static str>),
    range: Range,
    description: &'static str,
    field: Field,
) -> Param {
    Param {
        key,
        fmi,
        unit,
        display_unit,
        range,
        description,
        field,
    }
}

/// Every parameter, in the FMU's value-reference order.
#[rustfmt::skip]
pub const PARAMS: &[Param] = &[
    p("control_period", "control_period", ("s", Some("ms")),
      Range { min: closed(1e-5), max: closed(1.0) },
      "Control period T: the controller runs every T with zero-order hold",
      Field::Real(|c| &mut c.control_period)),
    p("plant.substeps", "plant_substeps", ("1", None),
      Range { min: closed(1.0), max: closed(PlantConfig::MAX_SUBSTEPS as f64) },
      "RK4 substeps of the embedded plant per control period",
      Field::Count(|c| &mut c.plant.substeps)),
    p("plant.mass_uncertainty", "mass_uncertainty", ("1", Some("%")),
      Range { min: open(-1.0), max: None },
      "Mass uncertainty u: the embedded plant's masses and inertias are nominal x (1 + u); SMC keeps the nominal model",
      Field::Real(|c| &mut c.plant.mass_uncertainty)),
    p("initial_deviation", "deviation", ("m", Some("mm")), ANY,
      "Initial foot deviation from the path start, p(0) = p_start + deviation",
      Field::Vec3(|c| &mut c.initial_deviation)),
    p("leg.gravity", "gravity", ("m/s2", None), ANY,
      "Gravitational acceleration in the base frame (x points up)",
      Field::Vec3(|c| &mut c.leg.gravity)),
    p("leg.links.mass", "leg.mass", ("kg", Some("g")), POSITIVE,
      "Mass of the link (nominal; the plant scales masses and inertias by 1 + mass_uncertainty)",
      Field::Link(|l| &mut l.mass)),
    p("leg.links.length", "leg.length", ("m", Some("mm")), POSITIVE,
      "Length of the link",
      Field::Link(|l| &mut l.length)),
    p("leg.links.com", "leg.com", ("m", Some("mm")), POSITIVE,
      "Distance from the link's joint to its centre of mass",
      Field::Link(|l| &mut l.com)),
    p("leg.links.inertia", "leg.inertia", ("kg.m2", None), POSITIVE,
      "Transverse inertia of the link about its centre of mass (nominal)",
      Field::Link(|l| &mut l.inertia)),
    p("path.start", "path.start", ("m", Some("mm")), ANY,
      "Desired foot position at t = 0",
      Field::Vec3(|c| &mut c.path.start)),
    p("path.lift_direction", "path.lift_direction", ("1", None), ANY,
      "Direction of the step height (normalised; not the zero vector)",
      Field::Vec3(|c| &mut c.path.lift_direction)),
    p("path.step_direction", "path.step_direction", ("1", None), ANY,
      "Direction of the step length (normalised; not the zero vector)",
      Field::Vec3(|c| &mut c.path.step_direction)),
    p("path.step_length", "path.step_length", ("m", Some("mm")), NON_NEGATIVE,
      "Step length S of the semi-ellipse",
      Field::Real(|c| &mut c.path.step_length)),
    p("path.step_height", "path.step_height", ("m", Some("mm")), NON_NEGATIVE,
      "Step height H of the semi-ellipse",
      Field::Real(|c| &mut c.path.step_height)),
    p("path.accel_time", "path.accel_time", ("s", None), POSITIVE,
      "Acceleration time t_a of the trapezoidal time law (eq. 28); at most half the duration",
      Field::Real(|c| &mut c.path.accel_time)),
    p("path.acceleration", "path.acceleration", ("m/s2", None), POSITIVE,
      "Acceleration a of the trapezoidal time law (eq. 28)",
      Field::Real(|c| &mut c.path.acceleration)),
    p("path.duration", "path.duration", ("s", None),
      Range { min: open(0.0), max: closed(MAX_DURATION) },
      "Duration t_f of the step: a whole number of control periods, at most 4,000,000 of them",
      Field::Real(|c| &mut c.path.duration)),
    p("tj.kp", "tj.Kp", ("N/m", None), NON_NEGATIVE,
      "TJ proportional gain K_p",
      Field::Vec3(|c| &mut c.tj.kp)),
    p("tj.kd", "tj.Kd", ("N.s/m", None), NON_NEGATIVE,
      "TJ derivative gain K_d",
      Field::Vec3(|c| &mut c.tj.kd)),
    p("atj.gamma_pp", "atj.Gamma_PP", ("N/m3", None), NON_NEGATIVE,
      "ATJ proportional adaptation rate Gamma_PP (eq. 19)",
      Field::Vec3(|c| &mut c.atj.gamma_pp)),
    p("atj.gamma_pi", "atj.Gamma_PI", ("N/m3", None), NON_NEGATIVE,
      "ATJ integral adaptation rate Gamma_PI (eqs. 20, 24)",
      Field::Vec3(|c| &mut c.atj.gamma_pi)),
    p("atj.gamma_dp", "atj.Gamma_dP", ("N.s3/m3", None), NON_NEGATIVE,
      "ATJ proportional adaptation rate Gamma_dP (eq. 21)",
      Field::Vec3(|c| &mut c.atj.gamma_dp)),
    p("atj.gamma_di", "atj.Gamma_dI", ("N.s3/m3", None), NON_NEGATIVE,
      "ATJ integral adaptation rate Gamma_dI (eq. 22)",
      Field::Vec3(|c| &mut c.atj.gamma_di)),
    p("atj.delta_p", "atj.delta_P", ("1/s", None), NON_NEGATIVE,
      "ATJ leakage delta_P of K_PI (eq. 20)",
      Field::Real(|c| &mut c.atj.delta_p)),
    p("atj.delta_d", "atj.delta_d", ("1/s", None), NON_NEGATIVE,
      "ATJ leakage delta_d of K_dI (eq. 22)",
      Field::Real(|c| &mut c.atj.delta_d)),
    p("atj.kp_init", "atj.Kp_init", ("N/m", None), NON_NEGATIVE,
      "ATJ initial K_PI",
      Field::Vec3(|c| &mut c.atj.kp_init)),
    p("atj.kd_init", "atj.Kd_init", ("N.s/m", None), NON_NEGATIVE,
      "ATJ initial K_dI",
      Field::Vec3(|c| &mut c.atj.kd_init)),
    p("atj.omega_n", "atj.omega_n", ("rad/s", None), POSITIVE,
      "Natural frequency of ATJ's reference model (eq. 25)",
      Field::Real(|c| &mut c.atj.omega_n)),
    p("atj.zeta", "atj.zeta", ("1", None), POSITIVE,
      "Damping ratio of ATJ's reference model (eq. 25)",
      Field::Real(|c| &mut c.atj.zeta)),
    p("smc.lambda", "smc.lambda", ("1/s", None), POSITIVE,
      "SMC sliding-surface slope lambda",
      Field::Joints(|c| &mut c.smc.lambda)),
    p("smc.eta", "smc.eta", ("rad/s2", None), NON_NEGATIVE,
      "SMC reaching rate eta",
      Field::Joints(|c| &mut c.smc.eta)),
    p("smc.uncertainty_bound", "smc.F_un", ("rad/s2", None), NON_NEGATIVE,
      "SMC uncertainty bound F_un; the switching gain is K = eta + F_un",
      Field::Joints(|c| &mut c.smc.uncertainty_bound)),
    p("smc.boundary_layer", "smc.Phi", ("rad/s", None), POSITIVE,
      "SMC boundary layer Phi of tanh(s / Phi)",
      Field::Real(|c| &mut c.smc.boundary_layer)),
    // Appended after the FMU's earlier variables, so their value references stay.
    p("io_delay", "io_delay", ("1", None),
      Range { min: closed(0.0), max: closed(1.0) },
      "Torque delay in control periods: 0 holds tau_k over [t_k, t_k+1]; 1 holds tau_k-1 there (zero over the first period), as a computation delay or a Jacobi co-simulation master does",
      Field::Count(|c| &mut c.io_delay)),
];

impl Param {
    /// The parameter with scenario key `key`.
    ///
    /// # Panics
    /// When no parameter has that key: a typo in the code that asks.
    pub fn by_key(key: &str) -> &'static Param {
        PARAMS
            .iter()
            .find(|p| p.key == key)
            .unwrap_or_else(|| panic!("no parameter `{key}`"))
    }

    /// Each value of this parameter in `config`, with the name it goes by in
    /// messages: `key`, or `key[i]` for vectors and `leg.links[i].field` for links.
    pub fn values(&self, config: &Config) -> Vec<(String, f64)> {
        let mut c = config.clone();
        match self.field {
            Field::Real(get) => vec![(self.key.to_owned(), *get(&mut c))],
            Field::Count(get) => vec![(self.key.to_owned(), f64::from(*get(&mut c)))],
            Field::Vec3(get) | Field::Joints(get) => {
                let v = *get(&mut c);
                (0..3)
                    .map(|i| (format!("{}[{}]", self.key, i + 1), v[i]))
                    .collect()
            }
            Field::Link(get) => {
                let field = self.key.rsplit('.').next().unwrap_or(self.key);
                (0..3)
                    .map(|i| {
                        (
                            format!("leg.links[{}].{field}", i + 1),
                            *get(&mut c.leg.links[i]),
                        )
                    })
                    .collect()
            }
        }
    }

    /// The default as written in the docs.
    fn default_text(&self) -> String {
        let values: Vec<String> = self
            .values(&Config::default())
            .into_iter()
            .map(|(_, v)| format!("{v}"))
            .collect();
        if values.len() == 1 {
            values[0].clone()
        } else {
            format!("({})", values.join(", "))
        }
    }

    /// The FMU variables this parameter becomes.
    pub fn fmi_names(&self) -> Vec<String> {
        match self.field {
            Field::Real(_) | Field::Count(_) => vec![self.fmi.to_owned()],
            Field::Vec3(_) | Field::Joints(_) | Field::Link(_) => {
                (1..=3).map(|i| format!("{}[{i}]", self.fmi)).collect()
            }
        }
    }
}

/// `docs/parameters.md`: the table, for people.
pub fn markdown() -> String {
    let mut s = String::from(
        "# Parameters\n\n\
         Generated from `core/src/config/params.rs` by `cargo xtask fmu`; a test fails when this copy is stale.\n\n\
         Each parameter has one range, checked by the scenario loader and by the FMU alike. \
         In a scenario file, set it under `[model]` by its key (link parameters as \
         `[[model.leg.links]]` entries); in the FMU, by its variable. \
         Ranges are written as intervals: `(0, ∞)` excludes zero, `[1, 100]` includes both ends.\n\n\
         | scenario key | FMU variable | unit | default | range | meaning |\n\
         |---|---|---|---|---|---|\n",
    );
    for p in PARAMS {
        let fmi = match p.field {
            Field::Real(_) | Field::Count(_) => format!("`{}`", p.fmi),
            Field::Vec3(_) | Field::Joints(_) | Field::Link(_) => format!("`{}[1..3]`", p.fmi),
        };
        let key = match p.field {
            Field::Link(_) => format!(
                "`leg.links[i].{}`",
                p.key.rsplit('.').next().unwrap_or(p.key)
            ),
            _ => format!("`{}`", p.key),
        };
        let _ = writeln!(
            s,
            "| {key} | {fmi} | {} | {} | {} | {} |",
            p.unit,
            p.default_text(),
            p.range,
            p.description
        );
    }
    s
}

/// The parameter that the FMU name `name` (`control_period`, `tj.Kp[2]`, or
/// `tj.Kp` for all three elements) belongs to, and the elements it names.
fn by_fmi_name(name: &str) -> Result<(&'static Param, std::ops::Range<usize>), String> {
    let (base, element) = match name.strip_suffix(']').and_then(|s| s.split_once('[')) {
        Some((base, i)) => match i {
            "1" | "2" | "3" => (base, Some(i.as_bytes()[0] - b'1')),
            _ => return Err(format!("`{name}`: the element must be [1], [2] or [3]")),
        },
        None => (name, None),
    };
    let param = PARAMS
        .iter()
        .find(|p| p.fmi == base)
        .ok_or_else(|| format!("`{name}` is not an FMU parameter of the model"))?;
    let scalar = matches!(param.field, Field::Real(_) | Field::Count(_));
    match (element, scalar) {
        (Some(_), true) => Err(format!("`{name}`: `{base}` is a scalar, with no elements")),
        (Some(i), false) => Ok((param, usize::from(i)..usize::from(i) + 1)),
        (None, true) => Ok((param, 0..1)),
        (None, false) => Ok((param, 0..3)),
    }
}

/// The FMU variables that `name` sets: itself, or a vector's elements.
pub fn fmi_elements(name: &str) -> Result<Vec<String>, String> {
    let (param, elements) = by_fmi_name(name)?;
    let all = param.fmi_names();
    Ok(if all.len() == 1 {
        all
    } else {
        all[elements].to_vec()
    })
}

/// Sets the FMU parameter `name` (`control_period`, `tj.Kp[2]`, or `tj.Kp` for all
/// three elements) in `config`: the robustness map names its axes this way, so a
/// grid means the same to the FMU and to the study.
pub fn set_by_fmi_name(config: &mut Config, name: &str, value: f64) -> Result<(), String> {
    let (param, elements) = by_fmi_name(name)?;
    match param.field {
        Field::Real(get) => *get(config) = value,
        Field::Count(get) => {
            if value.fract() != 0.0 || !(0.0..=f64::from(u32::MAX)).contains(&value) {
                return Err(format!("`{name}` = {value}: must be a whole number"));
            }
            *get(config) = value as u32;
        }
        Field::Vec3(get) | Field::Joints(get) => elements.for_each(|i| get(config)[i] = value),
        Field::Link(get) => elements.for_each(|i| *get(&mut config.leg.links[i]) = value),
    }
    Ok(())
}
