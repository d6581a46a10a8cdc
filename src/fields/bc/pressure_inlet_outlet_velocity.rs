//! `pressureInletOutletVelocity`: velocity on a boundary where the pressure is given. Zero
//! gradient for outflow; for inflow the normal component comes from the cell value (zero
//! normal gradient) and the tangential components are fixed: to the tangential part of
//! `tangentialVelocity` when given, else to zero (OpenFOAM's direction-mixed condition with
//! refValue = t − n (n·t), refGrad = 0, valueFraction V = neg(φ) (I − n n)).
//!
//! ```text
//! atmosphere
//! {
//!     type            pressureInletOutletVelocity;
//!     phi             phi;                    // optional (default phi)
//!     tangentialVelocity uniform (0 0 0);     // optional
//!     value           uniform (0 0 0);        // optional: the cell values when absent
//! }
//! ```
//!
//! φ_b = V·U_ref + (I − V)·U_P: inflow U_b = U_ref + n (n·U_P), outflow U_b = U_P.
//! Coefficients ([`super::transform`]) with D_i = √|V_ii|, i.e. √(1 − n_i²) on inflow faces
//! and 0 on outflow faces (OpenFOAM's choice):
//! vic = 1 − D, vbc = U_b − vic ⊙ U_P, gic = −Δ D, gbc = Δ (U_b − U_P) + Δ D ⊙ U_P.
//!
//! The flux comes from [`BoundaryCondition::set_flux`]; until it is given the condition is
//! zero gradient in the matrix and `evaluate` keeps the values read (or takes the cell values
//! when `value` was absent). Vector fields only. Fixes the value and is assignable, as in
//! OpenFOAM.

use super::transform::{self, from_flat, to_flat, Mat3, TransformCoeffs};
use super::{BoundaryCondition, PatchCtx};
use crate::fields::FieldValue;
use crate::mesh::Vec3;

/// Pressure-driven inlet/outlet velocity.
pub struct PressureInletOutletVelocity {
    /// Tangential part of `tangentialVelocity` per face (zero when not given).
    ref_value: Vec<Vec3>,
    /// Whether `tangentialVelocity` was given (it is kept in the entry when written).
    has_tangential: bool,
    flux: Option<Vec<f64>>,
    /// Cell values of the last evaluate, flat.
    pif: Vec<f64>,
    /// `value` was absent: take the cell values at the first evaluate.
    init_from_cells: bool,
}

fn of_vec<T: FieldValue>(v: &Vec3) -> T {
    T::from_components(&[v.x, v.y, v.z])
}

impl PressureInletOutletVelocity {
    /// With the unit normals of the patch, the optional tangential velocity per face and
    /// whether a `value` was read.
    pub fn new(normals: &[Vec3], tangential: Option<&[Vec3]>, has_value: bool) -> Self {
        let ref_value = match tangential {
            Some(t) => t
                .iter()
                .zip(normals)
                .map(|(t, n)| t - n * n.dot(t))
                .collect(),
            None => vec![Vec3::zeros(); normals.len()],
        };
        PressureInletOutletVelocity {
            ref_value,
            has_tangential: tangential.is_some(),
            flux: None,
            pif: vec![],
            init_from_cells: !has_value,
        }
    }

    /// Whether `tangentialVelocity` was given.
    pub fn has_tangential(&self) -> bool {
        self.has_tangential
    }

    /// valueFraction V of face `j` with unit normal `n`.
    fn fraction(&self, j: usize, n: &Vec3) -> Mat3 {
        let inflow = self
            .flux
            .as_ref()
            .is_some_and(|f| f.get(j).is_some_and(|&p| p < 0.0));
        let mut m = [[0.0; 3]; 3];
        if inflow {
            for (i, row) in m.iter_mut().enumerate() {
                for (k, x) in row.iter_mut().enumerate() {
                    *x = f64::from(u8::from(i == k)) - n[i] * n[k];
                }
            }
        }
        m
    }

    fn coeffs<T: FieldValue>(&self, ctx: &PatchCtx) -> TransformCoeffs<'_, T> {
        let normals = transform::unit_normals(ctx);
        TransformCoeffs {
            diag: normals
                .iter()
                .enumerate()
                .map(|(j, n)| {
                    let v = self.fraction(j, n);
                    let d = Vec3::new(
                        v[0][0].abs().sqrt(),
                        v[1][1].abs().sqrt(),
                        v[2][2].abs().sqrt(),
                    );
                    transform::diag_of::<T>(&d)
                })
                .collect(),
            pif: &self.pif,
        }
    }
}

impl<T: FieldValue> BoundaryCondition<T> for PressureInletOutletVelocity {
    fn type_name(&self) -> &str {
        "pressureInletOutletVelocity"
    }
    fn evaluate(&mut self, ctx: &PatchCtx, internal: &[T], values: &mut [T]) {
        let pif: Vec<T> = ctx
            .face_cells()
            .iter()
            .map(|&c| internal[c as usize])
            .collect();
        if self.flux.is_some() {
            let normals = transform::unit_normals(ctx);
            for (j, (v, p)) in values.iter_mut().zip(&pif).enumerate() {
                let vf = self.fraction(j, &normals[j]);
                let mut ivf = vf;
                for (i, row) in ivf.iter_mut().enumerate() {
                    for (k, x) in row.iter_mut().enumerate() {
                        *x = f64::from(u8::from(i == k)) - vf[i][k];
                    }
                }
                let normal_value = transform::apply(&vf, &of_vec::<T>(&self.ref_value[j]));
                let grad_value = transform::apply(&ivf, p);
                *v = normal_value.add(&grad_value);
            }
            self.init_from_cells = false;
        } else if self.init_from_cells {
            values.copy_from_slice(&pif);
            self.init_from_cells = false;
        }
        self.pif = to_flat(&pif);
    }
    fn value_internal_coeffs(&self, ctx: &PatchCtx) -> Vec<T> {
        self.coeffs::<T>(ctx).vic()
    }
    fn value_boundary_coeffs(&self, ctx: &PatchCtx, values: &[T]) -> Vec<T> {
        self.coeffs::<T>(ctx).vbc(values)
    }
    fn gradient_internal_coeffs(&self, ctx: &PatchCtx) -> Vec<T> {
        self.coeffs::<T>(ctx).gic(ctx)
    }
    fn gradient_boundary_coeffs(&self, ctx: &PatchCtx, values: &[T]) -> Vec<T> {
        self.coeffs::<T>(ctx).gbc(ctx, values)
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

/// The tangential velocity of the faces as vectors, for tests and diagnostics.
impl PressureInletOutletVelocity {
    /// The fixed tangential velocity (refValue) per face.
    pub fn ref_value<T: FieldValue>(&self) -> Vec<T> {
        self.ref_value.iter().map(of_vec::<T>).collect()
    }
    /// Cell values as of the last evaluate.
    pub fn cached_internal<T: FieldValue>(&self) -> Vec<T> {
        from_flat(&self.pif)
    }
}
