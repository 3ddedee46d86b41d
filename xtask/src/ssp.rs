//! `target/fmu/QuadLegSystem.ssp`: the controller FMU and the plant FMU wired as
//! one system (SSP 1.0, the Modelica Association's System Structure and
//! Parameterization), with every parameter's nominal value bound in the SSD.
//!
//! The SSD is written from typed structs; the parameters and the connectors'
//! types come from the two generated model descriptions, so the SSD cannot
//! disagree with the FMUs it packages.

use std::collections::BTreeMap;
use std::path::Path;

use quadleg_fmi::fmi2::xml::{Element, ModelDescription};
use serde::Serialize;

use crate::Result;
use crate::package::{Built, zip, zip_bytes};
use crate::target_dir;

/// The system's name, and the archive's.
const NAME: &str = "QuadLegSystem";
/// The components' names in the SSD.
const CONTROLLER: &str = "controller";
const PLANT: &str = "plant";

/// (from component, from variable, to component, to variable), per joint.
fn connections() -> Vec<(&'static str, String, &'static str, String)> {
    (1..=3)
        .flat_map(|i| {
            [
                (PLANT, format!("q[{i}]"), CONTROLLER, format!("q_meas[{i}]")),
                (
                    PLANT,
                    format!("qd[{i}]"),
                    CONTROLLER,
                    format!("qd_meas[{i}]"),
                ),
                (CONTROLLER, format!("tau[{i}]"), PLANT, format!("tau[{i}]")),
            ]
        })
        .collect()
}

/// Outputs nothing is wired to, declared so that a master records them (fmpy's
/// `simulate_ssp` returns only declared connectors).
const RECORDED: [(&str, &[&str]); 2] = [
    (CONTROLLER, &["e[1]", "e[2]", "e[3]", "rmse_norm", "energy"]),
    (PLANT, &["p[1]", "p[2]", "p[3]"]),
];

/// Values the system sets beyond the FMUs' own start values.
enum Override {
    /// An enumeration variable's item, by name.
    Item(&'static str),
    Integer(i32),
}

/// The controller measures the plant FMU instead of running its embedded one.
/// Both masters that read SSPs here step Jacobi-style, which applies each torque
/// one period late; `io_delay = 1` tells the controller so, and its `energy`
/// then counts the torque the plant held (docs/system.md).
const OVERRIDES: [(&str, &str, Override); 2] = [
    (CONTROLLER, "plant", Override::Item("external")),
    (CONTROLLER, "io_delay", Override::Integer(1)),
];

#[derive(Serialize)]
#[serde(rename = "ssd:SystemStructureDescription")]
struct Ssd {
    #[serde(rename = "@xmlns:ssd")]
    ssd: &'static str,
    #[serde(rename = "@xmlns:ssc")]
    ssc: &'static str,
    #[serde(rename = "@xmlns:ssv")]
    ssv: &'static str,
    #[serde(rename = "@xmlns:osp")]
    osp: &'static str,
    #[serde(rename = "@version")]
    version: &'static str,
    #[serde(rename = "@name")]
    name: &'static str,
    #[serde(rename = "ssd:System")]
    system: System,
    #[serde(rename = "ssd:DefaultExperiment")]
    default_experiment: Experiment,
}

#[derive(Serialize)]
struct System {
    #[serde(rename = "@name")]
    name: &'static str,
    #[serde(rename = "ssd:Elements")]
    elements: Elements,
    #[serde(rename = "ssd:Connections")]
    connections: Connections,
}

#[derive(Serialize)]
struct Elements {
    #[serde(rename = "ssd:Component")]
    components: Vec<Component>,
}

#[derive(Serialize)]
struct Component {
    #[serde(rename = "@name")]
    name: &'static str,
    #[serde(rename = "@type")]
    kind: &'static str,
    #[serde(rename = "@source")]
    source: String,
    #[serde(rename = "ssd:Connectors")]
    connectors: Connectors,
    #[serde(rename = "ssd:ParameterBindings")]
    bindings: Bindings,
}

#[derive(Serialize)]
struct Connectors {
    #[serde(rename = "ssd:Connector")]
    connectors: Vec<Connector>,
}

#[derive(Serialize)]
struct Connector {
    #[serde(rename = "@name")]
    name: String,
    #[serde(rename = "@kind")]
    kind: &'static str,
    #[serde(rename = "$value")]
    ty: ConnectorType,
}

/// Units are left out: neither master converts them, and every FMU variable is SI.
#[derive(Serialize)]
enum ConnectorType {
    #[serde(rename = "ssc:Real")]
    Real,
}

#[derive(Serialize)]
struct Bindings {
    #[serde(rename = "ssd:ParameterBinding")]
    binding: Binding,
}

#[derive(Serialize)]
struct Binding {
    #[serde(rename = "ssd:ParameterValues")]
    values: ParameterValues,
}

#[derive(Serialize)]
struct ParameterValues {
    #[serde(rename = "ssv:ParameterSet")]
    set: ParameterSet,
}

#[derive(Serialize)]
struct ParameterSet {
    #[serde(rename = "@version")]
    version: &'static str,
    #[serde(rename = "@name")]
    name: &'static str,
    #[serde(rename = "ssv:Parameters")]
    parameters: Parameters,
}

#[derive(Serialize)]
struct Parameters {
    #[serde(rename = "ssv:Parameter")]
    parameters: Vec<Parameter>,
}

#[derive(Serialize)]
struct Parameter {
    #[serde(rename = "@name")]
    name: String,
    #[serde(rename = "$value")]
    value: ParameterValue,
}

#[derive(Serialize)]
enum ParameterValue {
    #[serde(rename = "ssv:Real")]
    Real {
        #[serde(rename = "@value")]
        value: f64,
    },
    #[serde(rename = "ssv:Integer")]
    Integer {
        #[serde(rename = "@value")]
        value: i32,
    },
    #[serde(rename = "ssv:Boolean")]
    Boolean {
        #[serde(rename = "@value")]
        value: bool,
    },
    #[serde(rename = "ssv:String")]
    String {
        #[serde(rename = "@value")]
        value: String,
    },
    #[serde(rename = "ssv:Enumeration")]
    Enumeration {
        #[serde(rename = "@value")]
        value: String,
    },
}

#[derive(Serialize)]
struct Connections {
    #[serde(rename = "ssd:Connection")]
    connections: Vec<Connection>,
}

#[derive(Serialize)]
struct Connection {
    #[serde(rename = "@startElement")]
    start_element: &'static str,
    #[serde(rename = "@startConnector")]
    start_connector: String,
    #[serde(rename = "@endElement")]
    end_element: &'static str,
    #[serde(rename = "@endConnector")]
    end_connector: String,
}

#[derive(Serialize)]
struct Experiment {
    #[serde(rename = "@startTime")]
    start_time: f64,
    #[serde(rename = "@stopTime")]
    stop_time: f64,
    #[serde(rename = "ssd:Annotations")]
    annotations: Annotations,
}

/// libcosim takes its step from this OSP annotation, and crashes without one
/// when the caller gives no step size.
#[derive(Serialize)]
struct Annotations {
    #[serde(rename = "ssc:Annotation")]
    annotation: OspAnnotation,
}

#[derive(Serialize)]
struct OspAnnotation {
    #[serde(rename = "@type")]
    kind: &'static str,
    #[serde(rename = "osp:Algorithm")]
    algorithm: OspAlgorithm,
}

#[derive(Serialize)]
struct OspAlgorithm {
    #[serde(rename = "osp:FixedStepAlgorithm")]
    fixed_step: FixedStep,
}

#[derive(Serialize)]
struct FixedStep {
    #[serde(rename = "@baseStepSize")]
    base_step_size: f64,
}

/// The nominal value of every parameter of `md`, its start value, with the
/// system's overrides for `component`.
fn nominal_parameters(component: &str, md: &ModelDescription) -> Result<Vec<Parameter>> {
    let items: BTreeMap<(&str, i32), &str> = md
        .type_definitions
        .iter()
        .flat_map(|d| &d.types)
        .flat_map(|t| {
            t.enumeration
                .items
                .iter()
                .map(move |i| ((t.name.as_str(), i.value), i.name.as_str()))
        })
        .collect();
    let mut out = Vec::new();
    for v in &md.model_variables.variables {
        if v.causality != "parameter" {
            continue;
        }
        let value = match &v.element {
            Element::Real { start: Some(x), .. } => ParameterValue::Real { value: *x },
            Element::Integer { start: Some(x), .. } => ParameterValue::Integer { value: *x },
            Element::Boolean { start: Some(b) } => ParameterValue::Boolean { value: *b },
            Element::String { start: Some(s) } => ParameterValue::String { value: s.clone() },
            Element::Enumeration {
                declared_type,
                start: Some(x),
            } => ParameterValue::Enumeration {
                value: items
                    .get(&(declared_type.as_str(), *x))
                    .ok_or_else(|| format!("{}: no item {x} in {declared_type}", v.name))?
                    .to_string(),
            },
            _ => return Err(format!("parameter {} has no start value", v.name)),
        };
        let value = match OVERRIDES
            .iter()
            .find(|(c, name, _)| *c == component && *name == v.name)
        {
            Some((_, _, Override::Item(item))) => ParameterValue::Integer {
                value: code(md, &v.name, item)?,
            },
            Some((_, _, Override::Integer(value))) => ParameterValue::Integer { value: *value },
            None => value,
        };
        out.push(Parameter {
            name: v.name.clone(),
            value,
        });
    }
    for (c, name, _) in &OVERRIDES {
        if *c == component && !out.iter().any(|p| p.name == *name) {
            return Err(format!("{component} has no parameter {name} to set"));
        }
    }
    Ok(out)
}

/// The code of enumeration item `item` of variable `name`. The FMI 2.0 layer
/// writes enumeration variables as Integer (libcosim drops Enumeration ones) and
/// names their type in the description; the type's items are still declared.
fn code(md: &ModelDescription, name: &str, item: &str) -> Result<i32> {
    let v = md
        .model_variables
        .variables
        .iter()
        .find(|v| v.name == name)
        .ok_or_else(|| format!("no variable {name}"))?;
    md.type_definitions
        .iter()
        .flat_map(|d| &d.types)
        .filter(|t| v.description.contains(&format!("({}: ", t.name)))
        .flat_map(|t| &t.enumeration.items)
        .find(|i| i.name == item)
        .map(|i| i.value)
        .ok_or_else(|| format!("{name} has no item {item}"))
}

/// The component for one FMU: the connectors the system wires and its parameters.
fn component(name: &'static str, built: &Built) -> Result<Component> {
    let md = quadleg_fmi::fmi2::xml::parse(&built.integer_description)?;
    let mut connectors = Vec::new();
    let recorded = RECORDED
        .iter()
        .filter(|(c, _)| *c == name)
        .flat_map(|(_, names)| names.iter().map(|n| (n.to_string(), "output")));
    let wired = connections()
        .into_iter()
        .filter_map(|(from, out, to, input)| match (from == name, to == name) {
            (true, _) => Some((out, "output")),
            (_, true) => Some((input, "input")),
            _ => None,
        });
    // fmpy's SSP reader wires an undeclared input to the previous connection's
    // source, so every wired input is declared, and no other.
    for (variable, kind) in wired.chain(recorded) {
        let v = md
            .model_variables
            .variables
            .iter()
            .find(|v| v.name == variable)
            .ok_or_else(|| format!("{name} has no variable {variable}"))?;
        let Element::Real { .. } = &v.element else {
            return Err(format!("{name}.{variable} is not a Real"));
        };
        connectors.push(Connector {
            name: variable,
            kind,
            ty: ConnectorType::Real,
        });
    }
    Ok(Component {
        name,
        kind: "application/x-fmu-sharedlibrary",
        source: format!("resources/{}.fmu", built.spec.identifier),
        connectors: Connectors { connectors },
        bindings: Bindings {
            binding: Binding {
                values: ParameterValues {
                    set: ParameterSet {
                        version: "1.0",
                        name: "nominal",
                        parameters: Parameters {
                            parameters: nominal_parameters(name, &md)?,
                        },
                    },
                },
            },
        },
    })
}

/// `SystemStructure.ssd` for the controller and the plant.
fn ssd(controller: &Built, plant: &Built) -> Result<String> {
    let md = quadleg_fmi::fmi2::xml::parse(&controller.integer_description)?;
    let ssd = Ssd {
        ssd: "http://ssp-standard.org/SSP1/SystemStructureDescription",
        ssc: "http://ssp-standard.org/SSP1/SystemStructureCommon",
        ssv: "http://ssp-standard.org/SSP1/SystemStructureParameterValues",
        osp: "http://opensimulationplatform.com/SSP/OSPAnnotations",
        version: "1.0",
        name: NAME,
        system: System {
            name: NAME,
            elements: Elements {
                components: vec![component(CONTROLLER, controller)?, component(PLANT, plant)?],
            },
            connections: Connections {
                connections: connections()
                    .into_iter()
                    .map(|(a, x, b, y)| Connection {
                        start_element: a,
                        start_connector: x,
                        end_element: b,
                        end_connector: y,
                    })
                    .collect(),
            },
        },
        default_experiment: Experiment {
            start_time: md.default_experiment.start_time,
            stop_time: md.default_experiment.stop_time,
            annotations: Annotations {
                annotation: OspAnnotation {
                    kind: "com.opensimulationplatform",
                    algorithm: OspAlgorithm {
                        fixed_step: FixedStep {
                            base_step_size: md.default_experiment.step_size,
                        },
                    },
                },
            },
        },
    };
    let mut xml = String::from("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    let mut ser = quick_xml::se::Serializer::new(&mut xml);
    ser.indent(' ', 2);
    ssd.serialize(ser).map_err(|e| e.to_string())?;
    xml.push('\n');
    Ok(xml)
}

/// Writes `target/fmu/QuadLegSystem.ssp` from the packaged FMUs.
pub fn write(root: &Path, built: &[Built]) -> Result {
    let find = |id: &str| {
        built
            .iter()
            .find(|b| b.spec.identifier == id)
            .ok_or_else(|| format!("{id} was not packaged"))
    };
    let (controller, plant) = (find("QuadLegController")?, find("QuadLegPlant")?);
    let ssd = ssd(controller, plant)?;
    // Each FMU's own copy: the same binaries and GUID-checked description, in
    // the integer-enumerations dialect, since libcosim drops Enumeration
    // variables and could not set `plant = external` otherwise.
    let mut entries = vec![("SystemStructure.ssd".to_owned(), ssd.into_bytes())];
    for b in [controller, plant] {
        entries.push((
            format!("resources/{}.fmu", b.spec.identifier),
            zip_bytes(&b.entries(2, b.integer_description.as_bytes())?)?,
        ));
    }
    entries.extend(crate::licenses::entries(
        "documentation/licenses/",
        &[controller.spec.package, plant.spec.package],
    )?);
    let out = target_dir(root).join("fmu").join(format!("{NAME}.ssp"));
    zip(&out, &entries)?;
    eprintln!("xtask: wrote {}", out.display());
    Ok(())
}
