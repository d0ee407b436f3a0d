//! NSGA-II (Deb, Pratap, Agarwal & Meyarivan 2002, "A fast and elitist multiobjective genetic
//! algorithm: NSGA-II", IEEE TEVC 6(2), 182-197), composed from named operators as in pymoo.
//!
//! One generation: binary tournament ([`crate::operators::binary_tournament`]), SBX and
//! polynomial mutation ([`crate::operators`]), duplicate elimination, evaluation of the
//! offspring batch (parallel, [`crate::problem::evaluate_batch`]), then elitist `(mu + lambda)`
//! survival by rank and crowding ([`survival::rank_and_crowding`]) under constraint domination
//! ([`crate::dominance`]).
//!
//! **Generations** are counted as in pymoo: generation 1 is the evaluated initial population,
//! so a run of `n_gen` generations evaluates `pop_size + (n_gen - 1) * n_offspring` points
//! (fewer if duplicate elimination could not find enough new points).
//!
//! **Determinism.** Every random draw comes from one [`OptimRng`] on the calling thread; worker
//! threads only evaluate, and results are gathered in input order. For a problem whose
//! `evaluate` is a pure function, a run is a function of (problem, config incl. seed): the same
//! bits for any number of threads, and the same after a resume from any checkpoint.

pub mod survival;

use std::collections::HashSet;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering as AtomicOrdering};

use serde::{Deserialize, Serialize};

use crate::checkpoint::{load_json, save_json_atomic};
use crate::dominance::TournamentMode;
use crate::error::{OptimError, Result};
use crate::hypervolume::hypervolume;
use crate::operators::{PmConfig, SbxConfig, binary_tournament, polynomial_mutation, sbx};
use crate::problem::{Evaluation, Individual, Problem, evaluate_batch, sanitize, validate_bounds};
use crate::rng::{OptimRng, seeded, uniform};

/// NSGA-II parameters; the defaults are pymoo's `NSGA2()` (which follow the paper except
/// `eta_c` 15 instead of 20).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Nsga2Config {
    /// Population size `N` (default 100; the paper of the project uses 200).
    pub pop_size: usize,
    /// Offspring per generation; `None` (default) means `pop_size`.
    pub n_offspring: Option<usize>,
    /// Generations, counting the initial population as generation 1 (default 100).
    pub n_gen: usize,
    /// Seed of the run's ChaCha8 generator (default 1).
    pub seed: u64,
    /// SBX crossover (default eta 15, prob 0.9, prob_var 0.5, prob_bin 0.5).
    pub crossover: SbxConfig,
    /// Polynomial mutation (default eta 20, prob_var 1/n_var).
    pub mutation: PmConfig,
    /// Tie-breaking after feasibility in the tournament (default Deb's rank and crowding).
    pub tournament: TournamentMode,
    /// Drop offspring equal (bit for bit in `x`) to a parent or an earlier offspring and mate
    /// again, as pymoo does (default true). Saves evaluations of an expensive problem.
    pub eliminate_duplicates: bool,
    /// Mating rounds per generation when duplicates are eliminated (default 100, pymoo's).
    pub max_mating_rounds: usize,
    /// Evaluate each batch on the current rayon pool (default true). Does not change results.
    pub parallel: bool,
    /// Reference point for the per-generation hypervolume of the feasible first front;
    /// `None` (default): no hypervolume is computed.
    pub hv_reference: Option<Vec<f64>>,
}

impl Default for Nsga2Config {
    fn default() -> Self {
        Self {
            pop_size: 100,
            n_offspring: None,
            n_gen: 100,
            seed: 1,
            crossover: SbxConfig::default(),
            mutation: PmConfig::default(),
            tournament: TournamentMode::default(),
            eliminate_duplicates: true,
            max_mating_rounds: 100,
            parallel: true,
            hv_reference: None,
        }
    }
}

impl Nsga2Config {
    fn validate(&self, n_obj: usize) -> Result<()> {
        let bad = |m: &str| Err(OptimError::Config(m.to_string()));
        if self.pop_size < 2 {
            return bad("pop_size must be at least 2");
        }
        if self.n_offspring == Some(0) {
            return bad("n_offspring must be positive");
        }
        if self.n_gen == 0 {
            return bad("n_gen must be at least 1");
        }
        let c = &self.crossover;
        if !(c.eta >= 0.0) || !c.eta.is_finite() {
            return bad("crossover.eta must be finite and >= 0");
        }
        for (name, p) in [
            ("crossover.prob", c.prob),
            ("crossover.prob_var", c.prob_var),
            ("crossover.prob_bin", c.prob_bin),
            ("mutation.prob_var", self.mutation.prob_var.unwrap_or(0.5)),
        ] {
            if !(0.0..=1.0).contains(&p) {
                return Err(OptimError::Config(format!(
                    "{name} must be in [0, 1], got {p}"
                )));
            }
        }
        if !(self.mutation.eta >= 0.0) || !self.mutation.eta.is_finite() {
            return bad("mutation.eta must be finite and >= 0");
        }
        if let Some(r) = &self.hv_reference
            && (r.len() != n_obj || r.iter().any(|v| !v.is_finite()))
        {
            return Err(OptimError::Config(format!(
                "hv_reference needs {n_obj} finite values, got {r:?}"
            )));
        }
        Ok(())
    }

    /// The same configuration with the fields that may differ on resume (`n_gen`, `parallel`)
    /// neutralised, for comparison with a checkpoint's.
    fn resume_key(&self) -> Self {
        Self {
            n_gen: 0,
            parallel: false,
            ..self.clone()
        }
    }
}

/// Everything that changes during a run: with the config and the problem it determines the
/// rest of the run. This is what a checkpoint stores.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Nsga2State {
    /// Completed generations (0 before the initial population is evaluated).
    pub generation: usize,
    /// Problem evaluations so far.
    pub evaluations: usize,
    /// The current population with rank and crowding from the last survival.
    pub population: Vec<Individual>,
    /// The run's generator, at the position after the last completed generation.
    pub rng: OptimRng,
    /// Hypervolume of the feasible first front after each generation (empty without
    /// `hv_reference`).
    pub hv_history: Vec<f64>,
}

/// What observers see after each generation.
#[derive(Debug, Clone, Copy)]
pub struct GenerationReport<'a> {
    /// Completed generations (1 after the initial population).
    pub generation: usize,
    /// Problem evaluations so far.
    pub evaluations: usize,
    /// The population after survival.
    pub population: &'a [Individual],
    /// Hypervolume of its feasible first front, if a reference point is configured.
    pub hypervolume: Option<f64>,
    /// Number of feasible individuals.
    pub n_feasible: usize,
}

/// A per-generation hook (argmin's observers). Closures `FnMut(&GenerationReport)` implement it.
pub trait Observer {
    /// Called after every generation, after the checkpoint is written.
    fn observe(&mut self, report: &GenerationReport<'_>);
}

impl<F: FnMut(&GenerationReport<'_>)> Observer for F {
    fn observe(&mut self, report: &GenerationReport<'_>) {
        self(report)
    }
}

/// Why a run stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Termination {
    /// `n_gen` generations completed.
    MaxGenerations,
    /// The cancellation flag was set; the state (and checkpoint) is that of the last completed
    /// generation, and the run can be resumed.
    Cancelled,
}

/// The outcome of a run.
#[derive(Debug, Clone, PartialEq)]
pub struct Nsga2Result {
    /// The feasible non-dominated points of the final population (empty if none is
    /// feasible), in population order.
    pub front: Vec<Individual>,
    /// The point of least violation, when no point is feasible (pymoo's
    /// `return_least_infeasible`); `None` when `front` is not empty.
    pub least_infeasible: Option<Individual>,
    /// Why the run stopped.
    pub termination: Termination,
    /// The final state (population, generation, evaluations, generator, hypervolumes).
    pub state: Nsga2State,
}

/// Format tag and version of a checkpoint file.
pub const CHECKPOINT_FORMAT: &str = "optim-nsga2-checkpoint";
/// Version of the checkpoint layout.
pub const CHECKPOINT_VERSION: u32 = 1;

/// The problem's shape as stored in a checkpoint, to refuse resuming on another problem.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ProblemSignature {
    /// Number of variables.
    pub n_var: usize,
    /// Number of objectives.
    pub n_obj: usize,
    /// Number of constraints.
    pub n_constr: usize,
    /// Lower bounds.
    pub xl: Vec<f64>,
    /// Upper bounds.
    pub xu: Vec<f64>,
}

/// A checkpoint file: written after every generation when checkpointing is on.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Checkpoint {
    /// [`CHECKPOINT_FORMAT`].
    pub format: String,
    /// [`CHECKPOINT_VERSION`].
    pub version: u32,
    /// The configuration of the run.
    pub config: Nsga2Config,
    /// The problem's shape.
    pub problem: ProblemSignature,
    /// The state after the last completed generation.
    pub state: Nsga2State,
    /// What the caller stores with the state, written in the same atomic rename (e.g. its own
    /// counters, so that a resumed run adds up the statistics of all its parts); absent when
    /// the caller gives none ([`Nsga2::with_checkpoint_extra`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub extra: Option<serde_json::Value>,
}

impl Checkpoint {
    /// Reads a checkpoint file.
    pub fn load(path: &Path) -> Result<Self> {
        let c: Self = load_json(path)?;
        if c.format != CHECKPOINT_FORMAT || c.version != CHECKPOINT_VERSION {
            return Err(OptimError::Checkpoint(format!(
                "{}: format {:?} version {}, expected {CHECKPOINT_FORMAT:?} version {CHECKPOINT_VERSION}",
                path.display(),
                c.format,
                c.version
            )));
        }
        Ok(c)
    }

    /// Writes the checkpoint to `path` atomically (as a run does after every generation).
    pub fn save(&self, path: &Path) -> Result<()> {
        save_json_atomic(path, self)
    }
}

/// The NSGA-II runner: a problem, a configuration and optional observers, checkpoint file and
/// cancellation flag (argmin's `Executor`). See the module docs.
pub struct Nsga2<'a, P: Problem + ?Sized> {
    problem: &'a P,
    config: Nsga2Config,
    xl: Vec<f64>,
    xu: Vec<f64>,
    observers: Vec<Box<dyn Observer + Send + 'a>>,
    checkpoint: Option<PathBuf>,
    extra: Option<ExtraFn<'a>>,
    cancel: Option<Arc<AtomicBool>>,
}

/// The caller's value stored with each checkpoint.
type ExtraFn<'a> = Box<dyn Fn() -> serde_json::Value + Send + 'a>;

impl<'a, P: Problem + ?Sized> Nsga2<'a, P> {
    /// Checks the problem's bounds and the configuration.
    pub fn new(problem: &'a P, config: Nsga2Config) -> Result<Self> {
        let (xl, xu) = problem.bounds();
        validate_bounds(problem.n_var(), &xl, &xu)?;
        if problem.n_obj() == 0 {
            return Err(OptimError::Config("n_obj must be positive".into()));
        }
        config.validate(problem.n_obj())?;
        Ok(Self {
            problem,
            config,
            xl,
            xu,
            observers: Vec::new(),
            checkpoint: None,
            extra: None,
            cancel: None,
        })
    }

    /// Adds an observer, called after every generation (`Send`, so a run can be moved into a
    /// rayon pool with `pool.install`).
    pub fn with_observer(mut self, observer: impl Observer + Send + 'a) -> Self {
        self.observers.push(Box::new(observer));
        self
    }

    /// Writes a [`Checkpoint`] to `path` (atomically) after every generation.
    pub fn with_checkpoint(mut self, path: impl Into<PathBuf>) -> Self {
        self.checkpoint = Some(path.into());
        self
    }

    /// Stores `extra()` in every checkpoint (field `extra`), taken after the generation's
    /// evaluations, atomically with the state. Read it back with [`Checkpoint::load`].
    pub fn with_checkpoint_extra(
        mut self,
        extra: impl Fn() -> serde_json::Value + Send + 'a,
    ) -> Self {
        self.extra = Some(Box::new(extra));
        self
    }

    /// Stops between generations once `flag` is true (e.g. set by a Ctrl-C handler).
    pub fn with_cancel_flag(mut self, flag: Arc<AtomicBool>) -> Self {
        self.cancel = Some(flag);
        self
    }

    /// The configuration.
    pub fn config(&self) -> &Nsga2Config {
        &self.config
    }

    /// The problem's shape, as checkpoints record it.
    pub fn signature(&self) -> ProblemSignature {
        ProblemSignature {
            n_var: self.problem.n_var(),
            n_obj: self.problem.n_obj(),
            n_constr: self.problem.n_constr(),
            xl: self.xl.clone(),
            xu: self.xu.clone(),
        }
    }

    /// The state before the first generation: empty population, fresh generator from the seed.
    pub fn initial_state(&self) -> Nsga2State {
        Nsga2State {
            generation: 0,
            evaluations: 0,
            population: Vec::new(),
            rng: seeded(self.config.seed),
            hv_history: Vec::new(),
        }
    }

    /// Ask: the points to evaluate next. The initial uniform sample when the population is
    /// empty, else the offspring (tournament, SBX, mutation, duplicate elimination). Draws
    /// from `state.rng` only.
    pub fn ask(&self, state: &mut Nsga2State) -> Vec<Vec<f64>> {
        let rng = &mut state.rng;
        if state.population.is_empty() {
            return (0..self.config.pop_size)
                .map(|_| {
                    self.xl
                        .iter()
                        .zip(&self.xu)
                        .map(|(&l, &u)| uniform(rng, l, u))
                        .collect()
                })
                .collect();
        }
        let pop = &state.population;
        let n_off = self.config.n_offspring.unwrap_or(self.config.pop_size);
        let prob_m = self.config.mutation.prob_for(self.xl.len());
        let elim = self.config.eliminate_duplicates;
        let mut seen: HashSet<Vec<u64>> = if elim {
            pop.iter().map(|i| key(&i.x)).collect()
        } else {
            HashSet::new()
        };
        let mut off: Vec<Vec<f64>> = Vec::with_capacity(n_off);
        let rounds = if elim {
            self.config.max_mating_rounds.max(1)
        } else {
            1
        };
        for _ in 0..rounds {
            let need = n_off - off.len();
            let n_matings = need.div_ceil(2);
            let parents = binary_tournament(pop, 2 * n_matings, self.config.tournament, rng);
            let mut made = 0;
            for m in parents.chunks_exact(2) {
                let (mut c1, mut c2) = sbx(
                    &pop[m[0]].x,
                    &pop[m[1]].x,
                    &self.xl,
                    &self.xu,
                    &self.config.crossover,
                    rng,
                );
                for c in [&mut c1, &mut c2] {
                    polynomial_mutation(
                        c,
                        &self.xl,
                        &self.xu,
                        self.config.mutation.eta,
                        prob_m,
                        rng,
                    );
                }
                for c in [c1, c2] {
                    if made == need {
                        break;
                    }
                    made += 1;
                    if !elim || seen.insert(key(&c)) {
                        off.push(c);
                    }
                }
            }
            if off.len() >= n_off {
                break;
            }
        }
        off
    }

    /// Tell: merges the evaluated points into the population by rank-and-crowding survival and
    /// advances the generation counter and the hypervolume history.
    pub fn tell(&self, state: &mut Nsga2State, evaluated: Vec<Individual>) {
        state.evaluations += evaluated.len();
        let mut pool = std::mem::take(&mut state.population);
        pool.extend(evaluated);
        state.population = survival::rank_and_crowding(pool, self.config.pop_size);
        state.generation += 1;
        if let Some(r) = &self.config.hv_reference {
            state
                .hv_history
                .push(front_hypervolume(&state.population, r));
        }
    }

    /// Tell with raw evaluations of the points `xs` that [`Self::ask`] gave (in its order):
    /// each is sanitised as a batch evaluation is ([`crate::problem::sanitize`]).
    pub fn tell_evaluations(
        &self,
        state: &mut Nsga2State,
        xs: Vec<Vec<f64>>,
        evaluations: Vec<Evaluation>,
    ) {
        let (n_obj, n_constr) = (self.problem.n_obj(), self.problem.n_constr());
        let evaluated = xs
            .into_iter()
            .zip(evaluations)
            .map(|(x, e)| sanitize(x, e, n_obj, n_constr))
            .collect();
        self.tell(state, evaluated);
    }

    /// The checkpoint of `state` (with the caller's `extra`), as a run writes it.
    pub fn checkpoint_of(
        &self,
        state: &Nsga2State,
        extra: Option<serde_json::Value>,
    ) -> Checkpoint {
        Checkpoint {
            format: CHECKPOINT_FORMAT.into(),
            version: CHECKPOINT_VERSION,
            config: self.config.clone(),
            problem: self.signature(),
            state: state.clone(),
            extra,
        }
    }

    /// Refuses a checkpoint (read from `path`) of another problem or configuration (only
    /// `n_gen` and `parallel` may differ).
    pub fn check_checkpoint(&self, c: &Checkpoint, path: &Path) -> Result<()> {
        if c.problem != self.signature() {
            return Err(OptimError::Checkpoint(format!(
                "{}: written for problem {:?}, this one is {:?}",
                path.display(),
                c.problem,
                self.signature()
            )));
        }
        if c.config.resume_key() != self.config.resume_key() {
            return Err(OptimError::Checkpoint(format!(
                "{}: written with configuration {:?}, this run has {:?} (only n_gen and parallel may differ)",
                path.display(),
                c.config,
                self.config
            )));
        }
        Ok(())
    }

    /// The result of `state`: its feasible front (or least infeasible point).
    pub fn result(&self, state: Nsga2State, termination: Termination) -> Nsga2Result {
        result_of(state, termination)
    }

    /// One generation: ask, evaluate (in parallel if configured), tell.
    pub fn step(&self, state: &mut Nsga2State) {
        let xs = self.ask(state);
        let evaluated = evaluate_batch(self.problem, xs, self.config.parallel);
        self.tell(state, evaluated);
    }

    /// Runs from the start (seed from the config) to `n_gen` generations or cancellation.
    pub fn run(&mut self) -> Result<Nsga2Result> {
        let state = self.initial_state();
        self.run_from(state)
    }

    /// Resumes from a checkpoint file written by a run of the same problem and configuration
    /// (`n_gen` and `parallel` may differ). The result is bit for bit that of the
    /// uninterrupted run.
    pub fn resume(&mut self, path: &Path) -> Result<Nsga2Result> {
        let c = Checkpoint::load(path)?;
        self.check_checkpoint(&c, path)?;
        self.run_from(c.state)
    }

    /// Runs from a given state to `n_gen` generations or cancellation, writing checkpoints and
    /// calling observers after every generation.
    pub fn run_from(&mut self, mut state: Nsga2State) -> Result<Nsga2Result> {
        let mut termination = Termination::MaxGenerations;
        while state.generation < self.config.n_gen {
            if self
                .cancel
                .as_ref()
                .is_some_and(|c| c.load(AtomicOrdering::SeqCst))
            {
                termination = Termination::Cancelled;
                break;
            }
            self.step(&mut state);
            if let Some(path) = &self.checkpoint {
                let extra = self.extra.as_ref().map(|f| f());
                save_json_atomic(path, &self.checkpoint_of(&state, extra))?;
            }
            if !self.observers.is_empty() {
                let report = GenerationReport {
                    generation: state.generation,
                    evaluations: state.evaluations,
                    population: &state.population,
                    hypervolume: state.hv_history.last().copied(),
                    n_feasible: state.population.iter().filter(|i| i.is_feasible()).count(),
                };
                for o in &mut self.observers {
                    o.observe(&report);
                }
            }
        }
        Ok(result_of(state, termination))
    }
}

fn key(x: &[f64]) -> Vec<u64> {
    // + 0.0 maps -0.0 to 0.0
    x.iter().map(|v| (v + 0.0).to_bits()).collect()
}

/// The feasible first front of a population whose ranks are up to date (after survival).
pub fn feasible_front(pop: &[Individual]) -> Vec<&Individual> {
    pop.iter()
        .filter(|i| i.rank == 0 && i.is_feasible())
        .collect()
}

/// Hypervolume of the feasible first front of `pop` against `reference`.
pub fn front_hypervolume(pop: &[Individual], reference: &[f64]) -> f64 {
    hypervolume(
        feasible_front(pop).iter().map(|i| i.f.as_slice()),
        reference,
    )
}

fn result_of(state: Nsga2State, termination: Termination) -> Nsga2Result {
    let front: Vec<Individual> = feasible_front(&state.population)
        .into_iter()
        .cloned()
        .collect();
    let least_infeasible = if front.is_empty() {
        state
            .population
            .iter()
            .min_by(|a, b| a.cv.partial_cmp(&b.cv).unwrap_or(std::cmp::Ordering::Equal))
            .cloned()
    } else {
        None
    };
    Nsga2Result {
        front,
        least_infeasible,
        termination,
        state,
    }
}
