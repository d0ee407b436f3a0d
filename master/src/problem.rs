//! A tuning problem declared in a file (docs/problems.md): the decision variables (FMU
//! parameters with bounds), the objectives and constraints as measures of recorded signals, and
//! an optional early stop. Plain data: it is read and checked once, resolved against a system,
//! and then scores recorded runs; a worker process can take it as it is.
//!
//! A measure is taken on the error e_k = r_k - y_k of each signal y with its reference r (or on
//! y itself without a reference), over the recorded samples t_0..t_N (only those at t >= `after`),
//! and summed over the signals:
//! - integrals (iae, ise, itae, itse) by the trapezoid rule over consecutive samples;
//! - the others (rmse, mean_abs, max_abs, final_abs, overshoot, settling_time, as
//!   docs/problems.md defines them) over the samples, but over the N held steps t_0..t_{N-1}
//!   for an output of a sampled FMU (its value at t_k holds over [t_k, t_k + h)).
//!
//! The paper's step 2 is `master/problems/paper.toml`: f1 (Eq. 19) is `itae` of q_i against
//! q_ref_i, f2 (Eq. 20) `mean_abs` of the controller's held tau_i.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use cosim::runner::{RunResult, StepControl, System};
use cosim::system::{RecordConfig, SystemConfig};

/// Samples at `t >= after - AFTER_TOLERANCE` count as after (a grid time may be a rounding
/// below the value written in the file).
const AFTER_TOLERANCE: f64 = 1e-12;

/// Settling band, as a share of the step |r_N - y_0|, when `band` is not given.
pub const DEFAULT_SETTLING_SHARE: f64 = 0.02;

/// What is measured of a signal's error.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Measure {
    /// integral of |e| dt
    Iae,
    /// integral of e^2 dt
    Ise,
    /// integral of t |e| dt (the paper's f1, Eq. 19)
    Itae,
    /// integral of t e^2 dt
    Itse,
    /// sqrt(mean e^2)
    Rmse,
    /// mean |e| (the paper's f2 on the torques, Eq. 20)
    MeanAbs,
    /// max |e|
    MaxAbs,
    /// |e| at the last sample
    FinalAbs,
    /// the largest excursion of y past r in the direction of the step, 0 if none
    Overshoot,
    /// the first time from which |e| stays within the band
    SettlingTime,
}

impl Measure {
    /// Every measure, as the file names it.
    pub const ALL: [Measure; 10] = [
        Measure::Iae,
        Measure::Ise,
        Measure::Itae,
        Measure::Itse,
        Measure::Rmse,
        Measure::MeanAbs,
        Measure::MaxAbs,
        Measure::FinalAbs,
        Measure::Overshoot,
        Measure::SettlingTime,
    ];

    /// The measure's name in a problem file.
    pub fn name(self) -> &'static str {
        match self {
            Measure::Iae => "iae",
            Measure::Ise => "ise",
            Measure::Itae => "itae",
            Measure::Itse => "itse",
            Measure::Rmse => "rmse",
            Measure::MeanAbs => "mean_abs",
            Measure::MaxAbs => "max_abs",
            Measure::FinalAbs => "final_abs",
            Measure::Overshoot => "overshoot",
            Measure::SettlingTime => "settling_time",
        }
    }

    fn from_name(name: &str) -> Option<Self> {
        Measure::ALL.into_iter().find(|m| m.name() == name)
    }

    /// Whether the running value can only grow while a run goes on (an integral of a
    /// non-negative integrand), so that passing a bound early decides the run.
    pub fn never_decreases(self) -> bool {
        matches!(
            self,
            Measure::Iae | Measure::Ise | Measure::Itae | Measure::Itse
        )
    }

    /// The integrand of an integral measure at time `t` for error `e`, summed over the signals
    /// by the caller.
    fn integrand(self, t: f64, e: f64) -> f64 {
        match self {
            Measure::Iae => e.abs(),
            Measure::Ise => e * e,
            Measure::Itae => t * e.abs(),
            Measure::Itse => t * e * e,
            _ => f64::NAN,
        }
    }
}

/// How a variable is searched.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Scale {
    /// Uniformly between the bounds.
    #[default]
    Linear,
    /// In ln space (both bounds > 0).
    Log,
}

/// A decision variable: an FMU parameter set before initialization.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Variable {
    /// `fmu.parameter`.
    pub var: String,
    /// Its name in result files (default: the part after the FMU's name).
    pub name: String,
    /// Lower bound.
    pub lower: f64,
    /// Upper bound.
    pub upper: f64,
    /// Search scale.
    pub scale: Scale,
}

impl Variable {
    /// The bounds in search space (ln for a log scale).
    pub fn search_bounds(&self) -> (f64, f64) {
        match self.scale {
            Scale::Linear => (self.lower, self.upper),
            Scale::Log => (self.lower.ln(), self.upper.ln()),
        }
    }

    /// The parameter value of search-space coordinate `s`.
    pub fn value(&self, s: f64) -> f64 {
        match self.scale {
            Scale::Linear => s,
            Scale::Log => s.exp(),
        }
    }
}

/// What a signal is measured against.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum Reference {
    /// A constant.
    Value(f64),
    /// An FMU variable (`fmu.variable`), recorded.
    Variable(String),
}

/// An objective or a constraint: a measure of signals, with optional bounds.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Criterion {
    /// Its name in result files (an objective's `name`; a constraint's, or `c1`, `c2`, ...).
    pub name: String,
    /// What is measured.
    pub measure: Measure,
    /// The signals (`fmu.variable`), summed over.
    pub signal: Vec<String>,
    /// One per signal, if given.
    pub reference: Option<Vec<Reference>>,
    /// Only samples at t >= after (s).
    pub after: Option<f64>,
    /// The criterion must stay at or below this.
    pub upper: Option<f64>,
    /// The criterion must stay at or above this.
    pub lower: Option<f64>,
    /// Settling band (absolute, in the signal's unit), for `settling_time`.
    pub band: Option<f64>,
}

/// Stop a run once the running value of an objective passes a bound.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct EarlyStop {
    /// Index of the objective in [`Problem::objectives`].
    pub objective: usize,
    /// The bound.
    pub above: f64,
}

/// A tuning problem.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Problem {
    /// Where it was read from (for messages).
    pub origin: String,
    /// The system file (absolute or relative to the working folder), or the embedded paper
    /// loop when `None`.
    pub system: Option<PathBuf>,
    /// The decision vector, in order.
    pub variables: Vec<Variable>,
    /// Minimised, in order.
    pub objectives: Vec<Criterion>,
    /// Further constraints, in order.
    pub constraints: Vec<Criterion>,
    /// The early stop.
    pub early_stop: Option<EarlyStop>,
}

// ---- reading -------------------------------------------------------------------------------

type S<T> = toml::Spanned<T>;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawProblem {
    system: Option<S<String>>,
    #[serde(default)]
    variable: Vec<S<RawVariable>>,
    #[serde(default)]
    objective: Vec<S<RawCriterion>>,
    #[serde(default)]
    constraint: Vec<S<RawCriterion>>,
    early_stop: Option<S<RawEarlyStop>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawVariable {
    var: S<String>,
    name: Option<S<String>>,
    lower: S<f64>,
    upper: S<f64>,
    scale: Option<S<String>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawCriterion {
    name: Option<S<String>>,
    measure: S<String>,
    signal: S<Vec<String>>,
    reference: Option<S<Vec<RawReference>>>,
    after: Option<S<f64>>,
    upper: Option<S<f64>>,
    lower: Option<S<f64>>,
    band: Option<S<f64>>,
}

#[derive(Deserialize)]
#[serde(untagged)]
enum RawReference {
    Value(f64),
    Variable(String),
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawEarlyStop {
    objective: S<String>,
    above: S<f64>,
}

/// Turns byte offsets of a text into 1-based line numbers.
struct Lines<'a>(&'a str);

impl Lines<'_> {
    fn of(&self, offset: usize) -> usize {
        1 + self.0.as_bytes()[..offset.min(self.0.len())]
            .iter()
            .filter(|&&b| b == b'\n')
            .count()
    }
}

impl Problem {
    /// Reads a problem file; a relative `system` is taken relative to the file's folder.
    pub fn from_file(path: &Path) -> Result<Self> {
        let label = path.display().to_string();
        let text = std::fs::read_to_string(path)
            .map_err(|e| Error::config(&label, format!("cannot read the problem file: {e}")))?;
        let mut problem = Problem::parse(&text, &label)?;
        if let Some(system) = &problem.system
            && system.is_relative()
        {
            let folder = path.parent().unwrap_or(Path::new(""));
            problem.system = Some(folder.join(system));
        }
        Ok(problem)
    }

    /// Reads a problem from its text; `origin` names it in messages. Checks everything that
    /// needs no system: bounds, measures, references, the early stop.
    pub fn parse(text: &str, origin: &str) -> Result<Self> {
        let raw: RawProblem = toml::from_str(text)
            .map_err(|e| Error::config(origin, format!("not a valid problem file: {e}")))?;
        let lines = Lines(text);
        let at = |span: std::ops::Range<usize>, key: &str, message: String| {
            Error::config(
                origin,
                format!("line {}, `{key}`: {message}", lines.of(span.start)),
            )
        };
        if raw.variable.is_empty() {
            return Err(Error::config(
                origin,
                "no [[variable]]: a problem needs at least one decision variable",
            ));
        }
        let mut variables: Vec<Variable> = Vec::new();
        for v in &raw.variable {
            let v = v.get_ref();
            let var = v.var.get_ref().clone();
            let Some((_, short)) = var.split_once('.') else {
                return Err(at(
                    v.var.span(),
                    "var",
                    format!("\"{var}\" is not of the form fmu.parameter"),
                ));
            };
            let name = v
                .name
                .as_ref()
                .map(|n| n.get_ref().clone())
                .unwrap_or_else(|| short.to_string());
            let (lower, upper) = (*v.lower.get_ref(), *v.upper.get_ref());
            for (value, key, span) in [
                (lower, "lower", v.lower.span()),
                (upper, "upper", v.upper.span()),
            ] {
                if !value.is_finite() {
                    return Err(at(span, key, format!("{value} is not a finite number")));
                }
            }
            if lower > upper {
                return Err(at(
                    v.lower.span(),
                    "lower",
                    format!("lower = {lower} is above upper = {upper} (of {var})"),
                ));
            }
            let scale = match v.scale.as_ref().map(|s| s.get_ref().as_str()) {
                None | Some("linear") => Scale::Linear,
                Some("log") => Scale::Log,
                Some(other) => {
                    let span = v.scale.as_ref().map(S::span).unwrap_or_default();
                    return Err(at(
                        span,
                        "scale",
                        format!("\"{other}\" is neither \"linear\" nor \"log\""),
                    ));
                }
            };
            if scale == Scale::Log && lower <= 0.0 {
                return Err(at(
                    v.lower.span(),
                    "lower",
                    format!("a log scale needs lower > 0, not {lower} (of {var})"),
                ));
            }
            if let Some(first) = variables.iter().find(|w| w.var == var || w.name == name) {
                return Err(at(
                    v.var.span(),
                    "var",
                    format!(
                        "{var} (named {name}) repeats the variable {} (named {})",
                        first.var, first.name
                    ),
                ));
            }
            variables.push(Variable {
                var,
                name,
                lower,
                upper,
                scale,
            });
        }
        if raw.objective.is_empty() {
            return Err(Error::config(
                origin,
                "no [[objective]]: a problem needs at least one objective",
            ));
        }
        let objectives = raw
            .objective
            .iter()
            .enumerate()
            .map(|(i, c)| criterion(c.get_ref(), &format!("f{}", i + 1), true, &at))
            .collect::<Result<Vec<_>>>()?;
        let constraints = raw
            .constraint
            .iter()
            .enumerate()
            .map(|(i, c)| criterion(c.get_ref(), &format!("c{}", i + 1), false, &at))
            .collect::<Result<Vec<_>>>()?;
        for (i, c) in objectives.iter().chain(&constraints).enumerate() {
            if objectives
                .iter()
                .chain(&constraints)
                .take(i)
                .any(|d| d.name == c.name)
            {
                return Err(Error::config(
                    origin,
                    format!("two objectives or constraints are named \"{}\"", c.name),
                ));
            }
        }
        let early_stop = match &raw.early_stop {
            None => None,
            Some(s) => {
                let s = s.get_ref();
                let wanted = s.objective.get_ref();
                let Some(objective) = objectives.iter().position(|o| &o.name == wanted) else {
                    return Err(at(
                        s.objective.span(),
                        "objective",
                        format!(
                            "no objective is named \"{wanted}\" (objectives: {})",
                            names(&objectives)
                        ),
                    ));
                };
                let measure = objectives[objective].measure;
                if !measure.never_decreases() {
                    return Err(at(
                        s.objective.span(),
                        "objective",
                        format!(
                            "\"{wanted}\" is a {} measure, which can decrease while a run goes \
                             on; an early stop needs one that never does (iae, ise, itae, itse)",
                            measure.name()
                        ),
                    ));
                }
                let above = *s.above.get_ref();
                if !above.is_finite() {
                    return Err(at(
                        s.above.span(),
                        "above",
                        format!("{above} is not finite"),
                    ));
                }
                Some(EarlyStop { objective, above })
            }
        };
        Ok(Problem {
            origin: origin.to_string(),
            system: raw.system.map(|s| PathBuf::from(s.into_inner())),
            variables,
            objectives,
            constraints,
            early_stop,
        })
    }

    /// A short fingerprint of what candidates are scored on: the variables, criteria and early
    /// stop, and the system's text (16 hex digits of FNV-1a 64 over their JSON; it detects
    /// mistakes, it is not a cryptographic hash).
    pub fn fingerprint(&self, system_text: &str) -> String {
        let text = serde_json::to_string(&(
            &self.variables,
            &self.objectives,
            &self.constraints,
            &self.early_stop,
            system_text,
        ))
        .unwrap_or_default();
        fingerprint_of(&text)
    }

    /// Number of constraints as the optimiser sees them: one per bound of an objective or a
    /// constraint.
    pub fn n_constraints(&self) -> usize {
        self.constraint_names().len()
    }

    /// The names of the constraints as the optimiser sees them, in its order:
    /// `g_<name>_upper` (value - upper) and `g_<name>_lower` (lower - value) per bound.
    pub fn constraint_names(&self) -> Vec<String> {
        let mut out = Vec::new();
        for c in self.objectives.iter().chain(&self.constraints) {
            if c.upper.is_some() {
                out.push(format!("g_{}_upper", c.name));
            }
            if c.lower.is_some() {
                out.push(format!("g_{}_lower", c.name));
            }
        }
        out
    }

    /// The FMU variables that must be recorded: every signal and variable reference, in order
    /// of first mention.
    pub fn recorded_variables(&self) -> Vec<String> {
        let mut out: Vec<String> = Vec::new();
        for c in self.objectives.iter().chain(&self.constraints) {
            let refs = c.reference.iter().flatten().filter_map(|r| match r {
                Reference::Variable(v) => Some(v),
                Reference::Value(_) => None,
            });
            for v in c.signal.iter().chain(refs) {
                if !out.contains(v) {
                    out.push(v.clone());
                }
            }
        }
        out
    }

    /// Checks the problem against `system` (its FMUs' variables, connections and parameters)
    /// and returns the system's configuration with a recorded column added for every signal not
    /// yet recorded. Refuses an unknown FMU or variable, a decision variable that is not a
    /// parameter or that a connection or the system's parameters set, and an `after` at or past
    /// the stop time.
    pub fn prepare(&self, system: &System) -> Result<SystemConfig> {
        let mut config = system.config().clone();
        let lookup = |path: &str| -> std::result::Result<&'static str, String> {
            system
                .variable(path)
                .map(|v| v.causality)
                .map_err(|e| e.to_string())
        };
        let bad = |m: String| Error::config(&self.origin, m);
        for v in &self.variables {
            let causality = lookup(&v.var)
                .map_err(|e| bad(format!("[[variable]] var = \"{}\": {e}", v.var)))?;
            if causality != "parameter" {
                return Err(bad(format!(
                    "[[variable]] var = \"{}\" is of causality {causality}, not a parameter",
                    v.var
                )));
            }
            if let Some(c) = config.connection.iter().find(|c| c.to == v.var) {
                return Err(bad(format!(
                    "[[variable]] var = \"{}\" is set by the connection from {}: a connection \
                     would override every candidate's value",
                    v.var, c.from
                )));
            }
            let (fmu, name) = v.var.split_once('.').unwrap_or_default();
            if config
                .fmu
                .iter()
                .any(|f| f.name == fmu && f.parameters.contains_key(name))
            {
                return Err(bad(format!(
                    "[[variable]] var = \"{}\" is given a value by the system (its parameters \
                     or a --set), which every candidate's value replaces: remove it",
                    v.var
                )));
            }
        }
        for c in self.objectives.iter().chain(&self.constraints) {
            for v in &c.signal {
                lookup(v).map_err(|e| bad(format!("\"{}\": signal \"{v}\": {e}", c.name)))?;
            }
            for r in c.reference.iter().flatten() {
                if let Reference::Variable(v) = r {
                    lookup(v)
                        .map_err(|e| bad(format!("\"{}\": reference \"{v}\": {e}", c.name)))?;
                }
            }
            if let Some(after) = c.after
                && after >= config.stop_time
            {
                return Err(bad(format!(
                    "\"{}\": after = {after} s is not before the stop time {} s",
                    c.name, config.stop_time
                )));
            }
        }
        for v in self.recorded_variables() {
            if !config.record.iter().any(|r| r.var == v) {
                config.record.push(RecordConfig {
                    var: v,
                    column: None,
                });
            }
        }
        Ok(config)
    }

    /// Resolves the signals to the recorded columns of `system`, which must be the system of
    /// the configuration [`Problem::prepare`] returned.
    pub fn resolve(&self, system: &System) -> Result<Resolved> {
        let config = system.config();
        let columns = system.run_columns();
        let column_of = |var: &str| -> Result<usize> {
            let name = recorded_column(config, var)
                .ok_or_else(|| Error::config(&self.origin, format!("\"{var}\" is not recorded")))?;
            columns.iter().position(|c| *c == name).ok_or_else(|| {
                Error::config(
                    &self.origin,
                    format!("column \"{name}\" of {var} is missing"),
                )
            })
        };
        let sampled = |var: &str| {
            let fmu = var.split_once('.').map(|x| x.0).unwrap_or_default();
            config.fmu.iter().any(|f| f.name == fmu && f.sampled)
        };
        let resolve = |c: &Criterion| -> Result<ResolvedCriterion> {
            let mut terms = Vec::new();
            for (j, s) in c.signal.iter().enumerate() {
                let reference = match c.reference.as_ref().map(|r| &r[j]) {
                    None => Target::None,
                    Some(Reference::Value(v)) => Target::Value(*v),
                    Some(Reference::Variable(v)) => Target::Column(column_of(v)?),
                };
                terms.push(Term {
                    signal: column_of(s)?,
                    reference,
                    held: sampled(s),
                });
            }
            Ok(ResolvedCriterion {
                measure: c.measure,
                terms,
                after: c.after.unwrap_or(f64::NEG_INFINITY),
                band: c.band,
            })
        };
        Ok(Resolved {
            objectives: self.objectives.iter().map(resolve).collect::<Result<_>>()?,
            constraints: self
                .constraints
                .iter()
                .map(resolve)
                .collect::<Result<_>>()?,
        })
    }
}

/// The column name under which `config` records the variable `var` (`fmu.variable`), if it
/// records it.
pub fn recorded_column(config: &SystemConfig, var: &str) -> Option<String> {
    config
        .record
        .iter()
        .find(|r| r.var == var)
        .map(|r| r.column_name().to_string())
}

/// The unit of criterion `c` of a problem on the system `config`, for the axes of its figures:
/// from its measure and the unit the FMU declares for its first signal (its modelDescription),
/// e.g. `rad s^2` for the ITAE of an angle; "unit of SIGNAL" where the FMU declares none.
pub fn criterion_unit(config: &SystemConfig, c: &Criterion) -> String {
    let signal = c.signal.first().map(String::as_str).unwrap_or("");
    let unit = signal
        .split_once('.')
        .and_then(|(fmu, var)| {
            let f = config.fmu.iter().find(|f| f.name == fmu)?;
            cosim::ssp::variable_unit(&config.fmu_path(f), var)
        })
        .map(|u| u.replace('.', " "))
        .unwrap_or_else(|| format!("unit of {signal}"));
    let squared = if unit.contains(' ') {
        format!("({unit})^2")
    } else {
        format!("{unit}^2")
    };
    match c.measure {
        Measure::Iae => format!("{unit} s"),
        Measure::Ise => format!("{squared} s"),
        Measure::Itae => format!("{unit} s^2"),
        Measure::Itse => format!("{squared} s^2"),
        Measure::SettlingTime => "s".into(),
        Measure::Rmse
        | Measure::MeanAbs
        | Measure::MaxAbs
        | Measure::FinalAbs
        | Measure::Overshoot => unit,
    }
}

/// 16 hex digits of FNV-1a 64 over `text`: a fingerprint that detects mistakes (another
/// problem, another system), not a cryptographic hash.
pub fn fingerprint_of(text: &str) -> String {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in text.bytes() {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    format!("{h:016x}")
}

fn names(list: &[Criterion]) -> String {
    list.iter()
        .map(|c| c.name.as_str())
        .collect::<Vec<_>>()
        .join(", ")
}

fn criterion(
    c: &RawCriterion,
    default_name: &str,
    objective: bool,
    at: &dyn Fn(std::ops::Range<usize>, &str, String) -> Error,
) -> Result<Criterion> {
    let name = c
        .name
        .as_ref()
        .map(|n| n.get_ref().clone())
        .unwrap_or_else(|| default_name.to_string());
    let measure = Measure::from_name(c.measure.get_ref()).ok_or_else(|| {
        at(
            c.measure.span(),
            "measure",
            format!(
                "unknown measure \"{}\" (one of {})",
                c.measure.get_ref(),
                Measure::ALL.map(Measure::name).join(", ")
            ),
        )
    })?;
    let signal = c.signal.get_ref().clone();
    if signal.is_empty() {
        return Err(at(c.signal.span(), "signal", "the list is empty".into()));
    }
    if let Some(bad) = signal.iter().find(|s| !s.contains('.')) {
        return Err(at(
            c.signal.span(),
            "signal",
            format!("\"{bad}\" is not of the form fmu.variable"),
        ));
    }
    let reference = match &c.reference {
        None => None,
        Some(r) => {
            if r.get_ref().len() != signal.len() {
                return Err(at(
                    r.span(),
                    "reference",
                    format!(
                        "{} references for {} signals: give one per signal",
                        r.get_ref().len(),
                        signal.len()
                    ),
                ));
            }
            let mut out = Vec::new();
            for x in r.get_ref() {
                out.push(match x {
                    RawReference::Value(v) if !v.is_finite() => {
                        return Err(at(r.span(), "reference", format!("{v} is not finite")));
                    }
                    RawReference::Value(v) => Reference::Value(*v),
                    RawReference::Variable(s) if !s.contains('.') => {
                        return Err(at(
                            r.span(),
                            "reference",
                            format!("\"{s}\" is neither a number nor of the form fmu.variable"),
                        ));
                    }
                    RawReference::Variable(s) => Reference::Variable(s.clone()),
                });
            }
            Some(out)
        }
    };
    let finite = |x: &Option<S<f64>>, key: &str| -> Result<Option<f64>> {
        match x {
            Some(v) if !v.get_ref().is_finite() => Err(at(
                v.span(),
                key,
                format!("{} is not a finite number", v.get_ref()),
            )),
            Some(v) => Ok(Some(*v.get_ref())),
            None => Ok(None),
        }
    };
    let after = finite(&c.after, "after")?;
    let upper = finite(&c.upper, "upper")?;
    let lower = finite(&c.lower, "lower")?;
    let band = finite(&c.band, "band")?;
    if let (Some(l), Some(u)) = (lower, upper)
        && l > u
    {
        let span = c.lower.as_ref().map(S::span).unwrap_or_default();
        return Err(at(
            span,
            "lower",
            format!("lower = {l} is above upper = {u}"),
        ));
    }
    if !objective && upper.is_none() && lower.is_none() {
        return Err(at(
            c.measure.span(),
            "upper",
            format!("the constraint \"{name}\" has neither upper nor lower"),
        ));
    }
    if let Some(b) = &c.band {
        if measure != Measure::SettlingTime {
            return Err(at(
                b.span(),
                "band",
                "only settling_time takes a band".into(),
            ));
        }
        if *b.get_ref() <= 0.0 {
            return Err(at(
                b.span(),
                "band",
                format!("{} is not positive", b.get_ref()),
            ));
        }
    }
    Ok(Criterion {
        name,
        measure,
        signal,
        reference,
        after,
        upper,
        lower,
        band,
    })
}

// ---- measuring -----------------------------------------------------------------------------

/// What a signal is compared with, resolved.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
enum Target {
    None,
    Value(#[serde(with = "f64_bits")] f64),
    Column(usize),
}

/// One signal of a criterion, resolved to columns.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
struct Term {
    signal: usize,
    reference: Target,
    /// An output of a sampled FMU: its value at t_k holds over [t_k, t_k+1).
    held: bool,
}

impl Term {
    /// The error r - y of `row` (y itself without a reference).
    fn error(&self, row: &[f64]) -> f64 {
        let y = row[self.signal];
        match self.reference {
            Target::None => y,
            Target::Value(r) => r - y,
            Target::Column(c) => row[c] - y,
        }
    }
}

/// A criterion resolved to columns.
///
/// It crosses to a worker process as JSON with every float as its bits, so that the worker
/// measures exactly what this process would.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ResolvedCriterion {
    measure: Measure,
    terms: Vec<Term>,
    #[serde(with = "f64_bits")]
    after: f64,
    #[serde(with = "option_f64_bits")]
    band: Option<f64>,
}

/// A problem's criteria resolved to the columns of a system's runs.
#[derive(Clone, Debug, PartialEq)]
pub struct Resolved {
    /// In the order of [`Problem::objectives`].
    pub objectives: Vec<ResolvedCriterion>,
    /// In the order of [`Problem::constraints`].
    pub constraints: Vec<ResolvedCriterion>,
}

impl ResolvedCriterion {
    /// The criterion's value on the rows of `run` (complete or partial).
    pub fn measure(&self, run: &RunResult) -> f64 {
        self.terms.iter().map(|t| self.measure_term(t, run)).sum()
    }

    fn measure_term(&self, term: &Term, run: &RunResult) -> f64 {
        let n_rows = run.n_rows();
        let after = self.after - AFTER_TOLERANCE;
        // The samples taken: t >= after, and for a held signal not the last (it repeats the
        // value held over the last step).
        let last = if term.held {
            n_rows.saturating_sub(1)
        } else {
            n_rows
        };
        let samples = || (0..last).map(|k| run.row(k)).filter(move |r| r[0] >= after);
        match self.measure {
            Measure::Iae | Measure::Ise | Measure::Itae | Measure::Itse => {
                let mut sum = 0.0;
                let mut prev: Option<(f64, f64)> = None;
                for row in (0..n_rows).map(|k| run.row(k)).filter(|r| r[0] >= after) {
                    let (t, y) = (row[0], self.measure.integrand(row[0], term.error(row)));
                    if let Some((t0, y0)) = prev {
                        sum += 0.5 * (t - t0) * (y0 + y);
                    }
                    prev = Some((t, y));
                }
                sum
            }
            Measure::Rmse => {
                let (mut sq, mut n) = (0.0, 0usize);
                for row in samples() {
                    let e = term.error(row);
                    sq += e * e;
                    n += 1;
                }
                (sq / n.max(1) as f64).sqrt()
            }
            Measure::MeanAbs => {
                let (mut sum, mut n) = (0.0, 0usize);
                for row in samples() {
                    sum += term.error(row).abs();
                    n += 1;
                }
                sum / n.max(1) as f64
            }
            Measure::MaxAbs => samples().map(|r| term.error(r).abs()).fold(0.0, f64::max),
            Measure::FinalAbs => samples().next_back().map_or(0.0, |r| term.error(r).abs()),
            Measure::Overshoot => {
                let rows: Vec<&[f64]> = samples().collect();
                let (Some(first), Some(end)) = (rows.first(), rows.last()) else {
                    return 0.0;
                };
                // The step's direction: from the first value towards the final reference.
                let reference_at_end = end[term.signal] + term.error(end);
                let direction = (reference_at_end - first[term.signal]).signum();
                rows.iter()
                    .map(|r| -direction * term.error(r))
                    .fold(0.0, f64::max)
            }
            Measure::SettlingTime => {
                let rows: Vec<&[f64]> = samples().collect();
                let (Some(first), Some(end)) = (rows.first(), rows.last()) else {
                    return 0.0;
                };
                let reference_at_end = end[term.signal] + term.error(end);
                let band = self.band.unwrap_or(
                    DEFAULT_SETTLING_SHARE * (reference_at_end - first[term.signal]).abs(),
                );
                // The time of the first sample after the last one outside the band; the end
                // time if even the last is outside (the run never settled).
                match rows.iter().rposition(|r| term.error(r).abs() > band) {
                    None => first[0],
                    Some(k) if k + 1 < rows.len() => rows[k + 1][0],
                    Some(_) => end[0],
                }
            }
        }
    }

    /// The running value while a run goes on, for an early stop (integral measures only).
    pub fn running(&self) -> RunningIntegral {
        RunningIntegral {
            criterion: self.clone(),
            last: None,
            value: 0.0,
        }
    }
}

/// The running value of an integral criterion: the trapezoid rule on the integrand summed over
/// the signals, one recorded row at a time.
#[derive(Clone, Debug)]
pub struct RunningIntegral {
    criterion: ResolvedCriterion,
    last: Option<(f64, f64)>,
    /// The value so far.
    pub value: f64,
}

impl RunningIntegral {
    /// Adds a recorded row (time first).
    pub fn push(&mut self, row: &[f64]) {
        let t = row[0];
        if t < self.criterion.after - AFTER_TOLERANCE {
            return;
        }
        let c = &self.criterion;
        let y = match c.measure {
            Measure::Itae => t * c.terms.iter().map(|s| s.error(row).abs()).sum::<f64>(),
            Measure::Itse => t * c.terms.iter().map(|s| s.error(row).powi(2)).sum::<f64>(),
            m => c
                .terms
                .iter()
                .map(|s| m.integrand(t, s.error(row)))
                .sum::<f64>(),
        };
        if let Some((t0, y0)) = self.last {
            self.value += 0.5 * (t - t0) * (y0 + y);
        }
        self.last = Some((t, y));
    }
}

/// The early-stop rule of a problem, resolved to a system's columns: plain data that a worker
/// process takes with each run (docs/problems.md, "Scoring").
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct StopRule {
    criterion: ResolvedCriterion,
    /// A run stops at the first row where the running value is above this.
    #[serde(with = "f64_bits")]
    pub above: f64,
}

impl StopRule {
    /// The paper's early stop (docs/model.md 3.4): the running ITAE of the errors of the
    /// `(signal, reference)` column pairs, summed, above `above`.
    pub fn itae_of_columns(pairs: &[(usize, usize)], above: f64) -> StopRule {
        StopRule {
            criterion: ResolvedCriterion {
                measure: Measure::Itae,
                terms: pairs
                    .iter()
                    .map(|&(signal, reference)| Term {
                        signal,
                        reference: Target::Column(reference),
                        held: false,
                    })
                    .collect(),
                after: f64::NEG_INFINITY,
                band: None,
            },
            above,
        }
    }

    /// Refuses a rule that reads a column past `n_columns` (a rule of another system).
    pub fn check_columns(&self, n_columns: usize) -> std::result::Result<(), String> {
        let c = &self.criterion;
        let widest = c
            .terms
            .iter()
            .map(|t| match t.reference {
                Target::Column(r) => t.signal.max(r),
                _ => t.signal,
            })
            .max()
            .unwrap_or(0);
        if widest >= n_columns || !c.measure.never_decreases() {
            return Err(format!(
                "the early-stop rule reads column {widest} of a run with {n_columns} columns, \
                 or does not measure an integral"
            ));
        }
        Ok(())
    }

    /// The same rule with another bound (a scenario's share of an aggregate's bound).
    pub fn with_above(&self, above: f64) -> StopRule {
        StopRule {
            criterion: self.criterion.clone(),
            above,
        }
    }

    /// The observer of a run: stops once the running value passes the bound.
    pub fn observer(&self) -> impl FnMut(usize, &[f64]) -> StepControl + use<> {
        let mut running = self.criterion.running();
        let above = self.above;
        move |_, row| {
            running.push(row);
            if running.value > above {
                StepControl::Stop
            } else {
                StepControl::Continue
            }
        }
    }
}

impl Resolved {
    /// The early-stop rule of `problem` (of which this is the resolution), if it has one.
    pub fn stop_rule(&self, problem: &Problem) -> Option<StopRule> {
        let stop = problem.early_stop.as_ref()?;
        Some(StopRule {
            criterion: self.objectives.get(stop.objective)?.clone(),
            above: stop.above,
        })
    }
}

/// Serde of an f64 as its bits (exact through JSON).
mod f64_bits {
    use serde::{Deserialize, Deserializer, Serializer};

    pub fn serialize<S: Serializer>(x: &f64, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_u64(x.to_bits())
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
        u64::deserialize(d).map(f64::from_bits)
    }
}

/// Serde of an optional f64 as its bits.
mod option_f64_bits {
    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    pub fn serialize<S: Serializer>(x: &Option<f64>, s: S) -> Result<S::Ok, S::Error> {
        x.map(f64::to_bits).serialize(s)
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Option<f64>, D::Error> {
        Option::<u64>::deserialize(d).map(|b| b.map(f64::from_bits))
    }
}

// ---- scoring -------------------------------------------------------------------------------

/// The objective that a failed run gets, times (2 - the share of the run simulated) for the
/// first objective, so that longer failing runs rank better.
pub const FAILED_OBJECTIVE: f64 = 1e6;
/// The violation of a failed run's first constraint, times (2 - the share simulated).
pub const FAILED_VIOLATION: f64 = 1000.0;

/// The values of a problem's criteria on one run (or aggregated over scenarios).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Measured {
    /// In the order of [`Problem::objectives`].
    pub objectives: Vec<f64>,
    /// In the order of [`Problem::constraints`].
    pub constraints: Vec<f64>,
}

impl Resolved {
    /// Every criterion's value on the rows of `run`.
    pub fn measure(&self, run: &RunResult) -> Measured {
        Measured {
            objectives: self.objectives.iter().map(|c| c.measure(run)).collect(),
            constraints: self.constraints.iter().map(|c| c.measure(run)).collect(),
        }
    }
}

impl Measured {
    /// Whether every value is a finite number.
    pub fn is_finite(&self) -> bool {
        self.objectives
            .iter()
            .chain(&self.constraints)
            .all(|v| v.is_finite())
    }
}

impl Problem {
    /// The optimiser's view of a run: the objectives, and the constraints as violations (> 0
    /// violated): for each objective with bounds, then each constraint, `value - upper` and
    /// `lower - value`. A run stopped early (it passed the early-stop bound) adds `above` times
    /// the share it did not simulate to its objective's upper-bound violation, so that a run
    /// that fails sooner ranks worse. A failed run (`None`, or a value that is not finite) gets
    /// the sentinels [`FAILED_OBJECTIVE`] and [`FAILED_VIOLATION`] scaled by (2 - `fraction`).
    pub fn evaluation(
        &self,
        measured: Option<&Measured>,
        fraction: f64,
        stopped_early: bool,
    ) -> optim::problem::Evaluation {
        let n_constr = self.n_constraints();
        let Some(m) = measured.filter(|m| m.is_finite()) else {
            let mut objectives = vec![FAILED_OBJECTIVE; self.objectives.len()];
            objectives[0] = FAILED_OBJECTIVE * (2.0 - fraction);
            let mut violations = vec![0.0; n_constr];
            if let Some(first) = violations.first_mut() {
                *first = FAILED_VIOLATION * (2.0 - fraction);
            }
            return optim::problem::Evaluation::constrained(objectives, violations);
        };
        let mut violations = Vec::with_capacity(n_constr);
        let values = m.objectives.iter().chain(&m.constraints);
        for (i, (c, &v)) in self
            .objectives
            .iter()
            .chain(&self.constraints)
            .zip(values)
            .enumerate()
        {
            if let Some(upper) = c.upper {
                let unsimulated = match &self.early_stop {
                    Some(s) if stopped_early && s.objective == i => s.above * (1.0 - fraction),
                    _ => 0.0,
                };
                violations.push(v - upper + unsimulated);
            }
            if let Some(lower) = c.lower {
                violations.push(lower - v);
            }
        }
        optim::problem::Evaluation::constrained(m.objectives.clone(), violations)
    }
}

/// The paper's step 2 as a problem file (docs/problems.md).
pub const PAPER: &str = include_str!("../problems/paper.toml");
/// The paper's step 2 with the tracking constraint max |q_ref_i - q_i| <= 1 deg on every joint.
pub const PAPER_USABLE: &str = include_str!("../problems/paper_usable.toml");

#[cfg(test)]
mod tests {
    use super::*;

    /// A run of columns time, y, r from samples.
    fn run(samples: &[(f64, f64, f64)]) -> RunResult {
        RunResult {
            columns: vec!["time".into(), "y".into(), "r".into()],
            data: samples.iter().flat_map(|&(t, y, r)| [t, y, r]).collect(),
            complete: true,
            stopped_by_observer: false,
            error: None,
            terminated_by: None,
        }
    }

    fn criterion(measure: Measure, held: bool, band: Option<f64>) -> ResolvedCriterion {
        ResolvedCriterion {
            measure,
            terms: vec![Term {
                signal: 1,
                reference: Target::Column(2),
                held,
            }],
            after: f64::NEG_INFINITY,
            band,
        }
    }

    #[test]
    fn integrals_of_a_first_order_step_response_match_their_closed_forms() {
        // y = 1 - exp(-t), r = 1, so e = exp(-t), on t = 0..5 in steps of 1 ms.
        let h = 1e-3;
        let r = run(&(0..=5000)
            .map(|k| {
                let t = k as f64 * h;
                (t, 1.0 - (-t).exp(), 1.0)
            })
            .collect::<Vec<_>>());
        let e5 = (-5.0f64).exp();
        let e10 = (-10.0f64).exp();
        let cases = [
            (Measure::Iae, 1.0 - e5),
            (Measure::Ise, 0.5 * (1.0 - e10)),
            (Measure::Itae, 1.0 - 6.0 * e5),
            (Measure::Itse, 0.25 * (1.0 - 11.0 * e10)),
            (Measure::MaxAbs, 1.0),
            (Measure::FinalAbs, e5),
            (Measure::Overshoot, 0.0),
            // exp(-t) <= 0.02 from t = ln 50 = 3.912 s: the first sample after it.
            (Measure::SettlingTime, 3.913),
        ];
        for (m, expected) in cases {
            let got = criterion(m, false, None).measure(&r);
            assert!((got - expected).abs() < 1e-6, "{m:?}: {got} vs {expected}");
        }
        // mean and rms of exp(-t) over the samples.
        let n = 5001.0;
        let mean: f64 = (0..=5000).map(|k| (-(k as f64) * h).exp()).sum::<f64>() / n;
        let ms: f64 = (0..=5000).map(|k| (-2.0 * k as f64 * h).exp()).sum::<f64>() / n;
        assert!((criterion(Measure::MeanAbs, false, None).measure(&r) - mean).abs() < 1e-12);
        assert!((criterion(Measure::Rmse, false, None).measure(&r) - ms.sqrt()).abs() < 1e-12);
        // The running integral ends where the integral does.
        let c = criterion(Measure::Itae, false, None);
        let mut running = c.running();
        (0..r.n_rows()).for_each(|k| running.push(r.row(k)));
        assert_eq!(running.value.to_bits(), c.measure(&r).to_bits());
    }

    #[test]
    fn overshoot_and_settling_follow_the_direction_of_the_step() {
        let t = |k: usize| k as f64 * 0.1;
        let up = run(&[0.0, 0.5, 1.2, 0.9, 1.05, 1.0]
            .iter()
            .enumerate()
            .map(|(k, &y)| (t(k), y, 1.0))
            .collect::<Vec<_>>());
        let down = run(&[2.0, 1.5, 0.8, 1.1, 1.0]
            .iter()
            .enumerate()
            .map(|(k, &y)| (t(k), y, 1.0))
            .collect::<Vec<_>>());
        let overshoot = criterion(Measure::Overshoot, false, None);
        assert!((overshoot.measure(&up) - 0.2).abs() < 1e-12);
        assert!((overshoot.measure(&down) - 0.2).abs() < 1e-12);
        // |e| = 1, .5, .2, .1, .05, 0: within 0.06 from the fifth sample on.
        let settling = criterion(Measure::SettlingTime, false, Some(0.06));
        assert_eq!(settling.measure(&up), t(4));
        // Never within 0.01 before the end: the last sample's time.
        let tight = criterion(Measure::SettlingTime, false, Some(0.01));
        assert_eq!(tight.measure(&down), t(4));
        assert_eq!(
            criterion(Measure::SettlingTime, false, Some(0.001)).measure(&up),
            t(5)
        );
    }

    #[test]
    fn a_held_signal_is_measured_over_its_held_steps_and_after_skips_samples() {
        // The last row repeats the value held over the last step: a held mean leaves it out.
        let r = run(&[(0.0, 1.0, 0.0), (0.1, 3.0, 0.0), (0.2, 3.0, 0.0)]);
        assert_eq!(criterion(Measure::MeanAbs, true, None).measure(&r), 2.0);
        assert_eq!(
            criterion(Measure::MeanAbs, false, None).measure(&r),
            7.0 / 3.0
        );
        let mut late = criterion(Measure::MaxAbs, false, None);
        late.after = 0.1;
        let r = run(&[(0.0, 9.0, 0.0), (0.1, 2.0, 0.0), (0.2, 1.0, 0.0)]);
        assert_eq!(late.measure(&r), 2.0);
        late.measure = Measure::Iae;
        assert!((late.measure(&r) - 0.15).abs() < 1e-15);
    }
}
