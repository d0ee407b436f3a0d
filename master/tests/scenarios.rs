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
    batch::read_results(out).unwrap()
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
