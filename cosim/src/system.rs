//! The system description (TOML): FMUs with parameter values, connections output -> input
//! (or output -> parameter, applied in Initialization Mode), the communication step, the stop
//! time and the recorded variables.

use std::collections::BTreeMap;
use std::path::PathBuf;

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};

/// How FMUs are stepped.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Algorithm {
    /// One after the other in the order of the `[[fmu]]` list, each on the newest values.
    #[default]
    GaussSeidel,
    /// All on the values of the previous communication point.
    Jacobi,
}

impl std::str::FromStr for Algorithm {
    type Err = String;

    fn from_str(s: &str) -> std::result::Result<Self, String> {
        match s {
            "gauss-seidel" => Ok(Algorithm::GaussSeidel),
            "jacobi" => Ok(Algorithm::Jacobi),
            _ => Err(format!(
                "unknown algorithm \"{s}\" (gauss-seidel or jacobi)"
            )),
        }
    }
}

/// The FMI interface an FMU is run through.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Interface {
    /// The FMU steps itself (`fmi2DoStep`).
    CoSimulation,
    /// The master integrates the FMU's derivatives and handles its events
    /// (docs/model-exchange.md).
    ModelExchange,
}

impl Interface {
    /// The TOML spelling.
    pub fn as_str(self) -> &'static str {
        match self {
            Interface::CoSimulation => "co-simulation",
            Interface::ModelExchange => "model-exchange",
        }
    }
}

/// The integration method of a Model Exchange FMU (docs/model-exchange.md 3).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Solver {
    /// Classical Runge-Kutta 4, fixed steps of at most `h_max`.
    Rk4,
    /// Forward Euler, fixed steps of at most `h_max`.
    Euler,
    /// diffsol's Tsitouras 5(4) explicit Runge-Kutta with error control (rtol, atol), dense
    /// output and root finding: the default.
    Tsit45,
}

impl Solver {
    /// The TOML spelling.
    pub fn as_str(self) -> &'static str {
        match self {
            Solver::Rk4 => "rk4",
            Solver::Euler => "euler",
            Solver::Tsit45 => "tsit45",
        }
    }

    /// Whether the method has error control (rtol, atol).
    pub fn is_adaptive(self) -> bool {
        matches!(self, Solver::Tsit45)
    }
}

impl std::str::FromStr for Solver {
    type Err = String;

    fn from_str(s: &str) -> std::result::Result<Self, String> {
        match s {
            "rk4" => Ok(Solver::Rk4),
            "euler" => Ok(Solver::Euler),
            "tsit45" => Ok(Solver::Tsit45),
            _ => Err(format!("unknown solver \"{s}\" (rk4, euler or tsit45)")),
        }
    }
}

/// The default relative tolerance of the adaptive solver.
pub const DEFAULT_RTOL: f64 = 1e-8;

/// One FMU of the system.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FmuConfig {
    /// Name used in connections (`name.variable`).
    pub name: String,
    /// The .fmu file.
    pub path: PathBuf,
    /// A sampled FMU with zero-order hold: the outputs of doStep(t_k, h) hold over
    /// [t_k, t_k + h) and are recorded at t_k.
    #[serde(default)]
    pub sampled: bool,
    /// The interface to run it through; default: Co-Simulation when the FMU offers it, else
    /// Model Exchange.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub interface: Option<Interface>,
    /// Model Exchange: the integration method (default [`Solver::Tsit45`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub solver: Option<Solver>,
    /// Model Exchange, adaptive solver: relative tolerance (default [`DEFAULT_RTOL`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rtol: Option<f64>,
    /// Model Exchange, adaptive solver: absolute tolerance (default: rtol).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub atol: Option<f64>,
    /// Model Exchange: the largest integration step (s); the fixed step of rk4 and euler
    /// (default: the communication step), a bound of the adaptive solver's steps (default:
    /// none).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub h_max: Option<f64>,
    /// Parameter values by variable name (Real, Integer or Boolean).
    #[serde(default)]
    pub parameters: BTreeMap<String, toml::Value>,
}

impl FmuConfig {
    /// An FMU `name` at `path` with no parameters and every setting at its default.
    pub fn new(name: impl Into<String>, path: impl Into<PathBuf>) -> Self {
        FmuConfig {
            name: name.into(),
            path: path.into(),
            sampled: false,
            interface: None,
            solver: None,
            rtol: None,
            atol: None,
            h_max: None,
            parameters: BTreeMap::new(),
        }
    }

    /// Checks the Model Exchange settings: positive finite numbers, and none of them for an FMU
    /// run as Co-Simulation; `Err` names the key.
    pub fn check_integration(&self) -> std::result::Result<(), String> {
        for (key, value) in [
            ("rtol", self.rtol),
            ("atol", self.atol),
            ("h_max", self.h_max),
        ] {
            if let Some(x) = value
                && !(x.is_finite() && x > 0.0)
            {
                return Err(format!(
                    "FMU \"{}\": {key} = {x:?} must be a finite positive number",
                    self.name
                ));
            }
        }
        let me_keys: Vec<&str> = [
            ("solver", self.solver.is_some()),
            ("rtol", self.rtol.is_some()),
            ("atol", self.atol.is_some()),
            ("h_max", self.h_max.is_some()),
        ]
        .iter()
        .filter(|(_, set)| *set)
        .map(|(k, _)| *k)
        .collect();
        if self.interface == Some(Interface::CoSimulation) && !me_keys.is_empty() {
            return Err(format!(
                "FMU \"{}\": {} apply to Model Exchange only, but interface = \"co-simulation\"",
                self.name,
                me_keys.join(", ")
            ));
        }
        if let Some(solver) = self.solver
            && !solver.is_adaptive()
        {
            for (key, set) in [("rtol", self.rtol.is_some()), ("atol", self.atol.is_some())] {
                if set {
                    return Err(format!(
                        "FMU \"{}\": {key} applies to the adaptive solver (tsit45), not to \
                         solver = \"{}\" (a fixed step of h_max)",
                        self.name,
                        solver.as_str()
                    ));
                }
            }
        }
        Ok(())
    }
}

/// A connection `from = "fmu.output"` `to = "fmu.input"`, or `to = "fmu.parameter"`: a
/// parameter destination is set from the source in Initialization Mode only (for example the
/// robot's initial joint angles from the reference at the start time).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ConnectionConfig {
    /// Source.
    pub from: String,
    /// Destination.
    pub to: String,
}

/// A recorded variable and its column name.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RecordConfig {
    /// `fmu.variable`.
    pub var: String,
    /// Column name in the result (default: `var`).
    #[serde(default)]
    pub column: Option<String>,
}

impl RecordConfig {
    /// The name of the recorded column: `column`, else `var`.
    pub fn column_name(&self) -> &str {
        self.column.as_deref().unwrap_or(&self.var)
    }
}

/// A whole system.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SystemConfig {
    /// Start time (s).
    #[serde(default)]
    pub start_time: f64,
    /// Stop time (s).
    pub stop_time: f64,
    /// Communication step (s).
    pub step: f64,
    /// Master algorithm.
    #[serde(default)]
    pub algorithm: Algorithm,
    /// FMUs, in Gauss-Seidel order.
    pub fmu: Vec<FmuConfig>,
    /// Connections.
    #[serde(default)]
    pub connection: Vec<ConnectionConfig>,
    /// Recorded variables.
    #[serde(default)]
    pub record: Vec<RecordConfig>,
    /// Where this description came from (for messages), and the directory FMU paths are
    /// relative to.
    #[serde(skip)]
    pub origin: Origin,
}

/// Where a system description came from.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Origin {
    /// For messages: the file name or "embedded default system".
    pub label: String,
    /// Relative FMU paths are resolved against this directory.
    pub base_dir: PathBuf,
}

/// One `--set fmu.variable=value` override.
#[derive(Clone, Debug, PartialEq)]
pub struct Override {
    /// FMU name.
    pub fmu: String,
    /// Variable name.
    pub var: String,
    /// The value as text (parsed by the variable's type).
    pub value: String,
}

impl std::str::FromStr for Override {
    type Err = String;

    fn from_str(s: &str) -> std::result::Result<Self, String> {
        let (lhs, value) = s
            .split_once('=')
            .ok_or_else(|| format!("\"{s}\" is not of the form fmu.variable=value"))?;
        let (fmu, var) = lhs
            .split_once('.')
            .ok_or_else(|| format!("\"{lhs}\" is not of the form fmu.variable"))?;
        if fmu.is_empty() || var.is_empty() || value.is_empty() {
            return Err(format!("\"{s}\" is not of the form fmu.variable=value"));
        }
        Ok(Override {
            fmu: fmu.to_string(),
            var: var.to_string(),
            value: value.trim().to_string(),
        })
    }
}

impl SystemConfig {
    /// Parses a system description.
    pub fn parse(text: &str, origin: Origin) -> Result<Self> {
        let mut config: SystemConfig =
            toml::from_str(text).map_err(|e| Error::config(&origin.label, e.to_string()))?;
        config.origin = origin;
        config.check()?;
        Ok(config)
    }

    fn check(&self) -> Result<()> {
        self.check_with(false)
    }

    /// The checks of [`SystemConfig::parse`], except that a step size or stop time that an
    /// imported description does not give (NaN) is left for `--set` to give.
    pub(crate) fn check_allowing_missing(&self) -> Result<()> {
        self.check_with(true)
    }

    fn check_with(&self, allow_missing: bool) -> Result<()> {
        let bad = |m: String| Err(Error::config(&self.origin.label, m));
        if self.step.is_nan() && !allow_missing {
            return bad(
                "no communication step size (the SSP's ssd:DefaultExperiment has no \
                 osp:FixedStepAlgorithm baseStepSize annotation): give --set master.step=SECONDS"
                    .into(),
            );
        }
        if self.stop_time.is_nan() && !allow_missing {
            return bad(
                "no stop time (the SSP's ssd:DefaultExperiment has no stopTime): give \
                 --set master.stop_time=SECONDS"
                    .into(),
            );
        }
        if !(self.step.is_nan() || self.step.is_finite() && self.step > 0.0) {
            return bad(format!("step = {} must be positive", self.step));
        }
        if !(self.start_time.is_finite()
            && (self.stop_time.is_nan()
                || self.stop_time.is_finite() && self.stop_time > self.start_time))
        {
            return bad(format!(
                "stop_time = {} must be after start_time = {}",
                self.stop_time, self.start_time
            ));
        }
        if !(self.step.is_nan() || self.stop_time.is_nan())
            && let Err(why) = step_count(self.start_time, self.stop_time, self.step)
        {
            return bad(why);
        }
        if self.fmu.is_empty() {
            return bad("no [[fmu]] in the system".into());
        }
        for c in &self.connection {
            if let Some((fmu, var)) = c.to.split_once('.')
                && self
                    .fmu
                    .iter()
                    .any(|f| f.name == fmu && f.parameters.contains_key(var))
            {
                return bad(format!(
                    "{} is given a value, but the connection {} -> {} sets it: remove the value \
                     or the connection",
                    c.to, c.from, c.to
                ));
            }
        }
        for (i, f) in self.fmu.iter().enumerate() {
            if f.name == "master" || f.name.contains('.') || f.name.is_empty() {
                return bad(format!(
                    "FMU name \"{}\" is reserved or contains a dot",
                    f.name
                ));
            }
            if let Err(why) = f.check_integration() {
                return bad(why);
            }
            if self.fmu[..i].iter().any(|g| g.name == f.name) {
                return bad(format!("two FMUs are named \"{}\"", f.name));
            }
            // NaN and infinities are refused before anything runs (TOML, SSP and --set alike).
            for (name, value) in &f.parameters {
                if let toml::Value::Float(x) = value
                    && !x.is_finite()
                {
                    return bad(format!(
                        "parameter {}.{name} = {x:?} is not a finite number",
                        f.name
                    ));
                }
            }
        }
        Ok(())
    }

    /// Number of communication steps (checked by [`step_count`] when the system was read).
    pub fn n_steps(&self) -> usize {
        ((self.stop_time - self.start_time) / self.step).round() as usize
    }

    /// The absolute path of an FMU's archive.
    pub fn fmu_path(&self, f: &FmuConfig) -> PathBuf {
        if f.path.is_absolute() {
            f.path.clone()
        } else {
            self.origin.base_dir.join(&f.path)
        }
    }

    /// Applies `--set` overrides (FMU parameters; `master.step`, `master.stop_time`).
    pub fn apply(&mut self, overrides: &[Override]) -> Result<()> {
        for o in overrides {
            if o.fmu == "master" {
                let v: f64 = o
                    .value
                    .parse()
                    .ok()
                    .filter(|v: &f64| v.is_finite())
                    .ok_or_else(|| {
                        Error::config(
                            "--set",
                            format!("master.{} = {:?} is not a finite number", o.var, o.value),
                        )
                    })?;
                match o.var.as_str() {
                    "step" => self.step = v,
                    "stop_time" => self.stop_time = v,
                    "start_time" => self.start_time = v,
                    other => {
                        return Err(Error::config(
                            "--set",
                            format!(
                                "unknown master setting \"{other}\" (step, stop_time, start_time)"
                            ),
                        ));
                    }
                }
                continue;
            }
            let f = self
                .fmu
                .iter_mut()
                .find(|f| f.name == o.fmu)
                .ok_or_else(|| {
                    Error::config("--set", format!("no FMU named \"{}\" in the system", o.fmu))
                })?;
            let value = parse_value(&o.value);
            f.parameters.insert(o.var.clone(), value);
        }
        self.check()
    }
}

/// The most communication steps one run may have. A run records every step in memory (8 bytes
/// per recorded column, 1.6 GB for the paper loop's 20 columns at this limit), so a mistyped
/// step or stop time is refused up front instead of running out of memory or time.
pub const MAX_STEPS: usize = 10_000_000;

/// The number of communication steps of `step` from `start` to `stop`: a whole number from 1 to
/// [`MAX_STEPS`], else a message that says which condition failed. The run ends exactly at the
/// stop time (the times are `start + k step`), so the interval must be a whole number of steps
/// (to a relative 1e-9).
pub fn step_count(start: f64, stop: f64, step: f64) -> std::result::Result<usize, String> {
    use crate::error::short as g;
    if !(step.is_finite() && step > 0.0) {
        return Err(format!("step = {} must be positive", g(step)));
    }
    if !(start.is_finite() && stop.is_finite() && stop > start) {
        return Err(format!(
            "stop_time = {} must be after start_time = {}",
            g(stop),
            g(start)
        ));
    }
    let steps = (stop - start) / step;
    let span = format!("from {} to {} s", g(start), g(stop));
    if steps < 0.5 {
        return Err(format!(
            "step = {} s is longer than the run {span}: not one communication step",
            g(step)
        ));
    }
    if steps > MAX_STEPS as f64 {
        return Err(format!(
            "{} communication steps of {} s {span}: more than the {MAX_STEPS} one run may have",
            g(steps.round()),
            g(step)
        ));
    }
    let n = steps.round();
    if (steps - n).abs() > 1e-9 * n {
        return Err(format!(
            "the run {span} is not a whole number of steps of {} s ({}); the nearest stop times \
             are {} and {} s",
            g(step),
            g(steps),
            g(start + steps.floor() * step),
            g(start + steps.ceil() * step)
        ));
    }
    Ok(n as usize)
}

fn parse_value(s: &str) -> toml::Value {
    if let Ok(i) = s.parse::<i64>() {
        toml::Value::Integer(i)
    } else if let Ok(x) = s.parse::<f64>() {
        toml::Value::Float(x)
    } else if let Ok(b) = s.parse::<bool>() {
        toml::Value::Boolean(b)
    } else {
        toml::Value::String(s.to_string())
    }
}
