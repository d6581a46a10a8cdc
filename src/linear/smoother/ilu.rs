//! DIC / DILU smoothing (OpenFOAM's `DICSmoother`, `DILUSmoother`):
//!
//! x ← x + M⁻¹ (b − A x),   M = (D + L) D⁻¹ (D + U)
//!
//! per sweep, with the factorisation of [`crate::linear::preconditioner::dilu`].

use crate::linear::csr::{Csr, Op};
use crate::linear::par::{self, Partials};
use crate::linear::preconditioner::dilu::DiagonalIlu;

/// Factorisation and residual buffers.
#[derive(Debug, Clone)]
pub(crate) struct IluSmoother {
    ilu: DiagonalIlu,
    r: Vec<f64>,
    w: Vec<f64>,
}

impl IluSmoother {
    /// With `block` cells per factorisation block.
    pub fn new(block: usize) -> Self {
        IluSmoother {
            ilu: DiagonalIlu::new(block),
            r: Vec::new(),
            w: Vec::new(),
        }
    }

    /// Factorise `a`.
    pub fn factor(&mut self, a: &Csr) {
        self.ilu.factor(a);
    }

    /// `sweeps` sweeps.
    pub fn smooth(
        &mut self,
        op: &Op,
        x: &mut [f64],
        b: &[f64],
        sweeps: usize,
        parts: &mut Partials,
    ) {
        let n = op.n();
        self.r.resize(n, 0.0);
        self.w.resize(n, 0.0);
        for _ in 0..sweeps {
            op.residual_mag(x, b, &mut self.r, parts);
            self.ilu.apply(op.a, &self.r, &mut self.w, false);
            let w = &self.w;
            par::map_chunks1::<(), _>(x, parts, |s, xc| {
                for (i, v) in xc.iter_mut().enumerate() {
                    *v += w[s + i];
                }
            });
        }
    }
}
