//! Standard test problems: ZDT1-3 (Zitzler, Deb & Thiele 2000), DTLZ2 (Deb, Thiele, Laumanns &
//! Zitzler 2002), the constrained BNH, SRN, TNK and OSY as listed in Deb et al. 2002 (Table V),
//! and the scalar Sphere and Rosenbrock for [`crate::pso`].
//!
//! The constraints are the paper's inequalities rewritten as `g <= 0`, without scaling (pymoo
//! divides some by constants; the feasible sets are identical).

mod constrained;
mod scalar;
mod unconstrained;

pub use constrained::{Bnh, Osy, Srn, Tnk};
pub use scalar::{Rosenbrock, Sphere};
pub use unconstrained::{Dtlz2, Zdt1, Zdt2, Zdt3};

use crate::problem::Problem;

/// Names accepted by [`by_name`].
pub const NAMES: [&str; 8] = ["zdt1", "zdt2", "zdt3", "dtlz2", "bnh", "tnk", "srn", "osy"];

/// A standard problem by name, in the size used in Deb et al. 2002 (ZDT: 30 variables; DTLZ2
/// with 2 objectives: 11 variables).
pub fn by_name(name: &str) -> Option<Box<dyn Problem>> {
    Some(match name {
        "zdt1" => Box::new(Zdt1::new(30)),
        "zdt2" => Box::new(Zdt2::new(30)),
        "zdt3" => Box::new(Zdt3::new(30)),
        "dtlz2" => Box::new(Dtlz2::new(11)),
        "bnh" => Box::new(Bnh),
        "tnk" => Box::new(Tnk),
        "srn" => Box::new(Srn),
        "osy" => Box::new(Osy),
        _ => return None,
    })
}

/// The hypervolume reference point used for each standard problem in this crate's tests and
/// in `moo-bench` (and in `bench/pymoo_reference_hv.py`): a little beyond the nadir of the true
/// front for ZDT/DTLZ/TNK, the front's extent for the others.
pub fn reference_point(name: &str) -> Option<[f64; 2]> {
    Some(match name {
        "zdt1" | "zdt2" | "zdt3" | "dtlz2" => [1.1, 1.1],
        "bnh" => [140.0, 50.0],
        "tnk" => [1.2, 1.2],
        "srn" => [250.0, 0.0],
        "osy" => [0.0, 80.0],
        _ => return None,
    })
}
