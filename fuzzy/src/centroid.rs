//! Centroid `[yl, yr]` of an IT2 set (Karnik-Mendel, continuous and exact for piecewise-linear
//! membership functions).
//!
//! The centroid of an IT2 set is the interval of the centroids of all embedded type-1 sets
//! (Mendel). Its left end is
//! `yl = min_xi  (int_{x<xi} x mu_U + int_{x>xi} x mu_L) / (int_{x<xi} mu_U + int_{x>xi} mu_L)`
//! and the optimal switch point is `xi = yl` itself (continuous KM). With
//! `psi_l(xi) = xi D(xi) - N(xi)` (numerator `N`, denominator `D` above) one has
//! `psi_l'(xi) = D(xi) >= 0`, so `yl` is the unique root of a monotone function. For
//! piecewise-linear sets `N` and `D` are evaluated exactly (trapezoid-rule moments are exact for
//! linear pieces), the root is bracketed by bisection down to adjacent floating-point numbers, and
//! `yl = N(xi)/D(xi)` is evaluated there (this ratio is stationary at the root, so the result is
//! accurate to rounding, about 1e-16). `yr` is the same with `mu_U` and `mu_L` swapped.
//!
//! No discretisation is involved; the requirement of 1e-9 (docs/model.md 1.3) is met with a wide
//! margin (see the tests on the paper's output sets, `d = 0.06670081969902577`).

use crate::interval::Interval;
use crate::sets::{It2Set, Pwl, SetError};

/// Why a centroid could not be computed.
#[derive(Clone, Debug, PartialEq)]
pub enum CentroidError {
    /// The set is invalid (see [`It2Set::validate`]).
    InvalidSet(SetError),
    /// The support is unbounded (shoulder set): use [`centroid_on`] with a finite domain.
    UnboundedSupport,
    /// The upper membership function is zero on the domain: the set is empty.
    Empty,
    /// The domain is not a finite interval with `lo < hi`.
    BadDomain,
}

impl core::fmt::Display for CentroidError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            Self::InvalidSet(e) => write!(f, "invalid IT2 set: {e}"),
            Self::UnboundedSupport => write!(f, "centroid of a set with unbounded support"),
            Self::Empty => write!(f, "centroid of an empty set (upper membership zero)"),
            Self::BadDomain => write!(f, "centroid domain must be a finite interval lo < hi"),
        }
    }
}

impl std::error::Error for CentroidError {}

/// KM centroid interval `[yl, yr]` of `set` over its whole, untruncated support.
///
/// Errors for invalid sets, unbounded supports (shoulders) and empty sets.
pub fn centroid(set: &It2Set) -> Result<Interval, CentroidError> {
    set.validate().map_err(CentroidError::InvalidSet)?;
    let (pu, pl) = (set.upper.to_pwl(), set.lower.to_pwl());
    let (lo, hi) = pu.support();
    if !(lo <= hi) {
        return Err(CentroidError::Empty);
    }
    if !lo.is_finite() || !hi.is_finite() {
        return Err(CentroidError::UnboundedSupport);
    }
    if lo == hi {
        // a degenerate (zero-width) set has no area
        return Err(CentroidError::Empty);
    }
    centroid_pwl(&pu, &pl, lo, hi)
}

/// KM centroid interval of `set` restricted to the domain `[lo, hi]` (the set clipped to a
/// finite universe of discourse; this is the usual choice for shoulder sets).
pub fn centroid_on(set: &It2Set, lo: f64, hi: f64) -> Result<Interval, CentroidError> {
    if !(lo.is_finite() && hi.is_finite() && lo < hi) {
        return Err(CentroidError::BadDomain);
    }
    set.validate().map_err(CentroidError::InvalidSet)?;
    let (pu, pl) = (set.upper.to_pwl(), set.lower.to_pwl());
    centroid_pwl(&pu, &pl, lo, hi)
}

/// The continuous KM centroid of the IT2 set with upper `pu` and lower `pl` on `[lo, hi]`.
fn centroid_pwl(pu: &Pwl, pl: &Pwl, lo: f64, hi: f64) -> Result<Interval, CentroidError> {
    let (area_u, _) = pu.moments(lo, hi);
    if !(area_u > 0.0) {
        return Err(CentroidError::Empty);
    }
    // yl: upper membership left of the switch point, lower right of it.
    let yl = switch_point_root(pu, pl, lo, hi);
    // yr: lower membership left of the switch point, upper right of it.
    let yr = switch_point_root(pl, pu, lo, hi);
    Ok(Interval::new(yl, yr))
}

/// Root of `psi(xi) = xi D(xi) - N(xi)` where `left` is used on `[lo, xi]` and `right` on
/// `[xi, hi]`; returns `N/D` at the root.
fn switch_point_root(left: &Pwl, right: &Pwl, lo: f64, hi: f64) -> f64 {
    let nd = |xi: f64| {
        let (a0, a1) = left.moments(lo, xi);
        let (b0, b1) = right.moments(xi, hi);
        (a1 + b1, a0 + b0)
    };
    let psi = |xi: f64| {
        let (n, d) = nd(xi);
        xi * d - n
    };
    let (mut a, mut b) = (lo, hi);
    for _ in 0..2000 {
        let m = 0.5 * (a + b);
        if m <= a || m >= b {
            break;
        }
        if psi(m) < 0.0 {
            a = m;
        } else {
            b = m;
        }
    }
    // N/D is stationary at the root; evaluate where D > 0 (D can vanish only at an end).
    let (n, d) = nd(b);
    if d > 0.0 {
        return n / d;
    }
    let (n, d) = nd(a);
    if d > 0.0 { n / d } else { 0.5 * (a + b) }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sets::{Mf, paper_output_set};

    #[test]
    fn type1_triangle_centroid() {
        let s = It2Set::type1(Mf::Triangle {
            a: 0.0,
            b: 0.0,
            c: 3.0,
            height: 1.0,
        });
        let c = centroid(&s).unwrap();
        assert!(
            (c.lo - 1.0).abs() < 1e-14 && (c.hi - 1.0).abs() < 1e-14,
            "{c:?}"
        );
    }

    #[test]
    fn shoulder_needs_domain() {
        let s = crate::sets::paper_negative(0.5).unwrap();
        assert_eq!(centroid(&s), Err(CentroidError::UnboundedSupport));
        let c = centroid_on(&s, -1.0, 1.0).unwrap();
        assert!(c.lo < c.hi && c.lo > -1.0 && c.hi < 1.0);
    }

    #[test]
    fn paper_sets_are_symmetric() {
        let c = centroid(&paper_output_set(0.25)).unwrap();
        assert!(((c.lo + c.hi) * 0.5 - 0.25).abs() < 1e-15);
    }
}
