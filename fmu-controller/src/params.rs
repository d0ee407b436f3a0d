//! How the FMU spells the controller's parameters (docs/model.md 4.1): the Integer codes of
//! `mode` and `type_reducer`, and the variable name of each real-valued parameter, so that the
//! FMU's messages name its own variables.

use fmi2_export::ModelError;
use it2_fuzzy::{ControllerMode, Param, ParamError, TypeReducer};

/// Code of the fuzzy PID-type mode (`mode = 0`).
pub const MODE_FUZZY_PID: i32 = 0;
/// Code of the plain PID mode (`mode = 1`).
pub const MODE_PID: i32 = 1;

/// The `mode` code of `mode`.
#[must_use]
pub const fn mode_code(mode: ControllerMode) -> i32 {
    match mode {
        ControllerMode::FuzzyPid => MODE_FUZZY_PID,
        ControllerMode::Pid => MODE_PID,
    }
}

/// The mode with `mode` code `code`; an unknown code is an error naming the variable and the
/// code.
pub fn mode_from_code(code: i32) -> Result<ControllerMode, ModelError> {
    match code {
        MODE_FUZZY_PID => Ok(ControllerMode::FuzzyPid),
        MODE_PID => Ok(ControllerMode::Pid),
        _ => Err(unknown_code(
            "mode",
            code,
            "unknown mode (0 IT2 fuzzy PID-type, 1 PID)",
        )),
    }
}

/// The `type_reducer` code of `reducer`: 0 KM, 1 EKM, 2 EIASC, 3 Nie-Tan.
#[must_use]
pub const fn type_reducer_code(reducer: TypeReducer) -> i32 {
    match reducer {
        TypeReducer::KarnikMendel => 0,
        TypeReducer::EnhancedKarnikMendel => 1,
        TypeReducer::Eiasc => 2,
        TypeReducer::NieTan => 3,
    }
}

/// The reducer with `type_reducer` code `code`; an unknown code is an error naming the variable
/// and the code.
pub fn type_reducer_from_code(code: i32) -> Result<TypeReducer, ModelError> {
    TypeReducer::ALL
        .into_iter()
        .find(|&r| type_reducer_code(r) == code)
        .ok_or_else(|| {
            unknown_code(
                "type_reducer",
                code,
                "unknown type reducer (0 KM, 1 EKM, 2 EIASC, 3 Nie-Tan)",
            )
        })
}

fn unknown_code(variable: &str, code: i32, reason: &str) -> ModelError {
    ModelError::error(format!("invalid parameter {variable} = {code}: {reason}"))
}

/// The FMU variable of a controller parameter: `alpha`, `Ku`, `c_2`, `tau_max`, `pid_Kd`, ...
#[must_use]
pub fn variable_name(param: Param) -> &'static str {
    const CENTRES: [&str; 4] = ["c_1", "c_2", "c_3", "c_4"];
    match param {
        Param::Alpha => "alpha",
        Param::Ku => "Ku",
        Param::Kp => "Kp",
        Param::Kd => "Kd",
        Param::Ki => "Ki",
        Param::Ka => "Ka",
        Param::Centre(index) => CENTRES.get(index).copied().unwrap_or("c_?"),
        Param::TauMax => "tau_max",
        Param::PidKp => "pid_Kp",
        Param::PidKi => "pid_Ki",
        Param::PidKd => "pid_Kd",
    }
}

/// The FMU's message for a refused parameter, naming its variable:
/// `invalid parameter Ku = -1.0: gains must be non-negative`.
#[must_use]
pub fn param_error_message(e: &ParamError) -> String {
    format!(
        "invalid parameter {} = {:?}: {}",
        variable_name(e.param),
        e.value,
        e.reason
    )
}

/// [`param_error_message`] as the FMU's error.
#[must_use]
pub fn param_error(e: &ParamError) -> ModelError {
    ModelError::error(param_error_message(e))
}
