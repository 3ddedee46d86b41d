//! The study's scenario set, read from TOML (`scenarios/paper.toml` is the default).

use std::path::Path as FsPath;

use quadleg_leg::Vec3;
use serde::{Deserialize, Serialize};

use crate::Error;
use crate::config::Config;
use crate::control::ControllerKind;

/// Model keys that the sweeps set for every run, with the scenario keys that set
/// them: a value under `[model]` would be ignored, so it is refused.
pub const SWEPT: [(&str, &str); 2] = [
    (
        "model.initial_deviation",
        "`nominal_deviation_mm` and `deviation_sweep_mm`",
    ),
    ("model.plant.mass_uncertainty", "`mass_sweep`"),
];

/// The default scenario file, shipped in the repository and compiled in.
pub const PAPER_SCENARIO: &str = include_str!("../../../scenarios/paper.toml");

/// Which runs make up a study (docs/model.md §7), and the model they share. Every
/// omitted key keeps the paper's value ([`Scenario::default`]); unknown keys are
/// errors.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Scenario {
    /// Controllers to compare, by name.
    pub controllers: Vec<String>,
    /// The nominal initial deviation (Δ4), in mm.
    pub nominal_deviation_mm: [f64; 3],
    /// The initial-deviation sweep (Table IV), in mm, run with no mass uncertainty.
    pub deviation_sweep_mm: Vec<[f64; 3]>,
    /// The mass-uncertainty sweep, as fractions, run at the nominal deviation.
    pub mass_sweep: Vec<f64>,
    /// Overrides of any model parameter; omitted fields keep the model's defaults.
    /// `initial_deviation` and `plant.mass_uncertainty` are the sweeps' ([`SWEPT`]):
    /// a scenario that sets them is refused.
    pub model: Config,
}

impl Default for Scenario {
    /// The paper's study, docs/model.md §7; `scenarios/paper.toml` says the same, and a
    /// test keeps the two equal.
    fn default() -> Self {
        let step = [5.0, 1.0, -3.0];
        Self {
            controllers: ["SMC", "TJ", "ATJ"].map(String::from).to_vec(),
            nominal_deviation_mm: [20.0, 4.0, -12.0],
            deviation_sweep_mm: (0..6).map(|k| step.map(|x| x * f64::from(k))).collect(),
            mass_sweep: vec![0.0, 0.05, 0.10, 0.15, 0.20, 0.25, 0.50, 1.00],
            model: Config::default(),
        }
    }
}

impl Scenario {
    /// The paper's study.
    pub fn paper() -> Self {
        Self::from_toml(PAPER_SCENARIO, "scenarios/paper.toml")
            .expect("the shipped scenario parses")
    }

    /// Parses and validates a scenario; `origin` names it in errors.
    pub fn from_toml(text: &str, origin: &str) -> Result<Self, Error> {
        if let Ok(table) = text.parse::<toml::Table>() {
            for (key, owner) in SWEPT {
                if lookup(&table, key).is_some() {
                    return Err(Error::Scenario {
                        origin: origin.into(),
                        message: format!(
                            "`{key}` is set for each run by the study's sweeps, so a value here would be ignored; set {owner} instead"
                        ),
                    });
                }
            }
        }
        parse_checked(text, origin, Self::validate)
    }

    /// The paper's scenario as TOML, with every key a scenario may set (`quadleg
    /// defaults`): the sweeps' own model keys ([`SWEPT`]) are left out.
    pub fn defaults_toml() -> String {
        let mut table = toml::Table::try_from(Self::paper()).expect("a scenario is a table");
        for (key, _) in SWEPT {
            let (parent, leaf) = key.rsplit_once('.').expect("a dotted key");
            if let Some(toml::Value::Table(t)) = lookup_mut(&mut table, parent) {
                t.remove(leaf);
            }
        }
        // Not pretty: that writes each vector one number per line.
        toml::to_string(&table).expect("a table prints")
    }

    pub fn from_file(path: &FsPath) -> Result<Self, Error> {
        Self::from_toml(&read(path)?, &path.display().to_string())
    }

    /// The controllers, parsed; an unknown name is an error that lists the valid ones.
    pub fn controller_kinds(&self) -> Result<Vec<ControllerKind>, quadleg_core::Error> {
        self.controllers.iter().map(|name| name.parse()).collect()
    }

    pub fn nominal_deviation(&self) -> Vec3 {
        mm(self.nominal_deviation_mm)
    }

    /// Every (deviation, mass uncertainty) pair to run, each once, in a stable order.
    pub fn cases(&self) -> Vec<Case> {
        let mut cases: Vec<Case> = Vec::new();
        let mut push = |deviation_mm: [f64; 3], mass_uncertainty: f64| {
            let case = Case {
                deviation_mm,
                mass_uncertainty,
            };
            if !cases.contains(&case) {
                cases.push(case);
            }
        };
        for &d in &self.deviation_sweep_mm {
            push(d, 0.0);
        }
        for &u in &self.mass_sweep {
            push(self.nominal_deviation_mm, u);
        }
        cases
    }

    /// The model for one case.
    pub fn config_for(&self, case: &Case) -> Config {
        let mut config = self.model.clone();
        config.initial_deviation = mm(case.deviation_mm);
        config.plant.mass_uncertainty = case.mass_uncertainty;
        config
    }

    fn validate(&self) -> Result<(), quadleg_core::Error> {
        use quadleg_core::Error;
        if self.controllers.is_empty() {
            return Err(Error::Config(
                "`controllers` must name at least one controller".into(),
            ));
        }
        self.controller_kinds()?;
        let finite = |name: &str, x: f64| {
            if x.is_finite() {
                Ok(())
            } else {
                Err(Error::Config(format!(
                    "`{name}` contains {x}, which is not a finite number"
                )))
            }
        };
        for x in self.nominal_deviation_mm {
            finite("nominal_deviation_mm", x)?;
        }
        for x in self.deviation_sweep_mm.iter().flatten() {
            finite("deviation_sweep_mm", *x)?;
        }
        for &u in &self.mass_sweep {
            finite("mass_sweep", u)?;
        }
        // Every case's model must be runnable: catch a bad value before any run starts.
        for case in self.cases() {
            let config = self.config_for(&case);
            config.validate().map_err(|e| match e {
                // The model's key, as the scenario file writes it.
                Error::Parameter {
                    name,
                    value,
                    reason,
                } => Error::Config(format!("`model.{name}` = {value}: {reason}")),
                e => e,
            })?;
            crate::sim::initial_joints(&config)
                .map_err(|e| Error::Config(format!("deviation {:?} mm: {e}", case.deviation_mm)))?;
        }
        crate::sim::check_path_reachable(&self.model)?;
        Ok(())
    }
}

/// One (initial deviation, mass uncertainty) combination.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Case {
    pub deviation_mm: [f64; 3],
    pub mass_uncertainty: f64,
}

/// A scenario file's text as `T`, checked by `validate`; `origin` names the file
/// in every error, and a key that does not fit is named by its full path
/// (`mass_uncertainty.count`). The study's and the map's scenarios are both read
/// this way.
pub fn parse_checked<T: serde::de::DeserializeOwned, E: std::fmt::Display>(
    text: &str,
    origin: &str,
    validate: impl FnOnce(&T) -> Result<(), E>,
) -> Result<T, Error> {
    let refused = |message: String| Error::Scenario {
        origin: origin.into(),
        message,
    };
    let de = toml::Deserializer::parse(text).map_err(|e| {
        refused(format!(
            "{}{}",
            at(text, e.span()),
            plain_words(e.message().trim_end())
        ))
    })?;
    let scenario: T = serde_path_to_error::deserialize(de).map_err(|e| {
        let inner = e.inner();
        let message = plain_words(inner.message().trim_end());
        let place = at(text, inner.span()).trim_end_matches(": ").to_owned();
        match (e.path().to_string().as_str(), place.is_empty()) {
            ("." | "", true) => refused(message),
            ("." | "", false) => refused(format!("{place}: {message}")),
            (path, true) => refused(format!("`{path}`: {message}")),
            (path, false) => refused(format!("`{path}` ({place}): {message}")),
        }
    })?;
    validate(&scenario).map_err(|e| refused(e.to_string()))?;
    Ok(scenario)
}

/// "line L, column C: " of a byte span of `text`, or nothing without a span.
fn at(text: &str, span: Option<std::ops::Range<usize>>) -> String {
    let Some(span) = span else {
        return String::new();
    };
    let before = &text[..span.start.min(text.len())];
    let line = before.matches('\n').count() + 1;
    let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    format!("line {line}, column {column}: ")
}

/// A serde message in a user's words: the Rust type names it ends with
/// ("expected usize") become what a scenario file holds.
pub fn plain_words(message: &str) -> String {
    const WORDS: [(&str, &str); 14] = [
        ("expected usize", "expected a whole number of at least 0"),
        ("expected u64", "expected a whole number of at least 0"),
        ("expected u32", "expected a whole number of at least 0"),
        ("expected i64", "expected a whole number"),
        ("expected i32", "expected a whole number"),
        ("expected f64", "expected a number"),
        ("expected a sequence", "expected a list"),
        ("expected a map", "expected a table"),
        ("expected a string", "expected a quoted text"),
        ("expected a boolean", "expected true or false"),
        ("floating point `", "number `"),
        ("integer `", "number `"),
        ("invalid type: sequence", "invalid type: a list"),
        ("invalid type: map", "invalid type: a table"),
    ];
    let mut text = message.to_owned();
    for (rust, plain) in WORDS {
        text = text.replace(rust, plain);
    }
    // `[f64; 3]` and structs: "expected an array of length 3", "struct X".
    text = text.replace(
        "expected an array of length 3",
        "expected a list of 3 numbers",
    );
    if let Some(i) = text.find("expected struct ") {
        text.truncate(i);
        text.push_str("expected a table");
    }
    text
}

/// A scenario file's text.
pub fn read(path: &FsPath) -> Result<String, Error> {
    std::fs::read_to_string(path).map_err(Error::io("read the scenario", path))
}

/// The value at a dotted key path of a TOML table.
fn lookup<'a>(table: &'a toml::Table, key: &str) -> Option<&'a toml::Value> {
    let mut parts = key.split('.');
    let mut value = table.get(parts.next()?)?;
    for part in parts {
        value = value.as_table()?.get(part)?;
    }
    Some(value)
}

fn lookup_mut<'a>(table: &'a mut toml::Table, key: &str) -> Option<&'a mut toml::Value> {
    let mut parts = key.split('.');
    let mut value = table.get_mut(parts.next()?)?;
    for part in parts {
        value = value.as_table_mut()?.get_mut(part)?;
    }
    Some(value)
}

fn mm(v: [f64; 3]) -> Vec3 {
    Vec3::from(v) * 1e-3
}
