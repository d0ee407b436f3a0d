//! NSGA-II time per generation, excluding evaluation: pop 200, 4 variables, 2 objectives
//! (ZDT1 on 4 variables). Each timed generation is ask (tournament, SBX, mutation, duplicate
//! elimination) + tell (constraint-domination sort, crowding, survival, hypervolume of the
//! first front); the evaluation between them is not timed. Compare with
//! `bench/pymoo_per_generation.py` (see README).

use std::hint::black_box;
use std::time::{Duration, Instant};

use criterion::{Criterion, criterion_group, criterion_main};
use optim::nsga2::{Nsga2, Nsga2Config};
use optim::problem::evaluate_batch;
use optim::problems::Zdt1;

fn per_generation(c: &mut Criterion) {
    let problem = Zdt1::new(4);
    let config = Nsga2Config {
        pop_size: 200,
        n_gen: usize::MAX,
        seed: 1,
        parallel: false,
        hv_reference: Some(vec![1.1, 1.1]),
        ..Nsga2Config::default()
    };
    let algo = Nsga2::new(&problem, config).unwrap();
    let mut state = algo.initial_state();
    // initial population plus 20 generations, so the population is past its random start
    for _ in 0..21 {
        algo.step(&mut state);
    }
    c.bench_function("nsga2_generation_pop200_4var_2obj_excl_eval", |b| {
        b.iter_custom(|iters| {
            let mut timed = Duration::ZERO;
            for _ in 0..iters {
                let t0 = Instant::now();
                let xs = algo.ask(&mut state);
                timed += t0.elapsed();
                let evaluated = evaluate_batch(&problem, xs, false);
                let t1 = Instant::now();
                algo.tell(&mut state, black_box(evaluated));
                timed += t1.elapsed();
            }
            timed
        })
    });
}

criterion_group!(benches, per_generation);
criterion_main!(benches);
