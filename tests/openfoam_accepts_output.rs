//! Meshes and fields written by granfoam are accepted by OpenFOAM 1912's own tools
//! (checkMesh, foamToVTK, foamDictionary) with the same counts; the drum mesh generator's
//! output passes checkMesh. Skipped (with a message) when OpenFOAM is not installed; CI
//! installs it.

use granfoam::fields::{read_vol_field, write_vol_field, VolField};
use granfoam::io::foam::Format;
use granfoam::mesh::{read_poly_mesh_dir, write_poly_mesh, PolyMesh, Vec3};
use std::path::{Path, PathBuf};
use std::process::Command;

fn have_openfoam() -> bool {
    let ok = Path::new("/usr/bin/checkMesh").exists() && Path::new("/usr/bin/foamToVTK").exists();
    if !ok {
        eprintln!("SKIP: OpenFOAM not installed (scripts/install-openfoam.sh)");
    }
    ok
}

fn foam(tool: &str, case: &Path, args: &[&str]) -> (bool, String) {
    let out = Command::new(tool)
        .args(args)
        .current_dir(case)
        .env_clear()
        .env("PATH", "/usr/bin:/bin")
        .env("HOME", std::env::var("HOME").unwrap_or("/root".into()))
        .env("WM_PROJECT_DIR", "/usr/share/openfoam")
        .output()
        .expect("run OpenFOAM tool");
    let text =
        String::from_utf8_lossy(&out.stdout).to_string() + &String::from_utf8_lossy(&out.stderr);
    (out.status.success() && !text.contains("FOAM FATAL"), text)
}

fn figure(log: &str, key: &str) -> Option<usize> {
    log.lines()
        .find(|l| l.trim_start().starts_with(key))
        .and_then(|l| l.split(':').nth(1))
        .and_then(|v| v.trim().parse().ok())
}

fn tmp_case(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("gf-ofcheck-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(d.join("system")).unwrap();
    let src = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/reference/cases/cavity/system");
    for f in ["controlDict", "fvSchemes", "fvSolution"] {
        std::fs::copy(src.join(f), d.join("system").join(f)).unwrap();
    }
    d
}

fn assert_checkmesh_counts(case: &Path, mesh: &PolyMesh) -> String {
    let (ok, log) = foam("checkMesh", case, &[]);
    assert!(ok, "checkMesh failed on {}:\n{log}", case.display());
    assert!(
        log.contains("Mesh OK."),
        "checkMesh did not say Mesh OK:\n{log}"
    );
    assert_eq!(figure(&log, "cells:"), Some(mesh.n_cells), "{log}");
    assert_eq!(figure(&log, "faces:"), Some(mesh.n_faces()));
    assert_eq!(
        figure(&log, "internal faces:"),
        Some(mesh.n_internal_faces())
    );
    assert_eq!(figure(&log, "points:"), Some(mesh.n_points()));
    log
}

#[test]
fn written_meshes_and_fields_are_read_by_openfoam() {
    if !have_openfoam() {
        return;
    }
    let golden = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/reference/golden");
    for case_name in ["cavity", "polyDual", "distorted3d"] {
        let mesh = read_poly_mesh_dir(&golden.join(case_name).join("polyMesh")).unwrap();
        for format in [Format::Ascii, Format::Binary] {
            let case = tmp_case(&format!("{case_name}-{format:?}"));
            write_poly_mesh(&case, &mesh, format).unwrap();
            // a granfoam-written mesh reads back identically
            let back = read_poly_mesh_dir(&case.join("constant/polyMesh")).unwrap();
            assert!(
                back == mesh,
                "{case_name} {format:?}: mesh read back differs from the one written"
            );
            assert_checkmesh_counts(&case, &mesh);
            // fields: a uniform and a non-uniform scalar and vector field
            let mut p = VolField::<f64>::uniform("p", &mesh, 0.0, "zeroGradient");
            p.internal = (0..mesh.n_cells).map(|i| i as f64 * 0.25 - 3.0).collect();
            let mut u =
                VolField::<Vec3>::uniform("U", &mesh, Vec3::new(1.0, 0.0, 0.0), "fixedValue");
            u.internal[0] = Vec3::new(0.5, -0.25, 1e-300);
            let dir = case.join("0");
            std::fs::create_dir_all(&dir).unwrap();
            write_vol_field(&dir, &p, format, "0").unwrap();
            write_vol_field(&dir, &u, format, "0").unwrap();
            assert!(
                read_vol_field::<f64>(&dir, "p", &mesh).unwrap() == p,
                "p round trip"
            );
            assert!(
                read_vol_field::<Vec3>(&dir, "U", &mesh).unwrap() == u,
                "U round trip"
            );
            let (ok, log) = foam("foamToVTK", &case, &["-time", "0"]);
            assert!(ok, "foamToVTK failed on {case_name} {format:?}:\n{log}");
            assert!(
                log.contains("volScalar    : p")
                    && log.contains("volVector    : U")
                    && log.contains("internal.vtu"),
                "{log}"
            );
            // foamToVTK's own file has the mesh's cell and point counts
            let vtu = log
                .lines()
                .find_map(|l| l.trim().strip_prefix("Internal  : "))
                .map(|p| case.join(p.trim_matches('"')))
                .expect("foamToVTK names its internal.vtu");
            let text = String::from_utf8_lossy(&std::fs::read(&vtu).unwrap()).to_string();
            let attr = |k: &str| -> usize {
                let i = text
                    .find(&format!("{k}='"))
                    .unwrap_or_else(|| panic!("{k} in {}", vtu.display()))
                    + k.len()
                    + 2;
                text[i..].split('\'').next().unwrap().parse().unwrap()
            };
            assert_eq!(
                attr("NumberOfCells"),
                mesh.n_cells,
                "foamToVTK cells, {case_name} {format:?}"
            );
            assert_eq!(
                attr("NumberOfPoints"),
                mesh.n_points(),
                "foamToVTK points, {case_name} {format:?}"
            );
            if format == Format::Ascii {
                // foamDictionary reads files generically and cannot read binary lists
                let (ok, log) = foam(
                    "foamDictionary",
                    &case,
                    &["-entry", "boundaryField", "-keywords", "0/U"],
                );
                assert!(ok, "{log}");
            }
            let _ = std::fs::remove_dir_all(&case);
        }
    }
}

#[test]
fn drum_meshes_pass_checkmesh() {
    if !have_openfoam() {
        return;
    }
    let exe = env!("CARGO_BIN_EXE_granfoam");
    for (name, args) in [
        ("rotor-stator", vec![]),
        ("conformal", vec!["--conformal"]),
        ("3d", vec!["--layers", "4", "--length", "0.04"]),
    ] {
        let case = std::env::temp_dir().join(format!("gf-drum-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&case);
        let st = Command::new(exe)
            .args(["mesh", "drum", "-case"])
            .arg(&case)
            .args(&args)
            .output()
            .unwrap();
        assert!(
            st.status.success(),
            "{}",
            String::from_utf8_lossy(&st.stderr)
        );
        let mesh = read_poly_mesh_dir(&case.join("constant/polyMesh")).unwrap();
        let log = assert_checkmesh_counts(&case, &mesh);
        let rotor = mesh.cell_zone("rotor").unwrap().labels.len();
        let stator = mesh.cell_zone("stator").unwrap().labels.len();
        let layers = if name == "3d" { 4 } else { 1 };
        assert_eq!((rotor, stator), (1280 * layers, 3840 * layers), "{name}");
        if name == "conformal" {
            assert!(!log.contains("AMI1"));
        } else {
            assert!(
                log.contains("AMI1") && log.contains("AMI2"),
                "non-conformal pair reported:\n{log}"
            );
        }
        let _ = std::fs::remove_dir_all(&case);
    }
}

#[test]
fn convert_to_binary_and_back() {
    let golden = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/reference/golden");
    let mesh = read_poly_mesh_dir(&golden.join("distorted3d/polyMesh")).unwrap();
    let case = tmp_case("convert");
    write_poly_mesh(&case, &mesh, Format::Ascii).unwrap();
    let mut t = VolField::<f64>::uniform("T", &mesh, 300.0, "fixedValue");
    t.internal = (0..mesh.n_cells)
        .map(|i| 300.0 + (i as f64).sqrt())
        .collect();
    let mut u = VolField::<Vec3>::uniform("U", &mesh, Vec3::zeros(), "noSlip");
    u.internal = (0..mesh.n_cells)
        .map(|i| Vec3::new(i as f64, -0.1, 1.0 / (1.0 + i as f64)))
        .collect();
    for name in ["0", "0.5"] {
        let dir = case.join(name);
        std::fs::create_dir_all(&dir).unwrap();
        write_vol_field(&dir, &t, Format::Ascii, name).unwrap();
        write_vol_field(&dir, &u, Format::Ascii, name).unwrap();
    }
    let exe = env!("CARGO_BIN_EXE_granfoam");
    for fmt in ["binary", "ascii"] {
        let out = Command::new(exe)
            .args(["convert", "--format", fmt, "-case"])
            .arg(&case)
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let is_bin = granfoam::io::foam::read_file(&case.join("0.5/U"))
            .unwrap()
            .header
            .format
            == Format::Binary;
        assert_eq!(
            is_bin,
            fmt == "binary",
            "0.5/U format after convert --format {fmt}"
        );
        let back = read_poly_mesh_dir(&case.join("constant/polyMesh")).unwrap();
        assert!(back == mesh, "mesh changed by convert --format {fmt}");
        for name in ["0", "0.5"] {
            assert!(
                read_vol_field::<f64>(&case.join(name), "T", &mesh).unwrap() == t,
                "T after {fmt}"
            );
            assert!(
                read_vol_field::<Vec3>(&case.join(name), "U", &mesh).unwrap() == u,
                "U after {fmt}"
            );
        }
        if have_openfoam() {
            assert_checkmesh_counts(&case, &mesh);
            let (ok, log) = foam("foamToVTK", &case, &["-latestTime"]);
            assert!(
                ok && log.contains("volVector    : U"),
                "foamToVTK after convert {fmt}:\n{log}"
            );
        }
    }
    let _ = std::fs::remove_dir_all(&case);
}

/// `granfoam mesh annulus` (both forms) and `granfoam mesh merge` of two separate rings give
/// meshes checkMesh accepts, with the cyclicAMI pair reported.
#[test]
fn annulus_and_merged_meshes_pass_checkmesh() {
    let dir = std::env::temp_dir().join(format!("granfoam-merge-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let g = env!("CARGO_BIN_EXE_granfoam");
    let run = |args: &[&str]| {
        let o = Command::new(g)
            .args(args)
            .current_dir(&dir)
            .output()
            .unwrap();
        assert!(
            o.status.success(),
            "{args:?}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
    };
    run(&[
        "mesh",
        "annulus",
        "-case",
        "ami",
        "--tangential",
        "40,29",
        "--radial",
        "3,3",
    ]);
    run(&[
        "mesh",
        "annulus",
        "-case",
        "rot",
        "--r-inner",
        "0.5",
        "--r-join",
        "0.6",
        "--r-outer",
        "0.75",
        "--tangential",
        "40,40",
        "--radial",
        "2,2",
        "--conformal",
    ]);
    run(&[
        "mesh",
        "annulus",
        "-case",
        "sta",
        "--r-inner",
        "0.75",
        "--r-join",
        "0.9",
        "--r-outer",
        "1",
        "--tangential",
        "29,29",
        "--radial",
        "2,2",
        "--conformal",
    ]);
    run(&[
        "mesh",
        "merge",
        "-case",
        "merged",
        "--rotor",
        "rot",
        "--stator",
        "sta",
        "--rotor-patch",
        "outer",
        "--stator-patch",
        "inner",
    ]);
    let m = granfoam::mesh::read_poly_mesh(&dir.join("merged")).unwrap();
    assert_eq!(m.n_cells, 160 + 116);
    assert_eq!(m.cell_zone("rotor").unwrap().labels.len(), 160);
    // a bad patch name is a clear error
    let o = Command::new(g)
        .args([
            "mesh",
            "merge",
            "-case",
            "bad",
            "--rotor",
            "rot",
            "--stator",
            "sta",
            "--rotor-patch",
            "nope",
            "--stator-patch",
            "inner",
        ])
        .current_dir(&dir)
        .output()
        .unwrap();
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success() && e.contains("no patch 'nope'"), "{e}");
    if have_openfoam() {
        for case in ["ami", "merged"] {
            let (ok, log) = foam("checkMesh", &dir.join(case), &[]);
            assert!(ok && log.contains("Mesh OK."), "{case}: {log}");
            assert!(
                log.contains("AMI1") && log.contains("AMI2"),
                "{case}: {log}"
            );
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}
