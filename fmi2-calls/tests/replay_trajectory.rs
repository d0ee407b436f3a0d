//! Replays fixed-seed random FMI call sequences against the trajectory FMU `delta_trajectory`, in-process
//! (one test binary per FMU: each links one FMU crate and so one set of `fmi2*` symbols).

use delta_trajectory::DeltaTrajectory;

mod replay;

#[test]
fn random_calls_hold_the_fmi_properties_trajectory() {
    replay::replay::<DeltaTrajectory>("delta_trajectory");
}

#[test]
fn fuzz_corpus_inputs_hold_the_fmi_properties_trajectory() {
    replay::corpus::<DeltaTrajectory>("trajectory_api");
}
