//! The icoFoam cavity tutorial (foam-cases/cavity, unmodified) run by granfoam: at t = 0.5 s
//! U and p agree with icoFoam's own run to 1e-3 of max|U| and of the p range. Golden data in
//! tests/reference/golden/cavity-icoFoam (regenerate: tests/reference/icofoam-cavity.sh);
//! where OpenFOAM is installed the comparison is also made against a live icoFoam run.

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
    eprintln!(
        "cavity vs icoFoam ({what}): max|dU| / max|U| = {:.3e}, max|dp| / range(p) = {:.3e}",
        du / umax,
        dp / (pmax - pmin)
    );
    assert!(
        du <= 1e-3 * umax,
        "U differs from icoFoam ({what}): {du:e} > 1e-3 * {umax}"
    );
    assert!(
        dp <= 1e-3 * (pmax - pmin),
        "p differs from icoFoam ({what}): {dp:e} > 1e-3 * {}",
        pmax - pmin
    );
}

#[test]
fn cavity_matches_icofoam() {
    let case = std::env::temp_dir().join(format!("gf-cavity-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&case);
    copy_dir(&repo().join("foam-cases/cavity"), &case);
    copy_dir(
        &repo().join("tests/reference/golden/cavity/polyMesh"),
        &case.join("constant/polyMesh"),
    );
    let t = granfoam::solver::run::run(&case, true, Arc::new(AtomicBool::new(false))).unwrap();
    assert!((t - 0.5).abs() < 1e-9);
    let mesh = read_poly_mesh_dir(&case.join("constant/polyMesh")).unwrap();
    compare(
        &mesh,
        &case.join("0.5"),
        &repo().join("tests/reference/golden/cavity-icoFoam/0.5"),
        "golden",
    );
    if Path::new("/usr/bin/icoFoam").exists() {
        let out = case.join("live-icoFoam");
        let st = Command::new("bash")
            .arg(repo().join("tests/reference/icofoam-cavity.sh"))
            .arg(&out)
            .status()
            .unwrap();
        assert!(st.success());
        compare(
            &mesh,
            &case.join("0.5"),
            &out.join("0.5"),
            "live icoFoam run",
        );
    } else {
        eprintln!("SKIP live comparison: icoFoam not installed");
    }
    let _ = std::fs::remove_dir_all(&case);
}
