//! A model's variables, declared once with their value's type, range and where the
//! value lives. The description, the start values and every run-time check come
//! from this one declaration.
//!
//! A variable's accessor is typed by its base type, so a Real getter can only ever
//! reach a Real: asking a Boolean for a Real is an error the layer answers, never a
//! case the model has to handle.
//!
//! Variables are scalars. The elements of a vector are declared as such with
//! [`Variable::element`]; a standard with arrays shows them as one.

use std::fmt;

use crate::phase::{Phase, Standard};
use crate::status::{Error, Result};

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

/// One end of a range.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bound {
    pub value: f64,
    /// Whether the end itself is allowed. The description can only say `min` or
    /// `max`; an open end is checked here as well.
    pub inclusive: bool,
}

/// The values a number may take. Both ends are optional.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Range {
    pub min: Option<Bound>,
    pub max: Option<Bound>,
}

impl Range {
    pub const ANY: Self = Self {
        min: None,
        max: None,
    };

    pub fn contains(&self, x: f64) -> bool {
        let above = self
            .min
            .is_none_or(|b| x > b.value || (b.inclusive && x == b.value));
        let below = self
            .max
            .is_none_or(|b| x < b.value || (b.inclusive && x == b.value));
        above && below
    }
}

/// Written as mathematicians do: `(0, 1000]`, `[1, ∞)`.
impl fmt::Display for Range {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.min {
            Some(b) => write!(
                f,
                "{}{}",
                if b.inclusive { '[' } else { '(' },
                Number(b.value)
            )?,
            None => f.write_str("(-∞")?,
        }
        match self.max {
            Some(b) => write!(
                f,
                ", {}{}",
                Number(b.value),
                if b.inclusive { ']' } else { ')' }
            ),
            None => f.write_str(", ∞)"),
        }
    }
}

/// A number as a message shows it: `0.001` and `3600`, but `1e-300` and `1e15`
/// rather than hundreds of digits.
#[derive(Clone, Copy, Debug)]
pub struct Number(pub f64);

impl fmt::Display for Number {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let x = self.0;
        if x != 0.0 && x.is_finite() && !(1e-4..1e9).contains(&x.abs()) {
            write!(f, "{x:e}")
        } else {
            write!(f, "{x}")
        }
    }
}

/// Reads a value from the model.
pub type Getter<M, T> = Box<dyn Fn(&mut M) -> Result<T> + Send + Sync>;
/// Writes a value that passed every check.
pub type Setter<M, T> = Box<dyn Fn(&mut M, T) + Send + Sync>;
/// A model's own check of a value, beyond its range; the message says why not.
pub type Check<T> = Box<dyn Fn(&T) -> std::result::Result<(), String> + Send + Sync>;

/// Where a value of type `T` lives in model `M`.
pub struct Access<M, T> {
    pub get: Getter<M, T>,
    /// `None` for outputs.
    pub set: Option<Setter<M, T>>,
    pub check: Option<Check<T>>,
}

impl<M, T> Access<M, T> {
    /// An output: read only.
    pub fn read(get: impl Fn(&mut M) -> Result<T> + Send + Sync + 'static) -> Self {
        Self {
            get: Box::new(get),
            set: None,
            check: None,
        }
    }

    /// A parameter or input.
    pub fn read_write(
        get: impl Fn(&mut M) -> T + Send + Sync + 'static,
        set: impl Fn(&mut M, T) + Send + Sync + 'static,
    ) -> Self {
        Self {
            get: Box::new(move |m| Ok(get(m))),
            set: Some(Box::new(set)),
            check: None,
        }
    }

    /// The same, with the model's own check of a value before it is set.
    pub fn checked(
        mut self,
        check: impl Fn(&T) -> std::result::Result<(), String> + Send + Sync + 'static,
    ) -> Self {
        self.check = Some(Box::new(check));
        self
    }
}

/// A Real's unit and range.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RealAttributes {
    pub unit: Option<&'static str>,
    pub display_unit: Option<&'static str>,
    pub range: Range,
}

/// A variable's value: its base type and what goes with it.
pub enum Value<M> {
    Real(RealAttributes, Access<M, f64>),
    Integer(Range, Access<M, i32>),
    /// An Integer restricted to the items of the named enumeration type.
    Enumeration(&'static str, Access<M, i32>),
    Boolean(Access<M, bool>),
    String(Access<M, String>),
}

/// The four base types the C functions move values as.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BaseType {
    Real,
    Integer,
    Boolean,
    String,
}

impl fmt::Display for BaseType {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        fmt::Debug::fmt(self, f)
    }
}

impl<M> Value<M> {
    pub fn base_type(&self) -> BaseType {
        match self {
            Self::Real(..) => BaseType::Real,
            Self::Integer(..) | Self::Enumeration(..) => BaseType::Integer,
            Self::Boolean(_) => BaseType::Boolean,
            Self::String(_) => BaseType::String,
        }
    }

    fn settable(&self) -> bool {
        match self {
            Self::Real(_, a) => a.set.is_some(),
            Self::Integer(_, a) | Self::Enumeration(_, a) => a.set.is_some(),
            Self::Boolean(a) => a.set.is_some(),
            Self::String(a) => a.set.is_some(),
        }
    }
}

/// A start value, in the variable's own type.
#[derive(Clone, Debug, PartialEq)]
pub enum Start {
    Real(f64),
    Integer(i32),
    Boolean(bool),
    String(String),
}

/// Where a scalar variable sits in an array: a standard with arrays (FMI 3.0)
/// shows the consecutive elements of one array as one variable, a standard
/// without (FMI 2.0) shows each element as the scalar it is.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ArrayElement {
    /// The array's name, as the standard with arrays shows it: `q` for `q[1]`.
    pub array: String,
    /// 0-based position in the array.
    pub index: usize,
    pub len: usize,
    /// What the whole array means (each element's own description says which one).
    pub description: String,
}

/// One scalar variable. Value references are assigned by [`crate::ModelInfo`].
pub struct Variable<M> {
    pub name: String,
    pub value_reference: u32,
    pub causality: Causality,
    pub variability: Variability,
    pub description: String,
    pub value: Value<M>,
    /// Read from a fresh model for parameters and inputs; outputs have none.
    pub start: Option<Start>,
    /// Set by [`Variable::element`] for the elements of an array.
    pub array: Option<ArrayElement>,
}

impl<M> Variable<M> {
    /// A variable; its variability follows from causality and type (parameters are
    /// fixed, Real inputs and outputs continuous, others discrete).
    pub fn new(
        name: impl Into<String>,
        causality: Causality,
        description: impl Into<String>,
        value: Value<M>,
    ) -> Self {
        let variability = match (causality, value.base_type()) {
            (Causality::Parameter, _) => Variability::Fixed,
            (_, BaseType::Real) => Variability::Continuous,
            _ => Variability::Discrete,
        };
        assert_eq!(
            causality == Causality::Output,
            !value.settable(),
            "an output has no setter, a parameter or input has one"
        );
        Self {
            name: name.into(),
            value_reference: 0,
            causality,
            variability,
            description: description.into(),
            value,
            start: None,
            array: None,
        }
    }

    pub fn tunable(mut self) -> Self {
        assert_eq!(self.causality, Causality::Parameter);
        self.variability = Variability::Tunable;
        self
    }

    /// Declares this variable element `index` (0-based) of the array `array` of
    /// `len` elements, which means `description` as a whole. The elements must be
    /// declared one after another, in order, with the same type, causality,
    /// variability, unit and range; [`crate::ModelInfo::new`] checks that.
    pub fn element(
        mut self,
        array: impl Into<String>,
        index: usize,
        len: usize,
        description: impl Into<String>,
    ) -> Self {
        assert!(index < len, "{}: element {index} of {len}", self.name);
        self.array = Some(ArrayElement {
            array: array.into(),
            index,
            len,
            description: description.into(),
        });
        self
    }

    /// Whether the host may set this variable in `phase`: outputs never, fixed
    /// parameters until initialization ends, the others until the run ends (FMI 2.0
    /// §3.2.3 and §4.2.4, FMI 3.0 §2.3 and §4.2.1 say the same).
    pub fn check_settable(&self, phase: Phase, standard: &Standard) -> Result<()> {
        use Phase::{InitializationMode, Instantiated, Stepping};
        let ok = match (self.causality, self.variability) {
            (Causality::Output, _) => false,
            (Causality::Parameter, Variability::Fixed) => {
                matches!(phase, Instantiated | InitializationMode)
            }
            _ => matches!(phase, Instantiated | InitializationMode | Stepping),
        };
        if ok {
            Ok(())
        } else if self.causality == Causality::Output {
            Err(Error::error(format!(
                "`{}` is an output and cannot be set",
                self.name
            )))
        } else {
            Err(Error::error(format!(
                "`{}` is a fixed parameter and cannot be set in the {} state (only before {}ExitInitializationMode)",
                self.name,
                standard.phase(phase),
                standard.prefix
            )))
        }
    }
}
