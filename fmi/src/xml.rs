//! The parts of `modelDescription.xml` that FMI 2.0 and FMI 3.0 spell alike, as
//! typed structs written and read with quick-xml's serde support, never with
//! format strings: units, enumeration items, log categories, the default
//! experiment. Each layer's `xml` module declares the rest of its standard's
//! description around them.

use serde::{Deserialize, Serialize};

use crate::info::{EnumType, Header};
use crate::variable::{Causality, Variability};

#[derive(Debug, Default, PartialEq, Serialize, Deserialize)]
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
pub struct Item {
    #[serde(rename = "@name")]
    pub name: String,
    #[serde(rename = "@value")]
    pub value: i32,
    #[serde(rename = "@description")]
    pub description: String,
}

#[derive(Debug, Default, PartialEq, Serialize, Deserialize)]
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

#[derive(Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct DefaultExperiment {
    #[serde(rename = "@startTime")]
    pub start_time: f64,
    #[serde(rename = "@stopTime")]
    pub stop_time: f64,
    #[serde(rename = "@stepSize")]
    pub step_size: f64,
}

/// The `causality` attribute: both standards spell these alike.
pub fn causality_name(c: Causality) -> &'static str {
    match c {
        Causality::Parameter => "parameter",
        Causality::Input => "input",
        Causality::Output => "output",
    }
}

/// The `variability` attribute: both standards spell these alike.
pub fn variability_name(v: Variability) -> &'static str {
    match v {
        Variability::Fixed => "fixed",
        Variability::Tunable => "tunable",
        Variability::Continuous => "continuous",
        Variability::Discrete => "discrete",
    }
}

/// The `initial` attribute both standards give a variable of this causality.
pub fn initial_name(c: Causality) -> Option<String> {
    match c {
        Causality::Parameter => Some("exact".to_owned()),
        Causality::Output => Some("calculated".to_owned()),
        Causality::Input => None,
    }
}

pub fn unit_definitions(h: &Header) -> UnitDefinitions {
    let nonzero = |e: i32| (e != 0).then_some(e);
    UnitDefinitions {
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
    }
}

pub fn items(t: &EnumType) -> Vec<Item> {
    t.items
        .iter()
        .map(|(name, value, description)| Item {
            name: (*name).into(),
            value: *value,
            description: (*description).into(),
        })
        .collect()
}

pub fn log_categories(h: &Header) -> LogCategories {
    LogCategories {
        categories: h
            .log_categories
            .iter()
            .map(|c| Category {
                name: c.name.into(),
                description: c.description.into(),
            })
            .collect(),
    }
}

pub fn default_experiment(h: &Header) -> DefaultExperiment {
    DefaultExperiment {
        start_time: h.default_experiment.start_time,
        stop_time: h.default_experiment.stop_time,
        step_size: h.default_experiment.step_size,
    }
}

/// Serialises a description, indented, with the XML declaration.
pub fn to_string(md: &impl Serialize) -> String {
    let mut body = String::new();
    let mut ser = quick_xml::se::Serializer::new(&mut body);
    ser.indent(' ', 2);
    md.serialize(ser)
        .expect("a model description always serialises");
    format!("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n{body}\n")
}

/// A name-based (v5) UUID of a description's text written with an empty token,
/// braced: it changes whenever anything in the description changes.
pub fn token_of(untokened: &str) -> String {
    let id = uuid::Uuid::new_v5(&uuid::Uuid::NAMESPACE_OID, untokened.as_bytes());
    format!("{{{id}}}")
}
