//! Moving-mesh (ALE) pieces of the incompressible solver, as pimpleFoam does them on a
//! `dynamicMotionSolverFvMesh`:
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

use super::piso::PisoSetup;
use crate::mesh::{Geometry, PolyMesh, Vec3};
use crate::nonconformal::stitch::Stitched;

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

/// Area vectors of the stitched faces at the start of the step: a face that is a base face
/// takes the area its base face had at the old position (`old_base_areas`); an interface
/// sub-face keeps its current one (`new_areas`).
pub fn old_face_areas(st: &Stitched, old_base_areas: &[Vec3], new_areas: &[Vec3]) -> Vec<Vec3> {
    let mut out = new_areas.to_vec();
    for (f, &s) in st.base_to_stitched.iter().enumerate() {
        if !st.interface_face[f] {
            out[s as usize] = old_base_areas[f];
        }
    }
    out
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
