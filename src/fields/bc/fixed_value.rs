//! `fixedValue` (also `noSlip` with value 0 and `movingWallVelocity` on a static mesh):
//! φ_b given.
//!
//! ```text
//! movingWall { type fixedValue; value uniform (1 0 0); }
//! fixedWalls { type noSlip; }
//! ```
//!
//! vic = 0, vbc = φ_b, gic = −Δ, gbc = Δ φ_b (Δ the boundary delta coefficient).

use super::{BoundaryCondition, PatchCtx};
use crate::fields::FieldValue;

/// Fixed face values.
pub struct FixedValue {
    name: &'static str,
}

impl FixedValue {
    /// With the OpenFOAM type name it was read as.
    pub fn new(name: &'static str) -> Self {
        FixedValue { name }
    }
}

impl<T: FieldValue> BoundaryCondition<T> for FixedValue {
    fn type_name(&self) -> &str {
        self.name
    }
    fn evaluate(&mut self, _: &PatchCtx, _: &[T], _: &mut [T]) {}
    fn value_internal_coeffs(&self, ctx: &PatchCtx) -> Vec<T> {
        vec![T::default(); ctx.size()]
    }
    fn value_boundary_coeffs(&self, _: &PatchCtx, values: &[T]) -> Vec<T> {
        values.to_vec()
    }
    fn gradient_internal_coeffs(&self, ctx: &PatchCtx) -> Vec<T> {
        let one = super::unit_coeffs::<T>(1)[0];
        ctx.delta_coeffs().iter().map(|&d| one.scale(-d)).collect()
    }
    fn gradient_boundary_coeffs(&self, ctx: &PatchCtx, values: &[T]) -> Vec<T> {
        ctx.delta_coeffs()
            .iter()
            .zip(values)
            .map(|(&d, v)| v.scale(d))
            .collect()
    }
    fn fixes_value(&self) -> bool {
        true
    }
    fn write_value(&self) -> bool {
        self.name != "noSlip"
    }
}
