//! The files of a tuning through a problem file (docs/problems.md, "Results"): the Pareto set
//! with the variables, objectives and constraints by name as columns, the summary with the
//! problem and its fingerprint, the front in the first two objectives, the hypervolume per
//! generation, and the recorded signals of the chosen points.

use serde_json::{Map, Value, json};

use super::Layout;
use crate::artifacts::figure::{self, Axis, Figure, Mark, Series};
use crate::artifacts::style;
use crate::error::Result;
use crate::experiments::problem_tune::{Point, Tuning};
use crate::output;
use crate::problem::Problem;
use cosim::runner::RunResult;
use cosim::system::SystemConfig;

/// The column names of a point: variables, objectives, constraints.
fn point_columns(problem: &Problem) -> Vec<String> {
    let variables = problem.variables.iter().map(|v| v.name.clone());
    let criteria = problem.objectives.iter().chain(&problem.constraints);
    variables.chain(criteria.map(|c| c.name.clone())).collect()
}

fn point_values(p: &Point) -> impl Iterator<Item = f64> + '_ {
    p.x.iter().chain(&p.f).chain(&p.constraints).copied()
}

/// A point as an object keyed by the names of [`point_columns`].
fn named(problem: &Problem, p: &Point) -> Value {
    let map: Map<String, Value> = point_columns(problem)
        .into_iter()
        .zip(point_values(p))
        .map(|(n, v)| (n, json!(v)))
        .collect();
    Value::Object(map)
}

/// Writes every file of `tuning` (of `problem`, with fingerprint `fingerprint`) into
/// `layout`; `runs` are the full runs of its chosen points, on a system of configuration
/// `config`. A chosen point that this tuning does not have (no compromise) leaves no response
/// file of an earlier run behind.
pub fn write(
    layout: &Layout,
    problem: &Problem,
    fingerprint: &str,
    config: &SystemConfig,
    tuning: &Tuning,
    runs: &[(String, RunResult)],
) -> Result<()> {
    let label = &tuning.settings.label;
    let columns = point_columns(problem);
    let data: Vec<f64> = tuning.pareto.iter().flat_map(point_values).collect();
    output::write_csv(&layout.pareto_csv(label), &columns, &data)?;

    if !tuning.hypervolume.is_empty() {
        let rows: Vec<f64> = tuning
            .hypervolume
            .iter()
            .enumerate()
            .flat_map(|(g, v)| [(g + 1) as f64, *v])
            .collect();
        output::write_csv(
            &layout.hypervolume_csv(label),
            &["generation".to_string(), "hypervolume".to_string()],
            &rows,
        )?;
    }

    if problem.objectives.len() >= 2 {
        let axis = |k: usize| {
            let o = &problem.objectives[k];
            Axis::linear(
                &format!("{} = {}", o.name, o.measure.name()),
                &crate::problem::criterion_unit(config, o),
            )
        };
        let colour = style::of_label(label);
        let mut front = Figure::new(
            format!("Pareto front ({label}, {} points)", tuning.pareto.len()),
            axis(0),
            axis(1),
        );
        front.series.push(Series::new(
            "feasible Pareto points",
            tuning.pareto.iter().map(|p| p.f[0]).collect(),
            tuning.pareto.iter().map(|p| p.f[1]).collect(),
            Mark::Dots,
            colour,
        ));
        if let Some(c) = &tuning.compromise {
            front.series.push(Series::new(
                "compromise",
                vec![c.f[0]],
                vec![c.f[1]],
                Mark::Highlight,
                colour,
            ));
        }
        figure::write(&layout.front_svg(label), front.svg()?)?;
    }

    // The responses: time and every signal and variable reference the problem names.
    let recorded = problem.recorded_variables();
    let column_of = |var: &str| crate::problem::recorded_column(config, var);
    for name in &crate::experiments::problem_tune::chosen_names(problem) {
        let path = layout.response_csv(label, name);
        let Some((_, run)) = runs.iter().find(|(n, _)| n == name) else {
            let _ = std::fs::remove_file(&path);
            continue;
        };
        let mut header = vec!["time".to_string()];
        let mut indices = vec![0];
        for var in &recorded {
            if let Some(j) = column_of(var).and_then(|c| run.columns.iter().position(|x| *x == c)) {
                header.push(var.clone());
                indices.push(j);
            }
        }
        let rows: Vec<f64> = (0..run.n_rows())
            .flat_map(|k| indices.iter().map(move |&j| run.row(k)[j]))
            .collect();
        output::write_csv(&path, &header, &rows)?;
    }

    let summary = json!({
        "problem": problem,
        "fingerprint": fingerprint,
        "system": config.origin.label,
        "settings": tuning.settings,
        "columns": columns,
        "pareto": tuning.pareto.iter().map(|p| named(problem, p)).collect::<Vec<_>>(),
        "best": tuning.best.iter().map(|(n, p)| json!({"name": n, "point": named(problem, p)})).collect::<Vec<_>>(),
        "compromise": tuning.compromise.as_ref().map(|p| named(problem, p)),
        "hypervolume": tuning.hypervolume,
        "evaluations": tuning.evaluations,
        "early_stops": tuning.statistics.early_stops,
        "failures": tuning.statistics.failures,
        "steps": tuning.statistics.steps,
        "cancelled": tuning.cancelled,
        "failure_reasons": tuning.failure_reasons,
    });
    output::write_json(&layout.summary_json(label), &summary)
}

/// The chosen points (each objective's best, then the compromise) of tuning `label` of
/// `problem` in `layout`, as written by [`write()`]: their names and parameter values in the
/// order of the problem's variables. An error names the file and what is missing.
pub fn read_points(
    layout: &Layout,
    label: &str,
    problem: &Problem,
) -> Result<Vec<(String, Vec<f64>)>> {
    let path = layout.summary_json(label);
    let bad = |why: String| crate::error::Error::config(path.display().to_string(), why);
    let text = std::fs::read_to_string(&path).map_err(|e| {
        bad(format!(
            "{e} (run `master tune --problem` with --label {label} into this folder first)"
        ))
    })?;
    let summary: Value = serde_json::from_str(&text).map_err(|e| bad(e.to_string()))?;
    let values = |name: &str, point: &Value| -> Result<Vec<f64>> {
        problem
            .variables
            .iter()
            .map(|v| {
                point[&v.name].as_f64().ok_or_else(|| {
                    bad(format!(
                        "point {name} has no value of variable {} (a summary of another problem?)",
                        v.name
                    ))
                })
            })
            .collect()
    };
    let mut points = Vec::new();
    for best in summary["best"].as_array().into_iter().flatten() {
        let name = best["name"].as_str().unwrap_or("best").to_string();
        let x = values(&name, &best["point"])?;
        points.push((name, x));
    }
    let compromise = crate::experiments::problem_tune::COMPROMISE;
    if summary[compromise].is_object() {
        let x = values(compromise, &summary[compromise])?;
        points.push((compromise.to_string(), x));
    }
    if points.is_empty() {
        return Err(bad(
            "no chosen point (the tuning found no feasible point)".into()
        ));
    }
    Ok(points)
}
