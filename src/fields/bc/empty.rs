//! `empty`: the front and back of a one-cell-thick 2-D mesh; takes no part in the
//! discretisation (no values, no coefficients).
//!
//! ```text
//! frontAndBack { type empty; }
//! ```

use super::{BoundaryCondition, PatchCtx};
use crate::fields::FieldValue;

/// The 2-D patch.
pub struct Empty;

impl<T: FieldValue> BoundaryCondition<T> for Empty {
    fn type_name(&self) -> &str {
        "empty"
    }
    fn evaluate(&mut self, _: &PatchCtx, _: &[T], _: &mut [T]) {}
    fn value_internal_coeffs(&self, _: &PatchCtx) -> Vec<T> {
        vec![]
    }
    fn value_boundary_coeffs(&self, _: &PatchCtx, _: &[T]) -> Vec<T> {
        vec![]
    }
    fn gradient_internal_coeffs(&self, _: &PatchCtx) -> Vec<T> {
        vec![]
    }
    fn gradient_boundary_coeffs(&self, _: &PatchCtx, _: &[T]) -> Vec<T> {
        vec![]
    }
    fn is_empty(&self) -> bool {
        true
    }
    fn write_value(&self) -> bool {
        false
    }
}
