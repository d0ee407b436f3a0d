//! The paper's 2-input, 4-rule IT2 fuzzy PD core (docs/model.md 1.2-1.5) and its type-1
//! counterpart.
//!
//! Inputs `E`, `Ed` (normalised, clamped to `[-1, 1]`), each with the IT2 sets N and P of
//! blurring degree `alpha`; rules (docs/model.md 1.4)
//!
//! | rule | E | Ed | U  |
//! |------|---|----|----|
//! | R1   | N | N  | Y1 |
//! | R2   | P | N  | Y2 |
//! | R3   | N | P  | Y3 |
//! | R4   | P | P  | Y4 |
//!
//! firing intervals by the t-norm (Eq. 11), centre-of-sets type reduction with the
//! consequent centroid intervals (Eq. 12-14, centroids precomputed at construction) and the
//! crisp output `U = (yl + yr) / 2` (Eq. 15).

use serde::{Deserialize, Serialize};

use crate::centroid::{CentroidError, centroid};
use crate::interval::Interval;
use crate::reduce::{TypeReducer, reduce_ordered, sort_orders};
use crate::rules::TNorm;
use crate::sets::{DEFAULT_CENTRES, It2Set, SetError, paper_negative, paper_output_set, ramp};

/// Antecedent term of the paper's rule base.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Term {
    /// N ("E-1"), negative.
    N,
    /// P ("E1"), positive.
    P,
}

/// The rule base of docs/model.md 1.4: `(term of E, term of Ed, consequent index 0..4 for Y1..Y4)`.
pub const RULES: [(Term, Term, usize); 4] = [
    (Term::N, Term::N, 0),
    (Term::P, Term::N, 1),
    (Term::N, Term::P, 2),
    (Term::P, Term::P, 3),
];

/// Configuration of the paper's IT2 fuzzy PD core.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct FlcConfig {
    /// Blurring degree `alpha` in `[0, 1]` of the antecedent sets (0: type-1 antecedents).
    pub alpha: f64,
    /// Centres `c_1..c_4` of the consequent sets Y1..Y4 (any finite values, any order, ties ok).
    pub centres: [f64; 4],
    /// Type reducer (Eq. 12-14).
    pub reducer: TypeReducer,
    /// t-norm of the firing intervals (Eq. 11).
    pub tnorm: TNorm,
}

impl Default for FlcConfig {
    /// `alpha = 0.5`, centres `(-1, -1/3, 1/3, 1)`, KM, product.
    fn default() -> Self {
        Self {
            alpha: 0.5,
            centres: DEFAULT_CENTRES,
            reducer: TypeReducer::KarnikMendel,
            tnorm: TNorm::Product,
        }
    }
}

/// Why a fuzzy core could not be built.
#[derive(Clone, Debug, PartialEq)]
pub enum FlcError {
    /// Blurring degree outside `[0, 1]` or not finite.
    Alpha(f64),
    /// Centre `index` (0-based) is not finite.
    Centre {
        /// 0-based index.
        index: usize,
        /// The value.
        value: f64,
    },
    /// The centroid of the consequent set around centre `index` (0-based) could not be
    /// computed (a centre so large that the set degenerates in floating point).
    Centroid {
        /// 0-based index.
        index: usize,
        /// Cause.
        error: CentroidError,
    },
}

impl core::fmt::Display for FlcError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            Self::Alpha(a) => write!(f, "blurring degree alpha = {a:?} is outside [0, 1]"),
            Self::Centre { index, value } => {
                write!(f, "centre c_{} = {value:?} is not finite", index + 1)
            }
            Self::Centroid { index, error } => {
                write!(
                    f,
                    "consequent set Y{} around c_{}: {error}",
                    index + 1,
                    index + 1
                )
            }
        }
    }
}

impl std::error::Error for FlcError {}

/// The paper's IT2 fuzzy PD core `U = FLC(E, Ed)`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct It2Flc {
    config: FlcConfig,
    negative: It2Set,
    centroids: [Interval; 4],
    by_left: [u32; 4],
    by_right: [u32; 4],
}

impl It2Flc {
    /// Build the core: antecedent sets from `alpha`, consequent centroid intervals by the KM
    /// centroid of each output set (computed once).
    pub fn new(config: FlcConfig) -> Result<Self, FlcError> {
        let negative = paper_negative(config.alpha).map_err(|e| match e {
            SetError::BlurringDegree(a) => FlcError::Alpha(a),
            _ => FlcError::Alpha(config.alpha),
        })?;
        let mut centroids = [Interval::default(); 4];
        for (index, (&c, y)) in config.centres.iter().zip(centroids.iter_mut()).enumerate() {
            if !c.is_finite() {
                return Err(FlcError::Centre { index, value: c });
            }
            *y = centroid(&paper_output_set(c))
                .map_err(|error| FlcError::Centroid { index, error })?;
        }
        let mut by_left = [0u32; 4];
        let mut by_right = [0u32; 4];
        sort_orders(&centroids, &mut by_left, &mut by_right);
        Ok(Self {
            config,
            negative,
            centroids,
            by_left,
            by_right,
        })
    }

    /// The configuration.
    #[must_use]
    pub fn config(&self) -> &FlcConfig {
        &self.config
    }

    /// The antecedent IT2 sets `(N, P)`, `P(x) = N(-x)`.
    #[must_use]
    pub fn antecedents(&self) -> (It2Set, It2Set) {
        (self.negative, self.negative.mirrored())
    }

    /// Consequent centroid intervals `[yl_k, yr_k]` of Y1..Y4 (`[c_k - d, c_k + d]`).
    #[must_use]
    pub fn consequent_centroids(&self) -> [Interval; 4] {
        self.centroids
    }

    /// Membership intervals `(N(x), P(x))`; `x` is clamped to `[-1, 1]`.
    #[inline]
    #[must_use]
    pub fn memberships(&self, x: f64) -> (Interval, Interval) {
        let x = x.clamp(-1.0, 1.0);
        (self.negative.membership(x), self.negative.membership(-x))
    }

    /// Firing intervals of R1..R4 (Eq. 11) at `(E, Ed)` (clamped to `[-1, 1]`).
    #[inline]
    #[must_use]
    pub fn firing(&self, e: f64, ed: f64) -> [Interval; 4] {
        let (ne, pe) = self.memberships(e);
        let (nd, pd) = self.memberships(ed);
        let t = self.config.tnorm;
        [
            t.firing2(ne, nd),
            t.firing2(pe, nd),
            t.firing2(ne, pd),
            t.firing2(pe, pd),
        ]
    }

    /// Type-reduced interval `[yl, yr]` (Eq. 12-14) at `(E, Ed)`; `[U, U]` for Nie-Tan.
    ///
    /// For inputs in `[-1, 1]` the upper firing sum is at least 1/2 (every point has upper
    /// grade >= 1/2 in N or P), so the reduction is always defined. A NaN input gives NaN.
    #[inline]
    #[must_use]
    pub fn type_reduced(&self, e: f64, ed: f64) -> Interval {
        let f = self.firing(e, ed);
        reduce_ordered(
            self.config.reducer,
            &self.centroids,
            &f,
            &self.by_left,
            &self.by_right,
        )
    }

    /// Crisp output `U = (yl + yr) / 2` (Eq. 15), in `[min c, max c]`. Inputs are clamped to
    /// `[-1, 1]`; a NaN input gives NaN (the [`crate::controller`] rejects non-finite inputs).
    #[inline]
    #[must_use]
    pub fn output(&self, e: f64, ed: f64) -> f64 {
        self.type_reduced(e, ed).mid()
    }
}

/// The type-1 counterpart of [`It2Flc`]: `N(x) = ramp(x; -1, 1)`, `P(x) = N(-x)`, type-1
/// consequents with centroids `c_k`, weighted average `U = sum f_n c_n / sum f_n`.
/// `It2Flc` with `alpha = 0` gives the same output.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Type1Flc {
    /// Centres `c_1..c_4`.
    pub centres: [f64; 4],
    /// t-norm.
    pub tnorm: TNorm,
}

impl Default for Type1Flc {
    fn default() -> Self {
        Self {
            centres: DEFAULT_CENTRES,
            tnorm: TNorm::Product,
        }
    }
}

impl Type1Flc {
    /// Firing strengths of R1..R4 at `(E, Ed)` (clamped to `[-1, 1]`).
    #[must_use]
    pub fn firing(&self, e: f64, ed: f64) -> [f64; 4] {
        let mf = |x: f64| {
            let x = x.clamp(-1.0, 1.0);
            (ramp(x, -1.0, 1.0), ramp(-x, -1.0, 1.0))
        };
        let (ne, pe) = mf(e);
        let (nd, pd) = mf(ed);
        let t = self.tnorm;
        [
            t.apply(ne, nd),
            t.apply(pe, nd),
            t.apply(ne, pd),
            t.apply(pe, pd),
        ]
    }

    /// Crisp output `sum f_n c_n / sum f_n`.
    #[must_use]
    pub fn output(&self, e: f64, ed: f64) -> f64 {
        let f = self.firing(e, ed);
        let num: f64 = f.iter().zip(&self.centres).map(|(f, c)| f * c).sum();
        let den: f64 = f.iter().sum();
        num / den
    }
}
