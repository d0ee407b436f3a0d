//! The paper's objectives (docs/model.md 3.2, Eq. 19-20) from a recorded run:
//! - f1 = sum_i integral_0^tf t |e_i(t)| dt (ITAE, trapezoid rule on the samples k = 0..N);
//! - f2 = sum_i mean_k |tau_i,k| (mean absolute torque of the N steps k = 0..N-1).
//!
//! Also the RMSE of each joint (step 1 of the paper) and the largest error after a time.

use serde::{Deserialize, Serialize};

use cosim::runner::RunResult;

/// The column indices the objectives read (0 is time).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ObjectiveColumns {
    /// `q_1..3`
    pub q: [usize; 3],
    /// `q_ref_1..3`
    pub q_ref: [usize; 3],
    /// `tau_1..3`
    pub tau: [usize; 3],
}

impl ObjectiveColumns {
    /// The recorded columns the objectives read.
    pub const NAMES: [&'static str; 9] = [
        "q_1", "q_2", "q_3", "q_ref_1", "q_ref_2", "q_ref_3", "tau_1", "tau_2", "tau_3",
    ];

    /// Finds `q_i`, `q_ref_i`, `tau_i` among `columns` (time first).
    pub fn find(columns: &[String]) -> Option<Self> {
        let idx = |name: &str| columns.iter().position(|c| c == name);
        let mut out = ObjectiveColumns {
            q: [0; 3],
            q_ref: [0; 3],
            tau: [0; 3],
        };
        for i in 0..3 {
            out.q[i] = idx(Self::NAMES[i])?;
            out.q_ref[i] = idx(Self::NAMES[3 + i])?;
            out.tau[i] = idx(Self::NAMES[6 + i])?;
        }
        Some(out)
    }
}

/// The objectives of one run.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Objectives {
    /// ITAE summed over the joints (Eq. 19), rad s^2.
    pub f1: f64,
    /// Mean absolute torque summed over the joints (Eq. 20), N m.
    pub f2: f64,
    /// RMSE of each joint's error over the samples k = 0..N, rad.
    pub rmse: [f64; 3],
    /// Number of rows the values were computed from.
    pub rows: usize,
}

impl Objectives {
    /// Summed RMSE of the three joints.
    pub fn rmse_sum(&self) -> f64 {
        self.rmse.iter().sum()
    }
}

/// Running ITAE (f1) accumulator, for early stopping while a run goes on.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ItaeAccumulator {
    last: Option<(f64, f64)>,
    /// The ITAE so far.
    pub value: f64,
}

impl ItaeAccumulator {
    /// Adds the sample at time `t` with summed |e| `abs_error` (trapezoid rule on t |e|).
    pub fn push(&mut self, t: f64, abs_error_sum: f64) {
        let y = t * abs_error_sum;
        if let Some((t0, y0)) = self.last {
            self.value += 0.5 * (t - t0) * (y0 + y);
        }
        self.last = Some((t, y));
    }
}

/// Computes the objectives from the rows of `run` (complete or partial).
pub fn compute(run: &RunResult, c: &ObjectiveColumns) -> Objectives {
    compute_with_max_error(run, c).0
}

/// [`compute`] and, in the same pass over the rows, the largest |e_i,k| over the joints and
/// all rows (what [`max_error_after`] gives with no lower time bound).
pub fn compute_with_max_error(run: &RunResult, c: &ObjectiveColumns) -> (Objectives, f64) {
    let n_rows = run.n_rows();
    let mut f1 = [0.0f64; 3];
    let mut sq = [0.0f64; 3];
    let mut abs_tau = [0.0f64; 3];
    let mut max_abs_error = 0.0f64;
    let mut prev: Option<&[f64]> = None;
    for (k, row) in run.data.chunks_exact(run.columns.len().max(1)).enumerate() {
        for i in 0..3 {
            let e = row[c.q_ref[i]] - row[c.q[i]];
            sq[i] += e * e;
            max_abs_error = max_abs_error.max(e.abs());
            if let Some(p) = prev {
                let e0 = p[c.q_ref[i]] - p[c.q[i]];
                f1[i] += 0.5 * (row[0] - p[0]) * (p[0] * e0.abs() + row[0] * e.abs());
            }
            if k + 1 < n_rows {
                abs_tau[i] += row[c.tau[i]].abs();
            }
        }
        prev = Some(row);
    }
    let steps = n_rows.saturating_sub(1).max(1) as f64;
    let objectives = Objectives {
        f1: f1.iter().sum(),
        f2: abs_tau.iter().map(|s| s / steps).sum(),
        rmse: std::array::from_fn(|i| (sq[i] / n_rows.max(1) as f64).sqrt()),
        rows: n_rows,
    };
    (objectives, max_abs_error)
}

/// The largest |e_i| over all joints at times >= `after` (s).
pub fn max_error_after(run: &RunResult, c: &ObjectiveColumns, after: f64) -> f64 {
    (0..run.n_rows())
        .map(|k| run.row(k))
        .filter(|r| r[0] >= after - 1e-12)
        .flat_map(|r| (0..3).map(move |i| (r[c.q_ref[i]] - r[c.q[i]]).abs()))
        .fold(0.0, f64::max)
}

/// The error e_i = q_ref_i - q_i of joint `i` (1..=3) over the rows of `run`, if both are
/// recorded (columns `q_i`, `q_ref_i`).
pub fn joint_error(run: &RunResult, i: usize) -> Option<Vec<f64>> {
    let q = run.column(&format!("q_{i}"))?;
    let r = run.column(&format!("q_ref_{i}"))?;
    Some(r.iter().zip(&q).map(|(a, b)| a - b).collect())
}
