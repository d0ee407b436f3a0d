//! Parameter defaults, lumped quantities and validation messages.

use delta::{ParamError, RobotParams};

#[test]
fn defaults_are_the_model_table() {
    let p = RobotParams::default();
    let table = [
        ("R_base", 0.200),
        ("r_platform", 0.045),
        ("l_arm", 0.350),
        ("l_rod", 0.750),
        ("m_arm", 0.80),
        ("l_arm_com", 0.15),
        ("I_arm", 0.026),
        ("I_motor", 0.036),
        ("m_rod", 0.100),
        ("rod_lump_elbow", 0.5),
        ("m_platform", 0.50),
        ("m_payload", 1.00),
        ("Fv", 0.25),
        ("Fc", 0.45),
        ("eps_sgn", 0.01),
        ("g", 9.81),
    ];
    assert_eq!(table.len(), RobotParams::NAMES.len());
    for ((name, value), fmu_name) in table.iter().zip(RobotParams::NAMES) {
        assert_eq!(*name, fmu_name);
        assert_eq!(p.get(name), Some(*value), "{name}");
    }
    assert!(p.validate().is_ok());
    assert!((p.m_elbow() - 0.1).abs() < 1e-15);
    assert!((p.m_n() - 1.8).abs() < 1e-15);
    assert!((p.i_l() - (0.036 + 0.026 + 0.1 * 0.35 * 0.35)).abs() < 1e-15);
    assert!((p.arm_moment() - (0.8 * 0.15 + 0.1 * 0.35)).abs() < 1e-15);
}

#[test]
fn get_and_set_by_fmu_name() {
    let mut p = RobotParams::default();
    p.set("I_motor", 0.05).unwrap();
    assert_eq!(p.i_motor, 0.05);
    assert_eq!(p.get("I_motor"), Some(0.05));
    let e = p.set("bogus", 1.0).unwrap_err();
    assert!(e.to_string().contains("bogus"));
    assert_eq!(p.get("bogus"), None);
}

fn rejected(name: &str, value: f64) -> ParamError {
    let mut p = RobotParams::default();
    p.set(name, value).unwrap();
    p.validate().unwrap_err()
}

#[test]
fn validation_names_the_parameter() {
    let cases = [
        ("R_base", 0.0),
        ("r_platform", -0.01),
        ("l_arm", 0.0),
        ("l_rod", -0.75),
        ("m_arm", 0.0),
        ("l_arm_com", -0.1),
        ("m_rod", 0.0),
        ("m_platform", -1.0),
        ("m_payload", -0.5),
        ("I_arm", -1e-3),
        ("I_motor", -1e-3),
        ("Fv", -0.1),
        ("Fc", -0.1),
        ("g", -9.81),
        ("rod_lump_elbow", 1.5),
        ("rod_lump_elbow", -0.1),
        ("eps_sgn", f64::NAN),
        ("m_payload", f64::INFINITY),
        ("l_rod", f64::NAN),
    ];
    for (name, value) in cases {
        let e = rejected(name, value);
        let msg = e.to_string();
        println!("{msg}");
        assert_eq!(e.name(), name);
        assert!(msg.contains(name), "{msg}");
    }
    // ordinary edge cases are accepted
    for (name, value) in [
        ("m_payload", 0.0),
        ("Fv", 0.0),
        ("Fc", 0.0),
        ("I_motor", 0.0),
        ("rod_lump_elbow", 0.0),
        ("rod_lump_elbow", 1.0),
        ("eps_sgn", 0.0),
        ("eps_sgn", -1.0),
        ("g", 0.0),
    ] {
        let mut p = RobotParams::default();
        p.set(name, value).unwrap();
        assert!(p.validate().is_ok(), "{name} = {value}");
    }
}

#[test]
fn geometry_without_workspace_is_rejected() {
    // rods too short to reach the trajectory start
    let e = rejected("l_rod", 0.3);
    let msg = e.to_string();
    println!("{msg}");
    assert!(matches!(e, ParamError::NoWorkspace { .. }));
    assert!(msg.contains("l_rod") && msg.contains("too short"), "{msg}");
    // arms too short as well
    let p = RobotParams {
        l_arm: 0.1,
        l_rod: 0.5,
        ..RobotParams::default()
    };
    assert!(matches!(p.validate(), Err(ParamError::NoWorkspace { .. })));
    // rods so long the start is inside the inner dead zone |l_rod - l_arm|
    let e = rejected("l_rod", 1.2);
    println!("{e}");
    assert!(matches!(e, ParamError::NoWorkspace { .. }));
    assert!(e.to_string().contains("|l_rod - l_arm|"));
    // a different but valid robot is accepted
    let p = RobotParams {
        r_base: 0.15,
        l_arm: 0.3,
        l_rod: 0.8,
        ..RobotParams::default()
    };
    assert!(p.validate().is_ok());
}
