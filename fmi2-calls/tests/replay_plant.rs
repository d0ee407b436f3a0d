//! Replays fixed-seed random FMI call sequences against the plant FMU `delta_robot`, in-process
//! (one test binary per FMU: each links one FMU crate and so one set of `fmi2*` symbols).

#[macro_use]
mod replay;

replay_tests!(delta_robot::DeltaRobot, "delta_robot", "plant_api");
