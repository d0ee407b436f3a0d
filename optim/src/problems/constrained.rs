use crate::problem::{Evaluation, Problem};

/// BNH (Binh & Korn 1997): 2 variables, `x1 in [0, 5]`, `x2 in [0, 3]`.
#[derive(Debug, Clone, Copy)]
pub struct Bnh;

impl Problem for Bnh {
    fn n_var(&self) -> usize {
        2
    }
    fn bounds(&self) -> (Vec<f64>, Vec<f64>) {
        (vec![0.0, 0.0], vec![5.0, 3.0])
    }
    fn n_obj(&self) -> usize {
        2
    }
    fn n_constr(&self) -> usize {
        2
    }
    fn evaluate(&self, x: &[f64]) -> Evaluation {
        let (a, b) = (x[0], x[1]);
        Evaluation::constrained(
            vec![
                4.0 * a * a + 4.0 * b * b,
                (a - 5.0).powi(2) + (b - 5.0).powi(2),
            ],
            vec![
                // (x1 - 5)^2 + x2^2 <= 25
                (a - 5.0).powi(2) + b * b - 25.0,
                // (x1 - 8)^2 + (x2 + 3)^2 >= 7.7
                7.7 - (a - 8.0).powi(2) - (b + 3.0).powi(2),
            ],
        )
    }
}

/// SRN (Srinivas & Deb 1994): 2 variables in `[-20, 20]`.
#[derive(Debug, Clone, Copy)]
pub struct Srn;

impl Problem for Srn {
    fn n_var(&self) -> usize {
        2
    }
    fn bounds(&self) -> (Vec<f64>, Vec<f64>) {
        (vec![-20.0; 2], vec![20.0; 2])
    }
    fn n_obj(&self) -> usize {
        2
    }
    fn n_constr(&self) -> usize {
        2
    }
    fn evaluate(&self, x: &[f64]) -> Evaluation {
        let (a, b) = (x[0], x[1]);
        Evaluation::constrained(
            vec![
                2.0 + (a - 2.0).powi(2) + (b - 1.0).powi(2),
                9.0 * a - (b - 1.0).powi(2),
            ],
            vec![a * a + b * b - 225.0, a - 3.0 * b + 10.0],
        )
    }
}

/// TNK (Tanaka 1995): 2 variables in `[0, pi]` (`x2 >= 1e-30` as in pymoo, so the `atan`
/// never divides by zero).
#[derive(Debug, Clone, Copy)]
pub struct Tnk;

impl Problem for Tnk {
    fn n_var(&self) -> usize {
        2
    }
    fn bounds(&self) -> (Vec<f64>, Vec<f64>) {
        (
            vec![0.0, 1e-30],
            vec![std::f64::consts::PI, std::f64::consts::PI],
        )
    }
    fn n_obj(&self) -> usize {
        2
    }
    fn n_constr(&self) -> usize {
        2
    }
    fn evaluate(&self, x: &[f64]) -> Evaluation {
        let (a, b) = (x[0], x[1]);
        Evaluation::constrained(
            vec![a, b],
            vec![
                // x1^2 + x2^2 - 1 - 0.1 cos(16 atan(x1 / x2)) >= 0
                -(a * a + b * b - 1.0 - 0.1 * (16.0 * (a / b).atan()).cos()),
                // (x1 - 0.5)^2 + (x2 - 0.5)^2 <= 0.5
                (a - 0.5).powi(2) + (b - 0.5).powi(2) - 0.5,
            ],
        )
    }
}

/// OSY (Osyczka & Kundu 1995): 6 variables, 6 constraints.
#[derive(Debug, Clone, Copy)]
pub struct Osy;

impl Problem for Osy {
    fn n_var(&self) -> usize {
        6
    }
    fn bounds(&self) -> (Vec<f64>, Vec<f64>) {
        (
            vec![0.0, 0.0, 1.0, 0.0, 1.0, 0.0],
            vec![10.0, 10.0, 5.0, 6.0, 5.0, 10.0],
        )
    }
    fn n_obj(&self) -> usize {
        2
    }
    fn n_constr(&self) -> usize {
        6
    }
    fn evaluate(&self, x: &[f64]) -> Evaluation {
        let f1 = -(25.0 * (x[0] - 2.0).powi(2)
            + (x[1] - 2.0).powi(2)
            + (x[2] - 1.0).powi(2)
            + (x[3] - 4.0).powi(2)
            + (x[4] - 1.0).powi(2));
        let f2 = x.iter().map(|v| v * v).sum();
        Evaluation::constrained(
            vec![f1, f2],
            // each ">= 0" of the paper, negated
            vec![
                -(x[0] + x[1] - 2.0),
                -(6.0 - x[0] - x[1]),
                -(2.0 - x[1] + x[0]),
                -(2.0 - x[0] + 3.0 * x[1]),
                -(4.0 - (x[2] - 3.0).powi(2) - x[3]),
                -((x[4] - 3.0).powi(2) + x[5] - 4.0),
            ],
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn known_feasible_points() {
        // BNH: origin is feasible (25 <= 25, 73 >= 7.7)
        let e = Bnh.evaluate(&[0.0, 0.0]);
        assert!(e.g.iter().all(|&g| g <= 0.0));
        assert_eq!(e.f, vec![0.0, 50.0]);
        // SRN Pareto set x1 = -2.5, x2 = 5 is feasible
        assert!(Srn.evaluate(&[-2.5, 5.0]).g.iter().all(|&g| g <= 0.0));
        // TNK: (1, 0.2) is feasible, (0.1, 0.1) is inside the unit circle
        assert!(Tnk.evaluate(&[1.0, 0.2]).g.iter().all(|&g| g <= 0.0));
        assert!(Tnk.evaluate(&[0.1, 0.1]).g[0] > 0.0);
        // OSY: a point of its front (x1 = 5, x2 = 1, x3 = 1..5 region, x4 = 0, x5 = 5, x6 = 0)
        assert!(
            Osy.evaluate(&[5.0, 1.0, 5.0, 0.0, 5.0, 0.0])
                .g
                .iter()
                .all(|&g| g <= 0.0)
        );
    }
}
