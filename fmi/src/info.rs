//! What a model tells the layer about itself: its identity, capabilities, log
//! categories, units, enumerations and variables. Each standard's
//! `modelDescription.xml`, GUID or instantiation token, and every run-time check
//! come from this one value.

use std::any::Any;
use std::sync::OnceLock;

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

/// A log category the host may switch on with fmi2SetDebugLogging or
/// fmi3SetDebugLogging.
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

/// One entry of the variable table as a standard with arrays sees it: a scalar
/// variable, or the consecutive elements of one array.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Group {
    /// The position of its first variable in [`ModelInfo::variables`].
    pub first: usize,
    pub len: usize,
}

impl Group {
    /// Its variables.
    pub fn variables<'a, M>(&self, info: &'a ModelInfo<M>) -> &'a [Variable<M>] {
        &info.variables[self.first..self.first + self.len]
    }

    /// Its name: the array's, or the scalar's own.
    pub fn name<'a, M>(&self, info: &'a ModelInfo<M>) -> &'a str {
        let first = &info.variables[self.first];
        first.array.as_ref().map_or(&first.name, |a| &a.array)
    }

    /// Its description: the array's, or the scalar's own.
    pub fn description<'a, M>(&self, info: &'a ModelInfo<M>) -> &'a str {
        let first = &info.variables[self.first];
        first
            .array
            .as_ref()
            .map_or(&first.description, |a| &a.description)
    }

    pub fn is_array<M>(&self, info: &ModelInfo<M>) -> bool {
        info.variables[self.first].array.is_some()
    }
}

/// What a layer derives from a description once (its GUID, its own numbering),
/// kept beside the description. Each layer owns one slot; the description itself
/// knows no standard.
pub(crate) type LayerCache = OnceLock<Box<dyn Any + Send + Sync>>;

/// A model's whole description.
pub struct ModelInfo<M> {
    pub header: Header,
    pub variables: Vec<Variable<M>>,
    groups: Vec<Group>,
    layers: [LayerCache; 2],
}

impl<M: Model> ModelInfo<M> {
    /// Numbers the variables from 1 in order, reads each parameter's and input's
    /// start value from a fresh model, and groups array elements.
    ///
    /// # Panics
    /// On a description that contradicts itself: a missing layer log category, an
    /// enumeration variable of an undeclared type, a start value outside its range,
    /// array elements out of order or unlike each other, two variables or arrays
    /// of one name. These are programming errors, caught by the model's first test.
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
        let groups = groups(&variables);
        Self {
            header,
            variables,
            groups,
            layers: Default::default(),
        }
    }
}

impl<M> ModelInfo<M> {
    /// The variable with value reference `vr`: references are dense from 1.
    pub fn variable(&self, vr: u32) -> Option<&Variable<M>> {
        self.variables
            .get(usize::try_from(vr).ok()?.checked_sub(1)?)
    }

    pub fn enum_type(&self, name: &str) -> Option<&EnumType> {
        self.header.enums.iter().find(|e| e.name == name)
    }

    /// The table with each array's elements taken together, in table order.
    pub fn groups(&self) -> &[Group] {
        &self.groups
    }

    /// What the layer owning `slot` derived from this description, made once.
    pub(crate) fn layer<T: Any + Send + Sync>(
        &self,
        slot: usize,
        make: impl FnOnce(&Self) -> T,
    ) -> &T {
        self.layers[slot]
            .get_or_init(|| Box::new(make(self)))
            .downcast_ref()
            .expect("each slot belongs to one layer")
    }
}

/// Groups consecutive array elements, checking that each array is declared whole,
/// in order, with alike elements, and that no two groups share a name.
fn groups<M>(variables: &[Variable<M>]) -> Vec<Group> {
    let mut groups = Vec::new();
    let mut i = 0;
    while i < variables.len() {
        let first = &variables[i];
        let len = match &first.array {
            None => 1,
            Some(a) => {
                assert_eq!(
                    a.index, 0,
                    "{}: array `{}` must start with its element 0",
                    first.name, a.array
                );
                for (k, v) in variables[i..].iter().take(a.len).enumerate() {
                    let b = v.array.as_ref();
                    assert!(
                        b.is_some_and(|b| b.array == a.array
                            && b.index == k
                            && b.len == a.len
                            && b.description == a.description),
                        "{}: expected element {k} of array `{}` ({} elements)",
                        v.name,
                        a.array,
                        a.len
                    );
                    assert!(
                        v.causality == first.causality
                            && v.variability == first.variability
                            && same_kind(&v.value, &first.value),
                        "{}: the elements of array `{}` differ in causality, variability, type, unit or range",
                        v.name,
                        a.array
                    );
                }
                assert!(
                    i + a.len <= variables.len(),
                    "array `{}` has fewer than {} elements",
                    a.array,
                    a.len
                );
                a.len
            }
        };
        groups.push(Group { first: i, len });
        i += len;
    }
    let mut names = std::collections::HashSet::new();
    for g in &groups {
        let first = &variables[g.first];
        let name = first.array.as_ref().map_or(&first.name, |a| &a.array);
        assert!(
            names.insert(name.as_str()),
            "two variables are named `{name}`"
        );
    }
    groups
}

/// Whether two values have one type, unit and range, as the elements of one array must.
fn same_kind<M>(a: &Value<M>, b: &Value<M>) -> bool {
    match (a, b) {
        (Value::Real(x, _), Value::Real(y, _)) => x == y,
        (Value::Integer(x, _), Value::Integer(y, _)) => x == y,
        (Value::Enumeration(x, _), Value::Enumeration(y, _)) => x == y,
        (Value::Boolean(_), Value::Boolean(_)) | (Value::String(_), Value::String(_)) => true,
        _ => false,
    }
}
