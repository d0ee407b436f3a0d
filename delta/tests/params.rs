//! Parameter defaults, lumped quantities and validation messages.

use delta::{Geometry, Kinematics, ParamError, RobotParams};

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
fn validation_checks_the_numbers_not_the_workspace() {
    // Rods too short to reach the paper's start point, rods so long that the start lies in the
    // inner dead zone, short arms: all are robots; whether they assemble at a state is the
    // plant's check of its initial state, whether they reach a path the reference's.
    for (l_arm, l_rod) in [(0.35, 0.3), (0.35, 1.2), (0.1, 0.5)] {
        let mut p = RobotParams::default();
        p.geometry.l_arm = l_arm;
        p.geometry.l_rod = l_rod;
        assert!(p.validate().is_ok(), "l_arm = {l_arm}, l_rod = {l_rod}");
    }
    // a different robot is accepted
    let p = RobotParams {
        geometry: Geometry {
            r_base: 0.15,
            l_arm: 0.3,
            l_rod: 0.8,
            ..Geometry::default()
        },
        ..RobotParams::default()
    };
    assert!(p.validate().is_ok());
    // a non-positive length still is not
    let e = rejected("l_rod", 0.0);
    assert!(
        matches!(e, ParamError::NotPositive { name: "l_rod", .. }),
        "{e}"
    );
}

#[test]
fn the_geometry_is_the_kinematics_one_and_serialises_flat() {
    let p = RobotParams::default();
    assert_eq!(p.geometry, Geometry::default());
    assert_eq!(Kinematics::new(&p.geometry), Kinematics::default());
    let mut q = p;
    q.set("R_base", 0.25).unwrap();
    assert_eq!(q.geometry.r_base, 0.25);
    assert_eq!(q.get("R_base"), Some(0.25));
    // The serde form keeps the sixteen names flat, in table order (stored FMU states read).
    let json = serde_json::to_string(&p).unwrap();
    let mut at = 0;
    for name in RobotParams::NAMES {
        let key = format!("\"{name}\":");
        let found = json[at..].find(&key).map(|i| at + i);
        assert!(found.is_some(), "{name} missing or out of order in {json}");
        at = found.unwrap();
    }
    assert_eq!(serde_json::from_str::<RobotParams>(&json).unwrap(), p);
    let flat = RobotParams::NAMES.map(|name| q.get(name).unwrap());
    let bytes = postcard::to_allocvec(&q).unwrap();
    assert_eq!(bytes, postcard::to_allocvec(&flat).unwrap());
    assert_eq!(postcard::from_bytes::<RobotParams>(&bytes).unwrap(), q);
}
