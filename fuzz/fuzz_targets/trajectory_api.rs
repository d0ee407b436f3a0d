//! Fuzzes the whole FMI 2.0 API of the trajectory FMU `delta_trajectory`: the fuzzer's bytes decide a call
//! sequence (fmi2-calls' generator, the one the replay tests use), run through the layer's
//! in-process functions; a broken property panics, which libFuzzer reports as a crash.
#![no_main]

fmi2_calls::fuzz_api_target!(delta_trajectory::DeltaTrajectory, "delta_trajectory");
