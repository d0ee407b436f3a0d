//! Fuzzes the whole FMI 2.0 API of the test-only Model Exchange FMU `events` (a bouncing ball with
//! state, time and step events, docs/model-exchange.md 5): the fuzzer's bytes decide a call
//! sequence (fmi2-calls' generator, the one the replay tests use), run through the layer's
//! in-process functions; a broken property panics, which libFuzzer reports as a crash.
#![no_main]

fmi2_calls::fuzz_api_target!(events::Events, "events");
