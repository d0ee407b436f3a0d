//! One controller doStep for three joints through the C ABI, the set of the 12 inputs and the
//! get of the 3 torques included (target <= 1 us), beside the same sample called directly.
#![allow(unsafe_code)]

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use it2_fuzzy::controller::{ControllerInputs, SampledController};
use it2flc_controller::fmi2_abi::*;
use it2flc_controller::vars::Vr;

fn abi_step(c: &mut Criterion) {
    let inst = fmi2_export::testing::initialized_co_simulation::<it2flc_controller::Controller>();
    let inputs_vr: Vec<u32> = (Vr::QRef1 as u32..=Vr::Qd3 as u32).collect();
    let tau_vr = [Vr::Tau1 as u32, Vr::Tau2 as u32, Vr::Tau3 as u32];
    let mut k = 0u64;
    let h = 1e-3;
    c.bench_function(
        "controller doStep via C ABI (set 12 + doStep + get 3)",
        |b| {
            b.iter(|| {
                let s = (k as f64 * 1e-3).sin();
                let values = [
                    0.3,
                    0.31,
                    0.29,
                    0.1,
                    -0.1,
                    0.05,
                    0.3 + 0.01 * s,
                    0.3,
                    0.3,
                    0.0,
                    0.02 * s,
                    0.0,
                ];
                let mut tau = [0.0; 3];
                // SAFETY: arrays of the stated lengths; the instance is alive.
                unsafe {
                    fmi2SetReal(inst, inputs_vr.as_ptr(), 12, values.as_ptr());
                    fmi2DoStep(inst, k as f64 * h, h, 1);
                    fmi2GetReal(inst, tau_vr.as_ptr(), 3, tau.as_mut_ptr());
                }
                k += 1;
                black_box(tau)
            })
        },
    );
    // SAFETY: the instance is alive and not used afterwards.
    unsafe { fmi2_export::testing::free_component::<it2flc_controller::Controller>(inst) };

    let mut direct = SampledController::default();
    let mut j = 0u64;
    c.bench_function("controller sample, direct call", |b| {
        b.iter(|| {
            let s = (j as f64 * 1e-3).sin();
            let inputs = ControllerInputs {
                q_ref: [0.3, 0.31, 0.29],
                qd_ref: [0.1, -0.1, 0.05],
                q: [0.3 + 0.01 * s, 0.3, 0.3],
                qd: [0.0, 0.02 * s, 0.0],
            };
            j += 1;
            black_box(direct.sample(black_box(&inputs), h).unwrap().tau)
        })
    });
}

/// `fmi2Instantiate` + `fmi2FreeInstance` through the C ABI (the GUID check included).
fn abi_instantiate(c: &mut Criterion) {
    let log = fmi2_export::testing::LogRecorder::default();
    let callbacks = log.callbacks();
    let guid =
        std::ffi::CString::new(fmi2_export::xml::guid::<it2flc_controller::Controller>().as_str())
            .expect("a GUID has no NUL");
    c.bench_function(
        "controller fmi2Instantiate + fmi2FreeInstance via C ABI",
        |b| {
            b.iter(|| {
                // SAFETY: every pointer is valid for the call; the instance is freed right away.
                unsafe {
                    let inst = fmi2Instantiate(
                        c"bench".as_ptr(),
                        1,
                        guid.as_ptr(),
                        std::ptr::null(),
                        &callbacks,
                        0,
                        0,
                    );
                    assert!(!inst.is_null());
                    fmi2FreeInstance(black_box(inst));
                }
            })
        },
    );
}

criterion_group!(benches, abi_step, abi_instantiate);
criterion_main!(benches);
