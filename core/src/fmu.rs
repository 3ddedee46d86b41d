//! What the leg's FMUs share, so that the controller and the plant FMU declare a
//! parameter, a unit or the control grid once: the parameter table seen as FMU
//! variables, the unit table, and how a communication step splits into control
//! periods.
//!
//! It lives here, not in an FMU crate, because each FMU crate exports the FMI
//! symbols of its own model: one FMU crate linking another would export both.

use quadleg_fmi::{
    Access, Bound, Capabilities, Causality, DefaultExperiment, EnumType, Header, LogCategory,
    Number, Range, RealAttributes, Unit, Value, Variable,
};

use crate::config::Config;
use crate::config::params::{Field, Param};
use quadleg_leg::Vec3;

const AXES: [&str; 3] = ["x", "y", "z"];

/// The most control periods one doStep may take, and the default: they bound a
/// step's work whatever the host asks (h = 1e300 is refused, not run).
pub const MAX_STEP_TICKS: i32 = 1_000_000;
pub const DEFAULT_STEP_TICKS: i32 = 100_000;

/// Every unit the leg's FMUs use, with display units.
pub fn units() -> Vec<Unit> {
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

pub fn real(
    unit: &'static str,
    display_unit: Option<&'static str>,
    range: Range,
) -> RealAttributes {
    RealAttributes {
        unit: Some(unit),
        display_unit,
        range,
    }
}

/// The elements `name[1]`…`name[3]` of a 3-vector output: element i reads
/// component i of what `get` returns and is described by `describe(i)`. Both
/// FMUs declare their vector outputs through this.
pub fn output3<M: 'static>(
    name: &str,
    unit: &'static str,
    display_unit: Option<&'static str>,
    what: &str,
    describe: impl Fn(usize) -> String,
    get: impl Fn(&mut M) -> quadleg_fmi::Result<Vec3> + Clone + Send + Sync + 'static,
) -> Vec<Variable<M>> {
    (0..3)
        .map(|i| {
            let get = get.clone();
            Variable::new(
                format!("{name}[{}]", i + 1),
                Causality::Output,
                describe(i),
                Value::Real(
                    real(unit, display_unit, Range::ANY),
                    Access::read(move |m: &mut M| Ok(get(m)?[i])),
                ),
            )
            .element(name, i, 3, what)
        })
        .collect()
}

/// The whole numbers `[min, max]`.
pub fn whole(min: i32, max: i32) -> Range {
    let b = |v: i32| {
        Some(Bound {
            value: f64::from(v),
            inclusive: true,
        })
    };
    Range {
        min: b(min),
        max: b(max),
    }
}

/// The FMU variables of the scenario parameter `key`, for a model whose
/// configuration `config` reaches.
pub fn param<M: 'static>(key: &str, config: fn(&mut M) -> &mut Config) -> Vec<Variable<M>> {
    let p: &'static Param = Param::by_key(key);
    let attrs = || real(p.unit, p.display_unit, p.range);
    let names = p.fmi_names();
    match p.field {
        Field::Real(get) => vec![Variable::new(
            p.fmi,
            Causality::Parameter,
            p.description,
            Value::Real(
                attrs(),
                Access::read_write(
                    move |m: &mut M| *get(config(m)),
                    move |m, v| *get(config(m)) = v,
                ),
            ),
        )],
        Field::Count(get) => vec![Variable::new(
            p.fmi,
            Causality::Parameter,
            p.description,
            Value::Integer(
                p.range,
                Access::read_write(
                    move |m: &mut M| i32::try_from(*get(config(m))).unwrap_or(i32::MAX),
                    // The range checked v >= its minimum, which is not negative.
                    move |m, v| *get(config(m)) = v.unsigned_abs(),
                ),
            ),
        )],
        Field::Vec3(get) | Field::Joints(get) => (0..3)
            .map(|i| {
                let which = match p.field {
                    Field::Joints(_) => format!("joint {}", i + 1),
                    _ => format!("{} component", AXES[i]),
                };
                Variable::new(
                    names[i].clone(),
                    Causality::Parameter,
                    format!("{}, {which}", p.description),
                    Value::Real(
                        attrs(),
                        Access::read_write(
                            move |m: &mut M| get(config(m))[i],
                            move |m, v| get(config(m))[i] = v,
                        ),
                    ),
                )
                .element(p.fmi, i, 3, p.description)
            })
            .collect(),
        Field::Link(get) => (0..3)
            .map(|i| {
                Variable::new(
                    names[i].clone(),
                    Causality::Parameter,
                    format!("{}, link {}", p.description, i + 1),
                    Value::Real(
                        attrs(),
                        Access::read_write(
                            move |m: &mut M| *get(&mut config(m).leg.links[i]),
                            move |m, v| *get(&mut config(m).leg.links[i]) = v,
                        ),
                    ),
                )
                .element(p.fmi, i, 3, format!("{}, per link", p.description))
            })
            .collect(),
    }
}

/// The parameter `max_step_ticks`, which bounds one doStep's work.
pub fn max_step_ticks<M: 'static>(field: fn(&mut M) -> &mut i32) -> Variable<M> {
    Variable::new(
        "max_step_ticks",
        Causality::Parameter,
        "The most control periods one doStep may take; a longer step is an error, so every call returns in bounded time",
        Value::Integer(
            whole(1, MAX_STEP_TICKS),
            Access::read_write(move |m: &mut M| *field(m), move |m, n| *field(m) = n),
        ),
    )
}

/// The header of one of the leg's FMUs: everything but the name, the description
/// and the enumerations is the same for both, so it is written once.
pub fn header(name: &'static str, description: &'static str, enums: Vec<EnumType>) -> Header {
    let defaults = Config::default();
    Header {
        model_name: name,
        model_identifier: name,
        description,
        version: env!("CARGO_PKG_VERSION"),
        generation_tool: format!("quadleg {}", env!("CARGO_PKG_VERSION")),
        capabilities: Capabilities {
            can_handle_variable_communication_step_size: true,
            can_get_and_set_fmu_state: true,
            can_serialize_fmu_state: true,
            can_be_instantiated_only_once_per_process: false,
        },
        log_categories: LogCategory::LAYER.to_vec(),
        units: units(),
        enums,
        default_experiment: DefaultExperiment {
            start_time: 0.0,
            stop_time: defaults.path.duration,
            step_size: defaults.control_period,
        },
    }
}

/// The number of control periods in a communication step of `step` seconds, or
/// why the step is refused: longer than `max_ticks` periods (checked first, so
/// that h = 1e300 is refused before anything else), or not a whole multiple of the
/// period.
pub fn ticks_in_step(step: f64, period: f64, max_ticks: i32) -> Result<u64, String> {
    let ratio = step / period;
    if ratio.is_nan() || ratio > f64::from(max_ticks) + 0.5 {
        return Err(format!(
            "communicationStepSize = {} s is {} control periods of {} s; one step may take at most max_step_ticks = {max_ticks} control periods",
            Number(step),
            Number(ratio),
            Number(period),
        ));
    }
    let ticks = ratio.round();
    if ticks < 1.0 || (ratio - ticks).abs() > 1e-6 * ratio.max(1.0) {
        return Err(format!(
            "communicationStepSize = {step} s is not a whole multiple of control_period = {period} s"
        ));
    }
    // A whole number in [1, max_ticks].
    Ok(ticks as u64)
}

#[cfg(test)]
mod tests {
    use super::ticks_in_step;

    #[test]
    fn a_step_is_a_bounded_whole_number_of_periods() {
        assert_eq!(ticks_in_step(3e-3, 1e-3, 10), Ok(3));
        assert_eq!(ticks_in_step(1e-3 * (1.0 + 1e-9), 1e-3, 10), Ok(1));
        let long = ticks_in_step(1e300, 1e-3, 10).unwrap_err();
        assert!(long.contains("max_step_ticks = 10"), "{long}");
        assert!(ticks_in_step(f64::NAN, 1e-3, 10).is_err());
        let part = ticks_in_step(1.5e-3, 1e-3, 10).unwrap_err();
        assert!(part.contains("whole multiple"), "{part}");
        assert!(
            ticks_in_step(1e-4, 1e-3, 10).is_err(),
            "less than one period"
        );
    }
}
