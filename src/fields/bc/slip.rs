//! `slip`: an impermeable wall without friction. Vectors lose their normal component and keep
//! the tangential one (zero gradient); scalars and other rotation-invariant values are zero
//! gradient.
//!
//! ```text
//! walls
//! {
//!     type            slip;
//! }
//! ```
//!
//! φ_b = φ_P − n (n·φ_P) for vectors, φ_b = φ_P for scalars; coefficients, with
//! D = (|n_x|, |n_y|, |n_z|) (0 for scalars):
//! vic = 1 − D, vbc = φ_b − vic ⊙ φ_P, gic = −Δ D, gbc = Δ (φ_b − φ_P) + Δ D ⊙ φ_P
//! (derivation in [`super::basic_symmetry`]). `value` is neither needed nor written. Not
//! assignable: a solver constraining HbyA takes these face values (zero normal flux).

use super::basic_symmetry::{BasicSymmetry, Normals};

/// The `slip` condition (per-face normals).
pub fn new() -> BasicSymmetry {
    BasicSymmetry::new("slip", Normals::PerFace)
}
