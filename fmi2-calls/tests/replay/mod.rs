//! The replay shared by the per-FMU test files.

use fmi2_calls::{SeededBytes, run_in_process};
use fmi2_export::Fmi2Model;

/// FMI calls per FMU and seed.
pub const CALLS: u64 = 100_000;
/// The fixed seeds: several shorter sequences reach more states than one long one.
pub const SEEDS: [u64; 4] = [1, 2, 3, 4];

/// Runs `CALLS / SEEDS.len()` calls per seed against `M` and panics on the first property that
/// does not hold, naming the seed and call so that it can be replayed.
pub fn replay<M: Fmi2Model>(name: &str) {
    let mut total = 0;
    for seed in SEEDS {
        let calls = CALLS / SEEDS.len() as u64;
        match run_in_process::<M>(SeededBytes::new(seed), calls) {
            Ok(stats) => {
                eprintln!("{name} seed {seed}: {stats:?}");
                assert!(
                    stats.calls >= calls,
                    "{name} seed {seed}: only {} calls",
                    stats.calls
                );
                assert!(
                    stats.initialized > 0,
                    "{name} seed {seed}: never initialized"
                );
                assert!(
                    stats.by_status[0] > calls / 20,
                    "{name} seed {seed}: few fmi2OK"
                );
                total += stats.calls;
            }
            Err(violation) => panic!("{name} seed {seed}: {violation}"),
        }
    }
    assert!(total >= CALLS);
}

/// Runs every input of the checked-in fuzz corpus `fuzz/corpus/<target>/` (regression inputs
/// included) against `M`, on stable Rust, without sanitizers, with the fuzz targets' bound of
/// calls.
pub fn corpus<M: Fmi2Model>(target: &str) {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../fuzz/corpus")
        .join(target);
    let entries = std::fs::read_dir(&dir).unwrap_or_else(|e| panic!("{}: {e}", dir.display()));
    let mut inputs = 0;
    for entry in entries {
        let path = entry.expect("corpus entry").path();
        let data = std::fs::read(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        if let Err(violation) = run_in_process::<M>(
            fmi2_calls::FuzzBytes::new(&data),
            fmi2_calls::FUZZ_MAX_CALLS,
        ) {
            panic!("{}: {violation}", path.display());
        }
        inputs += 1;
    }
    assert!(inputs > 0, "{} is empty", dir.display());
}

/// The two replay tests of one FMU's test binary: `replay_tests!(Model, "model_identifier",
/// "fuzz_target")`.
macro_rules! replay_tests {
    ($model:ty, $name:literal, $target:literal) => {
        #[test]
        fn random_calls_hold_the_fmi_properties() {
            replay::replay::<$model>($name);
        }

        #[test]
        fn fuzz_corpus_inputs_hold_the_fmi_properties() {
            replay::corpus::<$model>($target);
        }
    };
}
