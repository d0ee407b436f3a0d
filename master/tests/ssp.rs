//! SSP 1.0 export and import of the paper's closed loop (cosim::ssp): the re-imported system
//! runs to the same result bit for bit as the TOML system, and bad descriptions fail with errors
//! that name the element.

mod common;

use std::path::{Path, PathBuf};
use std::sync::Arc;

use cosim::runner::{Runner, StepControl, System};
use cosim::ssp;
use cosim::system::{ConnectionConfig, Override, SystemConfig};

fn run(config: SystemConfig) -> cosim::runner::RunResult {
    let system = Arc::new(System::new(config).unwrap());
    let mut runner = Runner::new(system).unwrap();
    let r = runner.run(&[], &mut |_, _| StepControl::Continue);
    assert!(r.complete, "{:?}", r.error);
    r
}

/// The paper system exported to `dir/loop.ssp`.
fn exported(dir: &Path) -> PathBuf {
    let out = dir.join("loop.ssp");
    let e = ssp::export(&master::paper_system::paper(&common::fmu_dir()), &out).unwrap();
    assert_eq!(e.components, 3);
    assert_eq!(e.connections, 15);
    assert_eq!(e.parameter_values.len(), 3);
    out
}

/// The exported archive unpacked into `dir` (a bare .ssd next to its resources); returns the
/// SSD's path and text.
fn unpacked(dir: &Path) -> (PathBuf, String) {
    let ssp_path = exported(dir);
    let mut archive = zip::ZipArchive::new(std::fs::File::open(ssp_path).unwrap()).unwrap();
    archive.extract(dir).unwrap();
    let ssd = dir.join(ssp::SSD_FILE);
    let text = std::fs::read_to_string(&ssd).unwrap();
    (ssd, text)
}

fn import_error(dir: &Path, text: &str) -> String {
    let path = dir.join("edited.ssd");
    std::fs::write(&path, text).unwrap();
    let e = SystemConfig::from_file(&path).unwrap_err().to_string();
    assert!(e.contains("edited.ssd"), "the error names the file: {e}");
    e
}

#[test]
fn exported_paper_system_reimports_and_runs_bit_for_bit() {
    let dir = common::scratch("ssp-roundtrip");
    let ssp_path = exported(&dir);
    let imported = SystemConfig::from_file(&ssp_path).unwrap();
    let toml = master::paper_system::paper(&common::fmu_dir());
    assert_eq!(imported.fmu.len(), 3);
    assert_eq!(imported.record, toml.record);
    assert_eq!(imported.step, toml.step);
    assert_eq!(imported.stop_time, toml.stop_time);
    assert!(imported.fmu[0].sampled && !imported.fmu[1].sampled);
    // The connections to the plant's q0 come back from the cosim annotation; the SSP parameter
    // values q0_i = q_ref_i(t0), written for tools without them, are dropped (the connection
    // sets them).
    for i in 1..=3 {
        assert!(imported.connection.contains(&ConnectionConfig {
            from: format!("trajectory.q_ref_{i}"),
            to: format!("plant.q0_{i}"),
        }));
        assert!(!imported.fmu[1].parameters.contains_key(&format!("q0_{i}")));
    }
    let a = run(toml);
    let b = run(imported);
    assert_eq!(a.columns, b.columns);
    assert_eq!(a.data.len(), b.data.len());
    let same = a
        .data
        .iter()
        .zip(&b.data)
        .all(|(x, y)| x.to_bits() == y.to_bits());
    assert!(same, "the SSP run differs from the TOML run");

    // Without the connections to parameters (as ecos and libcosim see the file) the exported
    // values give the same run too.
    let mut values_only = SystemConfig::from_file(&ssp_path).unwrap();
    values_only
        .connection
        .retain(|c| !c.to.starts_with("plant.q0_"));
    let c = run(values_only);
    assert!(
        a.data
            .iter()
            .zip(&c.data)
            .all(|(x, y)| x.to_bits() == y.to_bits())
    );
}

#[test]
fn bare_ssd_next_to_resources_imports() {
    let dir = common::scratch("ssp-bare");
    let (ssd, _) = unpacked(&dir);
    let config = SystemConfig::from_file(&ssd).unwrap();
    assert_eq!(config.fmu[1].path, dir.join("resources/delta_robot.fmu"));
}

#[test]
fn import_errors_name_the_element() {
    let dir = common::scratch("ssp-errors");
    let (_, text) = unpacked(&dir);

    let e = import_error(
        &dir,
        &text.replacen(
            "startElement=\"plant\" startConnector=\"q_1\"",
            "startElement=\"robot\" startConnector=\"q_1\"",
            1,
        ),
    );
    assert!(e.contains("no component named \"robot\""), "{e}");

    let e = import_error(
        &dir,
        &text.replacen(
            "startElement=\"plant\" startConnector=\"q_1\"",
            "startElement=\"plant\" startConnector=\"q_9\"",
            1,
        ),
    );
    assert!(
        e.contains("component \"plant\" declares no connector \"q_9\""),
        "{e}"
    );

    let e = import_error(
        &dir,
        &text.replacen("<ssd:Connector name=\"x\"", "<ssd:Connector name=\"xx\"", 1),
    );
    assert!(
        e.contains("ssd:Component \"plant\": ssd:Connector \"xx\" is not a variable"),
        "{e}"
    );

    let e = import_error(
        &dir,
        &text.replacen(
            "<ssv:Parameter name=\"q0_1\">",
            "<ssv:Parameter name=\"q0_9\">",
            1,
        ),
    );
    assert!(
        e.contains("ssd:Component \"plant\": ssv:Parameter \"q0_9\" is not a variable"),
        "{e}"
    );

    let e = import_error(
        &dir,
        &text.replacen(
            "source=\"resources/delta_robot.fmu\"",
            "source=\"resources/nothere.fmu\"",
            1,
        ),
    );
    assert!(
        e.contains("ssd:Component \"plant\": source \"resources/nothere.fmu\""),
        "{e}"
    );

    // Declarations that contradict the FMU: kind, type, unit; and two components of one name.
    let plant_tau = "<ssd:Connector name=\"tau_1\" kind=\"input\"><ssc:Real unit=\"N.m\"/>";
    for (declared, expect) in [
        (
            "<ssd:Connector name=\"tau_1\" kind=\"output\"><ssc:Real unit=\"N.m\"/>",
            "is declared kind=\"output\", but the FMU's variable is of causality \"input\"",
        ),
        (
            "<ssd:Connector name=\"tau_1\" kind=\"input\"><ssc:Integer/>",
            "is declared ssc:Integer, but the FMU's variable is Real",
        ),
        (
            "<ssd:Connector name=\"tau_1\" kind=\"input\"><ssc:Real unit=\"m\"/>",
            "is declared in unit \"m\", but the FMU's variable is in \"N.m\"",
        ),
    ] {
        assert!(text.contains(plant_tau));
        let e = import_error(&dir, &text.replacen(plant_tau, declared, 1));
        assert!(
            e.contains("ssd:Component \"plant\": ssd:Connector \"tau_1\"") && e.contains(expect),
            "{e}"
        );
    }
    let e = import_error(
        &dir,
        &text.replacen(
            "<ssd:Component name=\"trajectory\"",
            "<ssd:Component name=\"plant\"",
            1,
        ),
    );
    assert!(
        e.contains("two ssd:Component elements are named \"plant\""),
        "{e}"
    );

    let e = import_error(&dir, "<a/>");
    assert!(e.contains("not an SSP 1.0"), "{e}");
    let e = import_error(&dir, "<ssd:SystemStructureDescription");
    assert!(e.contains("XML"), "{e}");
}

#[test]
fn missing_step_size_asks_for_master_step() {
    let dir = common::scratch("ssp-nostep");
    let (_, text) = unpacked(&dir);
    let path = dir.join("nostep.ssd");
    std::fs::write(
        &path,
        text.replacen(" baseStepSize=\"0.001\"", "", 1).replacen(
            "<osp:FixedStepAlgorithm/>",
            "",
            1,
        ),
    )
    .unwrap();
    let mut config = SystemConfig::from_file(&path).unwrap();
    assert!(config.step.is_nan());
    let e = config.clone().apply(&[]).unwrap_err().to_string();
    assert!(
        e.contains("nostep.ssd") && e.contains("--set master.step="),
        "{e}"
    );
    let set: Override = "master.step=0.001".parse().unwrap();
    config.apply(&[set]).unwrap();
    assert_eq!(config.step, 0.001);
}
