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
