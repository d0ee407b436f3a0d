//! Replays fixed-seed random FMI call sequences against the test-only Model Exchange FMU
//! `events`, in-process (one test binary per FMU: each links one FMU crate and so one set of
//! `fmi2*` symbols).

use events::Events;

mod replay;

#[test]
fn random_calls_hold_the_fmi_properties_events() {
    replay::replay::<Events>("events");
}

#[test]
fn fuzz_corpus_inputs_hold_the_fmi_properties_events() {
    replay::corpus::<Events>("events_api");
}
