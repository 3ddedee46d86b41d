//! [`export_fmi3!`]: the 75 `#[no_mangle]` C symbols of FMI 3.0, each a thin call
//! into [`super::api`]. Names do not clash with FMI 2.0's, so one library may
//! export both layers for one model.

/// Exports every FMI 3.0 function for the model `$m`: call it once, in the crate
/// that builds the FMU's cdylib (beside [`crate::export_fmi2!`] if the library
/// serves both standards).
#[macro_export]
macro_rules! export_fmi3 {
    ($m:ty) => {
        const _: () = {
            use std::ffi::c_char;
            use $crate::fmi3::api::{self, why};
            use $crate::fmi3::ffi::*;
            use $crate::fmi3::functions as f;

            #[unsafe(no_mangle)]
            pub extern "C" fn fmi3GetVersion() -> *const c_char {
                api::get_version()
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SetDebugLogging(
                c: Instance,
                on: Boolean,
                n: usize,
                categories: *const FmiString,
            ) -> Status {
                unsafe { api::set_debug_logging::<$m>(c, on, n, categories) }
            }
            #[unsafe(no_mangle)]
            pub extern "C" fn fmi3InstantiateModelExchange(
                _name: FmiString,
                _token: FmiString,
                _resource_path: FmiString,
                _visible: Boolean,
                _logging_on: Boolean,
                environment: InstanceEnvironment,
                log_message: Option<LogMessageCallback>,
            ) -> Instance {
                api::refuse_instantiation(
                    &f::INSTANTIATE_MODEL_EXCHANGE,
                    why::MODEL_EXCHANGE,
                    environment,
                    log_message,
                )
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3InstantiateCoSimulation(
                name: FmiString,
                token: FmiString,
                resource_path: FmiString,
                visible: Boolean,
                logging_on: Boolean,
                event_mode_used: Boolean,
                early_return_allowed: Boolean,
                required: *const ValueReference,
                n_required: usize,
                environment: InstanceEnvironment,
                log_message: Option<LogMessageCallback>,
                intermediate_update: Option<IntermediateUpdateCallback>,
            ) -> Instance {
                unsafe {
                    api::instantiate_co_simulation::<$m>(
                        name,
                        token,
                        resource_path,
                        visible,
                        logging_on,
                        event_mode_used,
                        early_return_allowed,
                        required,
                        n_required,
                        environment,
                        log_message,
                        intermediate_update,
                    )
                }
            }
            #[unsafe(no_mangle)]
            pub extern "C" fn fmi3InstantiateScheduledExecution(
                _name: FmiString,
                _token: FmiString,
                _resource_path: FmiString,
                _visible: Boolean,
                _logging_on: Boolean,
                environment: InstanceEnvironment,
                log_message: Option<LogMessageCallback>,
                _clock_update: Option<ClockUpdateCallback>,
                _lock_preemption: Option<LockPreemptionCallback>,
                _unlock_preemption: Option<UnlockPreemptionCallback>,
            ) -> Instance {
                api::refuse_instantiation(
                    &f::INSTANTIATE_SCHEDULED_EXECUTION,
                    why::SCHEDULED_EXECUTION,
                    environment,
                    log_message,
                )
            }
            #[unsafe(no_mangle)]
            pub extern "C" fn fmi3FreeInstance(c: Instance) {
                api::free_instance::<$m>(c)
            }
            #[unsafe(no_mangle)]
            pub extern "C" fn fmi3EnterInitializationMode(
                c: Instance,
                tolerance_defined: Boolean,
                tolerance: Float64,
                start: Float64,
                stop_defined: Boolean,
                stop: Float64,
            ) -> Status {
                api::enter_initialization_mode::<$m>(
                    c,
                    tolerance_defined,
                    tolerance,
                    start,
                    stop_defined,
                    stop,
                )
            }
            #[unsafe(no_mangle)]
            pub extern "C" fn fmi3ExitInitializationMode(c: Instance) -> Status {
                api::exit_initialization_mode::<$m>(c)
            }
            #[unsafe(no_mangle)]
            pub extern "C" fn fmi3EnterEventMode(c: Instance) -> Status {
                api::unsupported::<$m>(c, &f::ENTER_EVENT_MODE, why::EVENT_MODE)
            }
            #[unsafe(no_mangle)]
            pub extern "C" fn fmi3Terminate(c: Instance) -> Status {
                api::terminate::<$m>(c)
            }
            #[unsafe(no_mangle)]
            pub extern "C" fn fmi3Reset(c: Instance) -> Status {
                api::reset::<$m>(c)
            }

            $crate::__fmi3_values!(
                $m,
                Float64Kind,
                Float64,
                fmi3GetFloat64,
                GET_FLOAT64,
                fmi3SetFloat64,
                SET_FLOAT64
            );
            $crate::__fmi3_values!(
                $m,
                Int32Kind,
                Int32,
                fmi3GetInt32,
                GET_INT32,
                fmi3SetInt32,
                SET_INT32
            );
            $crate::__fmi3_values!(
                $m,
                Int64Kind,
                Int64,
                fmi3GetInt64,
                GET_INT64,
                fmi3SetInt64,
                SET_INT64
            );
            $crate::__fmi3_values!(
                $m,
                BooleanKind,
                Boolean,
                fmi3GetBoolean,
                GET_BOOLEAN,
                fmi3SetBoolean,
                SET_BOOLEAN
            );
            $crate::__fmi3_absent!(
                $m,
                "Float32",
                Float32,
                fmi3GetFloat32,
                GET_FLOAT32,
                fmi3SetFloat32,
                SET_FLOAT32
            );
            $crate::__fmi3_absent!(
                $m,
                "Int8",
                Int8,
                fmi3GetInt8,
                GET_INT8,
                fmi3SetInt8,
                SET_INT8
            );
            $crate::__fmi3_absent!(
                $m,
                "UInt8",
                UInt8,
                fmi3GetUInt8,
                GET_UINT8,
                fmi3SetUInt8,
                SET_UINT8
            );
            $crate::__fmi3_absent!(
                $m,
                "Int16",
                Int16,
                fmi3GetInt16,
                GET_INT16,
                fmi3SetInt16,
                SET_INT16
            );
            $crate::__fmi3_absent!(
                $m,
                "UInt16",
                UInt16,
                fmi3GetUInt16,
                GET_UINT16,
                fmi3SetUInt16,
                SET_UINT16
            );
            $crate::__fmi3_absent!(
                $m,
                "UInt32",
                UInt32,
                fmi3GetUInt32,
                GET_UINT32,
                fmi3SetUInt32,
                SET_UINT32
            );
            $crate::__fmi3_absent!(
                $m,
                "UInt64",
                UInt64,
                fmi3GetUInt64,
                GET_UINT64,
                fmi3SetUInt64,
                SET_UINT64
            );

            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetString(
                c: Instance,
                vr: *const ValueReference,
                nvr: usize,
                values: *mut FmiString,
                n_values: usize,
            ) -> Status {
                unsafe { api::get_string::<$m>(c, vr, nvr, values, n_values) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SetString(
                c: Instance,
                vr: *const ValueReference,
                nvr: usize,
                values: *const FmiString,
                n_values: usize,
            ) -> Status {
                unsafe { api::set_string::<$m>(c, vr, nvr, values, n_values) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetBinary(
                c: Instance,
                vr: *const ValueReference,
                nvr: usize,
                _value_sizes: *mut usize,
                _values: *mut Binary,
                n_values: usize,
            ) -> Status {
                unsafe { api::absent::<$m>(c, &f::GET_BINARY, "Binary", vr, nvr, Some(n_values)) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SetBinary(
                c: Instance,
                vr: *const ValueReference,
                nvr: usize,
                _value_sizes: *const usize,
                _values: *const Binary,
                n_values: usize,
            ) -> Status {
                unsafe { api::absent::<$m>(c, &f::SET_BINARY, "Binary", vr, nvr, Some(n_values)) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetClock(
                c: Instance,
                vr: *const ValueReference,
                nvr: usize,
                _values: *mut Clock,
            ) -> Status {
                unsafe { api::absent::<$m>(c, &f::GET_CLOCK, "Clock", vr, nvr, None) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SetClock(
                c: Instance,
                vr: *const ValueReference,
                nvr: usize,
                _values: *const Clock,
            ) -> Status {
                unsafe { api::absent::<$m>(c, &f::SET_CLOCK, "Clock", vr, nvr, None) }
            }
            #[unsafe(no_mangle)]
            pub extern "C" fn fmi3GetNumberOfVariableDependencies(
                c: Instance,
                _vr: ValueReference,
                _n: *mut usize,
            ) -> Status {
                api::unsupported::<$m>(
                    c,
                    &f::GET_NUMBER_OF_VARIABLE_DEPENDENCIES,
                    why::DEPENDENCIES,
                )
            }
            #[unsafe(no_mangle)]
            pub extern "C" fn fmi3GetVariableDependencies(
                c: Instance,
                _dependent: ValueReference,
                _element_indices_of_dependent: *mut usize,
                _independents: *mut ValueReference,
                _element_indices_of_independents: *mut usize,
                _kinds: *mut DependencyKind,
                _n: usize,
            ) -> Status {
                api::unsupported::<$m>(c, &f::GET_VARIABLE_DEPENDENCIES, why::DEPENDENCIES)
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetFMUState(c: Instance, s: *mut FmuState) -> Status {
                unsafe { api::get_fmu_state::<$m>(c, s) }
            }
            #[unsafe(no_mangle)]
            pub extern "C" fn fmi3SetFMUState(c: Instance, s: FmuState) -> Status {
                api::set_fmu_state::<$m>(c, s)
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3FreeFMUState(c: Instance, s: *mut FmuState) -> Status {
                unsafe { api::free_fmu_state::<$m>(c, s) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SerializedFMUStateSize(
                c: Instance,
                s: FmuState,
                size: *mut usize,
            ) -> Status {
                unsafe { api::serialized_fmu_state_size::<$m>(c, s, size) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SerializeFMUState(
                c: Instance,
                s: FmuState,
                out: *mut Byte,
                size: usize,
            ) -> Status {
                unsafe { api::serialize_fmu_state::<$m>(c, s, out, size) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3DeserializeFMUState(
                c: Instance,
                bytes: *const Byte,
                size: usize,
                s: *mut FmuState,
            ) -> Status {
                unsafe { api::deserialize_fmu_state::<$m>(c, bytes, size, s) }
            }
            #[unsafe(no_mangle)]
            pub extern "C" fn fmi3GetDirectionalDerivative(
                c: Instance,
                _unknowns: *const ValueReference,
                _n_unknowns: usize,
                _knowns: *const ValueReference,
                _n_knowns: usize,
                _seed: *const Float64,
                _n_seed: usize,
                _sensitivity: *mut Float64,
                _n_sensitivity: usize,
            ) -> Status {
                api::unsupported::<$m>(c, &f::GET_DIRECTIONAL_DERIVATIVE, why::DIRECTIONAL)
            }
            #[unsafe(no_mangle)]
            pub extern "C" fn fmi3GetAdjointDerivative(
                c: Instance,
                _unknowns: *const ValueReference,
                _n_unknowns: usize,
                _knowns: *const ValueReference,
                _n_knowns: usize,
                _seed: *const Float64,
                _n_seed: usize,
                _sensitivity: *mut Float64,
                _n_sensitivity: usize,
            ) -> Status {
                api::unsupported::<$m>(c, &f::GET_ADJOINT_DERIVATIVE, why::ADJOINT)
            }
            #[unsafe(no_mangle)]
            pub extern "C" fn fmi3EnterConfigurationMode(c: Instance) -> Status {
                api::unsupported::<$m>(c, &f::ENTER_CONFIGURATION_MODE, why::CONFIGURATION)
            }
            #[unsafe(no_mangle)]
            pub extern "C" fn fmi3ExitConfigurationMode(c: Instance) -> Status {
                api::unsupported::<$m>(c, &f::EXIT_CONFIGURATION_MODE, why::CONFIGURATION)
            }
            #[unsafe(no_mangle)]
            pub extern "C" fn fmi3GetIntervalDecimal(
                c: Instance,
                _vr: *const ValueReference,
                _nvr: usize,
                _intervals: *mut Float64,
                _qualifiers: *mut IntervalQualifier,
            ) -> Status {
                api::unsupported::<$m>(c, &f::GET_INTERVAL_DECIMAL, why::CLOCKS)
            }
            #[unsafe(no_mangle)]
            pub extern "C" fn fmi3GetIntervalFraction(
                c: Instance,
                _vr: *const ValueReference,
                _nvr: usize,
                _counters: *mut UInt64,
                _resolutions: *mut UInt64,
                _qualifiers: *mut IntervalQualifier,
            ) -> Status {
                api::unsupported::<$m>(c, &f::GET_INTERVAL_FRACTION, why::CLOCKS)
            }
            #[unsafe(no_mangle)]
            pub extern "C" fn fmi3GetShiftDecimal(
                c: Instance,
                _vr: *const ValueReference,
                _nvr: usize,
                _shifts: *mut Float64,
            ) -> Status {
                api::unsupported::<$m>(c, &f::GET_SHIFT_DECIMAL, why::CLOCKS)
            }
            #[unsafe(no_mangle)]
            pub extern "C" fn fmi3GetShiftFraction(
                c: Instance,
                _vr: *const ValueReference,
                _nvr: usize,
                _counters: *mut UInt64,
                _resolutions: *mut UInt64,
            ) -> Status {
                api::unsupported::<$m>(c, &f::GET_SHIFT_FRACTION, why::CLOCKS)
            }
            #[unsafe(no_mangle)]
            pub extern "C" fn fmi3SetIntervalDecimal(
                c: Instance,
                _vr: *const ValueReference,
                _nvr: usize,
                _intervals: *const Float64,
            ) -> Status {
                api::unsupported::<$m>(c, &f::SET_INTERVAL_DECIMAL, why::CLOCKS)
            }
            #[unsafe(no_mangle)]
            pub extern "C" fn fmi3SetIntervalFraction(
                c: Instance,
                _vr: *const ValueReference,
                _nvr: usize,
                _counters: *const UInt64,
                _resolutions: *const UInt64,
            ) -> Status {
                api::unsupported::<$m>(c, &f::SET_INTERVAL_FRACTION, why::CLOCKS)
            }
            #[unsafe(no_mangle)]
            pub extern "C" fn fmi3SetShiftDecimal(
                c: Instance,
                _vr: *const ValueReference,
                _nvr: usize,
                _shifts: *const Float64,
            ) -> Status {
                api::unsupported::<$m>(c, &f::SET_SHIFT_DECIMAL, why::CLOCKS)
            }
            #[unsafe(no_mangle)]
            pub extern "C" fn fmi3SetShiftFraction(
                c: Instance,
                _vr: *const ValueReference,
                _nvr: usize,
                _counters: *const UInt64,
                _resolutions: *const UInt64,
            ) -> Status {
                api::unsupported::<$m>(c, &f::SET_SHIFT_FRACTION, why::CLOCKS)
            }
            #[unsafe(no_mangle)]
            pub extern "C" fn fmi3EvaluateDiscreteStates(c: Instance) -> Status {
                api::unsupported::<$m>(c, &f::EVALUATE_DISCRETE_STATES, why::EVENT_MODE)
            }
            #[unsafe(no_mangle)]
            pub extern "C" fn fmi3UpdateDiscreteStates(
                c: Instance,
                _discrete_states_need_update: *mut Boolean,
                _terminate_simulation: *mut Boolean,
                _nominals_changed: *mut Boolean,
                _values_changed: *mut Boolean,
                _next_event_time_defined: *mut Boolean,
                _next_event_time: *mut Float64,
            ) -> Status {
                api::unsupported::<$m>(c, &f::UPDATE_DISCRETE_STATES, why::EVENT_MODE)
            }
            #[unsafe(no_mangle)]
            pub extern "C" fn fmi3EnterContinuousTimeMode(c: Instance) -> Status {
                api::unsupported::<$m>(c, &f::ENTER_CONTINUOUS_TIME_MODE, why::MODEL_EXCHANGE)
            }
            #[unsafe(no_mangle)]
            pub extern "C" fn fmi3CompletedIntegratorStep(
                c: Instance,
                _no_set_prior: Boolean,
                _enter_event_mode: *mut Boolean,
                _terminate_simulation: *mut Boolean,
            ) -> Status {
                api::unsupported::<$m>(c, &f::COMPLETED_INTEGRATOR_STEP, why::MODEL_EXCHANGE)
            }
            #[unsafe(no_mangle)]
            pub extern "C" fn fmi3SetTime(c: Instance, _time: Float64) -> Status {
                api::unsupported::<$m>(c, &f::SET_TIME, why::MODEL_EXCHANGE)
            }
            #[unsafe(no_mangle)]
            pub extern "C" fn fmi3SetContinuousStates(
                c: Instance,
                _states: *const Float64,
                _n: usize,
            ) -> Status {
                api::unsupported::<$m>(c, &f::SET_CONTINUOUS_STATES, why::MODEL_EXCHANGE)
            }
            #[unsafe(no_mangle)]
            pub extern "C" fn fmi3GetContinuousStateDerivatives(
                c: Instance,
                _derivatives: *mut Float64,
                _n: usize,
            ) -> Status {
                api::unsupported::<$m>(c, &f::GET_CONTINUOUS_STATE_DERIVATIVES, why::MODEL_EXCHANGE)
            }
            #[unsafe(no_mangle)]
            pub extern "C" fn fmi3GetEventIndicators(
                c: Instance,
                _indicators: *mut Float64,
                _n: usize,
            ) -> Status {
                api::unsupported::<$m>(c, &f::GET_EVENT_INDICATORS, why::MODEL_EXCHANGE)
            }
            #[unsafe(no_mangle)]
            pub extern "C" fn fmi3GetContinuousStates(
                c: Instance,
                _states: *mut Float64,
                _n: usize,
            ) -> Status {
                api::unsupported::<$m>(c, &f::GET_CONTINUOUS_STATES, why::MODEL_EXCHANGE)
            }
            #[unsafe(no_mangle)]
            pub extern "C" fn fmi3GetNominalsOfContinuousStates(
                c: Instance,
                _nominals: *mut Float64,
                _n: usize,
            ) -> Status {
                api::unsupported::<$m>(
                    c,
                    &f::GET_NOMINALS_OF_CONTINUOUS_STATES,
                    why::MODEL_EXCHANGE,
                )
            }
            #[unsafe(no_mangle)]
            pub extern "C" fn fmi3GetNumberOfEventIndicators(
                c: Instance,
                _n: *mut usize,
            ) -> Status {
                api::unsupported::<$m>(c, &f::GET_NUMBER_OF_EVENT_INDICATORS, why::MODEL_EXCHANGE)
            }
            #[unsafe(no_mangle)]
            pub extern "C" fn fmi3GetNumberOfContinuousStates(
                c: Instance,
                _n: *mut usize,
            ) -> Status {
                api::unsupported::<$m>(c, &f::GET_NUMBER_OF_CONTINUOUS_STATES, why::MODEL_EXCHANGE)
            }
            #[unsafe(no_mangle)]
            pub extern "C" fn fmi3EnterStepMode(c: Instance) -> Status {
                api::unsupported::<$m>(c, &f::ENTER_STEP_MODE, why::EVENT_MODE)
            }
            #[unsafe(no_mangle)]
            pub extern "C" fn fmi3GetOutputDerivatives(
                c: Instance,
                _vr: *const ValueReference,
                _nvr: usize,
                _orders: *const Int32,
                _values: *mut Float64,
                _n_values: usize,
            ) -> Status {
                api::unsupported::<$m>(c, &f::GET_OUTPUT_DERIVATIVES, why::OUTPUT_DERIVATIVES)
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3DoStep(
                c: Instance,
                point: Float64,
                step: Float64,
                no_set_prior: Boolean,
                event_handling_needed: *mut Boolean,
                terminate_simulation: *mut Boolean,
                early_return: *mut Boolean,
                last_successful_time: *mut Float64,
            ) -> Status {
                unsafe {
                    api::do_step::<$m>(
                        c,
                        point,
                        step,
                        no_set_prior,
                        event_handling_needed,
                        terminate_simulation,
                        early_return,
                        last_successful_time,
                    )
                }
            }
            #[unsafe(no_mangle)]
            pub extern "C" fn fmi3ActivateModelPartition(
                c: Instance,
                _clock: ValueReference,
                _activation_time: Float64,
            ) -> Status {
                api::unsupported::<$m>(c, &f::ACTIVATE_MODEL_PARTITION, why::SCHEDULED_EXECUTION)
            }

            // Each export that has a type in `ffi::types` is that type (the
            // typed getters and setters are checked where they are written): a
            // change to either that breaks the ABI fails here.
            $crate::__fmi3_check_types!();
        };
    };
}

/// A getter and setter pair of a type that reaches the model's variables.
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi3_values {
    ($m:ty, $kind:ident, $c:ty, $get:ident, $get_row:ident, $set:ident, $set_row:ident) => {
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $get(
            c: Instance,
            vr: *const ValueReference,
            nvr: usize,
            values: *mut $c,
            n_values: usize,
        ) -> Status {
            unsafe { api::get::<$m, api::$kind>(c, &f::$get_row, vr, nvr, values, n_values) }
        }
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $set(
            c: Instance,
            vr: *const ValueReference,
            nvr: usize,
            values: *const $c,
            n_values: usize,
        ) -> Status {
            unsafe { api::set::<$m, api::$kind>(c, &f::$set_row, vr, nvr, values, n_values) }
        }
        const _: () = {
            let _: $crate::fmi3::ffi::types::GetValues<$c, Status> = $get;
            let _: $crate::fmi3::ffi::types::SetValues<$c, Status> = $set;
        };
    };
}

/// A getter and setter pair of a type no variable has.
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi3_absent {
    ($m:ty, $name:literal, $c:ty, $get:ident, $get_row:ident, $set:ident, $set_row:ident) => {
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $get(
            c: Instance,
            vr: *const ValueReference,
            nvr: usize,
            _values: *mut $c,
            n_values: usize,
        ) -> Status {
            unsafe { api::absent::<$m>(c, &f::$get_row, $name, vr, nvr, Some(n_values)) }
        }
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $set(
            c: Instance,
            vr: *const ValueReference,
            nvr: usize,
            _values: *const $c,
            n_values: usize,
        ) -> Status {
            unsafe { api::absent::<$m>(c, &f::$set_row, $name, vr, nvr, Some(n_values)) }
        }
        const _: () = {
            let _: $crate::fmi3::ffi::types::GetValues<$c, Status> = $get;
            let _: $crate::fmi3::ffi::types::SetValues<$c, Status> = $set;
        };
    };
}

/// Checks that the `fmi3*` functions in scope that have a type in `ffi::types`,
/// the typed getters and setters apart, are those types: `export_fmi3!` runs it
/// on its exports, and `fmi3::linked` on its declarations of them.
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi3_check_types {
    () => {
        const _: () = {
            use $crate::fmi3::ffi::types as t;
            let _: t::GetVersion = fmi3GetVersion;
            let _: t::SetDebugLogging<$crate::fmi3::ffi::Status> = fmi3SetDebugLogging;
            let _: t::InstantiateCoSimulation = fmi3InstantiateCoSimulation;
            let _: t::FreeInstance = fmi3FreeInstance;
            let _: t::EnterInitializationMode<$crate::fmi3::ffi::Status> =
                fmi3EnterInitializationMode;
            let _: t::Plain<$crate::fmi3::ffi::Status> = fmi3ExitInitializationMode;
            let _: t::Plain<$crate::fmi3::ffi::Status> = fmi3EnterEventMode;
            let _: t::Plain<$crate::fmi3::ffi::Status> = fmi3EnterStepMode;
            let _: t::Plain<$crate::fmi3::ffi::Status> = fmi3Terminate;
            let _: t::Plain<$crate::fmi3::ffi::Status> = fmi3Reset;
            let _: t::SetValues<$crate::fmi3::ffi::FmiString, $crate::fmi3::ffi::Status> =
                fmi3SetString;
            let _: t::GetValues<$crate::fmi3::ffi::FmiString, $crate::fmi3::ffi::Status> =
                fmi3GetString;
            let _: t::DoStep<$crate::fmi3::ffi::Status> = fmi3DoStep;
            let _: t::GetFmuState<$crate::fmi3::ffi::Status> = fmi3GetFMUState;
            let _: t::SetFmuState<$crate::fmi3::ffi::Status> = fmi3SetFMUState;
            let _: t::FreeFmuState<$crate::fmi3::ffi::Status> = fmi3FreeFMUState;
            let _: t::SerializedFmuStateSize<$crate::fmi3::ffi::Status> =
                fmi3SerializedFMUStateSize;
            let _: t::SerializeFmuState<$crate::fmi3::ffi::Status> = fmi3SerializeFMUState;
            let _: t::DeserializeFmuState<$crate::fmi3::ffi::Status> = fmi3DeserializeFMUState;
        };
    };
}
