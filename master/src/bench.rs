//! `master bench`: the cost of FMI. Runs the paper's 4 s closed loop (4,000 steps) through the
//! FMUs and through direct library calls, interleaved in one process so that both see the same
//! machine load, and reports medians, their ratio and closed loops per second on one core.

use std::sync::Arc;
use std::time::Instant;

use crate::cosim::{Runner, StepControl, System};
use crate::direct::DirectLoop;
use crate::error::{Error, Result};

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

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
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
