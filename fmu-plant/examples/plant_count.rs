//! Instruction-count ABI measurement: N plant 1 ms doSteps through the C ABI (set 3 + doStep +
//! get 6) with a bounded torque law. `scripts/abi_instructions.sh` runs it under callgrind with
//! N = 0 and N = 20000: instructions per step, repeatable on a noisy machine.
#![allow(unsafe_code)]
use delta_robot::fmi2_abi::*;
use delta_robot::vars::Vr;
fn main() {
    let n: u64 = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(0);
    let h = 1e-3;
    let q0 = delta::DEFAULT_Q0;
    let inst = fmi2_export::testing::initialized_co_simulation::<delta_robot::DeltaRobot>();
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
    for k in 0..n {
        let s = 0.05 * (k as f64 * 1e-3).sin();
        let tau: [f64; 3] = std::array::from_fn(|i| {
            5.0 + 200.0 * (q0 - x[i]) - 20.0 * x[3 + i] + if i == 0 { s } else { -s }
        });
        // SAFETY: arrays of the stated lengths; the instance is alive.
        unsafe {
            fmi2SetReal(inst, tau_vr.as_ptr(), 3, tau.as_ptr());
            assert_eq!(fmi2DoStep(inst, k as f64 * h, h, 1) as i32, 0);
            fmi2GetReal(inst, out_vr.as_ptr(), 6, x.as_mut_ptr());
        }
    }
    println!("{x:?}");
}
