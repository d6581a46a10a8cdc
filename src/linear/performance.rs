//! What a solve reports: OpenFOAM's `solverPerformance`, and its convergence test.

use std::fmt;

/// Convergence controls (fvSolution `tolerance`, `relTol`, `maxIter`, `minIter`).
///
/// With the normalised residual |r|₁ / n (see [`crate::linear`]), iterations stop when
///
/// residual < `tolerance`  or  residual < `rel_tol` · initial residual,
///
/// after at least `min_iter` and at most `max_iter` iterations (OpenFOAM's
/// `solverPerformance::checkConvergence`; `rel_tol` counts only when above 10⁻²⁰).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Convergence {
    /// Absolute tolerance on the normalised residual.
    pub tolerance: f64,
    /// Tolerance relative to the initial residual (0: off).
    pub rel_tol: f64,
    /// Iteration limit.
    pub max_iter: usize,
    /// Minimum number of iterations.
    pub min_iter: usize,
}

impl Default for Convergence {
    /// OpenFOAM's defaults: tolerance 1e-6, relTol 0, maxIter 1000, minIter 0.
    fn default() -> Self {
        Convergence {
            tolerance: 1e-6,
            rel_tol: 0.0,
            max_iter: 1000,
            min_iter: 0,
        }
    }
}

impl Convergence {
    /// True when `final_residual` meets the tolerances.
    pub fn converged(&self, initial_residual: f64, final_residual: f64) -> bool {
        final_residual < self.tolerance
            || (self.rel_tol > 1e-20 && final_residual < self.rel_tol * initial_residual)
    }

    /// True while another iteration is due after `n` iterations.
    pub(crate) fn go_on(&self, n: usize, converged: bool) -> bool {
        (n < self.max_iter && !converged) || n < self.min_iter
    }
}

/// The outcome of one linear solve; non-convergence is `converged == false`, not an error.
///
/// Displays as OpenFOAM's log line:
/// `DICPCG:  Solving for p, Initial residual = 1, Final residual = 9.5e-07, No Iterations 42`.
#[derive(Debug, Clone, PartialEq)]
pub struct SolverPerformance {
    /// Solver name as OpenFOAM prints it (`DICPCG`, `GAMG`, `smoothSolver`, ...).
    pub solver: String,
    /// Field name.
    pub field: String,
    /// Normalised residual before the first iteration.
    pub initial_residual: f64,
    /// Normalised residual at the end.
    pub final_residual: f64,
    /// Iterations done (sweeps for `smoothSolver`, V-cycles for GAMG).
    pub n_iterations: usize,
    /// True when the tolerances were met.
    pub converged: bool,
}

/// A number as C++ streams print it by default (`%g`, 6 significant digits), as in OpenFOAM
/// logs: `1`, `0.00123`, `9.87654e-07`.
pub fn format_g(v: f64) -> String {
    if v == 0.0 {
        return "0".into();
    }
    if !v.is_finite() {
        return if v.is_nan() {
            "nan".into()
        } else if v > 0.0 {
            "inf".into()
        } else {
            "-inf".into()
        };
    }
    let sci = format!("{v:.5e}");
    let (mant, exp) = sci.split_once('e').unwrap();
    let exp: i32 = exp.parse().unwrap();
    let trim = |s: &str| -> String {
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s.to_string()
        }
    };
    if !(-4..6).contains(&exp) {
        let sign = if exp < 0 { '-' } else { '+' };
        format!("{}e{sign}{:02}", trim(mant), exp.abs())
    } else {
        let decimals = (5 - exp).max(0) as usize;
        trim(&format!("{v:.decimals$}"))
    }
}

impl fmt::Display for SolverPerformance {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{}:  Solving for {}, Initial residual = {}, Final residual = {}, No Iterations {}",
            self.solver,
            self.field,
            format_g(self.initial_residual),
            format_g(self.final_residual),
            self.n_iterations
        )
    }
}

/// Residuals and iteration count of a solver kernel, before names are attached.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub(crate) struct Outcome {
    pub initial: f64,
    pub final_: f64,
    pub iterations: usize,
    pub converged: bool,
}

impl Outcome {
    /// Attach the names.
    pub fn named(self, solver: &str, field: &str) -> SolverPerformance {
        SolverPerformance {
            solver: solver.into(),
            field: field.into(),
            initial_residual: self.initial,
            final_residual: self.final_,
            n_iterations: self.iterations,
            converged: self.converged,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn formats_like_openfoam() {
        assert_eq!(format_g(1.0), "1");
        assert_eq!(format_g(0.00123), "0.00123");
        assert_eq!(format_g(9.876543e-7), "9.87654e-07");
        assert_eq!(format_g(123456.0), "123456");
        assert_eq!(format_g(1234567.0), "1.23457e+06");
        assert_eq!(format_g(0.5), "0.5");
        assert_eq!(format_g(1e-5), "1e-05");
        assert_eq!(format_g(0.0001), "0.0001");
        let p = SolverPerformance {
            solver: "DICPCG".into(),
            field: "p".into(),
            initial_residual: 1.0,
            final_residual: 9.5e-7,
            n_iterations: 42,
            converged: true,
        };
        assert_eq!(
            p.to_string(),
            "DICPCG:  Solving for p, Initial residual = 1, Final residual = 9.5e-07, No Iterations 42"
        );
    }

    #[test]
    fn convergence_test_is_openfoams() {
        let c = Convergence {
            tolerance: 1e-6,
            rel_tol: 0.1,
            ..Default::default()
        };
        assert!(c.converged(1.0, 9e-7));
        assert!(c.converged(1.0, 0.09));
        assert!(!c.converged(1.0, 0.2));
        let c0 = Convergence::default();
        assert!(!c0.converged(1.0, 0.09));
    }
}
