//! FMU states: `fmi2GetFMUstate`, `fmi2SetFMUstate`, `fmi2FreeFMUstate` and their
//! serialization.

use crate::fmu_state::{self, LayerSnapshot, SavedState};
use crate::instance::{CallResult, Failure, Instance, Interface, state_tag};
use crate::model::Fmi2Model;
use crate::state::{Function, State};
use crate::types::*;

use super::boundary::*;

fn snapshot<M: Fmi2Model>(inst: &Instance<M>) -> LayerSnapshot {
    LayerSnapshot {
        state: inst.state,
        time: inst.time,
        start_time: inst.start_time,
        stop_time: inst.stop_time,
        terminate_requested: inst.terminate_requested,
        model_exchange: inst.interface == Interface::ModelExchange,
    }
}

fn restore<M: Fmi2Model>(inst: &mut Instance<M>, model: M, layer: &LayerSnapshot) -> CallResult {
    let is_me = inst.interface == Interface::ModelExchange;
    if layer.model_exchange != is_me {
        return Err(Failure::error(
            "the FMU state was saved by an instance of the other interface (Model Exchange vs \
             Co-Simulation)",
        ));
    }
    let allowed_states: &[State] = if is_me {
        &[
            State::Instantiated,
            State::InitializationMode,
            State::EventMode,
            State::ContinuousTimeMode,
            State::Terminated,
        ]
    } else {
        &[
            State::Instantiated,
            State::InitializationMode,
            State::StepComplete,
            State::StepFailed,
            State::Terminated,
        ]
    };
    if !allowed_states.contains(&layer.state) {
        return Err(Failure::error(format!(
            "the FMU state holds state-machine state {}, which this interface cannot restore",
            layer.state.name()
        )));
    }
    inst.model = model;
    inst.model.set_interface(inst.interface);
    inst.state = layer.state;
    inst.time = layer.time;
    inst.start_time = layer.start_time;
    inst.stop_time = layer.stop_time;
    inst.terminate_requested = layer.terminate_requested;
    inst.poisoned = false;
    Ok(())
}

/// The saved state behind `state`, if it is one of this model type.
///
/// # Safety
/// `state` is null or a pointer made by this library's `fmi2GetFMUstate` /
/// `fmi2DeSerializeFMUstate` and not yet freed.
unsafe fn saved_state<'a, M: Fmi2Model>(
    inst: &Instance<M>,
    state: Fmi2FmuState,
) -> CallResult<&'a mut SavedState<M>> {
    if state.is_null() {
        return Err(Failure::error("FMUstate is NULL"));
    }
    if !inst.live_states.contains(&(state as usize)) {
        return Err(Failure::error(
            "FMUstate is not a live FMU state of this instance (freed, or from another instance)",
        ));
    }
    // SAFETY: the address is in `live_states`: a SavedState<M> from Box::into_raw that this
    // instance handed out and has not freed.
    let saved = unsafe { &mut *(state as *mut SavedState<M>) };
    if saved.tag != state_tag(M::INFO.model_identifier) {
        return Err(Failure::error("FMUstate is not an FMU state of this FMU"));
    }
    Ok(saved)
}

/// `fmi2GetFMUstate`: a null `*FMUstate` gets a new state, a non-null one is overwritten.
///
/// # Safety
/// `fmu_state` is null or valid for read and write; `*fmu_state` is null or a live state.
pub unsafe fn get_fmu_state<M: Fmi2Model>(
    c: Fmi2Component,
    fmu_state: *mut Fmi2FmuState,
) -> Fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        call::<M>(c, Function::GetFmuState, String::new, |inst| {
            let slot = out(fmu_state, "FMUstate")?;
            let layer = snapshot(inst);
            if slot.is_null() {
                let saved = SavedState {
                    tag: state_tag(M::INFO.model_identifier),
                    model: inst.model.clone(),
                    layer,
                    serialized: None,
                };
                *slot = Box::into_raw(Box::new(saved)) as Fmi2FmuState;
                inst.live_states.push(*slot as usize);
            } else {
                let saved = saved_state::<M>(inst, *slot)?;
                saved.model.clone_from(&inst.model);
                saved.layer = layer;
                saved.serialized = None;
            }
            Ok(Fmi2Status::Ok)
        })
    }
}

/// `fmi2SetFMUstate`.
///
/// # Safety
/// `fmu_state` is null or a live state.
pub unsafe fn set_fmu_state<M: Fmi2Model>(c: Fmi2Component, fmu_state: Fmi2FmuState) -> Fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        call::<M>(c, Function::SetFmuState, String::new, |inst| {
            let saved = saved_state::<M>(inst, fmu_state)?;
            let (model, layer) = (saved.model.clone(), saved.layer.clone());
            restore(inst, model, &layer)?;
            inst.log_event(&format!("FMU state restored at t = {:?}", inst.time));
            Ok(Fmi2Status::Ok)
        })
    }
}

/// `fmi2FreeFMUstate`: frees `*FMUstate` and sets it to null; a null `*FMUstate` is a no-op.
///
/// # Safety
/// `fmu_state` is null or valid for read and write; `*fmu_state` is null or a live state.
pub unsafe fn free_fmu_state<M: Fmi2Model>(
    c: Fmi2Component,
    fmu_state: *mut Fmi2FmuState,
) -> Fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        call::<M>(c, Function::FreeFmuState, String::new, |inst| {
            // "If a null pointer is provided, the call is ignored" (section 2.1.8).
            if fmu_state.is_null() {
                return Ok(Fmi2Status::Ok);
            }
            let slot = out(fmu_state, "FMUstate")?;
            if slot.is_null() {
                return Ok(Fmi2Status::Ok);
            }
            saved_state::<M>(inst, *slot)?;
            inst.live_states.retain(|&a| a != *slot as usize);
            // SAFETY: `saved_state` confirmed the pointer is a live SavedState<M> of this
            // instance from Box::into_raw; ownership goes back to a Box and the slot is cleared.
            let mut saved = Box::from_raw(*slot as *mut SavedState<M>);
            saved.tag = 0;
            drop(saved);
            *slot = std::ptr::null_mut();
            Ok(Fmi2Status::Ok)
        })
    }
}

fn serialized<'a, M: Fmi2Model>(
    inst: &Instance<M>,
    saved: &'a mut SavedState<M>,
) -> CallResult<&'a [u8]> {
    if saved.serialized.is_none() {
        let bytes = fmu_state::serialize(&saved.model, &saved.layer, inst.guid.as_str())
            .map_err(Failure::error)?;
        saved.serialized = Some(bytes);
    }
    Ok(saved.serialized.as_deref().unwrap_or(&[]))
}

/// `fmi2SerializedFMUstateSize`.
///
/// # Safety
/// `fmu_state` is null or a live state; `size` is null or writable.
pub unsafe fn serialized_fmu_state_size<M: Fmi2Model>(
    c: Fmi2Component,
    fmu_state: Fmi2FmuState,
    size: *mut usize,
) -> Fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        call::<M>(c, Function::SerializedFmuStateSize, String::new, |inst| {
            let size = out(size, "size")?;
            let saved = saved_state::<M>(inst, fmu_state)?;
            *size = serialized(inst, saved)?.len();
            Ok(Fmi2Status::Ok)
        })
    }
}

/// `fmi2SerializeFMUstate`: `size` must be at least `fmi2SerializedFMUstateSize`.
///
/// # Safety
/// `fmu_state` is null or a live state; `bytes` is null or holds `size` writable bytes.
pub unsafe fn serialize_fmu_state<M: Fmi2Model>(
    c: Fmi2Component,
    fmu_state: Fmi2FmuState,
    bytes: *mut Fmi2Byte,
    size: usize,
) -> Fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        call::<M>(
            c,
            Function::SerializeFmuState,
            || format!("size={size}"),
            |inst| {
                let saved = saved_state::<M>(inst, fmu_state)?;
                let data = serialized(inst, saved)?;
                if size < data.len() {
                    return Err(Failure::error(format!(
                        "buffer of {size} bytes is too small for the serialized state of {} bytes",
                        data.len()
                    )));
                }
                if bytes.is_null() {
                    return Err(Failure::error("argument serializedState is NULL"));
                }
                let buffer = slice_mut(bytes as *mut u8, data.len(), "serializedState")?;
                buffer.copy_from_slice(data);
                Ok(Fmi2Status::Ok)
            },
        )
    }
}

/// `fmi2DeSerializeFMUstate`: checks the buffer completely (see [`crate::fmu_state`]).
///
/// # Safety
/// `bytes` is null or holds `size` readable bytes; `fmu_state` is null or valid for read and
/// write, `*fmu_state` null or a live state.
pub unsafe fn deserialize_fmu_state<M: Fmi2Model>(
    c: Fmi2Component,
    bytes: *const Fmi2Byte,
    size: usize,
    fmu_state: *mut Fmi2FmuState,
) -> Fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        call::<M>(
            c,
            Function::DeSerializeFmuState,
            || format!("size={size}"),
            |inst| {
                let slot = out(fmu_state, "FMUstate")?;
                if bytes.is_null() {
                    return Err(Failure::error("argument serializedState is NULL"));
                }
                let data = slice(bytes as *const u8, size, "serializedState")?;
                let (model, layer) = fmu_state::deserialize::<M>(data, inst.guid.as_str())
                    .map_err(Failure::error)?;
                if layer.model_exchange != (inst.interface == Interface::ModelExchange) {
                    return Err(Failure::error(
                        "the serialized state belongs to the other interface (Model Exchange vs Co-Simulation)",
                    ));
                }
                if slot.is_null() {
                    let saved = SavedState {
                        tag: state_tag(M::INFO.model_identifier),
                        model,
                        layer,
                        serialized: Some(data.to_vec()),
                    };
                    *slot = Box::into_raw(Box::new(saved)) as Fmi2FmuState;
                    inst.live_states.push(*slot as usize);
                } else {
                    let saved = saved_state::<M>(inst, *slot)?;
                    saved.model = model;
                    saved.layer = layer;
                    saved.serialized = Some(data.to_vec());
                }
                Ok(Fmi2Status::Ok)
            },
        )
    }
}

/// `fmi2GetDirectionalDerivative`: not provided (`providesDirectionalDerivative="false"`).
///
/// # Safety
/// Standard pointer contract.
pub unsafe fn get_directional_derivative<M: Fmi2Model>(
    c: Fmi2Component,
    _v_unknown_ref: *const Fmi2ValueReference,
    _n_unknown: usize,
    _v_known_ref: *const Fmi2ValueReference,
    _n_known: usize,
    _dv_known: *const Fmi2Real,
    _dv_unknown: *mut Fmi2Real,
) -> Fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        call::<M>(c, Function::GetDirectionalDerivative, String::new, |_| {
            Err(Failure::error(
                "directional derivatives are not provided (providesDirectionalDerivative=\"false\")",
            ))
        })
    }
}
