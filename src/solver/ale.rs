//! Moving-mesh (ALE) pieces of the incompressible solver that sit outside the PISO/PIMPLE
//! step itself, as pimpleFoam does them on a `dynamicMotionSolverFvMesh`:
//!
//! * Courant number of the flux relative to the mesh, φ − φ_mesh (pimpleFoam's
//!   `CourantNo.H` sees φ after `fvc::makeRelative`), for `adjustTimeStep`.
//! * The old-level flux in ddtCorr: pimpleFoam's `fvc::ddtCorr(U, phi, Uf)` on a moving mesh
//!   is `S·U_f⁰ − S·(U⁰)_f` with U_f⁰ the face velocity whose normal part carries φ⁰ through
//!   the face *where it was*: with the face normal n⁰ of the old position,
//!   S·U_f⁰ − S·(U⁰)_f = (S·n⁰)(φ⁰/|S⁰| − n⁰·(U⁰)_f) ≈ φ⁰ − S⁰·(U⁰)_f. The old level's
//!   interpolated flux therefore uses the old face area vectors S⁰; with the current S a
//!   rotor face sees a spurious ω Δt |S| |U| difference (for fluid turning with the rotor
//!   φ⁰ is the right flux of the new face, S·(U⁰)_f is not). Interface sub-faces are new
//!   every step and keep their current S.
//! * `correctPhi`: pimpleFoam projects the flux after each mesh motion (CorrectPhi: solve
//!   ∇·(∇pcorr) = ∇·φ with the `pcorr` solver, φ −= flux(pcorr)), because its AMI weights
//!   change. granfoam carries the fluxes over through the base faces and splits each
//!   interface face's flux over its new sub-faces (½ (w_r φ_i − w_s φ_j)), which leaves the
//!   cells next to the interface with a small divergence (up to ~5 % of a cell's flux
//!   magnitude on mixerVesselAMI2D); with `correctPhi yes` the same projection removes it
//!   ([`correct_phi`]). As in pimpleFoam, whose ddtCorr takes the old level from U_f⁰ (set
//!   before the motion, not touched by the projection), ddtCorr keeps the carried-over flux
//!   (`PisoState::phi_before_correct`): feeding it the projected flux instead puts the pcorr
//!   gradient into U every step. granfoam keeps the carried-over flux of the moved faces
//!   (pimpleFoam rebuilds it as S·U_f⁰ with the moved S first): for fluid turning with the
//!   rotor φ⁰ is the right flux of the moved face.

use super::log::RunLog;
use super::piso::{PisoSetup, PisoState};
use crate::fields::{GeoField, PatchField};
use crate::io::foam::FoamError;
use crate::mesh::{Geometry, PolyMesh, Vec3};

/// Courant number (mean, max) of `phi` relative to the mesh motion of the last step
/// (`setup.mesh_phi`; the absolute flux on a static mesh).
pub fn relative_courant(setup: &PisoSetup, phi: &[f64], dt: f64) -> (f64, f64) {
    match &setup.mesh_phi {
        Some(m) if m.len() == phi.len() => {
            let rel: Vec<f64> = phi.iter().zip(m).map(|(a, b)| a - b).collect();
            super::piso::courant(&setup.mesh, &setup.geo, &rel, dt)
        }
        _ => super::piso::courant(&setup.mesh, &setup.geo, phi, dt),
    }
}

/// Flux of an old-time velocity level (`cells`, boundary values `boundary`) for ddtCorr:
/// linear interpolation as `fvc::flux_of`, dotted with the face areas of the old mesh
/// position where the mesh moves (`setup.old_face_areas`), else with the current ones.
/// (The backward scheme's combination of old and old-old levels is taken with the same
/// one-step-old areas, an approximation of O(ω Δt) on the old-old part.)
pub fn old_level_flux(
    setup: &PisoSetup,
    mesh: &PolyMesh,
    geo: &Geometry,
    cells: &[Vec3],
    boundary: &[Vec<Vec3>],
) -> Vec<f64> {
    let Some(sf0) = setup
        .old_face_areas
        .as_ref()
        .filter(|s| s.len() == mesh.n_faces())
    else {
        return crate::fvc::flux_of(mesh, geo, cells, boundary);
    };
    let mut phi = vec![0.0; mesh.n_faces()];
    for f in 0..mesh.n_internal_faces() {
        let w = geo.weights[f];
        let uf = w * cells[mesh.owner[f] as usize] + (1.0 - w) * cells[mesh.neighbour[f] as usize];
        phi[f] = uf.dot(&sf0[f]);
    }
    for (pi, p) in mesh.patches.iter().enumerate() {
        if boundary[pi].len() != p.size {
            continue;
        }
        for (j, f) in p.range().enumerate() {
            let n = geo.partner_cell[f];
            let uf = if n != u32::MAX {
                let w = geo.weights[f];
                w * cells[mesh.owner[f] as usize] + (1.0 - w) * cells[n as usize]
            } else {
                boundary[pi][j]
            };
            phi[f] = uf.dot(&sf0[f]);
        }
    }
    phi
}

/// `correctPhi` of the PIMPLE dictionary (off when absent); an error for a value that is
/// not a switch.
pub fn correct_phi_on(setup: &PisoSetup) -> Result<bool, FoamError> {
    Ok(setup
        .solution
        .algorithm("PIMPLE")
        .opt_switch("correctPhi")?
        .unwrap_or(false))
}

/// pimpleFoam's CorrectPhi after a mesh motion (incompressible, rAUf = 1): pcorr with the
/// conditions of p (fixedValue 0 where p is fixed, coupled and empty patches as p's,
/// zeroGradient elsewhere), `laplacian(pcorr) = div(phi)` (scheme `laplacian(rAUf,pcorr)`,
/// nNonOrthogonalCorrectors + 1 times, p's reference cell where p needs one), solver
/// `pcorr`; φ −= flux(pcorr). The rigid rotation changes no volume, so the absolute flux is
/// made divergence-free.
pub fn correct_phi(
    setup: &PisoSetup,
    st: &mut PisoState,
    log: &mut RunLog,
) -> Result<(), FoamError> {
    let mesh = &setup.mesh;
    let geo = &setup.geo;
    let mut src = st.p.source.clone();
    src.name = "pcorr".into();
    src.internal = vec![0.0; mesh.n_cells];
    for (pi, pf) in src.boundary.iter_mut().enumerate() {
        let b = &st.p.bcs[pi];
        let n = mesh.patches[pi].size;
        let (ty, value) = if b.is_empty() || b.coupled() {
            (pf.bc_type.clone(), pf.value.as_ref().map(|_| vec![0.0; n]))
        } else if b.fixes_value() {
            ("fixedValue".to_string(), Some(vec![0.0; n]))
        } else {
            ("zeroGradient".to_string(), None)
        };
        let dict = if ty == pf.bc_type {
            pf.dict.clone()
        } else {
            Default::default()
        };
        *pf = PatchField {
            patch: pf.patch.clone(),
            bc_type: ty,
            dict,
            value,
        };
    }
    let mut pcorr = GeoField::from_vol(src, mesh, geo, "pcorr (correctPhi)")?;
    st.phi_before_correct = Some(st.phi.clone());
    let lap = crate::discretisation::laplacian_scheme(&setup.schemes, "laplacian(rAUf,pcorr)")?;
    let ones = vec![1.0; mesh.n_faces()];
    let div = crate::fvc::div_flux(mesh, geo, &st.phi);
    let controls = setup.solution.solver("pcorr")?;
    let p_fixed = st.p.bcs.iter().any(|b| b.fixes_value());
    for nonorth in 0..=setup.n_non_orth {
        let gp = crate::fvc::grad(mesh, geo, &pcorr);
        let mut eqn = crate::fvm::laplacian(&setup.addr, mesh, geo, &ones, &pcorr, lap, Some(&gp));
        eqn.add_volume_source(&div, geo);
        if !p_fixed {
            if let Some((cell, _)) = setup.p_ref {
                if cell < mesh.n_cells {
                    eqn.set_reference(cell, 0.0);
                }
            }
        }
        let (m, b) = eqn.component_system(0, mesh);
        let perf = setup
            .solvers
            .solve(&m, &mut pcorr.internal, &b, &controls, "pcorr", "pcorr")?;
        log.line(&perf.to_string());
        pcorr.correct_bcs(mesh, geo);
        if nonorth == setup.n_non_orth {
            let flux = eqn.flux(&pcorr, mesh);
            for (f, x) in st.phi.iter_mut().zip(&flux) {
                *f -= x;
            }
        }
    }
    Ok(())
}
