//! `fixedGradient`: the face-normal gradient is given, g = (∂φ/∂n)_b, so
//! φ_b = φ_P + g/Δ (Δ the boundary delta coefficient).
//!
//! ```text
//! heatedWall
//! {
//!     type            fixedGradient;
//!     gradient        uniform 10;     // required
//!     value           uniform 300;    // optional: recomputed from the cell values
//! }
//! ```
//!
//! vic = 1, vbc = g/Δ, gic = 0, gbc = g.
//!
//! As in OpenFOAM, `value` is not used: the face values are evaluated from the cell values and
//! the gradient. The same type serves `fixedFluxPressure` (see
//! [`super::fixed_flux_pressure`]), whose gradient the solver sets with
//! [`BoundaryCondition::set_gradient`].

use super::transform::{from_flat, to_flat};
use super::{BoundaryCondition, PatchCtx};
use crate::fields::vol_field::field_items;
use crate::fields::FieldValue;
use crate::io::foam::Item;

/// Fixed normal gradient.
pub struct FixedGradient {
    name: &'static str,
    /// Gradient per face, flat components.
    gradient: Vec<f64>,
}

impl FixedGradient {
    /// With the OpenFOAM type name it was read as and the gradient per face.
    pub fn new<T: FieldValue>(name: &'static str, gradient: &[T]) -> Self {
        FixedGradient {
            name,
            gradient: to_flat(gradient),
        }
    }

    /// The gradient per face.
    pub fn gradient<T: FieldValue>(&self) -> Vec<T> {
        from_flat(&self.gradient)
    }
}

impl<T: FieldValue> BoundaryCondition<T> for FixedGradient {
    fn type_name(&self) -> &str {
        self.name
    }
    fn evaluate(&mut self, ctx: &PatchCtx, internal: &[T], values: &mut [T]) {
        let g = self.gradient::<T>();
        for (((v, &c), g), &d) in values
            .iter_mut()
            .zip(ctx.face_cells())
            .zip(&g)
            .zip(ctx.delta_coeffs())
        {
            *v = internal[c as usize].add(&g.scale(1.0 / d));
        }
    }
    fn value_internal_coeffs(&self, ctx: &PatchCtx) -> Vec<T> {
        super::unit_coeffs(ctx.size())
    }
    fn value_boundary_coeffs(&self, ctx: &PatchCtx, _: &[T]) -> Vec<T> {
        self.gradient::<T>()
            .iter()
            .zip(ctx.delta_coeffs())
            .map(|(g, &d)| g.scale(1.0 / d))
            .collect()
    }
    fn gradient_internal_coeffs(&self, ctx: &PatchCtx) -> Vec<T> {
        vec![T::default(); ctx.size()]
    }
    fn gradient_boundary_coeffs(&self, _: &PatchCtx, _: &[T]) -> Vec<T> {
        self.gradient::<T>()
    }
    fn set_gradient(&mut self, gradient: &[T]) {
        if gradient.len() * T::N == self.gradient.len() {
            self.gradient = to_flat(gradient);
        }
    }
    fn write_entries(&self) -> Vec<(String, Vec<Item>)> {
        vec![("gradient".into(), field_items(&self.gradient::<T>()))]
    }
}
