//! Replays fixed-seed random FMI call sequences against the trajectory FMU `delta_trajectory`, in-process
//! (one test binary per FMU: each links one FMU crate and so one set of `fmi2*` symbols).

#[macro_use]
mod replay;

replay_tests!(
    delta_trajectory::DeltaTrajectory,
    "delta_trajectory",
    "trajectory_api"
);
