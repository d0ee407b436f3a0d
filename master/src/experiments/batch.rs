//! `master evaluate` (docs/scale-out.md): the gain vectors of a candidates file scored as
//! `master tune` scores them ([`Fitness::score`]), optionally one slice of the file, written as
//! a results file that `master tell` merges. Results are a function of the row alone: the same
//! bits on any machine, thread count or slice.

use std::fmt;
use std::path::Path;
use std::str::FromStr;
use std::sync::atomic::Ordering;

use rayon::prelude::*;

use super::Common;
use super::tune::{Fitness, Statistics, Status};
use crate::error::{Error, Result};
use crate::output;

/// The columns of a candidates file.
pub const CANDIDATE_COLUMNS: [&str; 4] = crate::paper::GAINS;

/// The columns of a results file: the candidate's row (0-based, in the candidates file), its
/// gains, f1, f2, the constraint violation, how it ended and the FMU's message, then the two
/// constraint values `g1 = f1 - 10 (+ unsimulated share)`, `g2 = f2 - 20`, the runs'
/// statistics (which `master tell` needs to continue bit for bit) and the fingerprint of the
/// problem they were scored on ([`super::tune::problem_fingerprint`]).
pub const RESULT_COLUMNS: [&str; 17] = [
    "row",
    "Kp",
    "Kd",
    "Ki",
    "Ka",
    "f1",
    "f2",
    "violation",
    "status",
    "message",
    "g1",
    "g2",
    "early_stops",
    "failures",
    "steps",
    "scenarios",
    "problem",
];

/// Part `index` of `count` contiguous parts of a candidates file (`I/N`, I in 0..N, 0-based:
/// a Slurm array task's `SLURM_ARRAY_TASK_ID` with `--array=0-(N-1)`, a Kubernetes indexed
/// job's `JOB_COMPLETION_INDEX`). Part I holds rows `floor(I n / N)` to `floor((I + 1) n / N) - 1`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Slice {
    /// I, 0-based.
    pub index: usize,
    /// N.
    pub count: usize,
}

impl Slice {
    /// The whole file.
    pub const WHOLE: Slice = Slice { index: 0, count: 1 };

    /// The rows of this part among `n`.
    pub fn rows(&self, n: usize) -> std::ops::Range<usize> {
        (self.index * n / self.count)..((self.index + 1) * n / self.count)
    }
}

impl FromStr for Slice {
    type Err = String;

    fn from_str(s: &str) -> std::result::Result<Self, String> {
        let bad = || {
            format!(
                "slice \"{s}\": expected I/N with 0 <= I < N (0-based, e.g. 0/4 to 3/4 for four parts)"
            )
        };
        let (i, n) = s.split_once('/').ok_or_else(bad)?;
        let index: usize = i.trim().parse().map_err(|_| bad())?;
        let count: usize = n.trim().parse().map_err(|_| bad())?;
        if count == 0 || index >= count {
            return Err(bad());
        }
        Ok(Slice { index, count })
    }
}

impl fmt::Display for Slice {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

/// One scored candidate.
#[derive(Clone, Debug, PartialEq)]
pub struct ResultRow {
    /// Its row in the candidates file (0-based).
    pub row: usize,
    /// x = [Kp, Kd, Ki, Ka].
    pub x: [f64; 4],
    /// [f1, f2] as NSGA-II sees them (1e6-based for a failed run).
    pub f: [f64; 2],
    /// [g1, g2].
    pub g: [f64; 2],
    /// The constraint violation NSGA-II ranks by (`sum max(0, g)`).
    pub violation: f64,
    /// How it ended.
    pub status: Status,
    /// The FMU's message of a failed run.
    pub message: String,
    /// The runs' statistics.
    pub statistics: Statistics,
    /// Closed loops run for it (1, or the number of scenarios).
    pub scenarios: usize,
    /// The fingerprint of the problem it was scored on ([`super::tune::problem_fingerprint`]).
    pub problem: String,
}

impl ResultRow {
    /// The row of candidate `row` = `x` scored as `s`.
    pub fn new(
        row: usize,
        x: [f64; 4],
        s: super::tune::Scored,
        scenarios: usize,
        problem: &str,
    ) -> Self {
        // The raw values (always finite: Fitness::score never gives NaN or infinity), so that
        // `master tell` sanitises exactly what `master tune` does.
        let e = s.evaluation;
        let two =
            |v: &[f64]| [v.first().copied(), v.get(1).copied()].map(|v| v.unwrap_or(f64::NAN));
        let (f, g) = (two(&e.f), two(&e.g));
        let ind = optim::problem::sanitize(x.to_vec(), e, 2, 2);
        ResultRow {
            row,
            x,
            f,
            g,
            violation: ind.cv,
            status: s.status,
            message: s.message.unwrap_or_default(),
            statistics: s.statistics,
            scenarios,
            problem: problem.to_string(),
        }
    }

    /// Whether the row is one `master evaluate` could have written for a problem of
    /// `scenarios` closed loops per candidate: objectives non-negative, the violation the one
    /// its constraints give, the status matching its statistics. `master tell` refuses any
    /// other (an edited or mixed-up results file), naming the first broken rule.
    pub fn check(&self, scenarios: usize) -> std::result::Result<(), String> {
        if self.scenarios != scenarios {
            return Err(format!(
                "{} closed loops per candidate, the state's problem has {scenarios}",
                self.scenarios
            ));
        }
        if self.f.iter().any(|&f| f < 0.0) {
            return Err(format!(
                "f1 = {}, f2 = {}: objectives are never negative",
                self.f[0], self.f[1]
            ));
        }
        let cv = optim::problem::sanitize(self.x.to_vec(), self.evaluation(), 2, 2).cv;
        if cv.to_bits() != self.violation.to_bits() {
            return Err(format!(
                "violation = {} but g1 = {}, g2 = {} give {cv}",
                self.violation, self.g[0], self.g[1]
            ));
        }
        let s = &self.statistics;
        let consistent = match self.status {
            // A failed candidate scores f2 = 1e6 (FMU error or non-finite objectives).
            Status::Failed => self.f[1] == 1e6,
            Status::StoppedEarly => s.failures == 0 && s.early_stops >= 1,
            Status::Ok => s.failures == 0 && s.early_stops == 0,
        };
        if !consistent {
            return Err(format!(
                "status {} with f2 = {}, {} failures and {} early stops",
                self.status.as_str(),
                self.f[1],
                s.failures,
                s.early_stops
            ));
        }
        Ok(())
    }

    /// The evaluation NSGA-II is told.
    pub fn evaluation(&self) -> optim::problem::Evaluation {
        optim::problem::Evaluation::constrained(self.f.to_vec(), self.g.to_vec())
    }
}

fn csv_error(path: &Path, e: impl fmt::Display) -> Error {
    Error::config(path.display().to_string(), e.to_string())
}

/// The column indices of `names` in a header (an error names the missing column).
fn columns(path: &Path, header: &csv::StringRecord, names: &[&str]) -> Result<Vec<usize>> {
    names
        .iter()
        .map(|n| {
            header.iter().position(|h| h.trim() == *n).ok_or_else(|| {
                csv_error(
                    path,
                    format!(
                        "no column \"{n}\" in the header (expected {})",
                        names.join(",")
                    ),
                )
            })
        })
        .collect()
}

fn open(path: &Path) -> Result<csv::Reader<std::fs::File>> {
    let file = std::fs::File::open(path).map_err(|e| Error::io(path, e))?;
    Ok(csv::ReaderBuilder::new().flexible(false).from_reader(file))
}

fn field<'r>(
    path: &Path,
    rec: &'r csv::StringRecord,
    row: usize,
    col: usize,
    name: &str,
) -> Result<&'r str> {
    rec.get(col)
        .map(str::trim)
        .ok_or_else(|| csv_error(path, format!("row {row}: no {name}")))
}

fn number(path: &Path, rec: &csv::StringRecord, row: usize, col: usize, name: &str) -> Result<f64> {
    let text = field(path, rec, row, col, name)?;
    let v: f64 = text.parse().map_err(|_| {
        csv_error(
            path,
            format!("row {row}: {name} \"{text}\" is not a number"),
        )
    })?;
    if !v.is_finite() {
        return Err(csv_error(path, format!("row {row}: {name} is {v}")));
    }
    Ok(v)
}

fn integer(
    path: &Path,
    rec: &csv::StringRecord,
    row: usize,
    col: usize,
    name: &str,
) -> Result<usize> {
    let text = field(path, rec, row, col, name)?;
    text.parse()
        .map_err(|_| csv_error(path, format!("row {row}: {name} \"{text}\" is not a count")))
}

/// Reads a candidates file (header with `Kp,Kd,Ki,Ka`, one candidate a row; other columns are
/// ignored). Errors name the file and the row (0-based, the first line after the header is
/// row 0).
pub fn read_candidates(path: &Path) -> Result<Vec<[f64; 4]>> {
    cosim::output::protect_input(path);
    let mut reader = open(path)?;
    let header = reader.headers().map_err(|e| csv_error(path, e))?.clone();
    let cols = columns(path, &header, &CANDIDATE_COLUMNS)?;
    let mut out = Vec::new();
    for (row, rec) in reader.records().enumerate() {
        let rec = rec.map_err(|e| csv_error(path, format!("row {row}: {e}")))?;
        let mut x = [0.0; 4];
        for (k, &c) in cols.iter().enumerate() {
            x[k] = number(path, &rec, row, c, CANDIDATE_COLUMNS[k])?;
        }
        out.push(x);
    }
    Ok(out)
}

/// The text of a candidates file (shortest round-trip numbers).
pub fn candidates_text(xs: &[Vec<f64>]) -> String {
    let mut s = CANDIDATE_COLUMNS.join(",");
    s.push('\n');
    for x in xs {
        let cells: Vec<String> = x.iter().map(|v| format!("{v:?}")).collect();
        s.push_str(&cells.join(","));
        s.push('\n');
    }
    s
}

/// Writes a results file atomically.
pub fn write_results(path: &Path, rows: &[ResultRow]) -> Result<()> {
    let mut w = csv::Writer::from_writer(Vec::new());
    let io = |e: csv::Error| Error::io(path, std::io::Error::other(e));
    w.write_record(RESULT_COLUMNS).map_err(io)?;
    for r in rows {
        let n = |v: f64| format!("{v:?}");
        let rec = [
            r.row.to_string(),
            n(r.x[0]),
            n(r.x[1]),
            n(r.x[2]),
            n(r.x[3]),
            n(r.f[0]),
            n(r.f[1]),
            n(r.violation),
            r.status.as_str().to_string(),
            r.message.replace(['\n', '\r'], " "),
            n(r.g[0]),
            n(r.g[1]),
            r.statistics.early_stops.to_string(),
            r.statistics.failures.to_string(),
            r.statistics.steps.to_string(),
            r.scenarios.to_string(),
            r.problem.clone(),
        ];
        w.write_record(&rec).map_err(io)?;
    }
    let bytes = w
        .into_inner()
        .map_err(|e| Error::io(path, std::io::Error::other(e.to_string())))?;
    output::write_atomic(path, &bytes)
}

/// Reads a results file written by [`write_results`].
pub fn read_results(path: &Path) -> Result<Vec<ResultRow>> {
    let mut reader = open(path)?;
    let header = reader.headers().map_err(|e| csv_error(path, e))?.clone();
    let c = columns(path, &header, &RESULT_COLUMNS)?;
    let mut out = Vec::new();
    for (line, rec) in reader.records().enumerate() {
        let rec = rec.map_err(|e| csv_error(path, format!("line {}: {e}", line + 2)))?;
        let row = integer(path, &rec, line, c[0], "row")?;
        let num = |i: usize| number(path, &rec, row, c[i], RESULT_COLUMNS[i]);
        let status_text = field(path, &rec, row, c[8], "status")?;
        let status = Status::parse(status_text).ok_or_else(|| {
            csv_error(
                path,
                format!("row {row}: status \"{status_text}\" (ok, stopped_early or failed)"),
            )
        })?;
        out.push(ResultRow {
            row,
            x: [num(1)?, num(2)?, num(3)?, num(4)?],
            f: [num(5)?, num(6)?],
            violation: num(7)?,
            status,
            message: field(path, &rec, row, c[9], "message")?.to_string(),
            g: [num(10)?, num(11)?],
            statistics: Statistics {
                early_stops: integer(path, &rec, row, c[12], "early_stops")?,
                failures: integer(path, &rec, row, c[13], "failures")?,
                steps: integer(path, &rec, row, c[14], "steps")?,
            },
            scenarios: integer(path, &rec, row, c[15], "scenarios")?,
            problem: field(path, &rec, row, c[16], "problem")?.to_string(),
        });
    }
    Ok(out)
}

/// Scores the rows `slice` of `candidates` in parallel on the current rayon pool (a progress
/// bar; Ctrl-C stops with an error and nothing written).
pub fn evaluate(
    fitness: &Fitness<'_>,
    candidates: &[[f64; 4]],
    slice: Slice,
    problem: &str,
    common: &Common,
) -> Result<Vec<ResultRow>> {
    let rows = slice.rows(candidates.len());
    let bar = common.bar(rows.len() as u64, &format!("evaluate slice {slice}"));
    let scored: Vec<Option<ResultRow>> = rows
        .into_par_iter()
        .map(|row| {
            if common.cancel.load(Ordering::Relaxed) {
                return None;
            }
            let x = candidates[row];
            let r = ResultRow::new(row, x, fitness.score(x), fitness.runs(), problem);
            bar.inc(1);
            Some(r)
        })
        .collect();
    bar.finish_and_clear();
    scored
        .into_iter()
        .collect::<Option<Vec<_>>>()
        .ok_or_else(|| Error::config("evaluate", "cancelled (Ctrl-C); nothing written"))
}
