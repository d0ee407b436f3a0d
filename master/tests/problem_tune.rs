//! `master tune --problem FILE` (docs/problems.md): the shipped paper.toml gives the paper's
//! front bit for bit as `master tune` does, in process and in worker processes; the usable
//! problem's front tracks within 1 deg at every point; a problem that cannot be evaluated is
//! refused before anything is written.

mod common;

use std::path::{Path, PathBuf};

fn problem(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("problems")
        .join(name)
}

fn read(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

const SMALL: [&str; 4] = ["--pop", "12", "--gen", "3"];

#[test]
fn paper_toml_gives_the_paper_front_bit_for_bit_in_process_and_isolated() {
    let ours = common::scratch("problem_tune_paper");
    let theirs = common::scratch("problem_tune_it2");
    let isolated = common::scratch("problem_tune_isolated");
    let paper = problem("paper.toml");
    let paper = paper.to_str().unwrap();
    common::run_master(&[&["tune", "--problem", paper][..], &SMALL].concat(), &ours);
    // The FMU's own alpha and Ku are the paper's 0.5 and 44.
    common::run_master(
        &[&["tune", "--alpha", "0.5", "--ku", "44"][..], &SMALL].concat(),
        &theirs,
    );
    common::run_master(
        &[&["tune", "--isolate", "--problem", paper][..], &SMALL].concat(),
        &isolated,
    );
    let front = read(&ours.join("paper_pareto.csv"));
    assert!(front.starts_with("Kp,Kd,Ki,Ka,f1,f2\n"), "{front}");
    assert!(front.lines().count() > 2, "{front}");
    assert_eq!(front, read(&theirs.join("it2_pareto.csv")));
    assert_eq!(front, read(&isolated.join("paper_pareto.csv")));
    assert_eq!(
        read(&ours.join("paper_hypervolume.csv")),
        read(&theirs.join("it2_hypervolume.csv"))
    );
    let summary: serde_json::Value =
        serde_json::from_str(&read(&ours.join("paper_summary.json"))).unwrap();
    assert_eq!(summary["fingerprint"].as_str().unwrap().len(), 16);
    assert_eq!(
        summary["columns"],
        serde_json::json!(["Kp", "Kd", "Ki", "Ka", "f1", "f2"])
    );
    // The early stops happen inside the workers too: the same counts.
    let isolated_summary: serde_json::Value =
        serde_json::from_str(&read(&isolated.join("paper_summary.json"))).unwrap();
    assert_eq!(summary["early_stops"], isolated_summary["early_stops"]);
    assert_eq!(summary["steps"], isolated_summary["steps"]);
    // The responses of the chosen points hold the problem's signals by variable name.
    let response = read(&ours.join("paper_response_min_f1.csv"));
    let header = response.lines().next().unwrap();
    assert!(
        header.starts_with("time,plant.q_1,plant.q_2,plant.q_3,trajectory.q_ref_1"),
        "{header}"
    );
    assert!(header.ends_with("controller.tau_3"), "{header}");
    assert_eq!(response.lines().count(), 4002);
}

#[test]
fn every_point_of_the_usable_front_tracks_within_one_degree() {
    let out = common::scratch("problem_tune_usable");
    let usable = problem("paper_usable.toml");
    common::run_master(
        &[
            "tune",
            "--problem",
            usable.to_str().unwrap(),
            "--pop",
            "16",
            "--gen",
            "4",
        ],
        &out,
    );
    let front = read(&out.join("paper_usable_pareto.csv"));
    let mut lines = front.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(
        header,
        [
            "Kp",
            "Kd",
            "Ki",
            "Ka",
            "f1",
            "f2",
            "max_abs_e_1",
            "max_abs_e_2",
            "max_abs_e_3"
        ]
    );
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    assert!(!rows.is_empty());
    for row in &rows {
        assert!(row[4] <= 10.0 && row[5] <= 20.0, "{row:?}");
        for e in &row[6..9] {
            assert!(
                *e <= 1f64.to_radians(),
                "a point tracks worse than 1 deg: {row:?}"
            );
        }
    }
}

#[test]
fn a_problem_that_cannot_be_evaluated_is_refused_before_anything_is_written() {
    let out = common::scratch("problem_tune_refused");
    let file = out.join("bad.toml");
    std::fs::write(
        &file,
        "[[variable]]\nvar = \"controller.Kp\"\nlower = 1.0\nupper = 2.0\n\
         [[objective]]\nmeasure = \"iae\"\nsignal = [\"plant.q_1\"]\nreference = [\"plant.q_9\"]\n",
    )
    .unwrap();
    let output = common::master_command(&["tune", "--problem", file.to_str().unwrap()], &out)
        .arg("--quiet")
        .output()
        .unwrap();
    assert!(!output.status.success());
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(
        stderr.contains("reference \"plant.q_9\"") && stderr.contains("q_9"),
        "{stderr}"
    );
    let left: Vec<_> = std::fs::read_dir(&out).unwrap().collect();
    assert_eq!(left.len(), 1, "only the problem file: {left:?}");

    // The problem's own system and --system at once.
    std::fs::write(
        &file,
        "system = \"loop.toml\"\n[[variable]]\nvar = \"controller.Kp\"\nlower = 1.0\nupper = 2.0\n\
         [[objective]]\nmeasure = \"iae\"\nsignal = [\"plant.q_1\"]\n",
    )
    .unwrap();
    let output = common::master_command(
        &[
            "tune",
            "--problem",
            file.to_str().unwrap(),
            "--system",
            "other.toml",
        ],
        &out,
    )
    .output()
    .unwrap();
    assert!(!output.status.success());
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(stderr.contains("give one"), "{stderr}");
}

#[test]
fn a_resumed_problem_tuning_ends_at_the_front_of_an_uninterrupted_one() {
    let whole = common::scratch("problem_tune_whole");
    let parts = common::scratch("problem_tune_parts");
    let paper = problem("paper.toml");
    let paper = paper.to_str().unwrap();
    let args = |generations: &'static str| {
        [
            "tune",
            "--problem",
            paper,
            "--pop",
            "10",
            "--gen",
            generations,
        ]
    };
    common::run_master(&args("4"), &whole);
    common::run_master(&args("2"), &parts);
    common::run_master(&[&args("4")[..], &["--resume"]].concat(), &parts);
    for file in ["paper_pareto.csv", "paper_hypervolume.csv"] {
        assert_eq!(read(&whole.join(file)), read(&parts.join(file)), "{file}");
    }
    let summary = |dir: &Path| -> serde_json::Value {
        serde_json::from_str(&read(&dir.join("paper_summary.json"))).unwrap()
    };
    let (a, b) = (summary(&whole), summary(&parts));
    for key in ["evaluations", "early_stops", "failures", "steps", "pareto"] {
        assert_eq!(a[key], b[key], "{key}");
    }
    // Another seed is another run: refused, naming what differs.
    let o = common::master_command(
        &[&args("6")[..], &["--resume", "--seed", "2"]].concat(),
        &parts,
    )
    .arg("--quiet")
    .output()
    .unwrap();
    assert!(!o.status.success());
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(stderr.contains("another seed"), "{stderr}");
}
