//! The FMI 2.0 functions as a table of C function pointers, with every `fmi2Status` kept as the
//! raw `c_int` the library returns (so that a value outside the enum is seen, not assumed away).
//! Filled either with the layer's in-process function bodies for a model type
//! ([`Fmi2Functions::in_process`]) or with the symbols of a loaded shared library
//! ([`Fmi2Functions::load`]).

use std::ffi::{c_char, c_int};

use fmi2_export::Fmi2Model;
use fmi2_export::api;
use fmi2_export::types::{
    Fmi2Boolean, Fmi2Byte, Fmi2CallbackFunctions, Fmi2Component, Fmi2EventInfo, Fmi2FmuState,
    Fmi2Status, Fmi2String, Fmi2TypeRaw,
};

/// An `fmi2Instantiate` function.
pub type InstantiateFn = unsafe extern "C" fn(
    Fmi2String,
    Fmi2TypeRaw,
    Fmi2String,
    Fmi2String,
    *const Fmi2CallbackFunctions,
    Fmi2Boolean,
    Fmi2Boolean,
) -> Fmi2Component;

/// Every FMI 2.0 function of one FMU.
#[derive(Clone, Copy, Debug)]
pub struct Fmi2Functions {
    /// `fmi2GetTypesPlatform`.
    pub get_types_platform: unsafe extern "C" fn() -> *const c_char,
    /// `fmi2GetVersion`.
    pub get_version: unsafe extern "C" fn() -> *const c_char,
    /// `fmi2Instantiate`.
    pub instantiate: InstantiateFn,
    /// `fmi2FreeInstance`.
    pub free_instance: unsafe extern "C" fn(Fmi2Component),
    /// `fmi2SetDebugLogging`.
    pub set_debug_logging:
        unsafe extern "C" fn(Fmi2Component, Fmi2Boolean, usize, *const Fmi2String) -> c_int,
    /// `fmi2SetupExperiment`.
    pub setup_experiment:
        unsafe extern "C" fn(Fmi2Component, Fmi2Boolean, f64, f64, Fmi2Boolean, f64) -> c_int,
    /// `fmi2EnterInitializationMode`.
    pub enter_initialization_mode: unsafe extern "C" fn(Fmi2Component) -> c_int,
    /// `fmi2ExitInitializationMode`.
    pub exit_initialization_mode: unsafe extern "C" fn(Fmi2Component) -> c_int,
    /// `fmi2Terminate`.
    pub terminate: unsafe extern "C" fn(Fmi2Component) -> c_int,
    /// `fmi2Reset`.
    pub reset: unsafe extern "C" fn(Fmi2Component) -> c_int,
    /// `fmi2GetReal`.
    pub get_real: unsafe extern "C" fn(Fmi2Component, *const u32, usize, *mut f64) -> c_int,
    /// `fmi2GetInteger`.
    pub get_integer: unsafe extern "C" fn(Fmi2Component, *const u32, usize, *mut c_int) -> c_int,
    /// `fmi2GetBoolean`.
    pub get_boolean: unsafe extern "C" fn(Fmi2Component, *const u32, usize, *mut c_int) -> c_int,
    /// `fmi2GetString`.
    pub get_string:
        unsafe extern "C" fn(Fmi2Component, *const u32, usize, *mut Fmi2String) -> c_int,
    /// `fmi2SetReal`.
    pub set_real: unsafe extern "C" fn(Fmi2Component, *const u32, usize, *const f64) -> c_int,
    /// `fmi2SetInteger`.
    pub set_integer: unsafe extern "C" fn(Fmi2Component, *const u32, usize, *const c_int) -> c_int,
    /// `fmi2SetBoolean`.
    pub set_boolean: unsafe extern "C" fn(Fmi2Component, *const u32, usize, *const c_int) -> c_int,
    /// `fmi2SetString`.
    pub set_string:
        unsafe extern "C" fn(Fmi2Component, *const u32, usize, *const Fmi2String) -> c_int,
    /// `fmi2GetFMUstate`.
    pub get_fmu_state: unsafe extern "C" fn(Fmi2Component, *mut Fmi2FmuState) -> c_int,
    /// `fmi2SetFMUstate`.
    pub set_fmu_state: unsafe extern "C" fn(Fmi2Component, Fmi2FmuState) -> c_int,
    /// `fmi2FreeFMUstate`.
    pub free_fmu_state: unsafe extern "C" fn(Fmi2Component, *mut Fmi2FmuState) -> c_int,
    /// `fmi2SerializedFMUstateSize`.
    pub serialized_fmu_state_size:
        unsafe extern "C" fn(Fmi2Component, Fmi2FmuState, *mut usize) -> c_int,
    /// `fmi2SerializeFMUstate`.
    pub serialize_fmu_state:
        unsafe extern "C" fn(Fmi2Component, Fmi2FmuState, *mut Fmi2Byte, usize) -> c_int,
    /// `fmi2DeSerializeFMUstate`.
    pub deserialize_fmu_state:
        unsafe extern "C" fn(Fmi2Component, *const Fmi2Byte, usize, *mut Fmi2FmuState) -> c_int,
    /// `fmi2GetDirectionalDerivative`.
    pub get_directional_derivative: unsafe extern "C" fn(
        Fmi2Component,
        *const u32,
        usize,
        *const u32,
        usize,
        *const f64,
        *mut f64,
    ) -> c_int,
    /// `fmi2EnterEventMode`.
    pub enter_event_mode: unsafe extern "C" fn(Fmi2Component) -> c_int,
    /// `fmi2NewDiscreteStates`.
    pub new_discrete_states: unsafe extern "C" fn(Fmi2Component, *mut Fmi2EventInfo) -> c_int,
    /// `fmi2EnterContinuousTimeMode`.
    pub enter_continuous_time_mode: unsafe extern "C" fn(Fmi2Component) -> c_int,
    /// `fmi2CompletedIntegratorStep`.
    pub completed_integrator_step:
        unsafe extern "C" fn(Fmi2Component, Fmi2Boolean, *mut c_int, *mut c_int) -> c_int,
    /// `fmi2SetTime`.
    pub set_time: unsafe extern "C" fn(Fmi2Component, f64) -> c_int,
    /// `fmi2SetContinuousStates`.
    pub set_continuous_states: unsafe extern "C" fn(Fmi2Component, *const f64, usize) -> c_int,
    /// `fmi2GetEventIndicators`.
    pub get_event_indicators: unsafe extern "C" fn(Fmi2Component, *mut f64, usize) -> c_int,
    /// `fmi2GetContinuousStates`.
    pub get_continuous_states: unsafe extern "C" fn(Fmi2Component, *mut f64, usize) -> c_int,
    /// `fmi2GetDerivatives`.
    pub get_derivatives: unsafe extern "C" fn(Fmi2Component, *mut f64, usize) -> c_int,
    /// `fmi2GetNominalsOfContinuousStates`.
    pub get_nominals_of_continuous_states:
        unsafe extern "C" fn(Fmi2Component, *mut f64, usize) -> c_int,
    /// `fmi2SetRealInputDerivatives`.
    pub set_real_input_derivatives:
        unsafe extern "C" fn(Fmi2Component, *const u32, usize, *const c_int, *const f64) -> c_int,
    /// `fmi2GetRealOutputDerivatives`.
    pub get_real_output_derivatives:
        unsafe extern "C" fn(Fmi2Component, *const u32, usize, *const c_int, *mut f64) -> c_int,
    /// `fmi2DoStep`.
    pub do_step: unsafe extern "C" fn(Fmi2Component, f64, f64, Fmi2Boolean) -> c_int,
    /// `fmi2CancelStep`.
    pub cancel_step: unsafe extern "C" fn(Fmi2Component) -> c_int,
    /// `fmi2GetStatus`.
    pub get_status: unsafe extern "C" fn(Fmi2Component, c_int, *mut c_int) -> c_int,
    /// `fmi2GetRealStatus`.
    pub get_real_status: unsafe extern "C" fn(Fmi2Component, c_int, *mut f64) -> c_int,
    /// `fmi2GetIntegerStatus`.
    pub get_integer_status: unsafe extern "C" fn(Fmi2Component, c_int, *mut c_int) -> c_int,
    /// `fmi2GetBooleanStatus`.
    pub get_boolean_status: unsafe extern "C" fn(Fmi2Component, c_int, *mut c_int) -> c_int,
    /// `fmi2GetStringStatus`.
    pub get_string_status: unsafe extern "C" fn(Fmi2Component, c_int, *mut Fmi2String) -> c_int,
}

/// In-process shims: the layer's generic function bodies behind a C signature.
mod shim {
    use super::*;

    pub unsafe extern "C" fn get_types_platform() -> *const c_char {
        api::get_types_platform()
    }

    pub unsafe extern "C" fn get_version() -> *const c_char {
        api::get_version()
    }

    pub unsafe extern "C" fn instantiate<M: Fmi2Model>(
        name: Fmi2String,
        ty: Fmi2TypeRaw,
        guid: Fmi2String,
        resources: Fmi2String,
        functions: *const Fmi2CallbackFunctions,
        visible: Fmi2Boolean,
        logging_on: Fmi2Boolean,
    ) -> Fmi2Component {
        // SAFETY: the caller passes arguments valid as the FMI standard describes.
        unsafe { api::instantiate::<M>(name, ty, guid, resources, functions, visible, logging_on) }
    }

    pub unsafe extern "C" fn free_instance<M: Fmi2Model>(c: Fmi2Component) {
        // SAFETY: the caller passes arguments valid as the FMI standard describes.
        unsafe { api::free_instance::<M>(c) }
    }

    pub unsafe extern "C" fn set_debug_logging<M: Fmi2Model>(
        c: Fmi2Component,
        on: Fmi2Boolean,
        n: usize,
        categories: *const Fmi2String,
    ) -> c_int {
        // SAFETY: the caller passes arguments valid as the FMI standard describes.
        unsafe { api::set_debug_logging::<M>(c, on, n, categories) as c_int }
    }

    pub unsafe extern "C" fn setup_experiment<M: Fmi2Model>(
        c: Fmi2Component,
        tolerance_defined: Fmi2Boolean,
        tolerance: f64,
        start: f64,
        stop_defined: Fmi2Boolean,
        stop: f64,
    ) -> c_int {
        // SAFETY: the caller passes arguments valid as the FMI standard describes.
        unsafe {
            api::setup_experiment::<M>(c, tolerance_defined, tolerance, start, stop_defined, stop)
                as c_int
        }
    }

    pub unsafe extern "C" fn enter_initialization_mode<M: Fmi2Model>(c: Fmi2Component) -> c_int {
        // SAFETY: the caller passes arguments valid as the FMI standard describes.
        unsafe { api::enter_initialization_mode::<M>(c) as c_int }
    }

    pub unsafe extern "C" fn exit_initialization_mode<M: Fmi2Model>(c: Fmi2Component) -> c_int {
        // SAFETY: the caller passes arguments valid as the FMI standard describes.
        unsafe { api::exit_initialization_mode::<M>(c) as c_int }
    }

    pub unsafe extern "C" fn terminate<M: Fmi2Model>(c: Fmi2Component) -> c_int {
        // SAFETY: the caller passes arguments valid as the FMI standard describes.
        unsafe { api::terminate::<M>(c) as c_int }
    }

    pub unsafe extern "C" fn reset<M: Fmi2Model>(c: Fmi2Component) -> c_int {
        // SAFETY: the caller passes arguments valid as the FMI standard describes.
        unsafe { api::reset::<M>(c) as c_int }
    }

    pub unsafe extern "C" fn get_real<M: Fmi2Model>(
        c: Fmi2Component,
        vr: *const u32,
        n: usize,
        values: *mut f64,
    ) -> c_int {
        // SAFETY: the caller passes arguments valid as the FMI standard describes.
        unsafe { api::get_real::<M>(c, vr, n, values) as c_int }
    }

    pub unsafe extern "C" fn get_integer<M: Fmi2Model>(
        c: Fmi2Component,
        vr: *const u32,
        n: usize,
        values: *mut c_int,
    ) -> c_int {
        // SAFETY: the caller passes arguments valid as the FMI standard describes.
        unsafe { api::get_integer::<M>(c, vr, n, values) as c_int }
    }

    pub unsafe extern "C" fn get_boolean<M: Fmi2Model>(
        c: Fmi2Component,
        vr: *const u32,
        n: usize,
        values: *mut c_int,
    ) -> c_int {
        // SAFETY: the caller passes arguments valid as the FMI standard describes.
        unsafe { api::get_boolean::<M>(c, vr, n, values) as c_int }
    }

    pub unsafe extern "C" fn get_string<M: Fmi2Model>(
        c: Fmi2Component,
        vr: *const u32,
        n: usize,
        values: *mut Fmi2String,
    ) -> c_int {
        // SAFETY: the caller passes arguments valid as the FMI standard describes.
        unsafe { api::get_string::<M>(c, vr, n, values) as c_int }
    }

    pub unsafe extern "C" fn set_real<M: Fmi2Model>(
        c: Fmi2Component,
        vr: *const u32,
        n: usize,
        values: *const f64,
    ) -> c_int {
        // SAFETY: the caller passes arguments valid as the FMI standard describes.
        unsafe { api::set_real::<M>(c, vr, n, values) as c_int }
    }

    pub unsafe extern "C" fn set_integer<M: Fmi2Model>(
        c: Fmi2Component,
        vr: *const u32,
        n: usize,
        values: *const c_int,
    ) -> c_int {
        // SAFETY: the caller passes arguments valid as the FMI standard describes.
        unsafe { api::set_integer::<M>(c, vr, n, values) as c_int }
    }

    pub unsafe extern "C" fn set_boolean<M: Fmi2Model>(
        c: Fmi2Component,
        vr: *const u32,
        n: usize,
        values: *const c_int,
    ) -> c_int {
        // SAFETY: the caller passes arguments valid as the FMI standard describes.
        unsafe { api::set_boolean::<M>(c, vr, n, values) as c_int }
    }

    pub unsafe extern "C" fn set_string<M: Fmi2Model>(
        c: Fmi2Component,
        vr: *const u32,
        n: usize,
        values: *const Fmi2String,
    ) -> c_int {
        // SAFETY: the caller passes arguments valid as the FMI standard describes.
        unsafe { api::set_string::<M>(c, vr, n, values) as c_int }
    }

    pub unsafe extern "C" fn get_fmu_state<M: Fmi2Model>(
        c: Fmi2Component,
        state: *mut Fmi2FmuState,
    ) -> c_int {
        // SAFETY: the caller passes arguments valid as the FMI standard describes.
        unsafe { api::get_fmu_state::<M>(c, state) as c_int }
    }

    pub unsafe extern "C" fn set_fmu_state<M: Fmi2Model>(
        c: Fmi2Component,
        state: Fmi2FmuState,
    ) -> c_int {
        // SAFETY: the caller passes arguments valid as the FMI standard describes.
        unsafe { api::set_fmu_state::<M>(c, state) as c_int }
    }

    pub unsafe extern "C" fn free_fmu_state<M: Fmi2Model>(
        c: Fmi2Component,
        state: *mut Fmi2FmuState,
    ) -> c_int {
        // SAFETY: the caller passes arguments valid as the FMI standard describes.
        unsafe { api::free_fmu_state::<M>(c, state) as c_int }
    }

    pub unsafe extern "C" fn serialized_fmu_state_size<M: Fmi2Model>(
        c: Fmi2Component,
        state: Fmi2FmuState,
        size: *mut usize,
    ) -> c_int {
        // SAFETY: the caller passes arguments valid as the FMI standard describes.
        unsafe { api::serialized_fmu_state_size::<M>(c, state, size) as c_int }
    }

    pub unsafe extern "C" fn serialize_fmu_state<M: Fmi2Model>(
        c: Fmi2Component,
        state: Fmi2FmuState,
        bytes: *mut Fmi2Byte,
        size: usize,
    ) -> c_int {
        // SAFETY: the caller passes arguments valid as the FMI standard describes.
        unsafe { api::serialize_fmu_state::<M>(c, state, bytes, size) as c_int }
    }

    pub unsafe extern "C" fn deserialize_fmu_state<M: Fmi2Model>(
        c: Fmi2Component,
        bytes: *const Fmi2Byte,
        size: usize,
        state: *mut Fmi2FmuState,
    ) -> c_int {
        // SAFETY: the caller passes arguments valid as the FMI standard describes.
        unsafe { api::deserialize_fmu_state::<M>(c, bytes, size, state) as c_int }
    }

    pub unsafe extern "C" fn get_directional_derivative<M: Fmi2Model>(
        c: Fmi2Component,
        unknowns: *const u32,
        n_unknowns: usize,
        knowns: *const u32,
        n_knowns: usize,
        dv_known: *const f64,
        dv_unknown: *mut f64,
    ) -> c_int {
        // SAFETY: the caller passes arguments valid as the FMI standard describes.
        unsafe {
            api::get_directional_derivative::<M>(
                c, unknowns, n_unknowns, knowns, n_knowns, dv_known, dv_unknown,
            ) as c_int
        }
    }

    pub unsafe extern "C" fn enter_event_mode<M: Fmi2Model>(c: Fmi2Component) -> c_int {
        // SAFETY: the caller passes arguments valid as the FMI standard describes.
        unsafe { api::enter_event_mode::<M>(c) as c_int }
    }

    pub unsafe extern "C" fn new_discrete_states<M: Fmi2Model>(
        c: Fmi2Component,
        info: *mut Fmi2EventInfo,
    ) -> c_int {
        // SAFETY: the caller passes arguments valid as the FMI standard describes.
        unsafe { api::new_discrete_states::<M>(c, info) as c_int }
    }

    pub unsafe extern "C" fn enter_continuous_time_mode<M: Fmi2Model>(c: Fmi2Component) -> c_int {
        // SAFETY: the caller passes arguments valid as the FMI standard describes.
        unsafe { api::enter_continuous_time_mode::<M>(c) as c_int }
    }

    pub unsafe extern "C" fn completed_integrator_step<M: Fmi2Model>(
        c: Fmi2Component,
        no_set_prior: Fmi2Boolean,
        enter_event_mode: *mut c_int,
        terminate_simulation: *mut c_int,
    ) -> c_int {
        // SAFETY: the caller passes arguments valid as the FMI standard describes.
        unsafe {
            api::completed_integrator_step::<M>(
                c,
                no_set_prior,
                enter_event_mode,
                terminate_simulation,
            ) as c_int
        }
    }

    pub unsafe extern "C" fn set_time<M: Fmi2Model>(c: Fmi2Component, time: f64) -> c_int {
        // SAFETY: the caller passes arguments valid as the FMI standard describes.
        unsafe { api::set_time::<M>(c, time) as c_int }
    }

    pub unsafe extern "C" fn set_continuous_states<M: Fmi2Model>(
        c: Fmi2Component,
        x: *const f64,
        nx: usize,
    ) -> c_int {
        // SAFETY: the caller passes arguments valid as the FMI standard describes.
        unsafe { api::set_continuous_states::<M>(c, x, nx) as c_int }
    }

    pub unsafe extern "C" fn get_event_indicators<M: Fmi2Model>(
        c: Fmi2Component,
        z: *mut f64,
        ni: usize,
    ) -> c_int {
        // SAFETY: the caller passes arguments valid as the FMI standard describes.
        unsafe { api::get_event_indicators::<M>(c, z, ni) as c_int }
    }

    pub unsafe extern "C" fn get_continuous_states<M: Fmi2Model>(
        c: Fmi2Component,
        x: *mut f64,
        nx: usize,
    ) -> c_int {
        // SAFETY: the caller passes arguments valid as the FMI standard describes.
        unsafe { api::get_continuous_states::<M>(c, x, nx) as c_int }
    }

    pub unsafe extern "C" fn get_derivatives<M: Fmi2Model>(
        c: Fmi2Component,
        dx: *mut f64,
        nx: usize,
    ) -> c_int {
        // SAFETY: the caller passes arguments valid as the FMI standard describes.
        unsafe { api::get_derivatives::<M>(c, dx, nx) as c_int }
    }

    pub unsafe extern "C" fn get_nominals_of_continuous_states<M: Fmi2Model>(
        c: Fmi2Component,
        x: *mut f64,
        nx: usize,
    ) -> c_int {
        // SAFETY: the caller passes arguments valid as the FMI standard describes.
        unsafe { api::get_nominals_of_continuous_states::<M>(c, x, nx) as c_int }
    }

    pub unsafe extern "C" fn set_real_input_derivatives<M: Fmi2Model>(
        c: Fmi2Component,
        vr: *const u32,
        n: usize,
        order: *const c_int,
        values: *const f64,
    ) -> c_int {
        // SAFETY: the caller passes arguments valid as the FMI standard describes.
        unsafe { api::set_real_input_derivatives::<M>(c, vr, n, order, values) as c_int }
    }

    pub unsafe extern "C" fn get_real_output_derivatives<M: Fmi2Model>(
        c: Fmi2Component,
        vr: *const u32,
        n: usize,
        order: *const c_int,
        values: *mut f64,
    ) -> c_int {
        // SAFETY: the caller passes arguments valid as the FMI standard describes.
        unsafe { api::get_real_output_derivatives::<M>(c, vr, n, order, values) as c_int }
    }

    pub unsafe extern "C" fn do_step<M: Fmi2Model>(
        c: Fmi2Component,
        t: f64,
        h: f64,
        no_set_prior: Fmi2Boolean,
    ) -> c_int {
        // SAFETY: the caller passes arguments valid as the FMI standard describes.
        unsafe { api::do_step::<M>(c, t, h, no_set_prior) as c_int }
    }

    pub unsafe extern "C" fn cancel_step<M: Fmi2Model>(c: Fmi2Component) -> c_int {
        // SAFETY: the caller passes arguments valid as the FMI standard describes.
        unsafe { api::cancel_step::<M>(c) as c_int }
    }

    pub unsafe extern "C" fn get_status<M: Fmi2Model>(
        c: Fmi2Component,
        kind: c_int,
        value: *mut c_int,
    ) -> c_int {
        // SAFETY: the caller passes arguments valid as the FMI standard describes.
        unsafe { api::get_status::<M>(c, kind, value.cast::<Fmi2Status>()) as c_int }
    }

    pub unsafe extern "C" fn get_real_status<M: Fmi2Model>(
        c: Fmi2Component,
        kind: c_int,
        value: *mut f64,
    ) -> c_int {
        // SAFETY: the caller passes arguments valid as the FMI standard describes.
        unsafe { api::get_real_status::<M>(c, kind, value) as c_int }
    }

    pub unsafe extern "C" fn get_integer_status<M: Fmi2Model>(
        c: Fmi2Component,
        kind: c_int,
        value: *mut c_int,
    ) -> c_int {
        // SAFETY: the caller passes arguments valid as the FMI standard describes.
        unsafe { api::get_integer_status::<M>(c, kind, value) as c_int }
    }

    pub unsafe extern "C" fn get_boolean_status<M: Fmi2Model>(
        c: Fmi2Component,
        kind: c_int,
        value: *mut c_int,
    ) -> c_int {
        // SAFETY: the caller passes arguments valid as the FMI standard describes.
        unsafe { api::get_boolean_status::<M>(c, kind, value) as c_int }
    }

    pub unsafe extern "C" fn get_string_status<M: Fmi2Model>(
        c: Fmi2Component,
        kind: c_int,
        value: *mut Fmi2String,
    ) -> c_int {
        // SAFETY: the caller passes arguments valid as the FMI standard describes.
        unsafe { api::get_string_status::<M>(c, kind, value) as c_int }
    }
}

impl Fmi2Functions {
    /// The layer's in-process functions for model `M` (the code behind its exported symbols).
    pub fn in_process<M: Fmi2Model>() -> Self {
        Fmi2Functions {
            get_types_platform: shim::get_types_platform,
            get_version: shim::get_version,
            instantiate: shim::instantiate::<M>,
            free_instance: shim::free_instance::<M>,
            set_debug_logging: shim::set_debug_logging::<M>,
            setup_experiment: shim::setup_experiment::<M>,
            enter_initialization_mode: shim::enter_initialization_mode::<M>,
            exit_initialization_mode: shim::exit_initialization_mode::<M>,
            terminate: shim::terminate::<M>,
            reset: shim::reset::<M>,
            get_real: shim::get_real::<M>,
            get_integer: shim::get_integer::<M>,
            get_boolean: shim::get_boolean::<M>,
            get_string: shim::get_string::<M>,
            set_real: shim::set_real::<M>,
            set_integer: shim::set_integer::<M>,
            set_boolean: shim::set_boolean::<M>,
            set_string: shim::set_string::<M>,
            get_fmu_state: shim::get_fmu_state::<M>,
            set_fmu_state: shim::set_fmu_state::<M>,
            free_fmu_state: shim::free_fmu_state::<M>,
            serialized_fmu_state_size: shim::serialized_fmu_state_size::<M>,
            serialize_fmu_state: shim::serialize_fmu_state::<M>,
            deserialize_fmu_state: shim::deserialize_fmu_state::<M>,
            get_directional_derivative: shim::get_directional_derivative::<M>,
            enter_event_mode: shim::enter_event_mode::<M>,
            new_discrete_states: shim::new_discrete_states::<M>,
            enter_continuous_time_mode: shim::enter_continuous_time_mode::<M>,
            completed_integrator_step: shim::completed_integrator_step::<M>,
            set_time: shim::set_time::<M>,
            set_continuous_states: shim::set_continuous_states::<M>,
            get_event_indicators: shim::get_event_indicators::<M>,
            get_continuous_states: shim::get_continuous_states::<M>,
            get_derivatives: shim::get_derivatives::<M>,
            get_nominals_of_continuous_states: shim::get_nominals_of_continuous_states::<M>,
            set_real_input_derivatives: shim::set_real_input_derivatives::<M>,
            get_real_output_derivatives: shim::get_real_output_derivatives::<M>,
            do_step: shim::do_step::<M>,
            cancel_step: shim::cancel_step::<M>,
            get_status: shim::get_status::<M>,
            get_real_status: shim::get_real_status::<M>,
            get_integer_status: shim::get_integer_status::<M>,
            get_boolean_status: shim::get_boolean_status::<M>,
            get_string_status: shim::get_string_status::<M>,
        }
    }

    /// The functions exported by a loaded FMU library.
    ///
    /// # Safety
    /// `library` must be an FMI 2.0 FMU library whose `fmi2*` symbols have the standard's
    /// signatures, and must outlive every use of the returned table.
    pub unsafe fn load(library: &libloading::Library) -> Result<Self, libloading::Error> {
        // SAFETY: per this function's contract the symbols have the declared C signatures.
        unsafe {
            Ok(Fmi2Functions {
                get_types_platform: *library.get(b"fmi2GetTypesPlatform\0")?,
                get_version: *library.get(b"fmi2GetVersion\0")?,
                instantiate: *library.get(b"fmi2Instantiate\0")?,
                free_instance: *library.get(b"fmi2FreeInstance\0")?,
                set_debug_logging: *library.get(b"fmi2SetDebugLogging\0")?,
                setup_experiment: *library.get(b"fmi2SetupExperiment\0")?,
                enter_initialization_mode: *library.get(b"fmi2EnterInitializationMode\0")?,
                exit_initialization_mode: *library.get(b"fmi2ExitInitializationMode\0")?,
                terminate: *library.get(b"fmi2Terminate\0")?,
                reset: *library.get(b"fmi2Reset\0")?,
                get_real: *library.get(b"fmi2GetReal\0")?,
                get_integer: *library.get(b"fmi2GetInteger\0")?,
                get_boolean: *library.get(b"fmi2GetBoolean\0")?,
                get_string: *library.get(b"fmi2GetString\0")?,
                set_real: *library.get(b"fmi2SetReal\0")?,
                set_integer: *library.get(b"fmi2SetInteger\0")?,
                set_boolean: *library.get(b"fmi2SetBoolean\0")?,
                set_string: *library.get(b"fmi2SetString\0")?,
                get_fmu_state: *library.get(b"fmi2GetFMUstate\0")?,
                set_fmu_state: *library.get(b"fmi2SetFMUstate\0")?,
                free_fmu_state: *library.get(b"fmi2FreeFMUstate\0")?,
                serialized_fmu_state_size: *library.get(b"fmi2SerializedFMUstateSize\0")?,
                serialize_fmu_state: *library.get(b"fmi2SerializeFMUstate\0")?,
                deserialize_fmu_state: *library.get(b"fmi2DeSerializeFMUstate\0")?,
                get_directional_derivative: *library.get(b"fmi2GetDirectionalDerivative\0")?,
                enter_event_mode: *library.get(b"fmi2EnterEventMode\0")?,
                new_discrete_states: *library.get(b"fmi2NewDiscreteStates\0")?,
                enter_continuous_time_mode: *library.get(b"fmi2EnterContinuousTimeMode\0")?,
                completed_integrator_step: *library.get(b"fmi2CompletedIntegratorStep\0")?,
                set_time: *library.get(b"fmi2SetTime\0")?,
                set_continuous_states: *library.get(b"fmi2SetContinuousStates\0")?,
                get_event_indicators: *library.get(b"fmi2GetEventIndicators\0")?,
                get_continuous_states: *library.get(b"fmi2GetContinuousStates\0")?,
                get_derivatives: *library.get(b"fmi2GetDerivatives\0")?,
                get_nominals_of_continuous_states: *library
                    .get(b"fmi2GetNominalsOfContinuousStates\0")?,
                set_real_input_derivatives: *library.get(b"fmi2SetRealInputDerivatives\0")?,
                get_real_output_derivatives: *library.get(b"fmi2GetRealOutputDerivatives\0")?,
                do_step: *library.get(b"fmi2DoStep\0")?,
                cancel_step: *library.get(b"fmi2CancelStep\0")?,
                get_status: *library.get(b"fmi2GetStatus\0")?,
                get_real_status: *library.get(b"fmi2GetRealStatus\0")?,
                get_integer_status: *library.get(b"fmi2GetIntegerStatus\0")?,
                get_boolean_status: *library.get(b"fmi2GetBooleanStatus\0")?,
                get_string_status: *library.get(b"fmi2GetStringStatus\0")?,
            })
        }
    }
}
