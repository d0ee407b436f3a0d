//! `master fis` (docs/fis.md): the paper's core exported as a .fis file reads back, through
//! `it2_fuzzy::fis`, as the same controller bit for bit.

mod common;

use it2_fuzzy::fis::Fis;
use it2_fuzzy::{FlcConfig, It2Flc};

#[test]
fn the_exported_paper_core_reads_back_as_the_same_controller_bit_for_bit() {
    let dir = common::scratch("fis-export");
    for alpha in [0.0, 0.3, 0.75] {
        let out = dir.join(format!("paper_{alpha}.fis"));
        let o = std::process::Command::new(env!("CARGO_BIN_EXE_master"))
            .args(["fis", "--export", "--alpha", &alpha.to_string(), "--out"])
            .arg(&out)
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let fis = Fis::from_file(&out).unwrap();
        assert!(fis.is_type2());
        let flc = It2Flc::new(FlcConfig {
            alpha,
            ..Default::default()
        })
        .unwrap();
        let mut evaluator = fis.evaluator();
        let mut y = [0.0];
        for i in 0..=40 {
            for j in 0..=40 {
                let (e, ed) = (-1.2 + 0.06 * f64::from(i), -1.2 + 0.06 * f64::from(j));
                evaluator.evaluate(&[e, ed], &mut y).unwrap();
                let want = flc.output(e.clamp(-1.0, 1.0), ed.clamp(-1.0, 1.0));
                assert_eq!(
                    y[0].to_bits(),
                    want.to_bits(),
                    "alpha {alpha}, E {e}, Ed {ed}"
                );
            }
        }
    }
    // Without --alpha: refused by the command line, nothing written.
    let out = dir.join("none.fis");
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_master"))
        .args(["fis", "--export", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(!o.status.success());
    assert!(!out.exists());
}

fn master(args: &[&str]) -> std::process::Output {
    std::process::Command::new(env!("CARGO_BIN_EXE_master"))
        .args(args)
        .output()
        .unwrap()
}

/// `master fis --fis examples/fis/<example> --pid-type --out <dir>/<name>`: its FMU, and what
/// the command said.
fn pid_type_fmu(example: &str, dir: &std::path::Path, name: &str) -> (std::path::PathBuf, String) {
    let examples = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples/fis");
    let fmu = dir.join(name);
    let said = ok(&[
        "fis",
        "--fis",
        examples.join(example).to_str().unwrap(),
        "--pid-type",
        "--out",
        fmu.to_str().unwrap(),
    ]);
    (fmu, said)
}

fn ok(args: &[&str]) -> String {
    let o = master(args);
    assert!(
        o.status.success(),
        "master {args:?}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    String::from_utf8_lossy(&o.stdout).into_owned()
}

#[test]
fn a_fis_controller_fmu_drops_into_the_paper_loop_and_tunes() {
    let fmus = common::fmu_dir();
    let fmu_dir = fmus.to_str().unwrap();
    let dir = common::scratch("fis-loop");
    let (paper, said) = pid_type_fmu("paper_it2.fis", &dir, "paper.fmu");
    assert!(said.contains("GUID"), "{said}");
    // The paper's core written as a .fis file, in the PID-type structure: the loop is that of
    // the controller FMU bit for bit.
    let (ours, theirs) = (dir.join("ours.csv"), dir.join("fis.csv"));
    ok(&[
        "simulate",
        "--fmu-dir",
        fmu_dir,
        "--out",
        ours.to_str().unwrap(),
    ]);
    ok(&[
        "simulate",
        "--fmu-dir",
        fmu_dir,
        "--controller",
        paper.to_str().unwrap(),
        "--out",
        theirs.to_str().unwrap(),
    ]);
    assert_eq!(
        std::fs::read(&ours).unwrap(),
        std::fs::read(&theirs).unwrap()
    );
    // A 3x3 rule base of this project tunes at a Ku; the sweep over alpha and --alpha are
    // refused for it, naming why.
    let (small, _) = pid_type_fmu("it2_pid_3x3.fis", &dir, "small.fmu");
    let c = small.to_str().unwrap();
    let out = dir.join("tune");
    let said = ok(&[
        "tune",
        "--fmu-dir",
        fmu_dir,
        "--controller",
        c,
        "--ku",
        "44",
        "--pop",
        "8",
        "--gen",
        "2",
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ]);
    assert!(said.contains("Pareto points"), "{said}");
    let front = std::fs::read_to_string(out.join("it2_pareto.csv")).unwrap();
    assert!(front.lines().count() > 1, "{front}");
    for (args, why) in [
        (vec!["sweep"], "step 1 (the sweep over alpha) is refused"),
        (
            vec!["tune", "--alpha", "0.3", "--ku", "44"],
            "tune it without --alpha",
        ),
    ] {
        let mut a = args.clone();
        a.extend([
            "--fmu-dir",
            fmu_dir,
            "--controller",
            c,
            "--out",
            out.to_str().unwrap(),
        ]);
        let o = master(&a);
        assert!(!o.status.success());
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains(why), "{err}");
    }
}

#[test]
fn the_paper_runs_on_a_fis_controller_with_step_1_at_its_own_sets() {
    let fmus = common::fmu_dir();
    let dir = common::scratch("fis-paper");
    let (small, _) = pid_type_fmu("it2_pid_3x3.fis", &dir, "small.fmu");
    let out = dir.join("paper");
    let said = ok(&[
        "paper",
        "--fmu-dir",
        fmus.to_str().unwrap(),
        "--controller",
        small.to_str().unwrap(),
        "--pop",
        "8",
        "--gen",
        "2",
        "--pid-swarm",
        "4",
        "--pid-iterations",
        "2",
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ]);
    assert!(said.contains("at the controller's own sets"), "{said}");
    let json = |name: &str| -> serde_json::Value {
        serde_json::from_str(&std::fs::read_to_string(out.join(name)).unwrap()).unwrap()
    };
    // Step 1 at the file's sets: Ku = Ku_crit / 2, and no sweep over alpha.
    assert!(!out.join("sweep.json").exists());
    let step1 = json("step1_own_sets.json");
    let ku = step1["point"]["ku"].as_f64().unwrap();
    let ku_crit = step1["point"]["ku_crit"].as_f64().unwrap();
    assert_eq!(ku, ku_crit / 2.0);
    assert!(step1["point"]["stable"].as_bool().unwrap());
    // Step 2 on the .fis controller, at that Ku and at the paper's 44, with no alpha.
    for (label, want) in [("it2", ku), ("it2_paper", 44.0)] {
        let summary = json(&format!("{label}_summary.json"));
        assert!(summary["config"]["alpha"].is_null(), "{label}");
        assert_eq!(summary["config"]["ku"].as_f64().unwrap(), want, "{label}");
    }
    // The baselines are the paper's, on the project's controller.
    let type1 = json("type1_summary.json");
    assert_eq!(type1["config"]["alpha"].as_f64(), Some(0.0));
    // In the robustness study the IT2 points run in the .fis FMU, the baselines in ours; the
    // nominal run of min f1 is the tuning's run of that point.
    let rob = json("robustness.json");
    for c in rob["controllers"].as_array().unwrap() {
        let name = c["name"].as_str().unwrap();
        let fmu = c.get("fmu").and_then(|f| f.as_str());
        if name.starts_with("IT2") {
            assert!(fmu.is_some_and(|f| f.ends_with("small.fmu")), "{c}");
        } else {
            assert!(fmu.is_none(), "{c}");
        }
    }
    let it2 = json("it2_summary.json");
    let nominal = rob["rows"]
        .as_array()
        .unwrap()
        .iter()
        .find(|r| r["controller"] == "IT2 min f1" && r["scenario"] == "nominal")
        .unwrap();
    assert_eq!(nominal["f1"], it2["min_f1"]["f1"]);
    let report = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(report.contains("## Step 1: Ku at the controller's own sets"));
    assert!(report.contains("small.fmu"));
    assert!(report.contains("alpha = none (the .fis file's sets)"));
    assert!(!report.contains("## Step 1: blurring degree"));
}
