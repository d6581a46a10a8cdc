//! The reflection condition behind `slip`, `symmetry` and `symmetryPlane` (OpenFOAM's
//! `basicSymmetryFvPatchField`): the face value is the mean of the cell value and its mirror
//! image, φ_b = ½ (φ_P + R φ_P) with R = I − 2 n n, so for vectors
//!
//! φ_b = φ_P − n (n·φ_P)     (normal component removed, tangential zero gradient)
//!
//! and (∂φ/∂n)_b = Δ (φ_b − φ_P) = −Δ n (n·φ_P). Scalars are unchanged by R: zero gradient.
//! Symmetric tensors: φ_b = ½ (S + R S R).
//!
//! Coefficients ([`super::transform`]), with D the snGrad transform diagonal:
//!
//! * vic = 1 − D,  vbc = φ_b − vic ⊙ φ_P,
//! * gic = −Δ D,   gbc = Δ (φ_b − φ_P) + Δ D ⊙ φ_P,
//!
//! D = (|n_x|, |n_y|, |n_z|) for vectors (d ⊗ d of it for tensors, 0 for scalars), as OpenFOAM
//! takes it. Derivation: component i of φ_b is (1 − n_i²) φ_P,i − n_i Σ_{j≠i} n_j φ_P,j, so
//! the exact implicit diagonal would be 1 − n_i²; OpenFOAM uses 1 − |n_i| (≤ 1 − n_i², so a
//! little more of the face value is explicit and the diffusion diagonal −Δ|n_i| is stronger,
//! which is more robust), and the explicit parts make the face value and gradient exact at the
//! current cell values either way. Both agree on walls aligned with the axes (D = 0 or 1). We
//! take OpenFOAM's choice so iterations follow OpenFOAM's.
//!
//! The explicit parts need φ_P, which the coefficient interface does not pass: the condition
//! keeps the cell values of its last `evaluate` (which `GeoField::correct_bcs` calls after
//! every solve, and `from_vol` at construction).

use super::transform::{self, from_flat, to_flat, TransformCoeffs};
use super::{BoundaryCondition, PatchCtx};
use crate::fields::FieldValue;
use crate::mesh::Vec3;

/// Where the normals come from.
#[derive(Debug, Clone, PartialEq)]
pub enum Normals {
    /// The unit normal of each face (`slip`, `symmetry`).
    PerFace,
    /// One normal for the whole patch (`symmetryPlane`).
    Plane(Vec3),
}

/// The reflection condition.
pub struct BasicSymmetry {
    name: &'static str,
    normals: Normals,
    /// Cell values of the last evaluate, flat.
    pif: Vec<f64>,
}

impl BasicSymmetry {
    /// With the OpenFOAM type name and the normals to use.
    pub fn new(name: &'static str, normals: Normals) -> Self {
        BasicSymmetry {
            name,
            normals,
            pif: vec![],
        }
    }

    /// Unit normal used at each face of the patch.
    pub fn normals(&self, ctx: &PatchCtx) -> Vec<Vec3> {
        match &self.normals {
            Normals::PerFace => transform::unit_normals(ctx),
            Normals::Plane(n) => vec![*n; ctx.size()],
        }
    }

    fn coeffs<T: FieldValue>(&self, ctx: &PatchCtx) -> TransformCoeffs<'_, T> {
        TransformCoeffs {
            diag: self
                .normals(ctx)
                .iter()
                .map(|n| transform::diag_of::<T>(&n.abs()))
                .collect(),
            pif: &self.pif,
        }
    }
}

impl<T: FieldValue> BoundaryCondition<T> for BasicSymmetry {
    fn type_name(&self) -> &str {
        self.name
    }
    fn evaluate(&mut self, ctx: &PatchCtx, internal: &[T], values: &mut [T]) {
        let pif: Vec<T> = ctx
            .face_cells()
            .iter()
            .map(|&c| internal[c as usize])
            .collect();
        let normals = self.normals(ctx);
        for ((v, p), n) in values.iter_mut().zip(&pif).zip(&normals) {
            *v = if T::N == 1 {
                *p
            } else {
                let r = transform::reflection(n);
                p.add(&transform::apply(&r, p)).scale(0.5)
            };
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
    fn assignable(&self) -> bool {
        // the normal component must stay zero: a solver assigning HbyA takes these values
        false
    }
    fn write_value(&self) -> bool {
        false
    }
}

/// The cell values cached by the last evaluate, for tests and diagnostics.
impl BasicSymmetry {
    /// Cell values next to the faces as of the last evaluate.
    pub fn cached_internal<T: FieldValue>(&self) -> Vec<T> {
        from_flat(&self.pif)
    }
}
