//! The one table of FMI 3.0 functions: each function's C name beside the phases it
//! may be called in, as Reference-FMUs' `BEGIN_FUNCTION` keeps them together.
//! Every exported function names its row.
//!
//! The masks are FMI 3.0's co-simulation state machine (§2.3, §4.2.1) for an FMU
//! without Event Mode, clocks, structural parameters or intermediate updates:
//! Instantiated → Initialization Mode → Step Mode → Terminated, with the error
//! phase that FMI 3.0 folds into Terminated kept apart for clearer messages (it
//! allows the same calls). A function the FMU does not support is allowed in
//! every live phase, so that it always answers why.

pub use crate::phase::Function;
use crate::phase::{ALIVE, Phase};

use Phase::{
    Error as Err_, InitializationMode as Init, Instantiated as Inst, Stepping as Step,
    Terminated as Term,
};

const fn f(name: &'static str, phases: &[Phase]) -> Function {
    Function::new(name, phases)
}

/// Variables may be read from instantiation (their start values) to termination.
const GET: &[Phase] = &[Inst, Init, Step, Term, Err_];
/// Parameters and inputs may be set until the run ends; each variable's own rule
/// (fixed parameters only before initialization ends) is checked per variable.
const SET: &[Phase] = &[Inst, Init, Step];

pub const GET_VERSION: Function = f("fmi3GetVersion", ALIVE);
pub const SET_DEBUG_LOGGING: Function = f("fmi3SetDebugLogging", ALIVE);
pub const INSTANTIATE_MODEL_EXCHANGE: Function = f("fmi3InstantiateModelExchange", &[]);
pub const INSTANTIATE_CO_SIMULATION: Function = f("fmi3InstantiateCoSimulation", &[]);
pub const INSTANTIATE_SCHEDULED_EXECUTION: Function = f("fmi3InstantiateScheduledExecution", &[]);
pub const FREE_INSTANCE: Function = f(
    "fmi3FreeInstance",
    &[Inst, Init, Step, Term, Err_, Phase::Fatal],
);
pub const ENTER_INITIALIZATION_MODE: Function = f("fmi3EnterInitializationMode", &[Inst]);
pub const EXIT_INITIALIZATION_MODE: Function = f("fmi3ExitInitializationMode", &[Init]);
pub const ENTER_EVENT_MODE: Function = f("fmi3EnterEventMode", ALIVE);
pub const TERMINATE: Function = f("fmi3Terminate", &[Step]);
pub const RESET: Function = f("fmi3Reset", ALIVE);
pub const GET_FLOAT32: Function = f("fmi3GetFloat32", GET);
pub const GET_FLOAT64: Function = f("fmi3GetFloat64", GET);
pub const GET_INT8: Function = f("fmi3GetInt8", GET);
pub const GET_UINT8: Function = f("fmi3GetUInt8", GET);
pub const GET_INT16: Function = f("fmi3GetInt16", GET);
pub const GET_UINT16: Function = f("fmi3GetUInt16", GET);
pub const GET_INT32: Function = f("fmi3GetInt32", GET);
pub const GET_UINT32: Function = f("fmi3GetUInt32", GET);
pub const GET_INT64: Function = f("fmi3GetInt64", GET);
pub const GET_UINT64: Function = f("fmi3GetUInt64", GET);
pub const GET_BOOLEAN: Function = f("fmi3GetBoolean", GET);
pub const GET_STRING: Function = f("fmi3GetString", GET);
pub const GET_BINARY: Function = f("fmi3GetBinary", GET);
pub const GET_CLOCK: Function = f("fmi3GetClock", GET);
pub const SET_FLOAT32: Function = f("fmi3SetFloat32", SET);
pub const SET_FLOAT64: Function = f("fmi3SetFloat64", SET);
pub const SET_INT8: Function = f("fmi3SetInt8", SET);
pub const SET_UINT8: Function = f("fmi3SetUInt8", SET);
pub const SET_INT16: Function = f("fmi3SetInt16", SET);
pub const SET_UINT16: Function = f("fmi3SetUInt16", SET);
pub const SET_INT32: Function = f("fmi3SetInt32", SET);
pub const SET_UINT32: Function = f("fmi3SetUInt32", SET);
pub const SET_INT64: Function = f("fmi3SetInt64", SET);
pub const SET_UINT64: Function = f("fmi3SetUInt64", SET);
pub const SET_BOOLEAN: Function = f("fmi3SetBoolean", SET);
pub const SET_STRING: Function = f("fmi3SetString", SET);
pub const SET_BINARY: Function = f("fmi3SetBinary", SET);
pub const SET_CLOCK: Function = f("fmi3SetClock", SET);
pub const GET_NUMBER_OF_VARIABLE_DEPENDENCIES: Function =
    f("fmi3GetNumberOfVariableDependencies", ALIVE);
pub const GET_VARIABLE_DEPENDENCIES: Function = f("fmi3GetVariableDependencies", ALIVE);
pub const GET_FMU_STATE: Function = f("fmi3GetFMUState", ALIVE);
pub const SET_FMU_STATE: Function = f("fmi3SetFMUState", ALIVE);
pub const FREE_FMU_STATE: Function = f("fmi3FreeFMUState", ALIVE);
pub const SERIALIZED_FMU_STATE_SIZE: Function = f("fmi3SerializedFMUStateSize", ALIVE);
pub const SERIALIZE_FMU_STATE: Function = f("fmi3SerializeFMUState", ALIVE);
pub const DESERIALIZE_FMU_STATE: Function = f("fmi3DeserializeFMUState", ALIVE);
pub const GET_DIRECTIONAL_DERIVATIVE: Function = f("fmi3GetDirectionalDerivative", ALIVE);
pub const GET_ADJOINT_DERIVATIVE: Function = f("fmi3GetAdjointDerivative", ALIVE);
pub const ENTER_CONFIGURATION_MODE: Function = f("fmi3EnterConfigurationMode", ALIVE);
pub const EXIT_CONFIGURATION_MODE: Function = f("fmi3ExitConfigurationMode", ALIVE);
pub const GET_INTERVAL_DECIMAL: Function = f("fmi3GetIntervalDecimal", ALIVE);
pub const GET_INTERVAL_FRACTION: Function = f("fmi3GetIntervalFraction", ALIVE);
pub const GET_SHIFT_DECIMAL: Function = f("fmi3GetShiftDecimal", ALIVE);
pub const GET_SHIFT_FRACTION: Function = f("fmi3GetShiftFraction", ALIVE);
pub const SET_INTERVAL_DECIMAL: Function = f("fmi3SetIntervalDecimal", ALIVE);
pub const SET_INTERVAL_FRACTION: Function = f("fmi3SetIntervalFraction", ALIVE);
pub const SET_SHIFT_DECIMAL: Function = f("fmi3SetShiftDecimal", ALIVE);
pub const SET_SHIFT_FRACTION: Function = f("fmi3SetShiftFraction", ALIVE);
pub const EVALUATE_DISCRETE_STATES: Function = f("fmi3EvaluateDiscreteStates", ALIVE);
pub const UPDATE_DISCRETE_STATES: Function = f("fmi3UpdateDiscreteStates", ALIVE);
pub const ENTER_CONTINUOUS_TIME_MODE: Function = f("fmi3EnterContinuousTimeMode", ALIVE);
pub const COMPLETED_INTEGRATOR_STEP: Function = f("fmi3CompletedIntegratorStep", ALIVE);
pub const SET_TIME: Function = f("fmi3SetTime", ALIVE);
pub const SET_CONTINUOUS_STATES: Function = f("fmi3SetContinuousStates", ALIVE);
pub const GET_CONTINUOUS_STATE_DERIVATIVES: Function =
    f("fmi3GetContinuousStateDerivatives", ALIVE);
pub const GET_EVENT_INDICATORS: Function = f("fmi3GetEventIndicators", ALIVE);
pub const GET_CONTINUOUS_STATES: Function = f("fmi3GetContinuousStates", ALIVE);
pub const GET_NOMINALS_OF_CONTINUOUS_STATES: Function =
    f("fmi3GetNominalsOfContinuousStates", ALIVE);
pub const GET_NUMBER_OF_EVENT_INDICATORS: Function = f("fmi3GetNumberOfEventIndicators", ALIVE);
pub const GET_NUMBER_OF_CONTINUOUS_STATES: Function = f("fmi3GetNumberOfContinuousStates", ALIVE);
pub const ENTER_STEP_MODE: Function = f("fmi3EnterStepMode", ALIVE);
pub const GET_OUTPUT_DERIVATIVES: Function = f("fmi3GetOutputDerivatives", ALIVE);
pub const DO_STEP: Function = f("fmi3DoStep", &[Step]);
pub const ACTIVATE_MODEL_PARTITION: Function = f("fmi3ActivateModelPartition", ALIVE);

/// All 75 functions of FMI 3.0, in the order of fmi3Functions.h.
pub const ALL: [Function; 75] = [
    GET_VERSION,
    SET_DEBUG_LOGGING,
    INSTANTIATE_MODEL_EXCHANGE,
    INSTANTIATE_CO_SIMULATION,
    INSTANTIATE_SCHEDULED_EXECUTION,
    FREE_INSTANCE,
    ENTER_INITIALIZATION_MODE,
    EXIT_INITIALIZATION_MODE,
    ENTER_EVENT_MODE,
    TERMINATE,
    RESET,
    GET_FLOAT32,
    GET_FLOAT64,
    GET_INT8,
    GET_UINT8,
    GET_INT16,
    GET_UINT16,
    GET_INT32,
    GET_UINT32,
    GET_INT64,
    GET_UINT64,
    GET_BOOLEAN,
    GET_STRING,
    GET_BINARY,
    GET_CLOCK,
    SET_FLOAT32,
    SET_FLOAT64,
    SET_INT8,
    SET_UINT8,
    SET_INT16,
    SET_UINT16,
    SET_INT32,
    SET_UINT32,
    SET_INT64,
    SET_UINT64,
    SET_BOOLEAN,
    SET_STRING,
    SET_BINARY,
    SET_CLOCK,
    GET_NUMBER_OF_VARIABLE_DEPENDENCIES,
    GET_VARIABLE_DEPENDENCIES,
    GET_FMU_STATE,
    SET_FMU_STATE,
    FREE_FMU_STATE,
    SERIALIZED_FMU_STATE_SIZE,
    SERIALIZE_FMU_STATE,
    DESERIALIZE_FMU_STATE,
    GET_DIRECTIONAL_DERIVATIVE,
    GET_ADJOINT_DERIVATIVE,
    ENTER_CONFIGURATION_MODE,
    EXIT_CONFIGURATION_MODE,
    GET_INTERVAL_DECIMAL,
    GET_INTERVAL_FRACTION,
    GET_SHIFT_DECIMAL,
    GET_SHIFT_FRACTION,
    SET_INTERVAL_DECIMAL,
    SET_INTERVAL_FRACTION,
    SET_SHIFT_DECIMAL,
    SET_SHIFT_FRACTION,
    EVALUATE_DISCRETE_STATES,
    UPDATE_DISCRETE_STATES,
    ENTER_CONTINUOUS_TIME_MODE,
    COMPLETED_INTEGRATOR_STEP,
    SET_TIME,
    SET_CONTINUOUS_STATES,
    GET_CONTINUOUS_STATE_DERIVATIVES,
    GET_EVENT_INDICATORS,
    GET_CONTINUOUS_STATES,
    GET_NOMINALS_OF_CONTINUOUS_STATES,
    GET_NUMBER_OF_EVENT_INDICATORS,
    GET_NUMBER_OF_CONTINUOUS_STATES,
    ENTER_STEP_MODE,
    GET_OUTPUT_DERIVATIVES,
    DO_STEP,
    ACTIVATE_MODEL_PARTITION,
];
