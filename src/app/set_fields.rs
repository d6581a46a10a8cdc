//! `granfoam set-fields`: OpenFOAM's setFields. Reads system/setFieldsDict and sets cell
//! values of the fields of the first time directory (or `--time`):
//!
//! ```text
//! defaultFieldValues ( volScalarFieldValue alpha.particles 0  volVectorFieldValue U.air (0 0 0) );
//! regions
//! (
//!     boxToCell      { box (x0 y0 z0) (x1 y1 z1); fieldValues ( volScalarFieldValue alpha.particles 0.6 ); }
//!     cylinderToCell { p1 (x y z); p2 (x y z); radius r; fieldValues ( ... ); }
//!     sphereToCell   { centre (x y z); radius r; fieldValues ( ... ); }
//! );
//! ```
//!
//! A cell is in a region when its centre is (box bounds included, as OpenFOAM's boxToCell).
//! `defaultFieldValues` set every cell first; the regions follow in order. Boundary
//! conditions are kept; each file is written back in its own format.

use super::AppError;
use crate::case::list_times;
use crate::fields::{read_vol_field, write_vol_field};
use crate::io::foam::{read_file, Dict, FoamError, Item, List};
use crate::mesh::{read_poly_mesh, Geometry, Vec3};
use std::path::Path;

/// The region types `set-fields` knows.
pub const REGION_TYPES: &[&str] = &["boxToCell", "cylinderToCell", "sphereToCell"];
/// The value types of `fieldValues` lists.
pub const VALUE_TYPES: &[&str] = &["volScalarFieldValue", "volVectorFieldValue"];

enum Value {
    Scalar(f64),
    Vector(Vec3),
}

struct Setting {
    field: String,
    value: Value,
    location: String,
}

fn vec3(item: &Item) -> Option<Vec3> {
    let v: Vec<f64> = match item.as_list()? {
        List::Scalars(v) => v.clone(),
        List::Labels(v) => v.iter().map(|x| *x as f64).collect(),
        List::Items(v) => v.iter().map(|x| x.as_f64()).collect::<Option<Vec<_>>>()?,
        List::Tuples { width: 3, data } if data.len() == 3 => data.clone(),
        _ => return None,
    };
    (v.len() == 3).then(|| Vec3::new(v[0], v[1], v[2]))
}

fn items<'a>(d: &'a Dict, key: &str) -> Result<&'a [Item], FoamError> {
    match d
        .stream(key)
        .and_then(|s| s.first())
        .and_then(|i| i.as_list())
    {
        Some(List::Items(v)) => Ok(v),
        Some(l) if l.is_empty() => Ok(&[]),
        _ => Err(FoamError::content(
            d.location(key),
            format!("'{key}' must be a list ( ... ) of entries"),
        )),
    }
}

fn settings(d: &Dict, key: &str) -> Result<Vec<Setting>, FoamError> {
    let v = items(d, key)?;
    let loc = d.location(key);
    let mut out = Vec::new();
    let mut i = 0;
    while i < v.len() {
        let ty = v[i].as_word().unwrap_or("");
        if !VALUE_TYPES.contains(&ty) {
            return Err(FoamError::content(
                loc.clone(),
                format!(
                    "{key}: unknown value type '{}' (valid: {})",
                    ty,
                    VALUE_TYPES.join(", ")
                ),
            ));
        }
        let name = v.get(i + 1).and_then(|x| x.as_word()).ok_or_else(|| {
            FoamError::content(loc.clone(), format!("{key}: {ty} without a field name"))
        })?;
        let val = v.get(i + 2);
        let value = if ty == "volScalarFieldValue" {
            Value::Scalar(val.and_then(|x| x.as_f64()).ok_or_else(|| {
                FoamError::content(
                    loc.clone(),
                    format!("{key}: {ty} {name}: a number expected"),
                )
            })?)
        } else {
            Value::Vector(val.and_then(vec3).ok_or_else(|| {
                FoamError::content(
                    loc.clone(),
                    format!("{key}: {ty} {name}: a vector (x y z) expected"),
                )
            })?)
        };
        out.push(Setting {
            field: name.to_string(),
            value,
            location: loc.clone(),
        });
        i += 3;
    }
    Ok(out)
}

fn point(d: &Dict, key: &str) -> Result<Vec3, FoamError> {
    d.stream(key)
        .and_then(|s| s.first())
        .and_then(vec3)
        .ok_or_else(|| {
            FoamError::content(
                d.location(key),
                format!("'{key}': a point (x y z) expected"),
            )
        })
}

fn positive(d: &Dict, key: &str) -> Result<f64, FoamError> {
    match d
        .stream(key)
        .and_then(|s| s.first())
        .and_then(|x| x.as_f64())
    {
        Some(r) if r > 0.0 && r.is_finite() => Ok(r),
        _ => Err(FoamError::content(
            d.location(key),
            format!("'{key}': a positive number expected"),
        )),
    }
}

/// The cells of a region.
fn select(ty: &str, d: &Dict, centres: &[Vec3]) -> Result<Vec<usize>, FoamError> {
    let keep = |f: &dyn Fn(&Vec3) -> bool| -> Vec<usize> {
        (0..centres.len()).filter(|&c| f(&centres[c])).collect()
    };
    Ok(match ty {
        "boxToCell" => {
            let s = d.stream("box").unwrap_or(&[]);
            let (a, b) = match (s.first().and_then(vec3), s.get(1).and_then(vec3)) {
                (Some(a), Some(b)) => (a, b),
                _ => {
                    return Err(FoamError::content(
                        d.location("box"),
                        "'box': two points (x0 y0 z0) (x1 y1 z1) expected",
                    ))
                }
            };
            keep(&|x| (0..3).all(|i| x[i] >= a[i].min(b[i]) && x[i] <= a[i].max(b[i])))
        }
        "cylinderToCell" => {
            let (p1, p2, r) = (point(d, "p1")?, point(d, "p2")?, positive(d, "radius")?);
            let ax = p2 - p1;
            let l2 = ax.norm_squared();
            if l2 == 0.0 {
                return Err(FoamError::content(
                    d.location("p2"),
                    "'p1' and 'p2' coincide: the cylinder has no axis",
                ));
            }
            keep(&|x| {
                let t = (x - p1).dot(&ax) / l2;
                (0.0..=1.0).contains(&t) && (x - p1 - ax * t).norm() <= r
            })
        }
        _ => {
            let (c, r) = (point(d, "centre")?, positive(d, "radius")?);
            keep(&|x| (x - c).norm() <= r)
        }
    })
}

fn apply(
    dir: &Path,
    mesh: &crate::mesh::PolyMesh,
    s: &Setting,
    cells: &[usize],
) -> Result<(), AppError> {
    let path = dir.join(&s.field);
    let f = read_file(&path)
        .map_err(|e| AppError::Other(format!("{} (field '{}' of {})", e, s.field, s.location)))?;
    let fmt = f.header.format;
    let time_name = dir
        .file_name()
        .map(|n| n.to_string_lossy().to_string())
        .unwrap_or_default();
    match s.value {
        Value::Scalar(v) => {
            let mut fld = read_vol_field::<f64>(dir, &s.field, mesh)?;
            for &c in cells {
                fld.internal[c] = v;
            }
            write_vol_field(dir, &fld, fmt, &time_name)?;
        }
        Value::Vector(v) => {
            let mut fld = read_vol_field::<Vec3>(dir, &s.field, mesh)?;
            for &c in cells {
                fld.internal[c] = v;
            }
            write_vol_field(dir, &fld, fmt, &time_name)?;
        }
    }
    Ok(())
}

/// Run setFields on `case` (time directory `time`, default the first).
pub fn set_fields(case: &Path, time: Option<&str>) -> Result<i32, AppError> {
    let dict_file = read_file(&case.join("system/setFieldsDict"))?;
    let d = &dict_file.dict;
    let mesh = read_poly_mesh(case)?;
    let geo = Geometry::new(&mesh);
    let tname = match time {
        Some(t) => t.to_string(),
        None => list_times(case)
            .first()
            .map(|t| t.name.clone())
            .ok_or_else(|| AppError::Other(format!("{}: no time directory", case.display())))?,
    };
    let dir = case.join(&tname);
    if !dir.is_dir() {
        return Err(AppError::Other(format!(
            "time directory '{}' does not exist",
            dir.display()
        )));
    }
    let all: Vec<usize> = (0..mesh.n_cells).collect();
    if d.contains("defaultFieldValues") {
        for s in settings(d, "defaultFieldValues")? {
            apply(&dir, &mesh, &s, &all)?;
            println!("{}: all {} cells", s.field, all.len());
        }
    }
    if d.contains("regions") {
        let v = items(d, "regions")?;
        let mut i = 0;
        while i < v.len() {
            let ty = v[i].as_word().unwrap_or("");
            if !REGION_TYPES.contains(&ty) {
                return Err(FoamError::content(
                    d.location("regions"),
                    format!(
                        "regions: unknown region type '{}' (valid: {})",
                        ty,
                        REGION_TYPES.join(", ")
                    ),
                )
                .into());
            }
            let Some(Item::Dict(rd)) = v.get(i + 1) else {
                return Err(FoamError::content(
                    d.location("regions"),
                    format!("regions: {ty} without its {{ ... }} dictionary"),
                )
                .into());
            };
            let cells = select(ty, rd, &geo.cell_centres)?;
            let vol: f64 = cells.iter().map(|&c| geo.cell_volumes[c]).sum();
            for s in settings(rd, "fieldValues")? {
                apply(&dir, &mesh, &s, &cells)?;
                println!(
                    "{ty}: {} cells (volume {:e} m3): {}",
                    cells.len(),
                    vol,
                    s.field
                );
            }
            i += 2;
        }
    }
    Ok(0)
}
