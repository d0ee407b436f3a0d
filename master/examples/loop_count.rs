//! Runs the paper's closed loop N times, through the FMUs (`fmi`) or by direct library calls
//! (`direct`), as a tuning evaluation scores it (`evaluate`: through the FMUs, the objectives'
//! columns only; `evaluate-stop` with the paper's early stop), or the trajectory's samples
//! alone (`trajectory`, `trajectory-joint`), for instruction counts under callgrind:
//! `valgrind --tool=callgrind target/release/examples/loop_count fmi 3 target/fmu`.

use std::sync::Arc;

use cosim::runner::{Runner, StepControl, System};
use master::direct::DirectLoop;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let which = args.next().unwrap_or_else(|| "fmi".into());
    let n: usize = args.next().unwrap_or_else(|| "1".into()).parse()?;
    let dir = args.next().unwrap_or_else(|| "target/fmu".into());
    match which.as_str() {
        "fmi" => {
            let system = Arc::new(System::new(master::paper_system::paper(dir.as_ref()))?);
            let mut runner = Runner::new(system)?;
            for _ in 0..n {
                let run = runner.run(&[], &mut |_, _| StepControl::Continue);
                if let Some(e) = run.error {
                    return Err(e.into());
                }
            }
        }
        // A tuning evaluation: the paper's objectives of the default gains (alpha 0.5, Ku 44),
        // as `master tune` scores a candidate, without the early stop (`evaluate`) or with the
        // paper's (`evaluate-stop`: the running ITAE checked per row; these gains never stop).
        "evaluate" | "evaluate-stop" => {
            let system = Arc::new(System::new(master::paper_system::paper(dir.as_ref()))?);
            let stop = (which == "evaluate-stop").then_some(master::paper::LIMITS[0]);
            let evaluator = master::experiments::evaluator::Evaluator::new(system, stop)?;
            let handles = master::experiments::ControllerHandles::new(&evaluator)?;
            let settings = handles.fuzzy(Some(0.5), 44.0, [10.2423, 0.2419, 0.3440, 0.7715]);
            for _ in 0..n {
                let outcome = evaluator.evaluate(&settings);
                if !outcome.complete {
                    return Err(format!("the evaluation failed: {:?}", outcome.failure).into());
                }
            }
        }
        "direct" => {
            let direct = DirectLoop::default();
            let reference = direct.reference()?;
            for _ in 0..n {
                let run = direct.run_with_reference(&reference);
                if !run.complete {
                    return Err("the direct loop failed".into());
                }
            }
        }
        // The trajectory FMU's work per sample, N times the 4001 samples: `trajectory` as it
        // computes it (`loop_reference`), `trajectory-joint` by `position` and
        // `joint_reference` (as it did before).
        "trajectory" | "trajectory-joint" => {
            let kin = delta::Kinematics::default();
            let traj = delta::PaperTrajectory::default();
            let mut sum = 0.0;
            for _ in 0..n {
                for t in traj.sample_times(1e-3) {
                    if which == "trajectory" {
                        let [x, q, qd] = traj.loop_reference(&kin, t)?;
                        sum += x.x + q.x + qd.x;
                    } else {
                        let x = traj.position(t);
                        let r = traj.joint_reference(&kin, t)?;
                        sum += x.x + r.q.x + r.qd.x;
                    }
                }
            }
            println!("{sum}");
        }
        other => {
            return Err(format!(
                "{other}: fmi, evaluate, evaluate-stop, direct, trajectory or trajectory-joint"
            )
            .into());
        }
    }
    Ok(())
}
