//! pimpleFoam's laminar/planarPoiseuille tutorial with the Stokes (Newtonian) laminar model,
//! prepared as its Allrun does (foam-cases/planarPoiseuille/prepare.sh, test-mode endTime 2):
//! granfoam's U and p at t = 2 agree with pimpleFoam's own run to 1e-3 of max|U| and of the
//! p range. Exercises PIMPLE (15 outer, 3 correctors, no momentum predictor), backward ddt,
//! linearUpwind, cyclic and symmetryPlane patches, an fvOptions momentum source and GAMG.
//! Golden data: tests/reference/golden/planarPoiseuille-pimpleFoam (regenerate:
//! tests/reference/pimplefoam-poiseuille.sh); a live comparison runs where OpenFOAM is installed.

mod common;
use common::{copy_dir, repo};

use granfoam::mesh::read_poly_mesh_dir;
use std::path::Path;
use std::process::Command;
use std::sync::atomic::AtomicBool;
use std::sync::Arc;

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
    common::compare_u_p(
        &mesh,
        &case.join("2"),
        &golden.join("2"),
        "planarPoiseuille vs pimpleFoam golden",
        1e-3,
        1e-9,
    );
    if Path::new("/usr/bin/pimpleFoam").exists() {
        let out = case.join("live");
        let st = Command::new("bash")
            .arg(repo().join("tests/reference/pimplefoam-poiseuille.sh"))
            .arg(&out)
            .status()
            .unwrap();
        assert!(st.success());
        common::compare_u_p(
            &mesh,
            &case.join("2"),
            &out.join("2"),
            "planarPoiseuille vs pimpleFoam (live pimpleFoam run)",
            1e-3,
            1e-9,
        );
    } else {
        eprintln!("SKIP live comparison: pimpleFoam not installed");
    }
    let _ = std::fs::remove_dir_all(&case);
}
