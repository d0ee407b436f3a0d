//! `master bench`: the cost of FMI. Runs the paper's 4 s closed loop (4,000 steps) through the
//! FMUs and through direct library calls, interleaved in one process so that both see the same
//! machine load, and reports medians, their ratio and closed loops per second on one core.

use std::sync::Arc;
use std::time::Instant;

use crate::direct::DirectLoop;
use crate::error::{Error, Result};
use crate::experiments::median;
use cosim::runner::{Runner, StepControl, System};

/// The model's own kernels, timed beside the direct loop (the criterion benchmarks of
/// `it2-fuzzy` and `delta`, in the same process and rounds): medians per call.
#[derive(Clone, Copy, Debug, serde::Serialize)]
pub struct Kernels {
    /// One centre-of-sets type reduction, Karnik-Mendel, 4 rules (s; `reduce/KM/N=4`).
    pub type_reduction: f64,
    /// One forward-dynamics evaluation at a regular state of the path (s; `forward_dynamics`).
    pub forward_dynamics: f64,
}

impl Kernels {
    /// What one step of the direct loop must at least do: three type reductions (one per
    /// joint's controller) and the four forward-dynamics evaluations of the plant's RK4 step.
    pub fn step(&self) -> f64 {
        3.0 * self.type_reduction + 4.0 * self.forward_dynamics
    }
}

/// Calls of each kernel per timing (one loop's worth: 4,000 steps).
const KERNEL_CALLS: usize = 4000;

/// 64 sets of four rules' centroid and firing intervals, spread as the criterion benchmark
/// spreads them (a fixed linear congruential sequence, so that branch prediction cannot learn
/// one case).
fn reduction_cases() -> Vec<([it2_fuzzy::Interval; 4], [it2_fuzzy::Interval; 4])> {
    use it2_fuzzy::Interval;
    let mut state: u64 = 2016;
    let mut uniform = move || {
        state = state
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    (0..64)
        .map(|_| {
            let y = std::array::from_fn(|_| {
                let (c, d) = (2.0 * uniform() - 1.0, 0.2 * uniform());
                Interval::new(c - d, c + d)
            });
            let f = std::array::from_fn(|_| {
                let fu = uniform();
                Interval::new(fu * uniform(), fu)
            });
            (y, f)
        })
        .collect()
}

/// Times [`KERNEL_CALLS`] calls of each kernel once; (type reduction, forward dynamics) per call.
fn time_kernels(
    cases: &[([it2_fuzzy::Interval; 4], [it2_fuzzy::Interval; 4])],
    dynamics: &delta::Dynamics,
    state: &delta::JointReference,
    tau: &delta::nalgebra::Vector3<f64>,
) -> Result<(f64, f64)> {
    use std::hint::black_box;
    let reducer = it2_fuzzy::TypeReducer::KarnikMendel;
    let t = Instant::now();
    for i in 0..KERNEL_CALLS {
        let (y, f) = &cases[i & 63];
        black_box(reducer.reduce(black_box(y), black_box(f)))
            .map_err(|e| Error::config("bench", e.to_string()))?;
    }
    let reduction = t.elapsed().as_secs_f64() / KERNEL_CALLS as f64;
    let t = Instant::now();
    for _ in 0..KERNEL_CALLS {
        black_box(dynamics.forward_dynamics(
            black_box(&state.q),
            black_box(&state.qd),
            black_box(tau),
        ))
        .map_err(|e| Error::config("bench", e.to_string()))?;
    }
    let dynamics = t.elapsed().as_secs_f64() / KERNEL_CALLS as f64;
    Ok((reduction, dynamics))
}

/// Medians of one benchmark run.
#[derive(Clone, Copy, Debug, serde::Serialize)]
pub struct LoopBench {
    /// Repetitions of each loop.
    pub repeats: usize,
    /// Median wall time of one FMI closed loop (s).
    pub fmi_median: f64,
    /// Median wall time of one direct-call closed loop (s).
    pub direct_median: f64,
    /// `fmi_median / direct_median`.
    pub ratio: f64,
    /// Closed loops per second through FMI on one core.
    pub fmi_loops_per_second: f64,
    /// The model's kernels, timed in the same rounds.
    pub kernels: Kernels,
    /// Communication steps of one loop.
    pub steps: usize,
}

impl LoopBench {
    /// One step of the direct loop (s).
    pub fn direct_step(&self) -> f64 {
        self.direct_median / self.steps as f64
    }
}

/// Runs `repeats` FMI and direct loops alternately (after one warm-up run of each).
pub fn closed_loop(system: Arc<System>, repeats: usize) -> Result<LoopBench> {
    let steps = system.config().n_steps();
    let mut runner = Runner::new(system)?;
    let direct = DirectLoop::default();
    let reference = direct.reference()?;
    let mut fmi_times = Vec::new();
    let mut direct_times = Vec::new();
    let cases = reduction_cases();
    let dynamics = delta::Dynamics::default();
    let state = delta::PaperTrajectory::default()
        .joint_reference(&delta::Kinematics::default(), 1.3)
        .map_err(|e| Error::config("bench", e.to_string()))?;
    let tau = dynamics
        .inverse_dynamics(&state.q, &state.qd, &state.qdd)
        .map_err(|e| Error::config("bench", e.to_string()))?;
    let (mut reduction_times, mut dynamics_times) = (Vec::new(), Vec::new());
    for i in 0..=repeats {
        let t = Instant::now();
        let run = runner.run(&[], &mut |_, _| StepControl::Continue);
        let fmi = t.elapsed().as_secs_f64();
        if let Some(e) = run.error {
            return Err(e);
        }
        let t = Instant::now();
        let run = direct.run_with_reference(&reference);
        let dir = t.elapsed().as_secs_f64();
        if !run.complete {
            return Err(run
                .error
                .unwrap_or_else(|| Error::config("bench", "direct loop failed")));
        }
        let (reduction, forward) = time_kernels(&cases, &dynamics, &state, &tau)?;
        if i > 0 {
            fmi_times.push(fmi);
            direct_times.push(dir);
            reduction_times.push(reduction);
            dynamics_times.push(forward);
        }
    }
    let fmi_median = median(fmi_times);
    let direct_median = median(direct_times);
    Ok(LoopBench {
        repeats,
        fmi_median,
        direct_median,
        ratio: fmi_median / direct_median,
        fmi_loops_per_second: 1.0 / fmi_median,
        kernels: Kernels {
            type_reduction: median(reduction_times),
            forward_dynamics: median(dynamics_times),
        },
        steps,
    })
}

/// The cost of one run of a system in each way its FMUs can be run: as given, every FMU that
/// offers Co-Simulation as Co-Simulation, and every FMU that offers Model Exchange as Model
/// Exchange with each solver (docs/model-exchange.md 7). Returns (label, median wall time of
/// one run in s, events handled in the last run) per variant, the variants interleaved.
pub fn interfaces(
    config: &cosim::system::SystemConfig,
    repeats: usize,
) -> Result<Vec<(String, f64, u64)>> {
    use cosim::system::{Interface, Solver};
    let given = Arc::new(System::new(config.clone())?);
    let offers = |i: usize, what: Interface| given.offers(i, what);
    let n = config.fmu.len();
    let mut variants: Vec<(String, cosim::system::SystemConfig)> =
        vec![("as given".to_string(), config.clone())];
    if (0..n).any(|i| offers(i, Interface::ModelExchange)) {
        let mut cs = config.clone();
        for (i, f) in cs.fmu.iter_mut().enumerate() {
            if offers(i, Interface::CoSimulation) {
                *f = cosim::system::FmuConfig {
                    interface: Some(Interface::CoSimulation),
                    solver: None,
                    rtol: None,
                    atol: None,
                    h_max: None,
                    ..f.clone()
                };
            }
        }
        variants.push(("Co-Simulation".to_string(), cs));
        for (label, solver, rtol, h_max) in [
            ("ME rk4, h_max 1 ms", Solver::Rk4, None, Some(1e-3)),
            ("ME euler, h_max 0.1 ms", Solver::Euler, None, Some(1e-4)),
            ("ME tsit45, rtol 1e-8 (default)", Solver::Tsit45, None, None),
            ("ME tsit45, rtol 1e-10", Solver::Tsit45, Some(1e-10), None),
        ] {
            let mut me = config.clone();
            for (i, f) in me.fmu.iter_mut().enumerate() {
                if offers(i, Interface::ModelExchange) {
                    f.interface = Some(Interface::ModelExchange);
                    f.solver = Some(solver);
                    f.rtol = rtol;
                    f.atol = rtol;
                    f.h_max = h_max;
                }
            }
            variants.push((label.to_string(), me));
        }
    }
    let mut runners = variants
        .into_iter()
        .map(|(label, c)| Ok((label, Runner::new(Arc::new(System::new(c)?))?)))
        .collect::<Result<Vec<_>>>()?;
    let mut times = vec![Vec::new(); runners.len()];
    let mut events = vec![0; runners.len()];
    for rep in 0..=repeats {
        for (j, (_, runner)) in runners.iter_mut().enumerate() {
            let t = Instant::now();
            let run = runner.run(&[], &mut |_, _| StepControl::Continue);
            let dt = t.elapsed().as_secs_f64();
            if let Some(e) = run.error {
                return Err(e);
            }
            events[j] = runner.events();
            if rep > 0 {
                times[j].push(dt);
            }
        }
    }
    Ok(runners
        .into_iter()
        .zip(times)
        .zip(events)
        .map(|(((label, _), t), e)| (label, median(t), e))
        .collect())
}

/// Tuning throughput: the same batch of random candidates (the bounds of docs/model.md 3.4, seeded) evaluated on
/// 1 and 2 threads, and with and without the f1 early stop.
#[derive(Clone, Debug, serde::Serialize)]
pub struct TuningBench {
    /// Candidates in the batch.
    pub candidates: usize,
    /// Evaluations per second on 1 thread (early stop on).
    pub evals_per_second_1: f64,
    /// Evaluations per second on 2 threads (early stop on).
    pub evals_per_second_2: f64,
    /// The median over the rounds of (1-thread time / 2-thread time) of the same batch.
    pub scaling: f64,
    /// Rounds of the 1- and 2-thread batches, timed alternately.
    pub rounds: usize,
    /// Wall time of the batch with early stopping, 2 threads (s).
    pub with_early_stop: f64,
    /// Wall time of the batch without early stopping, 2 threads (s).
    pub without_early_stop: f64,
    /// Runs stopped early in the batch.
    pub early_stops: usize,
    /// Communication steps simulated with / without early stop.
    pub steps: (usize, usize),
}

/// Rounds of the tuning benchmark.
const TUNING_ROUNDS: usize = 7;

/// Runs the tuning benchmark on `candidates` random points at (alpha, Ku).
pub fn tuning(system: Arc<System>, candidates: usize, alpha: f64, ku: f64) -> Result<TuningBench> {
    use rayon::prelude::*;
    use std::sync::atomic::Ordering;

    use crate::experiments::{ControllerHandles, Evaluator};

    let with = Evaluator::new(Arc::clone(&system), Some(crate::paper::LIMITS[0]))?;
    let without = Evaluator::new(system, None)?;
    let h = ControllerHandles::new(&with)?;
    // A seeded low-discrepancy-like spread over the box of docs/model.md 3.4 (no RNG dependency needed).
    let (lo, hi) = crate::paper::GAIN_BOUNDS;
    let xs: Vec<[f64; 4]> = (0..candidates)
        .map(|i| {
            let u = |d: usize| {
                ((i as f64 + 0.5) * [0.618_034, 0.754_878, 0.569_840, 0.438_272][d]).fract()
            };
            std::array::from_fn(|d| lo[d] + u(d) * (hi[d] - lo[d]))
        })
        .collect();
    let pool = |threads: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .map_err(|err| Error::config("bench", err.to_string()))
    };
    let pools = [pool(1)?, pool(2)?];
    let batch = |e: &Evaluator, pool: &rayon::ThreadPool| -> f64 {
        let t = Instant::now();
        pool.install(|| {
            xs.par_iter().for_each(|x| {
                let _ = e.evaluate(&h.fuzzy(Some(alpha), ku, *x));
            })
        });
        t.elapsed().as_secs_f64()
    };
    // Warm the per-thread runners of both pools and both evaluators first (instantiation is
    // not part of the throughput).
    for p in &pools {
        for e in [&with, &without] {
            p.install(|| {
                (0..p.current_num_threads() * 2)
                    .into_par_iter()
                    .for_each(|_| {
                        let _ = e.evaluate(&h.fuzzy(Some(alpha), ku, xs[0]));
                    })
            });
        }
    }
    // 1 and 2 threads side by side, round after round, so that both see the same machine;
    // the scaling is the median of the rounds' ratios.
    let (mut t1s, mut t2s, mut ratios) = (Vec::new(), Vec::new(), Vec::new());
    for _ in 0..TUNING_ROUNDS {
        let t1 = batch(&with, &pools[0]);
        let t2 = batch(&with, &pools[1]);
        t1s.push(t1);
        t2s.push(t2);
        ratios.push(t1 / t2);
    }
    let (t1, t2) = (median(t1s), median(t2s));
    let stops0 = with.counters.early_stops.load(Ordering::Relaxed);
    let steps0 = with.counters.steps.load(Ordering::Relaxed);
    let t_with = batch(&with, &pools[1]);
    let early_stops = with.counters.early_stops.load(Ordering::Relaxed) - stops0;
    let steps_with = with.counters.steps.load(Ordering::Relaxed) - steps0;
    let steps1 = without.counters.steps.load(Ordering::Relaxed);
    let t_without = batch(&without, &pools[1]);
    let steps_without = without.counters.steps.load(Ordering::Relaxed) - steps1;
    let n = candidates as f64;
    Ok(TuningBench {
        candidates,
        evals_per_second_1: n / t1,
        evals_per_second_2: n / t2,
        scaling: median(ratios),
        rounds: TUNING_ROUNDS,
        with_early_stop: t_with,
        without_early_stop: t_without,
        early_stops,
        steps: (steps_with, steps_without),
    })
}
