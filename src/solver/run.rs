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
use std::path::Path;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

/// Applications `run` knows.
pub const APPLICATIONS: &[&str] = &["icoFoam", "pimpleFoam"];

/// Run the case. Returns the final time.
pub fn run(case: &Path, quiet: bool, stop: Arc<AtomicBool>) -> Result<f64, FoamError> {
    let cd = ControlDict::read(case)?;
    let algorithm = match cd.application.as_str() {
        "icoFoam" => "PISO",
        "pimpleFoam" => "PIMPLE",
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
    let setup = PisoSetup::read(case, mesh, algorithm)?;
    let mut st = PisoState::read(&case.join(&start.name), &setup)?;
    let mut log = RunLog::new(quiet);
    log.line(&format!(
        "granfoam {} ({algorithm}), case {}",
        cd.application,
        case.display()
    ));
    log.line(&format!("Starting time loop at {}\n", start.name));
    let dt = cd.delta_t;
    let mut t = start.value;
    let mut step = 0usize;
    let eps = 1e-9 * dt;
    let mut last_write = t;
    while t < cd.end_time - eps {
        t = start.value + (step + 1) as f64 * dt;
        step += 1;
        let tn = time_name(t, cd.time_precision);
        log.line(&format!("Time = {tn}\n"));
        piso::step(&setup, &mut st, dt, &mut log)?;
        let write = match cd.write_control {
            WriteControl::TimeStep => {
                step.is_multiple_of(cd.write_interval.round().max(1.0) as usize)
            }
            _ => t - last_write >= cd.write_interval - eps,
        } || t >= cd.end_time - eps;
        let interrupted = stop.load(Ordering::SeqCst);
        if write || interrupted {
            piso::write_state(case, &tn, &st, &cd)?;
            last_write = t;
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
