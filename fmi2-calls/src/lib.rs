//! # fmi2-calls: random FMI 2.0 call sequences against the project's FMUs
//!
//! One call generator ([`CallRunner`]) for three uses:
//! - the cargo-fuzz targets in `fuzz/`, which feed it the fuzzer's bytes ([`FuzzBytes`]) and
//!   drive a model through the layer's in-process functions ([`Fmi2Functions::in_process`]);
//! - the replay tests in `tests/`, which feed it a seeded PRNG ([`SeededBytes`]) for about
//!   100,000 calls per FMU;
//! - the leak check `scripts/leaks.sh`, whose driver (`src/bin/fmi2-leak-check.rs`) loads an
//!   FMU's shared library like an importer ([`LoadedFmu`]) and runs [`lifecycle`] cycles (and
//!   optionally random calls) under valgrind.
//!
//! The generator sees an FMU only through a table of C function pointers ([`Fmi2Functions`])
//! and what its modelDescription.xml says ([`ModelFacts`]), so the same code runs in-process
//! and against a `dlopen`ed library.

pub mod calls;
pub mod cycle;
pub mod facts;
pub mod functions;
pub mod loaded;
pub mod source;

pub use calls::{CallRunner, CallStats, Violation};
pub use cycle::{lifecycle, lifecycle_with_resources};
pub use facts::ModelFacts;
pub use functions::Fmi2Functions;
pub use loaded::LoadedFmu;
pub use source::{ByteSource, FuzzBytes, SeededBytes};

/// Runs `max_calls` FMI calls of model `M`, in-process, decided by `source`.
pub fn run_in_process<M: fmi2_export::Fmi2Model>(
    source: impl ByteSource,
    max_calls: u64,
) -> Result<CallStats, Violation> {
    let functions = Fmi2Functions::in_process::<M>();
    let facts = ModelFacts::of::<M>();
    CallRunner::new(&functions, &facts, source).run(max_calls)
}

/// More calls than any fuzz input of the corpus' size decides: the bound of
/// [`fuzz_api_target!`] and of the replay of the corpus in this crate's tests.
pub const FUZZ_MAX_CALLS: u64 = 10_000;

/// The body of a cargo-fuzz target for the whole FMI 2.0 API of `$model` (the crate's
/// `#![no_main]` and a dependency on `libfuzzer-sys` are the target's): the fuzzer's bytes decide
/// a call sequence ([`FuzzBytes`], the generator the replay tests use), run through the layer's
/// in-process functions; a broken property panics, which libFuzzer reports as a crash naming
/// `$name`.
#[macro_export]
macro_rules! fuzz_api_target {
    ($model:ty, $name:literal) => {
        /// The facts of the model, computed once (its GUID takes a render of the XML).
        fn facts() -> &'static $crate::ModelFacts {
            static FACTS: ::std::sync::OnceLock<$crate::ModelFacts> = ::std::sync::OnceLock::new();
            FACTS.get_or_init($crate::ModelFacts::of::<$model>)
        }

        ::libfuzzer_sys::fuzz_target!(|data: &[u8]| {
            let functions = $crate::Fmi2Functions::in_process::<$model>();
            if let Err(violation) =
                $crate::CallRunner::new(&functions, facts(), $crate::FuzzBytes::new(data))
                    .run($crate::FUZZ_MAX_CALLS)
            {
                panic!("{}: {violation}", $name);
            }
        });
    };
}
