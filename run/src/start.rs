//! `--set NAME=VALUE`: start values, checked against the FMU's description before
//! any instance exists, and set in initialization mode.

use quadleg_core::ControllerKind;
use quadleg_fmi::Enumeration;

use crate::error::{FmuError, RunError};
use crate::fmu::{Fmu, Kind, Slave, Variable};

/// A typed start value.
#[derive(Clone, Debug, PartialEq)]
pub enum Value {
    Real(f64),
    Integer(i32),
    Boolean(bool),
    String(String),
}

/// The variables the runner sets itself: the coupling is its job, and so is
/// telemetry, which it publishes after each command instead of inside the step.
pub const OWNED: [&str; 3] = ["plant", "leg", "telemetry"];

/// Parses `NAME=VALUE` for the FMU's variable NAME.
pub fn parse(fmu: &Fmu, text: &str) -> Result<(Variable, Value), RunError> {
    let refused = |why: String| RunError::Set {
        text: text.to_owned(),
        why,
    };
    let (name, value) = text
        .split_once('=')
        .ok_or_else(|| refused("write NAME=VALUE".into()))?;
    let (name, value) = (name.trim(), value.trim());
    if OWNED.contains(&name) {
        return Err(refused(format!(
            "the runner sets `{name}` itself (plant = external, leg = each --leg, telemetry published by the runner)"
        )));
    }
    let v = fmu.variable(name).map_err(|e| refused(e.to_string()))?;
    if v.causality != "parameter" {
        return Err(refused(format!(
            "`{name}` is not a parameter (its causality is {})",
            v.causality
        )));
    }
    let bad = |what: &str| refused(format!("`{value}` is not {what}"));
    let parsed = match v.kind {
        Kind::Real => Value::Real(value.parse().map_err(|_| bad("a number"))?),
        // FMI 2.0 FMUs of this layer write enumerations as Integer (libcosim drops
        // Enumeration variables), so `controller` may arrive as either kind.
        Kind::Integer | Kind::Enumeration => Value::Integer(match value.parse() {
            Ok(code) => code,
            Err(_) if name == "controller" => ControllerKind::from_item_name(value)
                .map(ControllerKind::code)
                .ok_or_else(|| bad("a controller (SMC, TJ, ATJ or its code)"))?,
            Err(_) => return Err(bad("an integer")),
        }),
        Kind::Boolean => Value::Boolean(match value {
            "true" | "1" => true,
            "false" | "0" => false,
            _ => return Err(bad("true or false")),
        }),
        Kind::String => Value::String(value.to_owned()),
    };
    Ok((v.clone(), parsed))
}

/// Sets one start value; the FMU's own checks name a value it refuses.
pub fn apply(slave: &Slave, var: &Variable, value: &Value) -> Result<(), FmuError> {
    match value {
        Value::Real(x) => slave.set_reals(&[var.vr], &[*x]),
        Value::Integer(i) => slave.set_integer(var.vr, *i),
        Value::Boolean(b) => slave.set_boolean(var.vr, *b),
        Value::String(s) => slave.set_string(var.vr, s),
    }
}
