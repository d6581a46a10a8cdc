//! Incompressible laminar flow with PISO pressure-velocity coupling (the icoFoam algorithm):
//!
//! ∂U/∂t + ∇·(φ U) − ∇·(ν ∇U) = −∇p,   ∇·U = 0
//!
//! Per time step: momentum predictor `M U = −∇p` (M = ddt + div(φ,·) − laplacian(ν,·));
//! then `nCorrectors` times: A = diag(M)/V, HbyA = H(U)/A, φ* = S·(HbyA)_f + ddtCorr,
//! pressure `∇·((1/A)_f ∇p) = ∇·φ*` (nNonOrthogonalCorrectors + 1 times), φ = φ* − flux(p),
//! U = HbyA − ∇p/A. The face flux φ is the primary variable (momentum interpolation, no
//! checkerboarding). ddtCorr = c (φ⁰ − S·U⁰_f)/Δt with c = 1 − min(|φ⁰ − S·U⁰_f|/|φ⁰|, 1)
//! (0 on patches that fix U).
//! With `extrapolatePressure yes` the step's first p solve starts from p + (Δt/Δt⁰)(p − p⁰)
//! (the converged p does not depend on it).

use super::log::RunLog;
use crate::case::{ControlDict, FvSchemes, FvSolution};
use crate::discretisation::{
    convection_scheme, ddt_scheme, grad_scheme, laplacian_scheme, DdtScheme,
};
use crate::fields::{GeoField, VolField};
use crate::io::foam::{read_file, FoamError, Item};
use crate::matrix::{FvMatrix, LduAddressing};
use crate::mesh::{check::solution_directions, Geometry, PolyMesh, Vec3};
use crate::{fvc, fvm};
use std::path::Path;
use std::sync::Arc;

/// State of an incompressible run.
pub struct PisoState {
    /// Velocity.
    pub u: GeoField<Vec3>,
    /// Kinematic pressure.
    pub p: GeoField<f64>,
    /// Face volume flux.
    pub phi: Vec<f64>,
    /// Old-time flux.
    pub phi_old: Vec<f64>,
    /// Cumulative continuity error.
    pub cumulative_cont_err: f64,
    /// Old-old-time flux (backward ddt).
    pub phi_old_old: Option<Vec<f64>>,
    /// Previous time step (backward ddt).
    pub dt_old: Option<f64>,
    /// On a moving mesh: the old-time flux defect φ⁰ − S⁰·U⁰_f, evaluated in the old
    /// configuration and carried to the new faces (OpenFOAM's ddtCorr with the stored face
    /// velocity Uf); `None` on a static mesh (computed from φ⁰ and U⁰ on the fixed faces).
    pub ddt_defect: Option<Vec<f64>>,
    /// The flux as carried over by the mesh motion, before `correctPhi` projected `phi`:
    /// the next step's old level for ddtCorr (see [`super::ale::correct_phi`]).
    pub phi_before_correct: Option<Vec<f64>>,
    /// Non-orthogonal correction fluxes of the interface sub-faces, evaluated once per time
    /// step (at the first pressure solve, from the pressure at the start of the step) and
    /// held over the step's correctors: (time, (face, flux) list). See
    /// [`pressure_corrector`].
    pub interface_correction: Option<(f64, Vec<(u32, f64)>)>,
    /// `extrapolatePressure`'s pressure history.
    pub p_history: super::linsolve::PressureHistory,
}

/// The constant inputs.
pub struct PisoSetup {
    /// Mesh.
    pub mesh: PolyMesh,
    /// Geometry.
    pub geo: Geometry,
    /// Matrix pattern.
    pub addr: Arc<LduAddressing>,
    /// Kinematic viscosity.
    pub nu: f64,
    /// Schemes.
    pub schemes: FvSchemes,
    /// Solution controls.
    pub solution: FvSolution,
    /// Corrector counts.
    pub n_correctors: usize,
    /// Non-orthogonal correctors.
    pub n_non_orth: usize,
    /// Whether to solve the momentum predictor.
    pub momentum_predictor: bool,
    /// `extrapolatePressure` (granfoam's own switch, default off): the first p solve of a step
    /// starts from p + (Δt/Δt⁰)(p − p⁰), p⁰ the pressure at the end of the step before (see
    /// [`super::two_phase::setup::PimpleControls::extrapolate_pressure`]).
    pub extrapolate_pressure: bool,
    /// Pressure reference cell and value (when no patch fixes p).
    pub p_ref: Option<(usize, f64)>,
    /// Solved components of U.
    pub directions: [bool; 3],
    /// pimpleFoam (laminar stress with the explicit ∇·(ν dev2(∇Uᵀ)) term, UFinal solvers)
    /// rather than icoFoam.
    pub pimple: bool,
    /// PIMPLE outer correctors (1 for PISO).
    pub n_outer: usize,
    /// Equation relaxation of U (and on the final outer iteration).
    pub relax_u: Option<f64>,
    /// Equation relaxation of U on the final iteration.
    pub relax_u_final: Option<f64>,
    /// Field relaxation of p.
    pub relax_p: Option<f64>,
    /// Field relaxation of p on the final iteration.
    pub relax_p_final: Option<f64>,
    /// Momentum sources (fvOptions).
    pub fv_options: Vec<super::fv_options::SemiImplicitSource>,
    /// Linear solvers, reused across steps.
    pub solvers: super::linsolve::SolverCache,
    /// Mesh fluxes (swept volume / Δt) of the step on a moving mesh: convection uses the
    /// flux relative to the mesh, φ − φ_mesh (ALE); continuity keeps the absolute φ (the
    /// rigid rotation changes no volume).
    pub mesh_phi: Option<Vec<f64>>,
    /// MRF zones (constant/MRFProperties).
    pub mrf: Vec<super::mrf::MrfZone>,
    /// Face area vectors at the start of the step on a moving mesh (ddtCorr's old level,
    /// see [`super::ale::old_level_flux`]).
    pub old_face_areas: Option<Vec<Vec3>>,
}

fn read_nu(case: &Path) -> Result<f64, FoamError> {
    let tp = read_file(&case.join("constant/transportProperties"))?;
    let d = &tp.dict;
    // `nu [0 2 -1 0 0 0 0] 0.01;` or `nu 0.01;` or `nu nu [..] 0.01;`
    let items = d.stream("nu").ok_or_else(|| {
        FoamError::content(
            d.location("nu"),
            "missing keyword 'nu' (kinematic viscosity) in transportProperties",
        )
    })?;
    items
        .iter()
        .rev()
        .find_map(|i| i.as_f64())
        .ok_or_else(|| FoamError::content(d.location("nu"), "'nu' must give a number"))
}

impl PisoSetup {
    /// Read what the algorithm needs from the case.
    pub fn read(case: &Path, mesh: PolyMesh, algorithm: &str) -> Result<Self, FoamError> {
        let geo = Geometry::new(&mesh);
        Self::read_with(case, mesh, geo, algorithm)
    }

    /// As [`PisoSetup::read`] with the geometry given (a stitched mesh's).
    pub fn read_with(
        case: &Path,
        mesh: PolyMesh,
        geo: Geometry,
        algorithm: &str,
    ) -> Result<Self, FoamError> {
        let addr = Arc::new(LduAddressing::from_mesh(&mesh));
        let schemes = FvSchemes::read(case)?;
        let solution = FvSolution::read(case)?;
        let alg = solution.algorithm(algorithm);
        let nu = read_nu(case)?;
        let dirs = solution_directions(&mesh, &geo);
        let pimple = algorithm == "PIMPLE";
        if pimple {
            super::laminar::check_laminar(case)?;
        }
        let rf = solution
            .dict
            .sub_dict("relaxationFactors")
            .cloned()
            .unwrap_or_default();
        let factor = |section: &str, name: &str| -> Option<f64> {
            let d = rf.sub_dict(section)?;
            d.scalar(name)
        };
        let fv_options = super::fv_options::read(case)?;
        let mrf = super::mrf::read(case, &mesh)?;
        let p_ref = Some((
            alg.opt_label("pRefCell")?.unwrap_or(0).max(0) as usize,
            alg.opt_scalar("pRefValue")?.unwrap_or(0.0),
        ));
        let solvers = super::linsolve::SolverCache::default();
        solvers.set_face_weights(&geo.face_areas, mesh.n_internal_faces());
        Ok(PisoSetup {
            n_correctors: alg.opt_label("nCorrectors")?.unwrap_or(1).max(1) as usize,
            n_non_orth: alg
                .opt_label("nNonOrthogonalCorrectors")?
                .unwrap_or(0)
                .max(0) as usize,
            momentum_predictor: alg.opt_switch("momentumPredictor")?.unwrap_or(true),
            extrapolate_pressure: alg.opt_switch("extrapolatePressure")?.unwrap_or(false),
            mesh,
            geo,
            addr,
            nu,
            schemes,
            solution,
            p_ref,
            directions: [dirs[0] == 1, dirs[1] == 1, dirs[2] == 1],
            pimple,
            n_outer: if pimple {
                alg.opt_label("nOuterCorrectors")?.unwrap_or(1).max(1) as usize
            } else {
                1
            },
            // icoFoam relaxes nothing; pimpleFoam falls back from <name>Final to <name>
            relax_u: factor("equations", "U").filter(|_| pimple),
            relax_u_final: factor("equations", "UFinal")
                .or(factor("equations", "U"))
                .filter(|_| pimple),
            relax_p: factor("fields", "p").filter(|_| pimple),
            relax_p_final: factor("fields", "pFinal")
                .or(factor("fields", "p"))
                .filter(|_| pimple),
            fv_options,
            solvers,
            mesh_phi: None,
            mrf,
            old_face_areas: None,
        })
    }
}

impl PisoState {
    /// Read U and p from time directory `dir`; φ from the file or from U.
    pub fn read(dir: &Path, s: &PisoSetup) -> Result<Self, FoamError> {
        Self::read_moving(dir, s, None)
    }

    /// As [`PisoState::read`]; on a stitched mesh the flux file (base-mesh faces) is mapped
    /// onto the stitched faces.
    pub fn read_moving(
        dir: &Path,
        s: &PisoSetup,
        moving: Option<&crate::motion::MovingMesh>,
    ) -> Result<Self, FoamError> {
        let uf = read_file(&dir.join("U"))?;
        let u = GeoField::from_vol(
            VolField::<Vec3>::from_file(&uf, &s.mesh)?,
            &s.mesh,
            &s.geo,
            &uf.path.display().to_string(),
        )?;
        let pf = read_file(&dir.join("p"))?;
        let p = GeoField::from_vol(
            VolField::<f64>::from_file(&pf, &s.mesh)?,
            &s.mesh,
            &s.geo,
            &pf.path.display().to_string(),
        )?;
        // the flux written with the fields (restart), else from U
        let phi = if crate::io::foam::file::resolve(&dir.join("phi")).exists() {
            match moving {
                Some(mm) => {
                    let b = crate::fields::surface::read_surface_scalar(dir, "phi", &mm.base)?;
                    let mut out = vec![];
                    mm.stitched.flux_from_base(&b, &mut out);
                    out
                }
                None => crate::fields::surface::read_surface_scalar(dir, "phi", &s.mesh)?,
            }
        } else {
            let mut phi = fvc::flux(&s.mesh, &s.geo, &u);
            for z in &s.mrf {
                z.make_relative(&mut phi, &s.mesh, &s.geo, 0.0);
            }
            phi
        };
        Ok(PisoState {
            phi_old: phi.clone(),
            u,
            p,
            phi,
            cumulative_cont_err: 0.0,
            phi_old_old: None,
            dt_old: None,
            ddt_defect: None,
            phi_before_correct: None,
            interface_correction: None,
            p_history: Default::default(),
        })
    }
}

/// Courant number (mean, max) of the flux for time step `dt`.
pub fn courant(mesh: &PolyMesh, geo: &Geometry, phi: &[f64], dt: f64) -> (f64, f64) {
    let sum: Vec<f64> = abs_flux_sums(mesh, |f| [phi[f]])
        .iter()
        .map(|s| s[0])
        .collect();
    let max = sum
        .iter()
        .zip(&geo.cell_volumes)
        .map(|(s, v)| s / v)
        .fold(0.0, f64::max)
        * 0.5
        * dt;
    let mean = 0.5 * sum.iter().sum::<f64>() / geo.cell_volumes.iter().sum::<f64>() * dt;
    (mean, max)
}

/// Σ_f |φ_f| over each cell's faces for N face fluxes at once (`flux(f)` the N fluxes of
/// face f), internal faces then boundary faces, in face order: the sums of [`courant`].
pub fn abs_flux_sums<const N: usize>(
    mesh: &PolyMesh,
    flux: impl Fn(usize) -> [f64; N],
) -> Vec<[f64; N]> {
    let mut sum = vec![[0.0; N]; mesh.n_cells];
    let ni = mesh.n_internal_faces();
    for f in 0..mesh.n_faces() {
        let a = flux(f).map(f64::abs);
        let o = mesh.owner[f] as usize;
        for k in 0..N {
            sum[o][k] += a[k];
        }
        if f < ni {
            let n = mesh.neighbour[f] as usize;
            for k in 0..N {
                sum[n][k] += a[k];
            }
        }
    }
    sum
}

/// One time step from `t - dt` to `t`: `nOuterCorrectors` PIMPLE iterations (1 for PISO),
/// each a momentum assembly (+ predictor) and `nCorrectors` pressure corrections.
pub fn step(
    s: &PisoSetup,
    st: &mut PisoState,
    t: f64,
    dt: f64,
    log: &mut RunLog,
) -> Result<(), FoamError> {
    let mesh = &s.mesh;
    let geo = &s.geo;
    st.u.store_old();
    st.phi_old_old = Some(std::mem::replace(&mut st.phi_old, st.phi.clone()));
    if st.u.old_old.is_none() {
        st.phi_old_old = None;
    }
    if let Some(p) = st.phi_before_correct.take() {
        st.phi_old = p;
    }
    crate::fields::bc::hooks::set_time(&mut st.u, t);
    crate::fields::bc::hooks::set_time(&mut st.p, t);
    let rel = |phi: &[f64]| -> Vec<f64> {
        match &s.mesh_phi {
            Some(m) => phi.iter().zip(m).map(|(a, b)| a - b).collect(),
            None => phi.to_vec(),
        }
    };
    let (co_mean, co_max) = courant(mesh, geo, &rel(&st.phi), dt);
    log.line(&format!(
        "Courant Number mean: {} max: {}",
        g6(co_mean),
        g6(co_max)
    ));

    let ddt = ddt_scheme(&s.schemes, "ddt(U)")?;
    if ddt == DdtScheme::Steady {
        return Err(FoamError::content(
            s.schemes.dict.location("ddtSchemes"),
            "the incompressible solver needs a transient ddt(U) scheme (valid: Euler, backward)",
        ));
    }
    // backward: second order once an old-old level exists (Euler on the first step)
    let bdf = match (ddt, st.dt_old, &st.u.old_old) {
        (DdtScheme::Backward, Some(dt0), Some(_)) => Some(dt0),
        _ => None,
    };
    let (c_t, c_t00) = match bdf {
        Some(dt0) => (1.0 + dt / (dt + dt0), dt * dt / (dt0 * (dt + dt0))),
        None => (1.0, 0.0),
    };
    let conv = convection_scheme(&s.schemes, "div(phi,U)")?;
    let lap_u = laplacian_scheme(
        &s.schemes,
        if s.pimple {
            "laplacian(nuEff,U)"
        } else {
            "laplacian(nu,U)"
        },
    )?;
    // the non-orthogonal correction of laplacian(nu,U) takes grad(U)'s scheme, as OpenFOAM's
    // corrected snGrad does
    let grad_u = if lap_u.needs_grad() {
        Some(grad_scheme(&s.schemes, "grad(U)")?)
    } else {
        None
    };
    let lap_p = laplacian_scheme(&s.schemes, "laplacian((1|A(U)),p)")?;
    let nu_f = vec![s.nu; mesh.n_faces()];
    let p_fixed = st.p.bcs.iter().any(|b| b.fixes_value());

    // extrapolatePressure: the starting vector of the step's first p solve only
    let mut p_guess = st
        .p_history
        .start_step(&st.p.internal, dt, s.extrapolate_pressure);
    for outer in 0..s.n_outer {
        let final_outer = outer + 1 == s.n_outer;
        if s.n_outer > 1 {
            log.line(&format!("PIMPLE: iteration {}", outer + 1));
        }
        let p_prev = st.p.internal.clone();
        let phi_rel = rel(&st.phi);
        crate::fields::bc::hooks::set_flux(&mut st.u, mesh, &phi_rel);
        crate::fields::bc::hooks::set_flux(&mut st.p, mesh, &phi_rel);
        st.u.correct_bcs(mesh, geo);
        for z in &s.mrf {
            z.correct_boundary_velocity(&mut st.u, mesh, geo, t);
        }
        let mut ueqn: FvMatrix<Vec3> = match bdf {
            Some(dt0) => fvm::ddt_backward(
                &s.addr,
                mesh,
                geo,
                st.u.old_values(),
                st.u.old_old.as_deref(),
                dt,
                dt0,
            ),
            None => fvm::ddt(&s.addr, mesh, geo, &st.u, dt),
        };
        ueqn.add_scaled(&fvm::div(&s.addr, mesh, geo, &phi_rel, &st.u, conv), 1.0);
        ueqn.add_scaled(
            &match grad_u {
                Some(g) => fvm::laplacian_with(&s.addr, mesh, geo, &nu_f, &st.u, lap_u, g),
                None => fvm::laplacian(&s.addr, mesh, geo, &nu_f, &st.u, lap_u, None),
            },
            -1.0,
        );
        if s.pimple {
            // linearViscousStress: − ∇·(ν dev2(∇Uᵀ)) explicit
            let d = crate::fvc::tensor::div_nu_dev2_grad_u_t(mesh, geo, &st.u, s.nu);
            ueqn.add_volume_source(&d, geo);
        }
        for z in &s.mrf {
            z.add_coriolis(&mut ueqn, &st.u.internal, geo, t);
        }
        for src in &s.fv_options {
            src.add_to(&mut ueqn, geo, t);
        }
        let relax = if final_outer {
            s.relax_u_final
        } else {
            s.relax_u
        };
        if let Some(a) = relax {
            relax_matrix(&mut ueqn, &st.u, mesh, a);
        }
        if s.momentum_predictor {
            let gp = fvc::grad(mesh, geo, &st.p);
            let mut m = FvMatrix::new(s.addr.clone(), mesh);
            m.add_scaled(&ueqn, 1.0);
            let minus_gp: Vec<Vec3> = gp.iter().map(|g| -g).collect();
            m.add_volume_source(&minus_gp, geo);
            solve_vector(s, &m, &mut st.u, "U", s.pimple && final_outer, log)?;
        }
        let relax_p = if final_outer {
            s.relax_p_final
        } else {
            s.relax_p
        };
        for corr in 0..s.n_correctors {
            pressure_corrector(
                s,
                st,
                &ueqn,
                (t, dt),
                (c_t, c_t00),
                corr,
                p_fixed,
                lap_p,
                (&p_prev, relax_p),
                p_guess.take(),
                log,
            )?;
        }
    }
    Ok(())
}

#[allow(clippy::too_many_arguments)]
fn pressure_corrector(
    s: &PisoSetup,
    st: &mut PisoState,
    ueqn: &FvMatrix<Vec3>,
    (t, dt): (f64, f64),
    (c_t, c_t00): (f64, f64),
    corr: usize,
    p_fixed: bool,
    lap_p: crate::discretisation::LaplacianScheme,
    (p_prev, relax_p): (&[f64], Option<f64>),
    mut p_guess: Option<Vec<f64>>,
    log: &mut RunLog,
) -> Result<(), FoamError> {
    let mesh = &s.mesh;
    let geo = &s.geo;
    let a = ueqn.a(mesh, geo);
    let rau: Vec<f64> = a.iter().map(|x| 1.0 / x).collect();
    let h = ueqn.h(&st.u.internal, mesh, geo);
    let hbya: Vec<Vec3> = h.iter().zip(&rau).map(|(h, r)| h * *r).collect();
    // constrainHbyA: patches whose value may not be assigned keep U's values
    let mut hb: Vec<Vec<Vec3>> = Vec::with_capacity(mesh.patches.len());
    for (pi, p) in mesh.patches.iter().enumerate() {
        let b = &st.u.bcs[pi];
        if b.is_empty() {
            hb.push(vec![]);
        } else if b.coupled() {
            hb.push(
                p.range()
                    .map(|f| {
                        let w = geo.weights[f];
                        hbya[mesh.owner[f] as usize] * w
                            + hbya[geo.partner_cell[f] as usize] * (1.0 - w)
                    })
                    .collect(),
            );
        } else if !b.assignable() {
            hb.push(st.u.boundary[pi].clone());
        } else {
            hb.push(p.range().map(|f| hbya[mesh.owner[f] as usize]).collect());
        }
    }
    let mut phi_hbya = fvc::flux_of(mesh, geo, &hbya, &hb);
    // ddtCorr
    let mut rau_f = fvc::interpolate(mesh, geo, &rau);
    for f in mesh.n_internal_faces()..mesh.n_faces() {
        if geo.partner_cell[f] != u32::MAX {
            let w = geo.weights[f];
            rau_f[f] =
                w * rau[mesh.owner[f] as usize] + (1.0 - w) * rau[geo.partner_cell[f] as usize];
        }
    }
    // ddtCorr: c (φ*⁰ − S·U*⁰_f)/Δt with the time scheme's combination of old levels
    // (Euler: φ⁰, U⁰; backward: c₀ φ⁰ − c₀₀ φ⁰⁰, c₀ U⁰ − c₀₀ U⁰⁰), c from φ⁰ − S·U⁰_f
    let u0 = st.u.old_values();
    let phi_u0 = super::ale::old_level_flux(s, mesh, geo, u0, &st.u.boundary);
    let c_t0 = c_t + c_t00;
    let (phi_comb, phi_u_comb) = match (&st.u.old_old, &st.phi_old_old) {
        _ if st.ddt_defect.is_some() => (
            st.ddt_defect.clone().unwrap_or_default(),
            vec![0.0; mesh.n_faces()],
        ),
        (Some(u00), Some(phi00)) if c_t00 != 0.0 => {
            let uc: Vec<Vec3> = u0
                .iter()
                .zip(u00)
                .map(|(a, b)| a * c_t0 - b * c_t00)
                .collect();
            let bc: Vec<Vec<Vec3>> =
                st.u.boundary
                    .iter()
                    .map(|b| b.iter().map(|v| v * (c_t0 - c_t00)).collect())
                    .collect();
            let pc: Vec<f64> = st
                .phi_old
                .iter()
                .zip(phi00)
                .map(|(a, b)| c_t0 * a - c_t00 * b)
                .collect();
            (pc, super::ale::old_level_flux(s, mesh, geo, &uc, &bc))
        }
        _ => (st.phi_old.clone(), phi_u0.clone()),
    };
    // no coupling term on patches that fix U (or take no part)
    let mut use_corr = vec![true; mesh.n_faces()];
    for (pi, p) in mesh.patches.iter().enumerate() {
        if st.u.bcs[pi].fixes_value() || st.u.bcs[pi].is_empty() {
            use_corr[p.range()].iter_mut().for_each(|x| *x = false);
        }
    }
    for z in &s.mrf {
        z.zero_filter(&mut use_corr, mesh);
    }
    for f in 0..mesh.n_faces() {
        if !use_corr[f] {
            continue;
        }
        let corr_flux = match &st.ddt_defect {
            Some(d) => d[f],
            None => st.phi_old[f] - phi_u0[f],
        };
        let coeff = 1.0 - (corr_flux.abs() / (st.phi_old[f].abs() + 1e-15)).min(1.0);
        phi_hbya[f] += rau_f[f] * coeff * (phi_comb[f] - phi_u_comb[f]) / dt;
    }
    for z in &s.mrf {
        z.make_relative(&mut phi_hbya, mesh, geo, t);
    }
    // constrainPressure: fixedFluxPressure gradients consistent with phiHbyA
    crate::fields::bc::hooks::constrain_pressure(&mut st.p, mesh, geo, &phi_hbya, &st.u, &rau_f);
    for nonorth in 0..=s.n_non_orth {
        // OpenFOAM 1912's pisoControl::finalInnerIter: the last corrector of every outer
        // iteration solves with pFinal (not only the final outer iteration's)
        let final_inner = corr + 1 == s.n_correctors && nonorth == s.n_non_orth;
        let gp = fvc::grad(mesh, geo, &st.p);
        let mut peqn = fvm::laplacian(&s.addr, mesh, geo, &rau_f, &st.p, lap_p, Some(&gp));
        hold_interface_correction(&mut peqn, &mut st.interface_correction, mesh, t);
        let div = fvc::div_flux(mesh, geo, &phi_hbya);
        peqn.add_volume_source(&div, geo);
        if !p_fixed {
            if let Some((cell, v)) = s.p_ref {
                if cell < mesh.n_cells {
                    peqn.set_reference(cell, v);
                }
            }
        }
        let (m, b) = peqn.component_system(0, mesh);
        let name = if final_inner { "pFinal" } else { "p" };
        let controls = s
            .solution
            .solver(name)
            .or_else(|_| s.solution.solver("p"))?;
        if let Some(g) = p_guess.take() {
            st.p.internal = g;
        }
        let perf = s
            .solvers
            .solve(&m, &mut st.p.internal, &b, &controls, "p", name)?;
        log.line(&perf.to_string());
        st.p.correct_bcs(mesh, geo);
        if nonorth == s.n_non_orth {
            let pflux = peqn.flux(&st.p, mesh);
            for f in 0..mesh.n_faces() {
                st.phi[f] = phi_hbya[f] - pflux[f];
            }
        }
    }
    // continuity errors
    let cont = fvc::div_flux(mesh, geo, &st.phi);
    let vt: f64 = geo.cell_volumes.iter().sum();
    let local = dt
        * cont
            .iter()
            .zip(&geo.cell_volumes)
            .map(|(c, v)| c.abs() * v)
            .sum::<f64>()
        / vt;
    let global = dt
        * cont
            .iter()
            .zip(&geo.cell_volumes)
            .map(|(c, v)| c * v)
            .sum::<f64>()
        / vt;
    st.cumulative_cont_err += global;
    log.line(&format!(
        "time step continuity errors : sum local = {}, global = {}, cumulative = {}",
        g6(local),
        g6(global),
        g6(st.cumulative_cont_err)
    ));
    if let Some(a) = relax_p {
        // p.relax(): φ = φ_prev + α (φ − φ_prev), φ_prev from the start of the outer iteration
        for (x, x0) in st.p.internal.iter_mut().zip(p_prev) {
            *x = x0 + a * (*x - x0);
        }
        st.p.correct_bcs(mesh, geo);
    }
    let gp = fvc::grad(mesh, geo, &st.p);
    for c in 0..mesh.n_cells {
        st.u.internal[c] = hbya[c] - gp[c] * rau[c];
    }
    st.u.correct_bcs(mesh, geo);
    Ok(())
}

/// The non-orthogonal correction of the stitched interface's sub-faces (faces without a
/// point list), held over a time step.
///
/// A sub-face joins a rotor cell and a stator cell whose centres are offset tangentially by
/// up to half a cell, so its correction vector k = n − d/(n·d) is large and lies in the
/// interface. The correction k·(∇p)_f is then dominated by the tangential gradient of the
/// pressure's discretisation error at the interface, whose pattern follows the rotor/stator
/// configuration: after each re-matching it changes by a large fraction of itself, and the
/// non-orthogonal passes of every corrector would have to chase it (the second pass then
/// starts about 10³ times further from convergence than with the rotor held static, so the
/// pressure solves' iterations went up by a third). Here the sub-face corrections are
/// evaluated at the step's first pressure solve, from the pressure of the previous step on
/// the new configuration, and held for the rest of the step (a correction deferred by one
/// time step, as with nNonOrthogonalCorrectors 0, on the interface only); the other faces
/// follow fvSolution's nNonOrthogonalCorrectors. Steady states are unchanged (the held
/// value is the converged one), and the same rule applies with the rotor moving or static.
fn hold_interface_correction(
    peqn: &mut FvMatrix<f64>,
    held: &mut Option<(f64, Vec<(u32, f64)>)>,
    mesh: &PolyMesh,
    t: f64,
) {
    let Some(corr) = peqn.face_flux_correction.as_mut() else {
        return;
    };
    match held {
        Some((t_held, list)) if *t_held == t => {
            for &(f, c) in list.iter() {
                let f = f as usize;
                let d = corr[f] - c;
                // the matrix's source carries −c on the owner and +c on the neighbour
                peqn.source[mesh.owner[f] as usize] += d;
                peqn.source[mesh.neighbour[f] as usize] -= d;
                corr[f] = c;
            }
        }
        _ => {
            let list: Vec<(u32, f64)> = (0..mesh.n_internal_faces())
                .filter(|&f| mesh.face(f).is_empty())
                .map(|f| (f as u32, corr[f]))
                .collect();
            *held = Some((t, list));
        }
    }
}

/// OpenFOAM's fvMatrix::relax(α): make the diagonal at least the sum of the off-diagonal
/// magnitudes (boundary: the largest internal coefficient component), divide it by α and
/// move the difference to the source, S += (D − D₀) φ. For a scalar equation the component
/// extremes are the coefficient itself.
pub fn relax_matrix<T: crate::fields::FieldValue>(
    m: &mut FvMatrix<T>,
    psi: &GeoField<T>,
    mesh: &PolyMesh,
    alpha: f64,
) {
    if alpha <= 0.0 {
        return;
    }
    let cmpt_max_mag = |x: &T| (0..T::N).map(|k| x.cmpt(k).abs()).fold(0.0, f64::max);
    let cmpt_min = |x: &T| (0..T::N).map(|k| x.cmpt(k)).fold(f64::INFINITY, f64::min);
    let d0 = m.ldu.diag.clone();
    let mut d = m.ldu.diag.clone();
    let mut sum_off = m.ldu.sum_mag_off_diag();
    for (pi, p) in mesh.patches.iter().enumerate() {
        for (j, f) in p.range().enumerate() {
            let c = mesh.owner[f] as usize;
            let Some(ic) = m.internal_coeffs[pi].get(j) else {
                continue;
            };
            if m.coupled[pi].is_empty() {
                d[c] += cmpt_max_mag(ic);
            } else {
                d[c] += ic.cmpt(0);
                sum_off[c] += m.boundary_coeffs[pi][j].cmpt(0).abs();
            }
        }
    }
    for c in 0..d.len() {
        d[c] = d[c].abs().max(sum_off[c]);
        d[c] /= alpha;
    }
    for (pi, p) in mesh.patches.iter().enumerate() {
        for (j, f) in p.range().enumerate() {
            let c = mesh.owner[f] as usize;
            let Some(ic) = m.internal_coeffs[pi].get(j) else {
                continue;
            };
            if m.coupled[pi].is_empty() {
                d[c] -= cmpt_min(ic);
            } else {
                d[c] -= ic.cmpt(0);
            }
        }
    }
    for c in 0..d.len() {
        m.source[c] = m.source[c].add(&psi.internal[c].scale(d[c] - d0[c]));
    }
    m.ldu.diag = d;
}

fn solve_vector(
    s: &PisoSetup,
    m: &FvMatrix<Vec3>,
    u: &mut GeoField<Vec3>,
    name: &str,
    final_iter: bool,
    log: &mut RunLog,
) -> Result<(), FoamError> {
    let controls = if final_iter {
        s.solution
            .solver(&format!("{name}Final"))
            .or_else(|_| s.solution.solver(name))?
    } else {
        s.solution.solver(name)?
    };
    let entry = if final_iter { "UFinal" } else { "U" };
    super::linsolve::solve_components(
        &s.solvers,
        m,
        None,
        u,
        &s.mesh,
        s.directions,
        &controls,
        (name, entry),
        log,
    )?;
    u.correct_bcs(&s.mesh, &s.geo);
    Ok(())
}

/// `%g`-like formatting with 6 significant digits (OpenFOAM's log style).
pub fn g6(x: f64) -> String {
    if x == 0.0 {
        return "0".into();
    }
    let e = x.abs().log10().floor() as i32;
    if !(-5..6).contains(&e) {
        let s = format!("{:.5e}", x);
        let (m, ex) = s.split_once('e').unwrap_or((&s, "0"));
        let m = m.trim_end_matches('0').trim_end_matches('.');
        let ex: i32 = ex.parse().unwrap_or(0);
        format!("{m}e{}{:02}", if ex < 0 { '-' } else { '+' }, ex.abs())
    } else {
        let d = (5 - e).max(0) as usize;
        let s = format!("{:.*}", d, x);
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s
        }
    }
}

/// The rotated points of a moving mesh into `<time dir>/polyMesh/points`, as OpenFOAM
/// writes moving meshes.
pub fn write_moving_points(
    dir: &Path,
    mm: &crate::motion::MovingMesh,
    format: crate::io::foam::Format,
) -> Result<(), FoamError> {
    let pm = dir.join("polyMesh");
    std::fs::create_dir_all(&pm)
        .map_err(|e| FoamError::content(pm.display().to_string(), format!("cannot create: {e}")))?;
    crate::mesh::io::write_points(&pm, &mm.points, format)
        .map_err(|e| FoamError::content(pm.display().to_string(), e.to_string()))
}

/// Write U, p and phi at `time_name` (on a moving mesh: phi on the base mesh's faces, and
/// the current points in `<time>/polyMesh/points`, as OpenFOAM writes moving meshes).
pub fn write_state(
    case: &Path,
    time_name: &str,
    st: &PisoState,
    cd: &ControlDict,
    mesh: &PolyMesh,
    moving: Option<&crate::motion::MovingMesh>,
) -> Result<(), FoamError> {
    crate::case::write_time_dir(case, time_name, |dir| {
        crate::fields::write_vol_field(dir, &st.u.to_vol(), cd.write_format, time_name)?;
        crate::fields::write_vol_field(dir, &st.p.to_vol(), cd.write_format, time_name)?;
        let dims = Item::Sqr(
            [0, 3, -1, 0, 0, 0, 0]
                .iter()
                .map(|&x| Item::Label(x))
                .collect(),
        );
        let (phi, m) = match moving {
            Some(mm) => {
                let mut b = vec![];
                mm.stitched.flux_to_base(&st.phi, &mut b);
                (std::borrow::Cow::Owned(b), &mm.base)
            }
            None => (std::borrow::Cow::Borrowed(&st.phi[..]), mesh),
        };
        crate::fields::surface::write_surface_scalar(
            dir,
            "phi",
            &phi,
            dims,
            m,
            cd.write_format,
            time_name,
        )?;
        if let Some(mm) = moving.filter(|mm| mm.rotating()) {
            // the mesh flux of the step that ended here (OpenFOAM writes meshPhi too): a
            // restart's first Courant number is then the mesh-relative one
            let dims = Item::Sqr(
                [0, 3, -1, 0, 0, 0, 0]
                    .iter()
                    .map(|&x| Item::Label(x))
                    .collect(),
            );
            crate::fields::surface::write_surface_scalar(
                dir,
                "meshPhi",
                &mm.base_mesh_phi,
                dims,
                &mm.base,
                cd.write_format,
                time_name,
            )?;
            write_moving_points(dir, mm, cd.write_format)?;
        }
        Ok(())
    })?;
    Ok(())
}
