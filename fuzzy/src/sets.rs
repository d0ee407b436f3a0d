//! Type-1 membership functions and interval type-2 (IT2) fuzzy sets.
//!
//! An IT2 set is given by its upper and lower membership functions; the region between them is
//! the footprint of uncertainty (FOU, paper Eq. 8-10: all secondary grades equal 1). All
//! membership functions here are piecewise linear, which lets [`mod@crate::centroid`] compute
//! centroids in closed form.
//!
//! The paper's sets (docs/model.md 1.2, 1.3): the antecedents N and P are shoulders blurred by the
//! blurring degree `alpha` ([`paper_negative`], [`paper_positive`]); the consequents Y1..Y4
//! are symmetric triangles ([`paper_output_set`]).

use serde::{Deserialize, Serialize};

use crate::interval::Interval;

/// `ramp(x; a, b)`: 1 for `x <= a`, 0 for `x >= b`, linear in between (docs/model.md 1.2).
///
/// With `a == b` it is the step `1` for `x <= a`, `0` for `x > a`. A NaN `x` gives NaN.
#[inline]
#[must_use]
pub fn ramp(x: f64, a: f64, b: f64) -> f64 {
    if x <= a {
        1.0
    } else if x >= b {
        0.0
    } else if x.is_nan() {
        f64::NAN
    } else {
        (b - x) / (b - a)
    }
}

/// A piecewise-linear type-1 membership function.
///
/// Parameters are break points on the x axis; `height` is the peak grade (in `(0, 1]` for a
/// normal set, any value in `[0, 1]` accepted). Vertical edges (`a == b` etc.) are allowed.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum Mf {
    /// Left shoulder `ramp(x; a, b)`: 1 up to `a`, falling linearly to 0 at `b`, 0 beyond.
    LeftShoulder {
        /// End of the plateau at grade 1.
        a: f64,
        /// Start of the zero region.
        b: f64,
    },
    /// Right shoulder: 0 up to `a`, rising linearly to 1 at `b`, 1 beyond. Evaluated as
    /// `ramp(-x; -b, -a)`, so it is the exact mirror image of `LeftShoulder { a: -b, b: -a }`.
    RightShoulder {
        /// End of the zero region.
        a: f64,
        /// Start of the plateau at grade 1.
        b: f64,
    },
    /// Trapezoid with feet `a`, `d` and plateau `[b, c]` at grade `height`.
    Trapezoid {
        /// Left foot.
        a: f64,
        /// Left end of the plateau.
        b: f64,
        /// Right end of the plateau.
        c: f64,
        /// Right foot.
        d: f64,
        /// Plateau grade.
        height: f64,
    },
    /// Triangle with feet `a`, `c` and apex `b` at grade `height`.
    Triangle {
        /// Left foot.
        a: f64,
        /// Apex.
        b: f64,
        /// Right foot.
        c: f64,
        /// Apex grade.
        height: f64,
    },
}

/// Why a set was rejected.
#[derive(Clone, Debug, PartialEq)]
pub enum SetError {
    /// A parameter is NaN or infinite.
    NonFinite,
    /// Break points are not in non-decreasing order.
    Unordered,
    /// A height outside `[0, 1]`.
    Height,
    /// The lower membership function exceeds the upper one at the given x.
    LowerAboveUpper(f64),
    /// The blurring degree is outside `[0, 1]`.
    BlurringDegree(f64),
}

impl core::fmt::Display for SetError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            Self::NonFinite => write!(f, "membership function parameter is not finite"),
            Self::Unordered => write!(f, "membership function break points are not ordered"),
            Self::Height => write!(f, "membership function height is outside [0, 1]"),
            Self::LowerAboveUpper(x) => {
                write!(f, "lower membership exceeds upper membership at x = {x:?}")
            }
            Self::BlurringDegree(a) => write!(f, "blurring degree {a:?} is outside [0, 1]"),
        }
    }
}

impl std::error::Error for SetError {}

impl Mf {
    /// Symmetric triangle of half-width `half_width` around `centre` with apex `height`.
    #[must_use]
    pub fn symmetric_triangle(centre: f64, half_width: f64, height: f64) -> Self {
        Self::Triangle {
            a: centre - half_width,
            b: centre,
            c: centre + half_width,
            height,
        }
    }

    /// Membership grade at `x`.
    #[inline]
    #[must_use]
    pub fn eval(&self, x: f64) -> f64 {
        match *self {
            Self::LeftShoulder { a, b } => ramp(x, a, b),
            Self::RightShoulder { a, b } => ramp(-x, -b, -a),
            Self::Trapezoid { a, b, c, d, height } => {
                if x < b {
                    height * (1.0 - ramp(x, a, b))
                } else if x <= c {
                    height
                } else {
                    height * ramp(x, c, d)
                }
            }
            Self::Triangle { a, b, c, height } => {
                if x < b {
                    height * (1.0 - ramp(x, a, b))
                } else if x == b {
                    height
                } else {
                    height * ramp(x, b, c)
                }
            }
        }
    }

    /// Check finiteness, ordering of break points and height in `[0, 1]`.
    pub fn validate(&self) -> Result<(), SetError> {
        let (pts, h): (&[f64], f64) = match self {
            Self::LeftShoulder { a, b } | Self::RightShoulder { a, b } => (&[*a, *b], 1.0),
            Self::Trapezoid { a, b, c, d, height } => (&[*a, *b, *c, *d], *height),
            Self::Triangle { a, b, c, height } => (&[*a, *b, *c], *height),
        };
        if pts.iter().any(|p| !p.is_finite()) || !h.is_finite() {
            return Err(SetError::NonFinite);
        }
        if pts.windows(2).any(|w| w[0] > w[1]) {
            return Err(SetError::Unordered);
        }
        if !(0.0..=1.0).contains(&h) {
            return Err(SetError::Height);
        }
        Ok(())
    }

    /// The function as break points plus the constant grades to the left of the first and to
    /// the right of the last break point (the exact piecewise-linear form used by the centroid).
    #[must_use]
    pub fn to_pwl(&self) -> Pwl {
        match *self {
            Self::LeftShoulder { a, b } => Pwl {
                points: vec![(a, 1.0), (b, 0.0)],
                left: 1.0,
                right: 0.0,
            },
            Self::RightShoulder { a, b } => Pwl {
                points: vec![(a, 0.0), (b, 1.0)],
                left: 0.0,
                right: 1.0,
            },
            Self::Trapezoid { a, b, c, d, height } => Pwl {
                points: vec![(a, 0.0), (b, height), (c, height), (d, 0.0)],
                left: 0.0,
                right: 0.0,
            },
            Self::Triangle { a, b, c, height } => Pwl {
                points: vec![(a, 0.0), (b, height), (c, 0.0)],
                left: 0.0,
                right: 0.0,
            },
        }
    }
}

/// A piecewise-linear function: linear between consecutive `points` (x non-decreasing; equal x
/// give a vertical edge), constant `left` before the first and `right` after the last point.
#[derive(Clone, Debug, PartialEq)]
pub struct Pwl {
    /// Break points `(x, grade)` in non-decreasing x.
    pub points: Vec<(f64, f64)>,
    /// Grade for x before the first point.
    pub left: f64,
    /// Grade for x after the last point.
    pub right: f64,
}

impl Pwl {
    /// Closure of the set where the grade is non-zero, `(lo, hi)`; infinite ends for non-zero
    /// tails; `(inf, -inf)` when the function is identically zero.
    #[must_use]
    pub fn support(&self) -> (f64, f64) {
        let n = self.points.len();
        let lo = if self.left != 0.0 {
            f64::NEG_INFINITY
        } else {
            match self.points.iter().position(|p| p.1 != 0.0) {
                Some(0) => self.points[0].0,
                Some(i) => self.points[i - 1].0,
                None if self.right != 0.0 && n > 0 => self.points[n - 1].0,
                None if self.right != 0.0 => f64::NEG_INFINITY,
                None => f64::INFINITY,
            }
        };
        let hi = if self.right != 0.0 {
            f64::INFINITY
        } else {
            match self.points.iter().rposition(|p| p.1 != 0.0) {
                Some(i) if i + 1 == n => self.points[i].0,
                Some(i) => self.points[i + 1].0,
                None if self.left != 0.0 && n > 0 => self.points[0].0,
                None if self.left != 0.0 => f64::INFINITY,
                None => f64::NEG_INFINITY,
            }
        };
        (lo, hi)
    }

    /// `(integral of mu, integral of x mu)` over `[s, t]` (exact; `s <= t`; infinite
    /// if a non-zero constant tail is included in an infinite range).
    #[must_use]
    pub fn moments(&self, s: f64, t: f64) -> (f64, f64) {
        let mut m0 = 0.0;
        let mut m1 = 0.0;
        if !(s < t) {
            return (0.0, 0.0);
        }
        let Some(&(x_first, _)) = self.points.first() else {
            let (a, b) = const_moments(self.left, s, t);
            return (a, b);
        };
        let x_last = self.points[self.points.len() - 1].0;
        // left tail
        if s < x_first {
            let (a, b) = const_moments(self.left, s, t.min(x_first));
            m0 += a;
            m1 += b;
        }
        for w in self.points.windows(2) {
            let ((x0, y0), (x1, y1)) = (w[0], w[1]);
            if !(x0 < x1) {
                continue;
            }
            let lo = s.max(x0);
            let hi = t.min(x1);
            if !(lo < hi) {
                continue;
            }
            let slope = (y1 - y0) / (x1 - x0);
            let ylo = y0 + slope * (lo - x0);
            let yhi = y0 + slope * (hi - x0);
            let (a, b) = linear_moments(lo, ylo, hi, yhi);
            m0 += a;
            m1 += b;
        }
        // right tail
        if t > x_last {
            let (a, b) = const_moments(self.right, s.max(x_last), t);
            m0 += a;
            m1 += b;
        }
        (m0, m1)
    }

    /// Grade at `x` (at a vertical edge: the value of the first segment reaching `x`).
    #[must_use]
    pub fn eval(&self, x: f64) -> f64 {
        let Some(&(x_first, y_first)) = self.points.first() else {
            return self.left;
        };
        if x < x_first {
            return self.left;
        }
        if x == x_first {
            return y_first;
        }
        for w in self.points.windows(2) {
            let ((x0, y0), (x1, y1)) = (w[0], w[1]);
            if x <= x1 {
                if x1 > x0 {
                    return y0 + (y1 - y0) * (x - x0) / (x1 - x0);
                }
                return y1;
            }
        }
        self.right
    }
}

/// Moments of the constant `c` on `[s, t]`.
fn const_moments(c: f64, s: f64, t: f64) -> (f64, f64) {
    if c == 0.0 || !(s < t) {
        return (0.0, 0.0);
    }
    let w = t - s;
    (c * w, c * w * 0.5 * (s + t))
}

/// Moments of the linear function through `(x0, y0)` and `(x1, y1)` on `[x0, x1]`.
fn linear_moments(x0: f64, y0: f64, x1: f64, y1: f64) -> (f64, f64) {
    let w = x1 - x0;
    let m0 = 0.5 * w * (y0 + y1);
    let m1 = w / 6.0 * (y0 * (2.0 * x0 + x1) + y1 * (x0 + 2.0 * x1));
    (m0, m1)
}

/// An interval type-2 fuzzy set: upper and lower membership functions bounding the footprint
/// of uncertainty (FOU). The lower function must not exceed the upper one.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct It2Set {
    /// Upper membership function.
    pub upper: Mf,
    /// Lower membership function.
    pub lower: Mf,
}

impl It2Set {
    /// The set with the given upper and lower membership functions (not checked; see
    /// [`It2Set::validate`]).
    #[must_use]
    pub const fn new(upper: Mf, lower: Mf) -> Self {
        Self { upper, lower }
    }

    /// A type-1 set seen as an IT2 set with an empty FOU (upper = lower).
    #[must_use]
    pub const fn type1(mf: Mf) -> Self {
        Self {
            upper: mf,
            lower: mf,
        }
    }

    /// Membership interval `[lower(x), upper(x)]`. The lower grade is capped at the upper one
    /// so that rounding can never produce an inverted interval.
    #[inline]
    #[must_use]
    pub fn membership(&self, x: f64) -> Interval {
        let u = self.upper.eval(x);
        let l = self.lower.eval(x);
        Interval::new(l.min(u), u)
    }

    /// Check both functions and that `lower <= upper` everywhere (exactly checkable at the
    /// union of break points, both functions being piecewise linear; 1e-12 slack).
    pub fn validate(&self) -> Result<(), SetError> {
        self.upper.validate()?;
        self.lower.validate()?;
        let (pu, pl) = (self.upper.to_pwl(), self.lower.to_pwl());
        if pl.left > pu.left + 1e-12 {
            return Err(SetError::LowerAboveUpper(f64::NEG_INFINITY));
        }
        if pl.right > pu.right + 1e-12 {
            return Err(SetError::LowerAboveUpper(f64::INFINITY));
        }
        for &(x, _) in pu.points.iter().chain(pl.points.iter()) {
            // check both one-sided values at a break point (vertical edges)
            for xx in [x, next_down(x), next_up(x)] {
                if self.lower.eval(xx) > self.upper.eval(xx) + 1e-12 {
                    return Err(SetError::LowerAboveUpper(xx));
                }
            }
        }
        Ok(())
    }

    /// Area of the footprint of uncertainty, `integral (upper - lower) dx` (infinite when the
    /// two functions have different constant tails, e.g. differently blurred shoulders).
    #[must_use]
    pub fn fou_area(&self) -> f64 {
        let (pu, pl) = (self.upper.to_pwl(), self.lower.to_pwl());
        if pu.left != pl.left || pu.right != pl.right {
            return f64::INFINITY;
        }
        let xs = pu.points.iter().chain(pl.points.iter()).map(|p| p.0);
        let lo = xs.clone().fold(f64::INFINITY, f64::min);
        let hi = xs.fold(f64::NEG_INFINITY, f64::max);
        if !(lo < hi) {
            return 0.0;
        }
        pu.moments(lo, hi).0 - pl.moments(lo, hi).0
    }

    /// The mirror image `x -> -x` (so `P = N.mirrored()` in the paper's antecedents).
    #[must_use]
    pub fn mirrored(&self) -> Self {
        Self {
            upper: mirror_mf(&self.upper),
            lower: mirror_mf(&self.lower),
        }
    }
}

fn mirror_mf(mf: &Mf) -> Mf {
    match *mf {
        Mf::LeftShoulder { a, b } => Mf::RightShoulder { a: -b, b: -a },
        Mf::RightShoulder { a, b } => Mf::LeftShoulder { a: -b, b: -a },
        Mf::Trapezoid { a, b, c, d, height } => Mf::Trapezoid {
            a: -d,
            b: -c,
            c: -b,
            d: -a,
            height,
        },
        Mf::Triangle { a, b, c, height } => Mf::Triangle {
            a: -c,
            b: -b,
            c: -a,
            height,
        },
    }
}

fn next_up(x: f64) -> f64 {
    x + x.abs().max(1.0) * 1e-12
}

fn next_down(x: f64) -> f64 {
    x - x.abs().max(1.0) * 1e-12
}

/// Half-width of the upper triangle of the paper's output sets Y1..Y4: `2/3 + 0.1`.
pub const OUTPUT_UPPER_HALF_WIDTH: f64 = 2.0 / 3.0 + 0.1;
/// Half-width of the lower triangle of the paper's output sets Y1..Y4: `2/3 - 0.1`.
pub const OUTPUT_LOWER_HALF_WIDTH: f64 = 2.0 / 3.0 - 0.1;
/// Apex grade of the lower triangle of the paper's output sets.
pub const OUTPUT_LOWER_HEIGHT: f64 = 1.0;
/// Default centres of Y1..Y4: `(-1, -1/3, 1/3, 1)`.
pub const DEFAULT_CENTRES: [f64; 4] = [-1.0, -1.0 / 3.0, 1.0 / 3.0, 1.0];

fn check_alpha(alpha: f64) -> Result<(), SetError> {
    if (0.0..=1.0).contains(&alpha) {
        Ok(())
    } else {
        Err(SetError::BlurringDegree(alpha))
    }
}

/// The paper's antecedent set N ("E-1") with blurring degree `alpha` in `[0, 1]`
/// (docs/model.md 1.2): `N_upper(x) = ramp(x; -1 + alpha, 1 + alpha)`,
/// `N_lower(x) = ramp(x; -1 - alpha, 1 - alpha)`.
pub fn paper_negative(alpha: f64) -> Result<It2Set, SetError> {
    check_alpha(alpha)?;
    Ok(It2Set {
        upper: Mf::LeftShoulder {
            a: -1.0 + alpha,
            b: 1.0 + alpha,
        },
        lower: Mf::LeftShoulder {
            a: -1.0 - alpha,
            b: 1.0 - alpha,
        },
    })
}

/// The paper's antecedent set P ("E1"): `P(x) = N(-x)`, see [`paper_negative`].
pub fn paper_positive(alpha: f64) -> Result<It2Set, SetError> {
    Ok(paper_negative(alpha)?.mirrored())
}

/// The paper's consequent set around `centre`: upper triangle of half-width `2/3 + 0.1`, lower
/// triangle of half-width `2/3 - 0.1`, both of height 1 (blurring does not touch them).
#[must_use]
pub fn paper_output_set(centre: f64) -> It2Set {
    It2Set {
        upper: Mf::symmetric_triangle(centre, OUTPUT_UPPER_HALF_WIDTH, 1.0),
        lower: Mf::symmetric_triangle(centre, OUTPUT_LOWER_HALF_WIDTH, OUTPUT_LOWER_HEIGHT),
    }
}
