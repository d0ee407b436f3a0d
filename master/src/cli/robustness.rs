//! `master robustness`: the reported controllers in the scenarios, untuned.

use super::prelude::*;

/// `master robustness`: the controllers of `from` in the chosen scenarios.
pub fn robustness_study(
    e: &Evaluators,
    controllers: &[robustness::Controller],
    ids: &[String],
    common: &Common,
) -> Result<RobustnessResult> {
    let base = e.0.system().config();
    let scenarios = robustness::select(&robustness::scenarios(base), ids)?;
    let r = robustness::run(base, controllers, &scenarios, common)?;
    say!(
        "robustness: {} controllers x {} scenarios, {} runs failed",
        r.controllers.len(),
        r.scenarios.len(),
        r.rows.iter().filter(|x| !x.completed).count()
    );
    for d in &r.degradation {
        let show = |v: Option<f64>| v.map_or("unbounded".to_string(), |v| format!("{v:.3}"));
        if d.scenarios == 0 {
            say!(
                "  {:<22} no perturbed scenario was run: no ratio",
                d.controller
            );
            continue;
        }
        say!(
            "  {:<22} median f1 ratio {}, worst {} ({} of {} perturbed scenarios failed)",
            d.controller,
            show(d.median_ratio),
            show(d.worst_ratio),
            d.failed,
            d.scenarios
        );
    }
    say!("  verdict: {}", r.verdict);
    say!("  wrote {}", common.path("robustness.csv").display());
    Ok(r)
}

pub fn robustness_command(
    e: &Evaluators,
    from: Option<&Path>,
    ids: &[String],
    common: &Common,
) -> Result<bool> {
    let dir = from.unwrap_or(&common.out_dir);
    let controllers = robustness::controllers_from(dir)?;
    let r = robustness_study(e, &controllers, ids, common)?;
    output::write_atomic(
        &common.path("robustness.md"),
        robustness::report_section(&r, "").as_bytes(),
    )?;
    Ok(true)
}
