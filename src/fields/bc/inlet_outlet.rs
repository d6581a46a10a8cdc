//! `inletOutlet`: zero gradient where the flux leaves the domain, the fixed `inletValue` where
//! it enters; switched face by face on the sign of the patch flux φ (OpenFOAM's mixed
//! condition with refValue = inletValue, refGrad = 0, valueFraction w = 1 − pos0(φ)).
//!
//! ```text
//! outlet
//! {
//!     type            inletOutlet;
//!     inletValue      uniform 0;      // required
//!     phi             phi;            // optional: name of the flux (default phi)
//!     value           uniform 0;      // optional: inletValue when absent
//! }
//! ```
//!
//! With w = 1 where φ < 0 (inflow), 0 where φ ≥ 0 (outflow):
//!
//! * φ_b = w φ_in + (1 − w) φ_P,
//! * vic = 1 − w, vbc = w φ_in, gic = −w Δ, gbc = w Δ φ_in.
//!
//! The flux comes from the solver through [`BoundaryCondition::set_flux`] (see
//! [`super::hooks::set_flux`]); until it has been given, w = 0 (OpenFOAM's initial
//! valueFraction) and `evaluate` keeps the face values as read, so the value read from a
//! restart file survives construction. Fixes the value (mixed) but is assignable, as in
//! OpenFOAM.

use super::transform::{from_flat, to_flat};
use super::{BoundaryCondition, PatchCtx};
use crate::fields::FieldValue;

/// Flux-switched inlet/outlet.
pub struct InletOutlet {
    /// inletValue per face, flat.
    inlet_value: Vec<f64>,
    /// The patch flux, once given.
    flux: Option<Vec<f64>>,
}

impl InletOutlet {
    /// With the inlet value per face.
    pub fn new<T: FieldValue>(inlet_value: &[T]) -> Self {
        InletOutlet {
            inlet_value: to_flat(inlet_value),
            flux: None,
        }
    }

    /// valueFraction per face: 1 for inflow (φ < 0), 0 otherwise or while no flux is known.
    pub fn value_fraction(&self, n: usize) -> Vec<f64> {
        match &self.flux {
            Some(f) if f.len() == n => f.iter().map(|&p| if p < 0.0 { 1.0 } else { 0.0 }).collect(),
            _ => vec![0.0; n],
        }
    }
}

impl<T: FieldValue> BoundaryCondition<T> for InletOutlet {
    fn type_name(&self) -> &str {
        "inletOutlet"
    }
    fn evaluate(&mut self, ctx: &PatchCtx, internal: &[T], values: &mut [T]) {
        if self.flux.is_none() {
            return;
        }
        let w = self.value_fraction(ctx.size());
        let vin: Vec<T> = from_flat(&self.inlet_value);
        for (j, (v, &c)) in values.iter_mut().zip(ctx.face_cells()).enumerate() {
            *v = vin[j]
                .scale(w[j])
                .add(&internal[c as usize].scale(1.0 - w[j]));
        }
    }
    fn value_internal_coeffs(&self, ctx: &PatchCtx) -> Vec<T> {
        let one = super::unit_coeffs::<T>(1)[0];
        self.value_fraction(ctx.size())
            .iter()
            .map(|w| one.scale(1.0 - w))
            .collect()
    }
    fn value_boundary_coeffs(&self, ctx: &PatchCtx, _: &[T]) -> Vec<T> {
        let vin: Vec<T> = from_flat(&self.inlet_value);
        self.value_fraction(ctx.size())
            .iter()
            .zip(&vin)
            .map(|(&w, v)| v.scale(w))
            .collect()
    }
    fn gradient_internal_coeffs(&self, ctx: &PatchCtx) -> Vec<T> {
        let one = super::unit_coeffs::<T>(1)[0];
        self.value_fraction(ctx.size())
            .iter()
            .zip(ctx.delta_coeffs())
            .map(|(w, d)| one.scale(-w * d))
            .collect()
    }
    fn gradient_boundary_coeffs(&self, ctx: &PatchCtx, _: &[T]) -> Vec<T> {
        let vin: Vec<T> = from_flat(&self.inlet_value);
        self.value_fraction(ctx.size())
            .iter()
            .zip(ctx.delta_coeffs())
            .zip(&vin)
            .map(|((&w, &d), v)| v.scale(w * d))
            .collect()
    }
    fn fixes_value(&self) -> bool {
        true
    }
    fn assignable(&self) -> bool {
        true
    }
    fn set_flux(&mut self, flux: &[f64]) {
        self.flux = Some(flux.to_vec());
    }
}
