//! `check-mesh`, `mesh drum`, `mesh import`.

use super::{ensure_control_dict, AppError};
use crate::io::foam::Format;
use crate::mesh::{check::check, read_poly_mesh, write_poly_mesh, Geometry};
use crate::meshgen::drum::{drum_mesh, DrumParams};
use std::path::Path;

/// `granfoam check-mesh`: print checkMesh's figures (text or JSON); exit 1 when a check fails.
pub fn check_mesh(case: &Path, json: bool) -> Result<i32, AppError> {
    let mesh = read_poly_mesh(case)?;
    let g = Geometry::new(&mesh);
    let r = check(&mesh, &g);
    if json {
        println!(
            "{}",
            serde_json::to_string_pretty(&r.to_json()).unwrap_or_default()
        );
    } else {
        print!("{}", r.to_text());
    }
    Ok(if r.ok() { 0 } else { 1 })
}

/// `granfoam mesh drum`: write the drum mesh into `case/constant/polyMesh`.
pub fn mesh_drum(case: &Path, p: &DrumParams, format: Format) -> Result<i32, AppError> {
    let mesh = drum_mesh(p)?;
    std::fs::create_dir_all(case)
        .map_err(|e| AppError::Other(format!("{}: {e}", case.display())))?;
    write_poly_mesh(case, &mesh, format)?;
    let wrote = ensure_control_dict(case)?;
    println!(
        "drum mesh: {} cells ({}), {} faces, {} points, patches: {}",
        mesh.n_cells,
        mesh.cell_zones
            .iter()
            .map(|z| format!("{} {}", z.name, z.labels.len()))
            .collect::<Vec<_>>()
            .join(", "),
        mesh.n_faces(),
        mesh.n_points(),
        mesh.patches
            .iter()
            .map(|p| format!("{} ({}, {})", p.name, p.patch_type, p.size))
            .collect::<Vec<_>>()
            .join(", ")
    );
    println!("written to {}", case.join("constant/polyMesh").display());
    if !wrote.is_empty() {
        println!("wrote minimal {} (none found)", wrote.join(", "));
    }
    Ok(0)
}

/// `granfoam mesh import FILE.json`: build a polyMesh from a cell interchange file
/// (written by converters/granfoam_convert.py).
pub fn mesh_import(case: &Path, file: &Path, format: Format) -> Result<i32, AppError> {
    let cells = crate::meshgen::import::read_cells_json(file)?;
    let (mesh, report) = crate::meshgen::import::cells_to_mesh_report(&cells)?;
    for w in report.warnings() {
        eprintln!("warning: {w}");
    }
    std::fs::create_dir_all(case)
        .map_err(|e| AppError::Other(format!("{}: {e}", case.display())))?;
    write_poly_mesh(case, &mesh, format)?;
    let wrote = ensure_control_dict(case)?;
    println!(
        "imported {}: {} cells, {} faces, {} points, {} patches",
        file.display(),
        mesh.n_cells,
        mesh.n_faces(),
        mesh.n_points(),
        mesh.patches.len()
    );
    if !wrote.is_empty() {
        println!("wrote minimal {} (none found)", wrote.join(", "));
    }
    Ok(0)
}

/// `granfoam mesh merge`: rotor + stator meshes into `case/constant/polyMesh`.
pub fn mesh_merge(
    case: &Path,
    (rotor, stator): (&Path, &Path),
    (rotor_patch, stator_patch): (&str, &str),
    names: &str,
    format: Format,
) -> Result<i32, AppError> {
    let read = |d: &Path| -> Result<crate::mesh::PolyMesh, AppError> {
        if d.join("constant/polyMesh").is_dir() {
            Ok(read_poly_mesh(d)?)
        } else {
            Ok(crate::mesh::read_poly_mesh_dir(d)?)
        }
    };
    let (r, s) = (read(rotor)?, read(stator)?);
    let n: Vec<&str> = names.split(',').map(str::trim).collect();
    if n.len() != 2 || n.iter().any(|x| x.is_empty()) || n[0] == n[1] {
        return Err(AppError::Other(format!(
            "--names: expected two different patch names separated by a comma (got '{names}')"
        )));
    }
    let spec = crate::meshgen::merge::MergeSpec {
        rotor_patch: rotor_patch.into(),
        stator_patch: stator_patch.into(),
        names: (n[0].into(), n[1].into()),
    };
    let mesh = crate::meshgen::merge::merge_meshes(&r, &s, &spec)
        .map_err(|e| AppError::Other(e.to_string()))?;
    std::fs::create_dir_all(case)
        .map_err(|e| AppError::Other(format!("{}: {e}", case.display())))?;
    write_poly_mesh(case, &mesh, format)?;
    let wrote = ensure_control_dict(case)?;
    println!(
        "merged mesh: {} cells ({} rotor + {} stator), patches: {}",
        mesh.n_cells,
        r.n_cells,
        s.n_cells,
        mesh.patches
            .iter()
            .map(|p| format!("{} ({}, {})", p.name, p.patch_type, p.size))
            .collect::<Vec<_>>()
            .join(", ")
    );
    if !wrote.is_empty() {
        println!("wrote minimal {} (none found)", wrote.join(", "));
    }
    Ok(0)
}

/// `granfoam mesh annulus`.
pub fn mesh_annulus(
    case: &Path,
    p: &crate::meshgen::annulus::AnnulusParams,
    format: Format,
) -> Result<i32, AppError> {
    let mesh = crate::meshgen::annulus::annulus_mesh(p).map_err(AppError::Other)?;
    std::fs::create_dir_all(case)
        .map_err(|e| AppError::Other(format!("{}: {e}", case.display())))?;
    write_poly_mesh(case, &mesh, format)?;
    ensure_control_dict(case)?;
    println!(
        "annulus mesh: {} cells, patches: {}",
        mesh.n_cells,
        mesh.patches
            .iter()
            .map(|p| format!("{} ({}, {})", p.name, p.patch_type, p.size))
            .collect::<Vec<_>>()
            .join(", ")
    );
    Ok(0)
}
