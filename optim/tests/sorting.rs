//! Non-dominated sorting and crowding against naive references.

use optim::Individual;
use optim::dominance::{constrained_dominates, constrained_fronts};
use optim::nsga2::{Nsga2, Nsga2Config};
use optim::problems::{Tnk, Zdt3};
use optim::rng::{below, seeded, unit};
use optim::sorting::{crowding_distance, fast_non_dominated_sort, sort_2d};

/// O(n^3) reference: peel off the points no remaining point constraint-dominates.
fn naive_fronts(pop: &[Individual]) -> Vec<Vec<usize>> {
    let mut left: Vec<usize> = (0..pop.len()).collect();
    let mut fronts = Vec::new();
    while !left.is_empty() {
        let front: Vec<usize> = left
            .iter()
            .copied()
            .filter(|&i| {
                !left
                    .iter()
                    .any(|&j| constrained_dominates(&pop[j].f, pop[j].cv, &pop[i].f, pop[i].cv))
            })
            .collect();
        left.retain(|i| !front.contains(i));
        fronts.push(front);
    }
    fronts
}

fn sorted(mut fronts: Vec<Vec<usize>>) -> Vec<Vec<usize>> {
    for f in &mut fronts {
        f.sort_unstable();
    }
    fronts
}

fn random_pop(
    seed: u64,
    n: usize,
    n_obj: usize,
    levels: usize,
    infeasible: bool,
) -> Vec<Individual> {
    let mut rng = seeded(seed);
    (0..n)
        .map(|_| {
            // coarse values make ties and duplicates common
            let f: Vec<f64> = (0..n_obj).map(|_| below(&mut rng, levels) as f64).collect();
            let cv = if infeasible && unit(&mut rng) < 0.3 {
                below(&mut rng, 4) as f64 + 0.5
            } else {
                0.0
            };
            Individual {
                x: vec![],
                f,
                g: vec![],
                cv,
                rank: 0,
                crowding: 0.0,
            }
        })
        .collect()
}

#[test]
fn fast_sort_equals_naive_sort() {
    for seed in 0..40 {
        for n_obj in [2, 3, 4] {
            for levels in [5, 50, 1000] {
                let pop = random_pop(seed, 120, n_obj, levels, seed % 2 == 0);
                let want = naive_fronts(&pop);
                let got = sorted(constrained_fronts(&pop, usize::MAX));
                assert_eq!(got, want, "seed {seed} n_obj {n_obj} levels {levels}");
                // the unconstrained sorts, each against the other and the naive one
                let feasible: Vec<Individual> = pop
                    .iter()
                    .cloned()
                    .map(|i| Individual { cv: 0.0, ..i })
                    .collect();
                let f: Vec<&[f64]> = feasible.iter().map(|i| i.f.as_slice()).collect();
                let deb = sorted(fast_non_dominated_sort(&f, usize::MAX));
                assert_eq!(deb, naive_fronts(&feasible));
                if n_obj == 2 {
                    assert_eq!(sorted(sort_2d(&f)), deb, "seed {seed} levels {levels}");
                }
            }
        }
    }
}

#[test]
fn early_stop_returns_a_prefix() {
    let pop = random_pop(9, 200, 3, 30, true);
    let all = sorted(constrained_fronts(&pop, usize::MAX));
    let some = sorted(constrained_fronts(&pop, 50));
    assert!(some.iter().map(Vec::len).sum::<usize>() >= 50);
    assert_eq!(&all[..some.len()], &some[..]);
}

#[test]
fn crowding_is_infinite_at_the_boundary() {
    // by hand: a line of 5 points
    let pts = [[0.0, 4.0], [1.0, 3.0], [2.0, 2.0], [3.0, 1.0], [4.0, 0.0]];
    let f: Vec<&[f64]> = pts.iter().map(|p| p.as_slice()).collect();
    let d = crowding_distance(&[0, 1, 2, 3, 4], &f);
    assert!(d[0].is_infinite() && d[4].is_infinite());
    for v in &d[1..4] {
        assert!((v - 1.0).abs() < 1e-12, "{d:?}");
    }
    assert!(
        crowding_distance(&[0, 4], &f)
            .iter()
            .all(|v| v.is_infinite())
    );

    // in a real run: every front's extreme points in each objective have infinite crowding
    for r in [
        Nsga2::new(
            &Zdt3::new(30),
            Nsga2Config {
                n_gen: 30,
                ..Default::default()
            },
        )
        .unwrap()
        .run()
        .unwrap(),
        Nsga2::new(
            &Tnk,
            Nsga2Config {
                n_gen: 30,
                ..Default::default()
            },
        )
        .unwrap()
        .run()
        .unwrap(),
    ] {
        let pop = &r.state.population;
        let max_rank = pop.iter().map(|i| i.rank).max().unwrap();
        for rank in 0..=max_rank {
            let front: Vec<&Individual> = pop.iter().filter(|i| i.rank == rank).collect();
            if front.is_empty() {
                continue;
            }
            for m in 0..2 {
                let lo = front.iter().map(|i| i.f[m]).fold(f64::INFINITY, f64::min);
                let hi = front
                    .iter()
                    .map(|i| i.f[m])
                    .fold(f64::NEG_INFINITY, f64::max);
                assert!(
                    front
                        .iter()
                        .any(|i| i.f[m] == lo && i.crowding.is_infinite())
                );
                assert!(
                    front
                        .iter()
                        .any(|i| i.f[m] == hi && i.crowding.is_infinite())
                );
            }
            assert!(front.iter().all(|i| i.crowding >= 0.0));
        }
    }
}
