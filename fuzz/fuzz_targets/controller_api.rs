//! Fuzzes the whole FMI 2.0 API of the controller FMU `it2flc_controller`: the fuzzer's bytes decide a call
//! sequence (fmi2-calls' generator, the one the replay tests use), run through the layer's
//! in-process functions; a broken property panics, which libFuzzer reports as a crash.
#![no_main]

fmi2_calls::fuzz_api_target!(it2flc_controller::Controller, "it2flc_controller");
