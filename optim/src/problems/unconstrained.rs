use std::f64::consts::PI;

use crate::problem::{Evaluation, Problem};

fn zdt_g(x: &[f64]) -> f64 {
    let n = x.len();
    if n < 2 {
        return 1.0;
    }
    1.0 + 9.0 * x[1..].iter().sum::<f64>() / (n - 1) as f64
}

macro_rules! zdt {
    ($name:ident, $doc:literal, |$f1:ident, $g:ident| $h:expr) => {
        #[doc = $doc]
        #[derive(Debug, Clone, Copy)]
        pub struct $name {
            n_var: usize,
        }

        impl $name {
            /// With `n_var` variables in `[0, 1]` (the standard size is 30).
            pub fn new(n_var: usize) -> Self {
                Self { n_var }
            }
        }

        impl Problem for $name {
            fn n_var(&self) -> usize {
                self.n_var
            }
            fn bounds(&self) -> (Vec<f64>, Vec<f64>) {
                (vec![0.0; self.n_var], vec![1.0; self.n_var])
            }
            fn n_obj(&self) -> usize {
                2
            }
            fn evaluate(&self, x: &[f64]) -> Evaluation {
                let $f1 = x[0];
                let $g = zdt_g(x);
                Evaluation::new(vec![$f1, $g * $h])
            }
        }
    };
}

zdt!(Zdt1, "ZDT1: convex front `f2 = 1 - sqrt(f1)`.", |f1, g| 1.0
    - (f1 / g).sqrt());
zdt!(Zdt2, "ZDT2: non-convex front `f2 = 1 - f1^2`.", |f1, g| 1.0
    - (f1 / g).powi(2));
zdt!(
    Zdt3,
    "ZDT3: disconnected front `f2 = 1 - sqrt(f1) - f1 sin(10 pi f1)`.",
    |f1, g| 1.0 - (f1 / g).sqrt() - (f1 / g) * (10.0 * PI * f1).sin()
);

/// DTLZ2 with two objectives: front on the unit quarter circle.
#[derive(Debug, Clone, Copy)]
pub struct Dtlz2 {
    n_var: usize,
}

impl Dtlz2 {
    /// With `n_var >= 2` variables in `[0, 1]` (standard: 11, i.e. k = 10).
    pub fn new(n_var: usize) -> Self {
        Self { n_var }
    }
}

impl Problem for Dtlz2 {
    fn n_var(&self) -> usize {
        self.n_var
    }
    fn bounds(&self) -> (Vec<f64>, Vec<f64>) {
        (vec![0.0; self.n_var], vec![1.0; self.n_var])
    }
    fn n_obj(&self) -> usize {
        2
    }
    fn evaluate(&self, x: &[f64]) -> Evaluation {
        let g: f64 = x[1..].iter().map(|v| (v - 0.5).powi(2)).sum();
        let a = 0.5 * PI * x[0];
        Evaluation::new(vec![(1.0 + g) * a.cos(), (1.0 + g) * a.sin()])
    }
}
