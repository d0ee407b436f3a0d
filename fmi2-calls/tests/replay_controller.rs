//! Replays fixed-seed random FMI call sequences against the controller FMU `it2flc_controller`, in-process
//! (one test binary per FMU: each links one FMU crate and so one set of `fmi2*` symbols).

use it2flc_controller::Controller;

mod replay;

#[test]
fn random_calls_hold_the_fmi_properties_controller() {
    replay::replay::<Controller>("it2flc_controller");
}

#[test]
fn fuzz_corpus_inputs_hold_the_fmi_properties_controller() {
    replay::corpus::<Controller>("controller_api");
}
