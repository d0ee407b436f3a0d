//! The FMU's spelling of the controller parameters: Integer codes and variable names.

use fmi2_export::testing::InProcess;
use fmi2_export::types::Fmi2Status;
use it2_fuzzy::{ControllerMode, ControllerParams, Param, SampledController, TypeReducer};
use it2flc_controller::Controller;
use it2flc_controller::params::{
    mode_code, mode_from_code, param_error_message, type_reducer_code, type_reducer_from_code,
    variable_name,
};
use it2flc_controller::vars::Vr;

#[test]
fn codes_round_trip() {
    for (code, reducer) in TypeReducer::ALL.into_iter().enumerate() {
        let code = i32::try_from(code).unwrap();
        assert_eq!(type_reducer_code(reducer), code);
        assert_eq!(type_reducer_from_code(code).unwrap(), reducer);
    }
    for mode in [ControllerMode::FuzzyPid, ControllerMode::Pid] {
        assert_eq!(mode_from_code(mode_code(mode)).unwrap(), mode);
    }
    assert_eq!(mode_code(ControllerMode::default()), 0);
    assert_eq!(type_reducer_code(TypeReducer::default()), 0);
    for code in [-1, 4] {
        let e = type_reducer_from_code(code).unwrap_err().to_string();
        assert!(
            e.contains("type_reducer") && e.contains(&code.to_string()),
            "{e}"
        );
    }
    let e = mode_from_code(2).unwrap_err().to_string();
    assert!(e.contains("mode = 2"), "{e}");
}

#[test]
fn unknown_codes_are_errors_naming_the_variable_and_the_code() {
    for (v, code, name) in [
        (Vr::Mode, 2, "mode"),
        (Vr::TypeReducer, 4, "type_reducer"),
        (Vr::TypeReducer, -1, "type_reducer"),
    ] {
        let mut fmu = InProcess::<Controller>::instantiate(true, false).unwrap();
        assert_eq!(fmu.set_integer(&[v as u32], &[code]), Fmi2Status::Error);
        let msg = fmu.last_message();
        assert!(
            msg.contains(&format!("\"{name}\"")) && msg.contains(&format!("{name} = {code}")),
            "{msg}"
        );
    }
    // a valid code is read back
    let mut fmu = InProcess::<Controller>::instantiate(true, false).unwrap();
    assert_eq!(
        fmu.set_integer(&[Vr::TypeReducer as u32], &[3]),
        Fmi2Status::Ok
    );
    assert_eq!(fmu.setup_experiment(0.0), Fmi2Status::Ok);
    assert_eq!(fmu.enter_initialization_mode(), Fmi2Status::Ok);
    assert_eq!(fmu.get_integer(&[Vr::TypeReducer as u32]).unwrap(), [3]);
}

#[test]
fn library_errors_are_reported_with_the_fmu_variable_names() {
    let d = ControllerParams::default();
    let mut centres = d.centres;
    centres[1] = f64::NAN;
    for (p, param, name) in [
        (ControllerParams { ku: -1.0, ..d }, Param::Ku, "Ku"),
        (
            ControllerParams { tau_max: 0.0, ..d },
            Param::TauMax,
            "tau_max",
        ),
        (
            ControllerParams { pid_kd: -1.0, ..d },
            Param::PidKd,
            "pid_Kd",
        ),
        (ControllerParams { centres, ..d }, Param::Centre(1), "c_2"),
    ] {
        let e = SampledController::new(p).unwrap_err();
        assert_eq!(e.param, param);
        assert_eq!(variable_name(e.param), name);
        let msg = param_error_message(&e);
        assert!(
            msg.starts_with(&format!("invalid parameter {name} = ")),
            "{msg}"
        );
    }
}
