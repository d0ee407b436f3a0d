//! The facts of Lu & Liu (2016) that the experiments use, each declared once (docs/model.md 3):
//! the scaling factors searched in step 2 and their box, the constraint limits, what makes a
//! Pareto point usable, the step-1 result the paper reports, and the one rule that gives Ku
//! when only alpha is known. `master/problems/paper.toml` states the same step 2 as a problem
//! file; `master/tests/problem.rs` checks that the two agree.

/// The scaling factors x = [Kp, Kd, Ki, Ka] of the PID-type IT2 FLC, in the order of x (and
/// of every gain column of the result files).
pub const GAINS: [&str; 4] = ["Kp", "Kd", "Ki", "Ka"];

/// The box of x (docs/model.md 3.4): lower and upper bounds in the order of [`GAINS`].
pub const GAIN_BOUNDS: ([f64; 4], [f64; 4]) = ([10.0, 0.0, 0.0, 0.0], [70.0, 5.0, 5.0, 5.0]);

/// The constraint limits f1 <= 10 (ITAE, which is also the early stop's bound) and f2 <= 20.
pub const LIMITS: [f64; 2] = [10.0, 20.0];

/// A Pareto point is usable when its largest joint error is at most 1 deg (docs/model.md 3.5).
pub const USABLE_MAX_ERROR: f64 = std::f64::consts::PI / 180.0;

/// The paper's step-1 result (Sec. 5): blurring degree 0.5 ...
pub const PAPER_ALPHA: f64 = 0.5;
/// ... and output scaling factor 44.
pub const PAPER_KU: f64 = 44.0;

/// The gains of the plain PID baseline, in the order of its gain vector.
pub const PID_GAINS: [&str; 3] = ["Kp", "Ki", "Kd"];

/// Ku when only alpha is given and no sweep says more: the paper's 44 at its alpha 0.5 (to
/// within 1e-12), else unknown.
pub fn paper_ku(alpha: f64) -> Option<f64> {
    ((alpha - PAPER_ALPHA).abs() < 1e-12).then_some(PAPER_KU)
}
