//! Implicit operators: each returns an [`FvMatrix`].
//!
//! * `ddt` (Euler): ∫_V ∂φ/∂t ≈ V (φ − φ⁰)/Δt → d = V/Δt, s = V φ⁰/Δt;
//! * `div(φ_f, ψ)` (Gauss, face interpolation weight w): Σ_f F_f ψ_f with
//!   ψ_f = w ψ_P + (1−w) ψ_N → l_f = −w F_f, u_f = (1−w) F_f, d = −Σ(l, u);
//!   boundary ic = F_b vic, bc = −F_b vbc;
//! * `laplacian(Γ_f, ψ)` (Gauss, corrected): Σ_f Γ_f |S_f| (Δ⊥_f (ψ_N − ψ_P) + k_f·(∇ψ)_f)
//!   → u_f = l_f = Γ_f |S_f| Δ⊥_f, d = −Σ, the k_f term explicit in the source;
//!   boundary ic = Γ_b |S_b| gic, bc = −Γ_b |S_b| gbc.

use crate::discretisation::{ConvectionScheme, LaplacianScheme};
use crate::fields::bc::PatchCtx;
use crate::fields::{FieldValue, GeoField};
use crate::matrix::{FvMatrix, LduAddressing};
use crate::mesh::{Geometry, PolyMesh, Vec3};
use std::sync::Arc;

/// Euler implicit time derivative.
pub fn ddt<T: FieldValue>(
    addr: &Arc<LduAddressing>,
    mesh: &PolyMesh,
    geo: &Geometry,
    psi: &GeoField<T>,
    dt: f64,
) -> FvMatrix<T> {
    let mut m = FvMatrix::new(addr.clone(), mesh);
    let rdt = 1.0 / dt;
    let old = psi.old_values();
    for c in 0..mesh.n_cells {
        m.ldu.diag[c] = rdt * geo.cell_volumes[c];
        m.source[c] = old[c].scale(rdt * geo.cell_volumes[c]);
    }
    m
}

/// Convection of `psi` by the face flux `phi`.
pub fn div<T: FieldValue>(
    addr: &Arc<LduAddressing>,
    mesh: &PolyMesh,
    geo: &Geometry,
    phi: &[f64],
    psi: &GeoField<T>,
    scheme: ConvectionScheme,
) -> FvMatrix<T> {
    let mut m = FvMatrix::new(addr.clone(), mesh);
    for f in 0..mesh.n_internal_faces() {
        let w = scheme.weight(geo.weights[f], phi[f]);
        m.ldu.lower[f] = -w * phi[f];
        m.ldu.upper[f] = m.ldu.lower[f] + phi[f];
        m.ldu.diag[mesh.owner[f] as usize] -= m.ldu.lower[f];
        m.ldu.diag[mesh.neighbour[f] as usize] -= m.ldu.upper[f];
    }
    for (pi, p) in mesh.patches.iter().enumerate() {
        let bc = &psi.bcs[pi];
        if bc.is_empty() {
            m.internal_coeffs[pi].clear();
            m.boundary_coeffs[pi].clear();
            continue;
        }
        let ctx = PatchCtx {
            mesh,
            geo,
            patch: pi,
        };
        let vic = bc.value_internal_coeffs(&ctx);
        let vbc = bc.value_boundary_coeffs(&ctx, &psi.boundary[pi]);
        for (j, f) in p.range().enumerate() {
            m.internal_coeffs[pi][j] = vic[j].scale(phi[f]);
            m.boundary_coeffs[pi][j] = vbc[j].scale(-phi[f]);
        }
    }
    m
}

/// Diffusion with face diffusivity `gamma` (all faces). `grad_psi` (cell gradient, only for
/// scalars with the corrected scheme) gives the explicit non-orthogonal correction.
pub fn laplacian<T: FieldValue>(
    addr: &Arc<LduAddressing>,
    mesh: &PolyMesh,
    geo: &Geometry,
    gamma: &[f64],
    psi: &GeoField<T>,
    scheme: LaplacianScheme,
    grad_psi: Option<&[Vec3]>,
) -> FvMatrix<T> {
    let mut m: FvMatrix<T> = FvMatrix::new(addr.clone(), mesh);
    let ni = mesh.n_internal_faces();
    let mag_sf = |f: usize| geo.face_areas[f].norm();
    for f in 0..ni {
        let dc = match scheme {
            LaplacianScheme::Orthogonal => geo.delta_coeffs[f],
            _ => geo.non_orth_delta_coeffs[f],
        };
        let c = gamma[f] * mag_sf(f) * dc;
        m.ldu.upper[f] = c;
        m.ldu.lower[f] = c;
        m.ldu.diag[mesh.owner[f] as usize] -= c;
        m.ldu.diag[mesh.neighbour[f] as usize] -= c;
    }
    if let (LaplacianScheme::Corrected | LaplacianScheme::Limited(_), Some(g)) = (scheme, grad_psi)
    {
        if T::N == 1 {
            let mut corr = vec![0.0; mesh.n_faces()];
            for f in 0..ni {
                let w = geo.weights[f];
                let gf = w * g[mesh.owner[f] as usize] + (1.0 - w) * g[mesh.neighbour[f] as usize];
                let mut c = gamma[f] * mag_sf(f) * geo.non_orth_correction[f].dot(&gf);
                if let LaplacianScheme::Limited(psi_l) = scheme {
                    // limit the correction to psi/(1-psi) of the orthogonal part
                    let orth = gamma[f]
                        * mag_sf(f)
                        * geo.non_orth_delta_coeffs[f]
                        * (psi.internal[mesh.neighbour[f] as usize].cmpt(0)
                            - psi.internal[mesh.owner[f] as usize].cmpt(0));
                    let lim = if psi_l >= 1.0 {
                        f64::INFINITY
                    } else {
                        psi_l / (1.0 - psi_l) * orth.abs()
                    };
                    c = c.clamp(-lim, lim);
                }
                corr[f] = c;
                let o = mesh.owner[f] as usize;
                let n = mesh.neighbour[f] as usize;
                let so = m.source[o].cmpt(0) - c;
                m.source[o].set_cmpt(0, so);
                let sn = m.source[n].cmpt(0) + c;
                m.source[n].set_cmpt(0, sn);
            }
            m.face_flux_correction = Some(corr);
        }
    }
    for (pi, p) in mesh.patches.iter().enumerate() {
        let bc = &psi.bcs[pi];
        if bc.is_empty() {
            m.internal_coeffs[pi].clear();
            m.boundary_coeffs[pi].clear();
            continue;
        }
        let ctx = PatchCtx {
            mesh,
            geo,
            patch: pi,
        };
        let gic = bc.gradient_internal_coeffs(&ctx);
        let gbc = bc.gradient_boundary_coeffs(&ctx, &psi.boundary[pi]);
        for (j, f) in p.range().enumerate() {
            let g = gamma[f] * mag_sf(f);
            m.internal_coeffs[pi][j] = gic[j].scale(g);
            m.boundary_coeffs[pi][j] = gbc[j].scale(-g);
        }
    }
    m
}
