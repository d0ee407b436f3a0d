//! The committed modelDescription/delta_robot.xml is the render of the variable table; the
//! table agrees with the `delta` crate's parameter names, units and defaults (docs/model.md
//! sections 2.3, 2.4 and 2.6).

use std::path::Path;

use delta::sensor::SensorNoise;
use delta::{EndStops, RobotParams};
use delta_robot::DeltaRobot;
use delta_robot::vars::{FIRST_NOISE_PARAM, FIRST_ROBOT_PARAM, FIRST_STOP_PARAM, Vr};
use fmi2_export::ScalarType;

#[test]
fn committed_model_description_matches_the_variable_table() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../modelDescription/delta_robot.xml");
    fmi2_export::testing::check_model_description::<DeltaRobot>(&path).unwrap();
}

#[test]
fn start_values_are_those_of_the_table() {
    fmi2_export::testing::check_start_values::<DeltaRobot>().unwrap();
}

#[test]
fn robot_parameters_follow_the_spec_table() {
    let defaults = RobotParams::default();
    for (i, (name, unit)) in RobotParams::NAMES
        .iter()
        .zip(RobotParams::UNITS)
        .enumerate()
    {
        let spec = Vr::VARIABLES[FIRST_ROBOT_PARAM as usize + i];
        assert_eq!(spec.name, *name);
        assert_eq!(spec.unit, Some(unit), "{name}");
        assert_eq!(spec.ty, ScalarType::Real(defaults.get(name)), "{name}");
    }
}

#[test]
fn end_stop_parameters_follow_the_delta_crate() {
    let defaults = EndStops::default();
    for (i, (name, unit)) in EndStops::NAMES.iter().zip(EndStops::UNITS).enumerate() {
        let spec = Vr::VARIABLES[FIRST_STOP_PARAM as usize + i];
        assert_eq!(spec.name, *name);
        assert_eq!(spec.unit, Some(unit), "{name}");
        assert_eq!(spec.ty, ScalarType::Real(defaults.get(name)), "{name}");
        assert_eq!(spec.causality, fmi2_export::Causality::Parameter, "{name}");
    }
}

#[test]
fn noise_parameters_follow_the_sensor_model_and_come_last() {
    for (i, (name, unit)) in SensorNoise::NAMES
        .iter()
        .zip(SensorNoise::UNITS)
        .enumerate()
    {
        let spec = Vr::VARIABLES[FIRST_NOISE_PARAM as usize + i];
        assert_eq!(spec.name, *name);
        assert_eq!(spec.unit, Some(unit), "{name}");
        assert_eq!(spec.ty, ScalarType::Real(Some(0.0)), "{name}");
        assert_eq!(spec.causality, fmi2_export::Causality::Parameter, "{name}");
    }
    let seed = Vr::Seed.spec();
    assert_eq!(seed.name, "seed");
    assert_eq!(seed.ty, ScalarType::Integer(Some(0)));
    // Appended after the end stops: no earlier value reference moved.
    assert_eq!(Vr::QNoise as u32, Vr::DStop as u32 + 1);
    assert_eq!(Vr::VARIABLES.last().map(|v| v.name), Some("seed"));
}
