//! Ask/tell through checkpoint files (a state saved and reloaded between every ask and tell,
//! evaluations done outside the runner) ends bit for bit where `Nsga2::run` does; the caller's
//! `extra` value is stored with every checkpoint.

use std::sync::Mutex;

use optim::nsga2::{Checkpoint, Nsga2, Nsga2Config, Termination};
use optim::problems::Osy;
use optim::{Individual, Problem};

fn bits(pop: &[Individual]) -> Vec<Vec<u64>> {
    pop.iter()
        .map(|i| {
            i.x.iter()
                .chain(&i.f)
                .chain(&i.g)
                .chain([&i.cv, &i.crowding])
                .map(|v| v.to_bits())
                .collect()
        })
        .collect()
}

fn config() -> Nsga2Config {
    Nsga2Config {
        pop_size: 24,
        n_gen: 7,
        seed: 5,
        hv_reference: Some(vec![0.0, 80.0]),
        ..Default::default()
    }
}

#[test]
fn ask_tell_over_saved_states_equals_run() {
    let problem = Osy;
    let direct = Nsga2::new(&problem, config()).unwrap().run().unwrap();
    let dir = std::env::temp_dir().join(format!("optim-asktell-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("state.json");
    let nsga = Nsga2::new(&problem, config()).unwrap();
    nsga.checkpoint_of(&nsga.initial_state(), None)
        .save(&path)
        .unwrap();
    loop {
        let c = Checkpoint::load(&path).unwrap();
        nsga.check_checkpoint(&c, &path).unwrap();
        let mut state = c.state;
        if state.generation == config().n_gen {
            let r = nsga.result(state, Termination::MaxGenerations);
            assert_eq!(bits(&r.front), bits(&direct.front));
            assert_eq!(r.state.rng, direct.state.rng);
            assert_eq!(r.state.evaluations, direct.state.evaluations);
            assert_eq!(r.state.hv_history, direct.state.hv_history);
            break;
        }
        let xs = nsga.ask(&mut state);
        // Evaluated "elsewhere", in reverse order, then put back in the asked order.
        let mut evals: Vec<_> = xs.iter().rev().map(|x| problem.evaluate(x)).collect();
        evals.reverse();
        nsga.tell_evaluations(&mut state, xs, evals);
        nsga.checkpoint_of(&state, None).save(&path).unwrap();
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn checkpoint_extra_is_stored_with_every_generation() {
    let problem = Osy;
    let dir = std::env::temp_dir().join(format!("optim-extra-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("run.json");
    let calls = Mutex::new(0u32);
    Nsga2::new(&problem, config())
        .unwrap()
        .with_checkpoint(&path)
        .with_checkpoint_extra(|| {
            let mut n = calls.lock().unwrap();
            *n += 1;
            serde_json::json!({ "calls": *n })
        })
        .run()
        .unwrap();
    let c = Checkpoint::load(&path).unwrap();
    assert_eq!(c.extra, Some(serde_json::json!({ "calls": 7 })));
    // Without an extra the field is absent (checkpoints as before).
    Nsga2::new(&problem, config())
        .unwrap()
        .with_checkpoint(&path)
        .run()
        .unwrap();
    let text = std::fs::read_to_string(&path).unwrap();
    assert!(!text.contains("\"extra\""));
    std::fs::remove_dir_all(&dir).unwrap();
}
