//! The time loop of a twoPhaseEulerFoam case: Δt from maxCo (the larger phase Courant
//! number) and maxAlphaCo (the particle flux), capped by maxDeltaT; fields written at the
//! write times (temporary directory, then rename); Ctrl-C writes the current time.

use super::setup::TwoPhaseSetup;
use super::solver::{TwoPhaseCase, TwoPhaseState};
use crate::case::control::{StartFrom, WriteControl};
use crate::case::{list_times, time_name, ControlDict};
use crate::io::foam::{FoamError, Item};
use crate::mesh::read_poly_mesh;
use crate::solver::log::RunLog;
use crate::solver::piso::{courant, g6};
use std::path::Path;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

/// Run the two-fluid case; returns the final time.
pub fn run(case: &Path, quiet: bool, stop: Arc<AtomicBool>) -> Result<f64, FoamError> {
    let cd = ControlDict::read(case)?;
    let setup = TwoPhaseSetup::read(case)?;
    if matches!(setup.motion, crate::motion::MotionSpec::Rotating(_)) {
        return Err(FoamError::content(
            case.join("constant/dynamicMeshDict").display().to_string(),
            "rotating meshes are not supported by the two-fluid solver yet: use rotatingWallVelocity (sliding wall) or constant/MRFProperties",
        ));
    }
    let times = list_times(case);
    let start = match cd.start_from {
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
    })?;
    let mesh = read_poly_mesh(case)
        .map_err(|e| FoamError::content(case.display().to_string(), e.to_string()))?;
    let mut log = RunLog::new(quiet);
    for l in setup.log_lines() {
        log.line(&l);
    }
    // what the coupled solver does not model yet is said, not skipped silently
    if let Some(cvm) = setup.virtual_mass {
        log.line(&format!(
            "warning: virtualMass constantCoefficient Cvm = {} is read but not yet included in the momentum equations",
            g6(cvm)
        ));
    }
    for ph in &setup.phases {
        if let super::setup::PhaseTurbulence::GasRas(m) = &ph.turbulence {
            log.line(&format!(
                "warning: {}: RAS model {m} is read but the gas is solved laminar (no turbulence model yet)",
                ph.name
            ));
        }
    }
    let tc = TwoPhaseCase::new(setup, mesh)?;
    let mut st = tc.read_state(&case.join(&start.name))?;
    log.line(&format!(
        "granfoam twoPhaseEulerFoam, case {}\nStarting time loop at {}\n",
        case.display(),
        start.name
    ));
    let mut dt = cd.delta_t;
    let mut t = start.value;
    let mut step = 0usize;
    let mut next_write = start.value + cd.write_interval;
    let max_alpha_co = tc.setup.time.max_alpha_co;
    let co_of = |st: &TwoPhaseState, dt: f64| -> (f64, f64) {
        let a = courant(&tc.mesh, &tc.geo, &st.phi[0], dt).1;
        let b = courant(&tc.mesh, &tc.geo, &st.phi[1], dt).1;
        let al = courant(&tc.mesh, &tc.geo, &st.alpha_phi, dt).1;
        (a.max(b), al)
    };
    while t < cd.end_time - 1e-9 * dt {
        if cd.adjust_time_step {
            let (co, aco) = co_of(&st, dt);
            let small = 1e-15;
            let mut fact = cd.max_co / (co + small);
            if let Some(m) = max_alpha_co {
                fact = fact.min(m / (aco + small));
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
        if t + dt > cd.end_time {
            dt = cd.end_time - t;
        }
        t += dt;
        step += 1;
        let tn = time_name(t, cd.time_precision);
        let (co, aco) = co_of(&st, dt);
        log.line(&format!(
            "Courant Number max: {}  alpha Courant max: {}\ndeltaT = {}\nTime = {tn}\n",
            g6(co),
            g6(aco),
            g6(dt)
        ));
        tc.step(&mut st, t, dt, &mut log)?;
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
            write_state(case, &tn, &tc, &st, &cd)?;
        }
        log.end_step(t, start.value, cd.end_time, step);
        if interrupted {
            log.line(&format!("Interrupted: wrote time {tn} and stopped"));
            break;
        }
    }
    log.line("End\n");
    Ok(t)
}

/// Write the fields of a two-fluid run at `time_name`.
pub fn write_state(
    case: &Path,
    time_name: &str,
    tc: &TwoPhaseCase,
    st: &TwoPhaseState,
    cd: &ControlDict,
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
        if let Some(th) = &st.theta {
            write_vol_field(dir, &th.to_vol(), fmt, time_name)?;
        }
        let dims = Item::Sqr(
            [0, 3, -1, 0, 0, 0, 0]
                .iter()
                .map(|&x| Item::Label(x))
                .collect(),
        );
        for k in 0..2 {
            crate::fields::surface::write_surface_scalar(
                dir,
                &format!("phi.{}", names[k]),
                &st.phi[k],
                dims.clone(),
                &tc.mesh,
                fmt,
                time_name,
            )?;
        }
        Ok(())
    })?;
    Ok(())
}
