//! The sampled three-joint controller: everything the controller FMU computes
//! (docs/model.md 1.1, 4.1, 4.2).
//!
//! Per joint, with `e = q_ref - q`, `ed = qd_ref - qd`:
//!
//! * mode 0, PID-type IT2 fuzzy: `E = clamp(Kp e, -1, 1)`, `Ed = clamp(Kd ed, -1, 1)`,
//!   `U = FLC(E, Ed)`, `tau = clamp(Ku (Ka U + Ki I), -tau_max, tau_max)`, `I` the integral of
//!   `U` over time (seconds);
//! * mode 1, PID: `tau = clamp(pid_Kp e + pid_Ki I_e + pid_Kd ed, -tau_max, tau_max)`, `I_e` the
//!   integral of `e`; the output `U` is 0 in this mode.
//!
//! Timing (docs/model.md 4.2, zero-order hold): [`SampledController::sample`] at `t_k` computes
//! `U_k` and `tau_k` from the inputs and the current integral `I_k`, then advances
//! `I_{k+1} = I_k + h U_k` (`I_0 = 0`; mode 1: `I_e,k+1 = I_e,k + h e_k`). No anti-windup.
//! [`SampledController::evaluate`] computes the law without advancing (before the first sample
//! this is the initialization-mode output at `I = 0`).

use serde::{Deserialize, Serialize};

use crate::flc::{FlcConfig, FlcError, It2Flc};
use crate::reduce::TypeReducer;
use crate::rules::TNorm;
use crate::sets::DEFAULT_CENTRES;

/// Controller mode (parameter `mode` of docs/model.md 4.1).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum ControllerMode {
    /// PID-type IT2 fuzzy controller (the default).
    #[default]
    FuzzyPid,
    /// Plain per-joint PID.
    Pid,
}

/// The controller's parameters (docs/model.md 4.1 lists them with the FMU's variable names).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ControllerParams {
    /// PID-type IT2 fuzzy or plain PID.
    pub mode: ControllerMode,
    /// Blurring degree in `[0, 1]`.
    pub alpha: f64,
    /// Output scaling factor (N m).
    pub ku: f64,
    /// Error scaling factor (1/rad).
    pub kp: f64,
    /// Error-rate scaling factor (s/rad).
    pub kd: f64,
    /// Integral gain (1/s).
    pub ki: f64,
    /// Proportional (PD) gain on `U`.
    pub ka: f64,
    /// Centres of the consequent sets Y1..Y4.
    pub centres: [f64; 4],
    /// The type-reduction algorithm of the fuzzy core.
    pub type_reducer: TypeReducer,
    /// Torque limit (N m), > 0.
    pub tau_max: f64,
    /// PID mode: proportional gain (N m/rad).
    pub pid_kp: f64,
    /// PID mode: integral gain (N m/(rad s)).
    pub pid_ki: f64,
    /// PID mode: derivative gain (N m s/rad).
    pub pid_kd: f64,
}

impl Default for ControllerParams {
    /// The defaults of docs/model.md 4.1: fuzzy PID-type mode, alpha 0.5, Ku 44, Kp 10.2423,
    /// Kd 0.2419, Ki 0.3440, Ka 0.7715, c = (-1, -1/3, 1/3, 1), Karnik-Mendel, tau_max 100,
    /// pid_Kp 2000, pid_Ki 0, pid_Kd 60.
    fn default() -> Self {
        Self {
            mode: ControllerMode::FuzzyPid,
            alpha: 0.5,
            ku: 44.0,
            kp: 10.2423,
            kd: 0.2419,
            ki: 0.3440,
            ka: 0.7715,
            centres: DEFAULT_CENTRES,
            type_reducer: TypeReducer::KarnikMendel,
            tau_max: 100.0,
            pid_kp: 2000.0,
            pid_ki: 0.0,
            pid_kd: 60.0,
        }
    }
}

/// A real-valued parameter of [`ControllerParams`], named by its field.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Param {
    /// `alpha`.
    Alpha,
    /// `ku`.
    Ku,
    /// `kp`.
    Kp,
    /// `kd`.
    Kd,
    /// `ki`.
    Ki,
    /// `ka`.
    Ka,
    /// `centres[index]`, `index` in `0..4`.
    Centre(usize),
    /// `tau_max`.
    TauMax,
    /// `pid_kp`.
    PidKp,
    /// `pid_ki`.
    PidKi,
    /// `pid_kd`.
    PidKd,
}

impl Param {
    /// The field of [`ControllerParams`] (`"centres"` for every centre).
    #[must_use]
    pub const fn field(self) -> &'static str {
        match self {
            Self::Alpha => "alpha",
            Self::Ku => "ku",
            Self::Kp => "kp",
            Self::Kd => "kd",
            Self::Ki => "ki",
            Self::Ka => "ka",
            Self::Centre(_) => "centres",
            Self::TauMax => "tau_max",
            Self::PidKp => "pid_kp",
            Self::PidKi => "pid_ki",
            Self::PidKd => "pid_kd",
        }
    }
}

impl core::fmt::Display for Param {
    /// The field, with the index for a centre: `ku`, `centres[1]`.
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            Self::Centre(index) => write!(f, "centres[{index}]"),
            other => f.write_str(other.field()),
        }
    }
}

/// An invalid parameter: which one, its value and the reason.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ParamError {
    /// The offending parameter.
    pub param: Param,
    /// The rejected value.
    pub value: f64,
    /// Why it was rejected.
    pub reason: &'static str,
}

impl core::fmt::Display for ParamError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        write!(
            f,
            "invalid parameter {} = {:?}: {}",
            self.param, self.value, self.reason
        )
    }
}

impl std::error::Error for ParamError {}

impl ControllerParams {
    /// Check every parameter; the error names the first offending one.
    ///
    /// Rejected: non-finite values, `alpha` outside `[0, 1]`, negative gains (`ku`, `kp`, `kd`,
    /// `ki`, `ka`, `pid_kp`, `pid_ki`, `pid_kd`), `tau_max <= 0`. Zero gains and equal centres
    /// are allowed.
    pub fn validate(&self) -> Result<(), ParamError> {
        let err = |param, value, reason| {
            Err(ParamError {
                param,
                value,
                reason,
            })
        };
        if !self.alpha.is_finite() {
            return err(Param::Alpha, self.alpha, "not finite");
        }
        if !(0.0..=1.0).contains(&self.alpha) {
            return err(
                Param::Alpha,
                self.alpha,
                "the blurring degree must lie in [0, 1]",
            );
        }
        let gains = [
            (Param::Ku, self.ku),
            (Param::Kp, self.kp),
            (Param::Kd, self.kd),
            (Param::Ki, self.ki),
            (Param::Ka, self.ka),
            (Param::PidKp, self.pid_kp),
            (Param::PidKi, self.pid_ki),
            (Param::PidKd, self.pid_kd),
        ];
        for (param, v) in gains {
            if !v.is_finite() {
                return err(param, v, "not finite");
            }
            if v < 0.0 {
                return err(param, v, "gains must be non-negative");
            }
        }
        for (index, &v) in self.centres.iter().enumerate() {
            if !v.is_finite() {
                return err(Param::Centre(index), v, "not finite");
            }
        }
        if !self.tau_max.is_finite() {
            return err(Param::TauMax, self.tau_max, "not finite");
        }
        if !(self.tau_max > 0.0) {
            return err(
                Param::TauMax,
                self.tau_max,
                "the torque limit must be positive",
            );
        }
        Ok(())
    }

    /// The fuzzy core configuration (product t-norm, as the paper).
    #[must_use]
    pub fn flc_config(&self) -> FlcConfig {
        FlcConfig {
            alpha: self.alpha,
            centres: self.centres,
            reducer: self.type_reducer,
            tnorm: TNorm::Product,
        }
    }
}

/// Controller inputs, per joint `i = 1..3` (array index `i - 1`): `q_ref_i`, `qd_ref_i`,
/// `q_i`, `qd_i` (rad, rad/s). FMU inputs start at 0 (`Default`).
#[derive(Clone, Copy, Debug, PartialEq, Default, Serialize, Deserialize)]
pub struct ControllerInputs {
    /// `q_ref_1..3`.
    pub q_ref: [f64; 3],
    /// `qd_ref_1..3`.
    pub qd_ref: [f64; 3],
    /// `q_1..3`.
    pub q: [f64; 3],
    /// `qd_1..3`.
    pub qd: [f64; 3],
}

const INPUT_NAMES: [[&str; 3]; 4] = [
    ["q_ref_1", "q_ref_2", "q_ref_3"],
    ["qd_ref_1", "qd_ref_2", "qd_ref_3"],
    ["q_1", "q_2", "q_3"],
    ["qd_1", "qd_2", "qd_3"],
];
const E_NAMES: [&str; 3] = ["e_1", "e_2", "e_3"];
const ED_NAMES: [&str; 3] = ["ed_1", "ed_2", "ed_3"];
const TAU_NAMES: [&str; 3] = ["tau_1", "tau_2", "tau_3"];

impl ControllerInputs {
    /// Error if any input is NaN or infinite, naming it (`q_ref_1`, `qd_2`, ...).
    pub fn validate(&self) -> Result<(), ControllerError> {
        for (names, values) in
            INPUT_NAMES
                .iter()
                .zip([&self.q_ref, &self.qd_ref, &self.q, &self.qd])
        {
            for (name, &value) in names.iter().zip(values) {
                if !value.is_finite() {
                    return Err(ControllerError::NonFiniteInput { name, value });
                }
            }
        }
        Ok(())
    }
}

/// Controller outputs: `tau_1..3` (N m) and the fuzzy core outputs `U_1..3` (0 in PID mode).
#[derive(Clone, Copy, Debug, PartialEq, Default, Serialize, Deserialize)]
pub struct ControllerOutputs {
    /// `tau_1..3`.
    pub tau: [f64; 3],
    /// `U_1..3`.
    pub u: [f64; 3],
}

/// Why a controller evaluation failed (the state is left unchanged).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ControllerError {
    /// An input is NaN or infinite.
    NonFiniteInput {
        /// FMU variable name (`q_ref_1`, `qd_2`, ...).
        name: &'static str,
        /// The value.
        value: f64,
    },
    /// The error `e_i = q_ref_i - q_i`, the rate error `ed_i`, or the torque `tau_i` is not
    /// finite although the inputs are (overflow of huge inputs or a diverged integral).
    Overflow {
        /// `e_1`, `ed_2`, `tau_3`, ...
        name: &'static str,
    },
    /// The communication step size `h` is not finite and positive.
    InvalidStepSize {
        /// The value.
        h: f64,
    },
}

impl core::fmt::Display for ControllerError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            Self::NonFiniteInput { name, value } => {
                write!(f, "input {name} = {value:?} is not finite")
            }
            Self::Overflow { name } => write!(f, "{name} overflows (is not finite)"),
            Self::InvalidStepSize { h } => {
                write!(
                    f,
                    "communication step size h = {h:?} must be finite and positive"
                )
            }
        }
    }
}

impl std::error::Error for ControllerError {}

/// The serializable state of a [`SampledController`] (its serde representation).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ControllerState {
    /// Parameters.
    pub params: ControllerParams,
    /// `I_k` per joint: integral of `U` (mode 0).
    pub integral_u: [f64; 3],
    /// Integral of `e` per joint (mode 1).
    pub integral_e: [f64; 3],
    /// Number of samples taken since construction / reset (`k`).
    pub steps: u64,
    /// Outputs of the last sample (held until the next one); `None` before the first.
    pub last_outputs: Option<ControllerOutputs>,
}

/// The three-joint sampled controller with zero-order hold (docs/model.md 4.2 timing).
///
/// Serialises as [`ControllerState`]; deserialising validates the parameters and rebuilds the
/// fuzzy core, so a round trip gives an equal controller.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "ControllerState", into = "ControllerState")]
pub struct SampledController {
    state: ControllerState,
    flc: It2Flc,
}

impl TryFrom<ControllerState> for SampledController {
    type Error = ParamError;

    fn try_from(state: ControllerState) -> Result<Self, ParamError> {
        let mut c = Self::new(state.params)?;
        c.state = state;
        Ok(c)
    }
}

impl From<SampledController> for ControllerState {
    fn from(c: SampledController) -> Self {
        c.state
    }
}

impl Default for SampledController {
    fn default() -> Self {
        match Self::new(ControllerParams::default()) {
            Ok(c) => c,
            Err(e) => unreachable!("default parameters are valid: {e}"),
        }
    }
}

impl SampledController {
    /// Validate the parameters and build the controller with `I_0 = 0`.
    pub fn new(params: ControllerParams) -> Result<Self, ParamError> {
        Self::build(params, None)
    }

    /// [`SampledController::new`], reusing the consequent centroids of `previous`'s core where
    /// the centres are the same ([`It2Flc::reusing`]).
    fn build(params: ControllerParams, previous: Option<&It2Flc>) -> Result<Self, ParamError> {
        params.validate()?;
        let flc = It2Flc::reusing(params.flc_config(), previous).map_err(|e| match e {
            FlcError::Alpha(a) => ParamError {
                param: Param::Alpha,
                value: a,
                reason: "the blurring degree must lie in [0, 1]",
            },
            FlcError::Centre { index, value } => ParamError {
                param: Param::Centre(index),
                value,
                reason: "not finite",
            },
            FlcError::Centroid { index, .. } => ParamError {
                param: Param::Centre(index),
                value: params.centres[index],
                reason: "too large: the consequent set degenerates in floating point",
            },
        })?;
        Ok(Self {
            state: ControllerState {
                params,
                integral_u: [0.0; 3],
                integral_e: [0.0; 3],
                steps: 0,
                last_outputs: None,
            },
            flc,
        })
    }

    /// Changes the parameters and keeps the state (integrals, step count, held outputs): the
    /// controller that [`SampledController::try_from`] builds from the changed
    /// [`ControllerState`], but the fuzzy core (with its consequent centroids, docs/model.md
    /// 1.3) is rebuilt only when the blurring degree, the centres, the type reducer or the
    /// t-norm change, and then computes only the centroids of changed centres: setting a
    /// gain or alpha costs no centroid. On error nothing changes.
    pub fn set_params(&mut self, params: ControllerParams) -> Result<(), ParamError> {
        params.validate()?;
        let (old, new) = (self.flc.config(), params.flc_config());
        let same_core = old.alpha.to_bits() == new.alpha.to_bits()
            && old.centres.map(f64::to_bits) == new.centres.map(f64::to_bits)
            && old.reducer == new.reducer
            && old.tnorm == new.tnorm;
        if !same_core {
            self.flc = Self::build(params, Some(&self.flc))?.flc;
        }
        self.state.params = params;
        Ok(())
    }

    /// The parameters.
    #[must_use]
    pub fn params(&self) -> &ControllerParams {
        &self.state.params
    }

    /// The full state (parameters, integrals, step count, last outputs).
    #[must_use]
    pub fn state(&self) -> &ControllerState {
        &self.state
    }

    /// The fuzzy core (also built in PID mode).
    #[must_use]
    pub fn flc(&self) -> &It2Flc {
        &self.flc
    }

    /// The integrals of the active mode: `I_k` (integral of `U`) in mode 0, the integral of
    /// `e` in mode 1.
    #[must_use]
    pub fn integral(&self) -> [f64; 3] {
        match self.state.params.mode {
            ControllerMode::FuzzyPid => self.state.integral_u,
            ControllerMode::Pid => self.state.integral_e,
        }
    }

    /// Outputs of the last [`Self::sample`], `None` before the first one.
    #[must_use]
    pub fn last_outputs(&self) -> Option<ControllerOutputs> {
        self.state.last_outputs
    }

    /// Number of samples since construction or [`Self::reset`].
    #[must_use]
    pub fn steps(&self) -> u64 {
        self.state.steps
    }

    /// Back to `I_0 = 0`, no samples, parameters kept.
    pub fn reset(&mut self) {
        self.state.integral_u = [0.0; 3];
        self.state.integral_e = [0.0; 3];
        self.state.steps = 0;
        self.state.last_outputs = None;
    }

    /// The control law at `inputs` with the current integrals, without advancing them.
    /// Before the first sample (or after a reset) this is the initialization-mode output
    /// (`I = 0`).
    pub fn evaluate(
        &self,
        inputs: &ControllerInputs,
    ) -> Result<ControllerOutputs, ControllerError> {
        self.law(inputs).map(|(out, _)| out)
    }

    /// One sample at `t_k` with communication step `h` (docs/model.md 4.2): compute `U_k` and
    /// `tau_k = clamp(Ku (Ka U_k + Ki I_k))` from `inputs` and `I_k`, then advance
    /// `I_{k+1} = I_k + h U_k` (mode 1: `+ h e_k`). Returns the outputs to hold over
    /// `[t_k, t_k + h)`. On error nothing changes.
    pub fn sample(
        &mut self,
        inputs: &ControllerInputs,
        h: f64,
    ) -> Result<ControllerOutputs, ControllerError> {
        if !(h.is_finite() && h > 0.0) {
            return Err(ControllerError::InvalidStepSize { h });
        }
        let (out, increments) = self.law(inputs)?;
        let integral = match self.state.params.mode {
            ControllerMode::FuzzyPid => &mut self.state.integral_u,
            ControllerMode::Pid => &mut self.state.integral_e,
        };
        for (i, d) in integral.iter_mut().zip(increments) {
            *i += h * d;
        }
        self.state.steps += 1;
        self.state.last_outputs = Some(out);
        Ok(out)
    }

    /// Outputs and the integrands (`U_k` in mode 0, `e_k` in mode 1).
    fn law(
        &self,
        inputs: &ControllerInputs,
    ) -> Result<(ControllerOutputs, [f64; 3]), ControllerError> {
        let p = &self.state.params;
        if p.mode == ControllerMode::FuzzyPid {
            let gains = PidTypeGains {
                kp: p.kp,
                kd: p.kd,
                ki: p.ki,
                ka: p.ka,
                ku: p.ku,
                tau_max: p.tau_max,
            };
            return pid_type_law(&gains, &mut &self.flc, inputs, &self.state.integral_u);
        }
        inputs.validate()?;
        let mut out = ControllerOutputs::default();
        let mut integrand = [0.0; 3];
        for j in 0..3 {
            let (e, ed) = joint_errors(inputs, j)?;
            let raw = p.pid_kp * e + p.pid_ki * self.state.integral_e[j] + p.pid_kd * ed;
            if raw.is_nan() {
                return Err(ControllerError::Overflow { name: TAU_NAMES[j] });
            }
            out.tau[j] = raw.clamp(-p.tau_max, p.tau_max);
            out.u[j] = 0.0;
            integrand[j] = e;
        }
        Ok((out, integrand))
    }
}

/// `e_j = q_ref_j - q_j` and `ed_j = qd_ref_j - qd_j`, both finite.
fn joint_errors(inputs: &ControllerInputs, j: usize) -> Result<(f64, f64), ControllerError> {
    let e = inputs.q_ref[j] - inputs.q[j];
    let ed = inputs.qd_ref[j] - inputs.qd[j];
    if !e.is_finite() {
        return Err(ControllerError::Overflow { name: E_NAMES[j] });
    }
    if !ed.is_finite() {
        return Err(ControllerError::Overflow { name: ED_NAMES[j] });
    }
    Ok((e, ed))
}

/// The two-input core of a PID-type fuzzy controller, `U = FLC(E, Ed)` (docs/model.md 1.1):
/// the paper's [`It2Flc`] (through `&It2Flc`), or any other two-input, one-output system such
/// as a `.fis` file (crate `fmu-fis`).
pub trait PdCore {
    /// The ranges `[min, max]` that `E` and `Ed` are clamped to (`[-1, 1]` for the paper's core).
    fn input_ranges(&self) -> [[f64; 2]; 2];
    /// `U` at `E`, `Ed` (already inside [`PdCore::input_ranges`]).
    fn output(&mut self, e: f64, ed: f64) -> f64;
}

impl PdCore for &It2Flc {
    fn input_ranges(&self) -> [[f64; 2]; 2] {
        [[-1.0, 1.0], [-1.0, 1.0]]
    }

    fn output(&mut self, e: f64, ed: f64) -> f64 {
        It2Flc::output(self, e, ed)
    }
}

/// The scaling factors of the PID-type structure (the FMU parameters `Kp`, `Kd`, `Ki`, `Ka`,
/// `Ku`, `tau_max`).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct PidTypeGains {
    /// Error scaling factor (1/rad).
    pub kp: f64,
    /// Error-rate scaling factor (s/rad).
    pub kd: f64,
    /// Integral gain (1/s).
    pub ki: f64,
    /// Proportional (PD) gain on `U`.
    pub ka: f64,
    /// Output scaling factor (N m).
    pub ku: f64,
    /// Torque limit (N m), > 0.
    pub tau_max: f64,
}

impl Default for PidTypeGains {
    /// The gains of [`ControllerParams::default`].
    fn default() -> Self {
        let p = ControllerParams::default();
        Self {
            kp: p.kp,
            kd: p.kd,
            ki: p.ki,
            ka: p.ka,
            ku: p.ku,
            tau_max: p.tau_max,
        }
    }
}

/// The PID-type law on the three joints with any core (mode 0 of [`SampledController`], which
/// calls it with its [`It2Flc`]): per joint `E = clamp(Kp e)`, `Ed = clamp(Kd ed)` to the
/// core's input ranges, `U = core(E, Ed)`, `tau = clamp(Ku (Ka U + Ki I), -tau_max, tau_max)`
/// with `I = integral_u[j]`. Returns the outputs and the integrands `U`. The gains must be
/// finite and non-negative, `tau_max > 0` ([`ControllerParams::validate`]).
pub fn pid_type_law(
    gains: &PidTypeGains,
    core: &mut impl PdCore,
    inputs: &ControllerInputs,
    integral_u: &[f64; 3],
) -> Result<(ControllerOutputs, [f64; 3]), ControllerError> {
    inputs.validate()?;
    let g = gains;
    let [re, red] = core.input_ranges();
    let mut out = ControllerOutputs::default();
    let mut integrand = [0.0; 3];
    for j in 0..3 {
        let (e, ed) = joint_errors(inputs, j)?;
        // Kp, Kd finite and >= 0, e finite: the products are finite or +-inf, never NaN, and
        // the clamp maps them into the core's ranges.
        let big_e = (g.kp * e).clamp(re[0], re[1]);
        let big_ed = (g.kd * ed).clamp(red[0], red[1]);
        let u = core.output(big_e, big_ed);
        let raw = g.ku * (g.ka * u + g.ki * integral_u[j]);
        if raw.is_nan() {
            return Err(ControllerError::Overflow { name: TAU_NAMES[j] });
        }
        out.tau[j] = raw.clamp(-g.tau_max, g.tau_max);
        out.u[j] = u;
        integrand[j] = u;
    }
    Ok((out, integrand))
}
