//! `granfoam set-fields` (OpenFOAM's setFields) on the MD2 drum of foam-cases/drum-md2: the
//! box below the chord at y = −0.028546 m fills 35 % of the drum's volume (to the staircase
//! of whole cells), the other cells keep the default, the boundary conditions survive, and
//! bad dictionaries get errors naming the file and listing the valid names.

mod common;

use granfoam::app::set_fields::set_fields;
use granfoam::fields::read_vol_field;
use granfoam::mesh::{read_poly_mesh, write_poly_mesh, Geometry};
use granfoam::meshgen::drum::{drum_mesh, DrumParams};
use std::path::PathBuf;

fn case(tag: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("granfoam-setfields-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let src = common::repo().join("foam-cases/drum-numerical");
    for d in ["system", "constant", "0"] {
        common::copy_dir(&src.join(d), &dir.join(d));
    }
    std::fs::copy(
        common::repo().join("foam-cases/drum-md2/system/setFieldsDict"),
        dir.join("system/setFieldsDict"),
    )
    .unwrap();
    let mesh = drum_mesh(&DrumParams::conformal()).unwrap();
    write_poly_mesh(&dir, &mesh, granfoam::io::foam::Format::Ascii).unwrap();
    dir
}

#[test]
fn md2_fill_is_35_percent_of_the_drum() {
    let dir = case("md2");
    assert_eq!(set_fields(&dir, None).unwrap(), 0);
    let mesh = read_poly_mesh(&dir).unwrap();
    let geo = Geometry::new(&mesh);
    let a = read_vol_field::<f64>(&dir.join("0"), "alpha.particles", &mesh).unwrap();
    let (mut filled, mut total) = (0.0, 0.0);
    for c in 0..mesh.n_cells {
        let v = geo.cell_volumes[c];
        total += v;
        let below = geo.cell_centres[c].y <= -0.028546;
        assert_eq!(a.internal[c], if below { 0.6 } else { 0.0 }, "cell {c}");
        if below {
            filled += v;
        }
    }
    let f = filled / total;
    println!("filled volume fraction {f}");
    assert!((f - 0.35).abs() < 0.01, "fill {f}");
    // the wall condition is still there
    let text = std::fs::read_to_string(dir.join("0/alpha.particles")).unwrap();
    assert!(text.contains("zeroGradient"), "{text}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bad_set_fields_dict() {
    let dir = case("bad");
    let f = dir.join("system/setFieldsDict");
    let good = std::fs::read_to_string(&f).unwrap();
    std::fs::write(&f, good.replace("boxToCell", "rotatedBoxToCell")).unwrap();
    let e = set_fields(&dir, None).unwrap_err().to_string();
    assert!(
        e.contains("setFieldsDict")
            && e.contains("rotatedBoxToCell")
            && e.contains("boxToCell, cylinderToCell, sphereToCell"),
        "{e}"
    );
    std::fs::write(
        &f,
        good.replace(
            "volScalarFieldValue alpha.particles 0.6",
            "volScalarFieldValue alpha.nothing 0.6",
        ),
    )
    .unwrap();
    let e = set_fields(&dir, None).unwrap_err().to_string();
    assert!(e.contains("alpha.nothing"), "{e}");
    std::fs::write(
        &f,
        good.replace(
            "volScalarFieldValue alpha.particles 0\n",
            "volTensorFieldValue alpha.particles 0\n",
        ),
    )
    .unwrap();
    let e = set_fields(&dir, None).unwrap_err().to_string();
    assert!(
        e.contains("volTensorFieldValue") && e.contains("volScalarFieldValue, volVectorFieldValue"),
        "{e}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
