//! Scenarios files: the shipped master/scenarios/robustness.toml is the robustness study's
//! list (one definition); a file of two scenarios scores a candidate with the mean (or max)
//! of the two single-scenario runs; bad files are refused naming the file and scenario.

mod common;

use std::path::Path;

use master::experiments::batch;
use master::experiments::robustness;
use master::experiments::scenarios;

fn shipped() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/robustness.toml")
}

#[test]
fn the_shipped_file_is_the_robustness_study() {
    let base = master::paper_system::paper(&common::fmu_dir());
    assert_eq!(
        scenarios::load(&shipped()).unwrap(),
        robustness::scenarios(&base)
    );
}

fn evaluate(candidates: &Path, file: &Path, aggregate: &str, out: &Path) -> Vec<batch::ResultRow> {
    let output = common::master_command(
        &[
            "evaluate",
            "--candidates",
            candidates.to_str().unwrap(),
            "--scenarios",
            file.to_str().unwrap(),
            "--aggregate",
            aggregate,
            "--no-early-stop",
            "--quiet",
        ],
        out,
    )
    .output()
    .unwrap();
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    master::artifacts::batch::read_results(out, &batch::Columns::paper()).unwrap()
}

#[test]
fn two_scenarios_give_the_mean_of_the_two_single_runs() {
    let dir = common::scratch("scenarios-mean");
    let candidates = dir.join("c.csv");
    std::fs::write(
        &candidates,
        "Kp,Kd,Ki,Ka\n30,1,1,1\n60,2.5,4,0.5\n15,0.2,0.1,3\n",
    )
    .unwrap();
    let one = |id: &str, set: &str| {
        format!("[[scenario]]\nid = \"{id}\"\nname = \"{id}\"\nset = [{set}]\n")
    };
    let a = one("payload-2kg", "\"plant.m_payload=2.0\"");
    let b = one("sampling-2ms", "\"master.step=0.002\"");
    let (fa, fb, fab) = (dir.join("a.toml"), dir.join("b.toml"), dir.join("ab.toml"));
    std::fs::write(&fa, &a).unwrap();
    std::fs::write(&fb, &b).unwrap();
    std::fs::write(&fab, format!("{a}\n{b}")).unwrap();
    let ra = evaluate(&candidates, &fa, "mean", &dir.join("ra.csv"));
    let rb = evaluate(&candidates, &fb, "mean", &dir.join("rb.csv"));
    let mean = evaluate(&candidates, &fab, "mean", &dir.join("rab.csv"));
    let max = evaluate(&candidates, &fab, "max", &dir.join("rmax.csv"));
    for k in 0..3 {
        assert_eq!(mean[k].scenarios, 2);
        for j in 0..2 {
            if ra[k].status == master::experiments::tune::Status::Ok
                && rb[k].status == master::experiments::tune::Status::Ok
            {
                assert_eq!(mean[k].f[j], (ra[k].f[j] + rb[k].f[j]) / 2.0, "row {k}");
                assert_eq!(max[k].f[j], ra[k].f[j].max(rb[k].f[j]), "row {k}");
            }
        }
        assert_eq!(
            mean[k].statistics.steps,
            ra[k].statistics.steps + rb[k].statistics.steps
        );
    }
    assert!(
        (0..3).all(|k| ra[k].status == master::experiments::tune::Status::Ok),
        "the test wants completed runs"
    );
}

#[test]
fn bad_scenario_files_are_refused_by_name() {
    let dir = common::scratch("scenarios-bad");
    let f = dir.join("s.toml");
    for (text, needle) in [
        ("", "no [[scenario]]"),
        (
            "[[scenario]]\nid = \"a\"\nname = \"a\"\n[[scenario]]\nid = \"a\"\nname = \"b\"\n",
            "id \"a\" appears twice",
        ),
        (
            "[[scenario]]\nid = \"a\"\nname = \"a\"\nset = [\"plant.m_payload\"]\n",
            "scenario \"a\": set \"plant.m_payload\"",
        ),
    ] {
        std::fs::write(&f, text).unwrap();
        let e = scenarios::load(&f).unwrap_err().to_string();
        assert!(e.contains(needle) && e.contains("s.toml"), "{e}");
    }
}

#[test]
fn a_robust_tune_writes_its_files_and_shows_in_the_report() {
    let dir = common::scratch("scenarios-robust-tune");
    let file = dir.join("two.toml");
    std::fs::write(
        &file,
        "[[scenario]]\nid = \"nominal\"\nname = \"nominal\"\n\n[[scenario]]\nid = \"payload-2kg\"\n\
         name = \"payload 2 kg\"\nset = [\"plant.m_payload=2.0\"]\n",
    )
    .unwrap();
    let out = common::master_command(
        &[
            "tune",
            "--pop",
            "8",
            "--gen",
            "2",
            "--alpha",
            "0.5",
            "--ku",
            "44",
            "--scenarios",
            file.to_str().unwrap(),
            "--quiet",
        ],
        &dir,
    )
    .output()
    .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let summary: master::experiments::tune::TuneResult = serde_json::from_str(
        &std::fs::read_to_string(dir.join("it2_robust_summary.json")).unwrap(),
    )
    .unwrap();
    let set = summary.scenarios.as_ref().unwrap();
    assert_eq!(set.scenarios.len(), 2);
    assert_eq!(set.aggregate, scenarios::Aggregate::Mean);
    assert!(!dir.join("it2_pareto.csv").exists());
    master::artifacts::report::write(
        &master::artifacts::Layout::new(&dir),
        &master::artifacts::report::ReportInputs {
            sweep: None,
            own_sets: None,
            it2: None,
            it2_paper: None,
            it2_usable: None,
            type1: None,
            pid: None,
            robustness: None,
            wall_seconds: 0.0,
        },
    )
    .unwrap();
    let md = std::fs::read_to_string(dir.join("report.md")).unwrap();
    assert!(md.contains("## Robust tuning"), "{md}");
    assert!(md.contains("nominal, payload-2kg"), "{md}");
    assert!(dir.join("it2_robust_vs_nominal.svg").is_file());
}
