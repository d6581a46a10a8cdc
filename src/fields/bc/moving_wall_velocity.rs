//! `movingWallVelocity`: the velocity of a wall that moves with the mesh.
//!
//! ```text
//! movingWall
//! {
//!     type            movingWallVelocity;
//!     value           uniform (1 0 0);    // required
//! }
//! ```
//!
//! On a static mesh it is `fixedValue`: vic = 0, vbc = U_b, gic = −Δ, gbc = Δ U_b.
//! OpenFOAM adds, on a moving mesh, the correction that makes the wall's face flux equal the
//! mesh flux (U_b += n (φ_mesh − S·U_b)/|S|); that correction needs the mesh fluxes and comes
//! with the rotating-mesh work (SPEC §5): until then a moving mesh sees the velocity given.

use super::fixed_value::FixedValue;

/// The condition (a fixed value under this name).
pub fn new() -> FixedValue {
    FixedValue::new("movingWallVelocity")
}
