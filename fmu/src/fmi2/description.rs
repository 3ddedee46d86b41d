//! What a model tells the generic layer about itself: its variables, units, types and
//! capabilities, and the `modelDescription.xml` generated from exactly that.
//!
//! Nothing here knows about legs. The model supplies one [`ModelInfo`]; the XML file,
//! the GUID and every run-time check of causality and variability come from it, so
//! they cannot drift apart.

use std::fmt::Write as _;

/// The value type of a scalar variable (enumerations travel as Integer).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum VarType {
    Real,
    Integer,
    Boolean,
    String,
    /// An Integer restricted to the items of a declared enumeration type.
    Enumeration(&'static str),
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Causality {
    Parameter,
    Input,
    Output,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Variability {
    Fixed,
    Tunable,
    Continuous,
    Discrete,
}

/// A start value, in the variable's own type.
#[derive(Clone, Debug, PartialEq)]
pub enum Start {
    Real(f64),
    Integer(i32),
    Boolean(bool),
    String(String),
}

/// One scalar variable as `modelDescription.xml` declares it.
#[derive(Clone, Debug, PartialEq)]
pub struct Variable {
    pub name: String,
    pub value_reference: u32,
    pub var_type: VarType,
    pub causality: Causality,
    pub variability: Variability,
    /// `None` for outputs, whose values are calculated.
    pub start: Option<Start>,
    pub unit: Option<&'static str>,
    pub display_unit: Option<&'static str>,
    pub min: Option<f64>,
    pub max: Option<f64>,
    pub description: String,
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

#[derive(Clone, Debug, PartialEq)]
pub struct EnumType {
    pub name: &'static str,
    pub description: &'static str,
    /// (name, value, description).
    pub items: Vec<(&'static str, i32, &'static str)>,
}

/// Everything `modelDescription.xml` says, and the identity checked at instantiation.
#[derive(Clone, Debug, PartialEq)]
pub struct ModelInfo {
    pub model_name: &'static str,
    pub model_identifier: &'static str,
    pub description: &'static str,
    pub version: &'static str,
    pub generation_tool: String,
    /// (name, description) of each log category.
    pub log_categories: Vec<(&'static str, &'static str)>,
    pub units: Vec<Unit>,
    pub enums: Vec<EnumType>,
    /// (start, stop, step) of the default experiment.
    pub default_experiment: (f64, f64, f64),
    pub variables: Vec<Variable>,
}

impl ModelInfo {
    /// The variable with value reference `vr` of a given base type, if any.
    ///
    /// Value references are dense from 1 in table order, so this is an index.
    pub fn variable(&self, vr: u32) -> Option<&Variable> {
        let v = self
            .variables
            .get(usize::try_from(vr).ok()?.checked_sub(1)?)?;
        debug_assert_eq!(v.value_reference, vr);
        Some(v)
    }

    /// A GUID that changes whenever anything in the description changes: a
    /// name-based (v5) UUID of the description's XML with the GUID left out.
    pub fn guid(&self) -> String {
        let body = self.xml_with_guid("");
        let id = uuid::Uuid::new_v5(&uuid::Uuid::NAMESPACE_OID, body.as_bytes());
        format!("{{{id}}}")
    }

    /// `modelDescription.xml`.
    pub fn xml(&self) -> String {
        self.xml_with_guid(&self.guid())
    }

    fn xml_with_guid(&self, guid: &str) -> String {
        let mut x = String::with_capacity(64 * 1024);
        let w = &mut x;
        let _ = writeln!(w, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
        let _ = writeln!(
            w,
            r#"<fmiModelDescription fmiVersion="2.0" modelName="{}" guid="{guid}" description="{}" version="{}" generationTool="{}" variableNamingConvention="structured" numberOfEventIndicators="0">"#,
            esc(self.model_name),
            esc(self.description),
            esc(self.version),
            esc(&self.generation_tool)
        );
        let _ = writeln!(
            w,
            r#"  <CoSimulation modelIdentifier="{}" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>"#,
            esc(self.model_identifier)
        );
        w.push_str("  <UnitDefinitions>\n");
        for u in &self.units {
            let _ = write!(w, r#"    <Unit name="{}">"#, esc(u.name));
            w.push_str("<BaseUnit");
            for (sym, e) in [("kg", u.kg), ("m", u.m), ("s", u.s), ("rad", u.rad)] {
                if e != 0 {
                    let _ = write!(w, r#" {sym}="{e}""#);
                }
            }
            w.push_str("/>");
            for (name, factor) in &u.display {
                let _ = write!(
                    w,
                    r#"<DisplayUnit name="{}" factor="{}"/>"#,
                    esc(name),
                    num(*factor)
                );
            }
            w.push_str("</Unit>\n");
        }
        w.push_str("  </UnitDefinitions>\n  <TypeDefinitions>\n");
        for t in &self.enums {
            let _ = writeln!(
                w,
                r#"    <SimpleType name="{}" description="{}">"#,
                esc(t.name),
                esc(t.description)
            );
            w.push_str("      <Enumeration>\n");
            for (name, value, description) in &t.items {
                let _ = writeln!(
                    w,
                    r#"        <Item name="{}" value="{value}" description="{}"/>"#,
                    esc(name),
                    esc(description)
                );
            }
            w.push_str("      </Enumeration>\n    </SimpleType>\n");
        }
        w.push_str("  </TypeDefinitions>\n  <LogCategories>\n");
        for (name, description) in &self.log_categories {
            let _ = writeln!(
                w,
                r#"    <Category name="{}" description="{}"/>"#,
                esc(name),
                esc(description)
            );
        }
        let (start, stop, step) = self.default_experiment;
        let _ = writeln!(
            w,
            r#"  </LogCategories>
  <DefaultExperiment startTime="{}" stopTime="{}" stepSize="{}"/>
  <ModelVariables>"#,
            num(start),
            num(stop),
            num(step)
        );
        for (i, v) in self.variables.iter().enumerate() {
            let _ = writeln!(w, "    <!-- {} -->", i + 1);
            self.write_variable(w, v);
        }
        w.push_str("  </ModelVariables>\n  <ModelStructure>\n    <Outputs>\n");
        let outputs: Vec<usize> = self
            .variables
            .iter()
            .enumerate()
            .filter(|(_, v)| v.causality == Causality::Output)
            .map(|(i, _)| i + 1)
            .collect();
        for i in &outputs {
            let _ = writeln!(w, r#"      <Unknown index="{i}"/>"#);
        }
        w.push_str("    </Outputs>\n    <InitialUnknowns>\n");
        for i in &outputs {
            let _ = writeln!(w, r#"      <Unknown index="{i}"/>"#);
        }
        w.push_str("    </InitialUnknowns>\n  </ModelStructure>\n</fmiModelDescription>\n");
        x
    }

    fn write_variable(&self, w: &mut String, v: &Variable) {
        let causality = match v.causality {
            Causality::Parameter => "parameter",
            Causality::Input => "input",
            Causality::Output => "output",
        };
        let variability = match v.variability {
            Variability::Fixed => "fixed",
            Variability::Tunable => "tunable",
            Variability::Continuous => "continuous",
            Variability::Discrete => "discrete",
        };
        let initial = match v.causality {
            Causality::Parameter => r#" initial="exact""#,
            Causality::Output => r#" initial="calculated""#,
            Causality::Input => "",
        };
        let _ = writeln!(
            w,
            r#"    <ScalarVariable name="{}" valueReference="{}" causality="{causality}" variability="{variability}"{initial} description="{}">"#,
            esc(&v.name),
            v.value_reference,
            esc(&v.description)
        );
        let mut attrs = String::new();
        if let VarType::Enumeration(t) = v.var_type {
            let _ = write!(attrs, r#" declaredType="{}""#, esc(t));
        }
        for (key, value) in [("unit", v.unit), ("displayUnit", v.display_unit)] {
            if let Some(value) = value {
                let _ = write!(attrs, r#" {key}="{}""#, esc(value));
            }
        }
        for (key, value) in [("min", v.min), ("max", v.max)] {
            if let Some(value) = value {
                let _ = write!(attrs, r#" {key}="{}""#, num(value));
            }
        }
        match &v.start {
            Some(Start::Real(x)) => {
                let _ = write!(attrs, r#" start="{}""#, num(*x));
            }
            Some(Start::Integer(x)) => {
                let _ = write!(attrs, r#" start="{x}""#);
            }
            Some(Start::Boolean(x)) => {
                let _ = write!(attrs, r#" start="{x}""#);
            }
            Some(Start::String(x)) => {
                let _ = write!(attrs, r#" start="{}""#, esc(x));
            }
            None => {}
        }
        let element = match v.var_type {
            VarType::Real => "Real",
            VarType::Integer => "Integer",
            VarType::Boolean => "Boolean",
            VarType::String => "String",
            VarType::Enumeration(_) => "Enumeration",
        };
        let _ = writeln!(w, "      <{element}{attrs}/>\n    </ScalarVariable>");
    }
}

/// A double in the shortest form that reads back to the same value.
fn num(x: f64) -> String {
    format!("{x:?}")
}

/// XML attribute escaping.
fn esc(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            _ => out.push(c),
        }
    }
    out
}
