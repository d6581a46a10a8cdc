//! pimpleFoam's laminar/planarPoiseuille tutorial with the Stokes (Newtonian) laminar model,
//! prepared as its Allrun does (foam-cases/planarPoiseuille/prepare.sh, test-mode endTime 2):
//! granfoam's U and p at t = 2 agree with pimpleFoam's own run to 1e-3 of max|U| and of the
//! p range. Exercises PIMPLE (15 outer, 3 correctors, no momentum predictor), backward ddt,
//! linearUpwind, cyclic and symmetryPlane patches, an fvOptions momentum source and GAMG.
//! Golden data: tests/reference/golden/planarPoiseuille-pimpleFoam (regenerate:
//! tests/reference/pimplefoam-poiseuille.sh); a live comparison runs where OpenFOAM is installed.

use granfoam::fields::read_vol_field;
use granfoam::mesh::{read_poly_mesh_dir, PolyMesh, Vec3};
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::atomic::AtomicBool;
use std::sync::Arc;

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn copy_dir(src: &Path, dst: &Path) {
    std::fs::create_dir_all(dst).unwrap();
    for e in std::fs::read_dir(src).unwrap().flatten() {
        let p = e.path();
        if p.is_dir() {
            copy_dir(&p, &dst.join(e.file_name()));
        } else {
            std::fs::copy(&p, dst.join(e.file_name())).unwrap();
        }
    }
}

fn compare(mesh: &PolyMesh, ours: &Path, theirs: &Path, what: &str) {
    let u = read_vol_field::<Vec3>(ours, "U", mesh).unwrap();
    let p = read_vol_field::<f64>(ours, "p", mesh).unwrap();
    let ur = read_vol_field::<Vec3>(theirs, "U", mesh).unwrap();
    let pr = read_vol_field::<f64>(theirs, "p", mesh).unwrap();
    let umax = ur.internal.iter().map(|v| v.norm()).fold(0.0, f64::max);
    let du = u
        .internal
        .iter()
        .zip(&ur.internal)
        .map(|(a, b)| (a - b).norm())
        .fold(0.0, f64::max);
    let (pmin, pmax) = pr
        .internal
        .iter()
        .fold((f64::MAX, f64::MIN), |(a, b), &x| (a.min(x), b.max(x)));
    let dp = p
        .internal
        .iter()
        .zip(&pr.internal)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    let prange = (pmax - pmin).max(1e-12 * umax * umax);
    eprintln!(
        "planarPoiseuille vs pimpleFoam ({what}): max|U| = {umax:.6}, max|dU| / max|U| = {:.3e}, max|dp| = {dp:.3e} (p range {:.3e})",
        du / umax,
        pmax - pmin
    );
    assert!(
        du <= 1e-3 * umax,
        "U differs from pimpleFoam ({what}): {du:e} > 1e-3 * {umax}"
    );
    assert!(
        dp <= 1e-3 * prange.max(1e-9),
        "p differs from pimpleFoam ({what}): {dp:e} vs range {prange:e}"
    );
}

#[test]
fn planar_poiseuille_stokes_matches_pimplefoam() {
    let golden = repo().join("tests/reference/golden/planarPoiseuille-pimpleFoam");
    let case = std::env::temp_dir().join(format!("gf-poiseuille-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&case);
    copy_dir(&repo().join("foam-cases/planarPoiseuille"), &case);
    let st = Command::new("bash")
        .arg(case.join("prepare.sh"))
        .arg(&case)
        .args(["2", "Stokes"])
        .status()
        .unwrap();
    assert!(st.success());
    copy_dir(&golden.join("polyMesh"), &case.join("constant/polyMesh"));
    let t = granfoam::solver::run::run(&case, true, Arc::new(AtomicBool::new(false))).unwrap();
    assert!((t - 2.0).abs() < 1e-9, "ended at {t}");
    let mesh = read_poly_mesh_dir(&case.join("constant/polyMesh")).unwrap();
    compare(&mesh, &case.join("2"), &golden.join("2"), "golden");
    if Path::new("/usr/bin/pimpleFoam").exists() {
        let out = case.join("live");
        let st = Command::new("bash")
            .arg(repo().join("tests/reference/pimplefoam-poiseuille.sh"))
            .arg(&out)
            .status()
            .unwrap();
        assert!(st.success());
        compare(
            &mesh,
            &case.join("2"),
            &out.join("2"),
            "live pimpleFoam run",
        );
    } else {
        eprintln!("SKIP live comparison: pimpleFoam not installed");
    }
    let _ = std::fs::remove_dir_all(&case);
}
