//! The time loop of a twoPhaseEulerFoam case: Δt from maxCo (the larger phase Courant
//! number) and maxAlphaCo (the particle flux), capped by maxDeltaT; fields written at the
//! write times (temporary directory, then rename); Ctrl-C writes the current time.

use super::setup::TwoPhaseSetup;
use super::solver::{Overlap, OverlapJob, TwoPhaseCase, TwoPhaseState};
use crate::case::control::WriteControl;
use crate::case::{time_name, ControlDict};
use crate::io::foam::{FoamError, Item};
use crate::matrix::LduAddressing;
use crate::mesh::read_poly_mesh;
use crate::motion::MovingMesh;
use crate::solver::log::RunLog;
use crate::solver::piso::{courant, g6};
use std::path::Path;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

/// The two-fluid equations assemble their laplacians without the non-orthogonal correction
/// (`uncorrected`, what the drum cases and twoPhaseEulerFoam's fluidisedBed tutorials ask
/// for): a warning when fvSchemes' default laplacian scheme asks for a correction.
pub fn laplacian_warning(case: &Path) -> Result<Option<String>, FoamError> {
    let schemes = crate::case::FvSchemes::read(case)?;
    let Ok(l) = crate::discretisation::laplacian_scheme(&schemes, "default") else {
        return Ok(None);
    };
    Ok(l.needs_grad().then(|| {
        format!(
            "warning: system/fvSchemes laplacianSchemes asks for a non-orthogonal correction ({l:?}); granfoam's two-fluid equations assemble their laplacians uncorrected"
        )
    }))
}

/// Notes on the phases' momentum convection entries that the two-fluid solver runs
/// otherwise than OpenFOAM: `limitedLinearV` deferred (see `TwoPhaseCase::step`).
pub fn momentum_scheme_warnings(case: &Path, phases: &[&str]) -> Result<Vec<String>, FoamError> {
    let schemes = crate::case::FvSchemes::read(case)?;
    let mut out = Vec::new();
    for ph in phases {
        let term = super::solver::momentum_div_term(ph);
        if let crate::discretisation::ConvectionScheme::LimitedLinearV { .. } =
            crate::discretisation::convection_scheme_or_upwind(&schemes, &term)?
        {
            out.push(format!(
                "note: system/fvSchemes divSchemes {term}: limitedLinearV is deferred in granfoam's two-fluid momentum equations: upwind in the matrix, the limited face values as an explicit correction from the current velocity (fully implicit, as OpenFOAM runs it, its weights made the laminar fluidisedBed tutorial's momentum solve diverge at t = 1.59 s)"
            ));
        }
    }
    Ok(out)
}

/// Run the two-fluid case; returns the final time.
pub fn run(case: &Path, quiet: bool, stop: Arc<AtomicBool>) -> Result<f64, FoamError> {
    let cd = ControlDict::read(case)?;
    let setup = TwoPhaseSetup::read(case)?;
    let start = crate::solver::run::start_time_dir(case, &cd)?;
    let mesh = read_poly_mesh(case)
        .map_err(|e| FoamError::content(case.display().to_string(), e.to_string()))?;
    let mut log = RunLog::new(quiet);
    for l in setup.log_lines() {
        log.line(&l);
    }
    // what the coupled solver does not model yet is said, not skipped silently
    if let Some(w) = laplacian_warning(case)? {
        log.line(&w);
    }
    let names: Vec<&str> = setup.phases.iter().map(|p| p.name.as_str()).collect();
    for w in momentum_scheme_warnings(case, &names)? {
        log.line(&w);
    }
    for ph in &setup.phases {
        if let super::setup::PhaseTurbulence::GasRas(m) = &ph.turbulence {
            if m == "kEpsilon" {
                continue;
            }
            log.line(&format!(
                "warning: {}: RAS model {m} is read but the gas is solved laminar (no turbulence model yet)",
                ph.name
            ));
        }
    }
    // a restart goes on from the time to full precision and, with adjustTimeStep, with the
    // last step's Δt (uniform/time, where a run wrote it; the directory's name is the time
    // rounded to timePrecision)
    let written = crate::case::read_uniform_time(&case.join(&start.name))?
        .filter(|(v, _)| (v - start.value).abs() <= 1e-4 * v.abs().max(1.0));
    let t0 = written.map_or(start.value, |(v, _)| v);
    let mut moving = MovingMesh::new(mesh.clone(), &setup.motion, t0)?;
    let mut tc = match &mut moving {
        Some(mm) => {
            let m = std::mem::take(&mut mm.stitched.mesh);
            let g = std::mem::take(&mut mm.stitched.geo);
            TwoPhaseCase::with_geometry(setup, m, g)?
        }
        None => TwoPhaseCase::new(setup, mesh)?,
    };
    if moving.as_ref().is_some_and(|m| m.rotating()) && !tc.mrf.is_empty() {
        return Err(FoamError::content(
            "constant/MRFProperties",
            "MRF zones on a rotating mesh are not supported: use either constant/dynamicMeshDict (rotor/stator) or constant/MRFProperties",
        ));
    }
    if let Some(mm) = &moving {
        for r in &mm.stitched.reports {
            log.line(&r.to_string());
        }
    }
    let base_area = moving.as_ref().map(|m| m.base_face_areas());
    let mut st = tc.read_state(
        &case.join(&start.name),
        moving.as_ref().map(|m| &m.stitched),
        moving
            .as_ref()
            .zip(base_area.as_deref())
            .map(|(m, a)| (&m.base, a)),
        // the old-time flux defect is carried only where the rotor turned over the last step
        // (a rotor held at rest keeps the static mesh's old fluxes, see move_mesh)
        moving.as_ref().is_some_and(|m| {
            m.zone()
                .is_some_and(|z| written.is_some_and(|(_, dt0)| z.angle(t0) != z.angle(t0 - dt0)))
        }),
    )?;
    let scheme_name = |s: crate::discretisation::DdtScheme| match s {
        crate::discretisation::DdtScheme::Backward => "backward",
        _ => "Euler",
    };
    log.line(&format!(
        "time schemes: momentum {} ({}), {} ({}); alpha, Theta, k-epsilon, energy Euler",
        scheme_name(tc.ddt_u[0]),
        tc.setup.phases[0].name,
        scheme_name(tc.ddt_u[1]),
        tc.setup.phases[1].name
    ));
    tc.update_mrf_frame_flux(t0);
    for z in &tc.mrf {
        log.line(&format!(
            "MRF zone {} on cellZone {} ({} cells)",
            z.name,
            z.cell_zone,
            z.n_cells()
        ));
    }
    log.line(&format!(
        "granfoam twoPhaseEulerFoam, case {}\nStarting time loop at {}\n",
        case.display(),
        start.name
    ));
    let mut dt = match written {
        Some((_, x)) if cd.adjust_time_step => x,
        _ => cd.delta_t,
    };
    let mut t = t0;
    let mut step = 0usize;
    // time-loop and mesh-motion wall time, logged at the end for a rotating mesh
    let run_start = std::time::Instant::now();
    let mut mesh_seconds = 0.0f64;
    let mut next_write = start.value + cd.write_interval;
    let max_alpha_co = tc.setup.time.max_alpha_co;
    let max_pp_co = tc.setup.time.max_particle_pressure_co;
    // Courant numbers of the fluxes relative to the mesh
    let co_of = |tc: &TwoPhaseCase, st: &TwoPhaseState, dt: f64| -> (f64, f64) {
        let [a, b, al] = max_courants(tc, [&st.phi[0], &st.phi[1], &st.alpha_phi], dt);
        (a.max(b), al)
    };
    // the step size after a step from its fields (`t` its end, `dt` its size, `next_write`
    // the next write time after it): what the next step takes
    let choose_dt = |tc: &TwoPhaseCase,
                     st: &TwoPhaseState,
                     mm: Option<&MovingMesh>,
                     t: f64,
                     mut dt: f64,
                     next_write: f64|
     -> DtChoice {
        // the particle-pressure Courant number per second of Δt (it is linear in Δt):
        // evaluated once a step, for the Δt choice and the log
        let pp_co_rate = max_pp_co.map(|_| particle_pressure_courant(tc, st, 1.0));
        // the Courant numbers are linear in Δt: evaluated once a step, per second of Δt
        let co_rate = co_of(tc, st, 1.0);
        if cd.adjust_time_step {
            let (co, aco) = (co_rate.0 * dt, co_rate.1 * dt);
            let small = 1e-15;
            let mut fact = cd.max_co / (co + small);
            if let Some(m) = max_alpha_co {
                fact = fact.min(m / (aco + small));
            }
            if let (Some(m), Some(rate)) = (max_pp_co, pp_co_rate) {
                fact = fact.min(m / (rate * dt + small));
            }
            let f = fact.min(1.0 + 0.1 * fact).min(1.2);
            dt = (f * dt).min(cd.max_delta_t);
            if cd.write_control == WriteControl::AdjustableRunTime {
                let to_write = (next_write - t).max(0.0);
                let n = (to_write / dt).round().max(1.0);
                if n.is_finite() {
                    let nd = to_write / n;
                    dt = if nd >= dt {
                        nd.min(2.0 * dt)
                    } else {
                        nd.max(0.2 * dt)
                    };
                }
            }
        }
        let mut limited = None;
        if let Some(mm) = mm {
            // the seed's restriction: the rotor may not move more than one interface cell
            let lim = mm.max_dt(t);
            if dt > lim {
                limited = Some((dt, lim));
                dt = lim;
            }
        }
        if t + dt > cd.end_time {
            dt = cd.end_time - t;
        }
        DtChoice {
            dt,
            co_rate,
            pp_co_rate,
            limited,
        }
    };
    // the next step's Δt and mesh motion when they were done beside the last Θ solve
    // (the Δt alone when the rotor does not turn over the next step), and whether that Δt
    // was chosen before Θ was solved although it depends on Θ (maxParticlePressureCo)
    let mut ahead: Option<MovedAhead> = None;
    let mut beside_seconds = 0.0f64;
    let mut waited_seconds = 0.0f64;
    // GRANFOAM_MESH_AHEAD=0: every step moves its mesh at its start; =miss: a Δt that
    // depends on Θ is guessed even where the particle-pressure limit is close to cutting
    // it, and every guess is made 0.1 % short, so that every mesh moved ahead on one is
    // moved back (a test of MovingMesh::step_back)
    let ahead_env = std::env::var("GRANFOAM_MESH_AHEAD").unwrap_or_default();
    let mesh_ahead = ahead_env != "0";
    let miss = ahead_env == "miss";
    let guess_margin = if miss { 1.0 } else { 1.2 };
    // steps whose mesh moved ahead on a Δt chosen before Θ, and those of them taken back
    let (mut guessed, mut taken_back) = (0usize, 0usize);
    while t < cd.end_time - 1e-9 * dt {
        let (choice, moved_ahead) = match ahead.take() {
            Some((c, moved, false)) => (c, moved.transpose()?),
            Some((guess, moved, true)) => {
                // the Δt from the solved Θ, as without the guess; the mesh moved ahead is
                // kept where the guess was that Δt to the bit, else moved back
                let c = choose_dt(&tc, &st, moving.as_ref(), t, dt, next_write);
                let moved = moved.transpose()?;
                if moved.is_some() {
                    guessed += 1;
                }
                if c.dt == guess.dt {
                    (c, moved)
                } else {
                    if let (Some(_), Some(mm)) = (&moved, moving.as_mut()) {
                        let t_back = std::time::Instant::now();
                        mm.step_back(t)?;
                        mesh_seconds += t_back.elapsed().as_secs_f64();
                        taken_back += 1;
                    }
                    (c, None)
                }
            }
            None => (
                choose_dt(&tc, &st, moving.as_ref(), t, dt, next_write),
                None,
            ),
        };
        let DtChoice {
            co_rate,
            pp_co_rate,
            limited,
            ..
        } = choice;
        dt = choice.dt;
        if let Some((want, lim)) = limited {
            log.line(&format!(
                "deltaT {} reduced to {} by the interface restriction omega R dt <= ds",
                g6(want),
                g6(lim)
            ));
        }
        t += dt;
        step += 1;
        let tn = time_name(t, cd.time_precision);
        let (co, aco) = (co_rate.0 * dt, co_rate.1 * dt);
        let pp_co = match pp_co_rate {
            Some(rate) => format!("  particle-pressure Courant max: {}", g6(rate * dt)),
            None => String::new(),
        };
        log.line(&format!(
            "Courant Number max: {}  alpha Courant max: {}{pp_co}\ndeltaT = {}\nTime = {tn}\n",
            g6(co),
            g6(aco),
            g6(dt)
        ));
        if let Some(mm) = &mut moving {
            let t_mesh = std::time::Instant::now();
            move_mesh(mm, &mut tc, &mut st, t, &mut log, moved_ahead)?;
            mesh_seconds += t_mesh.elapsed().as_secs_f64();
        }
        tc.update_mrf_frame_flux(t);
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
        // the next step's Δt and rotation beside this step's Θ solve where this step writes
        // nothing (the written mesh is this step's): the rotation, re-matching and matrix
        // addressing of the next step's mesh need nothing of the fields. The Δt needs Θ
        // where a particle-pressure Courant limit applies: it is then guessed from the
        // last Θ (not where that limit comes within 20 % of cutting it) and checked once
        // Θ is solved (above)
        let overlap: Option<Overlap> = match &mut moving {
            Some(mm)
                if mm.rotating()
                    && mesh_ahead
                    && !write
                    && !stop.load(Ordering::SeqCst)
                    && t < cd.end_time - eps =>
            {
                let slot = &mut ahead;
                let beside = &mut beside_seconds;
                let nw = next_write;
                let guess = max_pp_co.is_some();
                Some(Box::new(move |tc: &TwoPhaseCase, st: &TwoPhaseState| {
                    let mut c = choose_dt(tc, st, Some(&*mm), t, dt, nw);
                    if guess && miss {
                        c.dt *= 0.999;
                    }
                    if let (Some(m), Some(rate)) = (max_pp_co, c.pp_co_rate) {
                        if rate * c.dt > m / guess_margin {
                            return None;
                        }
                    }
                    let t1 = t + c.dt;
                    if !mm.zone().is_some_and(|z| z.angle(t1) != z.angle(t)) {
                        *slot = Some((c, None, guess));
                        return None;
                    }
                    // the flux reconstruction is refitted from a copy of this step's (the
                    // solver keeps using its own)
                    let rec = tc
                        .reconstruction
                        .lock()
                        .unwrap_or_else(|e| e.into_inner())
                        .clone();
                    Some(Box::new(move |tc: &TwoPhaseCase, st: &TwoPhaseState| {
                        let t0 = std::time::Instant::now();
                        // the defects on the fields' configuration beside the move to the
                        // new one; then four independent parts by rayon::join: the time
                        // loop's thread takes what is left of them once its Θ is solved,
                        // instead of waiting for this thread to do them in turn
                        let (defect, moved) = rayon::join(|| defects(tc, st), || mm.move_to(t1));
                        let mm: &MovingMesh = mm;
                        let r = moved.map(|()| {
                            let (mesh, geo) = (&mm.stitched.mesh, &mm.stitched.geo);
                            let carry = || {
                                let ivs = Ivs::of(mm.previous(), &tc.geo, st, &defect);
                                // the face fields carried into copies (the solver's stay as
                                // they are until the next step takes these)
                                let mut f = FaceFields {
                                    phi: st.phi.clone(),
                                    defect,
                                    defect_old: st.ddt_defect.clone(),
                                    phi_star: st.phi_star.clone(),
                                    dps: st.dps.clone(),
                                    mob_d: st.mob_d.clone(),
                                };
                                ivs.carry_fluxes(&mm.stitched, &mut f.phi);
                                ivs.carry_rest(&mm.stitched, &geo.face_areas, &mut f);
                                f
                            };
                            // the matrix addressing and the linear solvers' work on it
                            // (e.g. GAMG's levels)
                            let addressing = || {
                                let a = mm.addressing(mesh);
                                tc.solvers.prepare_addressing(&a);
                                a
                            };
                            let derived = || TwoPhaseCase::mesh_derived(tc.setup.g, mesh, geo);
                            let refit = || {
                                rec.map(|a| {
                                    Arc::new((*a).clone().refit(
                                        mesh,
                                        geo,
                                        &mm.restitched_cells(mesh),
                                    ))
                                })
                            };
                            // the longest part (the addressing) first on this thread, the
                            // rest left for the other to take
                            let (addressing, (faces, (derived, reconstruction))) =
                                rayon::join(addressing, || {
                                    rayon::join(carry, || rayon::join(derived, refit))
                                });
                            Ahead {
                                addressing,
                                derived,
                                reconstruction,
                                faces,
                            }
                        });
                        *beside += t0.elapsed().as_secs_f64();
                        *slot = Some((c, Some(r), guess));
                    }) as OverlapJob)
                }))
            }
            _ => None,
        };
        waited_seconds += tc
            .step_with(&mut st, t, dt, &mut log, overlap)?
            .overlap_wait;
        // an interrupt while the mesh is a step ahead is taken at the end of the next step
        // (the mesh written is the fields')
        let interrupted =
            stop.load(Ordering::SeqCst) && !ahead.as_ref().is_some_and(|(_, m, _)| m.is_some());
        if write || interrupted {
            write_state(case, &tn, t, &tc, &st, &cd, moving.as_ref())?;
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
            "Mesh motion (rotation, re-matching, flux maps): {mesh_seconds:.3} s of {total:.3} s ({:.1} %) on the time loop's thread, {beside_seconds:.3} s beside the Theta solves (which then waited {waited_seconds:.3} s for it)",
            100.0 * mesh_seconds / total.max(1e-300)
        ));
        if max_pp_co.is_some() {
            log.line(&format!(
                "Mesh moved ahead on a Delta t chosen before the Theta solve (maxParticlePressureCo): {guessed} steps, {taken_back} of them moved back (the Delta t from the solved Theta differed)"
            ));
        }
    }
    log.line("End\n");
    Ok(t)
}

/// Write the fields of a two-fluid run at `time_name`.
pub fn write_state(
    case: &Path,
    time_name: &str,
    t: f64,
    tc: &TwoPhaseCase,
    st: &TwoPhaseState,
    cd: &ControlDict,
    moving: Option<&MovingMesh>,
) -> Result<(), FoamError> {
    let fmt = cd.write_format;
    let names = [&tc.setup.phases[0].name, &tc.setup.phases[1].name];
    crate::case::write_time_dir(case, time_name, |dir| {
        use crate::fields::write_vol_field;
        write_vol_field(dir, &st.alpha.to_vol(), fmt, time_name)?;
        let mut ac = st.alpha.clone_as(&format!("alpha.{}", names[tc.c()]));
        for x in ac.internal.iter_mut() {
            *x = 1.0 - *x;
        }
        for b in ac.boundary.iter_mut() {
            for x in b.iter_mut() {
                *x = 1.0 - *x;
            }
        }
        write_vol_field(dir, &ac.to_vol(), fmt, time_name)?;
        for k in 0..2 {
            write_vol_field(dir, &st.u[k].to_vol(), fmt, time_name)?;
        }
        write_vol_field(dir, &st.p_rgh.to_vol(), fmt, time_name)?;
        write_vol_field(dir, &st.p.to_vol(), fmt, time_name)?;
        if let Some(ke) = &st.k_eps {
            write_vol_field(dir, &ke.k.to_vol(), fmt, time_name)?;
            write_vol_field(dir, &ke.epsilon.to_vol(), fmt, time_name)?;
        }
        if let Some(th) = &st.theta {
            write_vol_field(dir, &th.to_vol(), fmt, time_name)?;
        }
        // the relaxed particle viscosity (its next value starts from it)
        if let Some(mu) = &st.mu_used {
            let mut f = st.alpha.clone_as(&format!("mu.{}", names[tc.d()])).to_vol();
            f.internal = mu.clone();
            f.dimensions = Item::Sqr(
                [1, -1, -1, 0, 0, 0, 0]
                    .iter()
                    .map(|&x| Item::Label(x))
                    .collect(),
            );
            write_vol_field(dir, &f, fmt, time_name)?;
        }
        if let Some(th) = &st.thermal {
            for tk in &th.t {
                write_vol_field(dir, &tk.to_vol(), fmt, time_name)?;
            }
        }
        // the face fields: (name, stitched values, dimensions, per unit area)
        let flux_dims = [0, 3, -1, 0, 0, 0, 0];
        let mut faces: Vec<(String, Vec<f64>, [i64; 7], bool)> = (0..2)
            .map(|k| {
                (
                    format!("phi.{}", names[k]),
                    st.phi[k].clone(),
                    flux_dims,
                    false,
                )
            })
            .collect();
        // backward momentum: the old-time level too (OpenFOAM's `U_0`, `phi_0`), the old
        // flux on the current faces (on a rotating mesh the carried old flux defect plus
        // S·U⁰_f there), so that a restart goes on with BDF2 instead of one Euler step
        for k in 0..2 {
            if tc.ddt_u[k] != crate::discretisation::DdtScheme::Backward || st.u[k].old.is_none() {
                continue;
            }
            let mut u0 = st.u[k].to_vol();
            u0.name = format!("U.{}_0", names[k]);
            u0.internal = st.u[k].old_values().to_vec();
            write_vol_field(dir, &u0, fmt, time_name)?;
            let phi0: Vec<f64> = match &st.ddt_defect {
                Some(def) => {
                    let fixed = super::solver::fixed_faces(&tc.mesh, &st.u[k]);
                    let fu = super::solver::flux_cells(
                        &tc.mesh,
                        &tc.geo,
                        st.u[k].old_values(),
                        &st.u[k],
                        &fixed,
                    );
                    fu.iter().zip(&def[k]).map(|(a, b)| a + b).collect()
                }
                None => st.phi_old[k].clone(),
            };
            faces.push((format!("phi.{}_0", names[k]), phi0, flux_dims, false));
        }
        // the step size (OpenFOAM's uniform/time): a restart goes on with it
        if let Some(dt) = st.dt_last {
            crate::case::write_uniform_time(dir, time_name, t, dt)?;
        }
        // what the next step takes from this one besides the fields, for a restart that
        // continues the run: the particle flux without its particle-pressure part (the α
        // equation's convecting flux) and the α equation's two face coefficients (per unit
        // area)
        let pp = &tc.setup.phases[tc.d()].name;
        faces.push((
            format!("phiStar.{pp}"),
            st.phi_star.clone(),
            flux_dims,
            false,
        ));
        faces.push((
            format!("dps.{pp}"),
            st.dps.clone(),
            [0, 2, -1, 0, 0, 0, 0],
            true,
        ));
        faces.push((
            format!("mobility.{pp}"),
            st.mob_d.clone(),
            [-1, 3, 1, 0, 0, 0, 0],
            true,
        ));
        // on a stitched mesh each is written on the base faces (an interface face the sum of
        // its sub-faces', a coefficient per unit area its sub-faces' area-weighted mean), the
        // sub-faces' own values in `interfaceSubFaces`
        let mut sub: Vec<(String, Vec<f64>)> = vec![];
        let base_area = moving.map(|mm| mm.base_face_areas());
        for (name, x, dim, per_area) in faces {
            let dims = Item::Sqr(dim.iter().map(|&x| Item::Label(x)).collect());
            let Some(mm) = moving else {
                crate::fields::surface::write_surface_scalar(
                    dir, &name, &x, dims, &tc.mesh, fmt, time_name,
                )?;
                continue;
            };
            sub.push((
                name.clone(),
                mm.stitched
                    .subs
                    .iter()
                    .map(|sf| x[sf.face as usize])
                    .collect(),
            ));
            let x: Vec<f64> = if per_area {
                x.iter()
                    .zip(&tc.geo.face_areas)
                    .map(|(a, s)| a * s.norm())
                    .collect()
            } else {
                x
            };
            let mut b = vec![];
            mm.stitched.flux_to_base(&x, &mut b);
            if let (true, Some(ba)) = (per_area, &base_area) {
                for (v, s) in b.iter_mut().zip(ba) {
                    *v = if *s > 0.0 { *v / s } else { 0.0 };
                }
            }
            crate::fields::surface::write_surface_scalar(
                dir, &name, &b, dims, &mm.base, fmt, time_name,
            )?;
        }
        if moving.is_some() {
            crate::fields::surface::write_sub_faces(dir, time_name, &sub, fmt)?;
        }
        if let Some(mm) = moving.filter(|mm| mm.rotating()) {
            crate::solver::piso::write_moving_points(dir, mm, cd.write_format)?;
        }
        Ok(())
    })?;
    Ok(())
}

/// What a move of the mesh beside the last step's Θ solve prepared for the solver besides
/// the mesh: the matrix addressing, the flux reconstruction (None: none built yet) and the
/// face fields' interface values with the fields taken over (to be carried).
struct Ahead {
    addressing: LduAddressing,
    derived: super::solver::MeshDerived,
    reconstruction: Option<Arc<super::solver::Reconstruction>>,
    faces: FaceFields,
}

/// The face fields a re-stitching carries over (the phases' fluxes, the old-time flux
/// defects of this step and the last, the α equation's convecting flux and its two face
/// coefficients per unit area), or their interface values ([`Ivs`]).
struct FaceFields {
    phi: [Vec<f64>; 2],
    defect: [Vec<f64>; 2],
    defect_old: Option<[Vec<f64>; 2]>,
    phi_star: Vec<f64>,
    dps: Vec<f64>,
    mob_d: Vec<f64>,
}

/// The old-time flux defect φ − S·U_f of each phase in the configuration it belongs to (the
/// phases side by side where there are threads).
fn defects(tc: &TwoPhaseCase, st: &TwoPhaseState) -> [Vec<f64>; 2] {
    let defect_of = |k: usize| -> Vec<f64> {
        let fixed = super::solver::fixed_faces(&tc.mesh, &st.u[k]);
        let fu = super::solver::flux_cells(&tc.mesh, &tc.geo, &st.u[k].internal, &st.u[k], &fixed);
        st.phi[k].iter().zip(&fu).map(|(a, b)| a - b).collect()
    };
    let (d0, d1) = crate::linear::par::join(tc.mesh.n_cells, || defect_of(0), || defect_of(1));
    [d0, d1]
}

/// The face fields' interface values on the stitching they are on
/// ([`crate::nonconformal::stitch::Stitched::interface_values`]), what the next stitching's
/// sub-faces are rebuilt from.
struct Ivs {
    prev_subs: usize,
    /// Each field's interface values (the coefficients' times |S|).
    v: FaceFields,
}

impl Ivs {
    /// Of the fields `st` (and this step's `defect`) on the stitching `old`, whose geometry
    /// is `old_geo`.
    fn of(
        old: &crate::nonconformal::stitch::Stitched,
        old_geo: &crate::mesh::Geometry,
        st: &TwoPhaseState,
        defect: &[Vec<f64>; 2],
    ) -> Self {
        let iv = |phi: &[f64]| old.interface_values(|f| phi[f]);
        // face coefficients (per unit area) travel as fluxes on the sub-faces: times |S|
        // there, divided back by the new |S| (a base face's |S| does not change)
        let per_area = |x: &[f64]| old.interface_values(|f| x[f] * old_geo.face_areas[f].norm());
        Ivs {
            prev_subs: old.subs.len(),
            v: FaceFields {
                phi: [iv(&st.phi[0]), iv(&st.phi[1])],
                defect: [iv(&defect[0]), iv(&defect[1])],
                // the last step's defect (backward momentum: the old-old level), carried
                // once more
                defect_old: st.ddt_defect.as_ref().map(|d| [iv(&d[0]), iv(&d[1])]),
                phi_star: iv(&st.phi_star),
                dps: per_area(&st.dps),
                mob_d: per_area(&st.mob_d),
            },
        }
    }

    /// The phases' fluxes carried to the stitching `s` (conservatively).
    fn carry_fluxes(&self, s: &crate::nonconformal::stitch::Stitched, phi: &mut [Vec<f64>; 2]) {
        for k in 0..2 {
            s.carry_in_place(self.prev_subs, &self.v.phi[k], &mut phi[k], true);
        }
    }

    /// The other face fields of `f` carried to the stitching `s` (face areas `areas`).
    fn carry_rest(
        &self,
        s: &crate::nonconformal::stitch::Stitched,
        areas: &[crate::mesh::Vec3],
        f: &mut FaceFields,
    ) {
        let n = self.prev_subs;
        // the defect is carried on every face, the re-matched sub-faces included: there it
        // is interpolated from the two sides' base faces as the fluxes are (per area,
        // averaged), so the sub-faces' old fluxes keep their pressure-consistent part like
        // every other face's (with the defect dropped there, the V1 rotor/stator alpha_p
        // profile at t = 3 s was 2.2 % from the sliding wall's, with it 1.6 %)
        for k in 0..2 {
            s.carry_in_place(n, &self.v.defect[k], &mut f.defect[k], false);
        }
        if let (Some(d), Some(iv)) = (f.defect_old.as_mut(), self.v.defect_old.as_ref()) {
            for k in 0..2 {
                s.carry_in_place(n, &iv[k], &mut d[k], false);
            }
        }
        s.carry_in_place(n, &self.v.phi_star, &mut f.phi_star, true);
        let per_area = |x: &mut Vec<f64>, v: &[f64]| {
            s.carry_in_place(n, v, x, false);
            for sf in &s.subs {
                let k = sf.face as usize;
                let m = areas[k].norm();
                x[k] = if m > 0.0 { x[k] / m } else { 0.0 };
            }
        };
        per_area(&mut f.dps, &self.v.dps);
        per_area(&mut f.mob_d, &self.v.mob_d);
    }
}

/// A step size and what it was chosen from (the Courant numbers per second of Δt, the
/// interface restriction's cut when it applied: (wanted, allowed)).
struct DtChoice {
    dt: f64,
    co_rate: (f64, f64),
    pp_co_rate: Option<f64>,
    limited: Option<(f64, f64)>,
}

/// The next step's Δt choice, its mesh moved ahead beside the last Θ solve (None where the
/// rotor does not turn over it), and whether that Δt was guessed before Θ was solved.
type MovedAhead = (DtChoice, Option<Result<Ahead, FoamError>>, bool);

/// Rotate the rotor to `t`, re-stitch the interface, and carry the fluxes over through the
/// base faces (the phase fluxes with the conservative re-matching that keeps each cell's
/// net flux; the particle-pressure coefficient as a per-area value).
///
/// `ahead`: the mesh was moved to `t` already (beside the last step's Θ solve), with this
/// matrix addressing and flux reconstruction.
fn move_mesh(
    mm: &mut MovingMesh,
    tc: &mut TwoPhaseCase,
    st: &mut TwoPhaseState,
    t: f64,
    log: &mut RunLog,
    ahead: Option<Ahead>,
) -> Result<(), FoamError> {
    tc.rotor_turn = None;
    if !mm.rotating() {
        return Ok(());
    }
    let from = if ahead.is_some() {
        mm.prev_time
    } else {
        mm.time
    };
    if ahead.is_none() && mm.zone().is_some_and(|z| z.angle(t) == z.angle(mm.time)) {
        mm.move_to(t)?;
        tc.mesh_phi = None;
        return Ok(());
    }
    // every face field is carried over in place: base faces keep their values, the sub-faces
    // are rebuilt from their interface faces' (Stitched::carry_in_place)
    tc.rotor_turn = mm.zone().map(|z| {
        (
            crate::motion::rigid::rotation_matrix(&z.axis, z.angle(t) - z.angle(from)),
            mm.cell_regions(),
        )
    });
    let (ahead_addr, ahead_derived, ahead_rec, ahead_faces) = match ahead {
        Some(a) => (
            Some(a.addressing),
            Some(a.derived),
            Some(a.reconstruction),
            Some(a.faces),
        ),
        None => (None, None, None, None),
    };
    // (the face fields still to carry, or those carried beside the last Θ solve)
    let (faces, carried) = match ahead_faces {
        Some(f) => (None, Some(f)),
        None => {
            // the rotation and re-matching (the mesh's own arrays) beside the defects (the
            // solver's fields on the old configuration): nothing is shared
            let (moved, defect) =
                crate::linear::par::join(tc.mesh.n_cells, || mm.move_to(t), || defects(tc, st));
            moved?;
            let ivs = Ivs::of(mm.previous(), &tc.geo, st, &defect);
            // the fields carried in place
            let defect_old = st.ddt_defect.take();
            let f = FaceFields {
                phi: std::mem::take(&mut st.phi),
                defect,
                defect_old,
                phi_star: std::mem::take(&mut st.phi_star),
                dps: std::mem::take(&mut st.dps),
                mob_d: std::mem::take(&mut st.mob_d),
            };
            (Some((ivs, f)), None)
        }
    };
    for r in &mm.stitched.reports {
        log.line(&r.to_string());
    }
    // the new stitched geometry before the hand-over (the per-area coefficients divide by
    // its |S|)
    mm.hand_over(&mut tc.mesh, &mut tc.geo);
    tc.mesh_changed(ahead_derived);
    // the flux reconstruction's geometry refitted (the turned cells' and the interface
    // cells' anew, the other static cells' kept) and the matrix addressing built, beside
    // the carrying over of the face fields
    let old_rec = tc
        .reconstruction
        .get_mut()
        .unwrap_or_else(|e| e.into_inner())
        .take();
    let (mesh, geo, mmr) = (&tc.mesh, &tc.geo, &*mm);
    let s = &mmr.stitched;
    let (ivs, mut faces) = match faces {
        Some((i, f)) => (Some(i), Some(f)),
        None => (None, None),
    };
    let mut phi = faces.as_mut().map(|f| std::mem::take(&mut f.phi));
    let ((new_rec, ()), addr) = crate::linear::par::join(
        mesh.n_cells,
        || {
            // the old one's arrays reused where no one else holds it
            let rec = ahead_rec.unwrap_or_else(|| {
                old_rec.map(|old| {
                    let old = Arc::try_unwrap(old).unwrap_or_else(|a| (*a).clone());
                    Arc::new(old.refit(mesh, geo, &mmr.restitched_cells(mesh)))
                })
            });
            if let (Some(ivs), Some(phi)) = (ivs.as_ref(), phi.as_mut()) {
                ivs.carry_fluxes(s, phi);
            }
            (rec, ())
        },
        || {
            if let (Some(ivs), Some(f)) = (ivs.as_ref(), faces.as_mut()) {
                ivs.carry_rest(s, &geo.face_areas, f);
            }
            ahead_addr.unwrap_or_else(|| {
                let addr = mmr.addressing(mesh);
                tc.solvers.prepare_addressing(&addr);
                addr
            })
        },
    );
    let f = carried.unwrap_or_else(|| {
        let mut f = faces.expect("the carried faces");
        f.phi = phi.expect("the carried fluxes");
        f
    });
    let [d0, d1] = f.defect;
    st.phi = f.phi;
    st.ddt_defect = Some([d0, d1]);
    st.ddt_defect_old = f.defect_old;
    st.phi_star = f.phi_star;
    st.dps = f.dps;
    st.mob_d = f.mob_d;
    st.alpha_phi.resize(st.phi[0].len(), 0.0);
    *tc.reconstruction
        .get_mut()
        .unwrap_or_else(|e| e.into_inner()) = new_rec;
    tc.addr = Arc::new(addr);
    tc.mesh_phi = Some(mm.mesh_phi.clone());
    tc.wall_velocity = Some(mm.face_velocity.clone());
    // movingWallVelocity: the wall moves with the mesh (both phases)
    for (pi, p) in mm.base.patches.iter().enumerate() {
        for k in 0..2 {
            if st.u[k].bcs[pi].type_name() == "movingWallVelocity" {
                for (j, f) in p.range().enumerate() {
                    st.u[k].boundary[pi][j] = mm.face_velocity[f];
                }
            }
        }
    }
    Ok(())
}

/// The largest Courant numbers of three face fluxes, ½ Σ_f |φ_f| Δt / V over the cells, of
/// the phase fluxes relative to the mesh (the first two) and of the third as it is: what
/// [`courant`] gives each of them (the same sums in the same order), in one pass over the
/// faces.
fn max_courants(tc: &TwoPhaseCase, phi: [&[f64]; 3], dt: f64) -> [f64; 3] {
    let m = tc.mesh_phi.as_deref();
    let rel = |k: usize, f: usize| m.map_or(phi[k][f], |m| phi[k][f] - m[f]);
    let sum = crate::solver::piso::abs_flux_sums(&tc.mesh, |f| [rel(0, f), rel(1, f), phi[2][f]]);
    let mut max = [0.0f64; 3];
    for (s, v) in sum.iter().zip(&tc.geo.cell_volumes) {
        for k in 0..3 {
            max[k] = max[k].max(s[k] / v);
        }
    }
    max.map(|x| x * 0.5 * dt)
}

/// The Courant number of the particle-pressure wave, max over cells of
/// ½ Σ_f c_f |S_f| Δt / V with c = √(P′/ρ_p) (P′ = ∂P_s/∂α, the larger of the two cells at a
/// face): a compaction of the bed travels at c, and the α equation's lagged P′ cannot follow
/// a bed that compacts across cells in one step (the MD2 drum's first collapse with
/// Δt = 3.5·10⁻³ s on 3 mm cells, c ≈ 1-5 m/s, sent particles off at 15-50 m/s).
fn particle_pressure_courant(tc: &TwoPhaseCase, st: &TwoPhaseState, dt: f64) -> f64 {
    let Some(pp) = tc.p_prime_cells(st) else {
        return 0.0;
    };
    let rho = tc.setup.phases[tc.d()].rho;
    let c: Vec<f64> = pp.iter().map(|p| (p.max(0.0) / rho).sqrt()).collect();
    let mesh = &tc.mesh;
    let ni = mesh.n_internal_faces();
    let mut flux: Vec<f64> = (0..mesh.n_faces())
        .map(|f| {
            let o = mesh.owner[f] as usize;
            let cf = if f < ni {
                c[o].max(c[mesh.neighbour[f] as usize])
            } else {
                c[o]
            };
            cf * tc.geo.face_areas[f].norm()
        })
        .collect();
    // no wave crosses the front and back of a 2-D mesh
    for p in mesh.patches.iter().filter(|p| p.patch_type == "empty") {
        flux[p.range()].iter_mut().for_each(|x| *x = 0.0);
    }
    courant(mesh, &tc.geo, &flux, dt).1
}

#[cfg(test)]
mod tests {
    /// The shipped drum case's directory.
    fn drum() -> std::path::PathBuf {
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("foam-cases/drum-numerical")
    }

    /// `f` on a temporary case holding the drum's fvSchemes with `from` replaced by `to`.
    fn with_drum_schemes<R>(
        tag: &str,
        from: &str,
        to: &str,
        f: impl FnOnce(&std::path::Path) -> R,
    ) -> R {
        let dir = std::env::temp_dir().join(format!("granfoam-{tag}-{}", std::process::id()));
        std::fs::create_dir_all(dir.join("system")).unwrap();
        let text = std::fs::read_to_string(drum().join("system/fvSchemes")).unwrap();
        assert!(text.contains(from), "the drum's fvSchemes has no '{from}'");
        std::fs::write(dir.join("system/fvSchemes"), text.replace(from, to)).unwrap();
        let r = f(&dir);
        let _ = std::fs::remove_dir_all(&dir);
        r
    }

    /// limitedLinearV for a phase's momentum (the fluidisedBed tutorials') is said to run
    /// deferred; the shipped drum case asks for upwind and gets no note.
    #[test]
    fn momentum_limited_linear_v_is_noted() {
        let phases = ["particles", "air"];
        assert!(super::momentum_scheme_warnings(&drum(), &phases)
            .unwrap()
            .is_empty());
        let w = with_drum_schemes(
            "momwarn",
            "\"div\\(alphaRhoPhi.*,U.*\\)\"      Gauss upwind;",
            "\"div\\(alphaRhoPhi.*,U.*\\)\"      Gauss limitedLinearV 1;",
            |dir| super::momentum_scheme_warnings(dir, &phases).unwrap(),
        );
        assert_eq!(w.len(), 2, "{w:?}");
        assert!(
            w[0].contains("U.particles") && w[0].contains("deferred"),
            "{}",
            w[0]
        );
    }

    /// A two-fluid case whose laplacianSchemes ask for a correction is warned about; the
    /// shipped drum case (uncorrected) is not.
    #[test]
    fn corrected_laplacian_is_warned_about() {
        assert_eq!(super::laplacian_warning(&drum()).unwrap(), None);
        let w = with_drum_schemes(
            "lapwarn",
            "default         Gauss linear uncorrected;",
            "default         Gauss linear corrected;",
            |dir| super::laplacian_warning(dir).unwrap(),
        );
        let w = w.expect("a warning");
        assert!(
            w.contains("uncorrected") && w.contains("laplacianSchemes"),
            "{w}"
        );
    }
}
