//! The committed modelDescription/events.xml is the render of the variable table.

use std::path::Path;

use events::Events;

#[test]
fn committed_model_description_matches_the_variable_table() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../modelDescription/events.xml");
    fmi2_export::testing::check_model_description::<Events>(&path).unwrap();
}

#[test]
fn start_values_are_those_of_the_table() {
    fmi2_export::testing::check_start_values::<Events>().unwrap();
}
