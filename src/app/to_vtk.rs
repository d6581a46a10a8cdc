//! `granfoam to-vtk [--time T | --latest]`: each selected time directory as
//! `VTK/<case>_<time>/internal.vtu` (cell data: every volScalar/Vector/SymmTensor field) and
//! `VTK/<case>_<time>/boundary/<patch>.vtu` (face data: the patch values where the boundary
//! condition stores them, else the adjacent cell values), tied together by `VTK/<case>.pvd`.
//! Without time directories the mesh alone is written.

use super::AppError;
use crate::case::{list_times, TimeDir};
use crate::fields::{read_vol_field, SymmTensor, VolField};
use crate::io::foam::file::read_bytes;
use crate::io::vtk::{write_patch_vtu, write_pvd, write_vtu, CellData, PvdEntry};
use crate::mesh::{read_poly_mesh, PolyMesh, Vec3};
use std::path::Path;

/// Which times to convert.
#[derive(Debug, Clone, PartialEq)]
pub enum TimeSelection {
    /// Every time directory.
    All,
    /// The latest one.
    Latest,
    /// The named time.
    Time(String),
}

enum AnyField {
    S(VolField<f64>),
    V(VolField<Vec3>),
    T(VolField<SymmTensor>),
}

fn fields_in(dir: &Path, mesh: &PolyMesh) -> Result<Vec<AnyField>, AppError> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .into_iter()
        .flatten()
        .flatten()
        .filter(|e| e.path().is_file())
        .map(|e| {
            e.file_name()
                .to_string_lossy()
                .trim_end_matches(".gz")
                .to_string()
        })
        // old-time levels (`U_0`, a restart's) are not converted, as foamToVTK
        .filter(|n| !n.starts_with('.') && !n.ends_with("_0"))
        .collect();
    names.sort();
    names.dedup();
    let mut out = vec![];
    for n in names {
        let bytes = read_bytes(&dir.join(&n))?;
        let head = String::from_utf8_lossy(&bytes[..bytes.len().min(2048)]).to_string();
        let class = head
            .lines()
            .find_map(|l| l.trim().strip_prefix("class"))
            .map(|c| c.trim().trim_end_matches(';').trim().to_string())
            .unwrap_or_default();
        match class.as_str() {
            "volScalarField" => out.push(AnyField::S(read_vol_field(dir, &n, mesh)?)),
            "volVectorField" => out.push(AnyField::V(read_vol_field(dir, &n, mesh)?)),
            "volSymmTensorField" => out.push(AnyField::T(read_vol_field(dir, &n, mesh)?)),
            _ => {}
        }
    }
    Ok(out)
}

fn patch_values<T: crate::fields::FieldValue>(
    f: &VolField<T>,
    mesh: &PolyMesh,
    p: usize,
) -> Vec<T> {
    let patch = &mesh.patches[p];
    match f.boundary.get(p).and_then(|b| b.value.clone()) {
        Some(v) => v,
        None => patch
            .range()
            .map(|face| f.internal[mesh.owner[face] as usize])
            .collect(),
    }
}

/// Convert the case.
pub fn to_vtk(case: &Path, sel: &TimeSelection) -> Result<i32, AppError> {
    let mesh = read_poly_mesh(case)?;
    let mut times = list_times(case);
    match sel {
        TimeSelection::All => {}
        TimeSelection::Latest => {
            times = times.pop().into_iter().collect();
        }
        TimeSelection::Time(t) => {
            let d = crate::case::time_dirs::find_time(case, t).ok_or_else(|| {
                AppError::Other(format!("{}: no time directory {t}", case.display()))
            })?;
            times = vec![d];
        }
    }
    let case_name = std::fs::canonicalize(case)
        .ok()
        .and_then(|p| p.file_name().map(|s| s.to_string_lossy().to_string()))
        .unwrap_or_else(|| "case".into());
    let vtk_dir = case.join("VTK");
    let mesh_only = times.is_empty();
    if mesh_only {
        times.push(TimeDir {
            value: 0.0,
            name: "0".into(),
        });
    }
    let mut pvd = vec![];
    for t in &times {
        let fields = if mesh_only {
            vec![]
        } else {
            fields_in(&case.join(&t.name), &mesh)?
        };
        let sub = format!("{case_name}_{}", t.name);
        let internal = vtk_dir.join(&sub).join("internal.vtu");
        let tensors: Vec<Vec<[f64; 6]>> = fields
            .iter()
            .map(|f| match f {
                AnyField::T(x) => x.internal.iter().map(|t| t.0).collect(),
                _ => vec![],
            })
            .collect();
        let cd: Vec<(&str, CellData)> = fields
            .iter()
            .zip(&tensors)
            .map(|(f, t)| match f {
                AnyField::S(x) => (x.name.as_str(), CellData::Scalar(&x.internal)),
                AnyField::V(x) => (x.name.as_str(), CellData::Vector(&x.internal)),
                AnyField::T(x) => (x.name.as_str(), CellData::SymmTensor(t)),
            })
            .collect();
        write_vtu(&internal, &mesh, &cd).map_err(|e| AppError::Other(e.to_string()))?;
        pvd.push(
            PvdEntry::new(t.value, format!("{sub}/internal.vtu"))
                .with_part(0)
                .with_name("internal"),
        );
        for (pi, p) in mesh.patches.iter().enumerate() {
            if p.patch_type == "empty" || p.size == 0 {
                continue;
            }
            let mut sv = vec![];
            let mut vv = vec![];
            let mut tv = vec![];
            for f in &fields {
                match f {
                    AnyField::S(x) => sv.push((x.name.as_str(), patch_values(x, &mesh, pi))),
                    AnyField::V(x) => vv.push((x.name.as_str(), patch_values(x, &mesh, pi))),
                    AnyField::T(x) => tv.push((
                        x.name.as_str(),
                        patch_values(x, &mesh, pi)
                            .iter()
                            .map(|t| t.0)
                            .collect::<Vec<[f64; 6]>>(),
                    )),
                }
            }
            let mut fd: Vec<(&str, CellData)> = vec![];
            fd.extend(sv.iter().map(|(n, v)| (*n, CellData::Scalar(v))));
            fd.extend(vv.iter().map(|(n, v)| (*n, CellData::Vector(v))));
            fd.extend(tv.iter().map(|(n, v)| (*n, CellData::SymmTensor(v))));
            let file = format!("{sub}/boundary/{}.vtu", p.name);
            write_patch_vtu(&vtk_dir.join(&file), &mesh, pi, &fd)
                .map_err(|e| AppError::Other(e.to_string()))?;
            pvd.push(
                PvdEntry::new(t.value, file)
                    .with_part(pi as u32 + 1)
                    .with_name(&p.name),
            );
        }
        println!(
            "time {}: {} fields -> {}",
            t.name,
            fields.len(),
            internal.display()
        );
    }
    let pvd_path = vtk_dir.join(format!("{case_name}.pvd"));
    write_pvd(&pvd_path, &pvd).map_err(|e| AppError::Other(e.to_string()))?;
    println!("series: {}", pvd_path.display());
    Ok(0)
}
