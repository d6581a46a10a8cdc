//! Explicit operators: each returns a field.
//!
//! * `grad` (Gauss linear): (∇φ)_P = (1/V) Σ_f S_f φ_f;
//! * `div` of a face flux: (∇·F)_P = (1/V) Σ_f ±F_f;
//! * `flux(U)`: F_f = S_f · U_f (U_f linear inside, boundary values on patches);
//! * `interpolate`: φ_f = w φ_P + (1 − w) φ_N inside, boundary value (or cell value) on patches.
//!
//! Empty patches take no part (their faces contribute nothing).

use crate::fields::{FieldValue, GeoField};
use crate::mesh::{Geometry, PolyMesh, Vec3};

/// Gauss linear gradient of a scalar field.
pub fn grad(mesh: &PolyMesh, geo: &Geometry, psi: &GeoField<f64>) -> Vec<Vec3> {
    let pf = psi.face_values(mesh, geo);
    let mut g = vec![Vec3::zeros(); mesh.n_cells];
    for f in 0..mesh.n_internal_faces() {
        let s = geo.face_areas[f] * pf[f];
        g[mesh.owner[f] as usize] += s;
        g[mesh.neighbour[f] as usize] -= s;
    }
    for (pi, p) in mesh.patches.iter().enumerate() {
        if psi.bcs[pi].is_empty() {
            continue;
        }
        for f in p.range() {
            g[mesh.owner[f] as usize] += geo.face_areas[f] * pf[f];
        }
    }
    for (gc, v) in g.iter_mut().zip(&geo.cell_volumes) {
        *gc /= *v;
    }
    g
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
            phi[f] = boundary[pi][j].dot(&geo.face_areas[f]);
        }
    }
    phi
}

/// Linear interpolation of a cell scalar to all faces (cell value on boundary faces).
pub fn interpolate(mesh: &PolyMesh, geo: &Geometry, x: &[f64]) -> Vec<f64> {
    let mut out = vec![0.0; mesh.n_faces()];
    for f in 0..mesh.n_internal_faces() {
        let w = geo.weights[f];
        out[f] = w * x[mesh.owner[f] as usize] + (1.0 - w) * x[mesh.neighbour[f] as usize];
    }
    for f in mesh.n_internal_faces()..mesh.n_faces() {
        out[f] = x[mesh.owner[f] as usize];
    }
    out
}

/// Component-wise field helper: a·x for a cell scalar a.
pub fn scale_cells<T: FieldValue>(a: &[f64], x: &[T]) -> Vec<T> {
    a.iter().zip(x).map(|(s, v)| v.scale(*s)).collect()
}
