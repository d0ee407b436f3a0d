//! Step 2 as ask/tell over a state folder (docs/scale-out.md): `master ask` writes the
//! generation's candidates, any number of `master evaluate` runs score slices of them anywhere,
//! and `master tell` merges their results and advances NSGA-II one generation. The state file
//! `state.json` holds the run's identity and NSGA-II's checkpoint (population, generator,
//! statistics), so ask/tell with a seed ends at the bit-identical front of `master tune`.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::batch::{self, ResultRow};
use super::scenarios::ScenarioSet;
use super::tune::{self, RunIdentity, Shape, Statistics, TuneConfig, TuneResult};
use super::{Common, Evaluator};
use crate::error::{Error, Result};
use crate::output;

/// Format tag of `state.json`.
pub const STATE_FORMAT: &str = "master-asktell-state";

/// The state file of an ask/tell run.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct AskTellState {
    /// [`STATE_FORMAT`].
    pub format: String,
    /// What the run depends on (checked on every ask).
    pub identity: RunIdentity,
    /// Generations of the run (`--gen`).
    pub generations: usize,
    /// NSGA-II's checkpoint after the last tell; its `extra` holds the [`Statistics`].
    pub checkpoint: optim::nsga2::Checkpoint,
}

/// The state file in `dir`.
pub fn state_path(dir: &Path) -> PathBuf {
    dir.join("state.json")
}

/// The candidates file in `dir`.
pub fn candidates_path(dir: &Path) -> PathBuf {
    dir.join("candidates.csv")
}

/// Reads the state of `dir`.
pub fn load(dir: &Path) -> Result<AskTellState> {
    let path = state_path(dir);
    let s: AskTellState = optim::checkpoint::load_json(&path).map_err(|e| {
        Error::config(
            path.display().to_string(),
            format!(
                "{e} (create the state with `master ask --state {}`)",
                dir.display()
            ),
        )
    })?;
    if s.format != STATE_FORMAT {
        return Err(Error::config(
            path.display().to_string(),
            format!("format {:?}, expected {STATE_FORMAT:?}", s.format),
        ));
    }
    Ok(s)
}

fn save(dir: &Path, s: &AskTellState) -> Result<()> {
    let path = state_path(dir);
    optim::checkpoint::save_json_atomic(&path, s)
        .map_err(|e| Error::config(path.display().to_string(), e.to_string()))
}

fn nsga_for(
    pop: usize,
    generations: usize,
    seed: u64,
) -> Result<optim::nsga2::Nsga2<'static, Shape>> {
    let cfg = tune::nsga_config(pop, generations, seed);
    optim::nsga2::Nsga2::new(&Shape, cfg).map_err(|e| Error::config("ask/tell", e.to_string()))
}

fn nsga(s: &AskTellState) -> Result<optim::nsga2::Nsga2<'static, Shape>> {
    nsga_for(s.identity.pop, s.generations, s.identity.seed)
}

fn statistics(s: &AskTellState) -> Result<Statistics> {
    match &s.checkpoint.extra {
        None => Ok(Statistics::default()),
        Some(v) => serde_json::from_value(v.clone())
            .map_err(|e| Error::config("state.json", format!("statistics: {e}"))),
    }
}

/// The first option in which `want` differs from the state's identity, by its flag.
fn differing_option(
    saved: &AskTellState,
    want: &RunIdentity,
    generations: usize,
) -> Option<String> {
    let i = &saved.identity;
    let show =
        |a: &dyn std::fmt::Debug, b: &dyn std::fmt::Debug| format!("state {a:?}, given {b:?}");
    if i.alpha != want.alpha {
        return Some(format!("--alpha ({})", show(&i.alpha, &want.alpha)));
    }
    if i.ku != want.ku {
        return Some(format!("--ku ({})", show(&i.ku, &want.ku)));
    }
    if i.pop != want.pop {
        return Some(format!("--pop ({})", show(&i.pop, &want.pop)));
    }
    if saved.generations != generations {
        return Some(format!(
            "--gen ({})",
            show(&saved.generations, &generations)
        ));
    }
    if i.seed != want.seed {
        return Some(format!("--seed ({})", show(&i.seed, &want.seed)));
    }
    if i.early_stop_f1 != want.early_stop_f1 {
        return Some(format!(
            "--no-early-stop (state: {}, given: {})",
            early_stop_words(i.early_stop_f1),
            early_stop_words(want.early_stop_f1)
        ));
    }
    if i.scenarios.as_ref().map(|s| &s.scenarios) != want.scenarios.as_ref().map(|s| &s.scenarios) {
        return Some("--scenarios (another scenario list)".into());
    }
    if i.scenarios.as_ref().map(|s| s.aggregate) != want.scenarios.as_ref().map(|s| s.aggregate) {
        return Some("--aggregate".into());
    }
    if i.system != want.system {
        return Some("--system / --set / --algorithm / --fmu-dir (another system)".into());
    }
    None
}

/// What `ask` did.
pub enum Asked {
    /// Candidates of generation `generation` (1-based) written.
    Candidates {
        /// The generation they are for.
        generation: usize,
        /// How many.
        count: usize,
        /// The file.
        path: PathBuf,
    },
    /// The run is finished; the final front was written as `master tune` writes it.
    Finished(Box<TuneResult>),
}

/// `master ask`: creates the state on the first call, refuses settings that differ from it,
/// writes the next generation's candidates, or after the last generation the final front
/// (with `post` running the front's full responses, as `master tune` does).
pub fn ask(
    post: &Evaluator,
    cfg: &TuneConfig,
    early_stop_f1: Option<f64>,
    scenarios: Option<&ScenarioSet>,
    common: &Common,
) -> Result<Asked> {
    let dir = &common.out_dir;
    std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
    let identity = tune::identity(post, cfg, early_stop_f1, scenarios);
    let state = if state_path(dir).is_file() {
        let s = load(dir)?;
        if let Some(option) = differing_option(&s, &identity, cfg.generations) {
            return Err(Error::config(
                "ask",
                format!(
                    "{option} differs from the state in {}; ask with the settings it was created with",
                    dir.display()
                ),
            ));
        }
        s
    } else {
        let n = nsga_for(identity.pop, cfg.generations, identity.seed)?;
        let s = AskTellState {
            format: STATE_FORMAT.into(),
            identity,
            generations: cfg.generations,
            checkpoint: n.checkpoint_of(
                &n.initial_state(),
                serde_json::to_value(Statistics::default()).ok(),
            ),
        };
        save(dir, &s)?;
        s
    };
    let n = nsga(&state)?;
    n.check_checkpoint(&state.checkpoint, &state_path(dir))
        .map_err(|e| Error::config("ask", e.to_string()))?;
    let mut st = state.checkpoint.state.clone();
    if st.generation >= state.generations {
        let stats = statistics(&state)?;
        let result = n.result(st, optim::nsga2::Termination::MaxGenerations);
        let out = tune::finish(post, cfg, &result, stats, false, scenarios, None, common)?;
        let _ = std::fs::remove_file(candidates_path(dir));
        return Ok(Asked::Finished(Box::new(out)));
    }
    let xs = n.ask(&mut st);
    let path = candidates_path(dir);
    output::write_atomic(&path, batch::candidates_text(&xs).as_bytes())?;
    Ok(Asked::Candidates {
        generation: st.generation + 1,
        count: xs.len(),
        path,
    })
}

/// `master tell`: merges the results files (every candidate of the generation exactly once,
/// the same gains bit for bit) and advances one generation. Returns the generation completed.
pub fn tell(dir: &Path, files: &[PathBuf]) -> Result<usize> {
    let mut state = load(dir)?;
    let n = nsga(&state)?;
    n.check_checkpoint(&state.checkpoint, &state_path(dir))
        .map_err(|e| Error::config("tell", e.to_string()))?;
    let mut st = state.checkpoint.state.clone();
    if st.generation >= state.generations {
        return Err(Error::config(
            "tell",
            format!(
                "the run in {} is finished ({} generations); `master ask` writes its front",
                dir.display(),
                state.generations
            ),
        ));
    }
    let xs = n.ask(&mut st);
    let generation = st.generation + 1;
    let mut by_row: BTreeMap<usize, (ResultRow, PathBuf)> = BTreeMap::new();
    for f in files {
        for r in batch::read_results(f)? {
            if r.problem != state.identity.problem() {
                return Err(Error::config(
                    f.display().to_string(),
                    format!(
                        "row {}: scored on another problem (fingerprint {}, the state's is {}): \
                         alpha, Ku, the early stop, the system with its --set or the scenarios \
                         differ; run `master evaluate` with the options given to `master ask`",
                        r.row,
                        r.problem,
                        state.identity.problem()
                    ),
                ));
            }
            let expected = state
                .identity
                .scenarios
                .as_ref()
                .map_or(1, |s| s.scenarios.len());
            if let Err(why) = r.check(expected) {
                return Err(Error::config(
                    f.display().to_string(),
                    format!(
                        "row {}: {why}; this is not a result of `master evaluate`",
                        r.row
                    ),
                ));
            }
            if r.row >= xs.len() {
                return Err(Error::config(
                    f.display().to_string(),
                    format!(
                        "row {}: generation {generation} has {} candidates (rows 0 to {})",
                        r.row,
                        xs.len(),
                        xs.len() - 1
                    ),
                ));
            }
            let asked = &xs[r.row];
            if asked
                .iter()
                .zip(&r.x)
                .any(|(a, b)| a.to_bits() != b.to_bits())
            {
                return Err(Error::config(
                    f.display().to_string(),
                    format!(
                        "row {}: gains {:?} are not candidate {} of generation {generation} ({:?}); \
                         results of another generation or state?",
                        r.row, r.x, r.row, asked
                    ),
                ));
            }
            if let Some((_, first)) = by_row.get(&r.row) {
                return Err(Error::config(
                    "tell",
                    format!(
                        "candidate row {} appears twice (in {} and {})",
                        r.row,
                        first.display(),
                        f.display()
                    ),
                ));
            }
            by_row.insert(r.row, (r, f.clone()));
        }
    }
    let missing: Vec<String> = (0..xs.len())
        .filter(|i| !by_row.contains_key(i))
        .map(|i| i.to_string())
        .collect();
    if !missing.is_empty() {
        return Err(Error::config(
            "tell",
            format!(
                "no results for candidate row{} {} of generation {generation} ({} of {})",
                if missing.len() > 1 { "s" } else { "" },
                missing.join(", "),
                missing.len(),
                xs.len()
            ),
        ));
    }
    let mut stats = statistics(&state)?;
    let mut evaluations = Vec::with_capacity(xs.len());
    for (r, _) in by_row.into_values() {
        stats = stats.plus(r.statistics);
        evaluations.push(r.evaluation());
    }
    n.tell_evaluations(&mut st, xs, evaluations);
    state.checkpoint = n.checkpoint_of(&st, serde_json::to_value(stats).ok());
    save(dir, &state)?;
    Ok(st.generation)
}

/// The f1 early stop in words: "early stop at f1 = 10" or "no early stop".
fn early_stop_words(limit: Option<f64>) -> String {
    limit.map_or("no early stop".into(), |l| {
        format!("early stop at f1 = {l}")
    })
}
