//! Explicit operators: each returns a field.
//!
//! * `grad` (Gauss linear): (∇φ)_P = (1/V) Σ_f S_f φ_f;
//! * `div` of a face flux: (∇·F)_P = (1/V) Σ_f ±F_f;
//! * `flux(U)`: F_f = S_f · U_f (U_f linear inside, boundary values on patches);
//! * `interpolate`: φ_f = w φ_P + (1 − w) φ_N inside, boundary value (or cell value) on patches.
//!
//! * `sn_grad`: (∂ψ/∂n)_f = Δ⊥_f (ψ_N − ψ_P) + λ_f k_f·(∇ψ)_f inside (λ per snGrad scheme, see
//!   [`crate::discretisation`]), gic ψ_P + gbc on patches; `boundaryCorrected` and
//!   `skewCorrected` add the boundary and skewness terms of [`skew`](mod@skew);
//! * `interpolate_with`: `linear`, or `skewCorrected linear`: ψ_f = w ψ_P + (1 − w) ψ_N +
//!   s_f·(w (∇ψ)_P + (1 − w) (∇ψ)_N) inside (s_f the intersection skew vector), boundary
//!   values on patches.
//!
//! Empty patches take no part (their faces contribute nothing). Gradient schemes (Gauss
//! linear, leastSquares, cellLimited) are in [`grad`](mod@grad).

pub mod grad;
pub mod skew;

pub mod tensor;

use crate::discretisation::{GradScheme, InterpolationScheme, SnGradScheme};
use crate::fields::bc::PatchCtx;
use crate::fields::{FieldValue, GeoField};
use crate::mesh::{Geometry, PolyMesh, Vec3};

/// Gauss linear gradient of a scalar field.
pub fn grad(mesh: &PolyMesh, geo: &Geometry, psi: &GeoField<f64>) -> Vec<Vec3> {
    grad::grad_scalar(mesh, geo, psi, GradScheme::GAUSS_LINEAR)
}

/// Gradient of a scalar field by a gradSchemes scheme.
pub fn grad_with(
    mesh: &PolyMesh,
    geo: &Geometry,
    psi: &GeoField<f64>,
    scheme: GradScheme,
) -> Vec<Vec3> {
    grad::grad_scalar(mesh, geo, psi, scheme)
}

/// Surface-normal gradient of a scalar field on every face (0 on empty patches), with the
/// non-orthogonal (and, for `boundaryCorrected`/`skewCorrected`, boundary and skewness)
/// correction of `scheme` using the `grad` gradient.
pub fn sn_grad(
    mesh: &PolyMesh,
    geo: &Geometry,
    psi: &GeoField<f64>,
    scheme: SnGradScheme,
    grad: GradScheme,
) -> Vec<f64> {
    let ni = mesh.n_internal_faces();
    let mut out = vec![0.0; mesh.n_faces()];
    let skew = (scheme == SnGradScheme::SkewCorrected).then(|| skew::SkewGeometry::new(mesh, geo));
    let (g, hess) = if skew.is_some() {
        let (g, h) = grad::grad_hessian_components(mesh, geo, psi, grad);
        (g.into_iter().next(), h.into_iter().next())
    } else {
        (
            scheme.needs_grad().then(|| grad_with(mesh, geo, psi, grad)),
            None,
        )
    };
    for (f, o) in out.iter_mut().enumerate().take(ni) {
        let (po, pn) = (mesh.owner[f] as usize, mesh.neighbour[f] as usize);
        let (p, n) = (psi.internal[po], psi.internal[pn]);
        let dc = match scheme {
            SnGradScheme::Orthogonal => geo.delta_coeffs[f],
            _ => geo.non_orth_delta_coeffs[f],
        };
        let orth = dc * (n - p);
        let corr = g.as_ref().map_or(0.0, |g| {
            let w = geo.weights[f];
            let gf = w * g[po] + (1.0 - w) * g[pn];
            let mut c = geo.non_orth_correction[f].dot(&gf);
            if let (Some(sk), Some(h)) = (&skew, &hess) {
                c += sk.internal_term(geo, f, po, pn, g, h);
            }
            c
        });
        *o = orth + limit_correction(scheme, orth, corr);
    }
    for (pi, p) in mesh.patches.iter().enumerate() {
        let bc = psi.bcs[pi].as_ref();
        if bc.is_empty() {
            continue;
        }
        let ctx = PatchCtx {
            mesh,
            geo,
            patch: pi,
        };
        let gic = bc.gradient_internal_coeffs(&ctx);
        let gbc = bc.gradient_boundary_coeffs(&ctx, &psi.boundary[pi]);
        let corrected = scheme.corrects_boundary() && skew::corrected_patch(bc);
        for (j, f) in p.range().enumerate() {
            let c = mesh.owner[f] as usize;
            out[f] = gic[j] * psi.internal[c] + gbc[j];
            if let (true, Some(g)) = (corrected, &g) {
                let h = hess.as_ref().map(|h| &h[c]);
                out[f] += skew::boundary_term(mesh, geo, f, gic[j], &g[c], h);
            }
        }
    }
    out
}

/// The non-orthogonal correction `corr` of a face after the snGrad scheme's limiting
/// (|corr| ≤ ψ/(1−ψ) |orth| for `limited ψ`, as OpenFOAM's limitedSnGrad).
#[inline]
pub fn limit_correction(scheme: SnGradScheme, orth: f64, corr: f64) -> f64 {
    match scheme {
        SnGradScheme::Corrected | SnGradScheme::BoundaryCorrected | SnGradScheme::SkewCorrected => {
            corr
        }
        SnGradScheme::Limited(psi) => {
            if psi >= 1.0 {
                corr
            } else {
                let lim = psi / (1.0 - psi) * orth.abs();
                corr.clamp(-lim, lim)
            }
        }
        _ => 0.0,
    }
}

/// Divergence of a face flux (per unit volume).
pub fn div_flux(mesh: &PolyMesh, geo: &Geometry, phi: &[f64]) -> Vec<f64> {
    let mut d = vec![0.0; mesh.n_cells];
    for f in 0..mesh.n_internal_faces() {
        d[mesh.owner[f] as usize] += phi[f];
        d[mesh.neighbour[f] as usize] -= phi[f];
    }
    for f in mesh.n_internal_faces()..mesh.n_faces() {
        d[mesh.owner[f] as usize] += phi[f];
    }
    for (x, v) in d.iter_mut().zip(&geo.cell_volumes) {
        *x /= *v;
    }
    d
}

/// Face flux S_f · U_f of a vector field (0 on empty patches).
pub fn flux(mesh: &PolyMesh, geo: &Geometry, u: &GeoField<Vec3>) -> Vec<f64> {
    let uf = u.face_values(mesh, geo);
    let mut phi: Vec<f64> = uf
        .iter()
        .zip(&geo.face_areas)
        .map(|(a, s)| a.dot(s))
        .collect();
    for (pi, p) in mesh.patches.iter().enumerate() {
        if u.bcs[pi].is_empty() {
            for f in p.range() {
                phi[f] = 0.0;
            }
        }
    }
    phi
}

/// Flux S_f · U_f of a plain cell vector field with the boundary values of `like`.
pub fn flux_of(
    mesh: &PolyMesh,
    geo: &Geometry,
    cells: &[Vec3],
    boundary: &[Vec<Vec3>],
) -> Vec<f64> {
    let mut phi = vec![0.0; mesh.n_faces()];
    for f in 0..mesh.n_internal_faces() {
        let w = geo.weights[f];
        let uf = w * cells[mesh.owner[f] as usize] + (1.0 - w) * cells[mesh.neighbour[f] as usize];
        phi[f] = uf.dot(&geo.face_areas[f]);
    }
    for (pi, p) in mesh.patches.iter().enumerate() {
        if boundary[pi].len() != p.size {
            continue;
        }
        for (j, f) in p.range().enumerate() {
            let n = geo.partner_cell[f];
            phi[f] = if n != u32::MAX {
                // coupled face: interpolate the cell field across the coupling
                let w = geo.weights[f];
                (w * cells[mesh.owner[f] as usize] + (1.0 - w) * cells[n as usize])
                    .dot(&geo.face_areas[f])
            } else {
                boundary[pi][j].dot(&geo.face_areas[f])
            };
        }
    }
    phi
}

/// Face values of a scalar field by an interpolationSchemes scheme: inside, linear or
/// skew-corrected linear (correction gradient by its gradSchemes scheme); on patches the
/// boundary values (0 on empty patches).
pub fn interpolate_with(
    mesh: &PolyMesh,
    geo: &Geometry,
    psi: &GeoField<f64>,
    scheme: InterpolationScheme,
) -> Vec<f64> {
    let mut out = psi.face_values(mesh, geo);
    if let InterpolationScheme::SkewCorrectedLinear(gs) = scheme {
        let g = grad_with(mesh, geo, psi, gs);
        for (f, s) in skew::skew_vectors(mesh, geo).iter().enumerate() {
            let w = geo.weights[f];
            out[f] +=
                s.dot(&(w * g[mesh.owner[f] as usize] + (1.0 - w) * g[mesh.neighbour[f] as usize]));
        }
    }
    out
}

/// Linear interpolation of a cell scalar to all faces (cell value on boundary faces).
pub fn interpolate(mesh: &PolyMesh, geo: &Geometry, x: &[f64]) -> Vec<f64> {
    let (ni, nf) = (mesh.n_internal_faces(), mesh.n_faces());
    // (face by face: in parts where there are threads)
    let (own, nei, w) = (&mesh.owner[..nf], &mesh.neighbour[..ni], &geo.weights[..ni]);
    let [out] = crate::linear::par::new_cells(nf, |s, [o]| {
        // the part's internal faces, then its boundary faces
        let e = s + o.len();
        let mid = ni.clamp(s, e);
        let (oi, ob) = o.split_at_mut(mid - s);
        if mid > s {
            let (o_, n_, w_) = (&own[s..mid], &nei[s..mid], &w[s..mid]);
            for (((v, &a), &b), &w) in oi.iter_mut().zip(o_).zip(n_).zip(w_) {
                v.write(w * x[a as usize] + (1.0 - w) * x[b as usize]);
            }
        }
        for (v, &a) in ob.iter_mut().zip(&own[mid..e]) {
            v.write(x[a as usize]);
        }
    });
    out
}

/// Component-wise field helper: a·x for a cell scalar a.
pub fn scale_cells<T: FieldValue>(a: &[f64], x: &[T]) -> Vec<T> {
    a.iter().zip(x).map(|(s, v)| v.scale(*s)).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::linear::test_util::box_mesh;

    #[test]
    fn interpolate_in_parts_is_the_face_loop() {
        // flat boxes have more boundary than internal faces, so a part can start past the
        // internal ones; the tiny box has one part
        for (nx, ny, nz) in [(10, 10, 1), (4, 4, 4), (2, 1, 1)] {
            let mesh = box_mesh(nx, ny, nz);
            let geo = Geometry::new(&mesh);
            let x: Vec<f64> = (0..mesh.n_cells).map(|c| (c as f64 * 0.37).sin()).collect();
            let ni = mesh.n_internal_faces();
            let want: Vec<f64> = (0..mesh.n_faces())
                .map(|f| {
                    let o = x[mesh.owner[f] as usize];
                    if f < ni {
                        let w = geo.weights[f];
                        w * o + (1.0 - w) * x[mesh.neighbour[f] as usize]
                    } else {
                        o
                    }
                })
                .collect();
            for t in [1, 2] {
                let got = rayon::ThreadPoolBuilder::new()
                    .num_threads(t)
                    .build()
                    .unwrap()
                    .install(|| interpolate(&mesh, &geo, &x));
                assert_eq!(got.len(), want.len());
                assert!(
                    got.iter()
                        .zip(&want)
                        .all(|(a, b)| a.to_bits() == b.to_bits()),
                    "{nx}x{ny}x{nz}, {t} threads"
                );
            }
        }
    }
}
