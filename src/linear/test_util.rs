//! Test matrices: finite-volume operators on generated hexahedral boxes.

use crate::matrix::{LduAddressing, LduMatrix};
use crate::mesh::builder::{build, CellShape, PatchSpec};
use crate::mesh::{Geometry, PolyMesh, Vec3};
use std::sync::Arc;

/// Patch names of [`box_mesh`], in order.
pub const PATCHES: [&str; 6] = ["xmin", "xmax", "ymin", "ymax", "zmin", "zmax"];

/// An `nx × ny × nz` hexahedral box on [0,1]³, mildly graded in x (so that coefficients vary),
/// with one patch per side.
pub fn box_mesh(nx: usize, ny: usize, nz: usize) -> PolyMesh {
    let id = |i: usize, j: usize, k: usize| (i + (nx + 1) * (j + (ny + 1) * k)) as u32;
    let mut pts = Vec::with_capacity((nx + 1) * (ny + 1) * (nz + 1));
    for k in 0..=nz {
        for j in 0..=ny {
            for i in 0..=nx {
                let x = (i as f64 / nx as f64).powf(1.2);
                pts.push(Vec3::new(x, j as f64 / ny as f64, k as f64 / nz as f64));
            }
        }
    }
    let mut cells = Vec::with_capacity(nx * ny * nz);
    for k in 0..nz {
        for j in 0..ny {
            for i in 0..nx {
                cells.push(CellShape::Hex([
                    id(i, j, k),
                    id(i + 1, j, k),
                    id(i + 1, j + 1, k),
                    id(i, j + 1, k),
                    id(i, j, k + 1),
                    id(i + 1, j, k + 1),
                    id(i + 1, j + 1, k + 1),
                    id(i, j + 1, k + 1),
                ]));
            }
        }
    }
    let patches = PATCHES.iter().map(|p| PatchSpec::new(p, "patch")).collect();
    let eps = 1e-9;
    build(
        pts,
        &cells,
        patches,
        |_, _, c| {
            if c.x < eps {
                0
            } else if c.x > 1.0 - eps {
                1
            } else if c.y < eps {
                2
            } else if c.y > 1.0 - eps {
                3
            } else if c.z < eps {
                4
            } else {
                5
            }
        },
        vec![],
    )
    .expect("box mesh")
}

/// Σ_f D_f (x_N − x_P) = −V f with D_f = |S_f| δ_f in OpenFOAM's pressure-equation sign
/// (`fvm::laplacian(p) == source`: negative diagonal, positive off-diagonals), Dirichlet
/// `p = 1` on `xmin` (through the diagonal and the source), zero gradient elsewhere.
/// Returns the matrix and the source.
pub fn poisson_box(nx: usize, ny: usize, nz: usize) -> (LduMatrix, Vec<f64>) {
    let mesh = box_mesh(nx, ny, nz);
    let g = Geometry::new(&mesh);
    let mut m = LduMatrix::new(Arc::new(LduAddressing::from_mesh(&mesh)));
    let ni = mesh.n_internal_faces();
    for f in 0..ni {
        let d = g.face_areas[f].norm() * g.delta_coeffs[f];
        m.upper[f] = d;
        m.lower[f] = d;
        m.diag[mesh.owner[f] as usize] -= d;
        m.diag[mesh.neighbour[f] as usize] -= d;
    }
    let mut b: Vec<f64> = (0..mesh.n_cells)
        .map(|c| {
            let x = g.cell_centres[c];
            -g.cell_volumes[c] * (3.0 * x.y).sin() * x.z
        })
        .collect();
    let p = &mesh.patches[0];
    for f in p.range() {
        let d = g.face_areas[f].norm() * g.delta_coeffs[f];
        let c = mesh.owner[f] as usize;
        m.diag[c] -= d;
        b[c] -= d * 1.0;
    }
    (m, b)
}

/// Steady convection-diffusion, upwind: Σ_f (F_f x_up − Γ|S_f|δ_f (x_N − x_P)) = V with
/// F_f = U·S_f, U = (u, u/2, u/4), Γ = 1, Dirichlet x = 0 on the inflow sides (xmin, ymin,
/// zmin), zero gradient (outflow) on the others. Asymmetric for u ≠ 0.
pub fn convection_diffusion(nx: usize, ny: usize, nz: usize, u: f64) -> (LduMatrix, Vec<f64>) {
    let mesh = box_mesh(nx, ny, nz);
    let g = Geometry::new(&mesh);
    let vel = Vec3::new(u, 0.5 * u, 0.25 * u);
    let mut m = LduMatrix::new(Arc::new(LduAddressing::from_mesh(&mesh)));
    let ni = mesh.n_internal_faces();
    for f in 0..ni {
        let d = g.face_areas[f].norm() * g.delta_coeffs[f];
        let flux = vel.dot(&g.face_areas[f]);
        let (o, n) = (mesh.owner[f] as usize, mesh.neighbour[f] as usize);
        m.upper[f] = -d + flux.min(0.0);
        m.lower[f] = -d - flux.max(0.0);
        m.diag[o] += d + flux.max(0.0);
        m.diag[n] += d - flux.min(0.0);
    }
    let b: Vec<f64> = g.cell_volumes.clone();
    for (pi, p) in mesh.patches.iter().enumerate() {
        for f in p.range() {
            let c = mesh.owner[f] as usize;
            let flux = vel.dot(&g.face_areas[f]);
            if pi % 2 == 0 {
                // inflow side: fixed value 0 (upwind takes the boundary value)
                m.diag[c] += g.face_areas[f].norm() * g.delta_coeffs[f];
            } else {
                m.diag[c] += flux.max(0.0);
            }
        }
    }
    (m, b)
}

/// b = A x.
pub fn rhs_of(m: &LduMatrix, x: &[f64]) -> Vec<f64> {
    let mut b = vec![0.0; m.n()];
    m.amul(x, &mut b);
    b
}

/// A smooth but non-trivial field on the cells.
pub fn reference_field(n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| 1.0 + (i as f64 * 0.013).sin() + 0.1 * (i as f64 * 0.7).cos())
        .collect()
}

/// max |a − b| / max |b|.
pub fn rel_err(a: &[f64], b: &[f64]) -> f64 {
    let m = b.iter().fold(0.0f64, |s, v| s.max(v.abs()));
    a.iter()
        .zip(b)
        .fold(0.0f64, |s, (x, y)| s.max((x - y).abs()))
        / m
}

/// Run `f` on a pool of `threads` threads.
pub fn with_threads<R: Send>(threads: usize, f: impl FnOnce() -> R + Send) -> R {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap()
        .install(f)
}
