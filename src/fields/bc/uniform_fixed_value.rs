//! `uniformFixedValue`: a fixed value, the same on every face, given as a function of time.
//!
//! ```text
//! inlet
//! {
//!     type            uniformFixedValue;
//!     uniformValue    constant (1 0 0);                   // required: a Function1
//!     // uniformValue table ((0 (0 0 0)) (1 (1 0 0)));    // linear in t, clamped outside
//!     value           uniform (1 0 0);                    // optional: computed when absent
//! }
//! ```
//!
//! φ_b = uniformValue(t); then fixedValue: vic = 0, vbc = φ_b, gic = −Δ, gbc = Δ φ_b.
//!
//! The solver gives the time with [`BoundaryCondition::set_time`] at the start of each step
//! and `evaluate` (`correct_bcs`) recomputes the value. Until a time is given the face values
//! stay as read; when `value` is absent they are computed at t = 0.

use super::fixed_value::FixedValue;
use super::function1::Function1;
use super::{BoundaryCondition, PatchCtx};
use crate::fields::FieldValue;

/// Time-dependent uniform fixed value.
pub struct UniformFixedValue {
    value: Function1,
    time: Option<f64>,
    fixed: FixedValue,
}

impl UniformFixedValue {
    /// With the function of time (of the field's number of components).
    pub fn new(value: Function1) -> Self {
        UniformFixedValue {
            value,
            time: None,
            fixed: FixedValue::new("uniformFixedValue"),
        }
    }

    /// The value at time `t`.
    pub fn value_at<T: FieldValue>(&self, t: f64) -> T {
        T::from_components(&self.value.value(t))
    }
}

impl<T: FieldValue> BoundaryCondition<T> for UniformFixedValue {
    fn type_name(&self) -> &str {
        "uniformFixedValue"
    }
    fn evaluate(&mut self, _: &PatchCtx, _: &[T], values: &mut [T]) {
        if let Some(t) = self.time {
            values.fill(self.value_at(t));
        }
    }
    fn value_internal_coeffs(&self, ctx: &PatchCtx) -> Vec<T> {
        self.fixed.value_internal_coeffs(ctx)
    }
    fn value_boundary_coeffs(&self, ctx: &PatchCtx, values: &[T]) -> Vec<T> {
        self.fixed.value_boundary_coeffs(ctx, values)
    }
    fn gradient_internal_coeffs(&self, ctx: &PatchCtx) -> Vec<T> {
        self.fixed.gradient_internal_coeffs(ctx)
    }
    fn gradient_boundary_coeffs(&self, ctx: &PatchCtx, values: &[T]) -> Vec<T> {
        self.fixed.gradient_boundary_coeffs(ctx, values)
    }
    fn fixes_value(&self) -> bool {
        true
    }
    fn set_time(&mut self, t: f64) {
        self.time = Some(t);
    }
}
