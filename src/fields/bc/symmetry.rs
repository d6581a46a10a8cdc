//! `symmetry`: mirror symmetry about each face's plane (for patches that need not be planar;
//! OpenFOAM's `symmetry` patch type).
//!
//! ```text
//! sides
//! {
//!     type            symmetry;
//! }
//! ```
//!
//! φ_b = ½ (φ_P + R φ_P), R = I − 2 n n with n each face's unit normal: for vectors
//! φ_b = φ_P − n (n·φ_P), scalars zero gradient. Coefficients as `slip`:
//! vic = 1 − D, vbc = φ_b − vic ⊙ φ_P, gic = −Δ D, gbc = Δ (φ_b − φ_P) + Δ D ⊙ φ_P,
//! D = (|n_x|, |n_y|, |n_z|) (see [`super::basic_symmetry`]). `value` is not written.

use super::basic_symmetry::{BasicSymmetry, Normals};

/// The `symmetry` condition (per-face normals).
pub fn new() -> BasicSymmetry {
    BasicSymmetry::new("symmetry", Normals::PerFace)
}
