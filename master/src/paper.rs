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

/// NSGA-II's population in step 2 (Sec. 5) ...
pub const NSGA_POP: usize = 200;
/// ... and its generations.
pub const NSGA_GENERATIONS: usize = 200;
/// The PSO of the PID baseline: swarm size ...
pub const PSO_SWARM: usize = 40;
/// ... and iterations.
pub const PSO_ITERATIONS: usize = 100;

/// The controller FMU of the paper's loop, whose parameters the experiments set for every run.
pub const CONTROLLER: &str = "controller";
/// The controller's parameters the experiments set: the mode (0 fuzzy PID-type, 1 plain PID),
/// alpha, Ku, the scaling factors x in the order of [`GAINS`], and the PID's gains in the
/// order of [`PID_GAINS`].
pub const CONTROLLER_MODE: &str = "mode";
/// The blurring degree's parameter.
pub const CONTROLLER_ALPHA: &str = "alpha";
/// The output scaling factor's parameter.
pub const CONTROLLER_KU: &str = "Ku";
/// The plain PID's gains, by parameter name, in the order of [`PID_GAINS`].
pub const CONTROLLER_PID_GAINS: [&str; 3] = ["pid_Kp", "pid_Ki", "pid_Kd"];

/// The labels (file-name prefixes) of the studies.
pub mod labels {
    /// Step 2 at step 1's alpha and Ku.
    pub const IT2: &str = "it2";
    /// Step 2 at the paper's alpha 0.5 and Ku 44.
    pub const IT2_PAPER: &str = "it2_paper";
    /// Step 2 at the paper's alpha and Ku with the tracking constraint
    /// (`master/problems/paper_usable.toml`).
    pub const IT2_USABLE: &str = "it2_usable";
    /// Step 2 over scenarios (`--scenarios`).
    pub const IT2_ROBUST: &str = "it2_robust";
    /// The type-1 FLC (alpha = 0) tuned by NSGA-II.
    pub const TYPE1: &str = "type1";
}

/// Ku when only alpha is given and no sweep says more: the paper's 44 at its alpha 0.5 (to
/// within 1e-12), else unknown.
pub fn paper_ku(alpha: f64) -> Option<f64> {
    ((alpha - PAPER_ALPHA).abs() < 1e-12).then_some(PAPER_KU)
}

/// Step 1's Ku at an alpha it swept.
pub type SweptKu<'a> = &'a dyn Fn(f64) -> Option<f64>;

/// Where step 2's alpha and Ku may come from, in order of precedence.
#[derive(Clone, Copy, Default)]
pub struct AlphaKuSources<'a> {
    /// Given on the command line.
    pub given: (Option<f64>, Option<f64>),
    /// Those of the interrupted run being resumed.
    pub resumed: Option<(Option<f64>, f64)>,
    /// Step 1's chosen alpha, and its Ku at any alpha it swept.
    pub sweep: Option<(f64, SweptKu<'a>)>,
    /// The controller has no blurring degree (a `.fis` controller, docs/fis.md 9.5).
    pub no_alpha: bool,
}

/// The one rule that gives step 2's alpha and Ku: alpha as given, else the resumed run's,
/// else step 1's choice, else the paper's 0.5; Ku as given, else the resumed run's, else step
/// 1's Ku at that alpha, else the paper's 44 if alpha is the paper's 0.5. `None` for Ku: no
/// rule gives one. A controller without a blurring degree has no alpha (a given one is left
/// for the experiment to refuse), and its Ku is as given, else the resumed run's, else the
/// paper's 44.
pub fn alpha_and_ku(s: &AlphaKuSources) -> (Option<f64>, Option<f64>) {
    if s.no_alpha {
        let ku = s.given.1.or(s.resumed.map(|r| r.1)).unwrap_or(PAPER_KU);
        return (s.given.0, Some(ku));
    }
    let alpha = s
        .given
        .0
        .or(s.resumed.and_then(|r| r.0))
        .or(s.sweep.map(|w| w.0))
        .unwrap_or(PAPER_ALPHA);
    let ku = s
        .given
        .1
        .or(s.resumed.map(|r| r.1))
        .or(s.sweep.and_then(|w| (w.1)(alpha)))
        .or(paper_ku(alpha));
    (Some(alpha), ku)
}

/// The rows of the paper's Table 1 that its text gives (Kp, Kd, Ki, Ka, f1, f2): solutions
/// 1-5 and 196-200 of its 200-point Pareto set.
pub const PAPER_TABLE1: [[f64; 6]; 10] = [
    [10.2423, 0.2419, 0.3440, 0.7715, 0.2673, 11.9733],
    [10.0014, 0.0807, 0.0160, 0.5000, 4.5401, 11.6663],
    [10.2366, 0.2422, 0.3244, 0.7703, 0.2688, 11.9556],
    [10.0148, 0.2008, 0.1914, 0.7876, 0.4305, 11.8495],
    [10.0125, 0.2038, 0.1791, 0.7817, 0.4541, 11.8421],
    [10.0032, 0.3267, 0.1488, 0.5952, 0.6949, 11.7859],
    [10.0057, 0.3120, 0.1403, 0.5919, 0.7515, 11.7760],
    [10.5219, 0.3095, 0.1613, 0.5951, 0.5998, 11.8073],
    [10.0301, 0.2357, 0.2762, 0.7719, 0.2988, 11.9180],
    [10.0048, 0.3140, 0.1334, 0.5659, 0.8851, 11.7569],
];

/// The paper's Table 2 (min f1, min f2) and its chosen compromise (f1, f2 not given).
pub const PAPER_MIN_F1: [f64; 6] = PAPER_TABLE1[0];
/// Table 2, minimum f2.
pub const PAPER_MIN_F2: [f64; 6] = PAPER_TABLE1[1];
/// The compromise of the paper's text (Kp, Kd, Ki, Ka).
pub const PAPER_COMPROMISE: [f64; 4] = [10.0184, 0.3242, 0.1838, 0.6394];
