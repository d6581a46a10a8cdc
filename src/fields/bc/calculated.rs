//! `calculated` / `extrapolatedCalculated`: face values set by whoever computes the field;
//! used implicitly it behaves as the cell value (extrapolated).
//!
//! ```text
//! wall { type calculated; value uniform 0; }
//! ```
//!
//! vic = 1, vbc = 0, gic = 0, gbc = 0 (as zero gradient when it has to enter a matrix).

use super::{BoundaryCondition, PatchCtx};
use crate::fields::FieldValue;

/// Values given from outside.
pub struct Calculated;

impl<T: FieldValue> BoundaryCondition<T> for Calculated {
    fn type_name(&self) -> &str {
        "calculated"
    }
    fn evaluate(&mut self, ctx: &PatchCtx, internal: &[T], values: &mut [T]) {
        for (v, &c) in values.iter_mut().zip(ctx.face_cells()) {
            *v = internal[c as usize];
        }
    }
    fn value_internal_coeffs(&self, ctx: &PatchCtx) -> Vec<T> {
        super::unit_coeffs(ctx.size())
    }
    fn value_boundary_coeffs(&self, ctx: &PatchCtx, _: &[T]) -> Vec<T> {
        vec![T::default(); ctx.size()]
    }
    fn gradient_internal_coeffs(&self, ctx: &PatchCtx) -> Vec<T> {
        vec![T::default(); ctx.size()]
    }
    fn gradient_boundary_coeffs(&self, ctx: &PatchCtx, _: &[T]) -> Vec<T> {
        vec![T::default(); ctx.size()]
    }
}
