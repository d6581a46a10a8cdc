//! Typed access to `system/controlDict`, `system/fvSchemes` and `system/fvSolution`, with
//! errors naming the file, line and keyword and listing the valid values.

use crate::io::foam::{read_file, Dict, FoamError, Format};
use std::path::Path;

/// `startFrom`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum StartFrom {
    /// First time directory.
    FirstTime,
    /// `startTime`.
    StartTime,
    /// Latest time directory.
    LatestTime,
}

/// `writeControl`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum WriteControl {
    /// Every `writeInterval` steps.
    TimeStep,
    /// Every `writeInterval` seconds of simulated time.
    RunTime,
    /// As runTime, adjusting the step to hit write times.
    AdjustableRunTime,
    /// CPU seconds.
    CpuTime,
    /// Wall seconds.
    ClockTime,
}

/// The entries of controlDict granfoam uses.
#[derive(Debug, Clone)]
pub struct ControlDict {
    /// `application`.
    pub application: String,
    /// `startFrom`.
    pub start_from: StartFrom,
    /// `startTime`.
    pub start_time: f64,
    /// `stopAt` (endTime, writeNow, noWriteNow, nextWrite).
    pub stop_at: String,
    /// `endTime`.
    pub end_time: f64,
    /// `deltaT`.
    pub delta_t: f64,
    /// `writeControl`.
    pub write_control: WriteControl,
    /// `writeInterval`.
    pub write_interval: f64,
    /// `purgeWrite` (0: keep all).
    pub purge_write: usize,
    /// `writeFormat`.
    pub write_format: Format,
    /// `writePrecision`.
    pub write_precision: usize,
    /// `writeCompression`.
    pub write_compression: bool,
    /// `timePrecision`.
    pub time_precision: usize,
    /// `adjustTimeStep`.
    pub adjust_time_step: bool,
    /// `maxCo`.
    pub max_co: f64,
    /// `maxDeltaT`.
    pub max_delta_t: f64,
    /// The whole dictionary.
    pub dict: Dict,
}

fn positive(d: &Dict, key: &str, v: f64) -> Result<f64, FoamError> {
    if v > 0.0 {
        Ok(v)
    } else {
        Err(FoamError::content(
            d.location(key),
            format!("'{key}' must be positive, found {v}"),
        ))
    }
}

impl ControlDict {
    /// Read `case/system/controlDict`.
    pub fn read(case: &Path) -> Result<Self, FoamError> {
        Self::from_dict(read_file(&case.join("system/controlDict"))?.dict)
    }

    /// From a parsed dictionary.
    pub fn from_dict(d: Dict) -> Result<Self, FoamError> {
        let start_from = match d
            .opt_enum("startFrom", &["firstTime", "startTime", "latestTime"])?
            .as_deref()
        {
            Some("firstTime") => StartFrom::FirstTime,
            Some("latestTime") => StartFrom::LatestTime,
            _ => StartFrom::StartTime,
        };
        let write_control = match d
            .opt_enum(
                "writeControl",
                &[
                    "timeStep",
                    "runTime",
                    "adjustableRunTime",
                    "cpuTime",
                    "clockTime",
                    "adjustable",
                ],
            )?
            .as_deref()
        {
            Some("runTime") => WriteControl::RunTime,
            Some("adjustableRunTime") | Some("adjustable") => WriteControl::AdjustableRunTime,
            Some("cpuTime") => WriteControl::CpuTime,
            Some("clockTime") => WriteControl::ClockTime,
            _ => WriteControl::TimeStep,
        };
        let write_format = match d.opt_enum("writeFormat", &["ascii", "binary"])?.as_deref() {
            Some("binary") => Format::Binary,
            _ => Format::Ascii,
        };
        let delta_t = positive(&d, "deltaT", d.req_scalar("deltaT")?)?;
        let write_interval = positive(&d, "writeInterval", d.req_scalar("writeInterval")?)?;
        let compression = match d
            .stream("writeCompression")
            .and_then(|s| s.first())
            .and_then(|i| i.as_word())
        {
            Some("compressed") => true,
            Some("uncompressed") => false,
            _ => d.opt_switch("writeCompression")?.unwrap_or(false),
        };
        Ok(ControlDict {
            application: d.req_word("application")?,
            start_from,
            start_time: d.opt_scalar("startTime")?.unwrap_or(0.0),
            stop_at: d
                .opt_enum(
                    "stopAt",
                    &["endTime", "writeNow", "noWriteNow", "nextWrite"],
                )?
                .unwrap_or_else(|| "endTime".into()),
            end_time: d.req_scalar("endTime")?,
            delta_t,
            write_control,
            write_interval,
            purge_write: d.opt_label("purgeWrite")?.unwrap_or(0).max(0) as usize,
            write_format,
            write_precision: d.opt_label("writePrecision")?.unwrap_or(6).clamp(1, 17) as usize,
            write_compression: compression,
            time_precision: d.opt_label("timePrecision")?.unwrap_or(6).clamp(1, 17) as usize,
            adjust_time_step: d.opt_switch("adjustTimeStep")?.unwrap_or(false),
            max_co: d.opt_scalar("maxCo")?.unwrap_or(1.0),
            max_delta_t: d.opt_scalar("maxDeltaT")?.unwrap_or(f64::MAX),
            dict: d,
        })
    }
}

/// `system/fvSchemes`: scheme lookup per section with the `default` fallback.
#[derive(Debug, Clone)]
pub struct FvSchemes {
    /// The whole dictionary.
    pub dict: Dict,
}

/// The sections of fvSchemes.
pub const SCHEME_SECTIONS: &[&str] = &[
    "ddtSchemes",
    "gradSchemes",
    "divSchemes",
    "laplacianSchemes",
    "interpolationSchemes",
    "snGradSchemes",
];

impl FvSchemes {
    /// Read `case/system/fvSchemes`.
    pub fn read(case: &Path) -> Result<Self, FoamError> {
        Ok(FvSchemes {
            dict: read_file(&case.join("system/fvSchemes"))?.dict,
        })
    }

    /// The scheme tokens for `term` (e.g. `div(phi,U)`) in `section` (e.g. `divSchemes`),
    /// falling back to the section's `default` (unless it is `none`).
    pub fn scheme(
        &self,
        section: &str,
        term: &str,
    ) -> Result<Vec<crate::io::foam::Item>, FoamError> {
        if !SCHEME_SECTIONS.contains(&section) {
            return Err(FoamError::content(
                self.dict.location(section),
                format!(
                    "unknown fvSchemes section '{section}' (valid: {})",
                    SCHEME_SECTIONS.join(", ")
                ),
            ));
        }
        let s = self.dict.req_dict(section)?;
        if let Some(v) = s.stream(term) {
            return Ok(v.to_vec());
        }
        match s.stream("default") {
            Some(v) if v.first().and_then(|i| i.as_word()) != Some("none") => Ok(v.to_vec()),
            _ => Err(FoamError::content(
                s.location(""),
                format!("{section}: no entry for '{term}' and no usable 'default'"),
            )),
        }
    }
}

/// One entry of fvSolution's `solvers`.
#[derive(Debug, Clone)]
pub struct SolverControls {
    /// `solver`.
    pub solver: String,
    /// `tolerance` (absolute, on OpenFOAM's normalised residual).
    pub tolerance: f64,
    /// `relTol`.
    pub rel_tol: f64,
    /// `maxIter`.
    pub max_iter: usize,
    /// `minIter`.
    pub min_iter: usize,
    /// The whole entry (preconditioner, smoother, GAMG keywords, ...).
    pub dict: Dict,
}

/// `system/fvSolution`.
#[derive(Debug, Clone)]
pub struct FvSolution {
    /// The whole dictionary.
    pub dict: Dict,
}

impl FvSolution {
    /// Read `case/system/fvSolution`.
    pub fn read(case: &Path) -> Result<Self, FoamError> {
        Ok(FvSolution {
            dict: read_file(&case.join("system/fvSolution"))?.dict,
        })
    }

    /// Solver controls for `field` (patterns allowed, as in OpenFOAM).
    pub fn solver(&self, field: &str) -> Result<SolverControls, FoamError> {
        let solvers = self.dict.req_dict("solvers")?;
        let d = solvers.sub_dict(field).ok_or_else(|| {
            FoamError::content(
                solvers.location(""),
                format!(
                    "no solver for field '{field}' in solvers (entries: {})",
                    solvers.keys().collect::<Vec<_>>().join(", ")
                ),
            )
        })?;
        let tol = d.opt_scalar("tolerance")?.unwrap_or(1e-6);
        if tol < 0.0 {
            return Err(FoamError::content(
                d.location("tolerance"),
                format!("tolerance must be >= 0, found {tol}"),
            ));
        }
        let rel = d.opt_scalar("relTol")?.unwrap_or(0.0);
        if !(0.0..1.0).contains(&rel) && rel != 0.0 {
            return Err(FoamError::content(
                d.location("relTol"),
                format!("relTol must be in [0, 1), found {rel}"),
            ));
        }
        Ok(SolverControls {
            solver: d.req_word("solver")?,
            tolerance: tol,
            rel_tol: rel,
            max_iter: d.opt_label("maxIter")?.unwrap_or(1000).max(0) as usize,
            min_iter: d.opt_label("minIter")?.unwrap_or(0).max(0) as usize,
            dict: d.clone(),
        })
    }

    /// An algorithm dictionary (`PIMPLE`, `PISO`, `SIMPLE`), empty when absent.
    pub fn algorithm(&self, name: &str) -> Dict {
        self.dict.sub_dict(name).cloned().unwrap_or_default()
    }
}
