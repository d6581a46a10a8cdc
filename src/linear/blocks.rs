//! Fixed cell blocks for the sequential-by-nature kernels (Gauss-Seidel, DIC, DILU).
//!
//! A Gauss-Seidel sweep or an incomplete-factorisation solve is a recurrence along the cell
//! order. granfoam runs these kernels on consecutive blocks of [`BLOCK`] cells, in parallel,
//! coupling the blocks explicitly through values from the start of the sweep — exactly what
//! OpenFOAM does in a decomposed run, where each processor sweeps its own cells and the
//! processor interfaces are updated Jacobi-fashion. The block size is a constant, not the
//! thread count, so results are the same for any number of threads; a matrix with at most
//! `BLOCK` rows is one block, and there the kernels are OpenFOAM's sequential ones.

/// Cells per block.
pub(crate) const BLOCK: usize = if cfg!(test) { 1000 } else { 32768 };
