//! Criterion benchmarks of the simulation core: one forward-dynamics evaluation, one
//! Model Exchange derivatives evaluation and one 1 ms `do_step` at the default `h_max`.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use delta::{Dynamics, Kinematics, PaperTrajectory, Plant, PlantState};

fn bench(c: &mut Criterion) {
    let kin = Kinematics::default();
    let r = PaperTrajectory::default()
        .joint_reference(&kin, 1.3)
        .expect("trajectory point is regular");
    let dynamics = Dynamics::default();
    let tau = dynamics
        .inverse_dynamics(&r.q, &r.qd, &r.qdd)
        .expect("regular state");
    let state = PlantState {
        q: [r.q.x, r.q.y, r.q.z],
        qd: [r.qd.x, r.qd.y, r.qd.z],
    };
    let tau_a = [tau.x, tau.y, tau.z];

    c.bench_function("forward_dynamics", |b| {
        b.iter(|| {
            dynamics
                .forward_dynamics(black_box(&r.q), black_box(&r.qd), black_box(&tau))
                .expect("regular state")
        })
    });

    let plant = Plant {
        state,
        ..Plant::default()
    };
    c.bench_function("derivatives", |b| {
        b.iter(|| {
            plant
                .derivatives(black_box(&state), black_box(tau_a))
                .expect("regular state")
        })
    });

    c.bench_function("do_step_1ms_default_h_max", |b| {
        let mut p = plant.clone();
        b.iter(|| {
            // Restart from the same state each time so the benchmark stays in the workspace.
            p.state = state;
            p.do_step(black_box(tau_a), 1e-3).expect("regular state");
            black_box(p.state)
        })
    });

    c.bench_function("joint_reference", |b| {
        let tr = PaperTrajectory::default();
        b.iter(|| tr.joint_reference(&kin, black_box(1.3)).expect("regular"))
    });

    c.bench_function("forward_kinematics", |b| {
        b.iter(|| kin.forward(black_box(&r.q)).expect("regular"))
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
