//! Instruction-count ABI measurement: N controller doSteps through the C ABI (set 12 + doStep +
//! get 3), or with a second argument N library samples. `scripts/abi_instructions.sh` runs it
//! under callgrind with N = 0 and N = 20000: instructions per step, repeatable on a noisy machine.
#![allow(unsafe_code)]
use it2_fuzzy::controller::{ControllerInputs, SampledController};
use it2flc_controller::fmi2_abi::*;
use it2flc_controller::vars::Vr;
fn main() {
    let n: u64 = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(0);
    let direct = std::env::args().nth(2).is_some();
    let h = 1e-3;
    let values = |k: u64| {
        let s = (k as f64 * 1e-3).sin();
        [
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
        ]
    };
    let mut sum = 0.0;
    if direct {
        let mut c = SampledController::default();
        for k in 0..n {
            let v = values(k);
            let i = ControllerInputs {
                q_ref: [v[0], v[1], v[2]],
                qd_ref: [v[3], v[4], v[5]],
                q: [v[6], v[7], v[8]],
                qd: [v[9], v[10], v[11]],
            };
            sum += c.sample(&i, h).unwrap().tau[0];
        }
    } else {
        let inst =
            fmi2_export::testing::initialized_co_simulation::<it2flc_controller::Controller>();
        let inputs_vr: Vec<u32> = (Vr::QRef1 as u32..=Vr::Qd3 as u32).collect();
        let tau_vr = [Vr::Tau1 as u32, Vr::Tau2 as u32, Vr::Tau3 as u32];
        for k in 0..n {
            let v = values(k);
            let mut tau = [0.0; 3];
            // SAFETY: arrays of the stated lengths; the instance is alive.
            // SAFETY: arrays of the stated lengths; the instance is alive.
            unsafe {
                fmi2SetReal(inst, inputs_vr.as_ptr(), 12, v.as_ptr());
                fmi2DoStep(inst, k as f64 * h, h, 1);
                fmi2GetReal(inst, tau_vr.as_ptr(), 3, tau.as_mut_ptr());
            }
            sum += tau[0];
        }
    }
    println!("{sum}");
}
