//! One error type for the leg model, naming what was wrong.

use crate::Vec3;

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Error {
    /// The inverse kinematics has no solution: the foot cannot reach the point.
    #[error(
        "point ({:.4}, {:.4}, {:.4}) m is out of the leg's reach: {reason}",
        point.x,
        point.y,
        point.z
    )]
    Unreachable { point: Vec3, reason: &'static str },
    /// A parameter is NaN, infinite or outside its legal range.
    #[error("invalid parameter `{name}` = {value}: {reason}")]
    InvalidParameter {
        name: String,
        value: f64,
        reason: &'static str,
    },
    /// The mass matrix lost positive definiteness, or the state went non-finite.
    #[error("the leg's dynamics diverged: {0}")]
    Diverged(&'static str),
}

/// Checks that `value` is finite and strictly positive, naming it otherwise.
pub fn require_positive(name: &str, value: f64) -> Result<(), Error> {
    if !value.is_finite() {
        Err(invalid(name, value, "must be a finite number"))
    } else if value <= 0.0 {
        Err(invalid(name, value, "must be greater than zero"))
    } else {
        Ok(())
    }
}

/// Checks that `value` is finite and not negative, naming it otherwise.
pub fn require_non_negative(name: &str, value: f64) -> Result<(), Error> {
    if !value.is_finite() {
        Err(invalid(name, value, "must be a finite number"))
    } else if value < 0.0 {
        Err(invalid(name, value, "must not be negative"))
    } else {
        Ok(())
    }
}

/// Checks that `value` is finite, naming it otherwise.
pub fn require_finite(name: &str, value: f64) -> Result<(), Error> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(invalid(name, value, "must be a finite number"))
    }
}

/// Checks every component of a vector with `check`, naming the component as `name[i]`.
pub fn require_each(
    name: &str,
    v: &Vec3,
    check: fn(&str, f64) -> Result<(), Error>,
) -> Result<(), Error> {
    for (i, &x) in v.iter().enumerate() {
        check(&format!("{name}[{}]", i + 1), x)?;
    }
    Ok(())
}

fn invalid(name: &str, value: f64, reason: &'static str) -> Error {
    Error::InvalidParameter {
        name: name.to_owned(),
        value,
        reason,
    }
}
