//! A toy model that knows nothing of legs, for the tests of both layers: y = x · t,
//! and an array yv = gain · x · t. Stepping with x = 13 panics, as a bug inside a
//! model would; x = 5 warns, x = 7 discards and x = 666 is fatal.
//!
//! FMI 2.0 value references: x 1, y 2, mode 3, gain[1..3] 4–6, yv[1..3] 7–9,
//! count 10, flag 11, label 12. FMI 3.0: time 0, x 1, y 2, mode 3, gain 4, yv 5,
//! count 6, flag 7, label 8.

use std::sync::OnceLock;

use quadleg_fmi::{
    Access, Bound, Capabilities, Causality, DefaultExperiment, EnumType, Enumeration, Error,
    Header, Log, LogCategory, Model, ModelInfo, Range, RealAttributes, Result, Value, Variable,
};
use serde::{Deserialize, Serialize};

#[derive(Clone, Serialize, Deserialize)]
pub struct Toy {
    pub x: f64,
    pub t: f64,
    pub mode: Mode,
    pub gain: [f64; 3],
    pub count: i32,
    pub flag: bool,
    pub label: String,
}

#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum Mode {
    Slow = 1,
    Fast = 2,
}

impl Enumeration for Mode {
    const TYPE_NAME: &'static str = "Mode";
    const DESCRIPTION: &'static str = "how fast";
    fn all() -> &'static [Self] {
        &[Self::Slow, Self::Fast]
    }
    fn code(self) -> i32 {
        self as i32
    }
    fn item_name(self) -> &'static str {
        match self {
            Self::Slow => "slow",
            Self::Fast => "fast",
        }
    }
    fn item_description(self) -> &'static str {
        "a mode"
    }
}

fn bound(value: f64, inclusive: bool) -> Option<Bound> {
    Some(Bound { value, inclusive })
}

fn real(range: Range) -> RealAttributes {
    RealAttributes {
        range,
        ..RealAttributes::default()
    }
}

fn variables() -> Vec<Variable<Toy>> {
    let mut v = vec![
        Variable::new(
            "x",
            Causality::Parameter,
            "x",
            Value::Real(
                real(Range {
                    min: None,
                    max: bound(1000.0, false),
                }),
                Access::read_write(|m: &mut Toy| m.x, |m, v| m.x = v).checked(|v: &f64| {
                    if *v < 0.0 {
                        Err("x must not be negative".into())
                    } else {
                        Ok(())
                    }
                }),
            ),
        )
        .tunable(),
        Variable::new(
            "y",
            Causality::Output,
            "y",
            Value::Real(
                RealAttributes::default(),
                Access::read(|m: &mut Toy| Ok(m.x * m.t)),
            ),
        ),
        Variable::new(
            "mode",
            Causality::Parameter,
            "mode",
            Value::enumeration::<Mode>(|m: &mut Toy| m.mode, |m, v| m.mode = v),
        ),
    ];
    for i in 0..3 {
        v.push(
            Variable::new(
                format!("gain[{}]", i + 1),
                Causality::Parameter,
                format!("gain {}", i + 1),
                Value::Real(
                    real(Range {
                        min: bound(0.0, true),
                        max: bound(10.0, true),
                    }),
                    Access::read_write(move |m: &mut Toy| m.gain[i], move |m, v| m.gain[i] = v),
                ),
            )
            .element("gain", i, 3, "the gains"),
        );
    }
    for i in 0..3 {
        v.push(
            Variable::new(
                format!("yv[{}]", i + 1),
                Causality::Output,
                format!("yv {}", i + 1),
                Value::Real(
                    RealAttributes::default(),
                    Access::read(move |m: &mut Toy| Ok(m.gain[i] * m.x * m.t)),
                ),
            )
            .element("yv", i, 3, "gain times y"),
        );
    }
    v.extend([
        Variable::new(
            "count",
            Causality::Input,
            "a count",
            Value::Integer(
                Range {
                    min: bound(0.0, true),
                    max: bound(100.0, true),
                },
                Access::read_write(|m: &mut Toy| m.count, |m, v| m.count = v),
            ),
        ),
        Variable::new(
            "flag",
            Causality::Parameter,
            "a flag",
            Value::Boolean(Access::read_write(|m: &mut Toy| m.flag, |m, v| m.flag = v)),
        ),
        Variable::new(
            "label",
            Causality::Parameter,
            "a label",
            Value::String(
                Access::read_write(|m: &mut Toy| m.label.clone(), |m, v| m.label = v).checked(
                    |s: &String| {
                        if s.is_empty() {
                            Err("a label # must not be empty".into())
                        } else {
                            Ok(())
                        }
                    },
                ),
            ),
        ),
    ]);
    v
}

impl Model for Toy {
    fn info() -> &'static ModelInfo<Self> {
        static INFO: OnceLock<ModelInfo<Toy>> = OnceLock::new();
        INFO.get_or_init(|| {
            ModelInfo::new(
                Header {
                    model_name: "Toy",
                    model_identifier: "Toy",
                    description: "y = x t",
                    version: "1",
                    generation_tool: "test".into(),
                    capabilities: Capabilities {
                        can_handle_variable_communication_step_size: true,
                        can_get_and_set_fmu_state: true,
                        can_serialize_fmu_state: true,
                        can_be_instantiated_only_once_per_process: false,
                    },
                    log_categories: LogCategory::LAYER.to_vec(),
                    units: vec![],
                    enums: vec![EnumType::of::<Mode>()],
                    default_experiment: DefaultExperiment {
                        start_time: 0.0,
                        stop_time: 1.0,
                        step_size: 0.1,
                    },
                },
                variables(),
            )
        })
    }
    fn new() -> Self {
        Self {
            x: 1.0,
            t: 0.0,
            mode: Mode::Slow,
            gain: [1.0, 2.0, 3.0],
            count: 0,
            flag: false,
            label: "toy".into(),
        }
    }
    fn setup_experiment(&mut self, start: f64, _stop: Option<f64>) -> Result {
        self.t = start;
        Ok(())
    }
    fn exit_initialization(&mut self, _: &mut Log) -> Result {
        Ok(())
    }
    fn do_step(&mut self, _time: f64, step: f64, log: &mut Log) -> Result {
        match self.x {
            13.0 => panic!("unlucky x"),
            5.0 => log.warn("x is five"),
            7.0 => return Err(Error::discard("seven is not a step")),
            666.0 => return Err(Error::fatal("the beast")),
            _ => {}
        }
        self.t += step;
        Ok(())
    }
}
