//! fvOptions momentum sources (`constant/fvOptions` or `system/fvOptions`):
//! `vectorSemiImplicitSource` adds S = Su + Sp U to the U equation,
//!
//! ```text
//! momentumSource
//! {
//!     type            vectorSemiImplicitSource;
//!     timeStart       0.0;    duration 1000;    selectionMode all;
//!     volumeMode      specific;           // Su, Sp per unit volume (absolute: per cell)
//!     injectionRateSuSp { U ((5 0 0) 0); }
//! }
//! ```
//!
//! Su explicit (source += V Su), Sp implicit as OpenFOAM's SuSp (diag −= V min(Sp, 0)... the
//! positive part explicit), active for timeStart ≤ t ≤ timeStart + duration.

use crate::io::foam::{read_file, FoamError};
use crate::matrix::FvMatrix;
use crate::mesh::{Geometry, Vec3};
use std::path::Path;

/// The source types granfoam knows.
pub const VALID: &[&str] = &["vectorSemiImplicitSource"];

/// A semi-implicit momentum source on all cells.
#[derive(Debug, Clone)]
pub struct SemiImplicitSource {
    /// Explicit part (per unit volume when `specific`).
    pub su: Vec3,
    /// Implicit coefficient.
    pub sp: f64,
    /// Per unit volume (`specific`) or per cell (`absolute`).
    pub specific: bool,
    /// Start time.
    pub time_start: f64,
    /// Duration.
    pub duration: f64,
}

impl SemiImplicitSource {
    /// Add to the momentum matrix (the equation `M == S`).
    pub fn add_to(&self, m: &mut FvMatrix<Vec3>, geo: &Geometry, t: f64) {
        if t < self.time_start || t > self.time_start + self.duration {
            return;
        }
        let vt: f64 = geo.cell_volumes.iter().sum();
        for (c, v) in geo.cell_volumes.iter().enumerate() {
            let scale = if self.specific { *v } else { *v / vt };
            m.source[c] += self.su * scale;
            // M − SuSp(Sp): −Sp > 0 implicit, else explicit
            if self.sp < 0.0 {
                m.ldu.diag[c] -= self.sp * scale;
            }
        }
    }
}

/// Read the fvOptions of a case (none when there is no file).
pub fn read(case: &Path) -> Result<Vec<SemiImplicitSource>, FoamError> {
    let mut out = vec![];
    for p in [
        case.join("constant/fvOptions"),
        case.join("system/fvOptions"),
    ] {
        if !crate::io::foam::file::resolve(&p).exists() {
            continue;
        }
        let f = read_file(&p)?;
        for e in &f.dict.entries {
            let Some(d) = f.dict.sub_dict(&e.key) else {
                continue;
            };
            let ty = d.req_word("type")?;
            if !VALID.contains(&ty.as_str()) {
                return Err(FoamError::content(
                    d.location("type"),
                    format!(
                        "fvOption '{}': unknown type '{ty}' (valid: {})",
                        e.key,
                        VALID.join(", ")
                    ),
                ));
            }
            if let Some(active) = d.opt_switch("active")? {
                if !active {
                    continue;
                }
            }
            let sel = d.word("selectionMode").unwrap_or_else(|| "all".into());
            if sel != "all" {
                return Err(FoamError::content(
                    d.location("selectionMode"),
                    format!(
                        "fvOption '{}': selectionMode '{sel}' is not supported yet (valid: all)",
                        e.key
                    ),
                ));
            }
            let mode = d
                .opt_enum("volumeMode", &["absolute", "specific"])?
                .unwrap_or_else(|| "absolute".into());
            let rates = d.req_dict("injectionRateSuSp")?;
            let items = rates.stream("U").ok_or_else(|| {
                FoamError::content(
                    rates.location(""),
                    "injectionRateSuSp needs an entry for U: U ((Sux Suy Suz) Sp);",
                )
            })?;
            let bad = || FoamError::content(rates.location("U"), "expected U ((Sux Suy Suz) Sp);");
            let l = items.first().and_then(|i| i.as_list()).ok_or_else(bad)?;
            let parts: Vec<&crate::io::foam::Item> = match l {
                crate::io::foam::List::Items(v) => v.iter().collect(),
                _ => return Err(bad()),
            };
            let su = parts
                .first()
                .and_then(|i| i.as_list())
                .and_then(|l| match l {
                    crate::io::foam::List::Labels(v) if v.len() == 3 => {
                        Some(Vec3::new(v[0] as f64, v[1] as f64, v[2] as f64))
                    }
                    crate::io::foam::List::Scalars(v) if v.len() == 3 => {
                        Some(Vec3::new(v[0], v[1], v[2]))
                    }
                    _ => None,
                });
            let sp = parts.get(1).and_then(|i| i.as_f64());
            let (Some(su), Some(sp)) = (su, sp) else {
                return Err(bad());
            };
            out.push(SemiImplicitSource {
                su,
                sp,
                specific: mode == "specific",
                time_start: d.opt_scalar("timeStart")?.unwrap_or(0.0),
                duration: d.opt_scalar("duration")?.unwrap_or(f64::MAX),
            });
        }
    }
    Ok(out)
}
