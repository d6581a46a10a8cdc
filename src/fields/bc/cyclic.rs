//! `cyclic`: translational periodic coupling; face i of the patch coincides (after the
//! translation) with face i of its `neighbourPatch`.
//!
//! ```text
//! left { type cyclic; }      // boundary file: type cyclic; neighbourPatch right;
//! ```
//!
//! Coupled coefficients (w the coupled weight, Δ the coupled delta coefficient):
//! φ_f = w φ_P + (1 − w) φ_N, so vic = w, vbc = 1 − w (times φ_N);
//! ∂φ/∂n = Δ (φ_N − φ_P), so gic = −Δ, gbc = Δ (times φ_N).

use super::{BoundaryCondition, PatchCtx};
use crate::fields::FieldValue;

/// Translational cyclic coupling.
pub struct Cyclic;

fn splat<T: FieldValue>(x: f64) -> T {
    T::from_components(&vec![x; T::N])
}

impl<T: FieldValue> BoundaryCondition<T> for Cyclic {
    fn type_name(&self) -> &str {
        "cyclic"
    }
    fn evaluate(&mut self, ctx: &PatchCtx, internal: &[T], values: &mut [T]) {
        for (j, f) in ctx.faces().enumerate() {
            let w = ctx.geo.weights[f];
            let p = internal[ctx.mesh.owner[f] as usize];
            let n = internal[ctx.geo.partner_cell[f] as usize];
            values[j] = p.scale(w).add(&n.scale(1.0 - w));
        }
    }
    fn value_internal_coeffs(&self, ctx: &PatchCtx) -> Vec<T> {
        ctx.faces().map(|f| splat(ctx.geo.weights[f])).collect()
    }
    fn value_boundary_coeffs(&self, ctx: &PatchCtx, _: &[T]) -> Vec<T> {
        ctx.faces()
            .map(|f| splat(1.0 - ctx.geo.weights[f]))
            .collect()
    }
    fn gradient_internal_coeffs(&self, ctx: &PatchCtx) -> Vec<T> {
        ctx.faces()
            .map(|f| splat(-ctx.geo.delta_coeffs[f]))
            .collect()
    }
    fn gradient_boundary_coeffs(&self, ctx: &PatchCtx, _: &[T]) -> Vec<T> {
        ctx.faces()
            .map(|f| splat(ctx.geo.delta_coeffs[f]))
            .collect()
    }
    fn coupled(&self) -> bool {
        true
    }
    fn write_value(&self) -> bool {
        false
    }
}
