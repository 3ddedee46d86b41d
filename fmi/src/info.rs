//! What a model tells the layer about itself: its identity, capabilities, log
//! categories, units, enumerations and variables. The GUID, `modelDescription.xml`
//! and every run-time check come from this one value.

use crate::Model;
use crate::variable::{Access, Causality, Start, Value, Variable};

/// The capabilities that depend on the model. The rest are the layer's own and
/// fixed: no input interpolation, no output derivatives, no directional
/// derivatives, no asynchronous steps, no use of the host's memory functions.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Capabilities {
    pub can_handle_variable_communication_step_size: bool,
    pub can_get_and_set_fmu_state: bool,
    pub can_serialize_fmu_state: bool,
    pub can_be_instantiated_only_once_per_process: bool,
}

/// A log category the host may switch on with fmi2SetDebugLogging.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct LogCategory {
    pub name: &'static str,
    pub description: &'static str,
}

impl LogCategory {
    /// Where the layer files errors; always logged.
    pub const ERROR: Self = Self {
        name: "logStatusError",
        description: "Errors: bad arguments, illegal call sequences, failed steps. Always logged.",
    };
    /// Where the layer files warnings and discards; always logged.
    pub const WARNING: Self = Self {
        name: "logStatusWarning",
        description: "Warnings and discards. Always logged.",
    };
    /// Every call, while debug logging is on.
    pub const CALLS: Self = Self {
        name: "logCalls",
        description: "Every FMI call, when debug logging is on.",
    };
    /// The categories the layer itself logs to; every model declares them.
    pub const LAYER: [Self; 3] = [Self::ERROR, Self::WARNING, Self::CALLS];
}

/// A unit with its SI base-unit exponents (kg, m, s, rad) and display units.
#[derive(Clone, Debug, PartialEq)]
pub struct Unit {
    pub name: &'static str,
    pub kg: i32,
    pub m: i32,
    pub s: i32,
    pub rad: i32,
    /// (name, factor): display value = factor × value.
    pub display: Vec<(&'static str, f64)>,
}

/// A Rust enum that an FMU shows as an enumeration type. Its items, their codes and
/// descriptions are the enum's own, so a variant added to it appears in the model
/// description without anyone listing it twice.
pub trait Enumeration: Copy + PartialEq + Send + Sync + 'static {
    /// The `SimpleType` name.
    const TYPE_NAME: &'static str;
    const DESCRIPTION: &'static str;
    /// Every variant, in code order.
    fn all() -> &'static [Self];
    fn code(self) -> i32;
    /// The item's name in the description.
    fn item_name(self) -> &'static str;
    fn item_description(self) -> &'static str;

    fn from_code(code: i32) -> Option<Self> {
        Self::all().iter().copied().find(|i| i.code() == code)
    }

    /// The item of this name, as the description spells it (case-insensitive).
    fn from_item_name(name: &str) -> Option<Self> {
        Self::all()
            .iter()
            .copied()
            .find(|i| i.item_name().eq_ignore_ascii_case(name))
    }
}

/// An enumeration type as the description declares it.
#[derive(Clone, Debug, PartialEq)]
pub struct EnumType {
    pub name: &'static str,
    pub description: &'static str,
    /// (name, value, description).
    pub items: Vec<(&'static str, i32, &'static str)>,
}

impl EnumType {
    pub fn of<E: Enumeration>() -> Self {
        Self {
            name: E::TYPE_NAME,
            description: E::DESCRIPTION,
            items: E::all()
                .iter()
                .map(|e| (e.item_name(), e.code(), e.item_description()))
                .collect(),
        }
    }

    /// "SMC = 1, TJ = 2, ATJ = 3", for messages.
    pub fn listing(&self) -> String {
        let items: Vec<String> = self
            .items
            .iter()
            .map(|(n, v, _)| format!("{n} = {v}"))
            .collect();
        items.join(", ")
    }
}

impl<M> Value<M> {
    /// An enumeration variable backed by a Rust enum `E`.
    pub fn enumeration<E: Enumeration>(
        get: impl Fn(&mut M) -> E + Send + Sync + 'static,
        set: impl Fn(&mut M, E) + Send + Sync + 'static,
    ) -> Self {
        Self::Enumeration(
            E::TYPE_NAME,
            Access::read_write(
                move |m| get(m).code(),
                move |m, code| set(m, E::from_code(code).expect("the layer checked the item")),
            ),
        )
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DefaultExperiment {
    pub start_time: f64,
    pub stop_time: f64,
    pub step_size: f64,
}

/// Everything about a model but its variables.
#[derive(Clone, Debug, PartialEq)]
pub struct Header {
    pub model_name: &'static str,
    pub model_identifier: &'static str,
    pub description: &'static str,
    pub version: &'static str,
    pub generation_tool: String,
    pub capabilities: Capabilities,
    /// Must include [`LogCategory::LAYER`]; a model may add its own.
    pub log_categories: Vec<LogCategory>,
    pub units: Vec<Unit>,
    pub enums: Vec<EnumType>,
    pub default_experiment: DefaultExperiment,
}

/// A model's whole description.
pub struct ModelInfo<M> {
    pub header: Header,
    pub variables: Vec<Variable<M>>,
    guid: String,
}

impl<M: Model> ModelInfo<M> {
    /// Numbers the variables from 1 in order, reads each parameter's and input's
    /// start value from a fresh model, and computes the GUID.
    ///
    /// # Panics
    /// On a description that contradicts itself: a missing layer log category, an
    /// enumeration variable of an undeclared type, a start value outside its range.
    /// These are programming errors, caught by the model's first test.
    pub fn new(header: Header, mut variables: Vec<Variable<M>>) -> Self {
        for c in LogCategory::LAYER {
            assert!(
                header.log_categories.contains(&c),
                "log category {} is missing",
                c.name
            );
        }
        let mut fresh = M::new();
        for (i, v) in variables.iter_mut().enumerate() {
            v.value_reference = u32::try_from(i + 1).expect("fewer than 2^32 variables");
            if v.causality == Causality::Output {
                continue;
            }
            let start = match &v.value {
                Value::Real(attrs, a) => {
                    let x = (a.get)(&mut fresh).expect("a start value");
                    assert!(
                        attrs.range.contains(x),
                        "{}: start {x} outside {}",
                        v.name,
                        attrs.range
                    );
                    Start::Real(x)
                }
                Value::Integer(range, a) => {
                    let x = (a.get)(&mut fresh).expect("a start value");
                    assert!(range.contains(f64::from(x)), "{}: start {x}", v.name);
                    Start::Integer(x)
                }
                Value::Enumeration(t, a) => {
                    let ty = header
                        .enums
                        .iter()
                        .find(|e| e.name == *t)
                        .unwrap_or_else(|| panic!("{}: undeclared type {t}", v.name));
                    let x = (a.get)(&mut fresh).expect("a start value");
                    assert!(ty.items.iter().any(|(_, c, _)| *c == x), "{}", v.name);
                    Start::Integer(x)
                }
                Value::Boolean(a) => Start::Boolean((a.get)(&mut fresh).expect("a start value")),
                Value::String(a) => Start::String((a.get)(&mut fresh).expect("a start value")),
            };
            v.start = Some(start);
        }
        let mut info = Self {
            header,
            variables,
            guid: String::new(),
        };
        info.guid = crate::xml::guid_of(&info);
        info
    }

    /// The variable with value reference `vr`: references are dense from 1.
    pub fn variable(&self, vr: u32) -> Option<&Variable<M>> {
        self.variables
            .get(usize::try_from(vr).ok()?.checked_sub(1)?)
    }

    pub fn enum_type(&self, name: &str) -> Option<&EnumType> {
        self.header.enums.iter().find(|e| e.name == name)
    }

    /// Changes whenever anything in the description changes: a name-based (v5)
    /// UUID of the description's XML with the GUID left out.
    pub fn guid(&self) -> &str {
        &self.guid
    }

    /// `modelDescription.xml`.
    pub fn xml(&self) -> String {
        crate::xml::write(self, &self.guid)
    }
}
