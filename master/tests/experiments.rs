//! Small runs of each experiment subcommand (population 20, 5 generations): the files appear
//! with sane values; resume equals an uninterrupted run; 1 and 2 threads give the same front.

mod common;

use std::path::Path;
use std::process::Command;

fn master(args: &[&str], out: &Path) -> String {
    common::run_master(args, out)
}

fn json(path: &Path) -> serde_json::Value {
    serde_json::from_str(
        &std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display())),
    )
    .unwrap()
}

fn csv_rows(path: &Path) -> Vec<Vec<f64>> {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    text.lines()
        .skip(1)
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect()
}

#[test]
fn sweep_writes_rmse_per_alpha_and_surfaces() {
    let out = common::scratch("exp-sweep");
    let stdout = master(&["sweep", "--alpha-step", "0.25"], &out);
    assert!(stdout.contains("best alpha"), "{stdout}");
    let rows = csv_rows(&out.join("sweep.csv"));
    assert_eq!(rows.len(), 5);
    for r in &rows {
        let (alpha, ku, rmse) = (r[0], r[1], &r[2..5]);
        assert!((0.0..=1.0).contains(&alpha));
        // Ku = Ku_crit / 2, or 1e4 / 2 where the scan to 1e4 stays stable (alpha 1).
        assert!((1.0..=5000.0).contains(&ku), "Ku {ku}");
        assert!(rmse.iter().all(|&e| e > 0.0 && e < 0.5), "{rmse:?}");
    }
    let s = json(&out.join("sweep.json"));
    assert!(s["best_ku"].as_f64().unwrap() >= 1.0);
    for f in [
        "fig9_rmse_vs_alpha.svg",
        "fig11_surface_alpha_0_0.svg",
        "fig11_surface_alpha_0_5.svg",
        "fig11_surface_alpha_1_0.svg",
    ] {
        assert!(
            std::fs::read_to_string(out.join(f))
                .unwrap()
                .starts_with("<svg"),
            "{f}"
        );
    }
    // The surface is odd-symmetric: U(-E, -Ed) = -U(E, Ed).
    let surface = csv_rows(&out.join("surface_alpha_0_5.csv"));
    let n = surface.len();
    for (a, b) in surface.iter().zip(surface.iter().rev()).take(n / 2) {
        assert!((a[2] + b[2]).abs() < 1e-12);
    }
}

#[test]
fn tune_writes_a_feasible_pareto_set_and_resume_equals_an_uninterrupted_run() {
    let full = common::scratch("exp-tune-full");
    master(
        &[
            "tune", "--pop", "20", "--gen", "5", "--alpha", "0.5", "--ku", "44",
        ],
        &full,
    );
    let pareto = csv_rows(&full.join("it2_pareto.csv"));
    assert!(!pareto.is_empty());
    for p in &pareto {
        let (x, f1, f2) = (&p[..4], p[4], p[5]);
        assert!(
            (10.0..=70.0).contains(&x[0]) && x[1..].iter().all(|v| (0.0..=5.0).contains(v)),
            "{x:?}"
        );
        assert!(
            f1 > 0.0 && f1 <= 10.0 && f2 > 0.0 && f2 <= 20.0,
            "{f1} {f2}"
        );
    }
    let summary = json(&full.join("it2_summary.json"));
    assert_eq!(summary["evaluations"], 100);
    assert_eq!(summary["hypervolume"].as_array().unwrap().len(), 5);
    for name in ["min_f1", "min_f2", "compromise"] {
        let rows = csv_rows(&full.join(format!("it2_response_{name}.csv")));
        assert_eq!(rows.len(), 4001, "{name}");
    }
    // Interrupted after 3 generations, then resumed to 5.
    let part = common::scratch("exp-tune-resume");
    master(
        &[
            "tune", "--pop", "20", "--gen", "3", "--alpha", "0.5", "--ku", "44",
        ],
        &part,
    );
    master(
        &[
            "tune", "--pop", "20", "--gen", "5", "--alpha", "0.5", "--ku", "44", "--resume",
        ],
        &part,
    );
    assert_eq!(
        std::fs::read_to_string(full.join("it2_pareto.csv")).unwrap(),
        std::fs::read_to_string(part.join("it2_pareto.csv")).unwrap()
    );
    // One thread gives the same front as two.
    let one = common::scratch("exp-tune-1thread");
    master(
        &[
            "tune",
            "--pop",
            "20",
            "--gen",
            "5",
            "--alpha",
            "0.5",
            "--ku",
            "44",
            "--threads",
            "1",
        ],
        &one,
    );
    let two = common::scratch("exp-tune-2threads");
    master(
        &[
            "tune",
            "--pop",
            "20",
            "--gen",
            "5",
            "--alpha",
            "0.5",
            "--ku",
            "44",
            "--threads",
            "2",
        ],
        &two,
    );
    let a = std::fs::read_to_string(one.join("it2_pareto.csv")).unwrap();
    assert_eq!(
        a,
        std::fs::read_to_string(two.join("it2_pareto.csv")).unwrap()
    );
    assert_eq!(
        a,
        std::fs::read_to_string(full.join("it2_pareto.csv")).unwrap()
    );
}

/// The files of the `![alt](file)` links of a Markdown text.
fn image_links(md: &str) -> Vec<String> {
    md.split("![")
        .skip(1)
        .filter_map(|rest| {
            let (_, after) = rest.split_once("](")?;
            after.split_once(')').map(|(f, _)| f.to_string())
        })
        .collect()
}

/// The y tick labels of an SVG plot (right-aligned texts left of the frame).
fn y_ticks(svg: &str) -> Vec<String> {
    svg.split("text-anchor=\"end\">")
        .skip(1)
        .filter_map(|t| t.split_once('<').map(|(v, _)| v.to_string()))
        .collect()
}

#[test]
fn paper_writes_every_figure_inline_and_its_numbers_match_the_files() {
    let out = common::scratch("exp-paper");
    let stdout = master(
        &[
            "paper",
            "--pop",
            "20",
            "--gen",
            "5",
            "--alpha-step",
            "0.5",
            "--pid-swarm",
            "8",
            "--pid-iterations",
            "4",
        ],
        &out,
    );
    assert!(stdout.contains("paper: done"), "{stdout}");
    let pid = json(&out.join("pid_summary.json"));
    let f1 = pid["f1"].as_f64().unwrap();
    assert!(f1.is_finite() && f1 > 0.0, "{pid}");
    assert_eq!(pid["gains"].as_array().unwrap().len(), 3);
    let type1 = json(&out.join("type1_summary.json"));
    assert_eq!(type1["config"]["alpha"], 0.0);
    assert!(!type1["pareto"].as_array().unwrap().is_empty());
    // Step 2 twice: at step 1's alpha and Ku, and at the paper's (0.5, 44).
    let sweep = json(&out.join("sweep.json"));
    let it2 = json(&out.join("it2_summary.json"));
    assert_eq!(it2["config"]["alpha"], sweep["best_alpha"]);
    assert_eq!(it2["config"]["ku"], sweep["best_ku"]);
    let it2_paper = json(&out.join("it2_paper_summary.json"));
    assert_eq!(it2_paper["config"]["alpha"], 0.5);
    assert_eq!(it2_paper["config"]["ku"], 44.0);
    let report = std::fs::read_to_string(out.join("report.md")).unwrap();
    for needle in [
        "Step 1",
        "Step 2 at our step-1 alpha and Ku",
        "Step 2 at the paper's alpha = 0.5, Ku = 44",
        "paper min f1",
        "ours min f1",
        "Usable points",
        "PSO-tuned PID",
        "type-1",
        "Robustness",
        "**Verdict.**",
        "Step 2 with the tracking constraint the paper lacks",
    ] {
        assert!(report.contains(needle), "report.md lacks {needle}");
    }
    assert_eq!(csv_rows(&out.join("pid_response.csv")).len(), 4001);
    // Every linked figure exists and is an SVG with plotted elements; the ones the report must
    // show are among them.
    let links = image_links(&report);
    for f in &links {
        assert!(!f.contains('/'), "{f} is not beside report.md");
        let svg = std::fs::read_to_string(out.join(f)).unwrap_or_else(|e| panic!("{f}: {e}"));
        assert!(
            svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"),
            "{f}"
        );
        let marks = svg.matches("<polyline").count()
            + svg.matches("<circle").count()
            + svg.matches("<rect").count().saturating_sub(2);
        assert!(marks > 0, "{f} has nothing plotted");
    }
    let mut required = vec![
        "fig9_rmse_vs_alpha.svg".to_string(),
        "pid_errors.svg".into(),
        "pid_torques.svg".into(),
        "robustness_f1_ratio.svg".into(),
        "it2_usable_beside_unconstrained.svg".into(),
    ];
    for label in ["it2", "it2_paper", "type1"] {
        required.push(format!("{label}_fig13_pareto.svg"));
        for name in ["min_f1", "min_f2"] {
            required.push(format!("{label}_{name}_errors.svg"));
            required.push(format!("{label}_{name}_torques.svg"));
        }
    }
    for f in &required {
        assert!(links.contains(f), "report.md does not show {f}");
    }
    // The study with the tracking constraint: at the paper's alpha and Ku, every point of its
    // front within 1 deg on every joint, and the report says how many.
    let usable = json(&out.join("it2_usable_summary.json"));
    let front = usable["pareto"].as_array().unwrap();
    assert!(!front.is_empty(), "{usable}");
    for p in front {
        for i in 1..=3 {
            let e = p[format!("max_abs_e_{i}")].as_f64().unwrap();
            assert!(e <= 0.017453292519943295, "{p}");
        }
    }
    assert!(report.contains(&format!(
        "Its feasible Pareto set has {} points (`it2_usable_pareto.csv`), every one within 1 deg",
        front.len()
    )));
    for label in ["it2", "it2_paper", "type1"] {
        let t = json(&out.join(format!("{label}_summary.json")));
        let pareto = t["pareto"].as_array().unwrap();
        let usable: Vec<&serde_json::Value> = pareto
            .iter()
            .filter(|p| p["max_abs_error"].as_f64().unwrap() <= 0.017453292519943295)
            .collect();
        assert_eq!(t["usable"].as_u64().unwrap() as usize, usable.len());
        assert!(
            report.contains(&format!("{} of {}", usable.len(), pareto.len())),
            "{label}: usable share not in the report"
        );
        // The compromise is a usable Pareto point, or there is none when none is usable.
        let c = &t["compromise"];
        if usable.is_empty() {
            assert!(c.is_null(), "{label}: a compromise without usable points");
        } else {
            assert!(
                usable.contains(&c),
                "{label}: the compromise is not usable: {c}"
            );
        }
        // The three responses share their y axes.
        let names: Vec<&str> = ["min_f1", "min_f2", "compromise"]
            .into_iter()
            .filter(|n| out.join(format!("{label}_{n}_errors.svg")).is_file())
            .collect();
        for kind in ["errors", "torques"] {
            let ticks: Vec<Vec<String>> = names
                .iter()
                .map(|n| {
                    y_ticks(
                        &std::fs::read_to_string(out.join(format!("{label}_{n}_{kind}.svg")))
                            .unwrap(),
                    )
                })
                .collect();
            assert!(
                ticks.windows(2).all(|w| w[0] == w[1]),
                "{label} {kind}: {ticks:?}"
            );
        }
        // Table 2: our min f1 as in the summary.
        let m = &t["min_f1"];
        let row = format!(
            "| ours min f1 | {:.4} | {:.4} | {:.4} | {:.4} | {:.4} | {:.4} |",
            m["kp"].as_f64().unwrap(),
            m["kd"].as_f64().unwrap(),
            m["ki"].as_f64().unwrap(),
            m["ka"].as_f64().unwrap(),
            m["f1"].as_f64().unwrap(),
            m["f2"].as_f64().unwrap()
        );
        assert!(report.contains(&row), "{label}: {row} not in the report");
    }
    // The robustness table: one row per controller and scenario, numbers as in the CSV.
    let rob = json(&out.join("robustness.json"));
    let controllers = rob["controllers"].as_array().unwrap().len();
    let scenarios = rob["scenarios"].as_array().unwrap();
    assert_eq!(scenarios.len(), 10);
    assert!(controllers >= 3, "{controllers} controllers");
    let csv = std::fs::read_to_string(out.join("robustness.csv")).unwrap();
    let lines: Vec<Vec<&str>> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').collect())
        .collect();
    assert_eq!(lines.len(), controllers * scenarios.len());
    for sc in scenarios {
        let (id, name) = (sc["id"].as_str().unwrap(), sc["name"].as_str().unwrap());
        let rows: Vec<&Vec<&str>> = lines.iter().filter(|l| l[0] == id).collect();
        assert_eq!(rows.len(), controllers, "{id}");
        for l in rows {
            let prefix = format!("| {name} | {} | ", l[1]);
            let line = report
                .lines()
                .find(|x| x.starts_with(&prefix))
                .unwrap_or_else(|| panic!("no report row {prefix}"));
            if l[2] == "true" {
                let f1: f64 = l[3].parse().unwrap();
                assert!(line.contains(&format!("| {f1:.4} |")), "{line} vs {f1}");
            } else {
                assert!(line.contains("**failed**") && l[3].is_empty(), "{line}");
            }
        }
    }
}

#[test]
fn ctrl_c_leaves_a_resumable_checkpoint() {
    let args = [
        "tune", "--pop", "20", "--gen", "30", "--alpha", "0.5", "--ku", "44",
    ];
    let full = common::scratch("exp-ctrlc-full");
    master(&args, &full);
    let out = common::scratch("exp-ctrlc");
    let child = common::master_command(&args, &out)
        .arg("--quiet")
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let checkpoint = out.join("it2_checkpoint.json");
    let started = std::time::Instant::now();
    loop {
        let generation = std::fs::read_to_string(&checkpoint)
            .ok()
            .and_then(|t| serde_json::from_str::<serde_json::Value>(&t).ok())
            .and_then(|v| v["state"]["generation"].as_u64());
        if generation.is_some_and(|g| g >= 3) {
            break;
        }
        assert!(started.elapsed().as_secs() < 120, "no checkpoint appeared");
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    let kill = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(kill.success());
    let output = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(
        !output.status.success(),
        "an interrupted tune reports failure"
    );
    assert!(stderr.contains("--resume"), "{stderr}");
    let generation = json(&checkpoint)["state"]["generation"].as_u64().unwrap();
    assert!(
        (3..30).contains(&generation),
        "stopped at generation {generation}"
    );
    let mut resume: Vec<&str> = args.to_vec();
    resume.push("--resume");
    master(&resume, &out);
    assert_eq!(
        std::fs::read_to_string(full.join("it2_pareto.csv")).unwrap(),
        std::fs::read_to_string(out.join("it2_pareto.csv")).unwrap()
    );
}

#[test]
fn resume_refuses_other_settings_and_keeps_alpha_and_ku() {
    let out = common::scratch("exp-resume-identity");
    master(
        &[
            "tune", "--pop", "10", "--gen", "2", "--alpha", "0.5", "--ku", "40",
        ],
        &out,
    );
    let refused = common::master_command(
        &[
            "tune", "--pop", "10", "--gen", "3", "--ku", "44", "--resume", "--quiet",
        ],
        &out,
    )
    .output()
    .unwrap();
    assert!(!refused.status.success());
    let stderr = String::from_utf8_lossy(&refused.stderr);
    assert!(
        stderr.contains("the interrupted run had another alpha/Ku"),
        "{stderr}"
    );
    let refused = common::master_command(
        &[
            "tune",
            "--pop",
            "10",
            "--gen",
            "3",
            "--resume",
            "--no-early-stop",
            "--quiet",
        ],
        &out,
    )
    .output()
    .unwrap();
    assert!(String::from_utf8_lossy(&refused.stderr).contains("early-stop setting"));
    // Without --alpha/--ku the resumed run takes them from the interrupted one.
    master(&["tune", "--pop", "10", "--gen", "3", "--resume"], &out);
    let summary = json(&out.join("it2_summary.json"));
    assert_eq!(summary["config"]["ku"], 40.0);
    assert_eq!(summary["hypervolume"].as_array().unwrap().len(), 3);
    assert_eq!(summary["responses"].as_array().unwrap().len(), 3);
}
