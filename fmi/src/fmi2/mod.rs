//! The FMI 2.0 co-simulation layer: its C types, its function table, its 34
//! functions over any [`crate::Model`], its `modelDescription.xml`, and
//! [`crate::export_fmi2!`]. What it shares with the FMI 3.0 layer (the guard,
//! handles, values, FMU states) is the crate's standard-free part.

pub mod api;
mod export;
pub mod ffi;
pub mod functions;
#[cfg(feature = "host")]
pub mod host;
pub mod linked;
pub mod xml;

use std::ffi::{CStr, CString};

use crate::info::ModelInfo;
use crate::instance::Host as LayerHost;
use crate::model::Model;
use crate::phase::Standard;
use crate::status::Code;
use ffi::{ComponentEnvironment, Logger};

/// How FMI 2.0 names things: co-simulation's stepComplete is the stepping phase.
pub static STANDARD: Standard = Standard {
    prefix: "fmi2",
    phases: [
        "Instantiated",
        "InitializationMode",
        "StepComplete",
        "Terminated",
        "Error",
        "Fatal",
    ],
};

/// An instance's way to the host: the logger and environment of fmi2Instantiate.
pub struct Host {
    logger: Logger,
    environment: ComponentEnvironment,
}

// SAFETY: the environment pointer is the host's, passed back to its own logger
// only. FMI lets a host call an instance from any thread as long as calls do not
// overlap, and the instance's mutex enforces even that.
unsafe impl Send for Host {}
// SAFETY: as for Send; the host is never mutated.
unsafe impl Sync for Host {}

impl Host {
    pub fn new(logger: Logger, environment: ComponentEnvironment) -> Self {
        Self {
            logger,
            environment,
        }
    }
}

impl LayerHost for Host {
    const STANDARD: &'static Standard = &STANDARD;
    const ALWAYS_LOGGED: Code = Code::Warning;

    fn send(&self, instance: &CStr, status: Code, category: &str, message: &str) {
        let category = printf_safe(category);
        let message = printf_safe(message);
        // SAFETY: the host gave us this logger for exactly these arguments; every
        // string is NUL-terminated and outlives the call, and no variadic argument
        // is passed.
        unsafe {
            (self.logger)(
                self.environment,
                instance.as_ptr(),
                status.into(),
                category.as_ptr(),
                message.as_ptr(),
            )
        };
    }
}

/// Makes a message safe for a host that hands it to printf as the format string, as
/// fmpy's logging proxy, FMI Library and libcosim all do: every '%' is doubled, and
/// no variadic arguments are passed, so such a host prints the text as written.
pub fn printf_safe(message: &str) -> CString {
    let text = message.replace('%', "%%").replace('\0', " ");
    CString::new(text).expect("NUL bytes were replaced")
}

/// The layer's instances.
pub type Instance<M> = crate::instance::Instance<M, Host>;

/// How a description writes the model's enumeration variables.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Dialect {
    /// As FMI 2.0 says: `<Enumeration declaredType="…">`, which Simulink shows as
    /// a drop-down list. The FMU ships this one.
    Standard,
    /// Each enumeration as an `Integer` over its items' codes, its type and items
    /// named in the variable's description: for masters that drop Enumeration
    /// variables, such as libcosim (its issue #246). The SSP package carries it.
    IntegerEnumerations,
}

impl Dialect {
    pub const ALL: [Dialect; 2] = [Dialect::Standard, Dialect::IntegerEnumerations];
}

/// Each dialect's GUID, made once per model.
struct Guids {
    standard: String,
    integer_enumerations: String,
}

fn guids<M: Model>(info: &ModelInfo<M>) -> &Guids {
    info.layer(0, |info| Guids {
        standard: xml::guid_of(info, Dialect::Standard),
        integer_enumerations: xml::guid_of(info, Dialect::IntegerEnumerations),
    })
}

/// The GUID of the description in `dialect`: a name-based (v5) UUID of its XML
/// written with an empty GUID, so it changes whenever that description does.
pub fn guid_in<M: Model>(info: &ModelInfo<M>, dialect: Dialect) -> &str {
    let g = guids(info);
    match dialect {
        Dialect::Standard => &g.standard,
        Dialect::IntegerEnumerations => &g.integer_enumerations,
    }
}

/// The GUID of the standard description, the one the FMU ships.
pub fn guid<M: Model>(info: &ModelInfo<M>) -> &str {
    guid_in(info, Dialect::Standard)
}

/// The FMI 2.0 view of a model's description. A trait of this module rather
/// than methods of [`ModelInfo`], so that the standard-free part of the crate
/// never calls into a standard's.
pub trait Describe {
    /// The FMI 2.0 GUID: a name-based (v5) UUID of the FMI 2.0 description's
    /// XML with the GUID left out, so it changes whenever the description does.
    /// The FMI 3.0 instantiation token is made the same way, by its layer.
    fn guid(&self) -> &str;
    /// The FMI 2.0 `modelDescription.xml`; [`crate::fmi3::model_description`]
    /// writes the FMI 3.0 one.
    fn xml(&self) -> String;
}

impl<M: Model> Describe for ModelInfo<M> {
    fn guid(&self) -> &str {
        guid(self)
    }

    fn xml(&self) -> String {
        xml::write(self)
    }
}

/// The GUIDs fmi2Instantiate accepts: one per dialect, since both describe this
/// one binary (every enumeration is set with fmi2SetInteger either way).
pub fn accepted_guids<M: Model>(info: &ModelInfo<M>) -> [&str; 2] {
    Dialect::ALL.map(|d| guid_in(info, d))
}

/// The description in the integer-enumerations dialect, by its path under a
/// generator's output directory.
pub fn dialect_files<M: Model>(info: &ModelInfo<M>) -> [(&'static str, String); 1] {
    [(
        "integer-enumerations/modelDescription.xml",
        xml::write_in(info, Dialect::IntegerEnumerations),
    )]
}
