//! A first-order lag, exported through the layer inside the test binary, and a logger that
//! records messages. Shared by the layer's integration tests.
#![allow(dead_code, unsafe_code)]

use std::ffi::CString;

use fmi2_export::types::*;
use fmi2_export::{Causality, Fmi2Model, ModelError, ModelInfo, ModelResult, VarSpec, variables};
use serde::{Deserialize, Serialize};

variables! {
    /// Value references of the lag.
    pub enum Vr {
        U => VarSpec::real("u", Causality::Input).start(0.0).description("input"),
        Y => VarSpec::real("y", Causality::Output).depends_on(&["x"]).initial_depends_on(&["x0"]).description("output = state"),
        X => VarSpec::real("x", Causality::Local).description("state"),
        DerX => VarSpec::real("der(x)", Causality::Local).derivative_of("x").depends_on(&["x", "u"]).description("state derivative"),
        T => VarSpec::real("T", Causality::Parameter).start(0.5).unit("s").tunable().description("time constant"),
        X0 => VarSpec::real("x0", Causality::Parameter).start(1.0).description("initial state"),
        Fault => VarSpec::integer("fault", Causality::Parameter).start_int(0).tunable().description("0 none, 1 panic in doStep, 2 discard in doStep, 3 NaN output, 4 error in doStep"),
        Flag => VarSpec::boolean("flag", Causality::Parameter).start_bool(false).description("a Boolean parameter"),
    }
}

/// dx/dt = (u - x) / T, y = x; CS steps with the exact solution for constant u.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Lag {
    pub u: f64,
    pub x: f64,
    pub t_const: f64,
    pub x0: f64,
    pub fault: i32,
    pub flag: bool,
}

impl Fmi2Model for Lag {
    const INFO: ModelInfo = ModelInfo {
        model_name: "Lag",
        model_identifier: "lag",
        description: "first-order lag for the layer's tests",
        author: "test",
        version: "1",
        co_simulation: true,
        model_exchange: true,
        number_of_continuous_states: 1,
        can_handle_variable_communication_step_size: true,
        default_experiment: (0.0, 1.0, 0.01),
    };
    const VARIABLES: &'static [VarSpec] = Vr::VARIABLES;

    fn instantiate() -> Self {
        Lag {
            u: 0.0,
            x: 1.0,
            t_const: 0.5,
            x0: 1.0,
            fault: 0,
            flag: false,
        }
    }

    fn get_real(&mut self, vr: u32) -> ModelResult<f64> {
        Ok(
            match Vr::from_vr(vr).ok_or_else(|| ModelError::error("bad vr"))? {
                Vr::U => self.u,
                Vr::Y if self.fault == 3 => f64::NAN,
                Vr::Y | Vr::X => self.x,
                Vr::DerX => (self.u - self.x) / self.t_const,
                Vr::T => self.t_const,
                Vr::X0 => self.x0,
                Vr::Fault | Vr::Flag => return Err(ModelError::error("not Real")),
            },
        )
    }

    fn set_real(&mut self, vr: u32, value: f64) -> ModelResult {
        match Vr::from_vr(vr).ok_or_else(|| ModelError::error("bad vr"))? {
            Vr::U => self.u = value,
            Vr::T if value <= 0.0 => return Err(ModelError::error("T must be positive")),
            Vr::T => self.t_const = value,
            Vr::X0 => {
                self.x0 = value;
                self.x = value;
            }
            _ => return Err(ModelError::error("not settable")),
        }
        Ok(())
    }

    fn get_integer(&mut self, vr: u32) -> ModelResult<i32> {
        match Vr::from_vr(vr) {
            Some(Vr::Fault) => Ok(self.fault),
            _ => Err(ModelError::error("not Integer")),
        }
    }

    fn set_integer(&mut self, vr: u32, value: i32) -> ModelResult {
        match Vr::from_vr(vr) {
            Some(Vr::Fault) => {
                self.fault = value;
                Ok(())
            }
            _ => Err(ModelError::error("not Integer")),
        }
    }

    fn get_boolean(&mut self, vr: u32) -> ModelResult<bool> {
        match Vr::from_vr(vr) {
            Some(Vr::Flag) => Ok(self.flag),
            _ => Err(ModelError::error("not Boolean")),
        }
    }

    fn set_boolean(&mut self, vr: u32, value: bool) -> ModelResult {
        match Vr::from_vr(vr) {
            Some(Vr::Flag) => {
                self.flag = value;
                Ok(())
            }
            _ => Err(ModelError::error("not Boolean")),
        }
    }

    fn exit_initialization(&mut self) -> ModelResult {
        self.x = self.x0;
        Ok(())
    }

    fn do_step(&mut self, _t: f64, h: f64) -> ModelResult {
        match self.fault {
            1 => panic!("forced panic in doStep"),
            2 => return Err(ModelError::discard("forced discard")),
            4 => return Err(ModelError::error("forced error")),
            _ => {}
        }
        let a = (-h / self.t_const).exp();
        self.x = self.u + (self.x - self.u) * a;
        Ok(())
    }

    fn continuous_states(&mut self, x: &mut [f64]) -> ModelResult {
        x[0] = self.x;
        Ok(())
    }

    fn set_continuous_states(&mut self, x: &[f64]) -> ModelResult {
        self.x = x[0];
        Ok(())
    }

    fn derivatives(&mut self, dx: &mut [f64]) -> ModelResult {
        dx[0] = (self.u - self.x) / self.t_const;
        Ok(())
    }

    fn check_restored(&self) -> ModelResult {
        if self.t_const > 0.0 && self.x.is_finite() {
            Ok(())
        } else {
            Err(ModelError::error("restored state is not a lag"))
        }
    }
}

fmi2_export::export_fmi2!(Lag);
pub use fmi2_abi::*;

/// The messages an instance logged.
pub type Log = fmi2_export::testing::LogRecorder;

/// Callbacks that record into `log`.
pub fn callbacks(log: &Log) -> Fmi2CallbackFunctions {
    log.callbacks()
}

/// The GUID the layer expects.
pub fn guid() -> CString {
    CString::new(fmi2_export::xml::guid::<Lag>().as_str()).unwrap()
}

/// An instance of the lag of the given type, logging into `log`.
pub fn instantiate(log: &Log, fmu_type: Fmi2TypeRaw, logging_on: bool) -> Fmi2Component {
    let cb = callbacks(log);
    let guid = guid();
    // SAFETY: all pointers are valid for the call; the layer copies the callbacks struct.
    unsafe {
        fmi2Instantiate(
            c"inst".as_ptr(),
            fmu_type,
            guid.as_ptr(),
            std::ptr::null(),
            &cb,
            FMI2_FALSE,
            if logging_on { FMI2_TRUE } else { FMI2_FALSE },
        )
    }
}

/// Whether any logged message contains `needle`.
pub fn logged(log: &Log, needle: &str) -> bool {
    log.contains(needle)
}

/// The last logged message.
pub fn last(log: &Log) -> String {
    log.entries()
        .last()
        .map(|(_, _, m)| m.clone())
        .unwrap_or_default()
}
