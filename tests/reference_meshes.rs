//! granfoam's polyMesh reader and geometry against OpenFOAM 1912's checkMesh and
//! writeCellVolumes on the reference meshes of tests/reference (golden data committed;
//! regenerate with tests/reference/generate.sh).
//!
//! * committed ASCII meshes (cavity, polyDual, distorted3d): counts identical to checkMesh,
//!   each cell volume and the total volume to 1e-12 relative, non-orthogonality and
//!   skewness to 1e-9;
//! * where OpenFOAM is installed, the meshes are regenerated (including drumOgrid) and read
//!   again in ASCII, binary (foamFormatConvert) and gzip form.

use granfoam::mesh::check::check;
use granfoam::mesh::{read_poly_mesh_dir, Geometry, PolyMesh};
use serde_json::Value;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/reference")
}

fn golden(case: &str) -> Value {
    let p = root().join("golden").join(case).join("checkmesh.json");
    serde_json::from_str(&std::fs::read_to_string(&p).unwrap()).unwrap()
}

fn golden_volumes(case: &str) -> Vec<f64> {
    let f = granfoam::io::foam::read_file(&root().join("golden").join(case).join("V")).unwrap();
    let s = f.dict.stream("internalField").unwrap();
    match s.iter().find_map(|i| i.as_list()).unwrap() {
        granfoam::io::foam::List::Scalars(v) => v.clone(),
        other => panic!("unexpected V list {other:?}"),
    }
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(1e-300)
}

fn compare(case: &str, mesh: &PolyMesh, what: &str) {
    let g = golden(case);
    let geo = Geometry::new(mesh);
    let r = check(mesh, &geo);
    let st = &g["mesh_stats"];
    assert_eq!(
        r.points as u64,
        st["points"].as_u64().unwrap(),
        "{case} {what} points"
    );
    assert_eq!(
        r.faces as u64,
        st["faces"].as_u64().unwrap(),
        "{case} {what} faces"
    );
    assert_eq!(
        r.internal_faces as u64,
        st["internal_faces"].as_u64().unwrap(),
        "{case} {what}"
    );
    assert_eq!(
        r.cells as u64,
        st["cells"].as_u64().unwrap(),
        "{case} {what} cells"
    );
    assert_eq!(
        r.patches.len() as u64,
        st["boundary_patches"].as_u64().unwrap()
    );
    let ct = &g["cell_types"];
    assert_eq!(
        r.cell_types.hexahedra as u64,
        ct["hexahedra"].as_u64().unwrap(),
        "{case} hex"
    );
    assert_eq!(
        r.cell_types.polyhedra as u64,
        ct["polyhedra"].as_u64().unwrap(),
        "{case} poly"
    );
    assert_eq!(
        r.cell_types.prisms as u64,
        ct["prisms"].as_u64().unwrap(),
        "{case} prisms"
    );
    assert_eq!(
        r.cell_types.tetrahedra as u64,
        ct["tetrahedra"].as_u64().unwrap()
    );
    for (p, gp) in r.patches.iter().zip(g["patches"].as_array().unwrap()) {
        assert_eq!(p.0, gp["name"].as_str().unwrap());
        assert_eq!(
            p.2 as u64,
            gp["faces"].as_u64().unwrap(),
            "{case} patch {}",
            p.0
        );
    }
    let geo_g = &g["geometry"];
    let tv = geo_g["total_volume"].as_f64().unwrap();
    assert!(
        rel(r.total_volume, tv) < 1e-12,
        "{case} {what} total volume {} vs {tv}",
        r.total_volume
    );
    let v = golden_volumes(case);
    assert_eq!(v.len(), geo.cell_volumes.len());
    let worst = v
        .iter()
        .zip(&geo.cell_volumes)
        .map(|(a, b)| rel(*b, *a))
        .fold(0.0, f64::max);
    assert!(
        worst < 1e-12,
        "{case} {what}: worst cell volume relative difference {worst:e}"
    );
    let no = geo_g["max_non_orthogonality"].as_f64().unwrap();
    assert!(
        (r.max_non_orthogonality - no).abs() < 1e-9,
        "{case} non-orth {} vs {no}",
        r.max_non_orthogonality
    );
    let avg = geo_g["average_non_orthogonality"].as_f64().unwrap();
    assert!(
        (r.average_non_orthogonality - avg).abs() < 1e-9,
        "{case} avg non-orth {} vs {avg}",
        r.average_non_orthogonality
    );
    let sk = geo_g["max_skewness"].as_f64().unwrap();
    assert!(
        (r.max_skewness - sk).abs() < 1e-9 * sk.max(1.0),
        "{case} skewness {} vs {sk}",
        r.max_skewness
    );
    let ar = geo_g["max_aspect_ratio"].as_f64().unwrap();
    assert!(
        rel(r.max_aspect_ratio, ar) < 1e-9,
        "{case} aspect ratio {} vs {ar}",
        r.max_aspect_ratio
    );
    let fa = geo_g["min_face_area"].as_f64().unwrap();
    assert!(rel(r.min_face_area, fa) < 1e-9, "{case} min face area");
    assert_eq!(
        r.ok(),
        g["mesh_ok"].as_bool().unwrap(),
        "{case} mesh ok: {:?}",
        r.failed
    );
}

#[test]
fn committed_ascii_meshes_match_checkmesh() {
    for case in ["cavity", "polyDual", "distorted3d"] {
        let mesh = read_poly_mesh_dir(&root().join("golden").join(case).join("polyMesh")).unwrap();
        compare(case, &mesh, "committed ascii");
    }
}

#[test]
fn zones_are_read() {
    let mesh = read_poly_mesh_dir(&root().join("golden/distorted3d/polyMesh")).unwrap();
    let g = golden("distorted3d");
    let gz = g["cell_zones"].as_array().unwrap();
    assert_eq!(mesh.cell_zones.len(), gz.len());
    for (z, gz) in mesh.cell_zones.iter().zip(gz) {
        assert_eq!(z.name, gz["name"].as_str().unwrap());
        assert_eq!(z.labels.len() as u64, gz["cells"].as_u64().unwrap());
    }
    assert_eq!(mesh.face_zones.len(), 1);
    assert_eq!(
        mesh.face_zones[0].flip_map.len(),
        mesh.face_zones[0].labels.len()
    );
    let inlet = &mesh.patches[mesh.patch_index("inlet").unwrap()];
    assert_eq!(inlet.groups(), vec!["inflow".to_string()]);
}

/// Regenerate the meshes with OpenFOAM (once per test binary). None when not installed.
fn generated() -> Option<&'static PathBuf> {
    static OUT: OnceLock<Option<PathBuf>> = OnceLock::new();
    OUT.get_or_init(|| {
        if !Path::new("/usr/bin/blockMesh").exists() {
            eprintln!("SKIP: OpenFOAM not installed (scripts/install-openfoam.sh)");
            return None;
        }
        let st = std::process::Command::new("bash")
            .arg(root().join("generate.sh"))
            .arg("--no-golden")
            .status()
            .ok()?;
        assert!(st.success(), "generate.sh failed");
        Some(root().join("out"))
    })
    .as_ref()
}

#[test]
fn openfoam_generated_ascii_binary_gzip() {
    let Some(out) = generated() else { return };
    for case in ["cavity", "drumOgrid", "polyDual", "distorted3d"] {
        for form in ["ascii", "binary", "ascii-gz"] {
            let dir = out.join(case).join(form).join("constant/polyMesh");
            let mesh = read_poly_mesh_dir(&dir).unwrap_or_else(|e| panic!("{case} {form}: {e}"));
            compare(case, &mesh, form);
        }
    }
}
