//! Replays fixed-seed random FMI call sequences against the test-only Model Exchange FMU
//! `events`, in-process (one test binary per FMU: each links one FMU crate and so one set of
//! `fmi2*` symbols).

#[macro_use]
mod replay;

replay_tests!(events::Events, "events", "events_api");
