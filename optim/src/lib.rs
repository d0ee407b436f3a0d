//! Optimisers for tuning the PID-type IT2 fuzzy controllers of Lu & Liu (2016) by
//! co-simulation: NSGA-II for the two-objective tuning, PSO for the PID baseline and a bounded
//! Brent search for the 1-D Ku sweep (docs/model.md sections 3.3, 3.4, 3.6). Pure Rust, no
//! `unsafe`, no FFI.
//!
//! # Pieces
//! * [`problem`]: the [`Problem`] trait (`n_var`, bounds, `n_obj`, `n_constr`,
//!   `evaluate(x) -> Evaluation { f, g }`, `g <= 0` feasible), sanitising of failed or
//!   non-finite evaluations into infeasible points, ordered parallel batch evaluation.
//! * [`nsga2`]: NSGA-II (Deb et al. 2002) with ask/tell, observers, a cancellation flag and
//!   atomic JSON checkpoints after every generation; [`dominance`] holds constraint domination
//!   (the only place), [`sorting`] non-dominated sorting and crowding, [`operators`] SBX,
//!   polynomial mutation and binary tournament as pure functions of an explicit RNG.
//! * [`hypervolume`]: exact 2-D and general-dimension hypervolume.
//! * [`pso`]: inertia-weight particle swarm; [`scalar`]: bounded Brent, also on a log scale.
//! * [`problems`]: ZDT1-3, DTLZ2, BNH, TNK, SRN, OSY, Sphere, Rosenbrock.
//!
//! # Determinism
//! All randomness comes from one seeded ChaCha8 generator drawn on the calling thread; batches
//! are evaluated in parallel on the current rayon pool and gathered in order. With a pure
//! `evaluate`, the same seed gives bit-identical results for any thread count, and resuming a
//! checkpoint gives bit-identical results to the uninterrupted run.
//!
//! ```
//! use optim::nsga2::{Nsga2, Nsga2Config};
//! use optim::problems::Zdt1;
//! let problem = Zdt1::new(30);
//! let config = Nsga2Config { pop_size: 40, n_gen: 30, hv_reference: Some(vec![1.1, 1.1]), ..Default::default() };
//! let result = Nsga2::new(&problem, config).unwrap().run().unwrap();
//! assert!(!result.front.is_empty());
//! assert!(result.state.hv_history.last().unwrap() > &0.0);
//! ```

#![forbid(unsafe_code)]
#![warn(missing_docs)]
// `!(x > 0.0)` is used on purpose: unlike `x <= 0.0` it is also true for NaN.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub mod checkpoint;
pub mod dominance;
pub mod error;
pub mod hypervolume;
pub mod nsga2;
pub mod operators;
pub mod problem;
pub mod problems;
pub mod pso;
pub mod rng;
pub mod scalar;
pub mod sorting;

pub use error::{OptimError, Result};
pub use nsga2::{Nsga2, Nsga2Config, Nsga2Result};
pub use problem::{Evaluation, Individual, Problem, Side};
