//! Rules, t-norms and firing intervals (Eq. 11), and a general IT2 fuzzy logic system.
//!
//! Rule `n`: IF `x_1` is `A_1^n` and ... and `x_I` is `A_I^n` THEN `y` is `B^n`. Its firing
//! interval is `[f_lower_n, f_upper_n] = [T_i lower_{A_i^n}(x_i), T_i upper_{A_i^n}(x_i)]`
//! (Eq. 11) for a t-norm `T`, the product by default (the paper's choice) or the minimum.

use serde::{Deserialize, Serialize};

use crate::centroid::{CentroidError, centroid};
use crate::interval::Interval;
use crate::reduce::{Consequents, ReduceError, TypeReducer};
use crate::sets::{It2Set, SetError};

/// The t-norm combining antecedent memberships into a firing interval (Eq. 11).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
pub enum TNorm {
    /// Algebraic product `a * b` (the paper's choice, default).
    #[default]
    Product,
    /// Minimum `min(a, b)`.
    Minimum,
}

impl TNorm {
    /// `T(a, b)`.
    #[inline]
    #[must_use]
    pub fn apply(self, a: f64, b: f64) -> f64 {
        match self {
            Self::Product => a * b,
            Self::Minimum => a.min(b),
        }
    }

    /// Firing interval of two antecedent membership intervals:
    /// `[T(lower_1, lower_2), T(upper_1, upper_2)]` (Eq. 11 with `I = 2`).
    #[inline]
    #[must_use]
    pub fn firing2(self, m1: Interval, m2: Interval) -> Interval {
        Interval::new(self.apply(m1.lo, m2.lo), self.apply(m1.hi, m2.hi))
    }

    /// Firing interval of any number of antecedent membership intervals (Eq. 11); `[1, 1]`
    /// for none.
    #[must_use]
    pub fn firing(self, memberships: &[Interval]) -> Interval {
        memberships
            .iter()
            .fold(Interval::new(1.0, 1.0), |acc, m| self.firing2(acc, *m))
    }
}

/// One rule: the antecedent set index for each input and the consequent set index.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Rule {
    /// `antecedents[i]` indexes the sets of input `i`; `None` means the input is not used.
    pub antecedents: Vec<Option<usize>>,
    /// Index of the consequent (output) set.
    pub consequent: usize,
}

impl Rule {
    /// A rule using every input.
    #[must_use]
    pub fn new(antecedents: &[usize], consequent: usize) -> Self {
        Self {
            antecedents: antecedents.iter().copied().map(Some).collect(),
            consequent,
        }
    }
}

/// Why an IT2 fuzzy logic system could not be built or evaluated.
#[derive(Clone, Debug, PartialEq)]
pub enum FlsError {
    /// An input or output set is invalid.
    Set(SetError),
    /// An output set has no centroid (e.g. unbounded support).
    Centroid {
        /// Output set index.
        set: usize,
        /// Cause.
        error: CentroidError,
    },
    /// A rule refers to a missing input or set, or has the wrong number of antecedents.
    BadRule {
        /// Rule index (0-based).
        rule: usize,
    },
    /// Wrong number of inputs, or a NaN input.
    BadInput,
    /// Type reduction failed (e.g. no rule fires).
    Reduce(ReduceError),
}

impl core::fmt::Display for FlsError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            Self::Set(e) => write!(f, "{e}"),
            Self::Centroid { set, error } => write!(f, "output set {}: {error}", set + 1),
            Self::BadRule { rule } => write!(f, "rule {} is malformed", rule + 1),
            Self::BadInput => write!(f, "wrong number of inputs or a NaN input"),
            Self::Reduce(e) => write!(f, "{e}"),
        }
    }
}

impl std::error::Error for FlsError {}

/// A general IT2 fuzzy logic system: any number of inputs and rules, centre-of-sets type
/// reduction and the midpoint crisp output.
///
/// Fuzzification is singleton; each consequent enters by its KM centroid interval, computed
/// once at construction. Evaluation allocates one vector of firing intervals per call
/// (the paper's 4-rule controller, [`crate::flc::It2Flc`], is allocation-free).
#[derive(Clone, Debug, PartialEq)]
pub struct It2Fls {
    inputs: Vec<Vec<It2Set>>,
    rules: Vec<Rule>,
    consequents: Consequents,
    /// The t-norm of Eq. 11.
    pub tnorm: TNorm,
    /// The type reducer of Eq. 12-14.
    pub reducer: TypeReducer,
}

impl It2Fls {
    /// Build the system; `inputs[i]` are the sets of input `i`, `outputs` the consequent sets.
    pub fn new(
        inputs: Vec<Vec<It2Set>>,
        outputs: &[It2Set],
        rules: Vec<Rule>,
        tnorm: TNorm,
        reducer: TypeReducer,
    ) -> Result<Self, FlsError> {
        for s in inputs.iter().flatten() {
            s.validate().map_err(FlsError::Set)?;
        }
        let mut out_centroids = Vec::with_capacity(outputs.len());
        for (set, s) in outputs.iter().enumerate() {
            out_centroids.push(centroid(s).map_err(|error| FlsError::Centroid { set, error })?);
        }
        let mut per_rule = Vec::with_capacity(rules.len());
        for (n, r) in rules.iter().enumerate() {
            let bad = r.antecedents.len() != inputs.len()
                || r.consequent >= outputs.len()
                || r.antecedents
                    .iter()
                    .zip(&inputs)
                    .any(|(a, sets)| a.is_some_and(|k| k >= sets.len()));
            if bad {
                return Err(FlsError::BadRule { rule: n });
            }
            per_rule.push(out_centroids[r.consequent]);
        }
        let consequents = Consequents::new(per_rule).map_err(FlsError::Reduce)?;
        Ok(Self {
            inputs,
            rules,
            consequents,
            tnorm,
            reducer,
        })
    }

    /// Per-rule consequent centroid intervals `[yl_n, yr_n]`.
    #[must_use]
    pub fn consequent_centroids(&self) -> &[Interval] {
        self.consequents.centroids()
    }

    /// Firing intervals of all rules at the crisp input `x` (Eq. 11).
    pub fn firing(&self, x: &[f64]) -> Result<Vec<Interval>, FlsError> {
        if x.len() != self.inputs.len() || x.iter().any(|v| v.is_nan()) {
            return Err(FlsError::BadInput);
        }
        Ok(self
            .rules
            .iter()
            .map(|r| {
                r.antecedents
                    .iter()
                    .zip(x.iter().zip(&self.inputs))
                    .filter_map(|(a, (xi, sets))| a.map(|k| sets[k].membership(*xi)))
                    .fold(Interval::new(1.0, 1.0), |acc, m| self.tnorm.firing2(acc, m))
            })
            .collect())
    }

    /// Type-reduced interval `[yl, yr]` at `x` (Eq. 12-14).
    pub fn type_reduced(&self, x: &[f64]) -> Result<Interval, FlsError> {
        let f = self.firing(x)?;
        self.consequents
            .reduce(self.reducer, &f)
            .map_err(FlsError::Reduce)
    }

    /// Crisp output `(yl + yr) / 2` at `x` (Eq. 15).
    pub fn output(&self, x: &[f64]) -> Result<f64, FlsError> {
        Ok(self.type_reduced(x)?.mid())
    }
}
