//! Helpers shared by the whole-case tests.
#![allow(dead_code)]

use granfoam::fields::read_vol_field;
use granfoam::mesh::{PolyMesh, Vec3};
use std::path::{Path, PathBuf};

/// The repository root.
pub fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Recursive copy.
pub fn copy_dir(src: &Path, dst: &Path) {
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

/// Compare U and p of two time directories: max|ΔU| ≤ tol·max|U_ref| and
/// max|Δp| ≤ tol·max(range(p_ref), p_floor). Prints the figures.
pub fn compare_u_p(
    mesh: &PolyMesh,
    ours: &Path,
    theirs: &Path,
    what: &str,
    tol: f64,
    p_floor: f64,
) {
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
    let prange = (pmax - pmin).max(p_floor);
    eprintln!(
        "{what}: max|U| = {umax:.6}, max|dU| / max|U| = {:.3e}, max|dp| = {dp:.3e}, p range {:.3e}",
        du / umax,
        pmax - pmin
    );
    assert!(
        du <= tol * umax,
        "U differs ({what}): {du:e} > {tol} * {umax}"
    );
    assert!(
        dp <= tol * prange,
        "p differs ({what}): {dp:e} > {tol} * {prange:e}"
    );
}
