//! The commands of the `granfoam` binary, as library functions (the binary only parses the
//! command line). Each returns the process exit code or an error.

pub mod convert;
pub mod mesh_cmds;
pub mod sample;
pub mod set_fields;
pub mod to_vtk;

use crate::io::foam::FoamError;
use crate::mesh::MeshError;
use std::path::{Path, PathBuf};
use thiserror::Error;

/// Top-level error of a command: wraps the per-layer errors.
#[derive(Debug, Error)]
pub enum AppError {
    /// File layer.
    #[error(transparent)]
    Foam(#[from] FoamError),
    /// Mesh layer.
    #[error(transparent)]
    Mesh(#[from] MeshError),
    /// Drum mesh generator.
    #[error(transparent)]
    Drum(#[from] crate::meshgen::drum::DrumError),
    /// Mesh import.
    #[error(transparent)]
    Import(#[from] crate::meshgen::import::ImportError),
    /// Anything else (message names what and where).
    #[error("{0}")]
    Other(String),
}

/// Check that `case` looks like a case directory.
pub fn case_dir(case: &Path) -> Result<PathBuf, AppError> {
    if !case.is_dir() {
        return Err(AppError::Other(format!(
            "case directory '{}' does not exist",
            case.display()
        )));
    }
    Ok(case.to_path_buf())
}

/// Write a minimal `system/controlDict`, `fvSchemes` and `fvSolution` where the case has
/// none, so that OpenFOAM's tools (checkMesh, foamToVTK) can open it. Returns the files
/// written.
pub fn ensure_control_dict(case: &Path) -> Result<Vec<String>, AppError> {
    const FILES: [(&str, &str); 3] = [
        ("controlDict", "application     granfoam;\nstartFrom       latestTime;\nstartTime       0;\nstopAt          endTime;\nendTime         1;\ndeltaT          1;\nwriteControl    timeStep;\nwriteInterval   1;\nwriteFormat     ascii;\nwritePrecision  12;\ntimePrecision   6;\n"),
        ("fvSchemes", "ddtSchemes { default Euler; }\ngradSchemes { default Gauss linear; }\ndivSchemes { default none; }\nlaplacianSchemes { default Gauss linear corrected; }\ninterpolationSchemes { default linear; }\nsnGradSchemes { default corrected; }\n"),
        ("fvSolution", "solvers { }\n"),
    ];
    let mut written = vec![];
    for (name, text) in FILES {
        let p = case.join("system").join(name);
        if crate::io::foam::file::resolve(&p).exists() {
            continue;
        }
        let f = crate::io::foam::parse_str(text, name)?;
        let h = crate::io::foam::Header {
            class: "dictionary".into(),
            object: name.into(),
            location: Some("system".into()),
            ..Default::default()
        };
        crate::io::foam::write_file(&p, &h, &f.dict, &[])?;
        written.push(format!("system/{name}"));
    }
    Ok(written)
}
