//! The paper's tables and figures beside ours (`report.md` in the output folder).

use std::fmt::Write as _;

use super::Layout;
use super::figure::{self, Axis, Figure, Mark, Series};
use super::style;
use crate::error::Result;
use crate::experiments::baseline::PidResult;
use crate::experiments::robustness::RobustnessResult;
use crate::experiments::sweep::SweepResult;
use crate::experiments::tune::{ParetoPoint, TuneResult};
use crate::output;
use crate::paper::{PAPER_COMPROMISE, PAPER_MIN_F1, PAPER_MIN_F2, PAPER_TABLE1, USABLE_MAX_ERROR};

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

fn max_error(p: &ParetoPoint) -> String {
    p.max_abs_error.map_or("-".into(), |m| format!("{m:.5}"))
}

/// An inline image link to `file` beside report.md if the file exists, else a sentence that
/// says it was not drawn (a figure with no value to draw is not written).
fn image(s: &mut String, layout: &Layout, file: &str, alt: &str) {
    if layout.path(file).is_file() {
        let _ = writeln!(s, "![{alt}]({file})\n");
    } else {
        let _ = writeln!(s, "No figure of {alt}: it has no value to draw.\n");
    }
}

/// What the report is made of (each part optional).
#[derive(Clone, Copy, Debug, Default)]
pub struct ReportInputs<'a> {
    /// Step 1.
    pub sweep: Option<&'a SweepResult>,
    /// Step 1 of a controller without a blurring degree, and its FMU (`paper --controller`).
    pub own_sets: Option<(
        &'a crate::experiments::sweep::OwnSetsResult,
        &'a std::path::Path,
    )>,
    /// Step 2 at step 1's alpha and Ku (label "it2").
    pub it2: Option<&'a TuneResult>,
    /// Step 2 at the paper's alpha 0.5, Ku 44 (label "it2_paper").
    pub it2_paper: Option<&'a TuneResult>,
    /// Step 2 at the paper's alpha and Ku with the 1 deg tracking constraint
    /// (`master/problems/paper_usable.toml`, label "it2_usable").
    pub it2_usable: Option<(
        &'a crate::problem::Problem,
        &'a crate::experiments::problem_tune::Tuning,
        &'a cosim::system::SystemConfig,
    )>,
    /// The type-1 FLC baseline.
    pub type1: Option<&'a TuneResult>,
    /// The PSO-tuned PID baseline.
    pub pid: Option<&'a PidResult>,
    /// The robustness study.
    pub robustness: Option<&'a RobustnessResult>,
    /// Wall time of the run (s).
    pub wall_seconds: f64,
}

/// A tuning's section: Table 1 (the Pareto set), Table 2 beside the paper's, the usable share,
/// the front and the responses of min f1, min f2 and the usable compromise.
fn tune_section(s: &mut String, layout: &Layout, t: &TuneResult, heading: &str, paper: bool) {
    let label = &t.config.label;
    let n = t.pareto.len();
    let _ = writeln!(
        s,
        "## {heading}\n\nalpha = {}, Ku = {:.4}, population {}, generations {}, seed {}; {} closed loops \
         ({} stopped early at f1 > 10, {} failed){}. The feasible Pareto set has {n} points \
         (`{label}_pareto.csv`).\n",
        t.config.alpha_text(),
        t.config.ku,
        t.config.pop,
        t.config.generations,
        t.config.seed,
        t.evaluations,
        t.early_stops,
        t.failures,
        if t.cancelled {
            "; cancelled (Ctrl-C) before the last generation"
        } else {
            ""
        }
    );
    let share = if n > 0 {
        100.0 * t.usable as f64 / n as f64
    } else {
        0.0
    };
    let _ = writeln!(
        s,
        "**Usable points** (largest joint error <= 1 deg = {USABLE_MAX_ERROR} rad, from one full run of each \
         Pareto point after the tuning): {} of {n} ({share:.1} %).\n",
        t.usable
    );
    image(
        s,
        layout,
        &format!("{label}_fig13_pareto.svg"),
        &format!("Fig. 13: Pareto front ({label})"),
    );
    if paper {
        let _ = writeln!(
            s,
            "Table 2 and the compromise beside the paper's:\n\n| | Kp | Kd | Ki | Ka | f1 | f2 | max abs(e) (rad) |\n|---|---|---|---|---|---|---|---|"
        );
        let _ = writeln!(s, "| paper min f1 | {} | - |", paper_row(&PAPER_MIN_F1));
    } else {
        let _ = writeln!(
            s,
            "| | Kp | Kd | Ki | Ka | f1 | f2 | max abs(e) (rad) |\n|---|---|---|---|---|---|---|---|"
        );
    }
    if let Some(p) = &t.min_f1 {
        let _ = writeln!(s, "| ours min f1 | {} | {} |", row(p), max_error(p));
    }
    if paper {
        let _ = writeln!(s, "| paper min f2 | {} | - |", paper_row(&PAPER_MIN_F2));
    }
    if let Some(p) = &t.min_f2 {
        let _ = writeln!(s, "| ours min f2 | {} | {} |", row(p), max_error(p));
    }
    if paper {
        let _ = writeln!(
            s,
            "| paper compromise (by hand) | {} | - | - | - |",
            paper_row(&PAPER_COMPROMISE)
        );
    }
    match &t.compromise {
        Some(p) => {
            let _ = writeln!(
                s,
                "| ours compromise (usable, nearest the ideal point) | {} | {} |",
                row(p),
                max_error(p)
            );
        }
        None => {
            let _ = writeln!(
                s,
                "| ours compromise | no usable point | - | - | - | - | - | - |"
            );
        }
    }
    s.push('\n');
    if t.compromise.is_none() {
        let _ = writeln!(
            s,
            "No Pareto point is usable, so there is no compromise to show.\n"
        );
    }
    if let (Some(a), Some(b)) = (&t.min_f1, &t.min_f2) {
        let _ = writeln!(
            s,
            "Ranges over our Pareto set: f1 {:.4} to {:.4}, f2 {:.4} to {:.4} (the paper's Table 1 rows: \
             f1 0.2673 to 4.5401, f2 11.6663 to 11.9733).\n",
            a.f1, b.f1, b.f2, a.f2
        );
    }
    if paper {
        let _ = writeln!(
            s,
            "Table 1, the rows the paper prints (solutions 1-5 and 196-200 of 200):\n\n| paper | Kp | Kd | Ki | Ka | f1 | f2 |\n|---|---|---|---|---|---|---|"
        );
        for (i, p) in PAPER_TABLE1.iter().enumerate() {
            let no = if i < 5 { i + 1 } else { 196 + i - 5 };
            let _ = writeln!(s, "| {no} | {} |", paper_row(p));
        }
        s.push('\n');
    }
    let _ = writeln!(
        s,
        "<details><summary>Table 1, ours: the whole Pareto set ({n} points, by f1)</summary>\n\n\
         | # | Kp | Kd | Ki | Ka | f1 | f2 | max abs(e) (rad) | usable |\n|---|---|---|---|---|---|---|---|---|"
    );
    for (i, p) in t.pareto.iter().enumerate() {
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} |",
            i + 1,
            row(p),
            max_error(p),
            if p.usable() { "yes" } else { "no" }
        );
    }
    let _ = writeln!(s, "\n</details>\n");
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
                "| {} | {:.5} | {:.4} | {:.1} | {} |",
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
            "Errors and torques (Fig. 14, 15, 17), the three on shared axes:\n"
        );
        for r in &t.responses {
            image(
                s,
                layout,
                &format!("{label}_{}_errors.svg", r.name),
                &format!("errors, {label} {}", r.name),
            );
            image(
                s,
                layout,
                &format!("{label}_{}_torques.svg", r.name),
                &format!("torques, {label} {}", r.name),
            );
        }
    }
    if let Some(hv) = t.hypervolume.last() {
        let _ = writeln!(
            s,
            "Hypervolume of the final feasible front (reference point f1 = 10, f2 = 20): {hv:.4}.\n"
        );
    }
    image(
        s,
        layout,
        &format!("{label}_hypervolume.svg"),
        &format!("hypervolume per generation ({label})"),
    );
}

/// Writes report.md: the paper's numbers and ours side by side, the figures inline.
pub fn write(layout: &Layout, r: &ReportInputs) -> Result<()> {
    let mut s = String::new();
    let _ = writeln!(s, "# The paper beside ours\n");
    let _ = writeln!(
        s,
        "Lu & Liu (2016), PID-type IT2 FLC for a Delta robot, reproduced by co-simulation of three FMI 2.0 FMUs \
         (controller, plant, trajectory; docs/model.md 4.4). Our plant is the lumped-mass model of docs/model.md 2, \
         not the authors' robot, so the numbers differ; the method is the paper's. Wall time of this run: {:.1} s.\n",
        r.wall_seconds
    );
    if let Some(sw) = r.sweep {
        s.push_str(&super::sweep::report_section(sw, ""));
        s.push('\n');
    }
    if let Some((own, fmu)) = r.own_sets {
        s.push_str(&super::sweep::own_sets_report_section(own, fmu));
        s.push('\n');
    }
    let (ours, theirs) = if r.own_sets.is_some() {
        (
            "Step 2 at our step-1 Ku: NSGA-II over [Kp, Kd, Ki, Ka] (Tables 1-2, Fig. 13-15, 17)",
            "Step 2 at the paper's Ku = 44 (its alpha does not apply; Tables 1-2)",
        )
    } else {
        (
            "Step 2 at our step-1 alpha and Ku: NSGA-II over [Kp, Kd, Ki, Ka] (Tables 1-2, Fig. 13-15, 17)",
            "Step 2 at the paper's alpha = 0.5, Ku = 44 (Tables 1-2 on equal terms)",
        )
    };
    if let Some(t) = r.it2 {
        tune_section(&mut s, layout, t, ours, true);
    }
    if let Some(t) = r.it2_paper {
        tune_section(&mut s, layout, t, theirs, true);
    }
    if let Some((problem, t, _)) = r.it2_usable {
        usable_section(&mut s, layout, problem, t, r.it2_paper)?;
    }
    if let Some(t) = r.type1 {
        tune_section(
            &mut s,
            layout,
            t,
            if r.own_sets.is_some() {
                "Baseline: the project's type-1 FLC (alpha = 0, Ku by the step-1 rule at alpha = 0), same NSGA-II"
            } else {
                "Baseline: type-1 FLC (alpha = 0, Ku from step 1), same NSGA-II"
            },
            false,
        );
    }
    if let Some(p) = r.pid {
        let _ = writeln!(
            s,
            "## Baseline: PSO-tuned PID on f1 (Fig. 16)\n\nKp = {:.3}, Ki = {:.3}, Kd = {:.4}: f1 = {:.4}, f2 = {:.4}, \
             max abs(e) = {} rad ({} closed loops; box Kp <= {}, Ki <= {}, Kd <= {}{}). The paper reports that the \
             optimised PID tracks worse than the IT2 FLC, with slightly less torque.\n",
            p.gains[0],
            p.gains[1],
            p.gains[2],
            p.f1,
            p.f2,
            p.max_abs_error.map_or("-".into(), |m| format!("{m:.5}")),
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
        image(&mut s, layout, "pid_errors.svg", "errors, PSO PID");
        image(&mut s, layout, "pid_torques.svg", "torques, PSO PID");
    }
    // The controllers side by side at nominal conditions.
    let mut beside: Vec<(String, f64, f64, Option<f64>)> = Vec::new();
    for (name, t) in [
        ("IT2", r.it2),
        (
            if r.own_sets.is_some() {
                "IT2 at the paper's Ku"
            } else {
                "IT2 at the paper's alpha, Ku"
            },
            r.it2_paper,
        ),
        ("type-1", r.type1),
    ] {
        let Some(t) = t else { continue };
        for (what, p) in [("min f1", &t.min_f1), ("usable compromise", &t.compromise)] {
            if let Some(p) = p {
                beside.push((format!("{name} {what}"), p.f1, p.f2, p.max_abs_error));
            }
        }
    }
    if let Some(p) = r.pid {
        beside.push(("PSO PID".into(), p.f1, p.f2, p.max_abs_error));
    }
    if beside.len() > 1 {
        let _ = writeln!(
            s,
            "## The controllers side by side (nominal plant)\n\n| controller | f1 (rad s^2) | f2 (N m) | max abs(e) (rad) |\n|---|---|---|---|"
        );
        for (name, f1, f2, m) in &beside {
            let _ = writeln!(
                s,
                "| {name} | {f1:.4} | {f2:.4} | {} |",
                m.map_or("-".into(), |m| format!("{m:.5}"))
            );
        }
        s.push('\n');
    }
    if let Some(rob) = r.robustness {
        s.push_str(&super::robustness::report_section(rob, ""));
    }
    if let Some(robust) = saved_robust(layout) {
        s.push_str(&robust_section(layout, &robust, r.it2)?);
    }
    output::write_atomic(&layout.path("report.md"), s.as_bytes())?;
    let mut fronts = Vec::new();
    for t in [r.it2, r.it2_paper, r.type1].into_iter().flatten() {
        fronts.push(tune_front(layout, t));
    }
    if let Some((problem, t, system)) = r.it2_usable {
        fronts.push(problem_front(layout, problem, t, system));
    }
    super::report_html::write(layout, &s, &fronts)
}

/// The recorded responses of tuning `label` (`min_f1`, ... , as in `names`).
fn responses(
    layout: &Layout,
    label: &str,
    names: &[String],
) -> std::collections::BTreeMap<String, super::report_html::Response> {
    names
        .iter()
        .filter_map(|n| {
            let r = super::report_html::read_response(&layout.response_csv(label, n))?;
            Some((n.clone(), r))
        })
        .collect()
}

/// The front of a tuning of the paper's problem to explore in report.html: its points (usable
/// or not) and the paper's Table 1 rows, the recorded responses of min f1, min f2 and the
/// compromise.
fn tune_front(layout: &Layout, t: &TuneResult) -> super::report_html::Front {
    use super::report_html::{Front, FrontPoint, FrontSeries};
    let label = &t.config.label;
    let chosen = [
        ("min_f1", &t.min_f1),
        ("min_f2", &t.min_f2),
        ("compromise", &t.compromise),
    ];
    let point = |p: &ParetoPoint| FrontPoint {
        x: p.x().to_vec(),
        f: [p.f1, p.f2],
        extra: vec![p.max_abs_error],
        response: chosen
            .iter()
            .find(|(_, c)| c.as_ref().is_some_and(|c| c.x() == p.x()))
            .map(|(n, _)| n.to_string()),
    };
    let colour = style::hex(style::of_label(label));
    let (usable, not): (Vec<&ParetoPoint>, Vec<&ParetoPoint>) =
        t.pareto.iter().partition(|p| p.usable());
    let series = vec![
        FrontSeries {
            label: format!("{label}, usable"),
            colour: colour.clone(),
            hollow: false,
            points: usable.into_iter().map(point).collect(),
        },
        FrontSeries {
            label: format!("{label}, max |e| > 1 deg"),
            colour,
            hollow: true,
            points: not.into_iter().map(point).collect(),
        },
        FrontSeries {
            label: "paper (Table 1)".into(),
            colour: style::hex(style::PAPER),
            hollow: false,
            points: PAPER_TABLE1
                .iter()
                .map(|p| FrontPoint {
                    x: p[..4].to_vec(),
                    f: [p[4], p[5]],
                    extra: vec![None],
                    response: None,
                })
                .collect(),
        },
    ];
    let names: Vec<String> = chosen.iter().map(|(n, _)| n.to_string()).collect();
    Front {
        figure: format!("{label}_fig13_pareto.svg"),
        title: format!("the Pareto front of {label}"),
        vars: crate::paper::GAINS.iter().map(|g| g.to_string()).collect(),
        objectives: ["f1 = ITAE (rad s^2)".into(), "f2 = mean |tau| (N m)".into()],
        extras: vec!["max abs(e) (rad)".into()],
        series,
        responses: responses(layout, label, &names),
    }
}

/// The front of a tuning through a problem file to explore in report.html: the problem's
/// variables, objectives and constraints by name.
fn problem_front(
    layout: &Layout,
    problem: &crate::problem::Problem,
    t: &crate::experiments::problem_tune::Tuning,
    system: &cosim::system::SystemConfig,
) -> super::report_html::Front {
    use super::report_html::{Front, FrontPoint, FrontSeries};
    let label = &t.settings.label;
    let same = |a: &crate::experiments::problem_tune::Point,
                b: &crate::experiments::problem_tune::Point| a.x == b.x;
    let point = |p: &crate::experiments::problem_tune::Point| FrontPoint {
        x: p.x.clone(),
        f: [
            p.f.first().copied().unwrap_or(f64::NAN),
            p.f.get(1).copied().unwrap_or(f64::NAN),
        ],
        extra: p.constraints.iter().map(|&c| Some(c)).collect(),
        response: t
            .best
            .iter()
            .find(|(_, b)| same(b, p))
            .map(|(n, _)| n.clone())
            .or_else(|| {
                t.compromise
                    .as_ref()
                    .filter(|c| same(c, p))
                    .map(|_| crate::experiments::problem_tune::COMPROMISE.to_string())
            }),
    };
    let objective = |k: usize| {
        problem.objectives.get(k).map_or(String::new(), |o| {
            format!(
                "{} = {} ({})",
                o.name,
                o.measure.name(),
                crate::problem::criterion_unit(system, o)
            )
        })
    };
    let names = crate::experiments::problem_tune::chosen_names(problem);
    Front {
        figure: format!("{label}_front.svg"),
        title: format!("the Pareto front of {label}"),
        vars: problem.variables.iter().map(|v| v.name.clone()).collect(),
        objectives: [objective(0), objective(1)],
        extras: problem
            .constraints
            .iter()
            .map(|c| format!("{} ({})", c.name, crate::problem::criterion_unit(system, c)))
            .collect(),
        series: vec![FrontSeries {
            label: format!("{label}, feasible"),
            colour: style::hex(style::of_label(label)),
            hollow: false,
            points: t.pareto.iter().map(point).collect(),
        }],
        responses: responses(layout, label, &names),
    }
}

/// Step 2 with the tracking constraint: its front beside the unconstrained one at the same
/// alpha and Ku, and its best and compromise points.
fn usable_section(
    s: &mut String,
    layout: &Layout,
    problem: &crate::problem::Problem,
    t: &crate::experiments::problem_tune::Tuning,
    unconstrained: Option<&TuneResult>,
) -> Result<()> {
    let label = &t.settings.label;
    let n = t.pareto.len();
    // Where the unconstrained run says it, its alpha and Ku (a .fis controller has no alpha).
    let at = unconstrained.map_or("alpha = 0.5, Ku = 44".to_string(), |u| {
        match u.config.alpha {
            Some(a) => format!("alpha = {a}, Ku = {}", u.config.ku),
            None => format!("Ku = {} (no alpha: the .fis file's sets)", u.config.ku),
        }
    });
    let largest = t
        .pareto
        .iter()
        .flat_map(|p| p.constraints.iter().copied())
        .fold(f64::NAN, f64::max);
    let _ = writeln!(
        s,
        "## Step 2 with the tracking constraint the paper lacks: max abs(q_ref_i - q_i) <= 1 deg on every joint\n\n\
         The paper's problem at {at} with one more constraint per joint \
         (`master/problems/paper_usable.toml`, docs/problems.md): population {}, generations {}, seed {}; {} closed \
         loops ({} stopped early at f1 > 10, {} failed){}. Its feasible Pareto set has {n} points (`{label}_pareto.csv`){}.\n",
        t.settings.pop,
        t.settings.generations,
        t.settings.seed,
        t.evaluations,
        t.statistics.early_stops,
        t.statistics.failures,
        if t.cancelled {
            "; cancelled (Ctrl-C) before the last generation"
        } else {
            ""
        },
        if n > 0 {
            format!(
                ", every one within 1 deg by construction (largest joint error over the front: {largest:.5} rad)"
            )
        } else {
            String::new()
        }
    );
    if let Some(u) = unconstrained {
        let _ = writeln!(
            s,
            "Without the constraint, {} of the {} points of the front at the same alpha and Ku are usable.
",
            u.usable,
            u.pareto.len()
        );
    }
    let mut front = Figure::new(
        format!("Pareto fronts at {at}, free and with max |e| <= 1 deg"),
        Axis::linear("f1 = ITAE", "rad s^2"),
        Axis::linear("f2 = mean |tau|", "N m"),
    );
    // The constrained front first, so that the free front's points, drawn over it, stay in
    // sight where the two coincide.
    front.series.push(Series::new(
        format!("1 deg constraint ({n})"),
        t.pareto.iter().map(|p| p.f[0]).collect(),
        t.pareto.iter().map(|p| p.f[1]).collect(),
        Mark::Dots,
        style::IT2_USABLE,
    ));
    if let Some(u) = unconstrained {
        let (ok, not): (Vec<&ParetoPoint>, Vec<&ParetoPoint>) =
            u.pareto.iter().partition(|p| p.usable());
        front.series.push(Series::new(
            format!("free: |e| > 1 deg ({})", not.len()),
            not.iter().map(|p| p.f1).collect(),
            not.iter().map(|p| p.f2).collect(),
            Mark::Rings,
            style::IT2_PAPER,
        ));
        front.series.push(Series::new(
            format!("free: usable ({})", ok.len()),
            ok.iter().map(|p| p.f1).collect(),
            ok.iter().map(|p| p.f2).collect(),
            Mark::Dots,
            style::IT2_PAPER,
        ));
    }
    let file = format!("{label}_beside_unconstrained.svg");
    figure::write(&layout.path(&file), front.svg()?)?;
    image(
        s,
        layout,
        &file,
        "Pareto fronts with and without the tracking constraint",
    );
    image(
        s,
        layout,
        &format!("{label}_front.svg"),
        &format!("the front of {label} in the problem's objectives"),
    );
    let names: Vec<&str> = problem.variables.iter().map(|v| v.name.as_str()).collect();
    let _ = writeln!(
        s,
        "| | {} | f1 | f2 | max abs(e) (rad) |\n|---|{}---|---|---|",
        names.join(" | "),
        "---|".repeat(names.len())
    );
    let chosen = t
        .best
        .iter()
        .map(|(n, p)| (n.replace('_', " "), p))
        .chain(t.compromise.iter().map(|p| ("compromise".to_string(), p)));
    for (name, p) in chosen {
        let x: Vec<String> = p.x.iter().map(|v| format!("{v:.4}")).collect();
        let m = p.constraints.iter().copied().fold(f64::NAN, f64::max);
        let _ = writeln!(
            s,
            "| {name} | {} | {:.4} | {:.4} | {m:.5} |",
            x.join(" | "),
            p.f[0],
            p.f[1]
        );
    }
    s.push('\n');
    Ok(())
}

/// The robust tuning of the output folder (`master tune --scenarios`), if it has been run.
fn saved_robust(layout: &Layout) -> Option<TuneResult> {
    let text =
        std::fs::read_to_string(layout.summary_json(crate::paper::labels::IT2_ROBUST)).ok()?;
    serde_json::from_str::<TuneResult>(&text)
        .ok()
        .filter(|t| t.scenarios.is_some() && !t.pareto.is_empty())
}

/// The robust front beside the nominal one (docs/scale-out.md): its min f1, min f2 and usable
/// compromise, and both fronts in one figure (`it2_robust_vs_nominal.svg`).
fn robust_section(
    layout: &Layout,
    robust: &TuneResult,
    nominal: Option<&TuneResult>,
) -> Result<String> {
    let mut s = String::new();
    let set = robust.scenarios.as_ref();
    let ids: Vec<&str> = set
        .map(|x| x.scenarios.iter().map(|c| c.id.as_str()).collect())
        .unwrap_or_default();
    let how = match set.map(|x| x.aggregate) {
        Some(crate::experiments::scenarios::Aggregate::Max) => "largest",
        _ => "mean",
    };
    let _ = writeln!(
        s,
        "## Robust tuning: NSGA-II on the {how} f1, f2 over {} scenarios

Each candidate ran every          scenario ({}); f1 and f2 are the {how} over them (`it2_robust_*`, docs/scale-out.md). {} Pareto          points ({} usable, by their largest joint error on the nominal plant) from {} candidates,          alpha = {}, Ku = {:.4}.\n",
        ids.len(),
        ids.join(", "),
        robust.pareto.len(),
        robust.usable,
        robust.evaluations,
        robust.config.alpha_text(),
        robust.config.ku
    );
    let _ = writeln!(
        s,
        "| front | point | Kp | Kd | Ki | Ka | f1 (rad s^2) | f2 (N m) |\n|---|---|---|---|---|---|---|---|"
    );
    let mut row = |front: &str, t: &TuneResult| {
        for (what, p) in [
            ("min f1", t.min_f1),
            ("min f2", t.min_f2),
            ("usable compromise", t.compromise),
        ] {
            if let Some(p) = p {
                let _ = writeln!(
                    s,
                    "| {front} | {what} | {:.4} | {:.4} | {:.4} | {:.4} | {:.4} | {:.4} |",
                    p.kp, p.kd, p.ki, p.ka, p.f1, p.f2
                );
            }
        }
    };
    if let Some(t) = nominal {
        row("nominal", t);
    }
    row(&format!("robust ({how})"), robust);
    s.push('\n');
    let mut plot = Figure::new(
        "Pareto fronts: nominal tuning and robust tuning over the scenarios",
        Axis::linear("f1 = ITAE", "rad s^2"),
        Axis::linear("f2 = mean |tau|", "N m"),
    );
    for (name, t, colour) in [
        ("nominal", nominal, style::IT2),
        ("robust", Some(robust), style::IT2_ROBUST),
    ] {
        if let Some(t) = t {
            plot.series.push(Series::new(
                format!("{name} ({} points)", t.pareto.len()),
                t.pareto.iter().map(|p| p.f1).collect(),
                t.pareto.iter().map(|p| p.f2).collect(),
                Mark::Dots,
                colour,
            ));
        }
    }
    figure::write(&layout.path("it2_robust_vs_nominal.svg"), plot.svg()?)?;
    image(
        &mut s,
        layout,
        "it2_robust_vs_nominal.svg",
        "nominal and robust Pareto fronts",
    );
    let _ = writeln!(
        s,
        "The robust front's f1, f2 are scenario aggregates, so they sit above the nominal front; \
         what it buys is shown by running its points in the robustness study.\n"
    );
    Ok(s)
}
