//! The FMI cross-check files of each FMU (the layout and rules of modelica/fmi-cross-check):
//!
//! ```text
//! <dir>/fmus/2.0/<cs|me>/linux64/it2flc-delta/<version>/<Model>/
//!     <Model>.fmu          the packed FMU
//!     <Model>_ref.csv      a reference run on the DefaultExperiment (at most 10 variables)
//!     <Model>_ref.opt      StartTime, StopTime, StepSize, RelTol of that run
//!     <Model>_in.csv       the input signals (only for FMUs with inputs)
//!     ReadMe.txt           what the experiment is and how the reference was made
//! ```
//!
//! The reference run is the packed FMU itself, loaded by the co-simulation core (rust-fmi) and
//! stepped in Co-Simulation at the DefaultExperiment's step with the inputs of `<Model>_in.csv`
//! (linear between its rows, set at every communication point, as fmpy's cross-check does).
//! Model Exchange folders get the same reference: a solver's result has to match the
//! Co-Simulation result to the cross-check tolerance.

use std::path::{Path, PathBuf};

use cosim::fmu::FmuArchive;

use crate::{FmuCrate, PackError};

/// Tool name and version in the cross-check folder names.
pub const TOOL: &str = "it2flc-delta";

/// The reference experiment of one FMU.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CrossCheck {
    /// The FMU's input variables, the columns of `<Model>_in.csv` (empty: no input file).
    pub inputs: &'static [&'static str],
    /// The input signals as rows `(time, values)`, linear in between; the first row at the
    /// start time, the last at or after the stop time.
    pub input_rows: &'static [(f64, &'static [f64])],
    /// The variables recorded in `<Model>_ref.csv` (at most 10, the rules' advice).
    pub recorded: &'static [&'static str],
    /// Time between the rows of `<Model>_ref.csv` (s), a multiple of the step size.
    pub output_interval: f64,
    /// What the experiment shows, for `ReadMe.txt`.
    pub description: &'static str,
}

/// DefaultExperiment of a modelDescription: start, stop, step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Experiment {
    /// startTime (s).
    pub start: f64,
    /// stopTime (s).
    pub stop: f64,
    /// stepSize (s).
    pub step: f64,
}

impl CrossCheck {
    /// The input values at `t`: linear between the rows, the last row after its time.
    pub fn input_at(&self, t: f64) -> Vec<f64> {
        let rows = self.input_rows;
        let Some(last) = rows.last() else {
            return Vec::new();
        };
        match rows.windows(2).find(|w| t <= w[1].0) {
            Some(w) => {
                let (t0, a) = w[0];
                let (t1, b) = w[1];
                let s = if t1 > t0 {
                    ((t - t0) / (t1 - t0)).clamp(0.0, 1.0)
                } else {
                    1.0
                };
                a.iter().zip(b).map(|(a, b)| a + s * (b - a)).collect()
            }
            None => last.1.to_vec(),
        }
    }

    /// `<Model>_in.csv`, or `None` when the FMU has no inputs.
    pub fn input_csv(&self) -> Option<String> {
        if self.inputs.is_empty() {
            return None;
        }
        let mut columns = vec!["time".to_string()];
        columns.extend(self.inputs.iter().map(|s| s.to_string()));
        let data: Vec<f64> = self
            .input_rows
            .iter()
            .flat_map(|(t, v)| std::iter::once(*t).chain(v.iter().copied()))
            .collect();
        Some(cosim::output::csv_text(&columns, &data))
    }

    /// Runs the reference experiment on the packed FMU and returns `<Model>_ref.csv`.
    pub fn reference_csv(
        &self,
        name: &str,
        fmu: &Path,
        experiment: Experiment,
    ) -> cosim::Result<String> {
        let archive = FmuArchive::load(name, fmu)?;
        let input_vrs = self
            .inputs
            .iter()
            .map(|v| archive.var(v).map(|i| i.vr))
            .collect::<cosim::Result<Vec<u32>>>()?;
        let recorded_vrs = self
            .recorded
            .iter()
            .map(|v| archive.var(v).map(|i| i.vr))
            .collect::<cosim::Result<Vec<u32>>>()?;
        let Experiment { start, stop, step } = experiment;
        let n = ((stop - start) / step).round() as usize;
        let every = (self.output_interval / step).round().max(1.0) as usize;
        let mut slave = archive.instantiate()?;
        slave.setup_experiment(start, Some(stop))?;
        slave.enter_initialization_mode()?;
        if !input_vrs.is_empty() {
            slave.set_real(&input_vrs, &self.input_at(start))?;
        }
        slave.exit_initialization_mode()?;
        let mut columns = vec!["time".to_string()];
        columns.extend(self.recorded.iter().map(|s| s.to_string()));
        let mut data = Vec::with_capacity((n / every + 1) * columns.len());
        let mut values = vec![0.0; recorded_vrs.len()];
        let mut record = |t: f64, slave: &mut cosim::fmu::Slave| -> cosim::Result<()> {
            slave.get_real(&recorded_vrs, &mut values)?;
            data.push(t);
            data.extend_from_slice(&values);
            Ok(())
        };
        record(start, &mut slave)?;
        for k in 0..n {
            let t = start + k as f64 * step;
            if !input_vrs.is_empty() {
                slave.set_real(&input_vrs, &self.input_at(t))?;
            }
            slave.do_step(t, step)?;
            if (k + 1) % every == 0 || k + 1 == n {
                record(start + (k + 1) as f64 * step, &mut slave)?;
            }
        }
        slave.terminate()?;
        Ok(cosim::output::csv_text(&columns, &data))
    }
}

/// `<Model>_ref.opt` of an experiment (RelTol for importers that integrate Model Exchange).
pub fn ref_opt(experiment: Experiment) -> String {
    format!(
        "StartTime,{:?}\nStopTime,{:?}\nStepSize,{:?}\nRelTol,1e-6\n",
        experiment.start, experiment.stop, experiment.step
    )
}

fn read_me(fmu: &FmuCrate, cc: &CrossCheck, experiment: Experiment, interface: &str) -> String {
    let inputs = if cc.inputs.is_empty() {
        "The FMU has no inputs.".to_string()
    } else {
        format!(
            "Inputs ({}_in.csv, linear between its rows): {}.",
            fmu.model_identifier,
            cc.inputs.join(", ")
        )
    };
    format!(
        "{id} ({interface}), {TOOL} {version}\n\n{description}\n\n\
         Experiment: the FMU's DefaultExperiment, start {start} s, stop {stop} s, communication \
         step {step} s, default parameters. {inputs}\n\
         Reference ({id}_ref.csv, every {interval} s): {recorded}, computed by fmu-pack when it \
         packed this FMU, by stepping the packed FMU itself in Co-Simulation with the inputs set \
         at every communication point.{me}\n\
         Source and documentation: the crate {package} of the it2flc-delta workspace.\n",
        id = fmu.model_identifier,
        version = env!("CARGO_PKG_VERSION"),
        description = cc.description,
        start = experiment.start,
        stop = experiment.stop,
        step = experiment.step,
        interval = cc.output_interval,
        recorded = cc.recorded.join(", "),
        package = fmu.package,
        me = if interface == "me" {
            " For Model Exchange the same reference holds: an importer's solver result has to \
             match the Co-Simulation result to the cross-check tolerance."
        } else {
            ""
        },
    )
}

/// Writes the cross-check folders of `fmu` (packed at `fmu_path`) under `dir`, one per
/// interface the FMU offers; each model folder is built aside and renamed into place, so a
/// failed run leaves the previous folder (or none), never a mixed one.
pub fn write(
    fmu: &FmuCrate,
    fmu_path: &Path,
    experiment: Experiment,
    interfaces: &[&str],
    dir: &Path,
) -> Result<Vec<PathBuf>, PackError> {
    let id = fmu.model_identifier;
    let cc = &fmu.cross_check;
    let reference = cc
        .reference_csv(id, fmu_path, experiment)
        .map_err(|e| PackError::CrossCheck(id.to_string(), e.to_string()))?;
    let fmu_bytes = std::fs::read(fmu_path).map_err(|e| PackError::Io(fmu_path.into(), e))?;
    let mut written = Vec::new();
    for interface in interfaces {
        let parent = dir
            .join("fmus")
            .join("2.0")
            .join(interface)
            .join("linux64")
            .join(TOOL)
            .join(env!("CARGO_PKG_VERSION"));
        let target = parent.join(id);
        let tmp = parent.join(format!(".{id}.{}.tmp", std::process::id()));
        let io = |p: &Path| {
            let p = p.to_path_buf();
            move |e| PackError::Io(p, e)
        };
        let _ = std::fs::remove_dir_all(&tmp);
        std::fs::create_dir_all(&tmp).map_err(io(&tmp))?;
        let mut files: Vec<(String, Vec<u8>)> = vec![
            (format!("{id}.fmu"), fmu_bytes.clone()),
            (format!("{id}_ref.csv"), reference.clone().into_bytes()),
            (format!("{id}_ref.opt"), ref_opt(experiment).into_bytes()),
            (
                "ReadMe.txt".into(),
                read_me(fmu, cc, experiment, interface).into_bytes(),
            ),
        ];
        if let Some(input) = cc.input_csv() {
            files.push((format!("{id}_in.csv"), input.into_bytes()));
        }
        for (name, bytes) in files {
            let p = tmp.join(name);
            std::fs::write(&p, bytes).map_err(io(&p))?;
        }
        if target.exists() {
            std::fs::remove_dir_all(&target).map_err(io(&target))?;
        }
        std::fs::rename(&tmp, &target).map_err(io(&target))?;
        written.push(target);
    }
    Ok(written)
}
