//! Fuzzes the whole FMI 2.0 API of the test-only Model Exchange FMU `events` (a bouncing ball with
//! state, time and step events, docs/model-exchange.md 5): the fuzzer's bytes decide a call
//! sequence (fmi2-calls' generator, the one the replay tests use), run through the layer's
//! in-process functions; a broken property panics, which libFuzzer reports as a crash.
#![no_main]

use std::sync::OnceLock;

use fmi2_calls::{CallRunner, Fmi2Functions, FuzzBytes, ModelFacts};
use libfuzzer_sys::fuzz_target;

/// More calls than any input of the corpus' size decides.
const MAX_CALLS: u64 = 10_000;

/// The facts of the model, computed once (its GUID takes a render of the XML).
fn facts() -> &'static ModelFacts {
    static FACTS: OnceLock<ModelFacts> = OnceLock::new();
    FACTS.get_or_init(ModelFacts::of::<events::Events>)
}

fuzz_target!(|data: &[u8]| {
    let functions = Fmi2Functions::in_process::<events::Events>();
    if let Err(violation) =
        CallRunner::new(&functions, facts(), FuzzBytes::new(data)).run(MAX_CALLS)
    {
        panic!("events: {violation}");
    }
});
