//! Implicit operators: each returns an [`FvMatrix`] (OpenFOAM's sign convention: the matrix
//! represents the operator, `A ψ − s`).
//!
//! * `ddt` Euler: ∫_V ∂ψ/∂t ≈ V (ψ − ψ⁰)/Δt → d = V/Δt, s = V ψ⁰/Δt;
//! * `ddt` backward: V (c ψ − c₀ ψ⁰ + c₀₀ ψ⁰⁰)/Δt with c = 1 + Δt/(Δt + Δt⁰),
//!   c₀₀ = Δt²/(Δt⁰ (Δt + Δt⁰)), c₀ = c + c₀₀ → d = c V/Δt, s = V (c₀ ψ⁰ − c₀₀ ψ⁰⁰)/Δt
//!   (Euler when ψ⁰⁰ is not available, as OpenFOAM's first backward step);
//! * `div(F, ψ)` (Gauss, owner weight λ_f of the convection scheme): Σ_f F_f ψ_f with
//!   ψ_f = λ ψ_P + (1−λ) ψ_N + c_f → l_f = −λ F_f, u_f = (1−λ) F_f, d = −Σ(l, u);
//!   boundary ic = F_b vic, bc = −F_b vbc; the explicit correction F_f c_f (linearUpwind,
//!   skewCorrected linear) goes to the source (s_P −= F c, s_N += F c);
//! * `bounded`: additionally d_P −= Σ_f ±F_f (minus `Sp(div(F))`);
//! * `laplacian(Γ_f, ψ)` (Gauss linear, snGrad scheme): Σ_f Γ_f |S_f| (Δ⊥_f (ψ_N − ψ_P) +
//!   λ_f k_f·(∇ψ)_f) → u_f = l_f = Γ_f |S_f| Δ⊥_f, d = −Σ, the k_f term explicit in the
//!   source; boundary ic = Γ_b |S_b| gic, bc = −Γ_b |S_b| gbc; `boundaryCorrected` and
//!   `skewCorrected` add their explicit terms c ([`crate::fvc::skew`]) as Γ|S| c to the
//!   source (s_P −= Γ|S| c inside and on value-fixing patches, s_N += Γ|S| c inside) and to
//!   the face-flux correction;
//! * `sp(a, ψ)`: V a ψ → d += V a; `su(b)`: V b → s −= V b; `su_sp(a, ψ)`: implicit where
//!   a > 0, explicit (a ψ⁰ in the source) where a < 0.

use crate::discretisation::{
    convection, ConvectionScheme, DdtScheme, DivScheme, GradScheme, LaplacianScheme,
};
use crate::fields::bc::PatchCtx;
use crate::fields::{FieldValue, GeoField};
use crate::fvc;
use crate::matrix::{FvMatrix, LduAddressing};
use crate::mesh::{Geometry, PolyMesh, Vec3};
use nalgebra::Matrix3;
use std::sync::Arc;

/// Euler implicit time derivative.
pub fn ddt<T: FieldValue>(
    addr: &Arc<LduAddressing>,
    mesh: &PolyMesh,
    geo: &Geometry,
    psi: &GeoField<T>,
    dt: f64,
) -> FvMatrix<T> {
    let mut m: FvMatrix<T> = FvMatrix::new(addr.clone(), mesh);
    let rdt = 1.0 / dt;
    let old = psi.old_values();
    for c in 0..mesh.n_cells {
        m.ldu.diag[c] = rdt * geo.cell_volumes[c];
        m.source[c] = old[c].scale(rdt * geo.cell_volumes[c]);
    }
    m
}

/// Second-order backward time derivative from the old (`old`, step `dt`) and old-old
/// (`old_old`, previous step `dt0`) levels; Euler when `old_old` is `None`.
pub fn ddt_backward<T: FieldValue>(
    addr: &Arc<LduAddressing>,
    mesh: &PolyMesh,
    geo: &Geometry,
    old: &[T],
    old_old: Option<&[T]>,
    dt: f64,
    dt0: f64,
) -> FvMatrix<T> {
    let mut m: FvMatrix<T> = FvMatrix::new(addr.clone(), mesh);
    let rdt = 1.0 / dt;
    let (c, c00) = match old_old {
        Some(_) => (1.0 + dt / (dt + dt0), dt * dt / (dt0 * (dt + dt0))),
        None => (1.0, 0.0),
    };
    let c0 = c + c00;
    for i in 0..mesh.n_cells {
        let v = geo.cell_volumes[i];
        m.ldu.diag[i] = c * rdt * v;
        let mut s = old[i].scale(c0);
        if let Some(oo) = old_old {
            s = s.add(&oo[i].scale(-c00));
        }
        m.source[i] = s.scale(rdt * v);
    }
    m
}

/// Time derivative by a ddtSchemes scheme: `old`/`old_old` the previous levels, `dt` this
/// step and `dt0` the previous one (steadyState: a zero matrix).
#[allow(clippy::too_many_arguments)]
pub fn ddt_with<T: FieldValue>(
    addr: &Arc<LduAddressing>,
    mesh: &PolyMesh,
    geo: &Geometry,
    scheme: DdtScheme,
    old: &[T],
    old_old: Option<&[T]>,
    dt: f64,
    dt0: f64,
) -> FvMatrix<T> {
    match scheme {
        DdtScheme::Euler => ddt_backward(addr, mesh, geo, old, None, dt, dt0),
        DdtScheme::Backward => ddt_backward(addr, mesh, geo, old, old_old, dt, dt0),
        DdtScheme::Steady => FvMatrix::new(addr.clone(), mesh),
    }
}

/// The scalar that limits a field: the field itself, or |ψ|² for vectors and tensors.
fn limiter_field<T: FieldValue>(psi: &GeoField<T>) -> (Vec<f64>, Vec<Vec<f64>>) {
    let f = |v: &T| {
        if T::N == 1 {
            v.cmpt(0)
        } else {
            (0..T::N).map(|k| v.cmpt(k) * v.cmpt(k)).sum()
        }
    };
    (
        psi.internal.iter().map(f).collect(),
        psi.boundary
            .iter()
            .zip(&psi.bcs)
            .map(|(b, bc)| {
                if bc.is_empty() {
                    vec![]
                } else {
                    b.iter().map(f).collect()
                }
            })
            .collect(),
    )
}

/// Owner weights λ_f of the internal faces for `scheme` (TVD limiters evaluated on `psi`).
pub fn convection_weights<T: FieldValue>(
    mesh: &PolyMesh,
    geo: &Geometry,
    phi: &[f64],
    psi: &GeoField<T>,
    scheme: ConvectionScheme,
) -> Vec<f64> {
    let ni = mesh.n_internal_faces();
    match scheme.limiter_grad() {
        None => (0..ni)
            .map(|f| scheme.weight(geo.weights[f], phi[f]))
            .collect(),
        Some(gs) if T::N == 3 && matches!(scheme, ConvectionScheme::LimitedLinearV { .. }) => {
            // one limiter from the ratio along the face's difference (NVDVTVDV)
            let g = fvc::grad::grad_components(mesh, geo, psi, gs);
            (0..ni)
                .map(|f| {
                    let o = mesh.owner[f] as usize;
                    let n = mesh.neighbour[f] as usize;
                    let d = geo.cell_centres[n] - geo.cell_centres[o];
                    let (po, pn) = (&psi.internal[o], &psi.internal[n]);
                    let dpsi = [0, 1, 2].map(|k| pn.cmpt(k) - po.cmpt(k));
                    let gc_p = [0, 1, 2].map(|k| d.dot(&g[k][o]));
                    let gc_n = [0, 1, 2].map(|k| d.dot(&g[k][n]));
                    let r = convection::nvd_r_vector(phi[f], &dpsi, &gc_p, &gc_n);
                    scheme.limited_weight(geo.weights[f], phi[f], scheme.limiter(r))
                })
                .collect()
        }
        Some(gs) => {
            let (cells, bnd) = limiter_field(psi);
            let g = fvc::grad::grad_cells(mesh, geo, &cells, &bnd, gs);
            (0..ni)
                .map(|f| {
                    let o = mesh.owner[f] as usize;
                    let n = mesh.neighbour[f] as usize;
                    let d = geo.cell_centres[n] - geo.cell_centres[o];
                    let r =
                        convection::nvd_r(phi[f], cells[o], cells[n], d.dot(&g[o]), d.dot(&g[n]));
                    scheme.limited_weight(geo.weights[f], phi[f], scheme.limiter(r))
                })
                .collect()
        }
    }
}

/// Explicit face-value corrections c_f of the internal faces (linearUpwind), if any.
pub fn convection_correction<T: FieldValue>(
    mesh: &PolyMesh,
    geo: &Geometry,
    phi: &[f64],
    psi: &GeoField<T>,
    scheme: ConvectionScheme,
) -> Option<Vec<T>> {
    let gs = scheme.correction_grad()?;
    let g = fvc::grad::grad_components(mesh, geo, psi, gs);
    let ni = mesh.n_internal_faces();
    let mut out = vec![T::default(); ni];
    let mut comps = vec![0.0; T::N];
    if let ConvectionScheme::SkewCorrectedLinear(_) = scheme {
        let skew = fvc::skew::skew_vectors(mesh, geo);
        for (f, o) in out.iter_mut().enumerate() {
            let (p, n) = (mesh.owner[f] as usize, mesh.neighbour[f] as usize);
            let w = geo.weights[f];
            for (k, x) in comps.iter_mut().enumerate() {
                *x = skew[f].dot(&(w * g[k][p] + (1.0 - w) * g[k][n]));
            }
            *o = T::from_components(&comps);
        }
        return Some(out);
    }
    for (f, o) in out.iter_mut().enumerate() {
        let c = if phi[f] > 0.0 {
            mesh.owner[f] as usize
        } else {
            mesh.neighbour[f] as usize
        };
        let dcf = geo.face_centres[f] - geo.cell_centres[c];
        for (k, x) in comps.iter_mut().enumerate() {
            *x = dcf.dot(&g[k][c]);
        }
        *o = T::from_components(&comps);
    }
    Some(out)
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
    let mut m: FvMatrix<T> = FvMatrix::new(addr.clone(), mesh);
    let weights = convection_weights(mesh, geo, phi, psi, scheme);
    for (f, &w) in weights.iter().enumerate() {
        m.ldu.lower[f] = -w * phi[f];
        m.ldu.upper[f] = m.ldu.lower[f] + phi[f];
        m.ldu.diag[mesh.owner[f] as usize] -= m.ldu.lower[f];
        m.ldu.diag[mesh.neighbour[f] as usize] -= m.ldu.upper[f];
    }
    if let Some(corr) = convection_correction(mesh, geo, phi, psi, scheme) {
        for (f, c) in corr.iter().enumerate() {
            let fc = c.scale(phi[f]);
            let o = mesh.owner[f] as usize;
            let n = mesh.neighbour[f] as usize;
            m.source[o] = m.source[o].add(&fc.scale(-1.0));
            m.source[n] = m.source[n].add(&fc);
        }
    }
    patch_coeffs(
        &mut m,
        mesh,
        geo,
        psi,
        |bc, ctx, vals| {
            (
                bc.value_internal_coeffs(ctx),
                bc.value_boundary_coeffs(ctx, vals),
            )
        },
        |f| phi[f],
    );
    m
}

/// [`div`] with `scheme`'s face values deferred: upwind in the matrix (an M-matrix for a
/// conservative flux, whatever the limiter does), and the scheme's difference from upwind,
/// c_f = (λ_f − pos0(F_f)) (ψ_P − ψ_N) on the current `psi`, as the explicit correction
/// F_f c_f in the source (s_P −= F c, s_N += F c). At a converged ψ it is the scheme's
/// operator; within a step it lags by the last iterate.
pub fn div_deferred<T: FieldValue>(
    addr: &Arc<LduAddressing>,
    mesh: &PolyMesh,
    geo: &Geometry,
    phi: &[f64],
    psi: &GeoField<T>,
    scheme: ConvectionScheme,
) -> FvMatrix<T> {
    let mut m = div(addr, mesh, geo, phi, psi, ConvectionScheme::Upwind);
    if scheme == ConvectionScheme::Upwind {
        return m;
    }
    let weights = convection_weights(mesh, geo, phi, psi, scheme);
    for (f, &w) in weights.iter().enumerate() {
        let up = if phi[f] >= 0.0 { 1.0 } else { 0.0 };
        let o = mesh.owner[f] as usize;
        let n = mesh.neighbour[f] as usize;
        let c = psi.internal[o].add(&psi.internal[n].scale(-1.0));
        let fc = c.scale((w - up) * phi[f]);
        m.source[o] = m.source[o].add(&fc.scale(-1.0));
        m.source[n] = m.source[n].add(&fc);
    }
    m
}

/// Convection by a full divSchemes entry: [`div`], minus `Sp(div(phi))` when `bounded`.
pub fn div_bounded<T: FieldValue>(
    addr: &Arc<LduAddressing>,
    mesh: &PolyMesh,
    geo: &Geometry,
    phi: &[f64],
    psi: &GeoField<T>,
    scheme: &DivScheme,
) -> FvMatrix<T> {
    let mut m = div(addr, mesh, geo, phi, psi, scheme.scheme);
    if scheme.bounded {
        let dv = fvc::div_flux(mesh, geo, phi);
        let neg: Vec<f64> = dv.iter().map(|x| -x).collect();
        m.add_scaled(&sp(addr, mesh, geo, &neg), 1.0);
    }
    m
}

/// Diffusion with face diffusivity `gamma` (all faces). `grad_psi` (cell gradient, only for
/// scalars with the corrected/limited schemes) gives the explicit non-orthogonal correction;
/// without it the correction is left out (see [`laplacian_with`]).
pub fn laplacian<T: FieldValue>(
    addr: &Arc<LduAddressing>,
    mesh: &PolyMesh,
    geo: &Geometry,
    gamma: &[f64],
    psi: &GeoField<T>,
    scheme: LaplacianScheme,
    grad_psi: Option<&[Vec3]>,
) -> FvMatrix<T> {
    let grads: Option<Vec<&[Vec3]>> = if T::N == 1 {
        grad_psi.map(|g| vec![g])
    } else {
        None
    };
    laplacian_impl(addr, mesh, geo, gamma, psi, scheme, grads.as_deref(), None)
}

/// Diffusion with face diffusivity `gamma`, the non-orthogonal correction (corrected,
/// limited) computed here with the `grad` scheme, for fields of any rank (component-wise).
pub fn laplacian_with<T: FieldValue>(
    addr: &Arc<LduAddressing>,
    mesh: &PolyMesh,
    geo: &Geometry,
    gamma: &[f64],
    psi: &GeoField<T>,
    scheme: LaplacianScheme,
    grad: GradScheme,
) -> FvMatrix<T> {
    if scheme == LaplacianScheme::SkewCorrected {
        let (g, h) = fvc::grad::grad_hessian_components(mesh, geo, psi, grad);
        let refs: Vec<&[Vec3]> = g.iter().map(|x| x.as_slice()).collect();
        return laplacian_impl(addr, mesh, geo, gamma, psi, scheme, Some(&refs), Some(&h));
    }
    let g = scheme
        .needs_grad()
        .then(|| fvc::grad::grad_components(mesh, geo, psi, grad));
    let refs: Option<Vec<&[Vec3]>> = g.as_ref().map(|g| g.iter().map(|x| x.as_slice()).collect());
    laplacian_impl(addr, mesh, geo, gamma, psi, scheme, refs.as_deref(), None)
}

/// `hessians` (skewCorrected; computed from `grads` when None) per component.
#[allow(clippy::too_many_arguments)]
fn laplacian_impl<T: FieldValue>(
    addr: &Arc<LduAddressing>,
    mesh: &PolyMesh,
    geo: &Geometry,
    gamma: &[f64],
    psi: &GeoField<T>,
    scheme: LaplacianScheme,
    grads: Option<&[&[Vec3]]>,
    hessians: Option<&[Vec<Matrix3<f64>>]>,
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
    if let (true, Some(g)) = (scheme.needs_grad(), grads) {
        let mut corr = vec![0.0; if T::N == 1 { mesh.n_faces() } else { 0 }];
        // skewCorrected: skew geometry and the Hessian of each component's gradient
        let skew = (scheme == LaplacianScheme::SkewCorrected)
            .then(|| fvc::skew::SkewGeometry::new(mesh, geo));
        let computed: Vec<Vec<Matrix3<f64>>>;
        let hess: Option<&[Vec<Matrix3<f64>>]> = match (&skew, hessians) {
            (None, _) => None,
            (Some(_), Some(h)) => Some(h),
            (Some(_), None) => {
                computed = g
                    .iter()
                    .take(T::N)
                    .map(|gk| fvc::grad::hessian(mesh, geo, gk))
                    .collect();
                Some(&computed)
            }
        };
        for f in 0..ni {
            let o = mesh.owner[f] as usize;
            let n = mesh.neighbour[f] as usize;
            let w = geo.weights[f];
            let gm = gamma[f] * mag_sf(f);
            let mut so = m.source[o];
            let mut sn = m.source[n];
            for (k, gk) in g.iter().enumerate().take(T::N) {
                let gf = w * gk[o] + (1.0 - w) * gk[n];
                let mut c = gm * geo.non_orth_correction[f].dot(&gf);
                if let (Some(sk), Some(h)) = (&skew, hess) {
                    c += gm * sk.internal_term(geo, f, o, n, gk, &h[k]);
                }
                if let LaplacianScheme::Limited(_) = scheme {
                    let orth = gm
                        * geo.non_orth_delta_coeffs[f]
                        * (psi.internal[n].cmpt(k) - psi.internal[o].cmpt(k));
                    c = fvc::limit_correction(scheme, orth, c);
                }
                if T::N == 1 {
                    corr[f] = c;
                }
                so.set_cmpt(k, so.cmpt(k) - c);
                sn.set_cmpt(k, sn.cmpt(k) + c);
            }
            m.source[o] = so;
            m.source[n] = sn;
        }
        if scheme.corrects_boundary() {
            for_corrected_boundary_faces(mesh, geo, psi, |f, gic| {
                let o = mesh.owner[f] as usize;
                let gm = gamma[f] * mag_sf(f);
                let mut so = m.source[o];
                for (k, gk) in g.iter().enumerate().take(T::N) {
                    let h = hess.map(|h| &h[k][o]);
                    let c = gm * fvc::skew::boundary_term(mesh, geo, f, gic.cmpt(k), &gk[o], h);
                    if T::N == 1 {
                        corr[f] = c;
                    }
                    so.set_cmpt(k, so.cmpt(k) - c);
                }
                m.source[o] = so;
            });
        }
        if T::N == 1 {
            m.face_flux_correction = Some(corr);
        }
    }
    patch_coeffs(
        &mut m,
        mesh,
        geo,
        psi,
        |bc, ctx, vals| {
            (
                bc.gradient_internal_coeffs(ctx),
                bc.gradient_boundary_coeffs(ctx, vals),
            )
        },
        |f| gamma[f] * mag_sf(f),
    );
    m
}

/// m += s · [`laplacian`]`(gamma, psi, Uncorrected)` without a matrix of its own (no
/// zero-filled coefficients to allocate and add): the laplacian's coefficients computed as
/// there, its diagonal summed apart first, so m's entries are those of
/// `m.add_scaled(&laplacian(.., Uncorrected, None), s)` bit for bit.
pub fn add_laplacian_uncorrected<T: FieldValue>(
    m: &mut FvMatrix<T>,
    mesh: &PolyMesh,
    geo: &Geometry,
    gamma: &[f64],
    psi: &GeoField<T>,
    s: f64,
) {
    let ni = mesh.n_internal_faces();
    let mut diag = vec![0.0; mesh.n_cells];
    for f in 0..ni {
        let c = gamma[f] * geo.face_areas[f].norm() * geo.non_orth_delta_coeffs[f];
        m.ldu.upper[f] += s * c;
        m.ldu.lower[f] += s * c;
        diag[mesh.owner[f] as usize] -= c;
        diag[mesh.neighbour[f] as usize] -= c;
    }
    for (a, b) in m.ldu.diag.iter_mut().zip(&diag) {
        *a += s * b;
    }
    add_patch_coeffs(
        m,
        mesh,
        geo,
        psi,
        |bc, ctx, vals| {
            (
                bc.gradient_internal_coeffs(ctx),
                bc.gradient_boundary_coeffs(ctx, vals),
            )
        },
        |f| gamma[f] * geo.face_areas[f].norm(),
        Some(s),
    );
}

/// Calls `f(face, gic)` for every face of the patches that take the boundary correction
/// ([`fvc::skew::corrected_patch`]), with the condition's gradient coefficient gic (−Δ for
/// fixedValue).
fn for_corrected_boundary_faces<T: FieldValue>(
    mesh: &PolyMesh,
    geo: &Geometry,
    psi: &GeoField<T>,
    mut f: impl FnMut(usize, T),
) {
    for (pi, p) in mesh.patches.iter().enumerate() {
        let bc = psi.bcs[pi].as_ref();
        if !fvc::skew::corrected_patch(bc) {
            continue;
        }
        let ctx = PatchCtx {
            mesh,
            geo,
            patch: pi,
        };
        let gic = bc.gradient_internal_coeffs(&ctx);
        for (j, face) in p.range().enumerate() {
            f(face, gic[j]);
        }
    }
}

/// Boundary coefficients of an operator whose patch terms are s_f·(a ⊙ ψ_P) and −s_f·b
/// for the condition's coefficient pair (a, b) (value pair for convection with s = F_b,
/// gradient pair for diffusion with s = Γ_b |S_b|); empty patches take no part, coupled
/// patches are marked with their partner cells.
fn patch_coeffs<T: FieldValue>(
    m: &mut FvMatrix<T>,
    mesh: &PolyMesh,
    geo: &Geometry,
    psi: &GeoField<T>,
    pair: impl Fn(&dyn crate::fields::bc::BoundaryCondition<T>, &PatchCtx, &[T]) -> (Vec<T>, Vec<T>),
    scale: impl Fn(usize) -> f64,
) {
    add_patch_coeffs(m, mesh, geo, psi, pair, scale, None);
}

/// [`patch_coeffs`] (`add` None: the coefficients set, empty patches cleared), or the
/// operator's coefficients times `add` added to those `m` holds (as
/// [`FvMatrix::add_scaled`] adds a term's: empty patches left as they are, a coupled patch
/// marked where it is not yet).
fn add_patch_coeffs<T: FieldValue>(
    m: &mut FvMatrix<T>,
    mesh: &PolyMesh,
    geo: &Geometry,
    psi: &GeoField<T>,
    pair: impl Fn(&dyn crate::fields::bc::BoundaryCondition<T>, &PatchCtx, &[T]) -> (Vec<T>, Vec<T>),
    scale: impl Fn(usize) -> f64,
    add: Option<f64>,
) {
    for (pi, p) in mesh.patches.iter().enumerate() {
        let bc = psi.bcs[pi].as_ref();
        if bc.is_empty() {
            if add.is_none() {
                m.internal_coeffs[pi].clear();
                m.boundary_coeffs[pi].clear();
            }
            continue;
        }
        let ctx = PatchCtx {
            mesh,
            geo,
            patch: pi,
        };
        let (a, b) = pair(bc, &ctx, &psi.boundary[pi]);
        if bc.coupled() && (add.is_none() || m.coupled[pi].is_empty()) {
            // coupled patches: b multiplies the partner's value (see FvMatrix::coupled)
            m.set_coupled(pi, geo.partner_cell[p.range()].to_vec());
        }
        // (a patch FvMatrix::new left without coefficients, an `empty` one whose field
        // does not say so, takes them here)
        for c in [&mut m.internal_coeffs[pi], &mut m.boundary_coeffs[pi]] {
            if c.len() < p.size {
                c.resize(p.size, T::default());
            }
        }
        for (j, f) in p.range().enumerate() {
            let s = scale(f);
            let (ic, bcf) = (a[j].scale(s), b[j].scale(-s));
            match add {
                None => {
                    m.internal_coeffs[pi][j] = ic;
                    m.boundary_coeffs[pi][j] = bcf;
                }
                Some(w) => {
                    m.internal_coeffs[pi][j] = m.internal_coeffs[pi][j].add(&ic.scale(w));
                    m.boundary_coeffs[pi][j] = m.boundary_coeffs[pi][j].add(&bcf.scale(w));
                }
            }
        }
    }
}

/// Implicit source V a ψ (a per unit volume, per cell).
pub fn sp<T: FieldValue>(
    addr: &Arc<LduAddressing>,
    mesh: &PolyMesh,
    geo: &Geometry,
    a: &[f64],
) -> FvMatrix<T> {
    let mut m: FvMatrix<T> = FvMatrix::new(addr.clone(), mesh);
    for ((d, v), x) in m.ldu.diag.iter_mut().zip(&geo.cell_volumes).zip(a) {
        *d += v * x;
    }
    m
}

/// Explicit source V b (b per unit volume): the operator's value is −s, so s −= V b.
pub fn su<T: FieldValue>(
    addr: &Arc<LduAddressing>,
    mesh: &PolyMesh,
    geo: &Geometry,
    b: &[T],
) -> FvMatrix<T> {
    let mut m: FvMatrix<T> = FvMatrix::new(addr.clone(), mesh);
    for ((s, v), x) in m.source.iter_mut().zip(&geo.cell_volumes).zip(b) {
        *s = s.add(&x.scale(-v));
    }
    m
}

/// V a ψ, implicit where a > 0 and explicit (with the current `psi`) where a ≤ 0.
pub fn su_sp<T: FieldValue>(
    addr: &Arc<LduAddressing>,
    mesh: &PolyMesh,
    geo: &Geometry,
    a: &[f64],
    psi: &GeoField<T>,
) -> FvMatrix<T> {
    let mut m: FvMatrix<T> = FvMatrix::new(addr.clone(), mesh);
    for c in 0..mesh.n_cells {
        let v = geo.cell_volumes[c];
        if a[c] > 0.0 {
            m.ldu.diag[c] += v * a[c];
        } else {
            m.source[c] = m.source[c].add(&psi.internal[c].scale(-v * a[c]));
        }
    }
    m
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::discretisation::grad::GradScheme;
    use crate::fields::VolField;
    use crate::io::foam::parse_str;
    use crate::linear::test_util::{box_mesh, PATCHES};

    fn field<T: FieldValue>(
        mesh: &PolyMesh,
        geo: &Geometry,
        class: &str,
        v: Vec<T>,
    ) -> GeoField<T> {
        let zero = if class == "volScalarField" {
            "0"
        } else {
            "(0 0 0)"
        };
        let patches: String = PATCHES
            .iter()
            .map(|p| format!("{p} {{ type zeroGradient; }} "))
            .collect();
        let text = format!(
            "FoamFile {{ version 2.0; format ascii; class {class}; object psi; }}
dimensions [0 0 0 0 0 0 0]; internalField uniform {zero};
boundaryField {{ {patches} }}"
        );
        let f = parse_str(&text, "psi").unwrap();
        let mut vf = VolField::<T>::from_file(&f, mesh).unwrap();
        vf.internal = v;
        GeoField::from_vol(vf, mesh, geo, "psi").unwrap()
    }

    /// A face flux of both signs on the first `n` faces: S·(1, −0.6, 0.2), scaled per internal
    /// face by 0.6, 0.9 or 1.2.
    fn test_flux(mesh: &PolyMesh, geo: &Geometry, n: usize) -> Vec<f64> {
        let ni = mesh.n_internal_faces();
        (0..n)
            .map(|f| {
                let s = if f < ni {
                    0.6 + 0.3 * (f % 3) as f64
                } else {
                    1.0
                };
                geo.face_areas[f].dot(&Vec3::new(1.0, -0.6, 0.2)) * s
            })
            .collect()
    }

    /// A one-cell-thick box mesh whose z patches are `empty` (a 2-D case), its geometry and
    /// addressing.
    fn box_with_empty_z(nx: usize, ny: usize) -> (PolyMesh, Geometry, Arc<LduAddressing>) {
        let mut mesh = box_mesh(nx, ny, 1);
        for p in mesh.patches.iter_mut().filter(|p| p.name.starts_with('z')) {
            p.patch_type = "empty".into();
        }
        let geo = Geometry::new(&mesh);
        let addr = Arc::new(LduAddressing::from_mesh(&mesh));
        (mesh, geo, addr)
    }

    /// An `empty` patch takes no coefficients in a new matrix; a term of a field that does not
    /// say `empty` there still gets them (made where it sets them), sums keep them, and
    /// `add_sp` is `add_scaled(sp, 1)` to the last bit.
    #[test]
    fn empty_patches_take_no_coefficients_unless_a_term_sets_them() {
        let (mesh, geo, addr) = box_with_empty_z(4, 3);
        let sizes = |m: &FvMatrix<f64>| -> Vec<(usize, usize)> {
            (0..mesh.patches.len())
                .map(|pi| (m.internal_coeffs[pi].len(), m.boundary_coeffs[pi].len()))
                .collect()
        };
        let full: Vec<(usize, usize)> = mesh.patches.iter().map(|p| (p.size, p.size)).collect();
        let none_on_empty: Vec<(usize, usize)> = mesh
            .patches
            .iter()
            .map(|p| {
                if p.patch_type == "empty" {
                    (0, 0)
                } else {
                    (p.size, p.size)
                }
            })
            .collect();
        let mut m: FvMatrix<f64> = FvMatrix::new(addr.clone(), &mesh);
        assert_eq!(sizes(&m), none_on_empty);
        // zeroGradient on every patch, the empty ones included
        let x: Vec<f64> = geo.cell_centres.iter().map(|c| c[0] + 2.0 * c[1]).collect();
        let psi = field(&mesh, &geo, "volScalarField", x.clone());
        let gamma = vec![1.5; mesh.n_faces()];
        let lap_of = || {
            laplacian(
                &addr,
                &mesh,
                &geo,
                &gamma,
                &psi,
                LaplacianScheme::Corrected,
                None,
            )
        };
        let lap = lap_of();
        assert_eq!(sizes(&lap), full);
        m.add_scaled(&lap, 2.0);
        assert_eq!(sizes(&m), full);
        for pi in 0..mesh.patches.len() {
            for (a, b) in m.internal_coeffs[pi].iter().zip(&lap.internal_coeffs[pi]) {
                assert_eq!(*a, 2.0 * b);
            }
        }
        let sp_coeff: Vec<f64> = x.iter().map(|v| v - 0.7).collect();
        let (mut a, mut b) = (lap_of(), lap_of());
        a.add_scaled(&sp(&addr, &mesh, &geo, &sp_coeff), 1.0);
        b.add_sp(&sp_coeff, &geo);
        assert_eq!(a.ldu.diag, b.ldu.diag);
        assert_ne!(b.ldu.diag, lap.ldu.diag);
    }

    /// `add_laplacian_uncorrected(m, .., s)` is `m.add_scaled(&laplacian(.., Uncorrected,
    /// None), s)` to the last bit, for a scalar and a vector field with value-fixing,
    /// gradient and `empty` patches, on a matrix that already holds a convection term.
    #[test]
    fn add_laplacian_uncorrected_is_add_scaled_of_the_laplacian() {
        let (mesh, geo, addr) = box_with_empty_z(5, 4);
        fn with_bcs<T: FieldValue>(
            mesh: &PolyMesh,
            geo: &Geometry,
            class: &str,
            value: &str,
            v: Vec<T>,
        ) -> GeoField<T> {
            let text = format!(
                "FoamFile {{ version 2.0; format ascii; class {class}; object psi; }}
dimensions [0 0 0 0 0 0 0]; internalField uniform {value};
boundaryField {{ xmin {{ type fixedValue; value uniform {value}; }}
xmax {{ type zeroGradient; }} ymin {{ type fixedGradient; gradient uniform {value}; }}
ymax {{ type fixedValue; value uniform {value}; }} zmin {{ type empty; }} zmax {{ type empty; }} }}"
            );
            let f = parse_str(&text, "psi").unwrap();
            let mut vf = VolField::<T>::from_file(&f, mesh).unwrap();
            vf.internal = v;
            GeoField::from_vol(vf, mesh, geo, "psi").unwrap()
        }
        let cells = &geo.cell_centres;
        let gamma: Vec<f64> = (0..mesh.n_faces())
            .map(|f| 0.3 + 0.1 * (f % 7) as f64)
            .collect();
        let phi = test_flux(&mesh, &geo, mesh.n_faces());
        fn check<T: FieldValue + PartialEq + std::fmt::Debug>(
            addr: &Arc<LduAddressing>,
            mesh: &PolyMesh,
            geo: &Geometry,
            psi: &GeoField<T>,
            gamma: &[f64],
            phi: &[f64],
        ) {
            let conv = div(addr, mesh, geo, phi, psi, ConvectionScheme::Upwind);
            let mut a = conv.clone();
            a.add_scaled(
                &laplacian(
                    addr,
                    mesh,
                    geo,
                    gamma,
                    psi,
                    LaplacianScheme::Uncorrected,
                    None,
                ),
                -1.3,
            );
            let mut b = conv;
            add_laplacian_uncorrected(&mut b, mesh, geo, gamma, psi, -1.3);
            assert_eq!(a.ldu.diag, b.ldu.diag);
            assert_eq!(a.ldu.lower, b.ldu.lower);
            assert_eq!(a.ldu.upper, b.ldu.upper);
            assert_eq!(a.source, b.source);
            assert_eq!(a.internal_coeffs, b.internal_coeffs);
            assert_eq!(a.boundary_coeffs, b.boundary_coeffs);
            assert_eq!(a.coupled, b.coupled);
            assert!(a.face_flux_correction.is_none() && b.face_flux_correction.is_none());
        }
        let s = with_bcs(
            &mesh,
            &geo,
            "volScalarField",
            "0.4",
            cells.iter().map(|x| x[0] * x[0] - x[1]).collect(),
        );
        check(&addr, &mesh, &geo, &s, &gamma, &phi);
        let v = with_bcs(
            &mesh,
            &geo,
            "volVectorField",
            "(0.4 -0.2 0)",
            cells.iter().map(|x| Vec3::new(x[1], -x[0], 0.0)).collect(),
        );
        check(&addr, &mesh, &geo, &v, &gamma, &phi);
    }

    /// The moved component systems are the copied one, and `flux_with` of the moved matrix
    /// is `flux` of the original, bit for bit.
    #[test]
    fn moved_component_system_is_the_copied_one() {
        let mesh = box_mesh(4, 3, 2);
        let geo = Geometry::new(&mesh);
        let addr = Arc::new(LduAddressing::from_mesh(&mesh));
        let x: Vec<f64> = geo
            .cell_centres
            .iter()
            .map(|c| c[0] - 2.0 * c[1] * c[2])
            .collect();
        let psi = field(&mesh, &geo, "volScalarField", x);
        let gamma: Vec<f64> = (0..mesh.n_faces())
            .map(|f| 1.0 + 0.2 * (f % 5) as f64)
            .collect();
        let mut m = laplacian(
            &addr,
            &mesh,
            &geo,
            &gamma,
            &psi,
            LaplacianScheme::Corrected,
            Some(&fvc::grad(&mesh, &geo, &psi)),
        );
        m.add_volume_source(&vec![0.5; mesh.n_cells], &geo);
        let (c, bc) = m.component_system(0, &mesh);
        let flux = m.flux(&psi, &mesh);
        let (i, bi) = m.clone().into_component_system(0, &mesh);
        let (t, bt) = m.take_component_system(0, &mesh);
        for (l, bl) in [(&i, &bi), (&t, &bt)] {
            assert_eq!((&l.diag, &l.lower, &l.upper), (&c.diag, &c.lower, &c.upper));
            assert_eq!(bl, &bc);
        }
        assert!(m.ldu.diag.is_empty());
        assert_eq!(m.flux_with(&t, &psi, &mesh), flux);
    }

    /// limitedLinearV limits a vector field with the scalar ratio along the face's difference:
    /// on ψ = (f, 2f, 0) its weights are limitedLinear's on f (the ratio is the same), and
    /// they lie between upwind and linear; on a field whose components differ it is not the
    /// |ψ|²-limited limitedLinear of vectors.
    #[test]
    fn limited_linear_v_uses_the_ratio_along_the_difference() {
        let mesh = box_mesh(9, 7, 2);
        let geo = Geometry::new(&mesh);
        let f = |x: &Vec3| (3.0 * x[0]).sin() + x[1] * x[1] + if x[0] > 0.5 { 0.7 } else { 0.0 };
        let cells = &geo.cell_centres;
        let s = field(&mesh, &geo, "volScalarField", cells.iter().map(f).collect());
        let v = field(
            &mesh,
            &geo,
            "volVectorField",
            cells
                .iter()
                .map(|x| Vec3::new(f(x), 2.0 * f(x), 0.0))
                .collect(),
        );
        let ni = mesh.n_internal_faces();
        let phi = test_flux(&mesh, &geo, ni);
        let (k, grad) = (1.0, GradScheme::GAUSS_LINEAR);
        let wv = convection_weights(
            &mesh,
            &geo,
            &phi,
            &v,
            ConvectionScheme::LimitedLinearV { k, grad },
        );
        let ws = convection_weights(
            &mesh,
            &geo,
            &phi,
            &s,
            ConvectionScheme::LimitedLinear { k, grad },
        );
        let mut limited = 0;
        for f in 0..ni {
            // (where ψ_P = ψ_N the weight does not matter and the degenerate ratios differ)
            let df = s.internal[mesh.neighbour[f] as usize] - s.internal[mesh.owner[f] as usize];
            if df.abs() < 1e-12 {
                continue;
            }
            assert!(
                (wv[f] - ws[f]).abs() < 1e-12,
                "face {f}: {} {}",
                wv[f],
                ws[f]
            );
            let (w, up) = (geo.weights[f], if phi[f] >= 0.0 { 1.0 } else { 0.0 });
            assert!((wv[f] - w.min(up)) >= -1e-15 && (w.max(up) - wv[f]) >= -1e-15);
            if (wv[f] - w).abs() > 1e-9 {
                limited += 1;
            }
        }
        assert!(
            limited > 0 && limited < ni,
            "{limited} of {ni} faces limited"
        );
        // components that differ: not the |ψ|² limiter of limitedLinear
        let u = field(
            &mesh,
            &geo,
            "volVectorField",
            cells
                .iter()
                .map(|x| Vec3::new(f(x), -x[0] * x[1] + 0.2, (2.0 * x[1]).cos()))
                .collect(),
        );
        let a = convection_weights(
            &mesh,
            &geo,
            &phi,
            &u,
            ConvectionScheme::LimitedLinearV { k, grad },
        );
        let b = convection_weights(
            &mesh,
            &geo,
            &phi,
            &u,
            ConvectionScheme::LimitedLinear { k, grad },
        );
        assert!(a.iter().zip(&b).any(|(x, y)| (x - y).abs() > 1e-6));
    }

    /// The deferred operator at the current ψ is the implicit one: (A ψ − s) of upwind plus
    /// the explicit correction equals (A ψ − s) of limitedLinearV's weights, cell by cell,
    /// and its matrix is upwind's.
    #[test]
    fn deferred_convection_is_the_scheme_at_the_current_field() {
        let mesh = box_mesh(7, 6, 2);
        let geo = Geometry::new(&mesh);
        let addr = Arc::new(LduAddressing::from_mesh(&mesh));
        let cells = &geo.cell_centres;
        let u = field(
            &mesh,
            &geo,
            "volVectorField",
            cells
                .iter()
                .map(|x| {
                    Vec3::new(
                        (3.0 * x[0]).sin() + x[1],
                        x[0] * x[1],
                        0.3 * x[2] - (x[0] > 0.5) as u8 as f64,
                    )
                })
                .collect(),
        );
        let ni = mesh.n_internal_faces();
        let phi = test_flux(&mesh, &geo, mesh.n_faces());
        let sch = ConvectionScheme::LimitedLinearV {
            k: 1.0,
            grad: GradScheme::GAUSS_LINEAR,
        };
        let imp = div(&addr, &mesh, &geo, &phi, &u, sch);
        let dfr = div_deferred(&addr, &mesh, &geo, &phi, &u, sch);
        let up = div(&addr, &mesh, &geo, &phi, &u, ConvectionScheme::Upwind);
        assert_eq!(dfr.ldu.lower, up.ldu.lower);
        assert_eq!(dfr.ldu.diag, up.ldu.diag);
        let op = |m: &FvMatrix<Vec3>| -> Vec<Vec3> {
            let mut out = vec![Vec3::zeros(); mesh.n_cells];
            for c in 0..mesh.n_cells {
                out[c] = u.internal[c] * m.ldu.diag[c] - m.source[c];
            }
            for f in 0..ni {
                let (o, n) = (mesh.owner[f] as usize, mesh.neighbour[f] as usize);
                out[o] += u.internal[n] * m.ldu.upper[f];
                out[n] += u.internal[o] * m.ldu.lower[f];
            }
            out
        };
        let (a, b, c_up) = (op(&imp), op(&dfr), op(&up));
        let scale = a.iter().map(|v| v.norm()).fold(0.0, f64::max);
        let mut differs = false;
        for c in 0..mesh.n_cells {
            assert!(
                (a[c] - b[c]).norm() <= 1e-12 * scale,
                "cell {c}: {:?} {:?}",
                a[c],
                b[c]
            );
            differs |= (c_up[c] - a[c]).norm() > 1e-9 * scale;
        }
        assert!(differs, "the limiter changed nothing");
    }
}
