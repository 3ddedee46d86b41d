//! The FMI 3.0 co-simulation layer: its C types, its function table, all 75
//! functions over any [`crate::Model`], its `modelDescription.xml` and
//! documentation page, and [`crate::export_fmi3!`]. It is the FMI 2.0 layer's
//! sibling: what the two share (the guard, handles, values, FMU states) is the
//! crate's standard-free part, and the model is the same.
//!
//! **Arrays and value references.** FMI 3.0 shows the elements of each array the
//! model declares ([`crate::Variable::element`]) as one variable with a
//! `<Dimension>`, and each scalar as itself: the entries of
//! [`crate::ModelInfo::groups`]. The value reference of entry k (in table order,
//! from 0) is k + 1; value reference 0 is `time`, the independent variable FMI 3.0
//! requires. So references are dense, and stable as long as new variables go at
//! the end, as for FMI 2.0.
//!
//! **Types.** Real is Float64, Integer is Int32, Boolean is Boolean and String is
//! String; an enumeration is an `<Enumeration>` read and written with
//! fmi3GetInt64/fmi3SetInt64, as FMI 3.0 says. No variable has any other type, so
//! the other typed functions answer with an error naming the value reference, and
//! with OK when given none.

pub mod api;
pub mod docs;
mod export;
pub mod ffi;
pub mod functions;
pub mod linked;
pub mod xml;

use std::ffi::{CStr, CString};

use crate::info::{Group, ModelInfo};
use crate::instance::Host as LayerHost;
use crate::model::Model;
use crate::phase::Standard;
use crate::status::Code;
use ffi::{InstanceEnvironment, LogMessageCallback};

/// How FMI 3.0 names things. It calls the state after an error Terminated; the
/// layer names it apart, and allows in it what Terminated allows.
pub static STANDARD: Standard = Standard {
    prefix: "fmi3",
    phases: [
        "Instantiated",
        "InitializationMode",
        "StepMode",
        "Terminated",
        "Error",
        "Fatal",
    ],
};

/// The value reference of `time`, the independent variable.
pub const TIME: u32 = 0;

/// An instance's way to the host: the logMessage callback and environment of
/// fmi3InstantiateCoSimulation. FMI 3.0 allows a NULL callback: then nothing is
/// logged.
pub struct Host {
    log_message: Option<LogMessageCallback>,
    environment: InstanceEnvironment,
}

// SAFETY: the environment pointer is the host's, passed back to its own callback
// only. FMI lets a host call an instance from any thread as long as calls do not
// overlap, and the instance's mutex enforces even that.
unsafe impl Send for Host {}
// SAFETY: as for Send; the host is never mutated.
unsafe impl Sync for Host {}

impl Host {
    pub fn new(log_message: Option<LogMessageCallback>, environment: InstanceEnvironment) -> Self {
        Self {
            log_message,
            environment,
        }
    }
}

impl LayerHost for Host {
    const STANDARD: &'static Standard = &STANDARD;
    const ALWAYS_LOGGED: Code = Code::Error;

    /// FMI 3.0's callback has no instance name: the environment identifies the
    /// instance to its host.
    fn send(&self, _instance: &CStr, status: Code, category: &str, message: &str) {
        let Some(log_message) = self.log_message else {
            return;
        };
        let category = escape(category);
        let message = escape(message);
        // SAFETY: the host gave us this callback for exactly these arguments; both
        // strings are NUL-terminated and outlive the call.
        unsafe {
            log_message(
                self.environment,
                status.into(),
                category.as_ptr(),
                message.as_ptr(),
            )
        };
    }
}

/// FMI 3.0 messages may name a variable as `#<valueReference>#`, so a host may
/// rewrite them: a literal `#` is written `##` (§2.3.1). NUL bytes become spaces.
pub fn escape(message: &str) -> CString {
    let text = message.replace('#', "##").replace('\0', " ");
    CString::new(text).expect("NUL bytes were replaced")
}

/// The layer's instances.
pub type Instance<M> = crate::instance::Instance<M, Host>;

/// What the layer derives from a description once: the instantiation token.
struct Derived {
    token: String,
}

fn derived<M: Model>(info: &ModelInfo<M>) -> &Derived {
    info.layer(1, |info| Derived {
        token: xml::token_of(info),
    })
}

/// The instantiation token: a name-based (v5) UUID of this FMI 3.0 description
/// written with an empty token, as the FMI 2.0 GUID is made from its own.
pub fn instantiation_token<M: Model>(info: &ModelInfo<M>) -> &str {
    &derived(info).token
}

/// The entry behind value reference `vr` (not `time`).
pub fn group<M>(info: &ModelInfo<M>, vr: u32) -> Option<&Group> {
    info.groups().get(usize::try_from(vr).ok()?.checked_sub(1)?)
}

/// The value reference of the entry at `index` in [`ModelInfo::groups`].
pub fn value_reference(index: usize) -> u32 {
    u32::try_from(index + 1).expect("fewer than 2^32 variables")
}

/// `modelDescription.xml`.
pub fn model_description<M: Model>(info: &ModelInfo<M>) -> String {
    xml::write(info)
}

/// `documentation/index.html`.
pub fn documentation<M: Model>(info: &ModelInfo<M>) -> String {
    docs::index_html(info)
}

/// The generated files of the FMI 3.0 FMU, by their path under a generator's
/// output directory: `fmi3/modelDescription.xml` and
/// `fmi3/documentation/index.html`.
pub fn files<M: Model>(info: &ModelInfo<M>) -> [(&'static str, String); 2] {
    [
        ("fmi3/modelDescription.xml", model_description(info)),
        ("fmi3/documentation/index.html", documentation(info)),
    ]
}
