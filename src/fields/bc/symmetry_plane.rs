//! `symmetryPlane`: mirror symmetry about a plane (OpenFOAM's `symmetryPlane` patch type).
//!
//! ```text
//! centreline
//! {
//!     type            symmetryPlane;
//! }
//! ```
//!
//! As `symmetry`, but with one normal for the whole patch: the mean of the face unit normals,
//! as OpenFOAM's `symmetryPlanePolyPatch` takes it. A patch whose faces are not coplanar is an
//! error (use `symmetry` there). φ_b = ½ (φ_P + R φ_P), R = I − 2 n n; vectors
//! φ_b = φ_P − n (n·φ_P), scalars zero gradient; coefficients vic = 1 − D,
//! vbc = φ_b − vic ⊙ φ_P, gic = −Δ D, gbc = Δ (φ_b − φ_P) + Δ D ⊙ φ_P with
//! D = (|n_x|, |n_y|, |n_z|) (see [`super::basic_symmetry`]).

use super::basic_symmetry::{BasicSymmetry, Normals};
use super::{transform, PatchCtx};
use crate::mesh::Vec3;

/// Largest |n_f − n̄|² of a face normal from the plane normal (OpenFOAM uses SMALL = 1e-15;
/// we allow for the round-off of the face-area computation on large patches).
pub const PLANARITY_TOL: f64 = 1e-10;

/// The plane normal of the patch, or the largest deviation |n_f − n̄|² when not planar.
pub fn plane_normal(ctx: &PatchCtx) -> Result<Vec3, f64> {
    let nf = transform::unit_normals(ctx);
    if nf.is_empty() {
        return Ok(Vec3::zeros());
    }
    let mut n = nf.iter().fold(Vec3::zeros(), |a, b| a + b) / nf.len() as f64;
    let m = n.norm();
    if m > 0.0 {
        n /= m;
    }
    let dev = nf
        .iter()
        .map(|f| (f - n).norm_squared())
        .fold(0.0, f64::max);
    if dev > PLANARITY_TOL {
        Err(dev)
    } else {
        Ok(n)
    }
}

/// The `symmetryPlane` condition with plane normal `n`.
pub fn new(n: Vec3) -> BasicSymmetry {
    BasicSymmetry::new("symmetryPlane", Normals::Plane(n))
}
