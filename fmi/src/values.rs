//! Moving values between C arrays and the model: the argument checks both
//! standards make (NULL arrays, strings), each value's checks against its
//! declaration, and setting all or nothing.
//!
//! Which variables a call reaches is the layer's business (FMI 2.0 names one
//! scalar per value reference, FMI 3.0 a whole array); what happens to each of
//! them is this module's.

use std::ffi::{CStr, CString, c_char};
use std::slice;

use crate::instance::Core;
use crate::model::Model;
use crate::phase::Standard;
use crate::status::{Error, Result};
use crate::variable::{Access, BaseType, Number, Value, Variable};

/// `n` elements at `ptr`, or an error naming the argument when `ptr` is NULL.
///
/// # Safety
/// `ptr` must point at `n` valid elements when it is not NULL.
pub unsafe fn array<'a, T>(ptr: *const T, n: usize, what: &str) -> Result<&'a [T]> {
    if n == 0 {
        Ok(&[])
    } else if ptr.is_null() {
        Err(Error::error(format!(
            "`{what}` is NULL but {n} values were requested"
        )))
    } else {
        // SAFETY: the caller promises n elements.
        Ok(unsafe { slice::from_raw_parts(ptr, n) })
    }
}

/// # Safety
/// As [`array`], for writing.
pub unsafe fn array_mut<'a, T>(ptr: *mut T, n: usize, what: &str) -> Result<&'a mut [T]> {
    if n == 0 {
        Ok(&mut [])
    } else if ptr.is_null() {
        Err(Error::error(format!(
            "`{what}` is NULL but {n} values were requested"
        )))
    } else {
        // SAFETY: the caller promises n writable elements.
        Ok(unsafe { slice::from_raw_parts_mut(ptr, n) })
    }
}

/// # Safety
/// `s` must be NULL or a NUL-terminated string.
pub unsafe fn string<'a>(s: *const c_char, what: &str) -> Result<&'a str> {
    if s.is_null() {
        return Err(Error::error(format!("`{what}` is NULL")));
    }
    // SAFETY: non-NULL, and the host promises NUL termination.
    unsafe { CStr::from_ptr(s) }
        .to_str()
        .map_err(|_| Error::error(format!("`{what}` is not valid UTF-8")))
}

/// # Safety
/// `ptrs` must point at `n` entries, each NULL or a NUL-terminated string.
pub unsafe fn strings(ptrs: *const *const c_char, n: usize, what: &str) -> Result<Vec<String>> {
    // SAFETY: as the caller promises.
    let ptrs = unsafe { array(ptrs, n, what) }?;
    let item = format!("{what}[i]");
    // SAFETY: each entry is a C string or NULL.
    ptrs.iter()
        .map(|&p| unsafe { string(p, &item) }.map(str::to_owned))
        .collect()
}

/// A Rust value type the C functions move, tied to the variables that hold it.
pub trait Base: Sized + 'static {
    const TYPE: BaseType;
    fn access<M>(value: &Value<M>) -> Option<&Access<M, Self>>;
    /// The layer's own check of a value against its declaration.
    fn check<M: Model>(var: &Variable<M>, value: &Self) -> Result<()>;
}

impl Base for f64 {
    const TYPE: BaseType = BaseType::Real;
    fn access<M>(value: &Value<M>) -> Option<&Access<M, Self>> {
        match value {
            Value::Real(_, a) => Some(a),
            _ => None,
        }
    }
    fn check<M: Model>(var: &Variable<M>, &x: &Self) -> Result<()> {
        let Value::Real(attrs, _) = &var.value else {
            return Ok(()); // not a Real: the layer refused it before any check
        };
        if !x.is_finite() {
            return Err(Error::error(format!(
                "`{}` = {x} is not a finite number",
                var.name
            )));
        }
        if !attrs.range.contains(x) {
            return Err(Error::error(format!(
                "`{}` = {} is out of range: it must lie in {}",
                var.name,
                Number(x),
                attrs.range
            )));
        }
        Ok(())
    }
}

/// Whether `x` is an item of the enumeration type `t` of `var`, and the message
/// that lists the items when it is not.
pub fn check_item<M: Model>(var: &Variable<M>, t: &str, x: i64) -> Result<()> {
    let ty = M::info().enum_type(t).expect("checked by ModelInfo::new");
    if ty.items.iter().any(|(_, v, _)| i64::from(*v) == x) {
        Ok(())
    } else {
        Err(Error::error(format!(
            "`{}` = {x} is not an item of {t}: {}",
            var.name,
            ty.listing()
        )))
    }
}

impl Base for i32 {
    const TYPE: BaseType = BaseType::Integer;
    fn access<M>(value: &Value<M>) -> Option<&Access<M, Self>> {
        match value {
            Value::Integer(_, a) | Value::Enumeration(_, a) => Some(a),
            _ => None,
        }
    }
    fn check<M: Model>(var: &Variable<M>, &x: &Self) -> Result<()> {
        match &var.value {
            Value::Integer(range, _) if !range.contains(f64::from(x)) => {
                Err(Error::error(format!(
                    "`{}` = {x} is out of range: it must lie in {range}",
                    var.name
                )))
            }
            Value::Enumeration(t, _) => check_item(var, t, i64::from(x)),
            _ => Ok(()),
        }
    }
}

impl Base for bool {
    const TYPE: BaseType = BaseType::Boolean;
    fn access<M>(value: &Value<M>) -> Option<&Access<M, Self>> {
        match value {
            Value::Boolean(a) => Some(a),
            _ => None,
        }
    }
    fn check<M: Model>(_: &Variable<M>, _: &Self) -> Result<()> {
        Ok(())
    }
}

impl Base for String {
    const TYPE: BaseType = BaseType::String;
    fn access<M>(value: &Value<M>) -> Option<&Access<M, Self>> {
        match value {
            Value::String(a) => Some(a),
            _ => None,
        }
    }
    fn check<M: Model>(_: &Variable<M>, _: &Self) -> Result<()> {
        Ok(())
    }
}

fn accessor<M, T: Base>(var: &Variable<M>) -> Result<&Access<M, T>> {
    T::access(&var.value).ok_or_else(|| {
        Error::error(format!(
            "internal error: `{}` holds no {} value",
            var.name,
            T::TYPE
        ))
    })
}

/// The value of `var`, which the layer found to hold a `T`.
pub fn read<M: Model, T: Base>(model: &mut M, var: &Variable<M>) -> Result<T> {
    (accessor::<M, T>(var)?.get)(model).map_err(|e| e.context(format!("`{}`", var.name)))
}

/// Sets each target variable to its value. Every value is checked before any is
/// set, so a rejected call leaves the instance as it was: `targets` is walked
/// twice, and nothing is allocated.
pub fn write<'v, M: Model + 'v, T: Base>(
    core: &mut Core<M>,
    standard: &Standard,
    targets: impl Iterator<Item = Result<(&'v Variable<M>, T)>> + Clone,
) -> Result<()> {
    let phase = core.snap.state;
    for target in targets.clone() {
        let (var, v) = target?;
        var.check_settable(phase, standard)?;
        T::check(var, &v)?;
        if let Some(check) = &accessor::<M, T>(var)?.check {
            check(&v).map_err(|e| Error::error(format!("`{}`: {e}", var.name)))?;
        }
    }
    for target in targets {
        let (var, v) = target?;
        let set = accessor::<M, T>(var)?
            .set
            .as_ref()
            .expect("settable variables have setters");
        set(&mut core.snap.model, v);
    }
    core.snap.model.values_changed();
    Ok(())
}

/// Keeps `texts` alive in the instance until its next call and points `out` at them.
pub fn hand_out_strings<M: Model>(
    core: &mut Core<M>,
    texts: Vec<String>,
    out: &mut [*const c_char],
) {
    core.strings = texts
        .into_iter()
        .map(|t| CString::new(t.replace('\0', " ")).expect("NULs replaced"))
        .collect();
    for (slot, s) in out.iter_mut().zip(&core.strings) {
        *slot = s.as_ptr();
    }
}
