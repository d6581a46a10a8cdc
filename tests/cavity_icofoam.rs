//! The icoFoam cavity tutorial (foam-cases/cavity, unmodified) run by granfoam: at t = 0.5 s
//! U and p agree with icoFoam's own run to 1e-3 of max|U| and of the p range. Golden data in
//! tests/reference/golden/cavity-icoFoam (regenerate: tests/reference/icofoam-cavity.sh);
//! where OpenFOAM is installed the comparison is also made against a live icoFoam run.

mod common;
use common::{copy_dir, repo};

use granfoam::mesh::read_poly_mesh_dir;
use std::path::Path;
use std::process::Command;
use std::sync::atomic::AtomicBool;
use std::sync::Arc;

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
    common::compare_u_p(
        &mesh,
        &case.join("0.5"),
        &repo().join("tests/reference/golden/cavity-icoFoam/0.5"),
        "cavity vs icoFoam (golden)",
        1e-3,
        0.0,
    );
    if Path::new("/usr/bin/icoFoam").exists() {
        let out = case.join("live-icoFoam");
        let st = Command::new("bash")
            .arg(repo().join("tests/reference/icofoam-cavity.sh"))
            .arg(&out)
            .status()
            .unwrap();
        assert!(st.success());
        common::compare_u_p(
            &mesh,
            &case.join("0.5"),
            &out.join("0.5"),
            "cavity vs icoFoam (live icoFoam run)",
            1e-3,
            0.0,
        );
    } else {
        eprintln!("SKIP live comparison: icoFoam not installed");
    }
    let _ = std::fs::remove_dir_all(&case);
}
