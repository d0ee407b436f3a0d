//! Step 1 (docs/model.md section 3.3) on three alphas (0, 0.5, 1): Ku_crit is bracketed by the
//! rule's own test, Ku = Ku_crit / 2, the margin checks hold, the report section prints what
//! sweep.json holds, the figures are SVGs with plotted data, the search rule still works and
//! reports its margin, and the result does not depend on the number of threads.

mod common;

use std::path::{Path, PathBuf};
use std::sync::{Arc, OnceLock};

use cosim::runner::System;
use master::experiments::sweep::{self, KuRule, SweepResult};
use master::experiments::{ControllerHandles, Evaluator};

fn master(args: &[&str], out: &Path) -> String {
    common::run_master(args, out)
}

fn load(out: &Path) -> SweepResult {
    let text = std::fs::read_to_string(out.join("sweep.json")).unwrap();
    serde_json::from_str(&text).unwrap()
}

/// One margin-rule sweep over alpha 0, 0.5, 1, shared by the tests of this binary.
fn margin_sweep() -> &'static (PathBuf, String, SweepResult) {
    static RUN: OnceLock<(PathBuf, String, SweepResult)> = OnceLock::new();
    RUN.get_or_init(|| {
        let out = common::scratch("sweep-margin");
        let stdout = master(&["sweep", "--alpha-step", "0.5"], &out);
        let r = load(&out);
        (out, stdout, r)
    })
}

fn evaluator() -> Evaluator {
    let system = System::new(master::paper_system::paper(&common::fmu_dir())).unwrap();
    Evaluator::new(Arc::new(system), None).unwrap()
}

#[test]
fn ku_crit_is_bracketed_and_ku_is_half_of_it() {
    let (_, stdout, r) = margin_sweep();
    assert!(stdout.contains("margin rule"), "{stdout}");
    assert_eq!(r.config.ku_rule, KuRule::Margin);
    assert_eq!(r.points.len(), 3);
    let e = evaluator();
    let h = ControllerHandles::new(&e).unwrap();
    let ratio = r.config.instability_ratio;
    for p in &r.points {
        assert!(p.f2_ref > 0.0 && p.f2_ref.is_finite(), "{p:?}");
        match p.ku_crit {
            Some(k) => {
                assert!(p.ku_crit_found);
                assert_eq!(p.ku, k / 2.0, "alpha {}", p.alpha);
                assert_eq!(p.margin, Some(2.0));
                assert!(p.ku_on_bound.is_none());
                let run = |ku: f64| e.evaluate(&h.fuzzy(Some(p.alpha), ku, [1.0, 1.0, 0.0, 1.0]));
                let below = run(0.99 * k);
                assert!(
                    sweep::is_stable(&below, p.f2_ref, ratio),
                    "alpha {}: 0.99 Ku_crit not stable: {below:?}",
                    p.alpha
                );
                let above = run(1.01 * k);
                assert!(
                    !sweep::is_stable(&above, p.f2_ref, ratio),
                    "alpha {}: 1.01 Ku_crit stable: {above:?}",
                    p.alpha
                );
                // 2 Ku is the critical gain: the run completes or not, but is flagged.
                assert!(!p.stable_at_2ku, "alpha {}", p.alpha);
                assert!(p.f2_at_2ku > ratio * p.f2_ref || !p.complete_at_2ku);
            }
            None => {
                assert!(!p.ku_crit_found);
                assert_eq!(p.ku, r.config.scan_bounds.1 / 2.0);
                assert_eq!(p.ku_on_bound.as_deref(), Some("upper"));
                assert!(p.stable_at_2ku, "{p:?}");
            }
        }
        assert!(p.stable, "alpha {}: the run at Ku is not stable", p.alpha);
        assert!(p.rmse_sum.is_finite() && p.f1.is_finite() && p.f2.is_finite());
        assert!((p.rmse.iter().sum::<f64>() - p.rmse_sum).abs() < 1e-12);
    }
    // As measured on this plant: Ku_crit near 545 at alpha 0 and 650 at 0.5, none at alpha 1.
    let k0 = r.at(0.0).unwrap().ku_crit.unwrap();
    let k5 = r.at(0.5).unwrap().ku_crit.unwrap();
    assert!((500.0..600.0).contains(&k0), "Ku_crit(0) = {k0}");
    assert!((600.0..700.0).contains(&k5), "Ku_crit(0.5) = {k5}");
    assert!(r.at(1.0).unwrap().ku_crit.is_none());
    // The chosen alpha: least summed RMSE among the stable runs; rerun at its Ku.
    let best = r.best().unwrap();
    assert_eq!(best.alpha, r.best_alpha);
    assert_eq!(best.ku, r.best_ku);
    for p in &r.points {
        assert!(best.rmse_sum <= p.rmse_sum);
    }
    let again = e.evaluate(&h.fuzzy(Some(best.alpha), best.ku, [1.0, 1.0, 0.0, 1.0]));
    assert!(sweep::is_stable(&again, best.f2_ref, ratio));
    assert_eq!(again.objectives.rmse_sum(), best.rmse_sum);
    let twice = e.evaluate(&h.fuzzy(Some(best.alpha), 2.0 * best.ku, [1.0, 1.0, 0.0, 1.0]));
    assert_eq!(twice.complete, best.complete_at_2ku);
}

/// The cells of the Markdown table rows whose first cell is a number.
fn table_rows(md: &str) -> Vec<Vec<String>> {
    md.lines()
        .filter(|l| l.starts_with('|'))
        .map(|l| {
            l.trim_matches('|')
                .split('|')
                .map(|c| c.trim().to_string())
                .collect::<Vec<_>>()
        })
        .filter(|c| c[0].parse::<f64>().is_ok())
        .collect()
}

fn close(cell: &str, value: f64, decimals: i32) {
    let x: f64 = cell
        .split_whitespace()
        .next()
        .unwrap()
        .parse()
        .unwrap_or_else(|_| panic!("not a number: {cell}"));
    assert!(
        (x - value).abs() <= 0.51 * 10f64.powi(-decimals) + 1e-12,
        "{cell} against {value}"
    );
}

#[test]
fn the_report_section_prints_what_the_json_holds() {
    let (out, _, r) = margin_sweep();
    let md = master::artifacts::sweep::report_section(r, "figs/");
    let rows = table_rows(&md);
    assert_eq!(rows.len(), r.points.len(), "{md}");
    for (row, p) in rows.iter().zip(&r.points) {
        close(&row[0], p.alpha, 2);
        match p.ku_crit {
            Some(k) => close(&row[1], k, 1),
            None => assert!(row[1].starts_with("none below"), "{row:?}"),
        }
        close(&row[2], p.ku, 1);
        match p.margin {
            Some(m) => close(&row[3], m, 3),
            None => assert_eq!(row[3], "-"),
        }
        close(&row[4], p.rmse_sum, 5);
        close(&row[5], p.f2, 3);
        close(&row[6], p.f2_at_2ku, 3);
        assert_eq!(row[6].contains("not stable"), !p.stable_at_2ku);
    }
    let ours = md
        .lines()
        .find(|l| l.starts_with("| ours |"))
        .expect("a row with the chosen alpha");
    let cells: Vec<&str> = ours.trim_matches('|').split('|').map(str::trim).collect();
    close(cells[1], r.best_alpha, 2);
    close(cells[2], r.best_ku, 1);
    close(cells[4], r.best_rmse_sum, 5);
    assert!(md.contains("| paper | 0.5 | 44 |"), "{md}");
    assert!(md.contains("gain margin of 2"), "{md}");
    assert!(md.contains("No Ku_crit below 10000 at alpha 1.00"), "{md}");
    // Every figure is inline and is an SVG with plotted data.
    assert!(r.figures.len() >= 7, "{:?}", r.figures);
    for name in [
        "fig9_rmse_vs_alpha.svg",
        "sweep_ku_vs_alpha.svg",
        "fig11_surface_alpha_0_0.svg",
        "fig11_surface_alpha_0_5.svg",
        "fig11_surface_alpha_1_0.svg",
        "fig8_membership_alpha_0_00.svg",
        "fig8_membership_alpha_0_50.svg",
    ] {
        assert!(r.figures.iter().any(|f| f.file == name), "{name} missing");
    }
    for f in &r.figures {
        assert!(
            md.contains(&format!("](figs/{})", f.file)),
            "{} not in the section",
            f.file
        );
        let svg = std::fs::read_to_string(out.join(&f.file)).unwrap();
        assert!(
            svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"),
            "{}",
            f.file
        );
        let plotted = svg.matches("<polyline").count() + svg.matches("<rect").count();
        assert!(plotted >= 4, "{}: nothing plotted", f.file);
        if f.file.starts_with("fig8") || f.file.starts_with("fig9") {
            assert!(svg.matches("<polyline").count() >= 4, "{}", f.file);
        }
    }
    let chosen = format!(
        "fig8_membership_alpha_{}.svg",
        format!("{:.2}", r.best_alpha).replace('.', "_")
    );
    assert!(r.figures.iter().any(|f| f.file == chosen));
    // The CSV keeps the old first columns and adds Ku_crit.
    let csv = std::fs::read_to_string(out.join("sweep.csv")).unwrap();
    assert!(
        csv.starts_with("alpha,Ku,rmse_1,rmse_2,rmse_3,rmse_sum,Ku_on_bound,evaluations,Ku_crit")
    );
    assert_eq!(csv.lines().count(), 4);
}

#[test]
fn search_rule_still_works_and_reports_its_margin() {
    let out = common::scratch("sweep-search");
    let stdout = master(
        &["sweep", "--alpha-step", "0.5", "--ku-rule", "search"],
        &out,
    );
    assert!(stdout.contains("search rule"), "{stdout}");
    assert!(stdout.contains("margin Ku_crit / Ku"), "{stdout}");
    let r = load(&out);
    assert_eq!(r.config.ku_rule, KuRule::Search);
    for alpha in [0.0, 0.5] {
        let p = r.at(alpha).unwrap();
        assert!((1.0..=1000.0).contains(&p.ku));
        let m = p.margin.unwrap();
        assert!((1.0..1.05).contains(&m), "alpha {alpha}: margin {m}");
        assert_eq!(m, p.ku_crit.unwrap() / p.ku);
        assert!(
            !p.stable_at_2ku,
            "alpha {alpha}: 2 Ku of the search is stable"
        );
    }
    let md = master::artifacts::sweep::report_section(&r, "");
    assert!(md.contains("free search leaves"), "{md}");
    assert!(md.contains("(`--ku-rule search`)"), "{md}");
}

#[test]
fn one_and_two_threads_give_the_same_sweep() {
    let (two, _, _) = margin_sweep();
    let one = common::scratch("sweep-1thread");
    master(&["sweep", "--alpha-step", "0.5", "--threads", "1"], &one);
    assert_eq!(
        std::fs::read_to_string(one.join("sweep.csv")).unwrap(),
        std::fs::read_to_string(two.join("sweep.csv")).unwrap()
    );
}
