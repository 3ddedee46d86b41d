//! `modelDescription.xml` as typed structs, written and read with quick-xml's serde
//! support, never with format strings.
//!
//! Why not the `fmi-schema` crate: its FMI 2.0 types (0.8) have no `unit`,
//! `displayUnit`, `min` or `max` on Real variables, no start value on String
//! variables and no items on enumeration types, all of which this FMU declares.
//! These structs cover just the FMI 2.0 co-simulation subset the layer writes, in
//! the XSD's element order; a test validates the result against the standard's XSD.

use serde::{Deserialize, Serialize};

use crate::Model;
use crate::info::ModelInfo;
use crate::variable::{Causality, Range, Start, Value, Variability, Variable};

#[derive(Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename = "fmiModelDescription")]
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

#[derive(Debug, PartialEq, Serialize, Deserialize)]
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
pub struct UnitDefinitions {
    #[serde(rename = "Unit", default)]
    pub units: Vec<Unit>,
}

#[derive(Debug, PartialEq, Serialize, Deserialize)]
pub struct Unit {
    #[serde(rename = "@name")]
    pub name: String,
    #[serde(rename = "BaseUnit")]
    pub base_unit: BaseUnit,
    #[serde(rename = "DisplayUnit", default)]
    pub display_units: Vec<DisplayUnit>,
}

#[derive(Debug, PartialEq, Serialize, Deserialize)]
pub struct BaseUnit {
    #[serde(rename = "@kg", skip_serializing_if = "Option::is_none", default)]
    pub kg: Option<i32>,
    #[serde(rename = "@m", skip_serializing_if = "Option::is_none", default)]
    pub m: Option<i32>,
    #[serde(rename = "@s", skip_serializing_if = "Option::is_none", default)]
    pub s: Option<i32>,
    #[serde(rename = "@rad", skip_serializing_if = "Option::is_none", default)]
    pub rad: Option<i32>,
}

#[derive(Debug, PartialEq, Serialize, Deserialize)]
pub struct DisplayUnit {
    #[serde(rename = "@name")]
    pub name: String,
    #[serde(rename = "@factor")]
    pub factor: f64,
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
    #[serde(rename = "@description")]
    pub description: String,
    #[serde(rename = "Enumeration")]
    pub enumeration: Items,
}

#[derive(Debug, PartialEq, Serialize, Deserialize)]
pub struct Items {
    #[serde(rename = "Item", default)]
    pub items: Vec<Item>,
}

#[derive(Debug, PartialEq, Serialize, Deserialize)]
pub struct Item {
    #[serde(rename = "@name")]
    pub name: String,
    #[serde(rename = "@value")]
    pub value: i32,
    #[serde(rename = "@description")]
    pub description: String,
}

#[derive(Debug, PartialEq, Serialize, Deserialize)]
pub struct LogCategories {
    #[serde(rename = "Category", default)]
    pub categories: Vec<Category>,
}

#[derive(Debug, PartialEq, Serialize, Deserialize)]
pub struct Category {
    #[serde(rename = "@name")]
    pub name: String,
    #[serde(rename = "@description")]
    pub description: String,
}

#[derive(Debug, PartialEq, Serialize, Deserialize)]
pub struct DefaultExperiment {
    #[serde(rename = "@startTime")]
    pub start_time: f64,
    #[serde(rename = "@stopTime")]
    pub stop_time: f64,
    #[serde(rename = "@stepSize")]
    pub step_size: f64,
}

#[derive(Debug, PartialEq, Serialize, Deserialize)]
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
    #[serde(rename = "@causality")]
    pub causality: String,
    #[serde(rename = "@variability")]
    pub variability: String,
    #[serde(rename = "@initial", skip_serializing_if = "Option::is_none", default)]
    pub initial: Option<String>,
    #[serde(rename = "@description")]
    pub description: String,
    #[serde(rename = "$value")]
    pub element: Element,
}

/// The typed element inside a `ScalarVariable`; the variant name is the element name.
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

#[derive(Debug, PartialEq, Serialize, Deserialize)]
pub struct ModelStructure {
    #[serde(rename = "Outputs")]
    pub outputs: Unknowns,
    #[serde(rename = "InitialUnknowns")]
    pub initial_unknowns: Unknowns,
}

#[derive(Debug, PartialEq, Serialize, Deserialize)]
pub struct Unknowns {
    #[serde(rename = "Unknown", default)]
    pub unknowns: Vec<Unknown>,
}

#[derive(Debug, PartialEq, Serialize, Deserialize)]
pub struct Unknown {
    #[serde(rename = "@index")]
    pub index: u32,
}

fn causality_name(c: Causality) -> &'static str {
    match c {
        Causality::Parameter => "parameter",
        Causality::Input => "input",
        Causality::Output => "output",
    }
}

fn variability_name(v: Variability) -> &'static str {
    match v {
        Variability::Fixed => "fixed",
        Variability::Tunable => "tunable",
        Variability::Continuous => "continuous",
        Variability::Discrete => "discrete",
    }
}

fn integer_bound(b: Option<crate::variable::Bound>) -> Option<i32> {
    // Integer ranges are whole numbers by construction.
    b.map(|b| b.value as i32)
}

fn scalar<M>(v: &Variable<M>) -> ScalarVariable {
    let initial = match v.causality {
        Causality::Parameter => Some("exact".to_owned()),
        Causality::Output => Some("calculated".to_owned()),
        Causality::Input => None,
    };
    let start = v.start.clone();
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
        Value::Enumeration(t, _) => Element::Enumeration {
            declared_type: (*t).to_owned(),
            start: match start {
                Some(Start::Integer(x)) => Some(x),
                _ => None,
            },
        },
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
        initial,
        description: v.description.clone(),
        element,
    }
}

/// The description as typed structs, with `guid` in place.
pub fn description<M: Model>(info: &ModelInfo<M>, guid: &str) -> ModelDescription {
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
    let nonzero = |e: i32| (e != 0).then_some(e);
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
        unit_definitions: UnitDefinitions {
            units: h
                .units
                .iter()
                .map(|u| Unit {
                    name: u.name.into(),
                    base_unit: BaseUnit {
                        kg: nonzero(u.kg),
                        m: nonzero(u.m),
                        s: nonzero(u.s),
                        rad: nonzero(u.rad),
                    },
                    display_units: u
                        .display
                        .iter()
                        .map(|(name, factor)| DisplayUnit {
                            name: (*name).into(),
                            factor: *factor,
                        })
                        .collect(),
                })
                .collect(),
        },
        type_definitions: (!h.enums.is_empty()).then(|| TypeDefinitions {
            types: h
                .enums
                .iter()
                .map(|t| SimpleType {
                    name: t.name.into(),
                    description: t.description.into(),
                    enumeration: Items {
                        items: t
                            .items
                            .iter()
                            .map(|(name, value, description)| Item {
                                name: (*name).into(),
                                value: *value,
                                description: (*description).into(),
                            })
                            .collect(),
                    },
                })
                .collect(),
        }),
        log_categories: LogCategories {
            categories: h
                .log_categories
                .iter()
                .map(|c| Category {
                    name: c.name.into(),
                    description: c.description.into(),
                })
                .collect(),
        },
        default_experiment: DefaultExperiment {
            start_time: h.default_experiment.start_time,
            stop_time: h.default_experiment.stop_time,
            step_size: h.default_experiment.step_size,
        },
        model_variables: ModelVariables {
            variables: info.variables.iter().map(scalar).collect(),
        },
        model_structure: ModelStructure {
            initial_unknowns: Unknowns {
                unknowns: outputs.iter().map(|u| Unknown { index: u.index }).collect(),
            },
            outputs: Unknowns { unknowns: outputs },
        },
    }
}

/// Serialises a description, indented, with the XML declaration.
pub fn to_string(md: &ModelDescription) -> String {
    let mut body = String::new();
    let mut ser = quick_xml::se::Serializer::new(&mut body);
    ser.indent(' ', 2);
    md.serialize(ser)
        .expect("a model description always serialises");
    format!("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n{body}\n")
}

/// Reads a description back, for tests and tools.
pub fn parse(xml: &str) -> Result<ModelDescription, String> {
    quick_xml::de::from_str(xml).map_err(|e| format!("not an FMI 2.0 model description: {e}"))
}

pub(crate) fn write<M: Model>(info: &ModelInfo<M>, guid: &str) -> String {
    to_string(&description(info, guid))
}

pub(crate) fn guid_of<M: Model>(info: &ModelInfo<M>) -> String {
    let body = write(info, "");
    let id = uuid::Uuid::new_v5(&uuid::Uuid::NAMESPACE_OID, body.as_bytes());
    format!("{{{id}}}")
}
