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
use crate::sets::{DEFAULT_CENTRES, It2Set, Mf, SetError, paper_negative, paper_output_set, ramp};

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
    switch_points: SwitchPoints,
}

/// What the unrolled four-rule type reducer needs, fixed at construction (docs/model.md 1.5):
/// the ramps of the set N of the blurring degree and the consequent centroids in the order of
/// each end point's switch-point search.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
struct SwitchPoints {
    /// `(a, b)` of `N_upper(x) = ramp(x; a, b)` and of `N_lower(x) = ramp(x; a, b)`.
    upper: (f64, f64),
    lower: (f64, f64),
    /// `yl_n` sorted ascending, and the rule of each.
    left: [f64; 4],
    left_rule: [usize; 4],
    /// `-yr_n` with `yr_n` sorted descending (the right end point as the left one of the
    /// mirrored problem `y -> -y`), and the rule of each.
    right: [f64; 4],
    right_rule: [usize; 4],
}

impl SwitchPoints {
    fn new(
        negative: &It2Set,
        centroids: &[Interval; 4],
        by_left: &[u32; 4],
        by_right: &[u32; 4],
    ) -> Self {
        // `paper_negative` makes both bounds left shoulders, `ramp(x; a, b)`
        let ends = |mf: &Mf| match *mf {
            Mf::LeftShoulder { a, b } => (a, b),
            _ => (f64::NAN, f64::NAN),
        };
        let mut sp = Self {
            upper: ends(&negative.upper),
            lower: ends(&negative.lower),
            left: [0.0; 4],
            left_rule: [0; 4],
            right: [0.0; 4],
            right_rule: [0; 4],
        };
        for i in 0..4 {
            let l = by_left[i] as usize;
            sp.left[i] = centroids[l].lo;
            sp.left_rule[i] = l;
            let r = by_right[3 - i] as usize;
            sp.right[i] = -centroids[r].hi;
            sp.right_rule[i] = r;
        }
        sp
    }

    /// `N(x) = [min(N_lower(x), N_upper(x)), N_upper(x)]` (docs/model.md 1.2), as
    /// [`It2Set::membership`] of the set N computes it.
    #[inline]
    fn negative(&self, x: f64) -> Interval {
        let u = ramp(x, self.upper.0, self.upper.1);
        let l = ramp(x, self.lower.0, self.lower.1);
        Interval::new(l.min(u), u)
    }
}

/// KM's left end point (Eq. 13) of the four rules, unrolled: the centres `y` sorted
/// ascending, the firing intervals `[fl, fu]` in that order. It is
/// [`crate::reduce`]'s `km_left` step for step (start from the midpoints of the firing
/// intervals, move the switch point L until it stays, keep the least value seen), so the
/// result has its bits; only the index indirection and the repeated weighted sums are gone:
/// the sums of the four switch points run in rule order from 0 as there, sharing the prefix
/// of upper firings, all computed once per call. With the centres sorted, KM's switch count
/// (moving L while the next centre is below the value) is the number of centres <= the
/// value.
#[inline]
fn km_left4(y: &[f64; 4], fl: &[f64; 4], fu: &[f64; 4]) -> f64 {
    // start: the midpoints of the firing intervals
    let w = [
        0.5 * (fl[0] + fu[0]),
        0.5 * (fl[1] + fu[1]),
        0.5 * (fl[2] + fu[2]),
        0.5 * (fl[3] + fu[3]),
    ];
    let num = 0.0 + w[0] * y[0] + w[1] * y[1] + w[2] * y[2] + w[3] * y[3];
    let den = 0.0 + w[0] + w[1] + w[2] + w[3];
    // the weighted sums of switch points L = 1..4 (rules below L at upper firing), each in
    // rule order from 0, sharing the prefix of upper firings
    let (u0, u1, u2) = (fu[0] * y[0], fu[1] * y[1], fu[2] * y[2]);
    let (l1, l2, l3) = (fl[1] * y[1], fl[2] * y[2], fl[3] * y[3]);
    let (n1, d1) = (0.0 + u0, 0.0 + fu[0]);
    let (n2, d2) = (n1 + u1, d1 + fu[1]);
    let (n3, d3) = (n2 + u2, d2 + fu[2]);
    let sums = [
        (0.0, 0.0),
        (n1 + l1 + l2 + l3, d1 + fl[1] + fl[2] + fl[3]),
        (n2 + l2 + l3, d2 + fl[2] + fl[3]),
        (n3 + l3, d3 + fl[3]),
        (n3 + fu[3] * y[3], d3 + fu[3]),
    ];
    // KM's switch count: the number of sorted centres <= v, at least 1; a NaN v keeps k
    let switch = |k: usize, v: f64| {
        if v.is_nan() {
            return k.max(1);
        }
        let count = usize::from(y[0] <= v)
            + usize::from(y[1] <= v)
            + usize::from(y[2] <= v)
            + usize::from(y[3] <= v);
        count.max(1)
    };
    let mut v = num / den;
    let mut best = v;
    let mut k = switch(0, v);
    for _ in 0..=5 {
        let (num, den) = sums[k];
        if !(den > 0.0) {
            return best;
        }
        let v_new = num / den;
        if v_new < best {
            best = v_new;
        }
        let k_new = switch(k, v_new);
        if k_new == k || !(v_new < v) {
            return best;
        }
        v = v_new;
        k = k_new;
    }
    best
}

impl It2Flc {
    /// Build the core: antecedent sets from `alpha`, consequent centroid intervals by the KM
    /// centroid of each output set (computed once).
    pub fn new(config: FlcConfig) -> Result<Self, FlcError> {
        Self::reusing(config, None)
    }

    /// [`It2Flc::new`], taking the consequent centroids of `previous` where its centres are
    /// bit for bit those of `config` (the centroid depends on the centre alone, docs/model.md
    /// 1.3), so a new blurring degree, reducer or t-norm costs no centroid.
    pub fn reusing(config: FlcConfig, previous: Option<&It2Flc>) -> Result<Self, FlcError> {
        let negative = paper_negative(config.alpha).map_err(|e| match e {
            SetError::BlurringDegree(a) => FlcError::Alpha(a),
            _ => FlcError::Alpha(config.alpha),
        })?;
        let mut centroids = [Interval::default(); 4];
        for (index, (&c, y)) in config.centres.iter().zip(centroids.iter_mut()).enumerate() {
            if !c.is_finite() {
                return Err(FlcError::Centre { index, value: c });
            }
            let known = previous.and_then(|p| {
                (p.config.centres[index].to_bits() == c.to_bits()).then_some(p.centroids[index])
            });
            *y = match known {
                Some(y) => y,
                None => centroid(&paper_output_set(c))
                    .map_err(|error| FlcError::Centroid { index, error })?,
            };
        }
        let mut by_left = [0u32; 4];
        let mut by_right = [0u32; 4];
        sort_orders(&centroids, &mut by_left, &mut by_right);
        let switch_points = SwitchPoints::new(&negative, &centroids, &by_left, &by_right);
        Ok(Self {
            config,
            negative,
            centroids,
            by_left,
            by_right,
            switch_points,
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
    /// The Karnik-Mendel reducer runs unrolled for the four rules (docs/model.md 1.5), bit for
    /// bit the general KM of [`crate::reduce`] (checked against
    /// [`It2Flc::type_reduced_iterative`] in the tests).
    #[inline]
    #[must_use]
    pub fn type_reduced(&self, e: f64, ed: f64) -> Interval {
        if self.config.reducer != TypeReducer::KarnikMendel {
            return self.type_reduced_iterative(e, ed);
        }
        let sp = &self.switch_points;
        let x = e.clamp(-1.0, 1.0);
        let v = ed.clamp(-1.0, 1.0);
        let (ne, pe) = (sp.negative(x), sp.negative(-x));
        let (nd, pd) = (sp.negative(v), sp.negative(-v));
        let t = self.config.tnorm;
        // R1..R4 (docs/model.md 1.4), Eq. 11
        let f = [
            t.firing2(ne, nd),
            t.firing2(pe, nd),
            t.firing2(ne, pd),
            t.firing2(pe, pd),
        ];
        let gather = |rules: &[usize; 4]| {
            let mut fl = [0.0; 4];
            let mut fu = [0.0; 4];
            for (i, &r) in rules.iter().enumerate() {
                fl[i] = f[r].lo;
                fu[i] = f[r].hi;
            }
            (fl, fu)
        };
        let (fl, fu) = gather(&sp.left_rule);
        let yl = km_left4(&sp.left, &fl, &fu);
        let (fl, fu) = gather(&sp.right_rule);
        let yr = -km_left4(&sp.right, &fl, &fu);
        Interval::new(yl, yr)
    }

    /// [`It2Flc::type_reduced`] by the iterative type reducer of the configuration (the
    /// straightforward form through the general reducers, kept as the reference of the unrolled
    /// one).
    #[inline]
    #[must_use]
    pub fn type_reduced_iterative(&self, e: f64, ed: f64) -> Interval {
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
