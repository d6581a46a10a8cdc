//! Cell gradients of scalar data (gradSchemes, selected by [`GradScheme`]):
//!
//! * Gauss linear: (∇ψ)_P = (1/V_P) Σ_f S_f ψ_f, ψ_f = w ψ_P + (1 − w) ψ_N inside and the
//!   boundary value on patches;
//! * leastSquares: (∇ψ)_P = G_P⁻¹ Σ_f w_f d_f (ψ_f′ − ψ_P), G_P = Σ_f w_f d_f ⊗ d_f,
//!   w_f = 1/|d_f|², d_f = C_N − C_P inside and the patch-normal delta n (n·(C_f − C_P)) on
//!   patches (ψ_f′ the neighbour or boundary value). A direction missing from G (2-D meshes:
//!   G_ii ≈ 0) is inverted as 1 and its gradient component set to 0 (OpenFOAM's `inv`);
//! * cellLimited (minmod) with k ∈ [0, 1]: Δ⁺_P = max(ψ_P, ψ_N…) − ψ_P, Δ⁻_P = min(ψ_P, ψ_N…) −
//!   ψ_P over face neighbours and boundary values; for k < 1 both widened by
//!   (1/k − 1)(Δ⁺ − Δ⁻); λ_P = min_f r_f with r_f = Δ⁺/e_f (e_f > ε), Δ⁻/e_f (e_f < −ε),
//!   1 otherwise, e_f = (C_f − C_P)·(∇ψ)_P; ∇ψ_P ← min(λ_P, 1) ∇ψ_P.
//!
//! Boundary data come per patch as in [`GeoField::boundary`]: a patch whose list is not of the
//! patch's size (an `empty` patch) takes no part. Vector/tensor fields are handled one
//! component at a time ([`grad_components`]).

use crate::discretisation::{GradBase, GradScheme};
use crate::fields::{FieldValue, GeoField};
use crate::mesh::{Geometry, PolyMesh, Vec3};
use nalgebra::Matrix3;

const SMALL: f64 = 1.0e-15;

/// Patches taking part: (patch index, face range) where `boundary[pi]` has the patch's size.
fn live_patches<'a>(
    mesh: &'a PolyMesh,
    boundary: &'a [Vec<f64>],
) -> impl Iterator<Item = (usize, std::ops::Range<usize>)> + 'a {
    mesh.patches
        .iter()
        .enumerate()
        .filter(move |(pi, p)| boundary.get(*pi).map(|b| b.len()) == Some(p.size))
        .map(|(pi, p)| (pi, p.range()))
}

/// Gauss linear gradient of cell values `cells` with patch values `boundary`.
pub fn gauss_linear(
    mesh: &PolyMesh,
    geo: &Geometry,
    cells: &[f64],
    boundary: &[Vec<f64>],
) -> Vec<Vec3> {
    let mut g = vec![Vec3::zeros(); mesh.n_cells];
    for f in 0..mesh.n_internal_faces() {
        let w = geo.weights[f];
        let pf = w * cells[mesh.owner[f] as usize] + (1.0 - w) * cells[mesh.neighbour[f] as usize];
        let s = geo.face_areas[f] * pf;
        g[mesh.owner[f] as usize] += s;
        g[mesh.neighbour[f] as usize] -= s;
    }
    for (pi, range) in live_patches(mesh, boundary) {
        for (j, f) in range.enumerate() {
            g[mesh.owner[f] as usize] += geo.face_areas[f] * boundary[pi][j];
        }
    }
    // cells not closed by their area vectors (non-conformal interface): Σ (φ_f − φ_P) S_f
    for (c, e) in &geo.closure {
        g[*c as usize] -= e * cells[*c as usize];
    }
    for (gc, v) in g.iter_mut().zip(&geo.cell_volumes) {
        *gc /= *v;
    }
    g
}

/// Patch-normal delta n (n·(C_f − C_P)) of boundary face `f`.
fn boundary_delta(mesh: &PolyMesh, geo: &Geometry, f: usize) -> Vec3 {
    let s = geo.face_areas[f];
    let ms = s.norm();
    if ms <= 0.0 {
        return Vec3::zeros();
    }
    let n = s / ms;
    n * n.dot(&(geo.face_centres[f] - geo.cell_centres[mesh.owner[f] as usize]))
}

/// Inverse of a symmetric positive (semi-)definite G, treating a missing direction
/// (G_ii ≈ 0 relative to |G|) as 1 and zeroing it after inversion.
fn inv_dd(dd: &Matrix3<f64>) -> Matrix3<f64> {
    let scale = dd.norm_squared();
    let mut m = *dd;
    let mut removed = [false; 3];
    for (i, r) in removed.iter_mut().enumerate() {
        if scale > 0.0 && dd[(i, i)] * dd[(i, i)] / scale < SMALL {
            *r = true;
            m[(i, i)] += 1.0;
        }
    }
    let mut inv = m.try_inverse().unwrap_or_else(Matrix3::zeros);
    for (i, &r) in removed.iter().enumerate() {
        if r {
            for j in 0..3 {
                inv[(i, j)] = 0.0;
                inv[(j, i)] = 0.0;
            }
        }
    }
    inv
}

/// Least-squares gradient of cell values `cells` with patch values `boundary`.
pub fn least_squares(
    mesh: &PolyMesh,
    geo: &Geometry,
    cells: &[f64],
    boundary: &[Vec<f64>],
) -> Vec<Vec3> {
    let nc = mesh.n_cells;
    let ni = mesh.n_internal_faces();
    let mut dd = vec![Matrix3::<f64>::zeros(); nc];
    let mut rhs = vec![Vec3::zeros(); nc];
    for f in 0..ni {
        let o = mesh.owner[f] as usize;
        let n = mesh.neighbour[f] as usize;
        let d = geo.cell_centres[n] - geo.cell_centres[o];
        let w = 1.0 / d.norm_squared();
        let wdd = w * d * d.transpose();
        dd[o] += wdd;
        dd[n] += wdd;
        let r = w * (cells[n] - cells[o]) * d;
        rhs[o] += r;
        rhs[n] += r;
    }
    for (pi, range) in live_patches(mesh, boundary) {
        for (j, f) in range.enumerate() {
            let o = mesh.owner[f] as usize;
            let d = boundary_delta(mesh, geo, f);
            let m2 = d.norm_squared();
            if m2 <= 0.0 {
                continue;
            }
            let w = 1.0 / m2;
            dd[o] += w * d * d.transpose();
            rhs[o] += w * (boundary[pi][j] - cells[o]) * d;
        }
    }
    dd.iter().zip(&rhs).map(|(m, r)| inv_dd(m) * r).collect()
}

#[inline]
fn limit_face(lim: &mut f64, max_d: f64, min_d: f64, extrapolate: f64) {
    if extrapolate > SMALL {
        *lim = lim.min(max_d / extrapolate);
    } else if extrapolate < -SMALL {
        *lim = lim.min(min_d / extrapolate);
    }
}

/// Apply OpenFOAM's cellLimited (minmod) limiter with coefficient `k` to `grad` in place.
pub fn cell_limit(
    mesh: &PolyMesh,
    geo: &Geometry,
    cells: &[f64],
    boundary: &[Vec<f64>],
    grad: &mut [Vec3],
    k: f64,
) {
    let ni = mesh.n_internal_faces();
    let mut maxv = cells.to_vec();
    let mut minv = cells.to_vec();
    for f in 0..ni {
        let o = mesh.owner[f] as usize;
        let n = mesh.neighbour[f] as usize;
        maxv[o] = maxv[o].max(cells[n]);
        minv[o] = minv[o].min(cells[n]);
        maxv[n] = maxv[n].max(cells[o]);
        minv[n] = minv[n].min(cells[o]);
    }
    for (pi, range) in live_patches(mesh, boundary) {
        for (j, f) in range.enumerate() {
            let o = mesh.owner[f] as usize;
            maxv[o] = maxv[o].max(boundary[pi][j]);
            minv[o] = minv[o].min(boundary[pi][j]);
        }
    }
    for c in 0..mesh.n_cells {
        maxv[c] -= cells[c];
        minv[c] -= cells[c];
        if k < 1.0 {
            let widen = (1.0 / k.max(SMALL) - 1.0) * (maxv[c] - minv[c]);
            maxv[c] += widen;
            minv[c] -= widen;
        }
    }
    let mut lim = vec![1.0f64; mesh.n_cells];
    for f in 0..ni {
        let cf = geo.face_centres[f];
        for c in [mesh.owner[f] as usize, mesh.neighbour[f] as usize] {
            let e = (cf - geo.cell_centres[c]).dot(&grad[c]);
            limit_face(&mut lim[c], maxv[c], minv[c], e);
        }
    }
    for (_, range) in live_patches(mesh, boundary) {
        for f in range {
            let c = mesh.owner[f] as usize;
            let e = (geo.face_centres[f] - geo.cell_centres[c]).dot(&grad[c]);
            limit_face(&mut lim[c], maxv[c], minv[c], e);
        }
    }
    for (g, l) in grad.iter_mut().zip(&lim) {
        *g *= l.clamp(0.0, 1.0);
    }
}

/// Gradient of cell values `cells` with patch values `boundary` by `scheme`.
pub fn grad_cells(
    mesh: &PolyMesh,
    geo: &Geometry,
    cells: &[f64],
    boundary: &[Vec<f64>],
    scheme: GradScheme,
) -> Vec<Vec3> {
    let mut g = match scheme.base {
        GradBase::GaussLinear => gauss_linear(mesh, geo, cells, boundary),
        GradBase::LeastSquares => least_squares(mesh, geo, cells, boundary),
    };
    if let Some(k) = scheme.cell_limited {
        cell_limit(mesh, geo, cells, boundary, &mut g, k);
    }
    g
}

/// Component `k` of a field: cell values and patch values (empty lists stay empty).
pub fn component<T: FieldValue>(psi: &GeoField<T>, k: usize) -> (Vec<f64>, Vec<Vec<f64>>) {
    (
        psi.internal.iter().map(|v| v.cmpt(k)).collect(),
        psi.boundary
            .iter()
            .map(|b| b.iter().map(|v| v.cmpt(k)).collect())
            .collect(),
    )
}

/// Gradient of a scalar field by `scheme`.
pub fn grad_scalar(
    mesh: &PolyMesh,
    geo: &Geometry,
    psi: &GeoField<f64>,
    scheme: GradScheme,
) -> Vec<Vec3> {
    grad_cells(mesh, geo, &psi.internal, &live_boundary(psi), scheme)
}

/// The boundary lists of `psi`, with `empty` patches as empty lists.
fn live_boundary<T: FieldValue>(psi: &GeoField<T>) -> Vec<Vec<T>> {
    psi.boundary
        .iter()
        .zip(&psi.bcs)
        .map(|(b, bc)| if bc.is_empty() { vec![] } else { b.clone() })
        .collect()
}

/// Gradient of each component of `psi` (one list of cell vectors per component).
pub fn grad_components<T: FieldValue>(
    mesh: &PolyMesh,
    geo: &Geometry,
    psi: &GeoField<T>,
    scheme: GradScheme,
) -> Vec<Vec<Vec3>> {
    let b = live_boundary(psi);
    (0..T::N)
        .map(|k| {
            let cells: Vec<f64> = psi.internal.iter().map(|v| v.cmpt(k)).collect();
            let bk: Vec<Vec<f64>> = b
                .iter()
                .map(|p| p.iter().map(|v| v.cmpt(k)).collect())
                .collect();
            grad_cells(mesh, geo, &cells, &bk, scheme)
        })
        .collect()
}
