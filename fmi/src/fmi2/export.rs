//! [`export_fmi2!`]: the 34 `#[no_mangle]` C symbols of FMI 2.0 co-simulation,
//! each a thin call into [`super::api`].

/// Exports the FMI 2.0 functions for the model `$m`: call it once, in the crate
/// that builds the FMU's cdylib.
#[macro_export]
macro_rules! export_fmi2 {
    ($m:ty) => {
        const _: () = {
            use std::ffi::c_char;
            use $crate::fmi2::api;
            use $crate::fmi2::ffi::*;
            use $crate::fmi2::functions as f;

            #[unsafe(no_mangle)]
            pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
                api::get_types_platform()
            }
            #[unsafe(no_mangle)]
            pub extern "C" fn fmi2GetVersion() -> *const c_char {
                api::get_version()
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetDebugLogging(
                c: Component,
                on: Boolean,
                n: usize,
                categories: *const FmiString,
            ) -> Status {
                unsafe { api::set_debug_logging::<$m>(c, on, n, categories) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2Instantiate(
                name: FmiString,
                fmu_type: api::FmuTypeArg,
                guid: FmiString,
                resources: FmiString,
                functions: *const CallbackFunctions,
                visible: Boolean,
                logging_on: Boolean,
            ) -> Component {
                unsafe {
                    api::instantiate::<$m>(
                        name, fmu_type, guid, resources, functions, visible, logging_on,
                    )
                }
            }
            #[unsafe(no_mangle)]
            pub extern "C" fn fmi2FreeInstance(c: Component) {
                api::free_instance::<$m>(c)
            }
            #[unsafe(no_mangle)]
            pub extern "C" fn fmi2SetupExperiment(
                c: Component,
                tol_defined: Boolean,
                tol: Real,
                start: Real,
                stop_defined: Boolean,
                stop: Real,
            ) -> Status {
                api::setup_experiment::<$m>(c, tol_defined, tol, start, stop_defined, stop)
            }
            #[unsafe(no_mangle)]
            pub extern "C" fn fmi2EnterInitializationMode(c: Component) -> Status {
                api::enter_initialization_mode::<$m>(c)
            }
            #[unsafe(no_mangle)]
            pub extern "C" fn fmi2ExitInitializationMode(c: Component) -> Status {
                api::exit_initialization_mode::<$m>(c)
            }
            #[unsafe(no_mangle)]
            pub extern "C" fn fmi2Terminate(c: Component) -> Status {
                api::terminate::<$m>(c)
            }
            #[unsafe(no_mangle)]
            pub extern "C" fn fmi2Reset(c: Component) -> Status {
                api::reset::<$m>(c)
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetReal(
                c: Component,
                vr: *const ValueReference,
                n: usize,
                v: *mut Real,
            ) -> Status {
                unsafe { api::get_real::<$m>(c, vr, n, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetInteger(
                c: Component,
                vr: *const ValueReference,
                n: usize,
                v: *mut Integer,
            ) -> Status {
                unsafe { api::get_integer::<$m>(c, vr, n, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetBoolean(
                c: Component,
                vr: *const ValueReference,
                n: usize,
                v: *mut Boolean,
            ) -> Status {
                unsafe { api::get_boolean::<$m>(c, vr, n, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetString(
                c: Component,
                vr: *const ValueReference,
                n: usize,
                v: *mut FmiString,
            ) -> Status {
                unsafe { api::get_string::<$m>(c, vr, n, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetReal(
                c: Component,
                vr: *const ValueReference,
                n: usize,
                v: *const Real,
            ) -> Status {
                unsafe { api::set_real::<$m>(c, vr, n, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetInteger(
                c: Component,
                vr: *const ValueReference,
                n: usize,
                v: *const Integer,
            ) -> Status {
                unsafe { api::set_integer::<$m>(c, vr, n, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetBoolean(
                c: Component,
                vr: *const ValueReference,
                n: usize,
                v: *const Boolean,
            ) -> Status {
                unsafe { api::set_boolean::<$m>(c, vr, n, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetString(
                c: Component,
                vr: *const ValueReference,
                n: usize,
                v: *const FmiString,
            ) -> Status {
                unsafe { api::set_string::<$m>(c, vr, n, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetFMUstate(c: Component, s: *mut FmuState) -> Status {
                unsafe { api::get_fmu_state::<$m>(c, s) }
            }
            #[unsafe(no_mangle)]
            pub extern "C" fn fmi2SetFMUstate(c: Component, s: FmuState) -> Status {
                api::set_fmu_state::<$m>(c, s)
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2FreeFMUstate(c: Component, s: *mut FmuState) -> Status {
                unsafe { api::free_fmu_state::<$m>(c, s) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
                c: Component,
                s: FmuState,
                size: *mut usize,
            ) -> Status {
                unsafe { api::serialized_fmu_state_size::<$m>(c, s, size) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SerializeFMUstate(
                c: Component,
                s: FmuState,
                out: *mut Byte,
                size: usize,
            ) -> Status {
                unsafe { api::serialize_fmu_state::<$m>(c, s, out, size) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
                c: Component,
                bytes: *const Byte,
                size: usize,
                s: *mut FmuState,
            ) -> Status {
                unsafe { api::deserialize_fmu_state::<$m>(c, bytes, size, s) }
            }
            #[unsafe(no_mangle)]
            pub extern "C" fn fmi2GetDirectionalDerivative(
                c: Component,
                _unknown: *const ValueReference,
                _n_unknown: usize,
                _known: *const ValueReference,
                _n_known: usize,
                _dv_known: *const Real,
                _dv_unknown: *mut Real,
            ) -> Status {
                api::unsupported::<$m>(
                    c,
                    &f::GET_DIRECTIONAL_DERIVATIVE,
                    "providesDirectionalDerivative is false in the model description",
                )
            }
            #[unsafe(no_mangle)]
            pub extern "C" fn fmi2SetRealInputDerivatives(
                c: Component,
                _vr: *const ValueReference,
                _n: usize,
                _order: *const Integer,
                _v: *const Real,
            ) -> Status {
                api::unsupported::<$m>(
                    c,
                    &f::SET_REAL_INPUT_DERIVATIVES,
                    "canInterpolateInputs is false in the model description; inputs are sampled",
                )
            }
            #[unsafe(no_mangle)]
            pub extern "C" fn fmi2GetRealOutputDerivatives(
                c: Component,
                _vr: *const ValueReference,
                _n: usize,
                _order: *const Integer,
                _v: *mut Real,
            ) -> Status {
                api::unsupported::<$m>(
                    c,
                    &f::GET_REAL_OUTPUT_DERIVATIVES,
                    "maxOutputDerivativeOrder is 0 in the model description",
                )
            }
            #[unsafe(no_mangle)]
            pub extern "C" fn fmi2DoStep(
                c: Component,
                point: Real,
                step: Real,
                no_set_prior: Boolean,
            ) -> Status {
                api::do_step::<$m>(c, point, step, no_set_prior)
            }
            #[unsafe(no_mangle)]
            pub extern "C" fn fmi2CancelStep(c: Component) -> Status {
                api::unsupported::<$m>(
                    c,
                    &f::CANCEL_STEP,
                    "canRunAsynchronuously is false, so no step is ever pending",
                )
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetStatus(
                c: Component,
                kind: StatusKind,
                value: *mut Status,
            ) -> Status {
                api::status_query::<$m>(c, &f::GET_STATUS, kind, |_| {
                    let _ = value;
                    None
                })
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetRealStatus(
                c: Component,
                kind: StatusKind,
                value: *mut Real,
            ) -> Status {
                api::status_query::<$m>(c, &f::GET_REAL_STATUS, kind, |core| {
                    if kind != LAST_SUCCESSFUL_TIME || value.is_null() {
                        return None;
                    }
                    // SAFETY: non-NULL pointer to one fmi2Real.
                    unsafe { *value = core.snap.time };
                    Some(())
                })
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetIntegerStatus(
                c: Component,
                kind: StatusKind,
                _value: *mut Integer,
            ) -> Status {
                api::status_query::<$m>(c, &f::GET_INTEGER_STATUS, kind, |_| None)
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetBooleanStatus(
                c: Component,
                kind: StatusKind,
                value: *mut Boolean,
            ) -> Status {
                api::status_query::<$m>(c, &f::GET_BOOLEAN_STATUS, kind, |_| {
                    if kind != TERMINATED || value.is_null() {
                        return None;
                    }
                    // SAFETY: non-NULL pointer to one fmi2Boolean. The slave never asks to stop.
                    unsafe { *value = FALSE };
                    Some(())
                })
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetStringStatus(
                c: Component,
                kind: StatusKind,
                _value: *mut FmiString,
            ) -> Status {
                api::status_query::<$m>(c, &f::GET_STRING_STATUS, kind, |_| None)
            }

            // Each export that has a type in `ffi::types` (22 of the 34) is
            // that type: a change to either that breaks the ABI fails here.
            $crate::__fmi2_check_types!();
        };
    };
}

/// Checks that the `fmi2*` functions in scope, 22 of the 34 (those with a type in
/// `ffi::types`), are those types: `export_fmi2!` runs it on its exports, and
/// `fmi2::linked` on its declarations of them, so both follow the one list.
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi2_check_types {
    () => {
        const _: () = {
            use $crate::fmi2::ffi::types as t;
            let _: t::Instantiate = fmi2Instantiate;
            let _: t::FreeInstance = fmi2FreeInstance;
            let _: t::SetupExperiment<$crate::fmi2::ffi::Status> = fmi2SetupExperiment;
            let _: t::Plain<$crate::fmi2::ffi::Status> = fmi2EnterInitializationMode;
            let _: t::Plain<$crate::fmi2::ffi::Status> = fmi2ExitInitializationMode;
            let _: t::Plain<$crate::fmi2::ffi::Status> = fmi2Terminate;
            let _: t::Plain<$crate::fmi2::ffi::Status> = fmi2Reset;
            let _: t::Plain<$crate::fmi2::ffi::Status> = fmi2CancelStep;
            let _: t::GetReal<$crate::fmi2::ffi::Status> = fmi2GetReal;
            let _: t::GetInteger<$crate::fmi2::ffi::Status> = fmi2GetInteger;
            let _: t::GetInteger<$crate::fmi2::ffi::Status> = fmi2GetBoolean;
            let _: t::SetReal<$crate::fmi2::ffi::Status> = fmi2SetReal;
            let _: t::SetInteger<$crate::fmi2::ffi::Status> = fmi2SetInteger;
            let _: t::SetInteger<$crate::fmi2::ffi::Status> = fmi2SetBoolean;
            let _: t::SetString<$crate::fmi2::ffi::Status> = fmi2SetString;
            let _: t::DoStep<$crate::fmi2::ffi::Status> = fmi2DoStep;
            let _: t::GetFmuState<$crate::fmi2::ffi::Status> = fmi2GetFMUstate;
            let _: t::SetFmuState<$crate::fmi2::ffi::Status> = fmi2SetFMUstate;
            let _: t::FreeFmuState<$crate::fmi2::ffi::Status> = fmi2FreeFMUstate;
            let _: t::SerializedFmuStateSize<$crate::fmi2::ffi::Status> =
                fmi2SerializedFMUstateSize;
            let _: t::SerializeFmuState<$crate::fmi2::ffi::Status> = fmi2SerializeFMUstate;
            let _: t::DeSerializeFmuState<$crate::fmi2::ffi::Status> = fmi2DeSerializeFMUstate;
        };
    };
}
