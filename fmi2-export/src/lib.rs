//! # fmi2-export: the FMI 2.0 export layer of this project
//!
//! One implementation of the FMI 2.0 C API (common, Model Exchange and Co-Simulation functions),
//! shared by every FMU of the workspace. A model implements [`Fmi2Model`] in plain Rust (value
//! references, `Result`s, no pointers) and exports itself with one line:
//!
//! ```ignore
//! fmi2_export::export_fmi2!(MyModel);
//! ```
//!
//! The layer then provides, for every instance:
//! - the FMI 2.0 state machine ([`state`]): a call the standard forbids in the current state
//!   returns `fmi2Error` and logs why;
//! - null-pointer, count, value-reference, type and finiteness checks on every argument;
//! - a panic boundary around every exported function (no panic crosses the ABI);
//! - logging through the importer's callback with categories ([`logger`]);
//! - `fmi2Reset`, FMU-state get/set/free and a versioned, checksummed serialization
//!   ([`fmu_state`]);
//! - the modelDescription.xml, rendered from the same variable table ([`xml`]), with a GUID that
//!   changes exactly when the interface does.
//!
//! There is no global mutable state: any number of instances can live in one process, each used
//! from whichever thread (one call at a time per instance, as the standard requires).

pub mod api;
pub mod fmu_state;
pub mod instance;
pub mod logger;
pub mod model;
pub mod state;
#[cfg(feature = "testing")]
pub mod testing;
pub mod types;
pub mod units;
pub mod vars;
pub mod xml;

pub use model::{Fmi2Model, ModelError, ModelInfo, ModelResult};
pub use vars::{Causality, Initial, ScalarType, VarSpec, Variability};

/// Exports every FMI 2.0 function for the model type `$model` (which implements
/// [`Fmi2Model`]). Use it once, in the cdylib crate of the FMU.
#[macro_export]
macro_rules! export_fmi2 {
    ($model:ty) => {
        #[allow(clippy::missing_safety_doc)]
        pub mod fmi2_abi {
            use super::*;
            use $crate::types::*;
            type M = $model;

            #[unsafe(no_mangle)]
            pub extern "C" fn fmi2GetTypesPlatform() -> *const ::std::ffi::c_char {
                $crate::api::get_types_platform()
            }
            #[unsafe(no_mangle)]
            pub extern "C" fn fmi2GetVersion() -> *const ::std::ffi::c_char {
                $crate::api::get_version()
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetDebugLogging(
                c: Fmi2Component,
                on: Fmi2Boolean,
                n: usize,
                cats: *const Fmi2String,
            ) -> Fmi2Status {
                // SAFETY: the importer passes arguments valid as the standard describes.
                unsafe { $crate::api::set_debug_logging::<M>(c, on, n, cats) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2Instantiate(
                name: Fmi2String,
                ty: Fmi2TypeRaw,
                guid: Fmi2String,
                res: Fmi2String,
                f: *const Fmi2CallbackFunctions,
                visible: Fmi2Boolean,
                on: Fmi2Boolean,
            ) -> Fmi2Component {
                // SAFETY: the importer passes arguments valid as the standard describes.
                unsafe { $crate::api::instantiate::<M>(name, ty, guid, res, f, visible, on) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2FreeInstance(c: Fmi2Component) {
                // SAFETY: the importer passes arguments valid as the standard describes.
                unsafe { $crate::api::free_instance::<M>(c) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetupExperiment(
                c: Fmi2Component,
                tol_def: Fmi2Boolean,
                tol: Fmi2Real,
                start: Fmi2Real,
                stop_def: Fmi2Boolean,
                stop: Fmi2Real,
            ) -> Fmi2Status {
                // SAFETY: the importer passes arguments valid as the standard describes.
                unsafe {
                    $crate::api::setup_experiment::<M>(c, tol_def, tol, start, stop_def, stop)
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2EnterInitializationMode(c: Fmi2Component) -> Fmi2Status {
                // SAFETY: the importer passes arguments valid as the standard describes.
                unsafe { $crate::api::enter_initialization_mode::<M>(c) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2ExitInitializationMode(c: Fmi2Component) -> Fmi2Status {
                // SAFETY: the importer passes arguments valid as the standard describes.
                unsafe { $crate::api::exit_initialization_mode::<M>(c) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2Terminate(c: Fmi2Component) -> Fmi2Status {
                // SAFETY: the importer passes arguments valid as the standard describes.
                unsafe { $crate::api::terminate::<M>(c) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2Reset(c: Fmi2Component) -> Fmi2Status {
                // SAFETY: the importer passes arguments valid as the standard describes.
                unsafe { $crate::api::reset::<M>(c) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetReal(
                c: Fmi2Component,
                vr: *const Fmi2ValueReference,
                n: usize,
                v: *mut Fmi2Real,
            ) -> Fmi2Status {
                // SAFETY: the importer passes arguments valid as the standard describes.
                unsafe { $crate::api::get_real::<M>(c, vr, n, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetInteger(
                c: Fmi2Component,
                vr: *const Fmi2ValueReference,
                n: usize,
                v: *mut Fmi2Integer,
            ) -> Fmi2Status {
                // SAFETY: the importer passes arguments valid as the standard describes.
                unsafe { $crate::api::get_integer::<M>(c, vr, n, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetBoolean(
                c: Fmi2Component,
                vr: *const Fmi2ValueReference,
                n: usize,
                v: *mut Fmi2Boolean,
            ) -> Fmi2Status {
                // SAFETY: the importer passes arguments valid as the standard describes.
                unsafe { $crate::api::get_boolean::<M>(c, vr, n, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetString(
                c: Fmi2Component,
                vr: *const Fmi2ValueReference,
                n: usize,
                v: *mut Fmi2String,
            ) -> Fmi2Status {
                // SAFETY: the importer passes arguments valid as the standard describes.
                unsafe { $crate::api::get_string::<M>(c, vr, n, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetReal(
                c: Fmi2Component,
                vr: *const Fmi2ValueReference,
                n: usize,
                v: *const Fmi2Real,
            ) -> Fmi2Status {
                // SAFETY: the importer passes arguments valid as the standard describes.
                unsafe { $crate::api::set_real::<M>(c, vr, n, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetInteger(
                c: Fmi2Component,
                vr: *const Fmi2ValueReference,
                n: usize,
                v: *const Fmi2Integer,
            ) -> Fmi2Status {
                // SAFETY: the importer passes arguments valid as the standard describes.
                unsafe { $crate::api::set_integer::<M>(c, vr, n, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetBoolean(
                c: Fmi2Component,
                vr: *const Fmi2ValueReference,
                n: usize,
                v: *const Fmi2Boolean,
            ) -> Fmi2Status {
                // SAFETY: the importer passes arguments valid as the standard describes.
                unsafe { $crate::api::set_boolean::<M>(c, vr, n, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetString(
                c: Fmi2Component,
                vr: *const Fmi2ValueReference,
                n: usize,
                v: *const Fmi2String,
            ) -> Fmi2Status {
                // SAFETY: the importer passes arguments valid as the standard describes.
                unsafe { $crate::api::set_string::<M>(c, vr, n, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetFMUstate(
                c: Fmi2Component,
                s: *mut Fmi2FmuState,
            ) -> Fmi2Status {
                // SAFETY: the importer passes arguments valid as the standard describes.
                unsafe { $crate::api::get_fmu_state::<M>(c, s) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetFMUstate(
                c: Fmi2Component,
                s: Fmi2FmuState,
            ) -> Fmi2Status {
                // SAFETY: the importer passes arguments valid as the standard describes.
                unsafe { $crate::api::set_fmu_state::<M>(c, s) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2FreeFMUstate(
                c: Fmi2Component,
                s: *mut Fmi2FmuState,
            ) -> Fmi2Status {
                // SAFETY: the importer passes arguments valid as the standard describes.
                unsafe { $crate::api::free_fmu_state::<M>(c, s) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
                c: Fmi2Component,
                s: Fmi2FmuState,
                size: *mut usize,
            ) -> Fmi2Status {
                // SAFETY: the importer passes arguments valid as the standard describes.
                unsafe { $crate::api::serialized_fmu_state_size::<M>(c, s, size) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SerializeFMUstate(
                c: Fmi2Component,
                s: Fmi2FmuState,
                bytes: *mut Fmi2Byte,
                size: usize,
            ) -> Fmi2Status {
                // SAFETY: the importer passes arguments valid as the standard describes.
                unsafe { $crate::api::serialize_fmu_state::<M>(c, s, bytes, size) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
                c: Fmi2Component,
                bytes: *const Fmi2Byte,
                size: usize,
                s: *mut Fmi2FmuState,
            ) -> Fmi2Status {
                // SAFETY: the importer passes arguments valid as the standard describes.
                unsafe { $crate::api::deserialize_fmu_state::<M>(c, bytes, size, s) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
                c: Fmi2Component,
                vu: *const Fmi2ValueReference,
                nu: usize,
                vk: *const Fmi2ValueReference,
                nk: usize,
                dk: *const Fmi2Real,
                du: *mut Fmi2Real,
            ) -> Fmi2Status {
                // SAFETY: the importer passes arguments valid as the standard describes.
                unsafe { $crate::api::get_directional_derivative::<M>(c, vu, nu, vk, nk, dk, du) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2EnterEventMode(c: Fmi2Component) -> Fmi2Status {
                // SAFETY: the importer passes arguments valid as the standard describes.
                unsafe { $crate::api::enter_event_mode::<M>(c) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2NewDiscreteStates(
                c: Fmi2Component,
                info: *mut Fmi2EventInfo,
            ) -> Fmi2Status {
                // SAFETY: the importer passes arguments valid as the standard describes.
                unsafe { $crate::api::new_discrete_states::<M>(c, info) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2EnterContinuousTimeMode(c: Fmi2Component) -> Fmi2Status {
                // SAFETY: the importer passes arguments valid as the standard describes.
                unsafe { $crate::api::enter_continuous_time_mode::<M>(c) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2CompletedIntegratorStep(
                c: Fmi2Component,
                no_set: Fmi2Boolean,
                enter: *mut Fmi2Boolean,
                term: *mut Fmi2Boolean,
            ) -> Fmi2Status {
                // SAFETY: the importer passes arguments valid as the standard describes.
                unsafe { $crate::api::completed_integrator_step::<M>(c, no_set, enter, term) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetTime(c: Fmi2Component, t: Fmi2Real) -> Fmi2Status {
                // SAFETY: the importer passes arguments valid as the standard describes.
                unsafe { $crate::api::set_time::<M>(c, t) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetContinuousStates(
                c: Fmi2Component,
                x: *const Fmi2Real,
                nx: usize,
            ) -> Fmi2Status {
                // SAFETY: the importer passes arguments valid as the standard describes.
                unsafe { $crate::api::set_continuous_states::<M>(c, x, nx) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetEventIndicators(
                c: Fmi2Component,
                z: *mut Fmi2Real,
                ni: usize,
            ) -> Fmi2Status {
                // SAFETY: the importer passes arguments valid as the standard describes.
                unsafe { $crate::api::get_event_indicators::<M>(c, z, ni) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetContinuousStates(
                c: Fmi2Component,
                x: *mut Fmi2Real,
                nx: usize,
            ) -> Fmi2Status {
                // SAFETY: the importer passes arguments valid as the standard describes.
                unsafe { $crate::api::get_continuous_states::<M>(c, x, nx) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetDerivatives(
                c: Fmi2Component,
                dx: *mut Fmi2Real,
                nx: usize,
            ) -> Fmi2Status {
                // SAFETY: the importer passes arguments valid as the standard describes.
                unsafe { $crate::api::get_derivatives::<M>(c, dx, nx) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetNominalsOfContinuousStates(
                c: Fmi2Component,
                x: *mut Fmi2Real,
                nx: usize,
            ) -> Fmi2Status {
                // SAFETY: the importer passes arguments valid as the standard describes.
                unsafe { $crate::api::get_nominals_of_continuous_states::<M>(c, x, nx) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
                c: Fmi2Component,
                vr: *const Fmi2ValueReference,
                n: usize,
                order: *const Fmi2Integer,
                v: *const Fmi2Real,
            ) -> Fmi2Status {
                // SAFETY: the importer passes arguments valid as the standard describes.
                unsafe { $crate::api::set_real_input_derivatives::<M>(c, vr, n, order, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
                c: Fmi2Component,
                vr: *const Fmi2ValueReference,
                n: usize,
                order: *const Fmi2Integer,
                v: *mut Fmi2Real,
            ) -> Fmi2Status {
                // SAFETY: the importer passes arguments valid as the standard describes.
                unsafe { $crate::api::get_real_output_derivatives::<M>(c, vr, n, order, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2DoStep(
                c: Fmi2Component,
                t: Fmi2Real,
                h: Fmi2Real,
                no_set: Fmi2Boolean,
            ) -> Fmi2Status {
                // SAFETY: the importer passes arguments valid as the standard describes.
                unsafe { $crate::api::do_step::<M>(c, t, h, no_set) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2CancelStep(c: Fmi2Component) -> Fmi2Status {
                // SAFETY: the importer passes arguments valid as the standard describes.
                unsafe { $crate::api::cancel_step::<M>(c) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetStatus(
                c: Fmi2Component,
                kind: Fmi2StatusKindRaw,
                v: *mut Fmi2Status,
            ) -> Fmi2Status {
                // SAFETY: the importer passes arguments valid as the standard describes.
                unsafe { $crate::api::get_status::<M>(c, kind, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetRealStatus(
                c: Fmi2Component,
                kind: Fmi2StatusKindRaw,
                v: *mut Fmi2Real,
            ) -> Fmi2Status {
                // SAFETY: the importer passes arguments valid as the standard describes.
                unsafe { $crate::api::get_real_status::<M>(c, kind, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetIntegerStatus(
                c: Fmi2Component,
                kind: Fmi2StatusKindRaw,
                v: *mut Fmi2Integer,
            ) -> Fmi2Status {
                // SAFETY: the importer passes arguments valid as the standard describes.
                unsafe { $crate::api::get_integer_status::<M>(c, kind, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetBooleanStatus(
                c: Fmi2Component,
                kind: Fmi2StatusKindRaw,
                v: *mut Fmi2Boolean,
            ) -> Fmi2Status {
                // SAFETY: the importer passes arguments valid as the standard describes.
                unsafe { $crate::api::get_boolean_status::<M>(c, kind, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetStringStatus(
                c: Fmi2Component,
                kind: Fmi2StatusKindRaw,
                v: *mut Fmi2String,
            ) -> Fmi2Status {
                // SAFETY: the importer passes arguments valid as the standard describes.
                unsafe { $crate::api::get_string_status::<M>(c, kind, v) }
            }
        }
    };
}

/// Test support for fault-injection FMUs (`fmu-faulty`), never called by a real model: ends
/// the process with a segmentation fault, as a faulty third-party FMU would. Never returns.
pub fn crash_with_segfault_for_tests() -> ! {
    let address = std::ptr::null_mut::<u8>().wrapping_add(16);
    // SAFETY: none, on purpose: this is the deliberate crash. The first page is never mapped
    // on Linux (vm.mmap_min_addr), so the volatile write faults and the process dies by SIGSEGV.
    unsafe { address.write_volatile(1) };
    std::process::abort()
}
