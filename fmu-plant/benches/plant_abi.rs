//! One 1 ms plant doStep through the FMI layer at the default h_max, the set of the 3 torques
//! and the get of the 6 states included (target <= 2 us), beside the direct `Plant::do_step`.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use delta::Plant;
use delta_robot::DeltaRobot;
use delta_robot::vars::Vr;
use fmi2_export::testing::InProcess;
use fmi2_export::types::Fmi2Status;

fn plant_step(c: &mut Criterion) {
    let mut fmu = InProcess::<DeltaRobot>::instantiate(true, false).unwrap();
    assert_eq!(fmu.initialize(), Fmi2Status::Ok);
    let tau_vr = [Vr::Tau1 as u32, Vr::Tau2 as u32, Vr::Tau3 as u32];
    let out_vr = [
        Vr::Q1 as u32,
        Vr::Q2 as u32,
        Vr::Q3 as u32,
        Vr::Qd1 as u32,
        Vr::Qd2 as u32,
        Vr::Qd3 as u32,
    ];
    // A gravity-compensating torque keeps the robot near its start for the whole benchmark.
    let plant = Plant::default();
    let q = delta::nalgebra::Vector3::from(plant.state.q);
    let zero = delta::nalgebra::Vector3::zeros();
    let g = plant.dynamics().inverse_dynamics(&q, &zero, &zero).unwrap();
    let hold = [g.x, g.y, g.z];
    let mut k = 0u64;
    let h = 1e-3;
    c.bench_function(
        "plant doStep 1 ms via FMI layer (set 3 + doStep + get 6)",
        |b| {
            b.iter(|| {
                let s = 0.05 * (k as f64 * 1e-3).sin();
                fmu.set_real(&tau_vr, &[hold[0] + s, hold[1] - s, hold[2]]);
                let st = fmu.do_step(k as f64 * h, h);
                k += 1;
                black_box((st, fmu.get_real(&out_vr)))
            })
        },
    );
    let mut direct = Plant::default();
    let mut j = 0u64;
    c.bench_function("plant do_step 1 ms, direct call", |b| {
        b.iter(|| {
            let s = 0.05 * (j as f64 * 1e-3).sin();
            j += 1;
            black_box(direct.do_step([hold[0] + s, hold[1] - s, hold[2]], h))
        })
    });
}

criterion_group!(benches, plant_step);
criterion_main!(benches);
