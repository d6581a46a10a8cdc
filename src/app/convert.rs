//! `granfoam convert --format ascii|binary`: rewrite the mesh and every field file of every
//! time directory in the given format (what OpenFOAM's foamFormatConvert does).

use super::AppError;
use crate::case::list_times;
use crate::io::foam::file::{parse_bytes, read_bytes};
use crate::io::foam::{file_bytes, write_atomic, Format, ParseOptions};
use crate::mesh::{read_poly_mesh, write_poly_mesh};
use std::path::Path;

/// Convert the case in place.
pub fn convert(case: &Path, format: Format) -> Result<i32, AppError> {
    let mesh = read_poly_mesh(case)?;
    write_poly_mesh(case, &mesh, format)?;
    let mut n = 0;
    for t in list_times(case) {
        let dir = case.join(&t.name);
        let mut entries: Vec<_> = std::fs::read_dir(&dir)
            .into_iter()
            .flatten()
            .flatten()
            .map(|e| e.path())
            .collect();
        entries.sort();
        for p in entries {
            if !p.is_file()
                || p.file_name()
                    .is_none_or(|n| n.to_string_lossy().starts_with('.'))
            {
                continue;
            }
            let bytes = read_bytes(&p)?;
            if !bytes.windows(8).take(4096).any(|w| w == b"FoamFile") {
                continue;
            }
            let mut f = parse_bytes(&bytes, &p, &ParseOptions::default())?;
            if !f.header.class.ends_with("Field") {
                continue;
            }
            f.header.format = format;
            let gz = p.extension().is_some_and(|e| e == "gz");
            let plain = if gz { p.with_extension("") } else { p.clone() };
            write_atomic(&plain, &file_bytes(&f.header, &f.dict, &f.body), gz)?;
            n += 1;
        }
    }
    println!(
        "converted mesh and {n} field files to {}",
        if format == Format::Binary {
            "binary"
        } else {
            "ascii"
        }
    );
    Ok(0)
}
