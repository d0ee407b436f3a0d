//! The committed modelDescription/delta_trajectory.xml is the render of the variable table;
//! the geometry parameters are the plant's nominal ones.

use std::path::Path;

use delta::RobotParams;
use delta_trajectory::DeltaTrajectory;
use delta_trajectory::vars::Vr;
use fmi2_export::{Causality, ScalarType};

#[test]
fn committed_model_description_matches_the_variable_table() {
    let path =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../modelDescription/delta_trajectory.xml");
    fmi2_export::testing::check_model_description::<DeltaTrajectory>(&path).unwrap();
}

#[test]
fn start_values_are_those_of_the_table() {
    fmi2_export::testing::check_start_values::<DeltaTrajectory>().unwrap();
}

#[test]
fn geometry_defaults_are_the_nominal_robot() {
    let nominal = RobotParams::default();
    let params: Vec<_> = Vr::VARIABLES
        .iter()
        .filter(|v| v.causality == Causality::Parameter)
        .collect();
    let names: Vec<_> = params.iter().map(|v| v.name).collect();
    assert_eq!(names, RobotParams::NAMES[..4]);
    for v in params {
        assert_eq!(v.ty, ScalarType::Real(nominal.get(v.name)), "{}", v.name);
        assert_eq!(v.unit, Some("m"), "{}", v.name);
    }
}

#[test]
fn outputs_depend_on_no_input() {
    let xml = fmi2_export::xml::render::<DeltaTrajectory>();
    let outputs: Vec<_> = Vr::VARIABLES
        .iter()
        .filter(|v| v.causality == Causality::Output)
        .map(|v| v.name)
        .collect();
    assert_eq!(
        outputs,
        [
            "q_ref_1", "q_ref_2", "q_ref_3", "qd_ref_1", "qd_ref_2", "qd_ref_3", "x_ref", "y_ref",
            "z_ref"
        ]
    );
    let section = &xml[xml.find("<Outputs>").unwrap()..xml.find("</Outputs>").unwrap()];
    assert_eq!(section.matches("<Unknown ").count(), 9);
    assert_eq!(section.matches("dependencies=\"\"").count(), 9);
    assert!(!xml.contains("<ModelExchange"));
    assert!(xml.contains("canHandleVariableCommunicationStepSize=\"true\""));
    assert!(xml.contains("canBeInstantiatedOnlyOncePerProcess=\"false\""));
    assert!(xml.contains("canGetAndSetFMUstate=\"true\""));
    assert!(xml.contains("canSerializeFMUstate=\"true\""));
}
