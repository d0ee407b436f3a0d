//! Centre-of-sets type reduction (Eq. 12-14) and the crisp output (Eq. 15).
//!
//! Given per-rule consequent centroid intervals `[yl_n, yr_n]` and firing intervals
//! `[f_lower_n, f_upper_n]`, the type-reduced set is `[yl, yr]` with
//! `yl = min sum f_n yl_n / sum f_n` and `yr = max sum f_n yr_n / sum f_n` over all choices
//! `f_n in [f_lower_n, f_upper_n]` (with `sum f_n > 0`). After sorting the centres the optimum
//! is at a switch point (`L` for `yl`, `R` for `yr`, Eq. 13-14): upper firings left of it and
//! lower firings right of it for `yl`, the reverse for `yr`.
//!
//! * [`TypeReducer::KarnikMendel`] (KM), [`TypeReducer::EnhancedKarnikMendel`] (EKM) and
//!   [`TypeReducer::Eiasc`] find that switch point and give the exact interval (all three agree
//!   with the brute force over the `2^N` vertex choices to 1e-12 in the tests).
//! * [`TypeReducer::NieTan`] is the closed-form approximation
//!   `y = sum (f_lower_n + f_upper_n) y_n / sum (f_lower_n + f_upper_n)` with the consequent
//!   centre `y_n = (yl_n + yr_n) / 2`; it is returned as the degenerate interval `[y, y]`.
//!
//! Conventions where the literature is silent:
//! * every reducer sorts the centres itself (ties are allowed);
//! * a lower firing sum of 0 (all lower firings zero) is handled: the switch-point
//!   configurations whose weight sum vanishes are skipped;
//! * when every upper firing is zero the interval is undefined and
//!   [`ReduceError::NoRuleFired`] is returned (never NaN);
//! * no allocation for up to [`STACK_RULES`] rules; beyond that two index buffers are
//!   allocated per call (use [`Consequents`] for repeated reductions with fixed consequents).

use serde::{Deserialize, Serialize};

use crate::interval::Interval;

/// Largest rule count reduced without heap allocation by [`TypeReducer::reduce`].
pub const STACK_RULES: usize = 32;

/// The type-reduction algorithm (docs/model.md section 4.1 parameter `type_reducer`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
pub enum TypeReducer {
    /// Karnik-Mendel iterative switch-point algorithm (the default). Exact.
    #[default]
    KarnikMendel,
    /// Enhanced KM (Wu and Mendel 2009): better start, incremental sums. Exact.
    EnhancedKarnikMendel,
    /// Enhanced iterative algorithm with stop condition (Wu and Nie 2011). Exact.
    Eiasc,
    /// Nie-Tan closed-form approximation; returns a degenerate interval `[y, y]`.
    NieTan,
}

impl TypeReducer {
    /// All reducers, in the order of docs/model.md 4.1.
    pub const ALL: [Self; 4] = [
        Self::KarnikMendel,
        Self::EnhancedKarnikMendel,
        Self::Eiasc,
        Self::NieTan,
    ];

    /// Short name: "KM", "EKM", "EIASC", "Nie-Tan".
    #[must_use]
    pub const fn name(self) -> &'static str {
        match self {
            Self::KarnikMendel => "KM",
            Self::EnhancedKarnikMendel => "EKM",
            Self::Eiasc => "EIASC",
            Self::NieTan => "Nie-Tan",
        }
    }

    /// `true` for the reducers that compute the exact type-reduced interval.
    #[must_use]
    pub const fn is_exact(self) -> bool {
        !matches!(self, Self::NieTan)
    }

    /// Centre-of-sets type reduction (Eq. 12-14) of `N` rules.
    ///
    /// `centroids[n]` is the centroid interval `[yl_n, yr_n]` of rule `n`'s consequent,
    /// `firing[n]` its firing interval `[f_lower_n, f_upper_n]`. Returns `[yl, yr]`.
    ///
    /// Errors: `N = 0`, different lengths, a centroid interval that is not finite with
    /// `yl_n <= yr_n`, a firing interval that is not finite with `0 <= f_lower_n <= f_upper_n`,
    /// and all upper firings zero ([`ReduceError::NoRuleFired`]).
    pub fn reduce(
        self,
        centroids: &[Interval],
        firing: &[Interval],
    ) -> Result<Interval, ReduceError> {
        check_centroids(centroids)?;
        check_firing(firing, centroids.len())?;
        if self == Self::NieTan {
            // needs no order
            return Ok(Interval::point(nie_tan(centroids, firing)));
        }
        let n = centroids.len();
        if n <= STACK_RULES {
            let mut by_l = [0u32; STACK_RULES];
            let mut by_r = [0u32; STACK_RULES];
            sort_orders(centroids, &mut by_l[..n], &mut by_r[..n]);
            Ok(reduce_ordered(
                self,
                centroids,
                firing,
                &by_l[..n],
                &by_r[..n],
            ))
        } else {
            let mut by_l = vec![0u32; n];
            let mut by_r = vec![0u32; n];
            sort_orders(centroids, &mut by_l, &mut by_r);
            Ok(reduce_ordered(self, centroids, firing, &by_l, &by_r))
        }
    }
}

impl core::fmt::Display for TypeReducer {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(self.name())
    }
}

/// Why a type reduction failed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ReduceError {
    /// No rules (`N = 0`).
    Empty,
    /// `centroids` and `firing` have different lengths.
    LengthMismatch {
        /// Number of centroid intervals.
        centroids: usize,
        /// Number of firing intervals.
        firing: usize,
    },
    /// Centroid interval `index` is not finite or has `yl > yr`.
    InvalidCentroid {
        /// Rule index (0-based).
        index: usize,
    },
    /// Firing interval `index` is not finite or violates `0 <= f_lower <= f_upper`.
    InvalidFiring {
        /// Rule index (0-based).
        index: usize,
    },
    /// All upper firings are zero: no rule fires and `[yl, yr]` is undefined.
    NoRuleFired,
}

impl core::fmt::Display for ReduceError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            Self::Empty => write!(f, "type reduction of an empty rule base"),
            Self::LengthMismatch { centroids, firing } => write!(
                f,
                "{centroids} consequent centroid intervals but {firing} firing intervals"
            ),
            Self::InvalidCentroid { index } => write!(
                f,
                "consequent centroid interval of rule {} is not finite with yl <= yr",
                index + 1
            ),
            Self::InvalidFiring { index } => write!(
                f,
                "firing interval of rule {} is not finite with 0 <= f_lower <= f_upper",
                index + 1
            ),
            Self::NoRuleFired => write!(f, "no rule fires (all upper firings are zero)"),
        }
    }
}

impl std::error::Error for ReduceError {}

/// Crisp output `U = (yl + yr) / 2` of a type-reduced interval (Eq. 15).
#[inline]
#[must_use]
pub fn crisp_output(y: Interval) -> f64 {
    y.mid()
}

/// Consequent centroid intervals with their sort orders precomputed, for repeated type
/// reductions against changing firing intervals (allocation-free per call for any `N`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Consequents {
    centroids: Vec<Interval>,
    by_left: Vec<u32>,
    by_right: Vec<u32>,
}

impl Consequents {
    /// Validate the centroid intervals and sort them once.
    pub fn new(centroids: Vec<Interval>) -> Result<Self, ReduceError> {
        check_centroids(&centroids)?;
        let n = centroids.len();
        let mut by_left = vec![0u32; n];
        let mut by_right = vec![0u32; n];
        sort_orders(&centroids, &mut by_left, &mut by_right);
        Ok(Self {
            centroids,
            by_left,
            by_right,
        })
    }

    /// The centroid intervals in rule order.
    #[must_use]
    pub fn centroids(&self) -> &[Interval] {
        &self.centroids
    }

    /// Number of rules.
    #[must_use]
    pub fn len(&self) -> usize {
        self.centroids.len()
    }

    /// `true` when there are no rules (never, by construction).
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.centroids.is_empty()
    }

    /// Type reduction with the given firing intervals, see [`TypeReducer::reduce`].
    pub fn reduce(
        &self,
        reducer: TypeReducer,
        firing: &[Interval],
    ) -> Result<Interval, ReduceError> {
        check_firing(firing, self.centroids.len())?;
        Ok(reduce_ordered(
            reducer,
            &self.centroids,
            firing,
            &self.by_left,
            &self.by_right,
        ))
    }
}

fn check_centroids(centroids: &[Interval]) -> Result<(), ReduceError> {
    if centroids.is_empty() {
        return Err(ReduceError::Empty);
    }
    if centroids.len() > u32::MAX as usize {
        return Err(ReduceError::LengthMismatch {
            centroids: centroids.len(),
            firing: centroids.len(),
        });
    }
    for (index, y) in centroids.iter().enumerate() {
        if !y.is_valid() {
            return Err(ReduceError::InvalidCentroid { index });
        }
    }
    Ok(())
}

fn check_firing(firing: &[Interval], n: usize) -> Result<(), ReduceError> {
    if firing.len() != n {
        return Err(ReduceError::LengthMismatch {
            centroids: n,
            firing: firing.len(),
        });
    }
    let mut any = false;
    for (index, f) in firing.iter().enumerate() {
        if !(f.is_valid() && f.lo >= 0.0) {
            return Err(ReduceError::InvalidFiring { index });
        }
        any |= f.hi > 0.0;
    }
    if any {
        Ok(())
    } else {
        Err(ReduceError::NoRuleFired)
    }
}

/// Fill `by_l` / `by_r` with the rule indices sorted by `yl_n` / `yr_n` (insertion sort for
/// small `N`, which keeps ties in rule order; an unstable sort of `(key, index)` pairs beyond,
/// which may permute ties: that changes nothing but the order of summation).
pub(crate) fn sort_orders(centroids: &[Interval], by_l: &mut [u32], by_r: &mut [u32]) {
    let n = centroids.len();
    if n <= SMALL_SORT {
        for (i, (a, b)) in by_l.iter_mut().zip(by_r.iter_mut()).enumerate() {
            // lengths are checked to fit u32 by the callers
            *a = i as u32;
            *b = i as u32;
        }
        insertion_sort(by_l, |i| centroids[i as usize].lo);
        insertion_sort(by_r, |i| centroids[i as usize].hi);
    } else if n <= STACK_RULES {
        let mut pairs = [(0.0f64, 0u32); STACK_RULES];
        sort_pairs(&mut pairs[..n], centroids, |y| y.lo, by_l);
        sort_pairs(&mut pairs[..n], centroids, |y| y.hi, by_r);
    } else {
        let mut pairs = vec![(0.0f64, 0u32); n];
        sort_pairs(&mut pairs, centroids, |y| y.lo, by_l);
        sort_pairs(&mut pairs, centroids, |y| y.hi, by_r);
    }
}

/// Up to this many rules the orders are found by insertion sort.
const SMALL_SORT: usize = 8;

fn insertion_sort(idx: &mut [u32], key: impl Fn(u32) -> f64) {
    for i in 1..idx.len() {
        let cur = idx[i];
        let k = key(cur);
        let mut j = i;
        while j > 0 && key(idx[j - 1]) > k {
            idx[j] = idx[j - 1];
            j -= 1;
        }
        idx[j] = cur;
    }
}

fn sort_pairs(
    pairs: &mut [(f64, u32)],
    centroids: &[Interval],
    key: impl Fn(&Interval) -> f64,
    out: &mut [u32],
) {
    for (i, (p, y)) in pairs.iter_mut().zip(centroids).enumerate() {
        *p = (key(y), i as u32);
    }
    pairs.sort_unstable_by(|a, b| a.0.total_cmp(&b.0));
    for (o, p) in out.iter_mut().zip(pairs.iter()) {
        *o = p.1;
    }
}

/// Type reduction with precomputed sort orders. Preconditions (not checked here): valid
/// centroids, valid firing intervals with a positive upper sum, `by_l`/`by_r` sort the rules by
/// `yl_n`/`yr_n`. Never loops forever and never panics on NaN (it then returns NaN).
#[inline]
pub(crate) fn reduce_ordered(
    reducer: TypeReducer,
    centroids: &[Interval],
    firing: &[Interval],
    by_l: &[u32],
    by_r: &[u32],
) -> Interval {
    let n = by_l.len();
    // left end point: ascending yl_n
    let get_l = |i: usize| {
        let r = by_l[i] as usize;
        (centroids[r].lo, firing[r].lo, firing[r].hi)
    };
    // right end point: mirror (y -> -y), i.e. descending yr_n with negated centres
    let get_r = |i: usize| {
        let r = by_r[n - 1 - i] as usize;
        (-centroids[r].hi, firing[r].lo, firing[r].hi)
    };
    match reducer {
        TypeReducer::KarnikMendel => Interval::new(km_left(n, get_l), -km_left(n, get_r)),
        TypeReducer::EnhancedKarnikMendel => {
            // EKM initial switch points: L = round(N / 2.4) for yl, R = round(N / 1.7) for yr
            // (counted from the left; in the mirrored problem that is N - R from the left).
            let l0 = ((n as f64) / 2.4).round() as usize;
            let r0 = ((n as f64) / 1.7).round() as usize;
            Interval::new(
                ekm_left(n, l0, get_l),
                -ekm_left(n, n.saturating_sub(r0), get_r),
            )
        }
        TypeReducer::Eiasc => Interval::new(eiasc_left(n, get_l), -eiasc_left(n, get_r)),
        TypeReducer::NieTan => Interval::point(nie_tan(centroids, firing)),
    }
}

/// Nie-Tan: `sum (fl + fu) y_n / sum (fl + fu)` with `y_n` the consequent centroid midpoint.
fn nie_tan(centroids: &[Interval], firing: &[Interval]) -> f64 {
    if let [y] = centroids {
        return y.mid();
    }
    let mut num = 0.0;
    let mut den = 0.0;
    for (y, f) in centroids.iter().zip(firing) {
        let w = f.lo + f.hi;
        num += w * y.mid();
        den += w;
    }
    num / den
}

/// Weighted sums of the switch-point configuration "first `k` at upper firing, rest at lower".
#[inline]
fn config_sums(n: usize, k: usize, get: &impl Fn(usize) -> (f64, f64, f64)) -> (f64, f64) {
    let mut num = 0.0;
    let mut den = 0.0;
    for i in 0..n {
        let (y, fl, fu) = get(i);
        let w = if i < k { fu } else { fl };
        num += w * y;
        den += w;
    }
    (num, den)
}

/// Number of sorted centres `<= y`, moved from a previous count `k`, at least 1.
#[inline]
fn switch_count(n: usize, mut k: usize, y: f64, get: &impl Fn(usize) -> (f64, f64, f64)) -> usize {
    while k < n && get(k).0 <= y {
        k += 1;
    }
    while k > 0 && get(k - 1).0 > y {
        k -= 1;
    }
    k.max(1)
}

/// KM for the left end point of centres sorted ascending (Eq. 13).
#[inline]
fn km_left(n: usize, get: impl Fn(usize) -> (f64, f64, f64)) -> f64 {
    if n == 1 {
        return get(0).0;
    }
    // start from the midpoints of the firing intervals (den > 0: some upper firing is > 0)
    let mut num = 0.0;
    let mut den = 0.0;
    for i in 0..n {
        let (y, fl, fu) = get(i);
        let w = 0.5 * (fl + fu);
        num += w * y;
        den += w;
    }
    let mut y = num / den;
    let mut best = y;
    let mut k = switch_count(n, 0, y, &get);
    for _ in 0..=n + 1 {
        let (num, den) = config_sums(n, k, &get);
        if !(den > 0.0) {
            // the minimiser of sum f (y_n - y) has zero weight: y is already optimal
            return best;
        }
        let y_new = num / den;
        if y_new < best {
            best = y_new;
        }
        let k_new = switch_count(n, k, y_new, &get);
        if k_new == k {
            return best;
        }
        if !(y_new < y) {
            // no progress (rounding): the value cannot decrease further
            return best;
        }
        y = y_new;
        k = k_new;
    }
    best
}

/// Enhanced KM for the left end point of centres sorted ascending, initial switch count `k0`.
///
/// The sums are updated incrementally between switch points (the point of EKM); whenever the
/// weight sum drops by more than a factor 4 (cancellation) they are recomputed, and the final
/// switch point is always confirmed with directly computed sums, so the result is as accurate
/// as KM's.
#[inline]
fn ekm_left(n: usize, k0: usize, get: impl Fn(usize) -> (f64, f64, f64)) -> f64 {
    if n == 1 {
        return get(0).0;
    }
    let fresh_value = |k: usize| {
        let (a, b) = config_sums(n, k, &get);
        (b > 0.0).then(|| a / b)
    };
    let mut k = k0.clamp(1, n);
    let (mut a, mut b) = config_sums(n, k, &get);
    if !(b > 0.0) {
        // zero weight at the initial switch point: start from all upper firings instead
        k = n;
        (a, b) = config_sums(n, k, &get);
    }
    let mut y = a / b;
    let mut fresh = true;
    for _ in 0..=2 * n + 4 {
        let k_new = switch_count(n, k, y, &get);
        if k_new == k {
            if fresh {
                return y;
            }
            // confirm the switch point with directly computed sums
            let Some(v) = fresh_value(k) else {
                return km_left(n, get);
            };
            (a, b) = config_sums(n, k, &get);
            y = v;
            fresh = true;
            continue;
        }
        let (lo, hi, sign) = if k_new > k {
            (k, k_new, 1.0)
        } else {
            (k_new, k, -1.0)
        };
        let mut da = 0.0;
        let mut db = 0.0;
        for i in lo..hi {
            let (yi, fl, fu) = get(i);
            da += yi * (fu - fl);
            db += fu - fl;
        }
        let (mut a_new, mut b_new) = (a + sign * da, b + sign * db);
        let mut fresh_new = false;
        if !(b_new > 0.25 * b) {
            (a_new, b_new) = config_sums(n, k_new, &get);
            fresh_new = true;
            if !(b_new > 0.0) {
                // zero weight at the minimiser of sum f (y_n - y): y is optimal
                return if fresh {
                    y
                } else {
                    fresh_value(k).unwrap_or(y)
                };
            }
        }
        let y_new = a_new / b_new;
        if !(y_new < y) {
            // no further decrease: converged to rounding; take the better of the two
            let yk = if fresh { Some(y) } else { fresh_value(k) };
            let yn = if fresh_new {
                Some(y_new)
            } else {
                fresh_value(k_new)
            };
            return match (yk, yn) {
                (Some(p), Some(q)) => p.min(q),
                (Some(p), None) | (None, Some(p)) => p,
                (None, None) => km_left(n, get),
            };
        }
        a = a_new;
        b = b_new;
        y = y_new;
        k = k_new;
        fresh = fresh_new;
    }
    fresh_value(k).unwrap_or(y)
}

/// EIASC for the left end point of centres sorted ascending.
#[inline]
fn eiasc_left(n: usize, get: impl Fn(usize) -> (f64, f64, f64)) -> f64 {
    if n == 1 {
        return get(0).0;
    }
    // all at lower firing, then switch the smallest centres to upper one by one
    let mut a = 0.0;
    let mut b = 0.0;
    for i in 0..n {
        let (y, fl, _) = get(i);
        a += y * fl;
        b += fl;
    }
    let mut y = f64::NAN;
    for l in 0..n {
        let (yl, fl, fu) = get(l);
        a += yl * (fu - fl);
        b += fu - fl;
        if b > 0.0 {
            y = a / b;
            // stop when the next centre is not below the current value
            if l + 1 == n || y <= get(l + 1).0 {
                return y;
            }
        }
    }
    y
}
