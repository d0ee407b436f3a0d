//! The files of a step-2 tuning of the paper (docs/model.md 3.4, 3.5): `<label>_pareto.csv`,
//! `<label>_hypervolume.csv/svg`, `<label>_fig13_pareto.svg`, the responses of the chosen
//! points with their figures, `<label>_summary.json`, and the identity of a run beside its
//! checkpoint (`<label>_run.json`), which `--resume` reads back.

use super::Layout;
use super::figure::{self, Axis, Figure, Mark, Series};
use super::style;
use crate::error::{Error, Result};
use crate::experiments::tune::{ParetoPoint, RunIdentity, Tuned};
use crate::output;
use cosim::runner::RunResult;

/// The identity of the tuning `label` in the folder, if there is one that reads.
pub fn saved_identity(layout: &Layout, label: &str) -> Option<RunIdentity> {
    read_identity(layout, label).ok()
}

/// The identity of the interrupted tuning `label`, for `--resume`: an error says why it cannot
/// be read.
pub fn read_identity(layout: &Layout, label: &str) -> Result<RunIdentity> {
    let path = layout.run_json(label);
    let text = std::fs::read_to_string(&path).map_err(|e| {
        Error::config(
            "tune --resume",
            format!("{}: {e} (it belongs beside the checkpoint)", path.display()),
        )
    })?;
    serde_json::from_str(&text).map_err(|e| {
        Error::config(
            "tune --resume",
            format!("{} cannot be read: {e}", path.display()),
        )
    })
}

/// Writes the identity of tuning `label`.
pub fn write_identity(layout: &Layout, label: &str, identity: &RunIdentity) -> Result<()> {
    std::fs::create_dir_all(layout.dir()).map_err(|e| Error::io(layout.dir(), e))?;
    output::write_json(&layout.run_json(label), identity)
}

/// Writes the files of tuning `t` (label `t.result.config.label`): the Pareto set, the
/// hypervolume per generation (CSV and figure), Fig. 13, the responses of min f1, min f2 and the
/// compromise with their figures on shared axes, and the summary. A chosen point this tuning
/// does not have leaves no file of an earlier run into the same folder.
pub fn write(layout: &Layout, t: &Tuned) -> Result<()> {
    let r = &t.result;
    let label = r.config.label.clone();
    let cols: Vec<String> = crate::paper::GAINS
        .iter()
        .chain(&["f1", "f2"])
        .map(|s| s.to_string())
        .collect();
    let data: Vec<f64> = r
        .pareto
        .iter()
        .flat_map(|p| [p.kp, p.kd, p.ki, p.ka, p.f1, p.f2])
        .collect();
    output::write_csv(&layout.pareto_csv(&label), &cols, &data)?;
    let gens: Vec<f64> = (1..=r.hypervolume.len()).map(|g| g as f64).collect();
    let hv_cols = vec!["generation".to_string(), "hypervolume".to_string()];
    let hv: Vec<f64> = gens
        .iter()
        .zip(&r.hypervolume)
        .flat_map(|(g, v)| [*g, *v])
        .collect();
    output::write_csv(&layout.hypervolume_csv(&label), &hv_cols, &hv)?;
    let colour = style::of_label(&label);
    let hv_plot = Figure::new(
        format!("Hypervolume of the feasible front per generation ({label}), reference (10, 20)"),
        Axis::linear("generation", "number"),
        Axis::linear("hypervolume", "rad s^2 N m"),
    )
    .with(Series::new(
        "ours",
        gens,
        r.hypervolume.clone(),
        Mark::LineDots,
        colour,
    ));
    figure::write(
        &layout.path(&format!("{label}_hypervolume.svg")),
        hv_plot.svg()?,
    )?;
    let mut front = Figure::new(
        format!(
            "Fig. 13: Pareto front ({label}, alpha = {}, Ku = {:.4})",
            r.config.alpha_text(),
            r.config.ku
        ),
        Axis::linear("f1 = ITAE", "rad s^2"),
        Axis::linear("f2 = mean |tau|", "N m"),
    );
    let (usable, unusable): (Vec<ParetoPoint>, Vec<ParetoPoint>) =
        r.pareto.iter().partition(|p| p.usable());
    front.series.push(Series::new(
        format!("ours, usable ({})", usable.len()),
        usable.iter().map(|p| p.f1).collect(),
        usable.iter().map(|p| p.f2).collect(),
        Mark::Dots,
        colour,
    ));
    front.series.push(Series::new(
        format!("ours, max |e| > 1 deg ({})", unusable.len()),
        unusable.iter().map(|p| p.f1).collect(),
        unusable.iter().map(|p| p.f2).collect(),
        Mark::Rings,
        colour,
    ));
    if let Some(c) = &r.compromise {
        front.series.push(Series::new(
            "ours, usable compromise",
            vec![c.f1],
            vec![c.f2],
            Mark::Highlight,
            colour,
        ));
    }
    let paper = crate::paper::PAPER_TABLE1;
    front.series.push(Series::new(
        "paper (Table 1)",
        paper.iter().map(|p| p[4]).collect(),
        paper.iter().map(|p| p[5]).collect(),
        Mark::Crosses,
        style::PAPER,
    ));
    figure::write(
        &layout.path(&format!("{label}_fig13_pareto.svg")),
        front.svg()?,
    )?;
    for name in ["min_f1", "min_f2", "compromise"] {
        if t.runs.iter().any(|(n, _)| n == name) {
            continue;
        }
        // No such point in this run: the files of an earlier run into the same folder go, so
        // that nothing beside this summary describes a point it does not have.
        for stale in [
            layout.response_csv(&label, name),
            layout.path(&format!("{label}_{name}_errors.svg")),
            layout.path(&format!("{label}_{name}_torques.svg")),
        ] {
            let _ = std::fs::remove_file(stale);
        }
    }
    for (name, run) in &t.runs {
        super::responses::write_response(&layout.response_csv(&label, name), run)?;
    }
    // Fig. 14, 15, 17: the three responses on shared axes.
    let sets: Vec<(String, String, &RunResult)> = t
        .runs
        .iter()
        .map(|(name, run)| (format!("{label}_{name}"), format!("{label}, {name}"), run))
        .collect();
    super::responses::response_figures_shared(layout, &sets)?;
    // Keys in order of name, as every summary of this folder has them.
    let summary =
        serde_json::to_value(r).map_err(|err| Error::config(&label, format!("summary: {err}")))?;
    output::write_json(&layout.summary_json(&label), &summary)?;
    Ok(())
}
