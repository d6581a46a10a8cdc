//! `diagonal`: x = b / diag(A), for matrices with no off-diagonal coefficients (OpenFOAM's
//! `diagonalSolver`; reported as converged with zero residuals and no iterations).

use super::performance::SolverPerformance;
use super::LinearSolver;
use crate::matrix::LduMatrix;

/// The diagonal solver.
#[derive(Debug, Clone)]
pub struct DiagonalSolver {
    field: String,
}

impl DiagonalSolver {
    /// For `field`.
    pub fn new(field: &str) -> Self {
        DiagonalSolver {
            field: field.into(),
        }
    }
}

impl LinearSolver for DiagonalSolver {
    fn solve(&mut self, m: &LduMatrix, x: &mut [f64], b: &[f64]) -> SolverPerformance {
        for ((xi, bi), d) in x.iter_mut().zip(b).zip(&m.diag) {
            *xi = bi / d;
        }
        SolverPerformance {
            solver: "diagonal".into(),
            field: self.field.clone(),
            initial_residual: 0.0,
            final_residual: 0.0,
            n_iterations: 0,
            converged: true,
        }
    }
}
