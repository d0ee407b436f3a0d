//! Replays fixed-seed random FMI call sequences against the plant FMU `delta_robot`, in-process
//! (one test binary per FMU: each links one FMU crate and so one set of `fmi2*` symbols).

use delta_robot::DeltaRobot;

mod replay;

#[test]
fn random_calls_hold_the_fmi_properties_plant() {
    replay::replay::<DeltaRobot>("delta_robot");
}

#[test]
fn fuzz_corpus_inputs_hold_the_fmi_properties_plant() {
    replay::corpus::<DeltaRobot>("plant_api");
}
