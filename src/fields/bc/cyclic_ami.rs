//! `cyclicAMI`: a side of a non-conformal interface.
//!
//! ```text
//! AMI1 { type cyclicAMI; value $internalField; }
//! ```
//!
//! granfoam replaces the interface by sub-faces that are internal faces of the stitched mesh
//! (see [`crate::nonconformal`]); the patch's own faces keep zero area there and take no part
//! in any operator. Their values (written for post-processing) are the adjacent cell values:
//! vic = 1, vbc = 0, gic = 0, gbc = 0 (all multiplied by a zero area).

use super::{BoundaryCondition, PatchCtx};
use crate::fields::FieldValue;

/// The interface side.
pub struct CyclicAmi;

impl<T: FieldValue> BoundaryCondition<T> for CyclicAmi {
    fn type_name(&self) -> &str {
        "cyclicAMI"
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
    fn assignable(&self) -> bool {
        true
    }
}
