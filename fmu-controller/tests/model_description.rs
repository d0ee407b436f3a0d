//! The committed modelDescription/it2flc_controller.xml is the render of the variable table,
//! and the model starts at the table's start values (one source of truth).

use std::path::Path;

use it2flc_controller::Controller;

#[test]
fn committed_model_description_matches_the_variable_table() {
    let path =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../modelDescription/it2flc_controller.xml");
    fmi2_export::testing::check_model_description::<Controller>(&path).unwrap();
}

#[test]
fn start_values_are_those_of_the_table_and_the_model() {
    fmi2_export::testing::check_start_values::<Controller>().unwrap();
    // The defaults of docs/model.md 4.1, by name.
    let start = |name: &str| {
        it2flc_controller::vars::Vr::VARIABLES
            .iter()
            .find(|v| v.name == name)
            .map(|v| v.ty)
            .unwrap()
    };
    use fmi2_export::ScalarType::*;
    assert_eq!(start("alpha"), Real(Some(0.5)));
    assert_eq!(start("Ku"), Real(Some(44.0)));
    assert_eq!(start("Kp"), Real(Some(10.2423)));
    assert_eq!(start("Kd"), Real(Some(0.2419)));
    assert_eq!(start("Ki"), Real(Some(0.3440)));
    assert_eq!(start("Ka"), Real(Some(0.7715)));
    assert_eq!(start("tau_max"), Real(Some(100.0)));
    assert_eq!(start("pid_Kp"), Real(Some(2000.0)));
    assert_eq!(start("pid_Ki"), Real(Some(0.0)));
    assert_eq!(start("pid_Kd"), Real(Some(60.0)));
    assert_eq!(start("mode"), Integer(Some(0)));
    assert_eq!(start("type_reducer"), Integer(Some(0)));
    assert_eq!(start("c_2"), Real(Some(-1.0 / 3.0)));
}
