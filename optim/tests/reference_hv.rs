//! Final-front hypervolume of NSGA-II (pop 100, 250 generations, defaults as pymoo's NSGA2)
//! within 1 % of pymoo's.
//!
//! Reference values: pymoo 0.6.2 (numpy 2.4.6), `NSGA2(pop_size=100)` with its defaults,
//! `("n_gen", 250)`, seeds 1..10, `pymoo.indicators.hv.HV` with the reference points of
//! `optim::problems::reference_point`; produced by `optim/bench/pymoo_reference_hv.py` on this
//! project's development machine:
//!
//! | problem | ref point    | pymoo HV mean (std, min..max)               | true-front HV |
//! |---------|--------------|----------------------------------------------|---------------|
//! | zdt1    | (1.1, 1.1)   | 0.869648 (0.000187, 0.869293..0.869916)      | 0.876616      |
//! | zdt2    | (1.1, 1.1)   | 0.536330 (0.000259, 0.535783..0.536682)      | 0.543283      |
//! | zdt3    | (1.1, 1.1)   | 1.327582 (0.000212, 1.327325..1.328028)      | 1.329144      |
//! | dtlz2   | (1.1, 1.1)   | 0.419348 (0.000264, 0.418894..0.419714)      | 0.420130      |
//! | bnh     | (140, 50)    | 5250.446531 (1.56, 5247.30..5252.32)         | 5260.342722   |
//! | tnk     | (1.2, 1.2)   | 0.650705 (0.000447, 0.650043..0.651599)      | 0.655059      |
//!
//! (true front: pymoo's `pareto_front()`, 10000 points for ZDT; TNK sampled densely on g1 = 0.)
//! The constrained problems use Deb 2002's unscaled constraints, pymoo scaled ones; the
//! feasible sets are the same.

use optim::nsga2::{Nsga2, Nsga2Config};
use optim::problems;

fn final_hv(name: &str, seed: u64) -> f64 {
    let problem = problems::by_name(name).unwrap();
    let reference = problems::reference_point(name).unwrap().to_vec();
    let config = Nsga2Config {
        pop_size: 100,
        n_gen: 250,
        seed,
        hv_reference: Some(reference.clone()),
        ..Nsga2Config::default()
    };
    let r = Nsga2::new(&problem, config).unwrap().run().unwrap();
    assert_eq!(r.state.generation, 250);
    let hv = optim::hypervolume::hypervolume(r.front.iter().map(|i| i.f.as_slice()), &reference);
    assert_eq!(Some(&hv), r.state.hv_history.last());
    hv
}

fn check(name: &str, pymoo_mean: f64, true_front: f64) {
    let hv = final_hv(name, 1);
    let rel = (hv - pymoo_mean) / pymoo_mean;
    println!(
        "{name}: ours {hv:.6}, pymoo {pymoo_mean:.6} ({:+.3} %), true front {true_front:.6}",
        100.0 * rel
    );
    assert!(rel.abs() < 0.01, "{name}: HV {hv} vs pymoo {pymoo_mean}");
    assert!(
        hv <= true_front * (1.0 + 1e-9),
        "{name}: HV {hv} above the true front's {true_front}"
    );
}

#[test]
fn zdt1() {
    check("zdt1", 0.869648, 0.876616);
}

#[test]
fn zdt2() {
    check("zdt2", 0.536330, 0.543283);
}

#[test]
fn zdt3() {
    check("zdt3", 1.327582, 1.329144);
}

#[test]
fn dtlz2() {
    check("dtlz2", 0.419348, 0.420130);
}

#[test]
fn bnh() {
    check("bnh", 5250.446531, 5260.342722);
}

#[test]
fn tnk() {
    check("tnk", 0.650705, 0.655059);
}
