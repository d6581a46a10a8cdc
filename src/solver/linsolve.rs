//! Solve one scalar system with the solver fvSolution names for the field.

use crate::case::SolverControls;
use crate::io::foam::FoamError;
use crate::linear::{self, SolverPerformance};
use crate::matrix::LduMatrix;

/// Select and run the linear solver; a selection error names fvSolution's entry.
pub fn solve_scalar(
    m: &LduMatrix,
    x: &mut [f64],
    b: &[f64],
    controls: &SolverControls,
    field: &str,
) -> Result<SolverPerformance, FoamError> {
    let mut s = linear::select(controls, field, m)
        .map_err(|e| FoamError::content(controls.dict.location("solver"), e.to_string()))?;
    Ok(s.solve(m, x, b))
}
