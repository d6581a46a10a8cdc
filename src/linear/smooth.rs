//! `smoothSolver`: repeated smoother sweeps until convergence (OpenFOAM's `smoothSolver`).
//!
//! x ← S^{nSweeps}(x) until |b − A x|₁ / n meets the controls, checking the residual every
//! `nSweeps` sweeps; the iteration count is the number of sweeps. A negative `nSweeps` does
//! −nSweeps sweeps without any residual evaluation (reported with zero residuals and
//! `converged = true`).

use super::csr::{Loaded, Op};
use super::par::Partials;
use super::performance::{Convergence, Outcome, SolverPerformance};
use super::smoother::{Smoother, SmootherKind};
use super::{blocks, LinearSolver};
use crate::matrix::LduMatrix;

/// Parameters of [`SmoothSolver`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SmoothSolverParams {
    /// Tolerances and iteration limits (counted in sweeps).
    pub convergence: Convergence,
    /// The smoother.
    pub smoother: SmootherKind,
    /// Sweeps between residual checks (`nSweeps`, default 1; negative: fixed sweeps).
    pub n_sweeps: i64,
}

impl Default for SmoothSolverParams {
    fn default() -> Self {
        SmoothSolverParams {
            convergence: Convergence::default(),
            smoother: SmootherKind::SymGaussSeidel,
            n_sweeps: 1,
        }
    }
}

/// Smoother iterations to convergence (OpenFOAM `solver smoothSolver;`).
#[derive(Debug)]
pub struct SmoothSolver {
    field: String,
    params: SmoothSolverParams,
    loaded: Loaded,
    smoother: Smoother,
    ax: Vec<f64>,
    r: Vec<f64>,
    parts: Partials,
}

impl SmoothSolver {
    /// A smooth solver for `field`.
    pub fn new(field: &str, params: SmoothSolverParams) -> Self {
        SmoothSolver {
            field: field.into(),
            params,
            loaded: Loaded::default(),
            smoother: Smoother::new(params.smoother, blocks::BLOCK),
            ax: Vec::new(),
            r: Vec::new(),
            parts: Partials::default(),
        }
    }
}

impl LinearSolver for SmoothSolver {
    fn solve(&mut self, m: &LduMatrix, x: &mut [f64], b: &[f64]) -> SolverPerformance {
        assert_eq!(x.len(), m.n(), "smoothSolver: x has the wrong length");
        assert_eq!(b.len(), m.n(), "smoothSolver: b has the wrong length");
        let parts = &mut self.parts;
        self.loaded.load(m, parts);
        let a = self.loaded.csr.as_ref().unwrap();
        let op = Op {
            a,
            interfaces: &m.interfaces,
        };
        self.smoother.update(a);
        let conv = self.params.convergence;
        let ns = self.params.n_sweeps;
        let out = if ns < 0 {
            self.smoother
                .smooth(&op, x, b, ns.unsigned_abs() as usize, parts);
            Outcome {
                initial: 0.0,
                final_: 0.0,
                iterations: ns.unsigned_abs() as usize,
                converged: true,
            }
        } else {
            let ns = ns.max(1) as usize;
            let n = m.n();
            self.ax.resize(n, 0.0);
            self.r.resize(n, 0.0);
            op.amul(x, &mut self.ax, parts);
            let norm = op.norm_factor(x, b, &self.ax, parts);
            let init = op.residual_mag(x, b, &mut self.r, parts) / norm;
            let mut out = Outcome {
                initial: init,
                final_: init,
                iterations: 0,
                converged: conv.converged(init, init),
            };
            if conv.min_iter > 0 || !out.converged {
                loop {
                    self.smoother.smooth(&op, x, b, ns, parts);
                    out.final_ = op.residual_mag(x, b, &mut self.r, parts) / norm;
                    out.iterations += ns;
                    out.converged = conv.converged(out.initial, out.final_);
                    if !conv.go_on(out.iterations, out.converged) {
                        break;
                    }
                }
            }
            out
        };
        out.named("smoothSolver", &self.field)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::linear::test_util::*;

    #[test]
    fn smoothers_converge() {
        let (cd, _) = convection_diffusion(8, 6, 5, 10.0);
        let (po, _) = poisson_box(8, 6, 5);
        let cases = [
            (&cd, SmootherKind::GaussSeidel),
            (&cd, SmootherKind::SymGaussSeidel),
            (&cd, SmootherKind::Dilu),
            (&cd, SmootherKind::DiluGaussSeidel),
            (&po, SmootherKind::GaussSeidel),
            (&po, SmootherKind::SymGaussSeidel),
            (&po, SmootherKind::Dic),
            (&po, SmootherKind::DicGaussSeidel),
        ];
        for (m, k) in cases {
            let xr = reference_field(m.n());
            let b = rhs_of(m, &xr);
            let mut s = SmoothSolver::new(
                "T",
                SmoothSolverParams {
                    convergence: Convergence {
                        tolerance: 1e-10,
                        max_iter: 20000,
                        ..Default::default()
                    },
                    smoother: k,
                    n_sweeps: 2,
                },
            );
            let mut x = vec![0.0; m.n()];
            let perf = s.solve(m, &mut x, &b);
            assert!(perf.converged, "{k:?}: {perf}");
            assert_eq!(perf.n_iterations % 2, 0);
            assert!(rel_err(&x, &xr) < 1e-6, "{k:?}: {}", rel_err(&x, &xr));
        }
    }
}
