//! The layer's tests, through the exported C functions of a first-order lag (tests/common).
#![allow(unsafe_code)]
// SAFETY (file-wide note): every unsafe block below calls an exported fmi2 function of the lag
// with pointers to live locals of the right length, or null pointers on purpose, which is what
// the function under test must cope with.

mod common;

use std::ptr::{null, null_mut};

use common::*;
use fmi2_export::state::{Function, State, allowed};
use fmi2_export::types::*;

const VR_U: u32 = Vr::U as u32;
const VR_Y: u32 = Vr::Y as u32;
const VR_T: u32 = Vr::T as u32;
const VR_X0: u32 = Vr::X0 as u32;
const VR_FAULT: u32 = Vr::Fault as u32;
const VR_FLAG: u32 = Vr::Flag as u32;

fn st(s: Fmi2Status) -> Fmi2Status {
    s
}

/// Drives a fresh instance of `fmu_type` into `target`; None if the state is unreachable for
/// that interface (or never entered by this layer).
fn instance_in(log: &Log, fmu_type: Fmi2TypeRaw, target: State) -> Option<Fmi2Component> {
    let cs = fmu_type == FMI2_CO_SIMULATION;
    let c = instantiate(log, fmu_type, true);
    assert!(!c.is_null());
    // SAFETY: see the file-wide note.
    unsafe {
        let init = |c| {
            assert_eq!(
                fmi2SetupExperiment(c, FMI2_FALSE, 0.0, 0.0, FMI2_FALSE, 0.0),
                Fmi2Status::Ok
            );
            assert_eq!(fmi2EnterInitializationMode(c), Fmi2Status::Ok);
        };
        let run = |c| {
            init(c);
            assert_eq!(fmi2ExitInitializationMode(c), Fmi2Status::Ok);
        };
        match target {
            State::Instantiated => {}
            State::InitializationMode => init(c),
            State::StepComplete if cs => run(c),
            State::EventMode if !cs => run(c),
            State::ContinuousTimeMode if !cs => {
                run(c);
                assert_eq!(fmi2EnterContinuousTimeMode(c), Fmi2Status::Ok);
            }
            State::StepFailed if cs => {
                run(c);
                let vr = [VR_FAULT];
                assert_eq!(
                    fmi2SetInteger(c, vr.as_ptr(), 1, [2].as_ptr()),
                    Fmi2Status::Ok
                );
                assert_eq!(fmi2DoStep(c, 0.0, 0.1, FMI2_TRUE), Fmi2Status::Discard);
            }
            State::Terminated => {
                run(c);
                assert_eq!(fmi2Terminate(c), Fmi2Status::Ok);
            }
            State::Error => {
                // An unknown value reference is an error and moves the instance to `error`.
                let mut v = [0.0];
                assert_eq!(
                    fmi2GetReal(c, [999].as_ptr(), 1, v.as_mut_ptr()),
                    Fmi2Status::Error
                );
            }
            _ => {
                fmi2FreeInstance(c);
                return None;
            }
        }
    }
    log.clear();
    Some(c)
}

/// Calls `f` on `c` with valid arguments (for the lag) and returns the status.
fn call_valid(f: Function, c: Fmi2Component) -> Fmi2Status {
    let vr_u = [VR_U];
    let vr_fault = [VR_FAULT];
    let vr_flag = [VR_FLAG];
    let mut real = [0.0f64];
    let mut int = [0i32];
    let mut boolean = [0i32];
    let mut state: Fmi2FmuState = null_mut();
    let mut size = 0usize;
    let mut info = Fmi2EventInfo::default();
    let mut b1 = 0;
    let mut b2 = 0;
    let mut status = Fmi2Status::Ok;
    // SAFETY: see the file-wide note.
    unsafe {
        match f {
            Function::SetDebugLogging => fmi2SetDebugLogging(c, FMI2_TRUE, 0, null()),
            Function::FreeInstance => {
                fmi2FreeInstance(c);
                Fmi2Status::Ok
            }
            Function::SetupExperiment => {
                fmi2SetupExperiment(c, FMI2_FALSE, 0.0, 0.0, FMI2_FALSE, 0.0)
            }
            Function::EnterInitializationMode => fmi2EnterInitializationMode(c),
            Function::ExitInitializationMode => fmi2ExitInitializationMode(c),
            Function::Terminate => fmi2Terminate(c),
            Function::Reset => fmi2Reset(c),
            Function::GetReal => fmi2GetReal(c, vr_u.as_ptr(), 1, real.as_mut_ptr()),
            Function::GetInteger => fmi2GetInteger(c, vr_fault.as_ptr(), 1, int.as_mut_ptr()),
            Function::GetBoolean => fmi2GetBoolean(c, vr_flag.as_ptr(), 1, boolean.as_mut_ptr()),
            Function::GetString => fmi2GetString(c, null(), 0, null_mut()),
            Function::SetReal => fmi2SetReal(c, vr_u.as_ptr(), 1, [0.25].as_ptr()),
            Function::SetInteger => fmi2SetInteger(c, vr_fault.as_ptr(), 1, [0].as_ptr()),
            Function::SetBoolean => {
                // `flag` is a fixed parameter: settable only before initialization ends, so in
                // the later states the set-rule (not the state machine) refuses it.
                fmi2SetBoolean(c, vr_flag.as_ptr(), 1, [1].as_ptr())
            }
            Function::SetString => fmi2SetString(c, null(), 0, null()),
            Function::GetFmuState => {
                let s = fmi2GetFMUstate(c, &mut state);
                if s == Fmi2Status::Ok {
                    fmi2FreeFMUstate(c, &mut state);
                }
                s
            }
            Function::SetFmuState
            | Function::SerializedFmuStateSize
            | Function::SerializeFmuState
            | Function::FreeFmuState
            | Function::DeSerializeFmuState => {
                // Needs a state: take one with the same rules, then exercise the function.
                let s = fmi2GetFMUstate(c, &mut state);
                if s != Fmi2Status::Ok {
                    return s;
                }
                let r = match f {
                    Function::SetFmuState => fmi2SetFMUstate(c, state),
                    Function::SerializedFmuStateSize => {
                        fmi2SerializedFMUstateSize(c, state, &mut size)
                    }
                    Function::SerializeFmuState => {
                        assert_eq!(
                            fmi2SerializedFMUstateSize(c, state, &mut size),
                            Fmi2Status::Ok
                        );
                        let mut buf = vec![0 as Fmi2Byte; size];
                        fmi2SerializeFMUstate(c, state, buf.as_mut_ptr(), size)
                    }
                    Function::DeSerializeFmuState => {
                        assert_eq!(
                            fmi2SerializedFMUstateSize(c, state, &mut size),
                            Fmi2Status::Ok
                        );
                        let mut buf = vec![0 as Fmi2Byte; size];
                        assert_eq!(
                            fmi2SerializeFMUstate(c, state, buf.as_mut_ptr(), size),
                            Fmi2Status::Ok
                        );
                        let mut other: Fmi2FmuState = null_mut();
                        let r = fmi2DeSerializeFMUstate(c, buf.as_ptr(), size, &mut other);
                        fmi2FreeFMUstate(c, &mut other);
                        r
                    }
                    _ => Fmi2Status::Ok,
                };
                let freed = fmi2FreeFMUstate(c, &mut state);
                if f == Function::FreeFmuState {
                    freed
                } else {
                    r
                }
            }
            Function::GetDirectionalDerivative => {
                fmi2GetDirectionalDerivative(c, null(), 0, null(), 0, null(), null_mut())
            }
            Function::EnterEventMode => fmi2EnterEventMode(c),
            Function::NewDiscreteStates => fmi2NewDiscreteStates(c, &mut info),
            Function::EnterContinuousTimeMode => fmi2EnterContinuousTimeMode(c),
            Function::CompletedIntegratorStep => {
                fmi2CompletedIntegratorStep(c, FMI2_TRUE, &mut b1, &mut b2)
            }
            Function::SetTime => fmi2SetTime(c, 0.0),
            Function::SetContinuousStates => fmi2SetContinuousStates(c, [0.5].as_ptr(), 1),
            Function::GetEventIndicators => fmi2GetEventIndicators(c, null_mut(), 0),
            Function::GetContinuousStates => fmi2GetContinuousStates(c, real.as_mut_ptr(), 1),
            Function::GetDerivatives => fmi2GetDerivatives(c, real.as_mut_ptr(), 1),
            Function::GetNominalsOfContinuousStates => {
                fmi2GetNominalsOfContinuousStates(c, real.as_mut_ptr(), 1)
            }
            Function::SetRealInputDerivatives => {
                fmi2SetRealInputDerivatives(c, vr_u.as_ptr(), 1, [1].as_ptr(), [0.0].as_ptr())
            }
            Function::GetRealOutputDerivatives => {
                fmi2GetRealOutputDerivatives(c, vr_u.as_ptr(), 1, [1].as_ptr(), real.as_mut_ptr())
            }
            Function::DoStep => fmi2DoStep(c, 0.0, 0.1, FMI2_TRUE),
            Function::CancelStep => fmi2CancelStep(c),
            Function::GetStatus => fmi2GetStatus(c, FMI2_DO_STEP_STATUS, &mut status),
            Function::GetRealStatus => {
                fmi2GetRealStatus(c, FMI2_LAST_SUCCESSFUL_TIME, real.as_mut_ptr())
            }
            Function::GetIntegerStatus => {
                fmi2GetIntegerStatus(c, FMI2_DO_STEP_STATUS, int.as_mut_ptr())
            }
            Function::GetBooleanStatus => {
                fmi2GetBooleanStatus(c, FMI2_TERMINATED, boolean.as_mut_ptr())
            }
            Function::GetStringStatus => fmi2GetStringStatus(
                c,
                FMI2_PENDING_STATUS,
                null_mut::<Fmi2String>().wrapping_add(0),
            ),
        }
    }
}

/// Every instance function in every reachable state of both interfaces: where the state
/// machine forbids the call, it returns fmi2Error and logs "not allowed in state"; where it
/// allows it, that message never appears (the call may still fail for its own reasons).
#[test]
fn every_function_in_every_state_follows_the_state_machine() {
    let states = [
        State::Instantiated,
        State::InitializationMode,
        State::EventMode,
        State::ContinuousTimeMode,
        State::StepComplete,
        State::StepFailed,
        State::Terminated,
        State::Error,
    ];
    let mut forbidden_checked = 0;
    let mut allowed_checked = 0;
    for fmu_type in [FMI2_CO_SIMULATION, FMI2_MODEL_EXCHANGE] {
        for &state in &states {
            for &f in Function::ALL {
                let log = Log::default();
                let Some(c) = instance_in(&log, fmu_type, state) else {
                    continue;
                };
                let is_me = fmu_type == FMI2_MODEL_EXCHANGE;
                let wrong_interface =
                    (f.is_model_exchange_only() && !is_me) || (f.is_co_simulation_only() && is_me);
                let status = call_valid(f, c);
                let refused = logged(&log, "not allowed in state");
                if !state.is_in(allowed(f)) {
                    assert_eq!(
                        status,
                        Fmi2Status::Error,
                        "{} in {} ({fmu_type})",
                        f.c_name(),
                        state.name()
                    );
                    assert!(
                        refused,
                        "{} in {}: no state-machine message, log {:?}",
                        f.c_name(),
                        state.name(),
                        log.entries()
                    );
                    forbidden_checked += 1;
                } else {
                    assert!(
                        !refused,
                        "{} in {} refused wrongly: {:?}",
                        f.c_name(),
                        state.name(),
                        log.entries()
                    );
                    if wrong_interface {
                        assert_eq!(status, Fmi2Status::Error);
                        assert!(logged(&log, "function, this instance is"), "{}", f.c_name());
                    }
                    allowed_checked += 1;
                }
                if f != Function::FreeInstance {
                    // SAFETY: see the file-wide note.
                    unsafe { fmi2FreeInstance(c) };
                }
            }
        }
    }
    eprintln!(
        "state machine: {forbidden_checked} forbidden and {allowed_checked} allowed (state, function) calls checked"
    );
    assert!(forbidden_checked > 150, "{forbidden_checked}");
    assert!(allowed_checked > 100, "{allowed_checked}");
}

/// The normal sequences succeed in both interfaces and give the lag's exact response.
#[test]
fn co_simulation_and_model_exchange_run() {
    let log = Log::default();
    let c = instance_in(&log, FMI2_CO_SIMULATION, State::StepComplete).unwrap();
    // SAFETY: see the file-wide note.
    unsafe {
        assert_eq!(
            fmi2SetReal(c, [VR_U].as_ptr(), 1, [2.0].as_ptr()),
            Fmi2Status::Ok
        );
        let mut t = 0.0;
        for _ in 0..10 {
            assert_eq!(fmi2DoStep(c, t, 0.1, FMI2_TRUE), Fmi2Status::Ok);
            t += 0.1;
        }
        let mut y = [0.0];
        assert_eq!(
            fmi2GetReal(c, [VR_Y].as_ptr(), 1, y.as_mut_ptr()),
            Fmi2Status::Ok
        );
        let exact = 2.0 + (1.0 - 2.0) * (-1.0f64 / 0.5).exp();
        assert!((y[0] - exact).abs() < 1e-12, "{} vs {exact}", y[0]);
        let mut last = 0.0;
        assert_eq!(
            fmi2GetRealStatus(c, FMI2_LAST_SUCCESSFUL_TIME, &mut last),
            Fmi2Status::Ok
        );
        assert!((last - 1.0).abs() < 1e-12);
        assert_eq!(fmi2Terminate(c), Fmi2Status::Ok);
        fmi2FreeInstance(c);
    }
    let c = instance_in(&log, FMI2_MODEL_EXCHANGE, State::EventMode).unwrap();
    // SAFETY: see the file-wide note.
    unsafe {
        let mut info = Fmi2EventInfo::default();
        assert_eq!(fmi2NewDiscreteStates(c, &mut info), Fmi2Status::Ok);
        assert_eq!(info.new_discrete_states_needed, FMI2_FALSE);
        assert_eq!(fmi2EnterContinuousTimeMode(c), Fmi2Status::Ok);
        let mut x = [0.0];
        let mut dx = [0.0];
        assert_eq!(
            fmi2GetContinuousStates(c, x.as_mut_ptr(), 1),
            Fmi2Status::Ok
        );
        assert_eq!(x[0], 1.0);
        assert_eq!(
            fmi2SetReal(c, [VR_U].as_ptr(), 1, [2.0].as_ptr()),
            Fmi2Status::Ok
        );
        assert_eq!(fmi2GetDerivatives(c, dx.as_mut_ptr(), 1), Fmi2Status::Ok);
        assert_eq!(dx[0], 2.0);
        // Wrong count.
        assert_eq!(fmi2GetDerivatives(c, dx.as_mut_ptr(), 2), Fmi2Status::Error);
        assert!(logged(&log, "nx is 2, this model has 1 continuous states"));
        fmi2FreeInstance(c);
    }
}

#[test]
fn null_pointers_unknown_references_and_bad_values_are_errors_with_messages() {
    // SAFETY: see the file-wide note.
    unsafe {
        // Null instance: error, no crash.
        assert_eq!(fmi2DoStep(null_mut(), 0.0, 0.1, 0), Fmi2Status::Error);
        assert_eq!(
            fmi2GetReal(null_mut(), null(), 0, null_mut()),
            Fmi2Status::Error
        );
        fmi2FreeInstance(null_mut());
        // A pointer that is no instance of ours.
        let mut not_an_instance = [0u64; 64];
        assert_eq!(
            fmi2Terminate(not_an_instance.as_mut_ptr() as Fmi2Component),
            Fmi2Status::Error
        );

        type Case = (&'static str, fn(Fmi2Component) -> Fmi2Status);
        let cases: &[Case] = &[
            ("argument vr is NULL", |c| {
                fmi2GetReal(c, null(), 1, [0.0].as_mut_ptr())
            }),
            ("argument value is NULL", |c| {
                fmi2GetReal(c, [VR_U].as_ptr(), 1, null_mut())
            }),
            ("argument value is NULL", |c| {
                fmi2SetReal(c, [VR_U].as_ptr(), 1, null())
            }),
            ("unknown value reference 77", |c| {
                fmi2GetReal(c, [77].as_ptr(), 1, [0.0].as_mut_ptr())
            }),
            ("is of type Integer, not Real", |c| {
                fmi2GetReal(c, [VR_FAULT].as_ptr(), 1, [0.0].as_mut_ptr())
            }),
            ("is of type Real, not Boolean", |c| {
                fmi2SetBoolean(c, [VR_U].as_ptr(), 1, [1].as_ptr())
            }),
            ("is of type Real, not String", |c| {
                fmi2GetString(c, [VR_U].as_ptr(), 1, [null()].as_mut_ptr())
            }),
            ("variable \"u\": value NaN is not finite", |c| {
                fmi2SetReal(c, [VR_U].as_ptr(), 1, [f64::NAN].as_ptr())
            }),
            ("variable \"u\": value inf is not finite", |c| {
                fmi2SetReal(c, [VR_U].as_ptr(), 1, [f64::INFINITY].as_ptr())
            }),
            // the message names the first value that is not finite, wherever it is in the list
            ("variable \"T\": value -inf is not finite", |c| {
                fmi2SetReal(
                    c,
                    [VR_U, VR_T, VR_U].as_ptr(),
                    3,
                    [1.0, f64::NEG_INFINITY, f64::NAN].as_ptr(),
                )
            }),
            ("variable \"T\": T must be positive", |c| {
                fmi2SetReal(c, [VR_T].as_ptr(), 1, [-1.0].as_ptr())
            }),
            (
                "variable \"x0\" (causality parameter, variability fixed) cannot be set in state stepComplete",
                |c| fmi2SetReal(c, [VR_X0].as_ptr(), 1, [3.0].as_ptr()),
            ),
            ("is not the current time", |c| fmi2DoStep(c, 0.5, 0.1, 0)),
            (
                "communicationStepSize -0.1 must be finite and positive",
                |c| fmi2DoStep(c, 0.0, -0.1, 0),
            ),
            (
                "communicationStepSize NaN must be finite and positive",
                |c| fmi2DoStep(c, 0.0, f64::NAN, 0),
            ),
            ("currentCommunicationPoint inf is not finite", |c| {
                fmi2DoStep(c, f64::INFINITY, 1e-3, 0)
            }),
            ("argument FMUstate is NULL", |c| {
                fmi2GetFMUstate(c, null_mut())
            }),
            ("FMUstate is NULL", |c| fmi2SetFMUstate(c, null_mut())),
            ("argument size is NULL", |c| {
                fmi2SerializedFMUstateSize(c, null_mut(), null_mut())
            }),
            ("unknown log category \"logNonsense\"", |c| {
                fmi2SetDebugLogging(c, 1, 1, [c"logNonsense".as_ptr()].as_ptr())
            }),
            ("categories[0] is NULL", |c| {
                fmi2SetDebugLogging(c, 1, 1, [null()].as_ptr())
            }),
            ("argument categories is NULL", |c| {
                fmi2SetDebugLogging(c, 1, 2, null())
            }),
            ("directional derivatives are not provided", |c| {
                fmi2GetDirectionalDerivative(c, null(), 0, null(), 0, null(), null_mut())
            }),
            ("argument value is NULL", |c| {
                fmi2GetBooleanStatus(c, FMI2_TERMINATED, null_mut())
            }),
            ("variable \"y\": value NaN is not finite", |c| {
                fmi2SetInteger(c, [VR_FAULT].as_ptr(), 1, [3].as_ptr());
                fmi2GetReal(c, [VR_Y].as_ptr(), 1, [0.0].as_mut_ptr())
            }),
            ("forced error", |c| {
                fmi2SetInteger(c, [VR_FAULT].as_ptr(), 1, [4].as_ptr());
                fmi2DoStep(c, 0.0, 0.1, 0)
            }),
        ];
        for (needle, f) in cases {
            let log = Log::default();
            let c = instance_in(&log, FMI2_CO_SIMULATION, State::StepComplete).unwrap();
            assert_eq!(st(f(c)), Fmi2Status::Error, "{needle}");
            assert!(
                logged(&log, needle),
                "expected {needle:?}, log {:?}",
                log.entries()
            );
            // After an error the instance is in the error state: stepping is refused ...
            assert_eq!(fmi2DoStep(c, 0.0, 0.1, 0), Fmi2Status::Error);
            // ... but reset brings it back.
            assert_eq!(fmi2Reset(c), Fmi2Status::Ok);
            assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), Fmi2Status::Ok);
            fmi2FreeInstance(c);
        }
        // Zero-length arrays with null pointers are fine.
        let log = Log::default();
        let c = instance_in(&log, FMI2_CO_SIMULATION, State::StepComplete).unwrap();
        assert_eq!(fmi2GetReal(c, null(), 0, null_mut()), Fmi2Status::Ok);
        assert_eq!(fmi2SetReal(c, null(), 0, null()), Fmi2Status::Ok);
        fmi2FreeInstance(c);
    }
}

#[test]
fn instantiate_rejects_wrong_guid_type_and_null_arguments() {
    let log = Log::default();
    let cb = callbacks(&log);
    let good = guid();
    // SAFETY: see the file-wide note.
    unsafe {
        let c = fmi2Instantiate(
            c"x".as_ptr(),
            FMI2_CO_SIMULATION,
            c"{00000000-0000-0000-0000-000000000000}".as_ptr(),
            null(),
            &cb,
            0,
            0,
        );
        assert!(c.is_null());
        assert!(logged(&log, "does not match this FMU's GUID"));
        let c = fmi2Instantiate(c"x".as_ptr(), 7, good.as_ptr(), null(), &cb, 0, 0);
        assert!(c.is_null());
        assert!(logged(&log, "fmuType 7 is neither"));
        let c = fmi2Instantiate(null(), FMI2_CO_SIMULATION, good.as_ptr(), null(), &cb, 0, 0);
        assert!(c.is_null());
        assert!(logged(&log, "instanceName is NULL"));
        let c = fmi2Instantiate(c"x".as_ptr(), FMI2_CO_SIMULATION, null(), null(), &cb, 0, 0);
        assert!(c.is_null());
        assert!(logged(&log, "fmuGUID is NULL"));
        let c = fmi2Instantiate(
            c"x".as_ptr(),
            FMI2_CO_SIMULATION,
            good.as_ptr(),
            null(),
            null(),
            0,
            0,
        );
        assert!(c.is_null());
        // A NULL resource location and a NULL logger are accepted.
        let mut quiet = cb;
        quiet.logger = None;
        let c = fmi2Instantiate(
            c"x".as_ptr(),
            FMI2_CO_SIMULATION,
            good.as_ptr(),
            null(),
            &quiet,
            0,
            1,
        );
        assert!(!c.is_null());
        assert_eq!(
            fmi2GetReal(c, [999].as_ptr(), 1, [0.0].as_mut_ptr()),
            Fmi2Status::Error
        );
        fmi2FreeInstance(c);
    }
}

#[test]
fn logging_categories_are_honoured() {
    let log = Log::default();
    let c = instantiate(&log, FMI2_CO_SIMULATION, false);
    // SAFETY: see the file-wide note.
    unsafe {
        fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0);
        fmi2EnterInitializationMode(c);
        assert!(
            !logged(&log, "entered initialization mode"),
            "logEvents is off"
        );
        assert_eq!(
            fmi2SetDebugLogging(c, FMI2_TRUE, 1, [c"logEvents".as_ptr()].as_ptr()),
            Fmi2Status::Ok
        );
        fmi2ExitInitializationMode(c);
        assert!(logged(&log, "initialized, now in state stepComplete"));
        assert!(log.entries().iter().all(|(_, cat, _)| cat == "logEvents"));
        // logCalls traces every call with its arguments.
        assert_eq!(
            fmi2SetDebugLogging(c, FMI2_TRUE, 1, [c"logCalls".as_ptr()].as_ptr()),
            Fmi2Status::Ok
        );
        fmi2DoStep(c, 0.0, 0.25, 0);
        assert!(logged(&log, "fmi2DoStep(t=0.0, h=0.25)"));
        // Errors are reported with loggingOn = false ...
        assert_eq!(
            fmi2SetDebugLogging(c, FMI2_FALSE, 0, null()),
            Fmi2Status::Ok
        );
        log.clear();
        fmi2GetReal(c, [1234].as_ptr(), 1, [0.0].as_mut_ptr());
        let entries = log.entries();
        assert_eq!(entries.len(), 1);
        assert_eq!(entries[0].0, Fmi2Status::Error);
        assert_eq!(entries[0].1, "logStatusError");
        // ... unless the category itself is switched off.
        fmi2Reset(c);
        assert_eq!(
            fmi2SetDebugLogging(c, FMI2_FALSE, 1, [c"logStatusError".as_ptr()].as_ptr()),
            Fmi2Status::Ok
        );
        log.clear();
        fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0);
        fmi2EnterInitializationMode(c);
        fmi2GetReal(c, [1234].as_ptr(), 1, [0.0].as_mut_ptr());
        assert!(log.entries().is_empty());
        fmi2FreeInstance(c);
    }
}

#[test]
fn a_panic_in_the_model_becomes_an_error_and_poisons_until_reset() {
    let log = Log::default();
    let c = instance_in(&log, FMI2_CO_SIMULATION, State::StepComplete).unwrap();
    // SAFETY: see the file-wide note.
    unsafe {
        assert_eq!(
            fmi2SetInteger(c, [VR_FAULT].as_ptr(), 1, [1].as_ptr()),
            Fmi2Status::Ok
        );
        assert_eq!(fmi2DoStep(c, 0.0, 0.1, 0), Fmi2Status::Error);
        assert!(logged(
            &log,
            "internal error (panic): forced panic in doStep"
        ));
        assert_eq!(
            fmi2GetReal(c, [VR_Y].as_ptr(), 1, [0.0].as_mut_ptr()),
            Fmi2Status::Error
        );
        assert!(logged(&log, "poisoned"));
        assert_eq!(fmi2Reset(c), Fmi2Status::Ok);
        assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), Fmi2Status::Ok);
        assert_eq!(fmi2EnterInitializationMode(c), Fmi2Status::Ok);
        assert_eq!(fmi2ExitInitializationMode(c), Fmi2Status::Ok);
        assert_eq!(fmi2DoStep(c, 0.0, 0.1, 0), Fmi2Status::Ok);
        fmi2FreeInstance(c);
    }
}

#[test]
fn discard_moves_to_step_failed_and_reports_terminated() {
    let log = Log::default();
    let c = instance_in(&log, FMI2_CO_SIMULATION, State::StepFailed).unwrap();
    // SAFETY: see the file-wide note.
    unsafe {
        let mut terminated = 0;
        assert_eq!(
            fmi2GetBooleanStatus(c, FMI2_TERMINATED, &mut terminated),
            Fmi2Status::Ok
        );
        assert_eq!(terminated, FMI2_TRUE);
        let mut y = [0.0];
        assert_eq!(
            fmi2GetReal(c, [VR_Y].as_ptr(), 1, y.as_mut_ptr()),
            Fmi2Status::Ok
        );
        assert_eq!(fmi2DoStep(c, 0.0, 0.1, 0), Fmi2Status::Error);
        fmi2FreeInstance(c);
    }
}

fn run_steps(c: Fmi2Component, t0: f64, n: usize, u: impl Fn(usize) -> f64) -> Vec<f64> {
    let mut out = Vec::new();
    let mut t = t0;
    for k in 0..n {
        // SAFETY: see the file-wide note.
        unsafe {
            assert_eq!(
                fmi2SetReal(c, [VR_U].as_ptr(), 1, [u(k)].as_ptr()),
                Fmi2Status::Ok
            );
            assert_eq!(fmi2DoStep(c, t, 0.01, 0), Fmi2Status::Ok);
            let mut y = [0.0];
            assert_eq!(
                fmi2GetReal(c, [VR_Y].as_ptr(), 1, y.as_mut_ptr()),
                Fmi2Status::Ok
            );
            out.push(y[0]);
        }
        t += 0.01;
    }
    out
}

#[test]
fn fmu_state_get_set_and_serialize_round_trip_exactly() {
    let log = Log::default();
    let c = instance_in(&log, FMI2_CO_SIMULATION, State::StepComplete).unwrap();
    let u = |k: usize| (k as f64 * 0.37).sin();
    run_steps(c, 0.0, 20, u);
    let mut state: Fmi2FmuState = null_mut();
    // SAFETY: see the file-wide note.
    unsafe {
        assert_eq!(fmi2GetFMUstate(c, &mut state), Fmi2Status::Ok);
        let first = run_steps(c, 0.2, 30, u);
        // Restore the saved state: the same inputs give bit-identical outputs.
        assert_eq!(fmi2SetFMUstate(c, state), Fmi2Status::Ok);
        let again = run_steps(c, 0.2, 30, u);
        assert_eq!(first, again);
        // Overwriting an existing state object in place.
        assert_eq!(fmi2GetFMUstate(c, &mut state), Fmi2Status::Ok);
        // Serialize, deserialize into a new object, restore in a second instance.
        let mut size = 0;
        assert_eq!(fmi2SetFMUstate(c, state), Fmi2Status::Ok);
        assert_eq!(fmi2GetFMUstate(c, &mut state), Fmi2Status::Ok);
        assert_eq!(
            fmi2SerializedFMUstateSize(c, state, &mut size),
            Fmi2Status::Ok
        );
        let mut bytes = vec![0 as Fmi2Byte; size];
        assert_eq!(
            fmi2SerializeFMUstate(c, state, bytes.as_mut_ptr(), size - 1),
            Fmi2Status::Error
        );
        assert!(logged(&log, "too small"));
        fmi2Reset(c);
        fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0);
        assert_eq!(
            fmi2SerializeFMUstate(c, state, bytes.as_mut_ptr(), size),
            Fmi2Status::Ok
        );
        let reference = run_steps_from_state(c, &log, state, u);
        let other_log = Log::default();
        let d = instance_in(&other_log, FMI2_CO_SIMULATION, State::Instantiated).unwrap();
        let mut restored: Fmi2FmuState = null_mut();
        assert_eq!(
            fmi2DeSerializeFMUstate(d, bytes.as_ptr(), size, &mut restored),
            Fmi2Status::Ok
        );
        let from_bytes = run_steps_from_state(d, &other_log, restored, u);
        assert_eq!(reference, from_bytes);
        assert_eq!(fmi2FreeFMUstate(d, &mut restored), Fmi2Status::Ok);
        assert!(restored.is_null());

        // Corruption: every single-byte change and every truncation is an error, never UB.
        for i in 0..size {
            let mut bad = bytes.clone();
            bad[i] = bad[i].wrapping_add(1);
            let mut s: Fmi2FmuState = null_mut();
            let e = Log::default();
            let d = instance_in(&e, FMI2_CO_SIMULATION, State::Instantiated).unwrap();
            assert_eq!(
                fmi2DeSerializeFMUstate(d, bad.as_ptr(), size, &mut s),
                Fmi2Status::Error,
                "byte {i}"
            );
            assert!(s.is_null());
            fmi2FreeInstance(d);
        }
        for n in [0, 1, 8, 13, size / 2, size - 1] {
            let e = Log::default();
            let d = instance_in(&e, FMI2_CO_SIMULATION, State::Instantiated).unwrap();
            let mut s: Fmi2FmuState = null_mut();
            assert_eq!(
                fmi2DeSerializeFMUstate(d, bytes.as_ptr(), n, &mut s),
                Fmi2Status::Error,
                "length {n}"
            );
            assert!(!last(&e).is_empty());
            fmi2FreeInstance(d);
        }
        // A state of the other interface is refused.
        let e = Log::default();
        let me = instance_in(&e, FMI2_MODEL_EXCHANGE, State::Instantiated).unwrap();
        let mut s: Fmi2FmuState = null_mut();
        assert_eq!(
            fmi2DeSerializeFMUstate(me, bytes.as_ptr(), size, &mut s),
            Fmi2Status::Error
        );
        assert!(logged(&e, "other interface"));
        fmi2FreeInstance(me);

        assert_eq!(fmi2FreeFMUstate(c, &mut state), Fmi2Status::Ok);
        fmi2FreeInstance(c);
        fmi2FreeInstance(d);
    }
}

fn run_steps_from_state(
    c: Fmi2Component,
    log: &Log,
    state: Fmi2FmuState,
    u: impl Fn(usize) -> f64,
) -> Vec<f64> {
    // SAFETY: see the file-wide note.
    unsafe {
        assert_eq!(
            fmi2SetFMUstate(c, state),
            Fmi2Status::Ok,
            "{:?}",
            log.entries()
        );
    }
    // The state was saved at t = 0.5 (after 20 + 30 steps of 0.01).
    run_steps(c, 0.5, 25, u)
}

#[test]
fn two_instances_on_two_threads_match_sequential_runs() {
    fn run(input_phase: f64) -> Vec<f64> {
        let log = Log::default();
        let c = instance_in(&log, FMI2_CO_SIMULATION, State::StepComplete).unwrap();
        let out = run_steps(c, 0.0, 2000, |k| (k as f64 * 0.01 + input_phase).sin());
        // SAFETY: see the file-wide note.
        unsafe { fmi2FreeInstance(c) };
        out
    }
    let sequential = (run(0.0), run(1.0));
    let a = std::thread::spawn(|| run(0.0));
    let b = std::thread::spawn(|| run(1.0));
    let parallel = (a.join().unwrap(), b.join().unwrap());
    assert_eq!(sequential, parallel);
    assert_ne!(sequential.0, sequential.1);
    // Two instances interleaved on one thread do not disturb each other either.
    let log = Log::default();
    let c1 = instance_in(&log, FMI2_CO_SIMULATION, State::StepComplete).unwrap();
    let c2 = instance_in(&log, FMI2_CO_SIMULATION, State::StepComplete).unwrap();
    let mut y1 = Vec::new();
    for k in 0..2000 {
        let a = run_steps_at(c1, k, (k as f64 * 0.01).sin());
        let _ = run_steps_at(c2, k, 5.0);
        y1.push(a);
    }
    assert_eq!(y1, sequential.0);
    // SAFETY: see the file-wide note.
    unsafe {
        fmi2FreeInstance(c1);
        fmi2FreeInstance(c2);
    }
}

fn run_steps_at(c: Fmi2Component, k: usize, u: f64) -> f64 {
    let t = {
        let mut t = 0.0;
        for _ in 0..k {
            t += 0.01;
        }
        t
    };
    // SAFETY: see the file-wide note.
    unsafe {
        assert_eq!(
            fmi2SetReal(c, [VR_U].as_ptr(), 1, [u].as_ptr()),
            Fmi2Status::Ok
        );
        assert_eq!(fmi2DoStep(c, t, 0.01, 0), Fmi2Status::Ok);
        let mut y = [0.0];
        fmi2GetReal(c, [VR_Y].as_ptr(), 1, y.as_mut_ptr());
        y[0]
    }
}

#[test]
fn version_and_platform() {
    // SAFETY: the returned pointers are static C strings.
    unsafe {
        assert_eq!(
            std::ffi::CStr::from_ptr(fmi2GetVersion()).to_str().unwrap(),
            "2.0"
        );
        assert_eq!(
            std::ffi::CStr::from_ptr(fmi2GetTypesPlatform())
                .to_str()
                .unwrap(),
            "default"
        );
    }
}

#[test]
fn model_description_of_the_lag_is_sound() {
    assert_eq!(fmi2_export::xml::check::<Lag>(), Vec::<String>::new());
    let xml = fmi2_export::xml::render::<Lag>();
    assert!(
        xml.contains("<Unknown index=\"4\" dependencies=\"1 3\"/>"),
        "{xml}"
    );
    assert!(xml.contains("derivative=\"3\""));
    let guid = fmi2_export::xml::guid::<Lag>();
    assert!(xml.contains(&format!("guid=\"{guid}\"")), "{xml}");
    // The GUID follows the interface: the remembered value is the rendered one.
    assert_eq!(guid, fmi2_export::xml::guid::<Lag>());
    assert_eq!(guid.as_str().len(), 38);
    assert!(guid.as_str().starts_with('{') && guid.as_str().ends_with('}'));
    fmi2_export::testing::check_start_values::<Lag>().unwrap();
}

#[test]
fn unavailable_statuses_are_discards_and_change_nothing() {
    let log = Log::default();
    let c = instance_in(&log, FMI2_CO_SIMULATION, State::StepComplete).unwrap();
    // SAFETY: see the file-wide note.
    unsafe {
        let mut status = Fmi2Status::Ok;
        assert_eq!(
            fmi2GetStatus(c, FMI2_DO_STEP_STATUS, &mut status),
            Fmi2Status::Discard
        );
        assert!(logged(&log, "no step is ever pending"));
        assert_eq!(
            fmi2GetRealStatus(c, FMI2_TERMINATED, &mut 0.0),
            Fmi2Status::Discard
        );
        assert_eq!(
            fmi2GetIntegerStatus(c, FMI2_DO_STEP_STATUS, &mut 0),
            Fmi2Status::Discard
        );
        // The instance is still usable.
        assert_eq!(fmi2DoStep(c, 0.0, 0.1, 0), Fmi2Status::Ok);
        // A bad tolerance is only a warning.
        fmi2Reset(c);
        assert_eq!(
            fmi2SetupExperiment(c, 1, -1.0, 0.0, 0, 0.0),
            Fmi2Status::Warning
        );
        assert!(logged(&log, "tolerance -1 is not positive"));
        assert_eq!(fmi2EnterInitializationMode(c), Fmi2Status::Ok);
        fmi2FreeInstance(c);
    }
}

#[test]
fn fmu_states_belong_to_their_instance_and_die_with_it() {
    let log = Log::default();
    let c = instance_in(&log, FMI2_CO_SIMULATION, State::StepComplete).unwrap();
    let d = instance_in(&log, FMI2_CO_SIMULATION, State::StepComplete).unwrap();
    // SAFETY: see the file-wide note; the stale state pointer is only compared with the
    // instance's list of live states, never dereferenced.
    unsafe {
        let mut state: Fmi2FmuState = null_mut();
        assert_eq!(fmi2GetFMUstate(c, &mut state), Fmi2Status::Ok);
        // Another instance does not accept it.
        assert_eq!(fmi2SetFMUstate(d, state), Fmi2Status::Error);
        assert!(logged(&log, "not a live FMU state of this instance"));
        // Freed, its stale copy is refused; a NULL argument is ignored.
        let stale = state;
        assert_eq!(fmi2FreeFMUstate(c, &mut state), Fmi2Status::Ok);
        assert!(state.is_null());
        assert_eq!(fmi2FreeFMUstate(c, null_mut()), Fmi2Status::Ok);
        assert_eq!(fmi2SetFMUstate(c, stale), Fmi2Status::Error);
        // States still outstanding are freed with their instance.
        let mut a: Fmi2FmuState = null_mut();
        let mut b: Fmi2FmuState = null_mut();
        assert_eq!(fmi2Reset(c), Fmi2Status::Ok);
        assert_eq!(fmi2GetFMUstate(c, &mut a), Fmi2Status::Ok);
        assert_eq!(fmi2GetFMUstate(c, &mut b), Fmi2Status::Ok);
        fmi2FreeInstance(c);
        fmi2FreeInstance(d);
    }
}

#[test]
fn messages_with_percent_signs_arrive_unchanged() {
    let log = Log::default();
    let c = instance_in(&log, FMI2_CO_SIMULATION, State::StepComplete).unwrap();
    // SAFETY: see the file-wide note.
    unsafe {
        assert_eq!(
            fmi2SetDebugLogging(c, 1, 1, [c"logNo%sSuch%d".as_ptr()].as_ptr()),
            Fmi2Status::Error
        );
        assert!(
            logged(&log, "unknown log category \"logNo%sSuch%d\""),
            "{:?}",
            log.entries()
        );
        fmi2FreeInstance(c);
    }
}

/// A step whose end overflows, or does not advance the time, is an error: the instance's time
/// (fmi2LastSuccessfulTime) stays finite and moving (found by the controller's fuzz target:
/// doStep(1e308, 1e308) had made the time inf with fmi2OK).
#[test]
fn a_step_whose_end_overflows_or_does_not_advance_is_an_error() {
    // SAFETY: see the file-wide note.
    unsafe {
        for (h, needle) in [
            (f64::MAX, "the step's end t + h = "),
            (1.0, "is below the resolution of the time"),
        ] {
            let log = Log::default();
            let c = instance_in(&log, FMI2_CO_SIMULATION, State::StepComplete).unwrap();
            let mut t = 0.0;
            assert_eq!(
                fmi2GetRealStatus(c, FMI2_LAST_SUCCESSFUL_TIME, &mut t),
                Fmi2Status::Ok
            );
            let big = 1e300;
            assert_eq!(
                st(fmi2DoStep(c, t, big - t, 0)),
                Fmi2Status::Ok,
                "{:?}",
                log.entries()
            );
            assert_eq!(
                fmi2GetRealStatus(c, FMI2_LAST_SUCCESSFUL_TIME, &mut t),
                Fmi2Status::Ok
            );
            assert_eq!(t, big);
            assert_eq!(st(fmi2DoStep(c, t, h, 0)), Fmi2Status::Error, "{needle}");
            assert!(
                logged(&log, needle),
                "expected {needle:?}, log {:?}",
                log.entries()
            );
            assert_eq!(
                fmi2GetRealStatus(c, FMI2_LAST_SUCCESSFUL_TIME, &mut t),
                Fmi2Status::Ok
            );
            assert_eq!(t, big, "the time stays where it was");
            fmi2FreeInstance(c);
        }
    }
}
