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

/// Cell gradient of a vector field and its boundary values per face (zero off patches).
pub fn grad_vector(
    mesh: &PolyMesh,
    geo: &Geometry,
    u: &GeoField<Vec3>,
) -> (Vec<Tensor>, Vec<Tensor>) {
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
    let mut gb = vec![[0.0; 9]; mesh.n_faces()];
    for (pi, p) in mesh.patches.iter().enumerate() {
        let bc = &u.bcs[pi];
        if bc.is_empty() {
            continue;
        }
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
            gb[f] = t;
        }
    }
    (g, gb)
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
        for f in p.range() {
            let xf = if u.bcs[pi].coupled() {
                let w = geo.weights[f];
                let (o, n) = (mesh.owner[f] as usize, geo.partner_cell[f] as usize);
                let mut t = [0.0; 9];
                for k in 0..9 {
                    t[k] = w * x[o][k] + (1.0 - w) * x[n][k];
                }
                t
            } else {
                dev2_t(&gb[f], nu)
            };
            d[mesh.owner[f] as usize] += dot(&geo.face_areas[f], &xf);
        }
    }
    for (v, vol) in d.iter_mut().zip(&geo.cell_volumes) {
        *v /= *vol;
    }
    d
}
