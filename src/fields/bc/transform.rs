//! The machinery shared by OpenFOAM's *transform* conditions (`slip`, `symmetry`,
//! `symmetryPlane`, and the direction-mixed `pressureInletOutletVelocity`): the face value is
//! a linear map of the cell value, φ_b = M φ_P + c, with M a tensor that couples components.
//! The coefficient interface is component-wise (⊙), so M is split as OpenFOAM's
//! `transformFvPatchField` splits it: its diagonal part is implicit, the rest explicit,
//! through a per-component "snGrad transform diagonal" D:
//!
//! * vic = 1 − D,   vbc = φ_b − vic ⊙ φ_P
//! * gic = −Δ D,    gbc = Δ (φ_b − φ_P) − gic ⊙ φ_P
//!
//! (Δ the boundary delta coefficient, φ_P the cell values cached by the last `evaluate`).
//! At the φ_P of the last evaluate these give back exactly φ_b and Δ (φ_b − φ_P), whatever D;
//! D only decides how much is implicit. For rank-0 values (scalars) D = 0: the conditions
//! reduce to zero gradient. For vectors D is a vector d; for symmetric tensors d ⊗ d
//! (components xx xy xz yy yz zz), as OpenFOAM's `pow<vector, rank>`.

use super::PatchCtx;
use crate::fields::FieldValue;
use crate::mesh::Vec3;

/// Flatten values into their components.
pub fn to_flat<T: FieldValue>(v: &[T]) -> Vec<f64> {
    let mut out = Vec::with_capacity(v.len() * T::N);
    for x in v {
        x.components(&mut out);
    }
    out
}

/// Values from flat components.
pub fn from_flat<T: FieldValue>(c: &[f64]) -> Vec<T> {
    c.chunks_exact(T::N).map(T::from_components).collect()
}

/// A 3×3 matrix, row-major.
pub type Mat3 = [[f64; 3]; 3];

/// I − 2 n n: the reflection about the plane of unit normal `n`.
pub fn reflection(n: &Vec3) -> Mat3 {
    let mut m = [[0.0; 3]; 3];
    for (i, row) in m.iter_mut().enumerate() {
        for (j, x) in row.iter_mut().enumerate() {
            *x = f64::from(u8::from(i == j)) - 2.0 * n[i] * n[j];
        }
    }
    m
}

fn sym_to_mat(c: &[f64]) -> Mat3 {
    [[c[0], c[1], c[2]], [c[1], c[3], c[4]], [c[2], c[4], c[5]]]
}

/// OpenFOAM's `transform(M, v)`: scalars unchanged, vectors M v, symmetric tensors
/// M S Mᵀ (other ranks unchanged).
pub fn apply<T: FieldValue>(m: &Mat3, v: &T) -> T {
    match T::N {
        3 => {
            let mut r = *v;
            for (i, row) in m.iter().enumerate() {
                r.set_cmpt(i, (0..3).map(|j| row[j] * v.cmpt(j)).sum());
            }
            r
        }
        6 => {
            let mut c = Vec::with_capacity(6);
            v.components(&mut c);
            let s = sym_to_mat(&c);
            let mut ms = [[0.0; 3]; 3];
            for i in 0..3 {
                for j in 0..3 {
                    ms[i][j] = (0..3).map(|k| m[i][k] * s[k][j]).sum();
                }
            }
            let at = |i: usize, j: usize| (0..3).map(|k| ms[i][k] * m[j][k]).sum::<f64>();
            T::from_components(&[at(0, 0), at(0, 1), at(0, 2), at(1, 1), at(1, 2), at(2, 2)])
        }
        _ => *v,
    }
}

/// The snGrad transform diagonal of a value type from the vector `d`: 0 for scalars, `d` for
/// vectors, `d ⊗ d` for symmetric tensors.
pub fn diag_of<T: FieldValue>(d: &Vec3) -> T {
    match T::N {
        3 => T::from_components(&[d.x, d.y, d.z]),
        6 => T::from_components(&[
            d.x * d.x,
            d.x * d.y,
            d.x * d.z,
            d.y * d.y,
            d.y * d.z,
            d.z * d.z,
        ]),
        _ => T::default(),
    }
}

/// Unit normal of face `f`.
pub fn unit_normal(ctx: &PatchCtx, f: usize) -> Vec3 {
    let s = ctx.geo.face_areas[f];
    let m = s.norm();
    if m > 0.0 {
        s / m
    } else {
        Vec3::zeros()
    }
}

/// Unit normals of the patch faces.
pub fn unit_normals(ctx: &PatchCtx) -> Vec<Vec3> {
    ctx.faces().map(|f| unit_normal(ctx, f)).collect()
}

/// Coefficients of a transform condition from its diagonal `diag` (per face), the face
/// values and the cached cell values `pif` (flat components; empty before any evaluate, then
/// the face values stand in for them).
pub struct TransformCoeffs<'a, T: FieldValue> {
    /// D per face.
    pub diag: Vec<T>,
    /// Cell values next to the faces (flat components), as of the last evaluate.
    pub pif: &'a [f64],
}

impl<T: FieldValue> TransformCoeffs<'_, T> {
    fn pif_or(&self, values: &[T]) -> Vec<T> {
        if self.pif.len() == values.len() * T::N {
            from_flat(self.pif)
        } else {
            values.to_vec()
        }
    }
    /// vic = 1 − D.
    pub fn vic(&self) -> Vec<T> {
        self.diag
            .iter()
            .map(|d| {
                let mut r = *d;
                for k in 0..T::N {
                    r.set_cmpt(k, 1.0 - d.cmpt(k));
                }
                r
            })
            .collect()
    }
    /// vbc = φ_b − vic ⊙ φ_P.
    pub fn vbc(&self, values: &[T]) -> Vec<T> {
        let pif = self.pif_or(values);
        self.vic()
            .iter()
            .zip(values.iter().zip(&pif))
            .map(|(c, (v, p))| v.add(&c.cmpt_mul(p).scale(-1.0)))
            .collect()
    }
    /// gic = −Δ D.
    pub fn gic(&self, ctx: &PatchCtx) -> Vec<T> {
        self.diag
            .iter()
            .zip(ctx.delta_coeffs())
            .map(|(d, &dc)| d.scale(-dc))
            .collect()
    }
    /// gbc = Δ (φ_b − φ_P) − gic ⊙ φ_P = Δ (φ_b − φ_P + D ⊙ φ_P).
    pub fn gbc(&self, ctx: &PatchCtx, values: &[T]) -> Vec<T> {
        let pif = self.pif_or(values);
        self.diag
            .iter()
            .zip(ctx.delta_coeffs())
            .zip(values.iter().zip(&pif))
            .map(|((d, &dc), (v, p))| v.add(&p.scale(-1.0)).add(&d.cmpt_mul(p)).scale(dc))
            .collect()
    }
}
