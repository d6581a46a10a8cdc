//! Solve one scalar system with the solver fvSolution names for the field.
//! (Temporary: waits for crate::linear.)

use crate::case::SolverControls;
use crate::io::foam::FoamError;
use crate::matrix::LduMatrix;

/// Placeholder until the linear solvers land.
pub struct SolverPerformance;
impl std::fmt::Display for SolverPerformance {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "")
    }
}

/// Not yet available.
pub fn solve_scalar(
    _: &LduMatrix,
    _: &mut [f64],
    _: &[f64],
    c: &SolverControls,
    _: &str,
) -> Result<SolverPerformance, FoamError> {
    Err(FoamError::content(
        c.dict.location("solver"),
        "linear solvers not built yet",
    ))
}
