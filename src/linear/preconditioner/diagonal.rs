//! Jacobi preconditioning: M = diag(A), w_P = r_P / a_PP (OpenFOAM's `diagonalPreconditioner`).

use crate::linear::csr::Csr;
use crate::linear::par::{self, Partials};

/// The reciprocal diagonal.
#[derive(Debug, Clone, Default)]
pub(crate) struct Jacobi {
    rd: Vec<f64>,
}

impl Jacobi {
    /// 1/a_PP for `a`.
    pub fn update(&mut self, a: &Csr, parts: &mut Partials) {
        self.rd.resize(a.n(), 0.0);
        let d = &a.diag;
        par::map_chunks1::<(), _>(&mut self.rd, parts, |s, c| {
            for (i, v) in c.iter_mut().enumerate() {
                *v = 1.0 / d[s + i];
            }
        });
    }

    /// w = M⁻¹ r.
    pub fn apply(&self, r: &[f64], w: &mut [f64], parts: &mut Partials) {
        let rd = &self.rd;
        par::map_chunks1::<(), _>(w, parts, |s, c| {
            for (i, v) in c.iter_mut().enumerate() {
                *v = rd[s + i] * r[s + i];
            }
        });
    }
}
