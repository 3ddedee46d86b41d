//! Generic FMI co-simulation layers, in the manner of the modelica
//! Reference-FMUs' `fmi2Functions.c` and `fmi3Functions.c`: FMI 2.0 in [`fmi2`]
//! and FMI 3.0 in [`fmi3`], siblings over one model interface, for any [`Model`].
//!
//! Each layer knows its standard: its C types, its table of functions with their
//! allowed phases, its `modelDescription.xml`, its export macro. The model knows
//! neither: it implements [`Model`], declares its variables once in a
//! [`ModelInfo`] (vectors as array elements, see [`Variable::element`]), and calls
//! [`export_fmi2!`] and [`export_fmi3!`] once each. One library may export both.
//!
//! What both layers do alike is written once, here: the guard that escalates
//! statuses ([`instance`]), the registry of live handles ([`handles`]), moving and
//! checking values ([`values`]), the shared call bodies and FMU states
//! ([`calls`]), the phases ([`phase`]) and the description's common parts
//! ([`xml`]). This crate depends on nothing that knows a leg, so it cannot name one.

pub mod calls;
pub mod fmi2;
pub mod fmi3;
pub mod generated;
pub mod handles;
pub mod html;
pub mod info;
pub mod instance;
pub mod model;
pub mod phase;
pub mod platform;
pub mod status;
pub mod values;
pub mod variable;
pub mod xml;

pub use info::{
    Capabilities, DefaultExperiment, EnumType, Enumeration, Group, Header, LogCategory, ModelInfo,
    Unit,
};
pub use model::Model;
pub use phase::Phase;
pub use platform::Platform;
pub use status::{Code, Error, Log, Result, Severity};
pub use variable::{
    Access, ArrayElement, Bound, Causality, Number, Range, RealAttributes, Start, Value,
    Variability, Variable,
};
