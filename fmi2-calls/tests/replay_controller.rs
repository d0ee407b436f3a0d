//! Replays fixed-seed random FMI call sequences against the controller FMU `it2flc_controller`, in-process
//! (one test binary per FMU: each links one FMU crate and so one set of `fmi2*` symbols).

#[macro_use]
mod replay;

replay_tests!(
    it2flc_controller::Controller,
    "it2flc_controller",
    "controller_api"
);
