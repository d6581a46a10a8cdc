//! Time directories of a case: listing, naming (OpenFOAM's `timeName`), and atomic writing
//! (a temporary directory renamed into place, so a failed write never leaves a half-written
//! time directory).

use crate::io::foam::FoamError;
use std::path::{Path, PathBuf};

/// A time directory.
#[derive(Debug, Clone, PartialEq)]
pub struct TimeDir {
    /// Time value.
    pub value: f64,
    /// Directory name as found on disk.
    pub name: String,
}

/// Time directories of `case`, sorted by value (`constant`, `system` and non-numeric names
/// excluded; `0` included).
pub fn list_times(case: &Path) -> Vec<TimeDir> {
    let mut v: Vec<TimeDir> = std::fs::read_dir(case)
        .into_iter()
        .flatten()
        .flatten()
        .filter(|e| e.path().is_dir())
        .filter_map(|e| {
            let name = e.file_name().to_string_lossy().to_string();
            name.parse::<f64>()
                .ok()
                .filter(|x| x.is_finite())
                .map(|value| TimeDir { value, name })
        })
        .collect();
    v.sort_by(|a, b| a.value.total_cmp(&b.value));
    v
}

/// The latest time directory.
pub fn latest_time(case: &Path) -> Option<TimeDir> {
    list_times(case).pop()
}

/// The time directory whose value equals `t` (to a relative 1e-9), by value or by name.
pub fn find_time(case: &Path, t: &str) -> Option<TimeDir> {
    let times = list_times(case);
    if let Some(d) = times.iter().find(|d| d.name == t) {
        return Some(d.clone());
    }
    let x: f64 = t.parse().ok()?;
    times
        .into_iter()
        .find(|d| (d.value - x).abs() <= 1e-9 * x.abs().max(1e-12))
}

/// OpenFOAM's time name in `general` format with `precision` significant digits
/// (trailing zeros removed): 0.5 -> "0.5", 1e-05 -> "1e-05", 30 -> "30".
pub fn time_name(t: f64, precision: usize) -> String {
    if t == 0.0 {
        return "0".into();
    }
    let p = precision.clamp(1, 17);
    let exp = t.abs().log10().floor() as i32;
    if exp < -4 || exp >= p as i32 {
        let s = format!("{:.*e}", p - 1, t);
        let (m, e) = s.split_once('e').unwrap_or((&s, "0"));
        let m = if m.contains('.') {
            m.trim_end_matches('0').trim_end_matches('.')
        } else {
            m
        };
        let e: i32 = e.parse().unwrap_or(0);
        format!("{m}e{}{:02}", if e < 0 { '-' } else { '+' }, e.abs())
    } else {
        let decimals = (p as i32 - 1 - exp).max(0) as usize;
        let s = format!("{:.*}", decimals, t);
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s
        }
    }
}

/// Write a time directory atomically: `fill` writes into a temporary directory, which then
/// replaces `case/name`.
pub fn write_time_dir(
    case: &Path,
    name: &str,
    fill: impl FnOnce(&Path) -> Result<(), FoamError>,
) -> Result<PathBuf, FoamError> {
    let io = |p: &Path, e: std::io::Error| FoamError::Io {
        file: p.display().to_string(),
        source: e,
    };
    let target = case.join(name);
    let tmp = case.join(format!(".{name}.writing.{}", std::process::id()));
    if tmp.exists() {
        std::fs::remove_dir_all(&tmp).map_err(|e| io(&tmp, e))?;
    }
    std::fs::create_dir_all(&tmp).map_err(|e| io(&tmp, e))?;
    if let Err(e) = fill(&tmp) {
        let _ = std::fs::remove_dir_all(&tmp);
        return Err(e);
    }
    if target.exists() {
        // keep anything already in the directory that this write does not replace
        for entry in std::fs::read_dir(&target)
            .map_err(|e| io(&target, e))?
            .flatten()
        {
            let dst = tmp.join(entry.file_name());
            if !dst.exists() {
                std::fs::rename(entry.path(), &dst).map_err(|e| io(&dst, e))?;
            }
        }
        let old = case.join(format!(".{name}.old.{}", std::process::id()));
        std::fs::rename(&target, &old).map_err(|e| io(&target, e))?;
        std::fs::rename(&tmp, &target).map_err(|e| io(&target, e))?;
        let _ = std::fs::remove_dir_all(&old);
    } else {
        std::fs::rename(&tmp, &target).map_err(|e| io(&target, e))?;
    }
    Ok(target)
}

/// Write `<time dir>/uniform/time` as OpenFOAM does (value, name, deltaT, deltaT0): the
/// time to full precision (the directory's name is rounded to `timePrecision`) and the
/// step size, which a restart from this time goes on with. `dir` is the time directory.
pub fn write_uniform_time(
    dir: &Path,
    time_name: &str,
    value: f64,
    delta_t: f64,
) -> Result<(), FoamError> {
    use crate::io::foam::{Dict, Format, Header, Item};
    let u = dir.join("uniform");
    std::fs::create_dir_all(&u).map_err(|e| FoamError::Io {
        file: u.display().to_string(),
        source: e,
    })?;
    let h = Header {
        format: Format::Ascii,
        class: "dictionary".into(),
        object: "time".into(),
        location: Some(format!("{time_name}/uniform")),
        note: None,
    };
    let mut d = Dict::new();
    d.set_stream("value", vec![Item::Scalar(value)]);
    d.set_stream("name", vec![Item::Str(time_name.into())]);
    d.set_stream("deltaT", vec![Item::Scalar(delta_t)]);
    d.set_stream("deltaT0", vec![Item::Scalar(delta_t)]);
    let bytes = crate::io::foam::file_bytes(&h, &d, &[]);
    crate::io::foam::write_atomic(&u.join("time"), &bytes, false)
}

/// `value` and `deltaT` of `<time dir>/uniform/time`, if that file exists (a time written by
/// a run).
pub fn read_uniform_time(dir: &Path) -> Result<Option<(f64, f64)>, FoamError> {
    let p = dir.join("uniform/time");
    if !p.exists() {
        return Ok(None);
    }
    let f = crate::io::foam::read_file(&p)?;
    let get = |key: &str| -> Result<f64, FoamError> {
        match f.dict.opt_scalar(key)? {
            Some(x) if x.is_finite() => Ok(x),
            _ => Err(FoamError::content(
                f.dict.location(key),
                format!("'{key}': a number was expected"),
            )),
        }
    };
    let (value, dt) = (get("value")?, get("deltaT")?);
    if dt <= 0.0 {
        return Err(FoamError::content(
            f.dict.location("deltaT"),
            format!("deltaT {dt}: a positive step size was expected"),
        ));
    }
    Ok(Some((value, dt)))
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn names() {
        assert_eq!(time_name(0.5, 6), "0.5");
        assert_eq!(time_name(30.0, 6), "30");
        assert_eq!(time_name(0.1 + 0.2, 6), "0.3");
        assert_eq!(time_name(1e-5, 6), "1e-05");
        assert_eq!(time_name(1234567.0, 6), "1.23457e+06");
        assert_eq!(time_name(0.005, 6), "0.005");
    }
    #[test]
    fn atomic_write_and_list() {
        let d = std::env::temp_dir().join(format!("gf-time-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(d.join("constant")).unwrap();
        write_time_dir(&d, "0.5", |p| {
            std::fs::write(p.join("U"), "x").map_err(|e| FoamError::Io {
                file: "U".into(),
                source: e,
            })
        })
        .unwrap();
        let r = write_time_dir(&d, "1", |_| Err(FoamError::content("x", "fail")));
        assert!(r.is_err());
        assert!(
            !d.join("1").exists(),
            "failed write must leave no directory"
        );
        write_time_dir(&d, "0.5", |p| {
            std::fs::write(p.join("p"), "y").map_err(|e| FoamError::Io {
                file: "p".into(),
                source: e,
            })
        })
        .unwrap();
        assert!(d.join("0.5/U").exists() && d.join("0.5/p").exists());
        assert_eq!(latest_time(&d).unwrap().name, "0.5");
        let _ = std::fs::remove_dir_all(&d);
    }
}
