//! The master algorithm: a [`System`] resolves a [`SystemConfig`] once (archives loaded, names
//! turned into value references, connections type-checked); a [`Runner`] owns one instance of
//! every FMU (one runner per worker thread) and runs the loop, resetting the instances between
//! runs. It knows no model: every value it moves is an FMU variable named in the system.
//!
//! One communication step `t_k -> t_k + h` (k = 0..N-1):
//! - Gauss-Seidel: FMU by FMU in the system's order: set its inputs from the newest values
//!   (outputs already read in this step, else at `t_k`), `fmi2DoStep`, read its outputs. An FMU
//!   listed after the ones it feeds (the trajectory after the controller) passes on its values
//!   at `t_k`.
//! - Jacobi: every FMU's inputs from the values at `t_k`, then every FMU steps.
//!
//! Initialization: every FMU gets fmi2SetupExperiment with the run's start and stop time, its
//! parameters, and enters Initialization Mode; then two exchange passes (read all outputs, set
//! all inputs and the parameters that are connection destinations), then all exit it. At the
//! end of a run that did not fail, every FMU gets fmi2Terminate.
//!
//! Recording: row k holds `t_k`, the outputs of ordinary FMUs at `t_k` (as read before their
//! step k), and the outputs of *sampled* FMUs (zero-order hold) from their doStep(t_k, h),
//! which hold over `[t_k, t_k + h)`. The run ends at `t_N`, so no sampled FMU steps there: the
//! last row repeats the value a sampled FMU held over the last step.

use std::sync::Arc;

use crate::error::{Error, Result};
use crate::fmu::{FmuArchive, Slave, VarInfo, VarType};
use crate::system::{Algorithm, SystemConfig};

/// Where a value comes from: output slot `slot` of FMU `fmu`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Source {
    /// FMU index.
    pub fmu: usize,
    /// Index into that FMU's read list.
    pub slot: usize,
}

/// A parameter value.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ParamValue {
    /// Real
    Real(f64),
    /// Integer
    Integer(i32),
    /// Boolean
    Boolean(bool),
}

/// A parameter resolved to its FMU and value reference (resolve once, set in every run).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ParamHandle {
    fmu: usize,
    vr: u32,
    ty: VarType,
}

/// A resolved system, shared by all runners (`Send + Sync`).
pub struct System {
    config: SystemConfig,
    fmus: Vec<Arc<FmuArchive>>,
    sampled: Vec<bool>,
    parameters: Vec<Vec<(ParamHandle, ParamValue)>>,
    inputs: Vec<Vec<(u32, Source)>>,
    /// Parameters set from connections in Initialization Mode: per FMU, (value reference, source).
    initial_inputs: Vec<Vec<(u32, Source)>>,
    reads: Vec<Vec<u32>>,
    columns: Vec<String>,
    /// Recorded at `t_k` before any step: (column, source) of the reference and ordinary FMUs.
    record_at_tk: Vec<(usize, Source)>,
    /// Recorded after the doStep of each sampled FMU: (column, slot).
    record_sampled: Vec<Vec<(usize, usize)>>,
}

impl std::fmt::Debug for System {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("System")
            .field("fmus", &self.fmus)
            .field("columns", &self.columns)
            .finish()
    }
}

impl System {
    /// Loads every FMU of `config` and resolves names, types and connections.
    pub fn new(config: SystemConfig) -> Result<Self> {
        let origin = config.origin.label.clone();
        let bad = |m: String| Error::config(&origin, m);
        let mut fmus = Vec::new();
        for f in &config.fmu {
            fmus.push(Arc::new(FmuArchive::load(&f.name, &config.fmu_path(f))?));
        }
        let index_of = |name: &str| config.fmu.iter().position(|f| f.name == name);
        let mut reads: Vec<Vec<u32>> = vec![Vec::new(); fmus.len()];
        let mut slot_of = |fmu: usize, vr: u32| -> usize {
            if let Some(p) = reads[fmu].iter().position(|&v| v == vr) {
                p
            } else {
                reads[fmu].push(vr);
                reads[fmu].len() - 1
            }
        };
        // Resolves "fmu.var" as a Real source.
        let source = |text: &str,
                      what: &str,
                      slot_of: &mut dyn FnMut(usize, u32) -> usize|
         -> Result<Source> {
            let (f, v) = text
                .split_once('.')
                .ok_or_else(|| bad(format!("{what} \"{text}\" is not of the form fmu.variable")))?;
            let fi = index_of(f)
                .ok_or_else(|| bad(format!("{what} \"{text}\": no FMU named \"{f}\"")))?;
            let info = fmus[fi].var(v)?;
            if info.ty != VarType::Real {
                return Err(bad(format!(
                    "{what} \"{text}\" is of type {:?}; only Real values are exchanged and recorded",
                    info.ty
                )));
            }
            Ok(Source {
                fmu: fi,
                slot: slot_of(fi, info.vr),
            })
        };
        let mut inputs: Vec<Vec<(u32, Source)>> = vec![Vec::new(); fmus.len()];
        let mut initial_inputs: Vec<Vec<(u32, Source)>> = vec![Vec::new(); fmus.len()];
        for c in &config.connection {
            let src = source(&c.from, "connection source", &mut slot_of)?;
            let name = c.from.split_once('.').map(|x| x.1).unwrap_or_default();
            let info = fmus[src.fmu].var(name)?;
            if info.causality != "output" {
                return Err(bad(format!(
                    "connection source \"{}\" is a {} variable, not an output",
                    c.from, info.causality
                )));
            }
            let (f, v) = c.to.split_once('.').ok_or_else(|| {
                bad(format!(
                    "connection destination \"{}\" is not of the form fmu.variable",
                    c.to
                ))
            })?;
            let fi = index_of(f).ok_or_else(|| {
                bad(format!(
                    "connection destination \"{}\": no FMU named \"{f}\"",
                    c.to
                ))
            })?;
            let info: &VarInfo = fmus[fi].var(v)?;
            if !matches!(info.causality, "input" | "parameter") {
                return Err(bad(format!(
                    "connection destination \"{}\" is a {} variable, not an input or a parameter",
                    c.to, info.causality
                )));
            }
            if info.ty != VarType::Real {
                return Err(bad(format!(
                    "connection \"{}\" -> \"{}\": the destination is of type {:?}, the source Real",
                    c.from, c.to, info.ty
                )));
            }
            let list = if info.causality == "input" {
                &mut inputs[fi]
            } else {
                &mut initial_inputs[fi]
            };
            if list.iter().any(|(vr, _)| *vr == info.vr) {
                return Err(bad(format!("\"{}\" is connected twice", c.to)));
            }
            list.push((info.vr, src));
        }
        let mut columns = Vec::new();
        let mut record = Vec::new();
        for r in &config.record {
            record.push(source(&r.var, "recorded variable", &mut slot_of)?);
            let column = r.column.clone().unwrap_or_else(|| r.var.clone());
            if column == "time" || columns.contains(&column) {
                return Err(bad(format!(
                    "the recorded column \"{column}\" (of {}) is there twice (\"time\" is the \
                     first column)",
                    r.var
                )));
            }
            columns.push(column);
        }
        let mut parameters = Vec::new();
        for (fi, f) in config.fmu.iter().enumerate() {
            let mut list = Vec::new();
            for (name, value) in &f.parameters {
                let handle = resolve_parameter(&fmus, fi, name)?;
                list.push((handle, convert(&origin, &f.name, name, handle.ty, value)?));
            }
            parameters.push(list);
        }
        let sampled: Vec<bool> = config.fmu.iter().map(|f| f.sampled).collect();
        let mut record_at_tk = Vec::new();
        let mut record_sampled = vec![Vec::new(); fmus.len()];
        for (j, src) in record.iter().enumerate() {
            if sampled[src.fmu] {
                record_sampled[src.fmu].push((j + 1, src.slot));
            } else {
                record_at_tk.push((j + 1, *src));
            }
        }
        Ok(System {
            config,
            fmus,
            sampled,
            parameters,
            inputs,
            initial_inputs,
            reads,
            columns,
            record_at_tk,
            record_sampled,
        })
    }

    /// The configuration.
    pub fn config(&self) -> &SystemConfig {
        &self.config
    }

    /// Recorded column names (after `time`).
    pub fn columns(&self) -> &[String] {
        &self.columns
    }

    /// Index of a recorded column (0 is `time`).
    pub fn column(&self, name: &str) -> Option<usize> {
        self.columns.iter().position(|c| c == name).map(|i| i + 1)
    }

    /// Resolves `fmu.variable` to a parameter handle for [`Runner::run`].
    pub fn parameter(&self, path: &str) -> Result<ParamHandle> {
        let (f, v) = path.split_once('.').ok_or_else(|| {
            Error::config(
                "parameter",
                format!("\"{path}\" is not of the form fmu.variable"),
            )
        })?;
        let fi = self
            .config
            .fmu
            .iter()
            .position(|x| x.name == f)
            .ok_or_else(|| Error::config("parameter", format!("no FMU named \"{f}\"")))?;
        resolve_parameter(&self.fmus, fi, v)
    }

    /// What the FMU of `fmu.variable` says of the variable: an error names the FMU or the
    /// variable that is missing.
    pub fn variable(&self, path: &str) -> Result<&VarInfo> {
        let (f, v) = path.split_once('.').ok_or_else(|| {
            Error::config(
                "variable",
                format!("\"{path}\" is not of the form fmu.variable"),
            )
        })?;
        let fi = self
            .config
            .fmu
            .iter()
            .position(|x| x.name == f)
            .ok_or_else(|| Error::config("variable", format!("no FMU named \"{f}\"")))?;
        self.fmus[fi].var(v)
    }
}

fn resolve_parameter(fmus: &[Arc<FmuArchive>], fi: usize, name: &str) -> Result<ParamHandle> {
    let info = fmus[fi].var(name)?;
    if !matches!(info.causality, "parameter" | "input") {
        return Err(Error::Fmu {
            path: fmus[fi].path.clone(),
            message: format!(
                "\"{}.{name}\" is a {} variable, not a parameter",
                fmus[fi].name, info.causality
            ),
        });
    }
    Ok(ParamHandle {
        fmu: fi,
        vr: info.vr,
        ty: info.ty,
    })
}

fn convert(
    origin: &str,
    fmu: &str,
    name: &str,
    ty: VarType,
    v: &toml::Value,
) -> Result<ParamValue> {
    let mismatch = || {
        Error::config(
            origin,
            format!("parameter {fmu}.{name} is of type {ty:?}; the value {v} does not fit"),
        )
    };
    Ok(match (ty, v) {
        (VarType::Real, toml::Value::Float(x)) => ParamValue::Real(*x),
        (VarType::Real, toml::Value::Integer(i)) => ParamValue::Real(*i as f64),
        (VarType::Integer, toml::Value::Integer(i)) => {
            ParamValue::Integer(i32::try_from(*i).map_err(|_| mismatch())?)
        }
        (VarType::Boolean, toml::Value::Boolean(b)) => ParamValue::Boolean(*b),
        _ => return Err(mismatch()),
    })
}

/// The outcome of one run: the recorded rows, complete or not.
#[derive(Debug)]
pub struct RunResult {
    /// Column names, `time` first.
    pub columns: Vec<String>,
    /// Row-major values, `columns.len()` per row.
    pub data: Vec<f64>,
    /// False if the run stopped on an error or was stopped by the observer.
    pub complete: bool,
    /// Set when an observer asked to stop.
    pub stopped_by_observer: bool,
    /// The error that stopped the run.
    pub error: Option<Error>,
}

impl RunResult {
    /// Number of rows.
    pub fn n_rows(&self) -> usize {
        self.data.len() / self.columns.len().max(1)
    }

    /// Row `k`.
    pub fn row(&self, k: usize) -> &[f64] {
        let n = self.columns.len();
        &self.data[k * n..(k + 1) * n]
    }

    /// Column `name` as a vector.
    pub fn column(&self, name: &str) -> Option<Vec<f64>> {
        let j = self.columns.iter().position(|c| c == name)?;
        Some((0..self.n_rows()).map(|k| self.row(k)[j]).collect())
    }

    /// The error e_i = q_ref_i - q_i of joint `i` (1..=3) over the rows, if both are recorded.
    pub fn joint_error(&self, i: usize) -> Option<Vec<f64>> {
        let q = self.column(&format!("q_{i}"))?;
        let r = self.column(&format!("q_ref_{i}"))?;
        Some(r.iter().zip(&q).map(|(a, b)| a - b).collect())
    }
}

/// What an observer says after each recorded row.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StepControl {
    /// Go on.
    Continue,
    /// Stop here (the result is marked incomplete).
    Stop,
}

/// One instance of each FMU of a system, for one thread.
pub struct Runner {
    system: Arc<System>,
    slaves: Vec<Slave>,
    values: Vec<Vec<f64>>,
    in_vrs: Vec<Vec<u32>>,
    in_vals: Vec<Vec<f64>>,
    fresh: bool,
}

impl Runner {
    /// Instantiates every FMU of `system`.
    pub fn new(system: Arc<System>) -> Result<Self> {
        let slaves = system
            .fmus
            .iter()
            .map(|f| f.instantiate())
            .collect::<Result<Vec<_>>>()?;
        let values = system.reads.iter().map(|r| vec![0.0; r.len()]).collect();
        let in_vrs = system
            .inputs
            .iter()
            .map(|l| l.iter().map(|(vr, _)| *vr).collect())
            .collect();
        let in_vals = system.inputs.iter().map(|l| vec![0.0; l.len()]).collect();
        Ok(Runner {
            system,
            slaves,
            values,
            in_vrs,
            in_vals,
            fresh: true,
        })
    }

    /// The system.
    pub fn system(&self) -> &Arc<System> {
        &self.system
    }

    /// Runs the system once with the configured parameters, then `overrides`; `observer` sees
    /// every recorded row (time first) and may stop the run.
    pub fn run(
        &mut self,
        overrides: &[(ParamHandle, ParamValue)],
        observer: &mut dyn FnMut(usize, &[f64]) -> StepControl,
    ) -> RunResult {
        let mut columns = vec!["time".to_string()];
        columns.extend(self.system.columns.iter().cloned());
        let mut result = RunResult {
            columns,
            data: Vec::with_capacity(
                (self.system.config.n_steps() + 1) * (self.system.columns.len() + 1),
            ),
            complete: false,
            stopped_by_observer: false,
            error: None,
        };
        match self.run_inner(overrides, observer, &mut result) {
            Ok(()) => result.complete = !result.stopped_by_observer,
            Err(e) => result.error = Some(e),
        }
        result
    }

    fn set_parameter(&mut self, h: ParamHandle, v: ParamValue) -> Result<()> {
        let s = &mut self.slaves[h.fmu];
        match v {
            ParamValue::Real(x) => s.set_real(&[h.vr], &[x]),
            ParamValue::Integer(i) => s.set_integer(&[h.vr], &[i]),
            ParamValue::Boolean(b) => s.set_boolean(&[h.vr], &[b]),
        }
    }

    fn read(&mut self, sys: &System, i: usize) -> Result<()> {
        if sys.reads[i].is_empty() {
            return Ok(());
        }
        self.slaves[i].get_real(&sys.reads[i], &mut self.values[i])
    }

    fn value(&self, src: Source) -> f64 {
        self.values[src.fmu][src.slot]
    }

    fn set_inputs(&mut self, sys: &System, i: usize) -> Result<()> {
        for (j, (_, src)) in sys.inputs[i].iter().enumerate() {
            self.in_vals[i][j] = self.value(*src);
        }
        if self.in_vrs[i].is_empty() {
            return Ok(());
        }
        self.slaves[i].set_real(&self.in_vrs[i], &self.in_vals[i])
    }

    fn set_initial_inputs(&mut self, sys: &System, i: usize) -> Result<()> {
        if sys.initial_inputs[i].is_empty() {
            return Ok(());
        }
        let (vrs, vals): (Vec<u32>, Vec<f64>) = sys.initial_inputs[i]
            .iter()
            .map(|&(vr, src)| (vr, self.value(src)))
            .unzip();
        self.slaves[i].set_real(&vrs, &vals)
    }

    fn record_at_tk(&self, sys: &System, row: &mut [f64]) {
        for &(col, src) in &sys.record_at_tk {
            row[col] = self.value(src);
        }
    }

    fn record_sampled(&self, sys: &System, row: &mut [f64], fmu: usize) {
        for &(col, slot) in &sys.record_sampled[fmu] {
            row[col] = self.values[fmu][slot];
        }
    }

    fn run_inner(
        &mut self,
        overrides: &[(ParamHandle, ParamValue)],
        observer: &mut dyn FnMut(usize, &[f64]) -> StepControl,
        result: &mut RunResult,
    ) -> Result<()> {
        let sys = Arc::clone(&self.system);
        let n_fmus = self.slaves.len();
        if !self.fresh {
            for s in &mut self.slaves {
                s.reset()?;
            }
        }
        self.fresh = false;
        let (t0, h, n) = (sys.config.start_time, sys.config.step, sys.config.n_steps());
        let t_end = t0 + n as f64 * h;
        for i in 0..n_fmus {
            self.slaves[i].setup_experiment(t0, Some(t_end))?;
            for &(p, v) in &sys.parameters[i] {
                self.set_parameter(p, v)?;
            }
        }
        for &(p, v) in overrides {
            self.set_parameter(p, v)?;
        }
        for s in &mut self.slaves {
            s.enter_initialization_mode()?;
        }
        // Two exchange passes in Initialization Mode (gets after sets are allowed there), so
        // that an FMU whose initial outputs depend on its inputs or parameters (the controller,
        // the plant's initial state from the reference) passes them on before initialization
        // ends, whatever the order of the FMUs.
        for _ in 0..2 {
            for i in 0..n_fmus {
                self.read(&sys, i)?;
            }
            for i in 0..n_fmus {
                self.set_initial_inputs(&sys, i)?;
                self.set_inputs(&sys, i)?;
            }
        }
        for s in &mut self.slaves {
            s.exit_initialization_mode()?;
        }
        for i in 0..n_fmus {
            self.read(&sys, i)?;
        }
        let ncol = result.columns.len();
        let mut row = vec![0.0; ncol];
        for k in 0..=n {
            let t = t0 + k as f64 * h;
            row[0] = t;
            self.record_at_tk(&sys, &mut row);
            if k < n {
                match sys.config.algorithm {
                    Algorithm::GaussSeidel => {
                        for i in 0..n_fmus {
                            self.set_inputs(&sys, i)?;
                            self.slaves[i].do_step(t, h)?;
                            self.read(&sys, i)?;
                            if sys.sampled[i] {
                                self.record_sampled(&sys, &mut row, i);
                            }
                        }
                    }
                    Algorithm::Jacobi => {
                        for i in 0..n_fmus {
                            self.set_inputs(&sys, i)?;
                        }
                        for i in 0..n_fmus {
                            self.slaves[i].do_step(t, h)?;
                        }
                        for i in 0..n_fmus {
                            self.read(&sys, i)?;
                            if sys.sampled[i] {
                                self.record_sampled(&sys, &mut row, i);
                            }
                        }
                    }
                }
            }
            result.data.extend_from_slice(&row);
            if observer(k, &row) == StepControl::Stop {
                result.stopped_by_observer = true;
                break;
            }
        }
        for s in &mut self.slaves {
            s.terminate()?;
        }
        Ok(())
    }
}
