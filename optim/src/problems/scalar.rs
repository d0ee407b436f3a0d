use crate::pso::ScalarProblem;

/// Sphere `sum (x_i - c_i)^2` in a box; the minimum is `c` clamped into the box.
#[derive(Debug, Clone)]
pub struct Sphere {
    /// Centre.
    pub centre: Vec<f64>,
    /// Lower bounds.
    pub xl: Vec<f64>,
    /// Upper bounds.
    pub xu: Vec<f64>,
}

impl ScalarProblem for Sphere {
    fn bounds(&self) -> (Vec<f64>, Vec<f64>) {
        (self.xl.clone(), self.xu.clone())
    }
    fn evaluate(&self, x: &[f64]) -> f64 {
        x.iter()
            .zip(&self.centre)
            .map(|(a, c)| (a - c).powi(2))
            .sum()
    }
}

/// Rosenbrock `sum 100 (x_{i+1} - x_i^2)^2 + (1 - x_i)^2` on `[-5, 10]^n`; minimum 0 at `1`.
#[derive(Debug, Clone, Copy)]
pub struct Rosenbrock {
    /// Dimension.
    pub n: usize,
}

impl ScalarProblem for Rosenbrock {
    fn bounds(&self) -> (Vec<f64>, Vec<f64>) {
        (vec![-5.0; self.n], vec![10.0; self.n])
    }
    fn evaluate(&self, x: &[f64]) -> f64 {
        x.windows(2)
            .map(|w| 100.0 * (w[1] - w[0] * w[0]).powi(2) + (1.0 - w[0]).powi(2))
            .sum()
    }
}
