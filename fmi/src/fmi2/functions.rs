//! The one table of FMI 2.0 co-simulation functions: each function's C name beside
//! the phases it may be called in (FMI 2.0 Table 4.2.4), as Reference-FMUs'
//! `BEGIN_FUNCTION` keeps them together. Every exported function names its row.

pub use crate::phase::Function;
use crate::phase::{ALIVE, Phase};

use Phase::{
    Error as Err_, InitializationMode as Init, Instantiated as Inst, Stepping as Step,
    Terminated as Term,
};

const fn f(name: &'static str, phases: &[Phase]) -> Function {
    Function::new(name, phases)
}

pub const GET_TYPES_PLATFORM: Function = f("fmi2GetTypesPlatform", ALIVE);
pub const GET_VERSION: Function = f("fmi2GetVersion", ALIVE);
pub const SET_DEBUG_LOGGING: Function = f("fmi2SetDebugLogging", ALIVE);
pub const INSTANTIATE: Function = f("fmi2Instantiate", &[]);
/// Not guarded: a host may free an instance in any state, Fatal included.
pub const FREE_INSTANCE: Function = f(
    "fmi2FreeInstance",
    &[Inst, Init, Step, Term, Err_, Phase::Fatal],
);
pub const SETUP_EXPERIMENT: Function = f("fmi2SetupExperiment", &[Inst]);
pub const ENTER_INITIALIZATION_MODE: Function = f("fmi2EnterInitializationMode", &[Inst]);
pub const EXIT_INITIALIZATION_MODE: Function = f("fmi2ExitInitializationMode", &[Init]);
pub const TERMINATE: Function = f("fmi2Terminate", &[Step]);
pub const RESET: Function = f("fmi2Reset", ALIVE);
pub const GET_REAL: Function = f("fmi2GetReal", &[Init, Step, Term, Err_]);
pub const GET_INTEGER: Function = f("fmi2GetInteger", &[Init, Step, Term, Err_]);
pub const GET_BOOLEAN: Function = f("fmi2GetBoolean", &[Init, Step, Term, Err_]);
pub const GET_STRING: Function = f("fmi2GetString", &[Init, Step, Term, Err_]);
pub const SET_REAL: Function = f("fmi2SetReal", &[Inst, Init, Step]);
pub const SET_INTEGER: Function = f("fmi2SetInteger", &[Inst, Init, Step]);
pub const SET_BOOLEAN: Function = f("fmi2SetBoolean", &[Inst, Init, Step]);
pub const SET_STRING: Function = f("fmi2SetString", &[Inst, Init, Step]);
pub const GET_FMU_STATE: Function = f("fmi2GetFMUstate", ALIVE);
pub const SET_FMU_STATE: Function = f("fmi2SetFMUstate", ALIVE);
pub const FREE_FMU_STATE: Function = f("fmi2FreeFMUstate", ALIVE);
pub const SERIALIZED_FMU_STATE_SIZE: Function = f("fmi2SerializedFMUstateSize", ALIVE);
pub const SERIALIZE_FMU_STATE: Function = f("fmi2SerializeFMUstate", ALIVE);
pub const DE_SERIALIZE_FMU_STATE: Function = f("fmi2DeSerializeFMUstate", ALIVE);
pub const GET_DIRECTIONAL_DERIVATIVE: Function =
    f("fmi2GetDirectionalDerivative", &[Init, Step, Term, Err_]);
pub const SET_REAL_INPUT_DERIVATIVES: Function =
    f("fmi2SetRealInputDerivatives", &[Inst, Init, Step]);
pub const GET_REAL_OUTPUT_DERIVATIVES: Function =
    f("fmi2GetRealOutputDerivatives", &[Step, Term, Err_]);
pub const DO_STEP: Function = f("fmi2DoStep", &[Step]);
/// Allowed only while a step is pending, which never happens in a synchronous slave.
pub const CANCEL_STEP: Function = f("fmi2CancelStep", &[]);
pub const GET_STATUS: Function = f("fmi2GetStatus", &[Step, Term]);
pub const GET_REAL_STATUS: Function = f("fmi2GetRealStatus", &[Step, Term]);
pub const GET_INTEGER_STATUS: Function = f("fmi2GetIntegerStatus", &[Step, Term]);
pub const GET_BOOLEAN_STATUS: Function = f("fmi2GetBooleanStatus", &[Step, Term]);
pub const GET_STRING_STATUS: Function = f("fmi2GetStringStatus", &[Step, Term]);

/// All 34 functions of FMI 2.0 common and co-simulation, in the standard's order.
pub const ALL: [Function; 34] = [
    GET_TYPES_PLATFORM,
    GET_VERSION,
    SET_DEBUG_LOGGING,
    INSTANTIATE,
    FREE_INSTANCE,
    SETUP_EXPERIMENT,
    ENTER_INITIALIZATION_MODE,
    EXIT_INITIALIZATION_MODE,
    TERMINATE,
    RESET,
    GET_REAL,
    GET_INTEGER,
    GET_BOOLEAN,
    GET_STRING,
    SET_REAL,
    SET_INTEGER,
    SET_BOOLEAN,
    SET_STRING,
    GET_FMU_STATE,
    SET_FMU_STATE,
    FREE_FMU_STATE,
    SERIALIZED_FMU_STATE_SIZE,
    SERIALIZE_FMU_STATE,
    DE_SERIALIZE_FMU_STATE,
    GET_DIRECTIONAL_DERIVATIVE,
    SET_REAL_INPUT_DERIVATIVES,
    GET_REAL_OUTPUT_DERIVATIVES,
    DO_STEP,
    CANCEL_STEP,
    GET_STATUS,
    GET_REAL_STATUS,
    GET_INTEGER_STATUS,
    GET_BOOLEAN_STATUS,
    GET_STRING_STATUS,
];
