//! Solve one scalar system with the solver fvSolution names for the field. Solver objects
//! (workspace, GAMG agglomeration) are kept per field and control set and reused every
//! time step.

use crate::case::SolverControls;
use crate::io::foam::FoamError;
use crate::linear::{self, LinearSolver, SolverPerformance};
use crate::matrix::LduMatrix;
use std::collections::HashMap;
use std::sync::Mutex;

/// Linear solvers of a run, by field and fvSolution entry.
#[derive(Default)]
pub struct SolverCache {
    solvers: Mutex<HashMap<String, Box<dyn LinearSolver>>>,
}

impl SolverCache {
    /// Forget every solver (the matrix pattern changed: a re-stitched mesh).
    pub fn clear(&self) {
        self.solvers
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .clear();
    }

    /// Solve `m x = b` for `field` with `controls` (entry `entry` of fvSolution's solvers).
    pub fn solve(
        &self,
        m: &LduMatrix,
        x: &mut [f64],
        b: &[f64],
        controls: &SolverControls,
        field: &str,
        entry: &str,
    ) -> Result<SolverPerformance, FoamError> {
        // the kind of matrix is part of the key: a matrix that was diagonal (or symmetric)
        // on one call may not be on the next (a field at rest that starts to move)
        let kind = if m.upper.iter().chain(&m.lower).all(|&v| v == 0.0) {
            "diagonal"
        } else if m.symmetric() {
            "symmetric"
        } else {
            "asymmetric"
        };
        let key = format!("{field}/{entry}/{}/{kind}", m.n());
        let mut map = self.solvers.lock().unwrap_or_else(|e| e.into_inner());
        if !map.contains_key(&key) {
            let s = linear::select(controls, field, m).map_err(|e| {
                FoamError::content(
                    controls.dict.location("solver"),
                    strip_location(&e.to_string()),
                )
            })?;
            map.insert(key.clone(), s);
        }
        Ok(map.get_mut(&key).expect("inserted").solve(m, x, b))
    }
}

/// The linear layer's messages already start with `file:line: `; keep them once.
fn strip_location(msg: &str) -> String {
    match msg.split_once(": ") {
        Some((loc, rest)) if loc.contains(':') && !loc.contains(' ') => rest.to_string(),
        _ => msg.to_string(),
    }
}

/// Select and run a solver once (no reuse).
pub fn solve_scalar(
    m: &LduMatrix,
    x: &mut [f64],
    b: &[f64],
    controls: &SolverControls,
    field: &str,
) -> Result<SolverPerformance, FoamError> {
    SolverCache::default().solve(m, x, b, controls, field, field)
}
