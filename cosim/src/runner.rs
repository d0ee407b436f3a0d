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
use crate::fmu::{FmuArchive, Integration, Slave, VarInfo, VarType};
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
    /// Per FMU, its interface and solver.
    integration: Vec<Integration>,
    parameters: Vec<Vec<(ParamHandle, ParamValue)>>,
    /// String parameters: per FMU, (value reference, text).
    string_parameters: Vec<Vec<(u32, std::ffi::CString)>>,
    /// Per FMU and type (Real, Integer, Boolean): (value reference, source) of each input.
    inputs: Vec<[Vec<(u32, Source)>; 3]>,
    /// Parameters set from connections in Initialization Mode: per FMU, (value reference,
    /// type, source).
    initial_inputs: Vec<Vec<(u32, VarType, Source)>>,
    /// Per FMU, the value references read after each step, by type (Real, Integer, Boolean):
    /// their values fill the FMU's slots in this order, Integer and Boolean values as exact
    /// f64 (a Boolean as 0 or 1).
    reads: Vec<[Vec<u32>; 3]>,
    columns: Vec<String>,
    /// Recorded at `t_k` before any step: (column, source) of the reference and ordinary FMUs.
    record_at_tk: Vec<(usize, Source)>,
    /// Recorded after the doStep of each sampled FMU (none for the others): (column, slot).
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
        let fmus = config
            .fmu
            .iter()
            .map(|f| FmuArchive::load(&f.name, &config.fmu_path(f)).map(Arc::new))
            .collect::<Result<Vec<_>>>()?;
        Self::resolve(config, fmus)
    }

    /// The same system recording only `columns` (names of its recorded columns, in this
    /// order), on the FMUs already loaded: a run then reads and keeps no value that only the
    /// other columns needed (an evaluation that scores three columns does not pay for
    /// eighteen). Every FMU steps exactly as in this system.
    pub fn recording(&self, columns: &[&str]) -> Result<Self> {
        let mut config = self.config.clone();
        config.record = columns
            .iter()
            .map(|name| {
                self.config
                    .record
                    .iter()
                    .find(|r| r.column_name() == *name)
                    .cloned()
                    .ok_or_else(|| {
                        Error::config(
                            &self.config.origin.label,
                            format!("the system records no column \"{name}\""),
                        )
                    })
            })
            .collect::<Result<_>>()?;
        Self::resolve(config, self.fmus.clone())
    }

    /// Resolves names, types and connections of `config` on its loaded FMUs (`fmus[i]` is
    /// the archive of `config.fmu[i]`).
    fn resolve(config: SystemConfig, fmus: Vec<Arc<FmuArchive>>) -> Result<Self> {
        let origin = config.origin.label.clone();
        let bad = |m: String| Error::config(&origin, m);
        let integration = config
            .fmu
            .iter()
            .zip(&fmus)
            .map(|(f, archive)| archive.integration(f))
            .collect::<Result<Vec<_>>>()?;
        let index_of = |name: &str| config.fmu.iter().position(|f| f.name == name);
        // Sources are numbered per FMU and type while the system is read; once every source
        // is known, the Real ones take the first slots of the FMU, then the Integer, then the
        // Boolean ones (so that the Real values are read into place in one call).
        let mut reads: Vec<[Vec<u32>; 3]> = vec![Default::default(); fmus.len()];
        let mut pending_of = |fmu: usize, ty: VarType, vr: u32| -> Source {
            let list = &mut reads[fmu][type_index(ty)];
            let at = match list.iter().position(|&v| v == vr) {
                Some(p) => p,
                None => {
                    list.push(vr);
                    list.len() - 1
                }
            };
            Source {
                fmu,
                slot: pending_slot(ty, at),
            }
        };
        // Resolves "fmu.var" as a source of an exchanged type.
        let source = |text: &str,
                      what: &str,
                      pending_of: &mut dyn FnMut(usize, VarType, u32) -> Source|
         -> Result<(Source, VarType)> {
            let (f, v) = text
                .split_once('.')
                .ok_or_else(|| bad(format!("{what} \"{text}\" is not of the form fmu.variable")))?;
            let fi = index_of(f)
                .ok_or_else(|| bad(format!("{what} \"{text}\": no FMU named \"{f}\"")))?;
            let info = fmus[fi].var(v)?;
            if !matches!(info.ty, VarType::Real | VarType::Integer | VarType::Boolean) {
                return Err(bad(format!(
                    "{what} \"{text}\" is of type {:?}; Real, Integer and Boolean values are \
                     exchanged and recorded",
                    info.ty
                )));
            }
            Ok((pending_of(fi, info.ty, info.vr), info.ty))
        };
        let mut inputs: Vec<[Vec<(u32, Source)>; 3]> = vec![Default::default(); fmus.len()];
        let mut initial_inputs: Vec<Vec<(u32, VarType, Source)>> = vec![Vec::new(); fmus.len()];
        for c in &config.connection {
            let (src, src_ty) = source(&c.from, "connection source", &mut pending_of)?;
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
            if info.ty != src_ty {
                return Err(bad(format!(
                    "connection \"{}\" -> \"{}\": the destination is of type {:?}, the source {:?}",
                    c.from, c.to, info.ty, src_ty
                )));
            }
            let taken = inputs[fi].iter().flatten().any(|(vr, _)| *vr == info.vr)
                || initial_inputs[fi]
                    .iter()
                    .any(|(vr, ty, _)| *vr == info.vr && *ty == info.ty);
            if taken {
                return Err(bad(format!("\"{}\" is connected twice", c.to)));
            }
            if info.causality == "input" {
                inputs[fi][type_index(info.ty)].push((info.vr, src));
            } else {
                initial_inputs[fi].push((info.vr, info.ty, src));
            }
        }
        let mut columns = Vec::new();
        let mut record = Vec::new();
        for r in &config.record {
            record.push(source(&r.var, "recorded variable", &mut pending_of)?.0);
            let column = r.column_name().to_string();
            if column == "time" || columns.contains(&column) {
                return Err(bad(format!(
                    "the recorded column \"{column}\" (of {}) is there twice (\"time\" is the \
                     first column)",
                    r.var
                )));
            }
            columns.push(column);
        }
        // Every source is known: the final slots.
        let place = |src: Source| -> Source {
            let (ty, at) = (src.slot % 3, src.slot / 3);
            let before: usize = reads[src.fmu][..ty].iter().map(Vec::len).sum();
            Source {
                fmu: src.fmu,
                slot: before + at,
            }
        };
        for per_fmu in &mut inputs {
            for (_, src) in per_fmu.iter_mut().flatten() {
                *src = place(*src);
            }
        }
        for (_, _, src) in initial_inputs.iter_mut().flatten() {
            *src = place(*src);
        }
        let record: Vec<Source> = record.into_iter().map(place).collect();
        let mut parameters = Vec::new();
        let mut string_parameters = Vec::new();
        for (fi, f) in config.fmu.iter().enumerate() {
            let mut list = Vec::new();
            let mut strings = Vec::new();
            for (name, value) in &f.parameters {
                let info = fmus[fi].var(name)?;
                if info.ty == VarType::String {
                    if !matches!(info.causality, "parameter" | "input") {
                        return Err(bad(format!(
                            "\"{}.{name}\" is a {} variable, not a parameter",
                            f.name, info.causality
                        )));
                    }
                    strings.push((info.vr, string_value(&origin, &f.name, name, value)?));
                    continue;
                }
                let handle = resolve_parameter(&fmus, fi, name)?;
                list.push((handle, convert(&origin, &f.name, name, handle.ty, value)?));
            }
            parameters.push(list);
            string_parameters.push(strings);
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
            integration,
            parameters,
            string_parameters,
            inputs,
            initial_inputs,
            reads,
            columns,
            record_at_tk,
            record_sampled,
        })
    }

    /// Whether FMU `i` (in the system's order) offers `interface`.
    pub fn offers(&self, i: usize, interface: crate::system::Interface) -> bool {
        self.fmus[i].offers(interface)
    }

    /// Per FMU (in the system's order), how it is run: its interface and solver.
    pub fn integration(&self) -> &[Integration] {
        &self.integration
    }

    /// The system description.
    pub fn config(&self) -> &SystemConfig {
        &self.config
    }

    /// Recorded column names (after `time`).
    pub fn columns(&self) -> &[String] {
        &self.columns
    }

    /// The columns of a run's rows ([`RunResult::columns`]): `time`, then the recorded ones.
    pub fn run_columns(&self) -> Vec<String> {
        std::iter::once("time".to_string())
            .chain(self.columns.iter().cloned())
            .collect()
    }

    /// Index of a recorded column (0 is `time`).
    pub fn column(&self, name: &str) -> Option<usize> {
        self.columns.iter().position(|c| c == name).map(|i| i + 1)
    }

    /// Splits `fmu.variable` into the FMU's index and the variable's name (`what` names the
    /// path in an error).
    fn locate<'p>(&self, path: &'p str, what: &str) -> Result<(usize, &'p str)> {
        let (f, v) = path.split_once('.').ok_or_else(|| {
            Error::config(what, format!("\"{path}\" is not of the form fmu.variable"))
        })?;
        let fi = self
            .config
            .fmu
            .iter()
            .position(|x| x.name == f)
            .ok_or_else(|| Error::config(what, format!("no FMU named \"{f}\"")))?;
        Ok((fi, v))
    }

    /// Resolves `fmu.variable` to a parameter handle for [`Runner::run`].
    pub fn parameter(&self, path: &str) -> Result<ParamHandle> {
        let (fi, v) = self.locate(path, "parameter")?;
        resolve_parameter(&self.fmus, fi, v)
    }

    /// What the FMU of `fmu.variable` says of the variable: an error names the FMU or the
    /// variable that is missing.
    pub fn variable(&self, path: &str) -> Result<&VarInfo> {
        let (fi, v) = self.locate(path, "variable")?;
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

/// Index of an exchanged type in per-type lists: Real, Integer, Boolean.
fn type_index(ty: VarType) -> usize {
    match ty {
        VarType::Integer => 1,
        VarType::Boolean => 2,
        _ => 0,
    }
}

/// The provisional slot of the `at`-th source of type `ty` of an FMU while the system is read.
fn pending_slot(ty: VarType, at: usize) -> usize {
    at * 3 + type_index(ty)
}

/// A String parameter's value: TOML text without NUL.
fn string_value(origin: &str, fmu: &str, name: &str, v: &toml::Value) -> Result<std::ffi::CString> {
    let text = match v {
        toml::Value::String(s) => s.clone(),
        other => other.to_string(),
    };
    std::ffi::CString::new(text).map_err(|_| {
        Error::config(
            origin,
            format!("parameter {fmu}.{name}: a String value cannot hold a NUL character"),
        )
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
    /// The FMU that ended the run before the stop time by asking to terminate (fmi2Discard
    /// with fmi2Terminated), and the time of the step it refused: a clean end, not an error.
    pub terminated_by: Option<(String, f64)>,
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
///
/// The values read from all FMUs live in one array, FMU after FMU (each FMU's Real, then
/// Integer, then Boolean slots); inputs and recorded columns are resolved once to positions in
/// it, so that a step moves values by plain indexing and calls `fmi2SetReal`/`fmi2GetReal` on
/// contiguous slices.
pub struct Runner {
    system: Arc<System>,
    slaves: Vec<Slave>,
    /// Every FMU's values read, FMU after FMU (Integer and Boolean values as exact f64).
    values: Vec<f64>,
    /// Where each FMU's values start in `values`.
    offset: Vec<usize>,
    /// Per FMU, what it exchanges at each step.
    exchange: Vec<Exchange>,
    /// Scratch for the Real input values of one FMU.
    in_vals: Vec<f64>,
    /// Scratch for Integer and Boolean values read or set (fmi2Boolean is an integer).
    ints: Vec<i32>,
    /// What is recorded at `t_k` before any step.
    record_at_tk: Vec<Block>,
    fresh: bool,
}

/// Consecutive columns of a row filled from consecutive positions of [`Runner::values`]: an
/// FMU's outputs read in one call usually land in neighbouring columns, so a row is filled by
/// a few slice copies instead of one indexed copy per column.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct Block {
    column: usize,
    at: usize,
    len: usize,
}

/// The (column, position) pairs as blocks, neighbours merged, in the pairs' order.
fn blocks(pairs: impl IntoIterator<Item = (usize, usize)>) -> Vec<Block> {
    let mut out: Vec<Block> = Vec::new();
    for (column, at) in pairs {
        match out.last_mut() {
            Some(b) if b.column + b.len == column && b.at + b.len == at => b.len += 1,
            _ => out.push(Block { column, at, len: 1 }),
        }
    }
    out
}

/// Copies the blocks from `values` into `row`.
#[inline]
fn fill(row: &mut [f64], values: &[f64], blocks: &[Block]) {
    for b in blocks {
        row[b.column..b.column + b.len].copy_from_slice(&values[b.at..b.at + b.len]);
    }
}

/// What one FMU exchanges at each step, resolved once per runner.
struct Exchange {
    /// Value references of its Real inputs.
    in_vrs: Vec<u32>,
    /// Where the values of its Real inputs are in [`Runner::values`].
    in_from: Vec<usize>,
    /// Value references of its Real outputs, read into the FMU's first slots of
    /// [`Runner::values`] (from [`Runner::offset`]).
    out_vrs: Vec<u32>,
    /// It has Integer or Boolean inputs or outputs (exchanged after the Real ones).
    discrete: bool,
    /// Value references of its Integer and of its Boolean inputs, and where their values are
    /// in [`Runner::values`].
    int_in: (Vec<u32>, Vec<usize>),
    bool_in: (Vec<u32>, Vec<usize>),
    /// A sampled FMU: what is recorded after its doStep.
    record_sampled: Vec<Block>,
}

impl Runner {
    /// Instantiates every FMU of `system`.
    pub fn new(system: Arc<System>) -> Result<Self> {
        let slaves = system
            .fmus
            .iter()
            .zip(&system.integration)
            .map(|(f, how)| f.instantiate_as(*how))
            .collect::<Result<Vec<_>>>()?;
        let mut offset = Vec::with_capacity(system.reads.len());
        let mut n_values = 0;
        for r in &system.reads {
            offset.push(n_values);
            n_values += r.iter().map(Vec::len).sum::<usize>();
        }
        let at = |src: Source| offset[src.fmu] + src.slot;
        let exchange: Vec<Exchange> = (0..slaves.len())
            .map(|i| {
                let [real_in, int_in, bool_in] = &system.inputs[i];
                let [real_out, int_out, bool_out] = &system.reads[i];
                let (in_vrs, in_from) = real_in.iter().map(|&(vr, src)| (vr, at(src))).unzip();
                Exchange {
                    in_vrs,
                    in_from,
                    out_vrs: real_out.clone(),
                    discrete: [int_in.len(), bool_in.len(), int_out.len(), bool_out.len()]
                        .iter()
                        .any(|&n| n > 0),
                    int_in: int_in.iter().map(|&(vr, src)| (vr, at(src))).unzip(),
                    bool_in: bool_in.iter().map(|&(vr, src)| (vr, at(src))).unzip(),
                    record_sampled: blocks(
                        system.record_sampled[i]
                            .iter()
                            .map(|&(col, slot)| (col, offset[i] + slot)),
                    ),
                }
            })
            .collect();
        let widest_input = exchange.iter().map(|x| x.in_vrs.len()).max();
        // the scratch of Integer and Boolean values, read or set
        let widest = system
            .reads
            .iter()
            .flat_map(|r| r[1..].iter().map(Vec::len))
            .chain(
                system
                    .inputs
                    .iter()
                    .flat_map(|l| l[1..].iter().map(Vec::len)),
            )
            .max()
            .unwrap_or(0);
        let record_at_tk = blocks(system.record_at_tk.iter().map(|&(col, src)| (col, at(src))));
        Ok(Runner {
            system,
            slaves,
            values: vec![0.0; n_values],
            offset,
            exchange,
            in_vals: vec![0.0; widest_input.unwrap_or(0)],
            ints: vec![0; widest],
            record_at_tk,
            fresh: true,
        })
    }

    /// The Model Exchange events handled in the last run, over all FMUs.
    pub fn events(&self) -> u64 {
        self.slaves.iter().filter_map(Slave::events).sum()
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
        let mut result = RunResult {
            columns: self.system.run_columns(),
            data: Vec::with_capacity(
                (self.system.config.n_steps() + 1) * (self.system.columns.len() + 1),
            ),
            complete: false,
            stopped_by_observer: false,
            error: None,
            terminated_by: None,
        };
        match self.run_inner(overrides, observer, &mut result) {
            Ok(()) => {
                result.complete = !result.stopped_by_observer && result.terminated_by.is_none()
            }
            Err(e) => result.error = Some(e),
        }
        result
    }

    fn set_parameter(&mut self, h: ParamHandle, v: ParamValue) -> Result<()> {
        let s = &mut self.slaves[h.fmu];
        match v {
            ParamValue::Real(x) => s.set_real(&[h.vr], &[x]),
            ParamValue::Integer(i) => s.set_integer(&[h.vr], &[i]),
            ParamValue::Boolean(b) => s.set_boolean(&[h.vr], &[i32::from(b)]),
        }
    }

    /// Reads FMU `i`'s outputs into `values`.
    #[inline]
    fn read(&mut self, sys: &System, i: usize) -> Result<()> {
        let x = &self.exchange[i];
        if !x.out_vrs.is_empty() {
            let start = self.offset[i];
            let values = &mut self.values[start..start + x.out_vrs.len()];
            self.slaves[i].get_real(&x.out_vrs, values)?;
        }
        if x.discrete {
            self.read_discrete(sys, i)?;
        }
        Ok(())
    }

    /// Reads FMU `i`'s Integer, then Boolean outputs after its Real ones, as exact f64 (a
    /// Boolean 0 or 1).
    fn read_discrete(&mut self, sys: &System, i: usize) -> Result<()> {
        let [reals, integers, booleans] = &sys.reads[i];
        let mut start = self.offset[i] + reals.len();
        for (vrs, boolean) in [(integers, false), (booleans, true)] {
            if vrs.is_empty() {
                continue;
            }
            let buf = &mut self.ints[..vrs.len()];
            if boolean {
                self.slaves[i].get_boolean(vrs, buf)?;
            } else {
                self.slaves[i].get_integer(vrs, buf)?;
            }
            for (slot, v) in self.values[start..].iter_mut().zip(buf.iter()) {
                *slot = if boolean {
                    f64::from(u8::from(*v != 0))
                } else {
                    f64::from(*v)
                };
            }
            start += vrs.len();
        }
        Ok(())
    }

    fn value(&self, src: Source) -> f64 {
        self.values[self.offset[src.fmu] + src.slot]
    }

    /// Sets FMU `i`'s inputs from `values`.
    #[inline]
    fn set_inputs(&mut self, i: usize) -> Result<()> {
        let x = &self.exchange[i];
        if !x.in_vrs.is_empty() {
            let in_vals = &mut self.in_vals[..x.in_vrs.len()];
            for (v, &at) in in_vals.iter_mut().zip(&x.in_from) {
                *v = self.values[at];
            }
            self.slaves[i].set_real(&x.in_vrs, in_vals)?;
        }
        if x.discrete {
            self.set_discrete_inputs(i)?;
        }
        Ok(())
    }

    /// Sets FMU `i`'s Integer and Boolean inputs from `values`, through the scratch `ints`
    /// (no allocation per step).
    fn set_discrete_inputs(&mut self, i: usize) -> Result<()> {
        let x = &self.exchange[i];
        for ((vrs, from), boolean) in [(&x.int_in, false), (&x.bool_in, true)] {
            if vrs.is_empty() {
                continue;
            }
            let buf = &mut self.ints[..vrs.len()];
            for (v, &at) in buf.iter_mut().zip(from) {
                let value = self.values[at];
                // an Integer source's f64 is a whole number in i32's range; a Boolean is 0 or 1
                *v = if boolean {
                    i32::from(value != 0.0)
                } else {
                    value as i32
                };
            }
            if boolean {
                self.slaves[i].set_boolean(vrs, buf)?;
            } else {
                self.slaves[i].set_integer(vrs, buf)?;
            }
        }
        Ok(())
    }

    fn set_initial_inputs(&mut self, sys: &System, i: usize) -> Result<()> {
        for &(vr, ty, src) in &sys.initial_inputs[i] {
            let v = self.value(src);
            match ty {
                VarType::Integer => self.slaves[i].set_integer(&[vr], &[v as i32])?,
                VarType::Boolean => self.slaves[i].set_boolean(&[vr], &[i32::from(v != 0.0)])?,
                _ => self.slaves[i].set_real(&[vr], &[v])?,
            }
        }
        Ok(())
    }

    fn record_at_tk(&self, row: &mut [f64]) {
        fill(row, &self.values, &self.record_at_tk);
    }

    fn record_sampled(&self, row: &mut [f64], fmu: usize) {
        fill(row, &self.values, &self.exchange[fmu].record_sampled);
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
            for (vr, text) in &sys.string_parameters[i] {
                self.slaves[i].set_string(&[*vr], std::slice::from_ref(text))?;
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
                self.set_inputs(i)?;
            }
        }
        // A Model Exchange FMU may ask to terminate in its initial event iteration: the run
        // then ends with the row at t0.
        let mut ended_at_start = None;
        for (i, s) in self.slaves.iter_mut().enumerate() {
            if s.exit_initialization_mode()? && ended_at_start.is_none() {
                ended_at_start = Some(i);
            }
        }
        if let Some(i) = ended_at_start {
            result.terminated_by = Some((sys.config.fmu[i].name.clone(), t0));
        }
        for i in 0..n_fmus {
            self.read(&sys, i)?;
        }
        let ncol = result.columns.len();
        let mut row = vec![0.0; ncol];
        for k in 0..=n {
            let t = t0 + k as f64 * h;
            row[0] = t;
            self.record_at_tk(&mut row);
            if k < n && result.terminated_by.is_none() {
                let t_next = t0 + (k + 1) as f64 * h;
                let mut ended = None;
                match sys.config.algorithm {
                    Algorithm::GaussSeidel => {
                        for i in 0..n_fmus {
                            self.set_inputs(i)?;
                            if self.slaves[i].do_step_until(t, h, t_next)? {
                                ended = Some(i);
                                break;
                            }
                            self.read(&sys, i)?;
                            self.record_sampled(&mut row, i);
                        }
                    }
                    Algorithm::Jacobi => {
                        for i in 0..n_fmus {
                            self.set_inputs(i)?;
                        }
                        for i in 0..n_fmus {
                            if ended.is_none() && self.slaves[i].do_step_until(t, h, t_next)? {
                                ended = Some(i);
                            }
                        }
                        for i in 0..n_fmus {
                            self.read(&sys, i)?;
                            self.record_sampled(&mut row, i);
                        }
                    }
                }
                if let Some(i) = ended {
                    // The FMU refused the step from t and asks to end: the row at t is the
                    // last (a sampled FMU's columns hold the value it held last).
                    result.terminated_by = Some((sys.config.fmu[i].name.clone(), t));
                }
            }
            result.data.extend_from_slice(&row);
            if observer(k, &row) == StepControl::Stop {
                result.stopped_by_observer = true;
                break;
            }
            if result.terminated_by.is_some() {
                break;
            }
        }
        for s in &mut self.slaves {
            s.terminate()?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::{Block, blocks, fill};

    #[test]
    fn neighbouring_pairs_merge_into_blocks_and_fill_the_row_as_the_pairs_say() {
        // columns 1-3 from values 4-6; column 7 from value 0; columns 8-9 from values 2-3 (column
        // 8 follows column 7, but value 2 does not follow value 0); column 5 from value 9
        let pairs = [(1, 4), (2, 5), (3, 6), (7, 0), (8, 2), (9, 3), (5, 9)];
        let b = blocks(pairs);
        let block = |column, at, len| Block { column, at, len };
        assert_eq!(
            b,
            [
                block(1, 4, 3),
                block(7, 0, 1),
                block(8, 2, 2),
                block(5, 9, 1)
            ]
        );
        let values: Vec<f64> = (0..10).map(|i| 10.0 + f64::from(i)).collect();
        let mut row = vec![0.0; 10];
        fill(&mut row, &values, &b);
        let mut by_pair = vec![0.0; 10];
        for (col, at) in pairs {
            by_pair[col] = values[at];
        }
        assert_eq!(row, by_pair);
        assert!(blocks([]).is_empty());
    }
}
