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
