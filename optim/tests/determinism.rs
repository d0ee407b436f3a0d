//! Same seed, same bits: twice in a row, on 1 and 2 rayon threads, and after a resume.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

use optim::nsga2::{GenerationReport, Nsga2, Nsga2Config, Nsga2State, Termination};
use optim::problems::{Osy, Zdt1};
use optim::{Evaluation, Individual, OptimError, Problem};

fn bits(pop: &[Individual]) -> Vec<Vec<u64>> {
    pop.iter()
        .map(|i| {
            i.x.iter()
                .chain(&i.f)
                .chain(&i.g)
                .chain([&i.cv, &i.crowding])
                .map(|v| v.to_bits())
                .chain([i.rank as u64])
                .collect()
        })
        .collect()
}

fn assert_same_state(a: &Nsga2State, b: &Nsga2State) {
    assert_eq!(a.generation, b.generation);
    assert_eq!(a.evaluations, b.evaluations);
    assert_eq!(bits(&a.population), bits(&b.population));
    assert_eq!(
        a.hv_history.iter().map(|v| v.to_bits()).collect::<Vec<_>>(),
        b.hv_history.iter().map(|v| v.to_bits()).collect::<Vec<_>>()
    );
    assert_eq!(a.rng, b.rng);
}

fn config(seed: u64, n_gen: usize) -> Nsga2Config {
    Nsga2Config {
        pop_size: 60,
        n_gen,
        seed,
        hv_reference: Some(vec![1.1, 1.1]),
        ..Nsga2Config::default()
    }
}

/// A problem whose evaluation takes a moment and sometimes fails, so threads interleave.
struct Slow;
impl Problem for Slow {
    fn n_var(&self) -> usize {
        6
    }
    fn bounds(&self) -> (Vec<f64>, Vec<f64>) {
        (vec![0.0; 6], vec![1.0; 6])
    }
    fn n_obj(&self) -> usize {
        2
    }
    fn n_constr(&self) -> usize {
        1
    }
    fn evaluate(&self, x: &[f64]) -> Evaluation {
        let mut s = 0.0;
        for k in 0..2000 {
            s += (x[k % 6] * k as f64).sin();
        }
        if x[5] > 0.97 {
            return Evaluation::failed(2, 1);
        }
        let e = Zdt1::new(6).evaluate(x);
        Evaluation::constrained(e.f, vec![x[1] - 0.8 + 1e-12 * s])
    }
}

#[test]
fn same_seed_same_front() {
    let p = Zdt1::new(30);
    let a = Nsga2::new(&p, config(7, 40)).unwrap().run().unwrap();
    let b = Nsga2::new(&p, config(7, 40)).unwrap().run().unwrap();
    assert_same_state(&a.state, &b.state);
    assert_eq!(bits(&a.front), bits(&b.front));
    let c = Nsga2::new(&p, config(8, 40)).unwrap().run().unwrap();
    assert_ne!(bits(&a.front), bits(&c.front));
}

#[test]
fn thread_count_does_not_matter() {
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| Nsga2::new(&Slow, config(3, 15)).unwrap().run().unwrap())
    };
    let one = run(1);
    let two = run(2);
    assert_same_state(&one.state, &two.state);
    let serial = Nsga2::new(
        &Slow,
        Nsga2Config {
            parallel: false,
            ..config(3, 15)
        },
    )
    .unwrap()
    .run()
    .unwrap();
    assert_same_state(&one.state, &serial.state);
}

fn tmp(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("optim-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

fn resume_matches<P: Problem>(p: &P, cfg: Nsga2Config, stop_after: usize, file: &str) {
    let full = Nsga2::new(p, cfg.clone()).unwrap().run().unwrap();
    assert_eq!(full.termination, Termination::MaxGenerations);

    let path = tmp(file);
    let cancel = Arc::new(AtomicBool::new(false));
    let flag = Arc::clone(&cancel);
    let part = Nsga2::new(p, cfg.clone())
        .unwrap()
        .with_checkpoint(&path)
        .with_cancel_flag(Arc::clone(&cancel))
        .with_observer(move |r: &GenerationReport<'_>| {
            if r.generation == stop_after {
                flag.store(true, Ordering::SeqCst);
            }
        })
        .run()
        .unwrap();
    assert_eq!(part.termination, Termination::Cancelled);
    assert_eq!(part.state.generation, stop_after);

    // a fresh process would do exactly this: new runner, resume from the file
    let mut seen = Vec::new();
    let resumed = Nsga2::new(p, cfg.clone())
        .unwrap()
        .with_checkpoint(&path)
        .with_observer(|r: &GenerationReport<'_>| seen.push(r.generation))
        .resume(&path)
        .unwrap();
    assert_eq!(seen.first(), Some(&(stop_after + 1)));
    assert_eq!(resumed.termination, Termination::MaxGenerations);
    assert_same_state(&full.state, &resumed.state);
    assert_eq!(bits(&full.front), bits(&resumed.front));
    std::fs::remove_file(&path).unwrap();
}

#[test]
fn resume_equals_uninterrupted() {
    resume_matches(&Zdt1::new(30), config(11, 60), 23, "zdt1.json");
}

#[test]
fn resume_equals_uninterrupted_constrained() {
    let cfg = Nsga2Config {
        hv_reference: Some(vec![0.0, 80.0]),
        ..config(5, 50)
    };
    resume_matches(&Osy, cfg, 1, "osy.json");
}

#[test]
fn resume_refuses_other_problem_or_config() {
    let path = tmp("refuse.json");
    let p = Zdt1::new(30);
    Nsga2::new(&p, config(1, 3))
        .unwrap()
        .with_checkpoint(&path)
        .run()
        .unwrap();
    let other = Zdt1::new(10);
    let e = Nsga2::new(&other, config(1, 5)).unwrap().resume(&path);
    assert!(matches!(e, Err(OptimError::Checkpoint(_))), "{e:?}");
    let e = Nsga2::new(&p, config(2, 5)).unwrap().resume(&path);
    assert!(matches!(e, Err(OptimError::Checkpoint(_))), "{e:?}");
    // more generations is fine
    let r = Nsga2::new(&p, config(1, 5)).unwrap().resume(&path).unwrap();
    assert_eq!(r.state.generation, 5);
    std::fs::remove_file(&path).unwrap();
}

#[test]
fn checkpoint_is_json_with_the_documented_fields() {
    let path = tmp("fields.json");
    Nsga2::new(
        &Osy,
        Nsga2Config {
            hv_reference: Some(vec![0.0, 80.0]),
            ..config(1, 2)
        },
    )
    .unwrap()
    .with_checkpoint(&path)
    .run()
    .unwrap();
    let v: serde_json::Value = serde_json::from_slice(&std::fs::read(&path).unwrap()).unwrap();
    assert_eq!(v["format"], "optim-nsga2-checkpoint");
    assert_eq!(v["version"], 1);
    assert_eq!(v["state"]["generation"], 2);
    assert_eq!(v["state"]["evaluations"], 120);
    assert_eq!(v["problem"]["n_constr"], 6);
    let ind = &v["state"]["population"][0];
    for k in ["x", "f", "g", "cv", "rank", "crowding"] {
        assert!(!ind[k].is_null(), "{k}");
    }
    assert!(v["state"]["rng"].is_object());
    assert_eq!(v["state"]["hv_history"].as_array().unwrap().len(), 2);
    std::fs::remove_file(&path).unwrap();
}
