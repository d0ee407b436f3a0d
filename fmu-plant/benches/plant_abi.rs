//! One 1 ms plant doStep through the C ABI at the default h_max, the set of the 3 torques and
//! the get of the 6 states included (target <= 2 us), beside the direct `Plant::do_step`.
//! The torque is gravity compensation at the start plus a PD law on the state read back, so
//! the robot stays near its start for any number of iterations (every step must succeed: the
//! benchmark asserts it).
#![allow(unsafe_code)]

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use delta::Plant;
use delta::nalgebra::Vector3;
use delta_robot::DeltaRobot;
use delta_robot::fmi2_abi::*;
use delta_robot::vars::Vr;
use fmi2_export::types::*;

fn law(hold: &[f64; 3], q0: f64, x: &[f64; 6], k: u64) -> [f64; 3] {
    let s = 0.05 * (k as f64 * 1e-3).sin();
    std::array::from_fn(|i| {
        hold[i] + 200.0 * (q0 - x[i]) - 20.0 * x[3 + i] + if i == 0 { s } else { -s }
    })
}

fn plant_step(c: &mut Criterion) {
    let plant = Plant::default();
    let q = Vector3::from(plant.state.q);
    let zero = Vector3::zeros();
    let g = plant.dynamics().inverse_dynamics(&q, &zero, &zero).unwrap();
    let hold = [g.x, g.y, g.z];
    let q0 = delta::DEFAULT_Q0;
    let h = 1e-3;

    let inst = fmi2_export::testing::initialized_co_simulation::<DeltaRobot>();
    let tau_vr = [Vr::Tau1 as u32, Vr::Tau2 as u32, Vr::Tau3 as u32];
    let out_vr = [
        Vr::Q1 as u32,
        Vr::Q2 as u32,
        Vr::Q3 as u32,
        Vr::Qd1 as u32,
        Vr::Qd2 as u32,
        Vr::Qd3 as u32,
    ];
    let mut x = [q0, q0, q0, 0.0, 0.0, 0.0];
    let mut k = 0u64;
    c.bench_function(
        "plant doStep 1 ms via C ABI (set 3 + doStep + get 6)",
        |b| {
            b.iter(|| {
                let tau = law(&hold, q0, &x, k);
                // SAFETY: arrays of the stated lengths; the instance is alive.
                let status = unsafe {
                    fmi2SetReal(inst, tau_vr.as_ptr(), 3, tau.as_ptr());
                    let s = fmi2DoStep(inst, k as f64 * h, h, 1);
                    fmi2GetReal(inst, out_vr.as_ptr(), 6, x.as_mut_ptr());
                    s
                };
                assert_eq!(status, Fmi2Status::Ok);
                k += 1;
                black_box(x)
            })
        },
    );
    // SAFETY: the instance is alive and not used afterwards.
    unsafe { fmi2_export::testing::free_component::<DeltaRobot>(inst) };

    let mut direct = Plant::default();
    let mut j = 0u64;
    c.bench_function("plant do_step 1 ms, direct call", |b| {
        b.iter(|| {
            let x = direct.state.to_array();
            let tau = law(&hold, q0, &x, j);
            j += 1;
            direct.do_step(tau, h).unwrap();
            black_box(direct.state)
        })
    });
}

criterion_group!(benches, plant_step);
criterion_main!(benches);
