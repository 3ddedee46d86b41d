//! The FMI 2.0 `modelDescription.xml` as typed structs, written and read with
//! quick-xml's serde support, never with format strings.
//!
//! Why not the `fmi-schema` crate: its FMI 2.0 types (0.8) have no `unit`,
//! `displayUnit`, `min` or `max` on Real variables, no start value on String
//! variables and no items on enumeration types, all of which this FMU declares.
//! These structs cover just the FMI 2.0 co-simulation subset the layer writes, in
//! the XSD's element order; a test validates the result against the standard's XSD.
//! The parts FMI 3.0 spells alike are [`crate::xml`]'s.

use serde::{Deserialize, Serialize};

use super::Dialect;
use crate::Model;
use crate::info::ModelInfo;
use crate::variable::{Causality, Range, Start, Value, Variable};
pub use crate::xml::{
    BaseUnit, Category, DefaultExperiment, DisplayUnit, Item, LogCategories, Unit, UnitDefinitions,
    to_string,
};
use crate::xml::{causality_name, initial_name, variability_name};

/// Read leniently: what FMI 2.0's schema lets a description leave out defaults,
/// so that the one reader also takes other tools' FMUs.
#[derive(Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(rename = "fmiModelDescription", default)]
pub struct ModelDescription {
    #[serde(rename = "@fmiVersion")]
    pub fmi_version: String,
    #[serde(rename = "@modelName")]
    pub model_name: String,
    #[serde(rename = "@guid")]
    pub guid: String,
    #[serde(rename = "@description")]
    pub description: String,
    #[serde(rename = "@version")]
    pub version: String,
    #[serde(rename = "@generationTool")]
    pub generation_tool: String,
    #[serde(rename = "@variableNamingConvention")]
    pub variable_naming_convention: String,
    #[serde(rename = "@numberOfEventIndicators")]
    pub number_of_event_indicators: u32,
    #[serde(rename = "CoSimulation")]
    pub co_simulation: CoSimulation,
    #[serde(rename = "UnitDefinitions")]
    pub unit_definitions: UnitDefinitions,
    /// Absent when the model has no enumerations: the XSD wants at least one type.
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

#[derive(Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct CoSimulation {
    #[serde(rename = "@modelIdentifier")]
    pub model_identifier: String,
    #[serde(rename = "@needsExecutionTool")]
    pub needs_execution_tool: bool,
    #[serde(rename = "@canHandleVariableCommunicationStepSize")]
    pub can_handle_variable_communication_step_size: bool,
    #[serde(rename = "@canInterpolateInputs")]
    pub can_interpolate_inputs: bool,
    #[serde(rename = "@maxOutputDerivativeOrder")]
    pub max_output_derivative_order: u32,
    #[serde(rename = "@canRunAsynchronuously")]
    pub can_run_asynchronuously: bool,
    #[serde(rename = "@canBeInstantiatedOnlyOncePerProcess")]
    pub can_be_instantiated_only_once_per_process: bool,
    #[serde(rename = "@canNotUseMemoryManagementFunctions")]
    pub can_not_use_memory_management_functions: bool,
    #[serde(rename = "@canGetAndSetFMUstate")]
    pub can_get_and_set_fmu_state: bool,
    #[serde(rename = "@canSerializeFMUstate")]
    pub can_serialize_fmu_state: bool,
    #[serde(rename = "@providesDirectionalDerivative")]
    pub provides_directional_derivative: bool,
}

#[derive(Debug, PartialEq, Serialize, Deserialize)]
pub struct TypeDefinitions {
    #[serde(rename = "SimpleType", default)]
    pub types: Vec<SimpleType>,
}

#[derive(Debug, PartialEq, Serialize, Deserialize)]
pub struct SimpleType {
    #[serde(rename = "@name")]
    pub name: String,
    #[serde(rename = "@description", default)]
    pub description: String,
    #[serde(rename = "Enumeration")]
    pub enumeration: Items,
}

#[derive(Debug, PartialEq, Serialize, Deserialize)]
pub struct Items {
    #[serde(rename = "Item", default)]
    pub items: Vec<Item>,
}

#[derive(Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ModelVariables {
    #[serde(rename = "ScalarVariable", default)]
    pub variables: Vec<ScalarVariable>,
}

#[derive(Debug, PartialEq, Serialize, Deserialize)]
pub struct ScalarVariable {
    #[serde(rename = "@name")]
    pub name: String,
    #[serde(rename = "@valueReference")]
    pub value_reference: u32,
    #[serde(rename = "@causality", default = "local")]
    pub causality: String,
    #[serde(rename = "@variability", default = "continuous")]
    pub variability: String,
    #[serde(rename = "@initial", skip_serializing_if = "Option::is_none", default)]
    pub initial: Option<String>,
    #[serde(rename = "@description", default)]
    pub description: String,
    #[serde(rename = "$value")]
    pub element: Element,
}

/// FMI 2.0's defaults for a variable's causality and variability.
fn local() -> String {
    "local".into()
}
fn continuous() -> String {
    "continuous".into()
}

/// The typed element inside a `ScalarVariable`; the variant name is the element
/// name. Enumerations are `Enumeration` in the standard dialect and `Integer` in
/// the integer-enumerations one (see [`super::Dialect`]).
#[derive(Debug, PartialEq, Serialize, Deserialize)]
pub enum Element {
    Real {
        #[serde(rename = "@unit", skip_serializing_if = "Option::is_none", default)]
        unit: Option<String>,
        #[serde(
            rename = "@displayUnit",
            skip_serializing_if = "Option::is_none",
            default
        )]
        display_unit: Option<String>,
        #[serde(rename = "@min", skip_serializing_if = "Option::is_none", default)]
        min: Option<f64>,
        #[serde(rename = "@max", skip_serializing_if = "Option::is_none", default)]
        max: Option<f64>,
        #[serde(rename = "@start", skip_serializing_if = "Option::is_none", default)]
        start: Option<f64>,
    },
    Integer {
        #[serde(rename = "@min", skip_serializing_if = "Option::is_none", default)]
        min: Option<i32>,
        #[serde(rename = "@max", skip_serializing_if = "Option::is_none", default)]
        max: Option<i32>,
        #[serde(rename = "@start", skip_serializing_if = "Option::is_none", default)]
        start: Option<i32>,
    },
    Boolean {
        #[serde(rename = "@start", skip_serializing_if = "Option::is_none", default)]
        start: Option<bool>,
    },
    String {
        #[serde(rename = "@start", skip_serializing_if = "Option::is_none", default)]
        start: Option<String>,
    },
    Enumeration {
        #[serde(rename = "@declaredType")]
        declared_type: String,
        #[serde(rename = "@start", skip_serializing_if = "Option::is_none", default)]
        start: Option<i32>,
    },
}

#[derive(Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ModelStructure {
    #[serde(rename = "Outputs")]
    pub outputs: Unknowns,
    #[serde(rename = "InitialUnknowns")]
    pub initial_unknowns: Unknowns,
}

#[derive(Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Unknowns {
    #[serde(rename = "Unknown", default)]
    pub unknowns: Vec<Unknown>,
}

#[derive(Debug, PartialEq, Serialize, Deserialize)]
pub struct Unknown {
    #[serde(rename = "@index")]
    pub index: u32,
}

fn integer_bound(b: Option<crate::variable::Bound>) -> Option<i32> {
    // Integer ranges are whole numbers by construction.
    b.map(|b| b.value as i32)
}

fn scalar<M>(info: &ModelInfo<M>, v: &Variable<M>, dialect: Dialect) -> ScalarVariable {
    let start = v.start.clone();
    let mut description = v.description.clone();
    let element = match &v.value {
        Value::Real(attrs, _) => Element::Real {
            unit: attrs.unit.map(str::to_owned),
            display_unit: attrs.display_unit.map(str::to_owned),
            min: attrs.range.min.map(|b| b.value),
            max: attrs.range.max.map(|b| b.value),
            start: match start {
                Some(Start::Real(x)) => Some(x),
                _ => None,
            },
        },
        Value::Integer(Range { min, max }, _) => Element::Integer {
            min: integer_bound(*min),
            max: integer_bound(*max),
            start: match start {
                Some(Start::Integer(x)) => Some(x),
                _ => None,
            },
        },
        Value::Enumeration(t, _) if dialect == Dialect::Standard => Element::Enumeration {
            declared_type: (*t).to_owned(),
            start: match start {
                Some(Start::Integer(x)) => Some(x),
                _ => None,
            },
        },
        // For masters that drop Enumeration variables: an Integer over the codes,
        // its type and items named in the description; the type is still declared,
        // and the layer still refuses a code that is no item.
        Value::Enumeration(t, _) => {
            let ty = info.enum_type(t).expect("checked by ModelInfo::new");
            description = format!("{description} ({t}: {})", ty.listing());
            Element::Integer {
                min: ty.items.iter().map(|(_, code, _)| *code).min(),
                max: ty.items.iter().map(|(_, code, _)| *code).max(),
                start: match start {
                    Some(Start::Integer(x)) => Some(x),
                    _ => None,
                },
            }
        }
        Value::Boolean(_) => Element::Boolean {
            start: match start {
                Some(Start::Boolean(x)) => Some(x),
                _ => None,
            },
        },
        Value::String(_) => Element::String {
            start: match start {
                Some(Start::String(x)) => Some(x),
                _ => None,
            },
        },
    };
    ScalarVariable {
        name: v.name.clone(),
        value_reference: v.value_reference,
        causality: causality_name(v.causality).into(),
        variability: variability_name(v.variability).into(),
        initial: initial_name(v.causality),
        description,
        element,
    }
}

/// The description as typed structs, with `guid` in place.
pub fn description<M: Model>(
    info: &ModelInfo<M>,
    guid: &str,
    dialect: Dialect,
) -> ModelDescription {
    let h = &info.header;
    let c = &h.capabilities;
    let outputs: Vec<Unknown> = info
        .variables
        .iter()
        .filter(|v| v.causality == Causality::Output)
        .map(|v| Unknown {
            index: v.value_reference,
        })
        .collect();
    ModelDescription {
        fmi_version: "2.0".into(),
        model_name: h.model_name.into(),
        guid: guid.into(),
        description: h.description.into(),
        version: h.version.into(),
        generation_tool: h.generation_tool.clone(),
        variable_naming_convention: "structured".into(),
        number_of_event_indicators: 0,
        co_simulation: CoSimulation {
            model_identifier: h.model_identifier.into(),
            needs_execution_tool: false,
            can_handle_variable_communication_step_size: c
                .can_handle_variable_communication_step_size,
            can_interpolate_inputs: false,
            max_output_derivative_order: 0,
            can_run_asynchronuously: false,
            can_be_instantiated_only_once_per_process: c.can_be_instantiated_only_once_per_process,
            can_not_use_memory_management_functions: true,
            can_get_and_set_fmu_state: c.can_get_and_set_fmu_state,
            can_serialize_fmu_state: c.can_serialize_fmu_state,
            provides_directional_derivative: false,
        },
        unit_definitions: crate::xml::unit_definitions(h),
        type_definitions: (!h.enums.is_empty()).then(|| TypeDefinitions {
            types: h
                .enums
                .iter()
                .map(|t| SimpleType {
                    name: t.name.into(),
                    description: t.description.into(),
                    enumeration: Items {
                        items: crate::xml::items(t),
                    },
                })
                .collect(),
        }),
        log_categories: crate::xml::log_categories(h),
        default_experiment: crate::xml::default_experiment(h),
        model_variables: ModelVariables {
            variables: info
                .variables
                .iter()
                .map(|v| scalar(info, v, dialect))
                .collect(),
        },
        model_structure: ModelStructure {
            initial_unknowns: Unknowns {
                unknowns: outputs.iter().map(|u| Unknown { index: u.index }).collect(),
            },
            outputs: Unknowns { unknowns: outputs },
        },
    }
}

/// Reads a description back, for tests and tools.
pub fn parse(xml: &str) -> Result<ModelDescription, String> {
    quick_xml::de::from_str(xml).map_err(|e| format!("not an FMI 2.0 model description: {e}"))
}

/// `modelDescription.xml` with its GUID, as the FMU ships it.
pub fn write<M: Model>(info: &ModelInfo<M>) -> String {
    write_in(info, Dialect::Standard)
}

/// `modelDescription.xml` in `dialect`, with that dialect's GUID.
pub fn write_in<M: Model>(info: &ModelInfo<M>, dialect: Dialect) -> String {
    to_string(&description(info, super::guid_in(info, dialect), dialect))
}

/// The GUID: a v5 UUID of the description written without one.
pub(crate) fn guid_of<M: Model>(info: &ModelInfo<M>, dialect: Dialect) -> String {
    crate::xml::token_of(&to_string(&description(info, "", dialect)))
}
