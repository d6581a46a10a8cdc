//! `zeroGradient`: ∂φ/∂n = 0, so φ_b = φ_P.
//!
//! ```text
//! outlet { type zeroGradient; }
//! ```
//!
//! vic = 1, vbc = 0, gic = 0, gbc = 0.

use super::{BoundaryCondition, PatchCtx};
use crate::fields::FieldValue;

/// Zero normal gradient.
pub struct ZeroGradient;

impl<T: FieldValue> BoundaryCondition<T> for ZeroGradient {
    fn type_name(&self) -> &str {
        "zeroGradient"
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
    fn write_value(&self) -> bool {
        false
    }
}
