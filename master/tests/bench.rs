//! `master bench` runs on the embedded system and reports what it measured: the FMI and
//! direct loops with their ratio, the model's kernels beside the direct step, and the tuning
//! throughput on 1 and 2 threads. Speeds are not asserted (they belong to the benchmark), only
//! that every number it prints is a measurement: finite and positive.

mod common;

use std::process::Command;

fn bench(args: &[&str]) -> String {
    let output = Command::new(env!("CARGO_BIN_EXE_master"))
        .arg("bench")
        .args(args)
        .arg("--fmu-dir")
        .arg(common::fmu_dir())
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&output.stdout).into_owned();
    assert!(
        output.status.success(),
        "master bench {args:?} failed:\n{stdout}\n{}",
        String::from_utf8_lossy(&output.stderr)
    );
    stdout
}

/// The number after `label` in `text` (up to the next space or bracket).
fn number_after(text: &str, label: &str) -> f64 {
    let at = text
        .find(label)
        .unwrap_or_else(|| panic!("no \"{label}\" in:\n{text}"));
    let rest = text[at + label.len()..].trim_start();
    let end = rest
        .find(|c: char| !(c.is_ascii_digit() || c == '.' || c == '-' || c == 'e'))
        .unwrap_or(rest.len());
    rest[..end]
        .parse()
        .unwrap_or_else(|e| panic!("\"{label}\" is not followed by a number ({e}):\n{text}"))
}

fn measured(x: f64) -> bool {
    x.is_finite() && x > 0.0
}

#[test]
fn the_loop_benchmark_reports_both_loops_their_ratio_and_the_kernels() {
    let out = bench(&["--repeats", "2"]);
    let fmi = number_after(&out, "through FMI (3 FMUs, rust-fmi import): median");
    let direct = number_after(&out, "direct library calls:                  median");
    let ratio = number_after(&out, "ratio FMI / direct:");
    assert!(measured(fmi) && measured(direct), "{out}");
    // the printed ratio is the ratio of the printed medians (to their rounding)
    assert!((ratio - fmi / direct).abs() < 0.01 * ratio, "{out}");
    let reduction = number_after(&out, "3 x type reduction (KM, 4 rules)");
    let dynamics = number_after(&out, "+ 4 x forward dynamics");
    let kernels = number_after(&out, "ns =");
    assert!(measured(reduction) && measured(dynamics), "{out}");
    // each printed to 0.1 ns, so the sum of the printed terms is within 7 x 0.05 ns of it
    assert!(
        (kernels - (3.0 * reduction + 4.0 * dynamics)).abs() < 0.4,
        "{out}"
    );
    let step = number_after(&out, "  direct step");
    let step_ratio = number_after(&out, "ns:");
    assert!(measured(step), "{out}");
    // one step is the direct loop's median over its 4,000 steps
    // the median printed to 1 us (0.125 ns per step either way), the step to 0.1 ns
    assert!((step - direct * 1e6 / 4000.0).abs() < 0.2, "{out}");
    assert!(
        (step_ratio - step / kernels).abs() < 0.001 + 0.001 * step_ratio,
        "{out}"
    );
}

#[test]
fn the_tuning_benchmark_reports_one_and_two_threads() {
    let out = bench(&["--tuning", "4"]);
    let one = number_after(&out, "1 thread:");
    let two = number_after(&out, "2 threads:");
    let scaling = number_after(&out, "(scaling");
    assert!(measured(one) && measured(two) && measured(scaling), "{out}");
    assert!(out.contains("median of 7 rounds"), "{out}");
}
