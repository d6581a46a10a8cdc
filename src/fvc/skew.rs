//! Skewness geometry and the explicit parts of the `boundaryCorrected` and `skewCorrected`
//! surface-normal gradients (computed on demand, not cached in [`Geometry`]).
//!
//! Geometry of an internal face f between P and N (d = C_N − C_P):
//!
//! * intersection skew vector (OpenFOAM's `skewCorrectionVectors`): s_f = C_f − C_i with
//!   C_i = C_P + ((S·(C_f − C_P))/(S·d)) d the point where the line P–N crosses the face
//!   plane; w ψ_P + (1 − w) ψ_N is ψ(C_i) to second order, so ψ(C_i) + s_f·(∇ψ)_f is ψ(C_f);
//! * midpoint offset: m_f = C_f − ½ (C_P + C_N); ψ_N − ψ_P is d·∇ψ at ½ (C_P + C_N), and
//!   (ψ_N − ψ_P) + m_f·((∇ψ)_N − (∇ψ)_P) is d·∇ψ at C_f (exact for quadratic ψ: the pair
//!   P–N shifted by m_f has its midpoint on the face centre);
//!
//! and of a boundary face f of cell P (d = C_f − C_P, n = S/|S|, Δ = 1/(n·d)):
//!
//! * tangential delta t_f = d − n (n·d) (zero when C_P lies on the face normal through C_f).
//!
//! Explicit snGrad terms, added to OpenFOAM's Δ⊥ (ψ_N − ψ_P) + k·(∇ψ)_f (k = n − Δ⊥ d) and
//! to a boundary condition's gic ψ_P + gbc:
//!
//! * `boundaryCorrected`, boundary faces of value-fixing patches: gic t·(∇ψ)_P (for
//!   fixedValue gic = −Δ: snGrad_b = Δ (ψ_b − ψ_P − t·(∇ψ)_P), exact for linear ψ);
//! * `skewCorrected`, internal faces: Δ⊥ m_f·((∇ψ)_N − (∇ψ)_P) + k·(H_f s_f), H_f = w H_P +
//!   (1 − w) H_N the interpolated cell Hessian ([`crate::fvc::grad::hessian`] of the cell
//!   gradient): exact for quadratic ψ with exact cell gradients;
//! * `skewCorrected`, boundary faces: the `boundaryCorrected` term plus n·(H_P d) +
//!   ½ gic dᵀ H_P d (for fixedValue: the normal derivative at C_f instead of at C_P, exact for
//!   quadratic ψ).

use crate::fields::bc::BoundaryCondition;
use crate::fields::FieldValue;
use crate::mesh::{Geometry, PolyMesh, Vec3};
use nalgebra::Matrix3;

/// True for the patches whose faces take the boundary correction: the condition fixes the
/// value and is neither coupled nor empty.
pub fn corrected_patch<T: FieldValue>(bc: &dyn BoundaryCondition<T>) -> bool {
    bc.fixes_value() && !bc.coupled() && !bc.is_empty()
}

/// Intersection skew vectors s_f = C_f − C_i of the internal faces.
pub fn skew_vectors(mesh: &PolyMesh, geo: &Geometry) -> Vec<Vec3> {
    (0..mesh.n_internal_faces())
        .map(|f| {
            let cp = geo.cell_centres[mesh.owner[f] as usize];
            let d = geo.cell_centres[mesh.neighbour[f] as usize] - cp;
            let s = geo.face_areas[f];
            let cpf = geo.face_centres[f] - cp;
            let sd = s.dot(&d);
            if sd.abs() > 1e-300 {
                cpf - d * (s.dot(&cpf) / sd)
            } else {
                Vec3::zeros()
            }
        })
        .collect()
}

/// Midpoint offsets m_f = C_f − ½ (C_P + C_N) of the internal faces.
pub fn midpoint_offsets(mesh: &PolyMesh, geo: &Geometry) -> Vec<Vec3> {
    (0..mesh.n_internal_faces())
        .map(|f| {
            let cp = geo.cell_centres[mesh.owner[f] as usize];
            let cn = geo.cell_centres[mesh.neighbour[f] as usize];
            geo.face_centres[f] - 0.5 * (cp + cn)
        })
        .collect()
}

/// Tangential part t_f = d − n (n·d), d = C_f − C_P, of boundary face `f`'s delta.
#[inline]
pub fn boundary_tangent(mesh: &PolyMesh, geo: &Geometry, f: usize) -> Vec3 {
    let s = geo.face_areas[f];
    let ms = s.norm();
    let d = geo.face_centres[f] - geo.cell_centres[mesh.owner[f] as usize];
    if ms <= 0.0 {
        return Vec3::zeros();
    }
    let n = s / ms;
    d - n * n.dot(&d)
}

/// Skew and midpoint vectors of the internal faces, for the `skewCorrected` snGrad.
pub struct SkewGeometry {
    /// s_f of each internal face.
    pub skew: Vec<Vec3>,
    /// m_f of each internal face.
    pub mids: Vec<Vec3>,
}

impl SkewGeometry {
    /// Compute for `mesh`.
    pub fn new(mesh: &PolyMesh, geo: &Geometry) -> Self {
        SkewGeometry {
            skew: skew_vectors(mesh, geo),
            mids: midpoint_offsets(mesh, geo),
        }
    }

    /// The `skewCorrected` term of internal face `f` (owner `o`, neighbour `n`) for cell
    /// gradients `g` and Hessians `h`: Δ⊥ m_f·(g_N − g_P) + k·(H_f s_f).
    #[inline]
    pub fn internal_term(
        &self,
        geo: &Geometry,
        f: usize,
        o: usize,
        n: usize,
        g: &[Vec3],
        h: &[Matrix3<f64>],
    ) -> f64 {
        let w = geo.weights[f];
        let hf = w * h[o] + (1.0 - w) * h[n];
        geo.non_orth_delta_coeffs[f] * self.mids[f].dot(&(g[n] - g[o]))
            + geo.non_orth_correction[f].dot(&(hf * self.skew[f]))
    }
}

/// The boundary term of boundary face `f` with gradient coefficient `gic` (−Δ for
/// fixedValue), cell gradient `g_p` and, for `skewCorrected`, cell Hessian `h_p`:
/// gic t·g_P [+ n·(H_P d) + ½ gic dᵀ H_P d].
#[inline]
pub fn boundary_term(
    mesh: &PolyMesh,
    geo: &Geometry,
    f: usize,
    gic: f64,
    g_p: &Vec3,
    h_p: Option<&Matrix3<f64>>,
) -> f64 {
    let mut c = gic * boundary_tangent(mesh, geo, f).dot(g_p);
    if let Some(h) = h_p {
        let d = geo.face_centres[f] - geo.cell_centres[mesh.owner[f] as usize];
        let hd = h * d;
        let s = geo.face_areas[f];
        let ms = s.norm();
        if ms > 0.0 {
            c += (s / ms).dot(&hd) + 0.5 * gic * d.dot(&hd);
        }
    }
    c
}
