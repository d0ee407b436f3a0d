//! The paper's tables and figures beside ours (`report.md` in the output folder).

use std::fmt::Write as _;

use super::Common;
use super::baseline::PidResult;
use super::sweep::SweepResult;
use super::tune::{ParetoPoint, TuneResult};
use crate::error::Result;
use crate::output;
use crate::report::plot::{Plot, Series};
use cosim::runner::RunResult;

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

/// Error and torque figures of one run (like Fig. 14-17).
pub fn response_figures(
    common: &Common,
    file_tag: &str,
    title: &str,
    run: &RunResult,
) -> Result<()> {
    let col = |n: &str| run.column(n).unwrap_or_default();
    let t = col("time");
    let mut errors = Plot {
        title: format!("Joint errors e = q_ref - q: {title}"),
        x_label: "time (s)".into(),
        y_label: "error (rad)".into(),
        ..Default::default()
    };
    let mut torques = Plot {
        title: format!("Joint torques: {title}"),
        x_label: "time (s)".into(),
        y_label: "torque (N m)".into(),
        ..Default::default()
    };
    for i in 1..=3 {
        errors.series.push(Series::line(
            format!("joint {i}"),
            t.clone(),
            run.joint_error(i).unwrap_or_default(),
        ));
        torques.series.push(Series::line(
            format!("joint {i}"),
            t.clone(),
            col(&format!("tau_{i}")),
        ));
    }
    output::write_atomic(
        &common.path(&format!("{file_tag}_errors.svg")),
        errors.to_svg().as_bytes(),
    )?;
    output::write_atomic(
        &common.path(&format!("{file_tag}_torques.svg")),
        torques.to_svg().as_bytes(),
    )
}

fn row(p: &ParetoPoint) -> String {
    format!(
        "{:.4} | {:.4} | {:.4} | {:.4} | {:.4} | {:.4}",
        p.kp, p.kd, p.ki, p.ka, p.f1, p.f2
    )
}

fn paper_row(p: &[f64]) -> String {
    p.iter()
        .map(|v| format!("{v:.4}"))
        .collect::<Vec<_>>()
        .join(" | ")
}

/// Writes report.md: the paper's numbers and ours side by side.
pub fn write(
    common: &Common,
    sweep: Option<&SweepResult>,
    it2: Option<&TuneResult>,
    type1: Option<&TuneResult>,
    pid: Option<&PidResult>,
    wall_seconds: f64,
) -> Result<()> {
    let mut s = String::new();
    let _ = writeln!(s, "# The paper beside ours\n");
    let _ = writeln!(
        s,
        "Lu & Liu (2016), PID-type IT2 FLC for a Delta robot, reproduced by co-simulation of two FMI 2.0 FMUs. \
         Our plant is SPEC 2.2's lumped-mass model, not the authors' HIT robot, so the numbers differ; \
         the method is the paper's. Wall time of this run: {wall_seconds:.1} s.\n"
    );
    if let Some(sw) = sweep {
        let _ = writeln!(s, "## Step 1: blurring degree and Ku (Fig. 9, 11)\n");
        let _ = writeln!(s, "| | alpha | Ku | summed RMSE (rad) |\n|---|---|---|---|");
        let _ = writeln!(s, "| paper | 0.5 | 44 | not given |");
        let _ = writeln!(
            s,
            "| ours | {:.2} | {:.3} | {:.5} |\n",
            sw.best_alpha, sw.best_ku, sw.best_rmse_sum
        );
        if sw.best_alpha_on_bound {
            let _ = writeln!(s, "Our best alpha sits on a bound of [0, 1].\n");
        }
        let on_bound: Vec<String> = sw
            .points
            .iter()
            .filter_map(|p| {
                p.ku_on_bound
                    .as_ref()
                    .map(|b| format!("alpha {:.2} ({b})", p.alpha))
            })
            .collect();
        if !on_bound.is_empty() {
            let _ = writeln!(
                s,
                "Ku sits on a bound of [1, 1000] at: {}.\n",
                on_bound.join(", ")
            );
        }
        let _ = writeln!(
            s,
            "The summed RMSE falls with Ku up to the edge of what the 1 ms sampling can take: near the \
             chosen Ku the torque already alternates from sample to sample at times, and a few per cent \
             more Ku makes the loop oscillate (f2 grows from about 12 to about 100 N m). The optimum over \
             alpha is flat (0.1 % between 0.45 and 0.55). Step 2 inherits a Ku without margin.\n"
        );
        let _ = writeln!(
            s,
            "Without integral action (Ki = 0 in step 1) gravity leaves a steady error, so our RMSE and Ku are larger \
             than the paper's would be. Per-alpha values: `sweep.csv`, figure `fig9_rmse_vs_alpha.svg`; control \
             surfaces `fig11_surface_alpha_*.svg`.\n"
        );
        let _ = writeln!(
            s,
            "| alpha | Ku | RMSE 1 | RMSE 2 | RMSE 3 |\n|---|---|---|---|---|"
        );
        for p in &sw.points {
            let _ = writeln!(
                s,
                "| {:.2} | {:.3} | {:.5} | {:.5} | {:.5} |",
                p.alpha, p.ku, p.rmse[0], p.rmse[1], p.rmse[2]
            );
        }
        s.push('\n');
    }
    if let Some(t) = it2 {
        let _ = writeln!(
            s,
            "## Step 2: NSGA-II tuning of [Kp, Kd, Ki, Ka] (Tables 1-2, Fig. 13-15, 17)\n\nalpha = {}, Ku = {:.4}, \
             population {}, generations {}, seed {}; {} closed loops ({} stopped early at f1 > 10, {} failed). \
             Our feasible Pareto set has {} points (`it2_pareto.csv`, `it2_fig13_pareto.svg`).\n",
            t.config.alpha,
            t.config.ku,
            t.config.pop,
            t.config.generations,
            t.config.seed,
            t.evaluations,
            t.early_stops,
            t.failures,
            t.pareto.len()
        );
        let _ = writeln!(
            s,
            "| | Kp | Kd | Ki | Ka | f1 | f2 |\n|---|---|---|---|---|---|---|"
        );
        let _ = writeln!(s, "| paper min f1 | {} |", paper_row(&PAPER_MIN_F1));
        if let Some(p) = &t.min_f1 {
            let _ = writeln!(s, "| ours min f1 | {} |", row(p));
        }
        let _ = writeln!(s, "| paper min f2 | {} |", paper_row(&PAPER_MIN_F2));
        if let Some(p) = &t.min_f2 {
            let _ = writeln!(s, "| ours min f2 | {} |", row(p));
        }
        let _ = writeln!(
            s,
            "| paper compromise | {} | - | - |",
            paper_row(&PAPER_COMPROMISE)
        );
        if let Some(p) = &t.compromise {
            let _ = writeln!(
                s,
                "| ours compromise (nearest the ideal point) | {} |",
                row(p)
            );
        }
        s.push('\n');
        let _ = writeln!(
            s,
            "Ranges over the Pareto set: paper f1 0.2673 to 4.5401, f2 11.6663 to 11.9733."
        );
        if let (Some(a), Some(b)) = (&t.min_f1, &t.min_f2) {
            let _ = writeln!(
                s,
                "Ours: f1 {:.4} to {:.4}, f2 {:.4} to {:.4}.\n",
                a.f1, b.f1, b.f2, a.f2
            );
        }
        if !t.responses.is_empty() {
            let _ = writeln!(
                s,
                "How these gains behave (full runs): largest joint error, lowest platform z (the \
                 trajectory keeps z in [-0.7019, -0.6519] m), largest torque, gains on a bound of \
                 the search box.\n\n| gains | max abs(e) (rad) | min z (m) | max abs(tau) (N m) | on a bound |\n|---|---|---|---|---|"
            );
            for r in &t.responses {
                let _ = writeln!(
                    s,
                    "| {} | {:.4} | {:.4} | {:.1} | {} |",
                    r.name,
                    r.max_abs_error,
                    r.z_min,
                    r.max_abs_torque,
                    if r.gains_on_bound.is_empty() {
                        "-".to_string()
                    } else {
                        r.gains_on_bound.join(", ")
                    }
                );
            }
            s.push('\n');
            let _ = writeln!(
                s,
                "f1 <= 10 admits controllers that let the arms sag far below the trajectory on this \
                 plant: judge the low-f2 end of the front by its errors, not by f2 alone.\n"
            );
        }
        if let Some(hv) = t.hypervolume.last() {
            let _ = writeln!(
                s,
                "Hypervolume of the final feasible front (reference point f1 = 10, f2 = 20): {hv:.4}.\n"
            );
        }
    }
    if let Some(t) = type1 {
        let _ = writeln!(
            s,
            "## Baseline: type-1 FLC (alpha = 0), same NSGA-II\n\nKu = {:.4} (step 1 at alpha = 0).\n",
            t.config.ku
        );
        let _ = writeln!(
            s,
            "| | Kp | Kd | Ki | Ka | f1 | f2 |\n|---|---|---|---|---|---|---|"
        );
        if let Some(p) = &t.min_f1 {
            let _ = writeln!(s, "| type-1 min f1 | {} |", row(p));
        }
        if let Some(p) = &t.min_f2 {
            let _ = writeln!(s, "| type-1 min f2 | {} |", row(p));
        }
        s.push('\n');
    }
    if let Some(p) = pid {
        let _ = writeln!(
            s,
            "## Baseline: PSO-tuned PID on f1 (Fig. 16)\n\nKp = {:.3}, Ki = {:.3}, Kd = {:.4}: f1 = {:.4}, f2 = {:.4} \
             ({} closed loops; box Kp <= {}, Ki <= {}, Kd <= {}{}). The paper reports that the IT2 FLC tracks much \
             better than the optimised PID at slightly larger torque.\n",
            p.gains[0],
            p.gains[1],
            p.gains[2],
            p.f1,
            p.f2,
            p.evaluations,
            p.config.upper[0],
            p.config.upper[1],
            p.config.upper[2],
            if p.widened {
                ", widened once because the optimum sat on a bound"
            } else {
                ""
            }
        );
        if !p.on_bound.is_empty() {
            let _ = writeln!(
                s,
                "The PID optimum sits on a bound: {}.\n",
                p.on_bound.join(", ")
            );
        }
    }
    output::write_atomic(&common.path("report.md"), s.as_bytes())
}
