//! Closed real intervals `[lo, hi]`: membership intervals, firing intervals `[f_lower, f_upper]`
//! and centroid / type-reduced intervals `[yl, yr]`.

use serde::{Deserialize, Serialize};

/// A closed interval `[lo, hi]` of reals.
///
/// Used for the membership interval `[lower, upper]` of an IT2 set at a point, for the firing
/// interval `[f_lower, f_upper]` of a rule (Eq. 11) and for centroid and type-reduced intervals
/// `[yl, yr]` (Eq. 12-14). The constructor does not reorder or check its arguments.
#[derive(Clone, Copy, Debug, PartialEq, Default, Serialize, Deserialize)]
pub struct Interval {
    /// Left end point (lower membership / lower firing / `yl`).
    pub lo: f64,
    /// Right end point (upper membership / upper firing / `yr`).
    pub hi: f64,
}

impl Interval {
    /// `[lo, hi]` as given.
    #[inline]
    #[must_use]
    pub const fn new(lo: f64, hi: f64) -> Self {
        Self { lo, hi }
    }

    /// The degenerate interval `[x, x]`.
    #[inline]
    #[must_use]
    pub const fn point(x: f64) -> Self {
        Self { lo: x, hi: x }
    }

    /// Midpoint `(lo + hi) / 2`; for a type-reduced set this is the crisp output (Eq. 15).
    #[inline]
    #[must_use]
    pub fn mid(&self) -> f64 {
        0.5 * (self.lo + self.hi)
    }

    /// Width `hi - lo`.
    #[inline]
    #[must_use]
    pub fn width(&self) -> f64 {
        self.hi - self.lo
    }

    /// Both end points finite and `lo <= hi`.
    #[inline]
    #[must_use]
    pub fn is_valid(&self) -> bool {
        self.lo.is_finite() && self.hi.is_finite() && self.lo <= self.hi
    }

    /// `lo <= x <= hi`.
    #[inline]
    #[must_use]
    pub fn contains(&self, x: f64) -> bool {
        self.lo <= x && x <= self.hi
    }
}
