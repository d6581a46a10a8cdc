//! `granfoam run`: the time loop. The application is chosen from controlDict's
//! `application` (icoFoam and pimpleFoam cases run as incompressible PISO/PIMPLE);
//! `startFrom latestTime` restarts; fields are written at `writeInterval` (temporary
//! directory, then rename); Ctrl-C writes the current time and stops cleanly.

use super::log::RunLog;
use super::piso::{self, PisoSetup, PisoState};
use crate::case::control::{StartFrom, WriteControl};
use crate::case::{list_times, time_name, ControlDict};
use crate::io::foam::FoamError;
use crate::mesh::read_poly_mesh;
use crate::motion::MovingMesh;
use std::path::Path;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

/// Applications `run` knows.
pub const APPLICATIONS: &[&str] = &["icoFoam", "pimpleFoam", "twoPhaseEulerFoam"];

/// The time directory a run starts from (controlDict's `startFrom`).
pub fn start_time_dir(
    case: &Path,
    cd: &ControlDict,
) -> Result<crate::case::time_dirs::TimeDir, FoamError> {
    let times = list_times(case);
    match cd.start_from {
        StartFrom::LatestTime => times.last().cloned(),
        StartFrom::FirstTime => times.first().cloned(),
        StartFrom::StartTime => {
            crate::case::time_dirs::find_time(case, &time_name(cd.start_time, cd.time_precision))
        }
    }
    .ok_or_else(|| {
        FoamError::content(
            cd.dict.location("startFrom"),
            format!("no time directory to start from in {}", case.display()),
        )
    })
}

/// Run the case. Returns the final time.
pub fn run(case: &Path, quiet: bool, stop: Arc<AtomicBool>) -> Result<f64, FoamError> {
    let cd = ControlDict::read(case)?;
    let algorithm = match cd.application.as_str() {
        "icoFoam" => "PISO",
        "pimpleFoam" => "PIMPLE",
        "twoPhaseEulerFoam" => return super::two_phase::run::run(case, quiet, stop),
        other => {
            return Err(FoamError::content(
                cd.dict.location("application"),
                format!(
                    "application '{other}' is not available in granfoam yet (available: {})",
                    APPLICATIONS.join(", ")
                ),
            ))
        }
    };
    let start = start_time_dir(case, &cd)?;
    let mesh = read_poly_mesh(case)
        .map_err(|e| FoamError::content(case.display().to_string(), e.to_string()))?;
    let spec = crate::motion::read_dynamic_mesh_dict(case)?;
    let mut moving = MovingMesh::new(mesh.clone(), &spec, start.value)?;
    let mut setup = match &mut moving {
        Some(mm) => {
            let m = std::mem::take(&mut mm.stitched.mesh);
            let g = std::mem::take(&mut mm.stitched.geo);
            PisoSetup::read_with(case, m, g, algorithm)?
        }
        None => PisoSetup::read(case, mesh, algorithm)?,
    };
    if moving.as_ref().is_some_and(|m| m.rotating()) && !setup.mrf.is_empty() {
        return Err(FoamError::content(
            "constant/MRFProperties",
            "MRF zones on a rotating mesh are not supported: use either constant/dynamicMeshDict (rotor/stator) or constant/MRFProperties",
        ));
    }
    let mut st = PisoState::read_moving(&case.join(&start.name), &setup, moving.as_ref())?;
    if let Some(mm) = moving.as_mut() {
        if restore_mesh_flux(&case.join(&start.name), mm)? {
            setup.mesh_phi = Some(mm.mesh_phi.clone());
        }
    }
    let mut log = RunLog::new(quiet);
    let correct_phi = moving.is_some() && super::ale::correct_phi_on(&setup)?;
    if let Some(mm) = &moving {
        if let Some(z) = mm.zone() {
            log.line(&format!(
                "Rotating cellZone {} ({} cells): origin ({} {} {}), axis ({} {} {}), omega {} rad/s at t = {}",
                z.cell_zone,
                mm.moving_cells().iter().filter(|&&m| m).count(),
                piso::g6(z.origin.x), piso::g6(z.origin.y), piso::g6(z.origin.z),
                piso::g6(z.axis.x), piso::g6(z.axis.y), piso::g6(z.axis.z),
                piso::g6(z.omega_at(start.value)),
                start.name
            ));
        }
        for r in &mm.stitched.reports {
            log.line(&r.to_string());
        }
    }
    for z in &setup.mrf {
        log.line(&format!(
            "MRF zone {} on cellZone {} ({} cells)",
            z.name,
            z.cell_zone,
            z.n_cells()
        ));
    }
    log.line(&format!(
        "granfoam {} ({algorithm}), case {}",
        cd.application,
        case.display()
    ));
    log.line(&format!("Starting time loop at {}\n", start.name));
    let mut dt = cd.delta_t;
    let mut t = start.value;
    let mut step = 0usize;
    // time-loop and mesh-motion wall time, logged at the end for a rotating mesh
    let run_start = std::time::Instant::now();
    let mut mesh_seconds = 0.0f64;
    let small = 1e-15;
    if cd.adjust_time_step {
        let (_, co) = super::ale::relative_courant(&setup, &st.phi, dt);
        if co > small {
            dt = (cd.max_co * dt / co).min(dt.min(cd.max_delta_t));
        }
    }
    let mut next_write = start.value + cd.write_interval;
    while t < cd.end_time - 1e-9 * dt {
        if cd.adjust_time_step {
            // OpenFOAM's setDeltaT: grow at most 20 % (and by 10 % of the margin) per step
            let (_, co) = super::ale::relative_courant(&setup, &st.phi, dt);
            let fact = cd.max_co / (co + small);
            let f = fact.min(1.0 + 0.1 * fact).min(1.2);
            dt = (f * dt).min(cd.max_delta_t);
        }
        if cd.write_control == WriteControl::AdjustableRunTime {
            // Time::adjustDeltaT (OpenFOAM 1912): land on the next write time in
            // max(1, round(n)) whole steps
            let to_write = (next_write - t).max(0.0);
            let n = (to_write / dt).round().max(1.0);
            if n.is_finite() && n >= 1.0 {
                let nd = to_write / n;
                dt = if nd >= dt {
                    nd.min(2.0 * dt)
                } else {
                    nd.max(0.2 * dt)
                };
            }
        }
        if let Some(mm) = &moving {
            // the seed's restriction: the rotor may not move more than one interface cell
            let lim = mm.max_dt(t);
            if dt > lim {
                log.line(&format!(
                    "deltaT {} reduced to {} by the interface restriction omega R dt <= ds",
                    piso::g6(dt),
                    piso::g6(lim)
                ));
                dt = lim;
            }
        }
        if t + dt > cd.end_time {
            dt = cd.end_time - t;
        }
        t += dt;
        step += 1;
        let tn = time_name(t, cd.time_precision);
        log.line(&format!("Time = {tn}\n"));
        if cd.adjust_time_step {
            log.line(&format!("deltaT = {}", piso::g6(dt)));
        }
        if let Some(mm) = &mut moving {
            let t_mesh = std::time::Instant::now();
            move_mesh(mm, &mut setup, &mut st, t, &mut log)?;
            mesh_seconds += t_mesh.elapsed().as_secs_f64();
            if correct_phi {
                super::ale::correct_phi(&setup, &mut st, &mut log)?;
            }
        }
        piso::step(&setup, &mut st, t, dt, &mut log)?;
        st.dt_old = Some(dt);
        let eps = 1e-9 * dt.max(cd.delta_t);
        let write = match cd.write_control {
            WriteControl::TimeStep => {
                step.is_multiple_of(cd.write_interval.round().max(1.0) as usize)
            }
            _ => {
                let w = t >= next_write - eps;
                while next_write <= t + eps {
                    next_write += cd.write_interval;
                }
                w
            }
        } || t >= cd.end_time - eps;
        let interrupted = stop.load(Ordering::SeqCst);
        if write || interrupted {
            piso::write_state(case, &tn, &st, &cd, &setup.mesh, moving.as_ref())?;
        }
        log.end_step(t, start.value, cd.end_time, step);
        if interrupted {
            log.line(&format!("Interrupted: wrote time {tn} and stopped"));
            break;
        }
    }
    if moving.as_ref().is_some_and(|m| m.rotating()) {
        let total = run_start.elapsed().as_secs_f64();
        log.line(&format!(
            "Mesh motion (rotation, re-matching, flux maps): {mesh_seconds:.3} s of {total:.3} s ({:.1} %)",
            100.0 * mesh_seconds / total.max(1e-300)
        ));
    }
    log.line("End\n");
    Ok(t)
}

/// Move the mesh to `t`, re-stitch, and carry the state's fluxes over (through the base
/// faces: a sub-face flux is rebuilt from the fluxes of its two interface faces).
/// On a restart of a rotating mesh: the last step's mesh flux from `<time>/meshPhi` (base
/// faces, as [`piso::write_state`] writes it) into `mm`. Returns whether it was there (a
/// start from the initial time has none: the mesh is at rest before the first step).
pub fn restore_mesh_flux(dir: &Path, mm: &mut MovingMesh) -> Result<bool, FoamError> {
    if !mm.rotating() || !crate::io::foam::file::resolve(&dir.join("meshPhi")).exists() {
        return Ok(false);
    }
    let b = crate::fields::surface::read_surface_scalar(dir, "meshPhi", &mm.base)?;
    mm.set_base_mesh_flux(b)
        .map_err(|e| FoamError::content(dir.join("meshPhi").display().to_string(), e))?;
    Ok(true)
}

fn move_mesh(
    mm: &mut MovingMesh,
    setup: &mut PisoSetup,
    st: &mut PisoState,
    t: f64,
    log: &mut RunLog,
) -> Result<(), FoamError> {
    if !mm.rotating() {
        return Ok(());
    }
    if mm.zone().is_some_and(|z| z.angle(t) == z.angle(mm.time)) {
        // a rotor held still: nothing to re-match
        mm.move_to(t)?;
        setup.mesh_phi = None;
        return Ok(());
    }
    // the fluxes are carried over in place: base faces keep their values, the sub-faces are
    // rebuilt from their interface faces' (Stitched::carry_in_place)
    let prev_subs = mm.stitched.subs.len();
    let iv = |phi: &[f64]| mm.stitched.interface_values(|f| phi[f]);
    let iv_phi = iv(&st.phi);
    let iv_old = iv(&st.phi_old);
    let iv_old_old = st.phi_old_old.as_ref().map(|p| iv(p));
    // the old-time flux defect in the configuration it belongs to
    let mut defect = crate::fvc::flux_of(&setup.mesh, &setup.geo, &st.u.internal, &st.u.boundary);
    for (d, p) in defect.iter_mut().zip(&st.phi) {
        *d = p - *d;
    }
    let iv_defect = iv(&defect);
    mm.move_to(t)?;
    let s = &mm.stitched;
    s.carry_in_place(prev_subs, &iv_phi, &mut st.phi, true);
    s.carry_in_place(prev_subs, &iv_old, &mut st.phi_old, false);
    if let (Some(p), Some(v)) = (&mut st.phi_old_old, &iv_old_old) {
        s.carry_in_place(prev_subs, v, p, false);
    }
    s.carry_in_place(prev_subs, &iv_defect, &mut defect, false);
    st.ddt_defect = Some(defect);

    for r in &mm.stitched.reports {
        log.line(&r.to_string());
    }
    mm.hand_over(&mut setup.mesh, &mut setup.geo);
    setup.addr = std::sync::Arc::new(mm.addressing(&setup.mesh));
    let mut mp = setup.mesh_phi.take().unwrap_or_default();
    mp.clone_from(&mm.mesh_phi);
    setup.mesh_phi = Some(mp);
    let mut ofa = setup.old_face_areas.take().unwrap_or_default();
    mm.old_face_areas(&setup.geo.face_areas, &mut ofa);
    setup.old_face_areas = Some(ofa);
    // the solvers see the new pattern (GAMG keeps its cell agglomeration)
    // movingWallVelocity: the wall moves with the mesh
    for (pi, p) in mm.base.patches.iter().enumerate() {
        if st.u.bcs[pi].type_name() == "movingWallVelocity" {
            for (k, f) in p.range().enumerate() {
                st.u.boundary[pi][k] = mm.face_velocity[f];
            }
        }
    }
    Ok(())
}
