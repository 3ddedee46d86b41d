//! The FMI 3.0 `modelDescription.xml` as typed structs, written and read with
//! quick-xml's serde support. They cover the co-simulation subset the layer
//! writes, in the XSD's element order; a test validates the result against the
//! FMI 3.0 XSD that fmpy ships. The parts FMI 2.0 spells alike are
//! [`crate::xml`]'s.
//!
//! Each array is one variable with a `<Dimension start="n"/>` and its start values
//! as a space-separated list; value references are [`super`]'s numbering.

use serde::{Deserialize, Serialize};

use crate::Model;
use crate::info::{Group, ModelInfo};
use crate::variable::{Bound, Causality, Start, Value};
pub use crate::xml::{
    BaseUnit, Category, DefaultExperiment, DisplayUnit, Item, LogCategories, Unit, UnitDefinitions,
    to_string,
};
use crate::xml::{causality_name, initial_name, variability_name};

#[derive(Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename = "fmiModelDescription")]
pub struct ModelDescription {
    #[serde(rename = "@fmiVersion")]
    pub fmi_version: String,
    #[serde(rename = "@modelName")]
    pub model_name: String,
    #[serde(rename = "@instantiationToken")]
    pub instantiation_token: String,
    #[serde(rename = "@description")]
    pub description: String,
    #[serde(rename = "@version")]
    pub version: String,
    #[serde(rename = "@generationTool")]
    pub generation_tool: String,
    #[serde(rename = "@variableNamingConvention")]
    pub variable_naming_convention: String,
    #[serde(rename = "CoSimulation")]
    pub co_simulation: CoSimulation,
    /// Absent without units: the XSD wants at least one.
    #[serde(
        rename = "UnitDefinitions",
        skip_serializing_if = "Option::is_none",
        default
    )]
    pub unit_definitions: Option<UnitDefinitions>,
    /// Absent without enumerations: the XSD wants at least one type.
    #[serde(
        rename = "TypeDefinitions",
        skip_serializing_if = "Option::is_none",
        default
    )]
    pub type_definitions: Option<TypeDefinitions>,
    #[serde(rename = "LogCategories")]
    pub log_categories: LogCategories,
    #[serde(rename = "DefaultExperiment")]
    pub default_experiment: DefaultExperiment,
    #[serde(rename = "ModelVariables")]
    pub model_variables: ModelVariables,
    #[serde(rename = "ModelStructure")]
    pub model_structure: ModelStructure,
}

/// The co-simulation interface and its capabilities: what the model declares,
/// and what the layer never offers (events, intermediate updates, early return,
/// derivatives, per-element dependencies).
#[derive(Debug, PartialEq, Serialize, Deserialize)]
pub struct CoSimulation {
    #[serde(rename = "@modelIdentifier")]
    pub model_identifier: String,
    #[serde(rename = "@needsExecutionTool")]
    pub needs_execution_tool: bool,
    #[serde(rename = "@canBeInstantiatedOnlyOncePerProcess")]
    pub can_be_instantiated_only_once_per_process: bool,
    #[serde(rename = "@canGetAndSetFMUState")]
    pub can_get_and_set_fmu_state: bool,
    #[serde(rename = "@canSerializeFMUState")]
    pub can_serialize_fmu_state: bool,
    #[serde(rename = "@providesDirectionalDerivatives")]
    pub provides_directional_derivatives: bool,
    #[serde(rename = "@providesAdjointDerivatives")]
    pub provides_adjoint_derivatives: bool,
    #[serde(rename = "@providesPerElementDependencies")]
    pub provides_per_element_dependencies: bool,
    #[serde(rename = "@canHandleVariableCommunicationStepSize")]
    pub can_handle_variable_communication_step_size: bool,
    #[serde(rename = "@maxOutputDerivativeOrder")]
    pub max_output_derivative_order: u32,
    #[serde(rename = "@providesIntermediateUpdate")]
    pub provides_intermediate_update: bool,
    #[serde(rename = "@mightReturnEarlyFromDoStep")]
    pub might_return_early_from_do_step: bool,
    #[serde(rename = "@canReturnEarlyAfterIntermediateUpdate")]
    pub can_return_early_after_intermediate_update: bool,
    #[serde(rename = "@hasEventMode")]
    pub has_event_mode: bool,
    #[serde(rename = "@providesEvaluateDiscreteStates")]
    pub provides_evaluate_discrete_states: bool,
}

#[derive(Debug, PartialEq, Serialize, Deserialize)]
pub struct TypeDefinitions {
    #[serde(rename = "EnumerationType", default)]
    pub types: Vec<EnumerationType>,
}

#[derive(Debug, PartialEq, Serialize, Deserialize)]
pub struct EnumerationType {
    #[serde(rename = "@name")]
    pub name: String,
    #[serde(rename = "@description")]
    pub description: String,
    #[serde(rename = "Item", default)]
    pub items: Vec<Item>,
}

#[derive(Debug, PartialEq, Serialize, Deserialize)]
pub struct ModelVariables {
    #[serde(rename = "$value", default)]
    pub variables: Vec<Variable>,
}

/// A variable; the variant name is the element name.
#[derive(Debug, PartialEq, Serialize, Deserialize)]
pub enum Variable {
    Float64(Typed<f64>),
    Int32(Typed<i32>),
    Boolean(Typed<bool>),
    String(Typed<String>),
    Enumeration(Typed<i64>),
}

impl Variable {
    pub fn attributes(&self) -> Attributes<'_> {
        match self {
            Self::Float64(t) => t.attributes(),
            Self::Int32(t) => t.attributes(),
            Self::Boolean(t) => t.attributes(),
            Self::String(t) => t.attributes(),
            Self::Enumeration(t) => t.attributes(),
        }
    }
}

/// What every variable has, whatever its type.
#[derive(Debug, PartialEq)]
pub struct Attributes<'a> {
    pub name: &'a str,
    pub value_reference: u32,
    pub causality: &'a str,
    /// The number of values: the product of the dimensions, 1 for a scalar.
    pub len: u64,
}

/// A variable of values of type `T`. Attributes a type does not have are never
/// written (a Boolean has no unit); a String's start values are `<Start>`
/// elements instead of an attribute.
#[derive(Debug, PartialEq, Serialize, Deserialize)]
pub struct Typed<T> {
    #[serde(rename = "@name")]
    pub name: String,
    #[serde(rename = "@valueReference")]
    pub value_reference: u32,
    #[serde(
        rename = "@description",
        skip_serializing_if = "Option::is_none",
        default
    )]
    pub description: Option<String>,
    #[serde(rename = "@causality")]
    pub causality: String,
    #[serde(rename = "@variability")]
    pub variability: String,
    #[serde(rename = "@initial", skip_serializing_if = "Option::is_none", default)]
    pub initial: Option<String>,
    #[serde(
        rename = "@declaredType",
        skip_serializing_if = "Option::is_none",
        default
    )]
    pub declared_type: Option<String>,
    #[serde(rename = "@unit", skip_serializing_if = "Option::is_none", default)]
    pub unit: Option<String>,
    #[serde(
        rename = "@displayUnit",
        skip_serializing_if = "Option::is_none",
        default
    )]
    pub display_unit: Option<String>,
    #[serde(rename = "@min", skip_serializing_if = "Option::is_none", default)]
    pub min: Option<T>,
    #[serde(rename = "@max", skip_serializing_if = "Option::is_none", default)]
    pub max: Option<T>,
    /// One value per element, space-separated.
    #[serde(rename = "@start", skip_serializing_if = "Option::is_none", default)]
    pub start: Option<Vec<T>>,
    #[serde(rename = "Dimension", skip_serializing_if = "Vec::is_empty", default)]
    pub dimensions: Vec<Dimension>,
    #[serde(rename = "Start", skip_serializing_if = "Vec::is_empty", default)]
    pub start_elements: Vec<StartElement>,
}

impl<T> Typed<T> {
    fn attributes(&self) -> Attributes<'_> {
        Attributes {
            name: &self.name,
            value_reference: self.value_reference,
            causality: &self.causality,
            len: self.dimensions.iter().map(|d| d.start).product(),
        }
    }
}

#[derive(Debug, PartialEq, Serialize, Deserialize)]
pub struct Dimension {
    #[serde(rename = "@start")]
    pub start: u64,
}

/// One start value of a String variable.
#[derive(Debug, PartialEq, Serialize, Deserialize)]
pub struct StartElement {
    #[serde(rename = "@value")]
    pub value: String,
}

#[derive(Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ModelStructure {
    #[serde(rename = "Output", default)]
    pub outputs: Vec<Unknown>,
    #[serde(rename = "InitialUnknown", default)]
    pub initial_unknowns: Vec<Unknown>,
}

#[derive(Debug, PartialEq, Serialize, Deserialize)]
pub struct Unknown {
    #[serde(rename = "@valueReference")]
    pub value_reference: u32,
}

impl<T> Typed<T> {
    fn new(name: &str, value_reference: u32, causality: &str, variability: &str) -> Self {
        Self {
            name: name.to_owned(),
            value_reference,
            description: None,
            causality: causality.to_owned(),
            variability: variability.to_owned(),
            initial: None,
            declared_type: None,
            unit: None,
            display_unit: None,
            min: None,
            max: None,
            start: None,
            dimensions: Vec::new(),
            start_elements: Vec::new(),
        }
    }
}

/// The independent variable every FMI 3.0 description declares.
fn time() -> Variable {
    let mut t = Typed::new("time", super::TIME, "independent", "continuous");
    t.description = Some("Simulation time".into());
    Variable::Float64(t)
}

fn whole(b: Option<Bound>) -> Option<i32> {
    // Integer ranges are whole numbers by construction.
    b.map(|b| b.value as i32)
}

/// Each element's start value, in order, when it has the type `pick` takes.
fn starts<M, T>(
    group: &Group,
    info: &ModelInfo<M>,
    pick: impl Fn(&Start) -> Option<T>,
) -> Option<Vec<T>> {
    group
        .variables(info)
        .iter()
        .map(|v| v.start.as_ref().and_then(&pick))
        .collect()
}

/// What every variable of this entry has, whatever its type.
fn typed<M, T>(info: &ModelInfo<M>, index: usize, group: &Group) -> Typed<T> {
    let first = &group.variables(info)[0];
    let mut t = Typed::new(
        group.name(info),
        super::value_reference(index),
        causality_name(first.causality),
        variability_name(first.variability),
    );
    t.description = Some(group.description(info).to_owned());
    t.initial = initial_name(first.causality);
    if group.is_array(info) {
        t.dimensions = vec![Dimension {
            start: group.len as u64,
        }];
    }
    t
}

/// One entry of the table as an FMI 3.0 variable.
fn variable<M>(info: &ModelInfo<M>, index: usize, group: &Group) -> Variable {
    let first = &group.variables(info)[0];
    match &first.value {
        Value::Real(attrs, _) => Variable::Float64(Typed {
            unit: attrs.unit.map(str::to_owned),
            display_unit: attrs.display_unit.map(str::to_owned),
            min: attrs.range.min.map(|b| b.value),
            max: attrs.range.max.map(|b| b.value),
            start: starts(group, info, |s| match s {
                Start::Real(x) => Some(*x),
                _ => None,
            }),
            ..typed(info, index, group)
        }),
        Value::Integer(range, _) => Variable::Int32(Typed {
            min: whole(range.min),
            max: whole(range.max),
            start: starts(group, info, |s| match s {
                Start::Integer(x) => Some(*x),
                _ => None,
            }),
            ..typed(info, index, group)
        }),
        Value::Enumeration(t, _) => Variable::Enumeration(Typed {
            declared_type: Some((*t).to_owned()),
            start: starts(group, info, |s| match s {
                Start::Integer(x) => Some(i64::from(*x)),
                _ => None,
            }),
            ..typed(info, index, group)
        }),
        Value::Boolean(_) => Variable::Boolean(Typed {
            start: starts(group, info, |s| match s {
                Start::Boolean(x) => Some(*x),
                _ => None,
            }),
            ..typed(info, index, group)
        }),
        Value::String(_) => Variable::String(Typed {
            start_elements: starts(group, info, |s| match s {
                Start::String(x) => Some(StartElement { value: x.clone() }),
                _ => None,
            })
            .unwrap_or_default(),
            ..typed(info, index, group)
        }),
    }
}

/// The description as typed structs, with `token` in place.
pub fn description<M: Model>(info: &ModelInfo<M>, token: &str) -> ModelDescription {
    let h = &info.header;
    let c = &h.capabilities;
    let outputs: Vec<u32> = info
        .groups()
        .iter()
        .enumerate()
        .filter(|(_, g)| info.variables[g.first].causality == Causality::Output)
        .map(|(i, _)| super::value_reference(i))
        .collect();
    let unknowns = || {
        outputs
            .iter()
            .map(|&value_reference| Unknown { value_reference })
            .collect()
    };
    let mut variables = vec![time()];
    variables.extend(
        info.groups()
            .iter()
            .enumerate()
            .map(|(i, g)| variable(info, i, g)),
    );
    ModelDescription {
        fmi_version: "3.0".into(),
        model_name: h.model_name.into(),
        instantiation_token: token.into(),
        description: h.description.into(),
        version: h.version.into(),
        generation_tool: h.generation_tool.clone(),
        variable_naming_convention: "structured".into(),
        co_simulation: CoSimulation {
            model_identifier: h.model_identifier.into(),
            needs_execution_tool: false,
            can_be_instantiated_only_once_per_process: c.can_be_instantiated_only_once_per_process,
            can_get_and_set_fmu_state: c.can_get_and_set_fmu_state,
            can_serialize_fmu_state: c.can_serialize_fmu_state,
            provides_directional_derivatives: false,
            provides_adjoint_derivatives: false,
            provides_per_element_dependencies: false,
            can_handle_variable_communication_step_size: c
                .can_handle_variable_communication_step_size,
            max_output_derivative_order: 0,
            provides_intermediate_update: false,
            might_return_early_from_do_step: false,
            can_return_early_after_intermediate_update: false,
            has_event_mode: false,
            provides_evaluate_discrete_states: false,
        },
        unit_definitions: (!h.units.is_empty()).then(|| crate::xml::unit_definitions(h)),
        type_definitions: (!h.enums.is_empty()).then(|| TypeDefinitions {
            types: h
                .enums
                .iter()
                .map(|t| EnumerationType {
                    name: t.name.into(),
                    description: t.description.into(),
                    items: crate::xml::items(t),
                })
                .collect(),
        }),
        log_categories: crate::xml::log_categories(h),
        default_experiment: crate::xml::default_experiment(h),
        model_variables: ModelVariables { variables },
        model_structure: ModelStructure {
            outputs: unknowns(),
            initial_unknowns: unknowns(),
        },
    }
}

/// Reads a description back, for tests and tools.
pub fn parse(xml: &str) -> Result<ModelDescription, String> {
    quick_xml::de::from_str(xml).map_err(|e| format!("not an FMI 3.0 model description: {e}"))
}

/// `modelDescription.xml` with its instantiation token.
pub fn write<M: Model>(info: &ModelInfo<M>) -> String {
    to_string(&description(info, super::instantiation_token(info)))
}

/// The token: a v5 UUID of the description written without one.
pub(crate) fn token_of<M: Model>(info: &ModelInfo<M>) -> String {
    crate::xml::token_of(&to_string(&description(info, "")))
}
