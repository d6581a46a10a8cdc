//! Linear solvers for [`LduMatrix`] systems A x = b, selected from fvSolution with OpenFOAM's
//! names and keywords.
//!
//! | `solver`       | matrices    | keywords |
//! |----------------|-------------|----------|
//! | `PCG`          | symmetric   | `preconditioner` DIC, FDIC, diagonal, none, GAMG (OpenFOAM's GAMGPreconditioner: `nVcycles` V-cycles a preconditioning, default 2, and GAMG's keywords in the preconditioner's dictionary; logged as `GAMGPCG`) |
//! | `PBiCGStab`    | both        | `preconditioner` DIC (symmetric), DILU (asymmetric), diagonal, none |
//! | `PBiCG`        | asymmetric  | `preconditioner` DILU, diagonal, none |
//! | `smoothSolver` | both        | `smoother` GaussSeidel, symGaussSeidel, nonBlockingGaussSeidel, DIC/FDIC/DICGaussSeidel (symmetric), DILU/DILUGaussSeidel (asymmetric); `nSweeps` |
//! | `GAMG`         | both        | `smoother` (as above), `nPreSweeps`, `nPostSweeps`, `nFinestSweeps`, `nCellsInCoarsestLevel`, `mergeLevels`, `agglomerator` (faceAreaPair, algebraicPair), `cacheAgglomeration`, `scaleCorrection`, `directSolveCoarsest`, … |
//!
//! plus `tolerance`, `relTol`, `maxIter`, `minIter` for all ([`Convergence`]). A diagonal
//! matrix is solved directly ([`DiagonalSolver`]) whatever the entry names, as in OpenFOAM.
//!
//! **Residual.** As in OpenFOAM, convergence is judged on the normalised residual
//!
//! res = Σᵢ |bᵢ − (A x)ᵢ| / n,   n = Σᵢ ( |(A x)ᵢ − (A x̄)ᵢ| + |bᵢ − (A x̄)ᵢ| ) + 10⁻²⁰,
//!
//! with x̄ the average of the initial x (`lduMatrix::solver::normFactor`), so `tolerance` and
//! `relTol` mean what they mean in OpenFOAM. A solve returns a [`SolverPerformance`] (which
//! prints OpenFOAM's log line); not converging within `maxIter` is `converged == false`, never
//! a panic or an error.
//!
//! **Parallelism.** Products, vector updates and reductions are rayon-parallel with fixed
//! chunking (`linear/par.rs`): results are bit-identical for any number of threads. Gauss-Seidel and
//! the DIC/DILU recurrences run on fixed blocks of cells in parallel, coupled between blocks as
//! between processors of a decomposed OpenFOAM run (`linear/blocks.rs`); on matrices of one block
//! they are OpenFOAM's sequential algorithms.
//!
//! ```
//! use granfoam::linear::{LinearSolver, Pcg, PcgParams};
//! # use granfoam::matrix::{LduAddressing, LduMatrix};
//! # use std::sync::Arc;
//! # let addr = Arc::new(LduAddressing::new(3, vec![0, 1], vec![1, 2]));
//! # let mut m = LduMatrix::new(addr);
//! # m.diag = vec![2.0, 2.0, 2.0]; m.lower = vec![-1.0, -1.0]; m.upper = vec![-1.0, -1.0];
//! let mut solver = Pcg::new("p", PcgParams::default());
//! let mut x = vec![0.0; 3];
//! let perf = solver.solve(&m, &mut x, &[1.0, 0.0, 1.0]);
//! assert!(perf.converged);
//! println!("{perf}"); // DICPCG:  Solving for p, Initial residual = 1, ...
//! ```

pub(crate) mod blocks;
pub(crate) mod csr;
pub mod diagonal;
pub mod gamg;
pub(crate) mod par;
pub mod pbicg;
pub mod pbicgstab;
pub mod pcg;
pub mod performance;
pub mod preconditioner;
pub mod smooth;
pub mod smoother;
pub(crate) mod team;

mod select;
#[cfg(test)]
pub(crate) mod test_util;
#[cfg(test)]
mod tests;

pub use diagonal::DiagonalSolver;
pub use gamg::{face_area_pair_weights, Agglomerator, Gamg, GamgParams};
pub use pbicg::{PBiCG, PBiCGParams};
pub use pbicgstab::{PBiCGStab, PBiCGStabParams};
pub use pcg::{GamgPcg, Pcg, PcgParams};
pub use performance::{Convergence, SolverPerformance};
pub use preconditioner::PreconditionerKind;
pub use select::{select, select_with, LinearError};
pub use smooth::{SmoothSolver, SmoothSolverParams};
pub use smoother::SmootherKind;

use crate::matrix::LduMatrix;

/// A linear solver: solves A x = b from the given x, reusing its workspace (and, for GAMG,
/// its agglomeration) across calls.
pub trait LinearSolver: Send {
    /// Solve `m` x = `b`, starting from and overwriting `x`. Non-convergence is reported in
    /// the returned performance. Panics only when `x` or `b` do not have `m.n()` entries.
    fn solve(&mut self, m: &LduMatrix, x: &mut [f64], b: &[f64]) -> SolverPerformance;

    /// Does ahead, for the next matrix on `addr`, the work that depends on its addressing
    /// alone (GAMG's coarse levels of a re-stitched mesh), so that a solve on it, later and
    /// maybe on another thread, takes it instead of doing it; the solve's result is the same
    /// bit for bit. Nothing by default.
    fn prepare_addressing(&mut self, addr: &crate::matrix::LduAddressing) {
        let _ = addr;
    }
}
