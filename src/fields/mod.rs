//! Fields: cell-centred values with boundary conditions, and their file I/O.

pub mod bc;
pub mod geometric;
pub mod surface;
pub mod vol_field;

pub use geometric::GeoField;
pub use vol_field::{FieldValue, PatchField, SymmTensor, VolField};

use crate::io::foam::{read_file, write_atomic, FoamError, Format};
use crate::mesh::PolyMesh;
use std::path::Path;

/// Read field `name` from time directory `dir` for `mesh`.
pub fn read_vol_field<T: FieldValue>(
    dir: &Path,
    name: &str,
    mesh: &PolyMesh,
) -> Result<VolField<T>, FoamError> {
    let f = read_file(&dir.join(name))?;
    VolField::from_file(&f, mesh)
}

/// Write a field into time directory `dir` (atomically).
pub fn write_vol_field<T: FieldValue>(
    dir: &Path,
    field: &VolField<T>,
    format: Format,
    time_name: &str,
) -> Result<(), FoamError> {
    let bytes =
        crate::io::foam::file_bytes(&field.header(format, time_name), &field.to_dict(), &[]);
    write_atomic(&dir.join(&field.name), &bytes, false)
}
