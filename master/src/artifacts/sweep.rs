//! The files of step 1 (docs/model.md 3.3): `sweep.csv`, `sweep.json`, Fig. 9, Ku(alpha),
//! the control surfaces (Fig. 11) and the input sets (Fig. 8, 10), and the report's step-1
//! section.

use std::fmt::Write as _;

use super::Layout;
use super::figure::{self, Axis, Figure, Heatmap, Mark, Series};
use super::style;
use crate::error::{Error, Result};
use crate::experiments::sweep::{
    GRID, KuRule, OwnSetsResult, SweepFigure, SweepPoint, SweepResult,
};
use crate::output;
use crate::paper::{PAPER_ALPHA, PAPER_KU};

/// Writes sweep.csv, the figures (their names and captions into `result.figures`, in report
/// order) and sweep.json.
pub fn write(layout: &Layout, result: &mut SweepResult) -> Result<()> {
    write_csv(layout, &result.points)?;
    result.figures = write_figures(layout, result)?;
    output::write_json(&layout.path("sweep.json"), &*result)
}

/// Writes `step1_own_sets.json`: step 1 of a controller without a blurring degree.
pub fn write_own_sets(layout: &Layout, result: &OwnSetsResult) -> Result<()> {
    output::write_json(&layout.path("step1_own_sets.json"), result)
}

/// The report's step-1 section for a controller without a blurring degree (the FMU `fmu`).
pub fn own_sets_report_section(r: &OwnSetsResult, fmu: &std::path::Path) -> String {
    let p = &r.point;
    let mut s = String::new();
    let _ = writeln!(
        s,
        "## Step 1: Ku at the controller's own sets
"
    );
    let _ = writeln!(
        s,
        "The fuzzy controller of this run is `{}`, a controller without a blurring degree (a .fis \
         file's rule base in the PID-type structure, docs/fis.md 9.5): its input sets are those of \
         its file, so there is no alpha to sweep. Step 1 applies the paper's Ku rule at those sets: \
         Ku = Ku_crit / {}, Ku_crit the smallest Ku at which the loop (Ki = 0, Ka = Kp = Kd = 1) is \
         not stable, by a {}-point log scan over [{}, {}] and bisection to {} %. Everything labelled \
         IT2 below is this controller; the type-1 FLC and the PID are the paper's baselines on the \
         project's controller (`step1_own_sets.json`).\n",
        fmu.display(),
        crate::experiments::sweep::GAIN_MARGIN,
        r.config.scan_points,
        r.config.scan_bounds.0,
        r.config.scan_bounds.1,
        100.0 * r.config.bisection_tolerance
    );
    let _ = writeln!(
        s,
        "| | Ku | Ku_crit | summed RMSE (rad) | f1 | f2 | closed loops |\n|---|---|---|---|---|---|---|"
    );
    let _ = writeln!(
        s,
        "| this controller | {:.1} | {} | {} | {} | {} | {} |\n",
        p.ku,
        p.ku_crit
            .map_or("not found".to_string(), |k| format!("{k:.1}")),
        num(p.rmse_sum, 5),
        num(p.f1, 4),
        num(p.f2, 4),
        p.evaluations
    );
    s
}

/// sweep.csv: one row per alpha (flags as 0/1, a missing Ku_crit as NaN).
fn write_csv(layout: &Layout, points: &[SweepPoint]) -> Result<()> {
    let columns: Vec<String> = [
        "alpha",
        "Ku",
        "rmse_1",
        "rmse_2",
        "rmse_3",
        "rmse_sum",
        "Ku_on_bound",
        "evaluations",
        "Ku_crit",
        "Ku_crit_found",
        "margin",
        "f1",
        "f2",
        "stable",
        "f2_ref",
        "f2_at_2Ku",
        "complete_at_2Ku",
        "stable_at_2Ku",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    let flag = |b: bool| if b { 1.0 } else { 0.0 };
    let mut data = Vec::new();
    for p in points {
        let bound = match p.ku_on_bound.as_deref() {
            Some("lower") => -1.0,
            Some(_) => 1.0,
            None => 0.0,
        };
        data.extend_from_slice(&[
            p.alpha,
            p.ku,
            p.rmse[0],
            p.rmse[1],
            p.rmse[2],
            p.rmse_sum,
            bound,
            p.evaluations as f64,
            p.ku_crit.unwrap_or(f64::NAN),
            flag(p.ku_crit_found),
            p.margin.unwrap_or(f64::NAN),
            p.f1,
            p.f2,
            flag(p.stable),
            p.f2_ref,
            p.f2_at_2ku,
            flag(p.complete_at_2ku),
            flag(p.stable_at_2ku),
        ]);
    }
    output::write_csv(&layout.path("sweep.csv"), &columns, &data)
}

/// Figures: Fig. 9 (RMSE against alpha), Ku and Ku_crit against alpha, the control surfaces
/// (Fig. 11) and the input sets (Fig. 8, 10). Returns them in report order.
fn write_figures(layout: &Layout, r: &SweepResult) -> Result<Vec<SweepFigure>> {
    let mut figures = Vec::new();
    let points = &r.points;
    let a: Vec<f64> = points.iter().map(|p| p.alpha).collect();
    let rule = match r.config.ku_rule {
        KuRule::Margin => "Ku = Ku_crit / 2",
        KuRule::Search => "Ku by free search",
    };
    let alpha_axis = || Axis::linear("blurring degree alpha", "dimensionless");
    let mut plot = Figure::new(
        format!("Fig. 9: RMSE against the blurring degree ({rule})"),
        alpha_axis(),
        Axis::linear("RMSE", "rad"),
    );
    for j in 0..3 {
        plot.series.push(Series::new(
            format!("joint {}", j + 1),
            a.clone(),
            points.iter().map(|p| p.rmse[j]).collect(),
            Mark::LineDots,
            style::JOINTS[j],
        ));
    }
    plot.series.push(Series::new(
        "sum of the joints",
        a.clone(),
        points.iter().map(|p| p.rmse_sum).collect(),
        Mark::LineDots,
        style::NEUTRAL,
    ));
    let file = "fig9_rmse_vs_alpha.svg".to_string();
    let drawn = figure::write(&layout.path(&file), plot.svg()?)?;
    figures.push(shown(
        drawn,
        file,
        format!("Fig. 9: RMSE of each joint and their sum against the blurring degree ({rule})"),
    ));
    let ku_label = match r.config.ku_rule {
        KuRule::Margin => "Ku = Ku_crit / 2",
        KuRule::Search => "Ku (free search)",
    };
    let none: Vec<String> = points
        .iter()
        .filter(|p| p.ku_crit.is_none())
        .map(|p| format!("{:.2}", p.alpha))
        .collect();
    let bound = r.config.scan_bounds.1;
    let mut ku_plot = Figure::new(
        "Ku and Ku_crit against the blurring degree",
        alpha_axis(),
        Axis::log("Ku, Ku_crit", "N m"),
    )
    .with(
        Series::new(
            "Ku_crit",
            a.clone(),
            points
                .iter()
                .map(|p| p.ku_crit.unwrap_or(f64::NAN))
                .collect(),
            Mark::LineDots,
            style::NEUTRAL,
        )
        .missing(format!(
            "no Ku_crit below {bound} at alpha {} (the loop stayed stable over the whole scan)",
            none.join(", ")
        )),
    )
    .with(Series::new(
        ku_label,
        a,
        points.iter().map(|p| p.ku).collect(),
        Mark::LineDots,
        style::IT2,
    ));
    if !none.is_empty() && r.config.ku_rule == KuRule::Margin {
        ku_plot.notes.push(format!(
            "There Ku = {bound} / {} (the scan's bound over the gain margin).",
            r.gain_margin
        ));
    }
    let file = "sweep_ku_vs_alpha.svg".to_string();
    let drawn = figure::write(&layout.path(&file), ku_plot.svg()?)?;
    figures.push(shown(
        drawn,
        file,
        format!(
            "Ku_crit and {ku_label} against the blurring degree (no Ku_crit point where the scan to {bound} stayed stable)"
        ),
    ));
    for alpha in [0.0, 0.5, 1.0] {
        let drawn = write_surface(layout, alpha)?;
        figures.push(shown(
            drawn,
            format!("fig11_surface_alpha_{}.svg", tag1(alpha)),
            format!("Fig. 11: control surface U(E, Ed) at alpha = {alpha:.1}"),
        ));
    }
    let mut done: Vec<f64> = Vec::new();
    for alpha in [0.0, 0.5, r.best_alpha] {
        if done.iter().any(|s| (s - alpha).abs() < 1e-9) {
            continue;
        }
        done.push(alpha);
        let chosen = (alpha - r.best_alpha).abs() < 1e-9;
        let caption = format!(
            "Fig. {}: input sets N and P, upper and lower membership, alpha = {alpha:.2}{}",
            if chosen { 10 } else { 8 },
            if chosen { " (the chosen alpha)" } else { "" }
        );
        figures.push(match write_membership(layout, alpha)? {
            Some(file) => shown(true, file, caption),
            None => shown(false, membership_file(alpha), caption),
        });
    }
    Ok(figures)
}

/// A figure of the report: `file` with `caption` when it was drawn; else no file and a caption
/// that says why (the report prints it as a sentence).
fn shown(drawn: bool, file: String, caption: String) -> SweepFigure {
    if drawn {
        SweepFigure { file, caption }
    } else {
        SweepFigure {
            file: String::new(),
            caption: format!("No figure {file} ({caption}): it has no value to draw."),
        }
    }
}

/// The figure of the input sets at `alpha`.
fn membership_file(alpha: f64) -> String {
    format!(
        "fig8_membership_alpha_{}.svg",
        format!("{alpha:.2}").replace('.', "_")
    )
}

/// `0.5` as `0_5` (file names of the surfaces).
fn tag1(alpha: f64) -> String {
    format!("{alpha:.1}").replace('.', "_")
}

/// The control surface U(E, Ed) of the fuzzy core at `alpha` (Fig. 11): CSV and SVG heat map;
/// says whether the figure was drawn (not when no value is finite).
pub fn write_surface(layout: &Layout, alpha: f64) -> Result<bool> {
    let flc = it2_fuzzy::flc::It2Flc::new(it2_fuzzy::flc::FlcConfig {
        alpha,
        ..Default::default()
    })
    .map_err(|e| Error::config("surface", format!("{e:?}")))?;
    let n = 41;
    let grid: Vec<f64> = (0..n)
        .map(|i| -1.0 + 2.0 * i as f64 / (n - 1) as f64)
        .collect();
    let mut z = Vec::new();
    let mut data = Vec::new();
    for &ed in &grid {
        let mut row = Vec::new();
        for &e in &grid {
            let u = flc.output(e, ed);
            row.push(u);
            data.extend_from_slice(&[e, ed, u]);
        }
        z.push(row);
    }
    let tag = tag1(alpha);
    let cols: Vec<String> = ["E", "Ed", "U"].iter().map(|s| s.to_string()).collect();
    output::write_csv(
        &layout.path(&format!("surface_alpha_{tag}.csv")),
        &cols,
        &data,
    )?;
    let map = Heatmap {
        title: format!("Fig. 11: control surface U(E, Ed), alpha = {alpha}"),
        x: Axis::linear("E", "normalised, dimensionless"),
        y: Axis::linear("Ed", "normalised, dimensionless"),
        z_label: "U (normalised)".into(),
        xs: grid.clone(),
        ys: grid,
        z,
    };
    figure::write(
        &layout.path(&format!("fig11_surface_alpha_{tag}.svg")),
        map.svg()?,
    )
}

/// The input sets N and P at `alpha`, upper and lower membership over [-1, 1] (Fig. 8, 10):
/// CSV and SVG; returns the SVG's file name, `None` when it was not drawn (no finite value).
pub fn write_membership(layout: &Layout, alpha: f64) -> Result<Option<String>> {
    let flc = it2_fuzzy::flc::It2Flc::new(it2_fuzzy::flc::FlcConfig {
        alpha,
        ..Default::default()
    })
    .map_err(|e| Error::config("membership", format!("{e:?}")))?;
    let n = 201;
    let x: Vec<f64> = (0..n)
        .map(|i| -1.0 + 2.0 * i as f64 / (n - 1) as f64)
        .collect();
    let m: Vec<_> = x.iter().map(|&v| flc.memberships(v)).collect();
    let mut data = Vec::with_capacity(5 * n);
    for (v, (neg, pos)) in x.iter().zip(&m) {
        data.extend_from_slice(&[*v, neg.hi, neg.lo, pos.hi, pos.lo]);
    }
    let tag = format!("{alpha:.2}").replace('.', "_");
    let cols: Vec<String> = ["x", "N_upper", "N_lower", "P_upper", "P_lower"]
        .iter()
        .map(|s| s.to_string())
        .collect();
    output::write_csv(
        &layout.path(&format!("membership_alpha_{tag}.csv")),
        &cols,
        &data,
    )?;
    let col = |k: usize| -> Vec<f64> { data.chunks(5).map(|r| r[k]).collect() };
    let mut plot = Figure::new(
        format!("Input sets N and P (E and Ed), alpha = {alpha:.2}"),
        Axis::linear("E or Ed", "normalised, dimensionless"),
        Axis::linear("membership grade", "dimensionless"),
    );
    for (k, name) in ["N upper", "N lower", "P upper", "P lower"]
        .iter()
        .enumerate()
    {
        plot.series.push(Series::new(
            *name,
            x.clone(),
            col(k + 1),
            Mark::Line,
            style::OTHERS[k],
        ));
    }
    let file = membership_file(alpha);
    Ok(figure::write(&layout.path(&file), plot.svg()?)?.then_some(file))
}

/// A number for the report, "-" when not finite.
fn num(x: f64, decimals: usize) -> String {
    if x.is_finite() {
        format!("{x:.decimals$}")
    } else {
        "-".into()
    }
}

/// The step-1 section of the report (Markdown): the rule, the chosen alpha and Ku beside the
/// paper's, the margin, a table per alpha and the figures (`figures_prefix` + file name).
pub fn report_section(result: &SweepResult, figures_prefix: &str) -> String {
    let c = &result.config;
    let mut s = String::new();
    let _ = writeln!(s, "## Step 1: blurring degree and Ku (Fig. 8-11)\n");
    let scan = format!(
        "Ku_crit is the smallest Ku at which the loop (Ki = 0, Ka = Kp = Kd = 1) is not stable: \
         the run fails, or its f2 exceeds {} times the reference f2 (that of the last run of the \
         scan before the first jump). It is found by a {}-point log scan of Ku over [{}, {}] and a \
         bisection in ln Ku to {} % in Ku.",
        c.instability_ratio,
        c.scan_points,
        c.scan_bounds.0,
        c.scan_bounds.1,
        100.0 * c.bisection_tolerance
    );
    match c.ku_rule {
        KuRule::Margin => {
            let _ = writeln!(
                s,
                "Rule: Ku(alpha) = Ku_crit(alpha) / {}, a gain margin of {} ({:.0} dB). {scan} \
                 Alpha runs from 0 to 1 in steps of {}; the chosen alpha has the least summed RMSE at its Ku.\n",
                result.gain_margin,
                result.gain_margin,
                20.0 * result.gain_margin.log10(),
                c.alpha_step
            );
        }
        KuRule::Search => {
            let _ = writeln!(
                s,
                "Rule (`--ku-rule search`): the Ku in [{}, {}] minimising the summed RMSE ({}-point \
                 log grid, then Brent on ln Ku to {}). {scan} Alpha runs from 0 to 1 in steps of {}.\n",
                c.ku_bounds.0,
                c.ku_bounds.1,
                GRID + 1,
                c.ku_tolerance,
                c.alpha_step
            );
        }
    }
    let best = result.best();
    let _ = writeln!(
        s,
        "| | alpha | Ku | Ku_crit | summed RMSE (rad) |\n|---|---|---|---|---|"
    );
    let _ = writeln!(
        s,
        "| paper | {PAPER_ALPHA} | {PAPER_KU} | not given | not given |"
    );
    let _ = writeln!(
        s,
        "| ours | {:.2} | {:.1} | {} | {} |\n",
        result.best_alpha,
        result.best_ku,
        best.and_then(|p| p.ku_crit)
            .map_or("not found".to_string(), |k| format!("{k:.1}")),
        num(result.best_rmse_sum, 5)
    );
    if result.best_alpha_on_bound {
        let _ = writeln!(s, "The chosen alpha sits on a bound of [0, 1].\n");
    }
    let n = result.points.len();
    let found: Vec<&SweepPoint> = result.points.iter().filter(|p| p.ku_crit_found).collect();
    let stable_at_ku = result.points.iter().filter(|p| p.stable).count();
    let unstable_at_2ku = found.iter().filter(|p| !p.stable_at_2ku).count();
    let range = |v: &[f64]| {
        let lo = v.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        (lo, hi)
    };
    let f2_2ku: Vec<f64> = found
        .iter()
        .map(|p| p.f2_at_2ku)
        .filter(|x| x.is_finite())
        .collect();
    let (f2lo, f2hi) = range(&f2_2ku);
    match c.ku_rule {
        KuRule::Margin => {
            let _ = writeln!(
                s,
                "Margin: the run at Ku is stable at {stable_at_ku} of {n} alphas; where Ku_crit was \
                 found ({} of {n}), the run at 2 Ku = Ku_crit is not stable at {unstable_at_2ku}{}.\n",
                found.len(),
                if f2_2ku.is_empty() {
                    String::new()
                } else {
                    format!(" (f2 there {} to {} N m)", num(f2lo, 1), num(f2hi, 1))
                }
            );
        }
        KuRule::Search => {
            // The margin where the search found an interior optimum, not one on its bound.
            let m: Vec<f64> = result
                .points
                .iter()
                .filter(|p| p.ku_on_bound.is_none())
                .filter_map(|p| p.margin)
                .collect();
            let (mlo, mhi) = range(&m);
            let on_bound = result
                .points
                .iter()
                .filter(|p| p.ku_on_bound.is_some())
                .count();
            let _ = writeln!(
                s,
                "Margin: the free search leaves Ku_crit / Ku between {} and {} at the {} alphas \
                 where its optimum is inside [{}, {}] ({} at the chosen alpha): next to no gain \
                 margin. At {on_bound} alphas its Ku sits on a bound. Where Ku_crit was found ({} \
                 of {n}), the run at 2 Ku is not stable at {unstable_at_2ku}{}.\n",
                num(mlo, 3),
                num(mhi, 3),
                m.len(),
                c.ku_bounds.0,
                c.ku_bounds.1,
                best.and_then(|p| p.margin)
                    .map_or("none".to_string(), |x| num(x, 3)),
                found.len(),
                if f2_2ku.is_empty() {
                    String::new()
                } else {
                    format!(" (f2 there {} to {} N m)", num(f2lo, 1), num(f2hi, 1))
                }
            );
        }
    }
    let none: Vec<String> = result
        .points
        .iter()
        .filter(|p| !p.ku_crit_found)
        .map(|p| format!("{:.2}", p.alpha))
        .collect();
    if !none.is_empty() {
        let _ = writeln!(
            s,
            "No Ku_crit below {} at alpha {}: the loop stayed stable over the whole scan{}.\n",
            c.scan_bounds.1,
            none.join(", "),
            if c.ku_rule == KuRule::Margin {
                format!(", so Ku = {} / {}", c.scan_bounds.1, result.gain_margin)
            } else {
                String::new()
            }
        );
    }
    let lowest: Vec<String> = result
        .points
        .iter()
        .filter(|p| p.ku_crit_found && p.ku_on_bound.as_deref() == Some("lower"))
        .map(|p| format!("{:.2}", p.alpha))
        .collect();
    if c.ku_rule == KuRule::Margin && !lowest.is_empty() {
        let _ = writeln!(
            s,
            "Not stable already at Ku = {} at alpha {}.\n",
            c.scan_bounds.0,
            lowest.join(", ")
        );
    }
    let _ = writeln!(
        s,
        "| alpha | Ku_crit | Ku | Ku_crit / Ku | summed RMSE (rad) | f2 at Ku (N m) | f2 at 2 Ku (N m) |\n\
         |---|---|---|---|---|---|---|"
    );
    for p in &result.points {
        let _ = writeln!(
            s,
            "| {:.2} | {} | {:.1} | {} | {} | {} | {}{} |",
            p.alpha,
            p.ku_crit
                .map_or(format!("none below {}", c.scan_bounds.1), |k| format!(
                    "{k:.1}"
                )),
            p.ku,
            p.margin.map_or("-".to_string(), |m| format!("{m:.3}")),
            num(p.rmse_sum, 5),
            num(p.f2, 3),
            num(p.f2_at_2ku, 3),
            if p.stable_at_2ku { "" } else { " (not stable)" }
        );
    }
    let _ = writeln!(
        s,
        "\nPer-alpha values, RMSE per joint and f1: `sweep.csv`, `sweep.json`. {} closed loops in {:.1} s.\n",
        result.evaluations(),
        result.wall_seconds
    );
    for f in &result.figures {
        if f.file.is_empty() {
            let _ = writeln!(s, "{}\n", f.caption);
        } else {
            let _ = writeln!(s, "![{}]({figures_prefix}{})\n", f.caption, f.file);
        }
    }
    s
}
