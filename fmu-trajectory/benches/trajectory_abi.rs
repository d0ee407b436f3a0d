//! One 4 s run of the reference (4,000 steps of 1 ms) through the C ABI, as a master drives it
//! in a tuning: fmi2Reset, set up, initialize, then doStep + get of the 6 joint outputs per
//! step; beside the same 4,001 samples computed by direct calls. After the first run the FMU
//! serves the samples from its memo, which is what a tuning sees.
#![allow(unsafe_code)]

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use delta::{Kinematics, PaperTrajectory, RobotParams};
use delta_trajectory::DeltaTrajectory;
use delta_trajectory::fmi2_abi::*;
use delta_trajectory::vars::Vr;
use fmi2_export::types::*;

const STEPS: usize = 4000;
const H: f64 = 1e-3;

fn trajectory_run(c: &mut Criterion) {
    let inst = fmi2_export::testing::initialized_co_simulation::<DeltaTrajectory>();
    let out_vr = [
        Vr::QRef1 as u32,
        Vr::QRef2 as u32,
        Vr::QRef3 as u32,
        Vr::QdRef1 as u32,
        Vr::QdRef2 as u32,
        Vr::QdRef3 as u32,
    ];
    let mut x = [0.0; 6];
    c.bench_function(
        "trajectory 4 s run via C ABI (reset, init, 4000 x doStep + get 6)",
        |b| {
            b.iter(|| {
                // SAFETY: arrays of the stated lengths; the instance is alive.
                unsafe {
                    assert_eq!(fmi2Reset(inst), Fmi2Status::Ok);
                    assert_eq!(
                        fmi2SetupExperiment(inst, 0, 0.0, 0.0, 1, 4.0),
                        Fmi2Status::Ok
                    );
                    assert_eq!(fmi2EnterInitializationMode(inst), Fmi2Status::Ok);
                    assert_eq!(fmi2ExitInitializationMode(inst), Fmi2Status::Ok);
                    for k in 0..STEPS {
                        let s = fmi2DoStep(inst, k as f64 * H, H, 1);
                        fmi2GetReal(inst, out_vr.as_ptr(), 6, x.as_mut_ptr());
                        assert_eq!(s, Fmi2Status::Ok);
                    }
                }
                black_box(x)
            })
        },
    );
    // SAFETY: the instance is alive and not used afterwards.
    unsafe { fmi2_export::testing::free_component::<DeltaTrajectory>(inst) };

    let kinematics = Kinematics::new(&RobotParams::default().geometry);
    let trajectory = PaperTrajectory::default();
    c.bench_function("trajectory 4 s run, direct calls (4001 samples)", |b| {
        b.iter(|| {
            let mut sum = 0.0;
            for k in 0..=STEPS {
                let r = trajectory
                    .joint_reference(&kinematics, k as f64 * H)
                    .unwrap();
                sum += r.q.x + r.qd.x;
            }
            black_box(sum)
        })
    });
}

criterion_group!(benches, trajectory_run);
criterion_main!(benches);
