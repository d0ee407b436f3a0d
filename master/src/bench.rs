//! `master bench`: the cost of FMI. Runs the paper's 4 s closed loop (4,000 steps) through the
//! FMUs and through direct library calls, interleaved in one process so that both see the same
//! machine load, and reports medians, their ratio and closed loops per second on one core.

use std::sync::Arc;
use std::time::Instant;

use crate::direct::DirectLoop;
use crate::error::{Error, Result};
use crate::experiments::median;
use cosim::runner::{Runner, StepControl, System};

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
}

/// Runs `repeats` FMI and direct loops alternately (after one warm-up run of each).
pub fn closed_loop(system: Arc<System>, repeats: usize) -> Result<LoopBench> {
    let mut runner = Runner::new(system)?;
    let direct = DirectLoop::default();
    let reference = direct.reference()?;
    let mut fmi_times = Vec::new();
    let mut direct_times = Vec::new();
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
        if i > 0 {
            fmi_times.push(fmi);
            direct_times.push(dir);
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
    /// `evals_per_second_2 / evals_per_second_1`.
    pub scaling: f64,
    /// Wall time of the batch with early stopping, 2 threads (s).
    pub with_early_stop: f64,
    /// Wall time of the batch without early stopping, 2 threads (s).
    pub without_early_stop: f64,
    /// Runs stopped early in the batch.
    pub early_stops: usize,
    /// Communication steps simulated with / without early stop.
    pub steps: (usize, usize),
}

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
    let batch = |e: &Evaluator, threads: usize| -> Result<f64> {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .map_err(|err| Error::config("bench", err.to_string()))?;
        // Warm the per-thread runners first (instantiation is not part of the throughput).
        pool.install(|| {
            (0..threads * 2).into_par_iter().for_each(|_| {
                let _ = e.evaluate(&h.fuzzy(Some(alpha), ku, xs[0]));
            })
        });
        let t = Instant::now();
        pool.install(|| {
            xs.par_iter().for_each(|x| {
                let _ = e.evaluate(&h.fuzzy(Some(alpha), ku, *x));
            })
        });
        Ok(t.elapsed().as_secs_f64())
    };
    let t1 = batch(&with, 1)?;
    let t2 = batch(&with, 2)?;
    let stops0 = with.counters.early_stops.load(Ordering::Relaxed);
    let steps0 = with.counters.steps.load(Ordering::Relaxed);
    let t_with = batch(&with, 2)?;
    let early_stops = with.counters.early_stops.load(Ordering::Relaxed) - stops0;
    let steps_with = with.counters.steps.load(Ordering::Relaxed) - steps0;
    let steps1 = without.counters.steps.load(Ordering::Relaxed);
    let t_without = batch(&without, 2)?;
    let steps_without = without.counters.steps.load(Ordering::Relaxed) - steps1;
    let n = candidates as f64;
    Ok(TuningBench {
        candidates,
        evals_per_second_1: n / t1,
        evals_per_second_2: n / t2,
        scaling: t1 / t2,
        with_early_stop: t_with,
        without_early_stop: t_without,
        early_stops,
        steps: (steps_with, steps_without),
    })
}
