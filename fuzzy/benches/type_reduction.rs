//! One centre-of-sets type reduction per reducer at N = 4 and N = 25 random rules, and one
//! full evaluation of the paper's fuzzy core `U = FLC(E, Ed)`.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use it2_fuzzy::{FlcConfig, Interval, It2Flc, TypeReducer};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn random_rules(rng: &mut ChaCha8Rng, n: usize) -> (Vec<Interval>, Vec<Interval>) {
    let y = (0..n)
        .map(|_| {
            let c = rng.random_range(-1.0..1.0);
            let d = rng.random_range(0.0..0.2);
            Interval::new(c - d, c + d)
        })
        .collect();
    let f = (0..n)
        .map(|_| {
            let fu: f64 = rng.random_range(0.0..1.0);
            Interval::new(fu * rng.random_range(0.0..1.0), fu)
        })
        .collect();
    (y, f)
}

fn type_reduction(c: &mut Criterion) {
    let mut rng = ChaCha8Rng::seed_from_u64(2016);
    for n in [4usize, 25] {
        // a pool of cases so that branch prediction cannot learn a single one
        let cases: Vec<_> = (0..64).map(|_| random_rules(&mut rng, n)).collect();
        for r in TypeReducer::ALL {
            let mut i = 0usize;
            c.bench_function(&format!("reduce/{}/N={n}", r.name()), |b| {
                b.iter(|| {
                    let (y, f) = &cases[i & 63];
                    i = i.wrapping_add(1);
                    black_box(r.reduce(black_box(y), black_box(f)))
                });
            });
        }
    }
    let inputs: Vec<(f64, f64)> = (0..64)
        .map(|_| (rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0)))
        .collect();
    for r in TypeReducer::ALL {
        let flc = It2Flc::new(FlcConfig {
            reducer: r,
            ..FlcConfig::default()
        })
        .expect("valid configuration");
        let mut i = 0usize;
        c.bench_function(&format!("flc_output/{}", r.name()), |b| {
            b.iter(|| {
                let (e, ed) = inputs[i & 63];
                i = i.wrapping_add(1);
                black_box(flc.output(black_box(e), black_box(ed)))
            });
        });
    }
}

criterion_group!(benches, type_reduction);
criterion_main!(benches);
