//! Face fields (`surfaceScalarField`, e.g. the flux `phi`): one value per face, internal
//! faces in `internalField`, patch faces in `boundaryField` as `calculated` values (empty
//! patches get `type empty`), as OpenFOAM writes them.

use crate::fields::vol_field::{field_items, parse_field_values};
use crate::io::foam::{
    file_bytes, read_file, write_atomic, Dict, EntryValue, FoamError, Format, Header, Item,
};
use crate::mesh::PolyMesh;
use std::path::Path;

/// Write `values` (all faces) as a surfaceScalarField.
pub fn write_surface_scalar(
    dir: &Path,
    name: &str,
    values: &[f64],
    dims: Item,
    mesh: &PolyMesh,
    format: Format,
    time: &str,
) -> Result<(), FoamError> {
    let ni = mesh.n_internal_faces();
    let mut d = Dict::new();
    d.set_stream("dimensions", vec![dims]);
    d.set_stream("internalField", field_items(&values[..ni]));
    let mut bf = Dict::new();
    for p in &mesh.patches {
        let mut pd = Dict::new();
        if p.patch_type == "empty" {
            pd.set_stream("type", vec![Item::Word("empty".into())]);
            pd.set_stream(
                "value",
                vec![
                    Item::Word("nonuniform".into()),
                    Item::Word("List<scalar>".into()),
                    Item::List(crate::io::foam::List::Scalars(vec![])),
                ],
            );
        } else {
            pd.set_stream("type", vec![Item::Word("calculated".into())]);
            pd.set_stream("value", field_items(&values[p.range()]));
        }
        bf.set(&p.name, EntryValue::Dict(pd));
    }
    d.set("boundaryField", EntryValue::Dict(bf));
    let h = Header {
        format,
        class: "surfaceScalarField".into(),
        object: name.into(),
        location: Some(time.into()),
        note: None,
    };
    write_atomic(&dir.join(name), &file_bytes(&h, &d, &[]), false)
}

/// Read a surfaceScalarField written by OpenFOAM or granfoam (all faces).
pub fn read_surface_scalar(dir: &Path, name: &str, mesh: &PolyMesh) -> Result<Vec<f64>, FoamError> {
    let f = read_file(&dir.join(name))?;
    if f.header.class != "surfaceScalarField" {
        return Err(FoamError::content(
            f.path.display().to_string(),
            format!(
                "class is '{}', a surfaceScalarField was expected",
                f.header.class
            ),
        ));
    }
    let d = &f.dict;
    let items = d.stream("internalField").ok_or_else(|| {
        FoamError::content(f.path.display().to_string(), "missing 'internalField'")
    })?;
    let mut v = parse_field_values::<f64>(
        items,
        mesh.n_internal_faces(),
        &d.location("internalField"),
        "internalField",
    )?;
    v.resize(mesh.n_faces(), 0.0);
    let bf = d.req_dict("boundaryField")?;
    for p in &mesh.patches {
        if p.patch_type == "empty" || p.size == 0 {
            continue;
        }
        if let Some(e) = bf.sub_dict(&p.name) {
            if let Some(items) = e.stream("value") {
                let vals = parse_field_values::<f64>(
                    items,
                    p.size,
                    &e.location("value"),
                    &format!("patch '{}' value", p.name),
                )?;
                v[p.range()].copy_from_slice(&vals);
            }
        }
    }
    Ok(v)
}

/// The name of the time-directory file that keeps the interface sub-faces' values of the
/// face fields written on a stitched mesh (see [`write_sub_faces`]).
pub const SUB_FACES_FILE: &str = "interfaceSubFaces";

/// Write the sub-faces' values of face fields of a stitched mesh (`fields`: name and one
/// value per sub-face, in the stitching's order) as the dictionary `interfaceSubFaces` of time
/// directory `dir` (`nSubFaces N; <name> nonuniform List<scalar> N (...); ...`). The fields'
/// own files hold the base faces, where an interface face has the sum of its sub-faces'
/// values, as OpenFOAM's AMI patches would; the sub-faces themselves cannot be recovered from
/// those sums, so a restart takes them from here (the same angle gives the same sub-faces).
pub fn write_sub_faces(
    dir: &Path,
    time: &str,
    fields: &[(String, Vec<f64>)],
    format: Format,
) -> Result<(), FoamError> {
    let n = fields.first().map_or(0, |(_, v)| v.len());
    let mut d = Dict::new();
    d.set_stream("nSubFaces", vec![Item::Label(n as i64)]);
    for (name, v) in fields {
        d.set_stream(name, field_items(v));
    }
    let h = Header {
        format,
        class: "dictionary".into(),
        object: SUB_FACES_FILE.into(),
        location: Some(time.into()),
        note: None,
    };
    write_atomic(&dir.join(SUB_FACES_FILE), &file_bytes(&h, &d, &[]), false)
}

/// The sub-face values `write_sub_faces` wrote in `dir`, if the file is there and was written
/// for `n` sub-faces: (name, values) of each field.
pub fn read_sub_faces(dir: &Path, n: usize) -> Result<Vec<(String, Vec<f64>)>, FoamError> {
    let p = dir.join(SUB_FACES_FILE);
    if !crate::io::foam::file::resolve(&p).exists() {
        return Ok(vec![]);
    }
    let f = read_file(&p)?;
    let d = &f.dict;
    if d.label("nSubFaces") != Some(n as i64) {
        return Ok(vec![]);
    }
    let mut out = vec![];
    for key in d.keys() {
        if key == "nSubFaces" {
            continue;
        }
        if let Some(items) = d.stream(key) {
            let v = parse_field_values::<f64>(items, n, &d.location(key), key)?;
            out.push((key.to_string(), v));
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sub_faces_round_trip() {
        let dir = std::env::temp_dir().join(format!("granfoam-subfaces-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let fields = vec![
            ("phi.air".to_string(), vec![1.5e-9, -2.25e-7, 3.0]),
            ("dps.particles".to_string(), vec![0.0, 1.0 / 3.0, 7.0e-12]),
        ];
        for fmt in [Format::Ascii, Format::Binary] {
            write_sub_faces(&dir, "1.5", &fields, fmt).unwrap();
            assert_eq!(read_sub_faces(&dir, 3).unwrap(), fields);
            // written for another stitching: not used
            assert!(read_sub_faces(&dir, 4).unwrap().is_empty());
        }
        std::fs::remove_file(dir.join(SUB_FACES_FILE)).unwrap();
        assert!(read_sub_faces(&dir, 3).unwrap().is_empty());
        let _ = std::fs::remove_dir_all(&dir);
    }
}
