//! `master bench`: the FMI loop against direct calls, and tuning throughput.

use super::prelude::*;

/// Benchmark: the 4 s closed loop through FMI against direct library calls, interleaved in
/// one run; prints medians, their ratio and closed loops per second on one core.
#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    pub system: SystemArgs,
    /// Repetitions of each loop.
    #[arg(long, default_value_t = 21, value_parser = crate::cli::count(1))]
    pub repeats: usize,
    /// Instead: tuning throughput, a batch of this many candidates on 1 and 2 threads
    /// (alternately, 7 rounds), and with and without the f1 early stop.
    #[arg(long, value_name = "CANDIDATES", value_parser = crate::cli::count(1))]
    pub tuning: Option<usize>,
}

/// `master bench`.
pub fn run(a: &Args) -> Result<bool> {
    match a.tuning {
        None => bench(&a.system, a.repeats),
        Some(n) => bench_tuning(&a.system, n),
    }
}

pub fn bench_tuning(args: &SystemArgs, candidates: usize) -> Result<bool> {
    master::logcapture::install();
    let config = load_system(args)?;
    let system = Arc::new(System::new(config)?);
    // Throughput at the paper's step-2 setting (alpha 0.5, Ku 44), then the early stop's
    // saving where many candidates violate f1 <= 10 (a weak Ku).
    for ku in [master::paper::PAPER_KU, 4.0] {
        let b = master::bench::tuning(
            Arc::clone(&system),
            candidates.max(2),
            master::paper::PAPER_ALPHA,
            ku,
        )?;
        say!(
            "tuning evaluations (alpha 0.5, Ku {ku}, {} candidates over the box of docs/model.md 3.4):",
            b.candidates
        );
        say!(
            "  1 thread:  {:.1} evaluations/s (median of {} rounds)",
            b.evals_per_second_1,
            b.rounds
        );
        say!(
            "  2 threads: {:.1} evaluations/s (scaling {:.2}, the median of the rounds' ratios)",
            b.evals_per_second_2,
            b.scaling
        );
        say!(
            "  early stop at running ITAE > 10: {:.3} s vs {:.3} s without ({:.1} % saved; {} of {} runs stopped; {} vs {} steps)",
            b.with_early_stop,
            b.without_early_stop,
            100.0 * (1.0 - b.with_early_stop / b.without_early_stop),
            b.early_stops,
            b.candidates,
            b.steps.0,
            b.steps.1
        );
    }
    Ok(true)
}

pub fn bench(args: &SystemArgs, repeats: usize) -> Result<bool> {
    let config = load_system(args)?;
    if args.system.is_some() {
        // The system's cost in each interface and solver (docs/model-exchange.md 7).
        let variants = master::bench::interfaces(&config, repeats.clamp(1, 7))?;
        let base = variants[0].1;
        say!(
            "one run of the system ({} steps), median wall time:",
            config.n_steps()
        );
        for (label, t, events) in &variants {
            say!(
                "  {label:<32} {:>9.3} ms  ({:.2} x as given; {events} ME events)",
                t * 1e3,
                t / base
            );
        }
    }
    let system_size = config.fmu.len();
    let system = Arc::new(System::new(config)?);
    let b = master::bench::closed_loop(system, repeats.max(1))?;
    say!(
        "closed loop, 4,000 steps, {} repetitions each, interleaved:",
        b.repeats
    );
    say!(
        "  through FMI ({} FMUs, rust-fmi import): median {:.3} ms",
        system_size,
        b.fmi_median * 1e3
    );
    say!(
        "  direct library calls:                  median {:.3} ms",
        b.direct_median * 1e3
    );
    say!("  ratio FMI / direct:                    {:.3}", b.ratio);
    say!(
        "  closed loops per second on one core:   {:.1}",
        b.fmi_loops_per_second
    );
    let k = &b.kernels;
    say!("one direct step against the model's kernels, timed in the same rounds (medians):");
    say!(
        "  3 x type reduction (KM, 4 rules) {:.1} ns + 4 x forward dynamics {:.1} ns = {:.1} ns",
        k.type_reduction * 1e9,
        k.forward_dynamics * 1e9,
        k.step() * 1e9
    );
    say!(
        "  direct step {:.1} ns: {:.3} x the kernels (target <= 1.3)",
        b.direct_step() * 1e9,
        b.direct_step() / k.step()
    );
    Ok(true)
}
