//! Tensor-valued explicit operators for the viscous stress of a Newtonian fluid:
//!
//! * ∇U (Gauss linear): G_ij = (1/V) Σ_f S_i U_j,f, with OpenFOAM's boundary correction
//!   G_b = G_P + n ⊗ (∂U/∂n|_b − n·G_P) (∂U/∂n from the boundary condition);
//! * ∇·(ν dev2(∇Uᵀ)) with dev2(A) = A − ⅔ tr(A) I, faces linear inside and the corrected
//!   boundary gradient on patches: (1/V) Σ_f S_i X_ij,f.
//!
//! Tensors are `[f64; 9]`, row-major (xx xy xz yx yy yz zx zy zz).

use crate::fields::bc::PatchCtx;
use crate::fields::GeoField;
use crate::mesh::{Geometry, PolyMesh, Vec3};

/// A full tensor, row-major.
pub type Tensor = [f64; 9];

/// Cell gradient of a vector field and its boundary values per patch face (`gb[patch][j]`,
/// `j` the face's index in its patch; empty for `empty` patches).
pub fn grad_vector(
    mesh: &PolyMesh,
    geo: &Geometry,
    u: &GeoField<Vec3>,
) -> (Vec<Tensor>, Vec<Vec<Tensor>>) {
    grad_vector_with(mesh, geo, u, None)
}

/// [`grad_vector`], with the cells flagged in `least_squares` (where given) taking the
/// least-squares gradient instead ([`least_squares_vector`]); the boundary values follow
/// from the cells' gradients either way.
pub fn grad_vector_with(
    mesh: &PolyMesh,
    geo: &Geometry,
    u: &GeoField<Vec3>,
    least_squares: Option<&[bool]>,
) -> (Vec<Tensor>, Vec<Vec<Tensor>>) {
    let uf = u.face_values(mesh, geo);
    let mut g = vec![[0.0; 9]; mesh.n_cells];
    let add = |t: &mut Tensor, s: &Vec3, v: &Vec3, sign: f64| {
        for i in 0..3 {
            for j in 0..3 {
                t[3 * i + j] += sign * s[i] * v[j];
            }
        }
    };
    for f in 0..mesh.n_internal_faces() {
        add(
            &mut g[mesh.owner[f] as usize],
            &geo.face_areas[f],
            &uf[f],
            1.0,
        );
        add(
            &mut g[mesh.neighbour[f] as usize],
            &geo.face_areas[f],
            &uf[f],
            -1.0,
        );
    }
    for (pi, p) in mesh.patches.iter().enumerate() {
        if u.bcs[pi].is_empty() {
            continue;
        }
        for f in p.range() {
            add(
                &mut g[mesh.owner[f] as usize],
                &geo.face_areas[f],
                &uf[f],
                1.0,
            );
        }
    }
    for (c, e) in &geo.closure {
        let uc = u.internal[*c as usize];
        add(&mut g[*c as usize], e, &uc, -1.0);
    }
    for (t, v) in g.iter_mut().zip(&geo.cell_volumes) {
        t.iter_mut().for_each(|x| *x /= v);
    }
    if let Some(at) = least_squares {
        least_squares_vector(mesh, geo, u, at, &mut g);
    }
    let mut gb: Vec<Vec<Tensor>> = vec![Vec::new(); mesh.patches.len()];
    for (pi, p) in mesh.patches.iter().enumerate() {
        let bc = &u.bcs[pi];
        if bc.is_empty() {
            continue;
        }
        let gbp = &mut gb[pi];
        gbp.reserve_exact(p.size);
        let ctx = PatchCtx {
            mesh,
            geo,
            patch: pi,
        };
        let gic = bc.gradient_internal_coeffs(&ctx);
        let gbc = bc.gradient_boundary_coeffs(&ctx, &u.boundary[pi]);
        for (j, f) in p.range().enumerate() {
            let c = mesh.owner[f] as usize;
            let up = u.internal[c];
            let sn = if bc.coupled() {
                let un = u.internal[geo.partner_cell[f] as usize];
                gic[j].component_mul(&up) + gbc[j].component_mul(&un)
            } else {
                gic[j].component_mul(&up) + gbc[j]
            };
            let s = geo.face_areas[f];
            let n = s / s.norm().max(1e-300);
            let gp = g[c];
            // n·G_P (a vector over j)
            let ng = Vec3::new(
                n.x * gp[0] + n.y * gp[3] + n.z * gp[6],
                n.x * gp[1] + n.y * gp[4] + n.z * gp[7],
                n.x * gp[2] + n.y * gp[5] + n.z * gp[8],
            );
            let corr = sn - ng;
            let mut t = gp;
            add(&mut t, &n, &corr, 1.0);
            gbp.push(t);
        }
    }
    (g, gb)
}

/// The least-squares gradient (`leastSquares`: weights 1/|d|², d to the neighbour's centre,
/// on patches the patch-normal part of C_f − C_P, missing directions of a 2-D mesh left out)
/// of the vector field `u` in the cells flagged in `at`, written into `g` (rows i, columns j:
/// ∂u_j/∂x_i); the other cells' entries are left as they are. It is exact for linear fields
/// whatever the cells' shapes and the positions of their centres. One pass over the faces.
pub fn least_squares_vector(
    mesh: &PolyMesh,
    geo: &Geometry,
    u: &GeoField<Vec3>,
    at: &[bool],
    g: &mut [Tensor],
) {
    use nalgebra::Matrix3;
    let ni = mesh.n_internal_faces();
    // the flagged cells' sums, in the order of the cells (slot[c] indexes `dd`)
    let mut slot = vec![u32::MAX; mesh.n_cells];
    let mut cells: Vec<usize> = Vec::new();
    for (c, _) in at.iter().enumerate().filter(|(_, &a)| a) {
        slot[c] = cells.len() as u32;
        cells.push(c);
    }
    let mut dd: Vec<(Matrix3<f64>, Matrix3<f64>)> =
        vec![(Matrix3::zeros(), Matrix3::zeros()); cells.len()];
    let mut add = |c: usize, d: Vec3, du: Vec3| {
        let w = 1.0 / d.norm_squared();
        let e = &mut dd[slot[c] as usize];
        e.0 += w * d * d.transpose();
        // rhs column j: Σ w d (u_j,N − u_j,P)
        e.1 += w * d * du.transpose();
    };
    for f in 0..ni {
        let (o, n) = (mesh.owner[f] as usize, mesh.neighbour[f] as usize);
        if !(at[o] || at[n]) {
            continue;
        }
        let d = geo.cell_centres[n] - geo.cell_centres[o];
        if d.norm_squared() <= 0.0 {
            continue;
        }
        let du = u.internal[n] - u.internal[o];
        if at[o] {
            add(o, d, du);
        }
        if at[n] {
            add(n, d, du);
        }
    }
    for (pi, p) in mesh.patches.iter().enumerate() {
        if u.bcs[pi].is_empty() || u.boundary[pi].len() != p.size {
            continue;
        }
        for (j, f) in p.range().enumerate() {
            let o = mesh.owner[f] as usize;
            if !at[o] {
                continue;
            }
            let d = crate::fvc::grad::boundary_delta(mesh, geo, f);
            if d.norm_squared() <= 0.0 {
                continue;
            }
            add(o, d, u.boundary[pi][j] - u.internal[o]);
        }
    }
    for (&c, (m, r)) in cells.iter().zip(&dd) {
        if m.iter().all(|&x| x == 0.0) {
            continue; // no neighbour at all (as without a sum before)
        }
        let x = crate::fvc::grad::inv_dd(m) * r;
        for i in 0..3 {
            for j in 0..3 {
                g[c][3 * i + j] = x[(i, j)];
            }
        }
    }
}

fn dev2_t(g: &Tensor, nu: f64) -> Tensor {
    let tr = g[0] + g[4] + g[8];
    let mut t = [0.0; 9];
    for i in 0..3 {
        for j in 0..3 {
            t[3 * i + j] = nu * (g[3 * j + i] - if i == j { 2.0 / 3.0 * tr } else { 0.0 });
        }
    }
    t
}

/// ∇·(ν dev2(∇Uᵀ)) per unit volume.
pub fn div_nu_dev2_grad_u_t(
    mesh: &PolyMesh,
    geo: &Geometry,
    u: &GeoField<Vec3>,
    nu: f64,
) -> Vec<Vec3> {
    let (g, gb) = grad_vector(mesh, geo, u);
    let x: Vec<Tensor> = g.iter().map(|t| dev2_t(t, nu)).collect();
    let mut d = vec![Vec3::zeros(); mesh.n_cells];
    let dot = |s: &Vec3, t: &Tensor| {
        Vec3::new(
            s.x * t[0] + s.y * t[3] + s.z * t[6],
            s.x * t[1] + s.y * t[4] + s.z * t[7],
            s.x * t[2] + s.y * t[5] + s.z * t[8],
        )
    };
    for f in 0..mesh.n_internal_faces() {
        let w = geo.weights[f];
        let (o, n) = (mesh.owner[f] as usize, mesh.neighbour[f] as usize);
        let mut xf = [0.0; 9];
        for k in 0..9 {
            xf[k] = w * x[o][k] + (1.0 - w) * x[n][k];
        }
        let v = dot(&geo.face_areas[f], &xf);
        d[o] += v;
        d[n] -= v;
    }
    for (pi, p) in mesh.patches.iter().enumerate() {
        if u.bcs[pi].is_empty() {
            continue;
        }
        for (j, f) in p.range().enumerate() {
            let xf = if u.bcs[pi].coupled() {
                let w = geo.weights[f];
                let (o, n) = (mesh.owner[f] as usize, geo.partner_cell[f] as usize);
                let mut t = [0.0; 9];
                for k in 0..9 {
                    t[k] = w * x[o][k] + (1.0 - w) * x[n][k];
                }
                t
            } else {
                dev2_t(&gb[pi][j], nu)
            };
            d[mesh.owner[f] as usize] += dot(&geo.face_areas[f], &xf);
        }
    }
    for (v, vol) in d.iter_mut().zip(&geo.cell_volumes) {
        *v /= *vol;
    }
    d
}
