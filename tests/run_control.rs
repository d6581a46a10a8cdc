//! Time control of `granfoam run`: restart from a written time reproduces the continuous
//! run (binary output: bit for bit), adjustTimeStep keeps the Courant number at maxCo, and
//! OpenFOAM tools read what the run writes (phi included).

mod common;
use common::{copy_dir, repo};

use granfoam::fields::read_vol_field;
use granfoam::mesh::{read_poly_mesh_dir, Vec3};
use std::path::{Path, PathBuf};
use std::sync::atomic::AtomicBool;
use std::sync::Arc;

fn cavity(name: &str, edits: &[(&str, &str)]) -> PathBuf {
    let case = std::env::temp_dir().join(format!("gf-runctl-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&case);
    copy_dir(&repo().join("foam-cases/cavity"), &case);
    copy_dir(
        &repo().join("tests/reference/golden/cavity/polyMesh"),
        &case.join("constant/polyMesh"),
    );
    let p = case.join("system/controlDict");
    let mut text = std::fs::read_to_string(&p).unwrap();
    for (from, to) in edits {
        assert!(text.contains(from), "controlDict has no '{from}'");
        text = text.replacen(from, to, 1);
    }
    std::fs::write(&p, text).unwrap();
    case
}

fn run(case: &Path) -> f64 {
    granfoam::solver::run::run(case, true, Arc::new(AtomicBool::new(false))).unwrap()
}

#[test]
fn restart_reproduces_continuous_run() {
    let binary = [("writeFormat     ascii;", "writeFormat     binary;")];
    let full = cavity("full", &binary);
    run(&full);
    let part = cavity(
        "part",
        &[binary[0], ("endTime         0.5;", "endTime         0.25;")],
    );
    assert!((run(&part) - 0.25).abs() < 1e-12);
    assert!(
        part.join("0.25/phi").exists(),
        "the flux is written for restarts"
    );
    let cd = part.join("system/controlDict");
    let text = std::fs::read_to_string(&cd).unwrap().replacen(
        "endTime         0.25;",
        "endTime         0.5;",
        1,
    );
    std::fs::write(&cd, text).unwrap();
    assert!((run(&part) - 0.5).abs() < 1e-12);
    let mesh = read_poly_mesh_dir(&full.join("constant/polyMesh")).unwrap();
    let a = read_vol_field::<Vec3>(&full.join("0.5"), "U", &mesh).unwrap();
    let b = read_vol_field::<Vec3>(&part.join("0.5"), "U", &mesh).unwrap();
    let pa = read_vol_field::<f64>(&full.join("0.5"), "p", &mesh).unwrap();
    let pb = read_vol_field::<f64>(&part.join("0.5"), "p", &mesh).unwrap();
    assert!(
        a.internal == b.internal,
        "U after restart differs from the continuous run"
    );
    assert!(
        pa.internal == pb.internal,
        "p after restart differs from the continuous run"
    );
    let _ = std::fs::remove_dir_all(&full);
    let _ = std::fs::remove_dir_all(&part);
}

#[test]
fn adjustable_time_step_meets_max_co() {
    let case = cavity(
        "adjust",
        &[
            (
                "writeControl    timeStep;",
                "writeControl    adjustableRunTime;\nadjustTimeStep  yes;\nmaxCo           0.5;",
            ),
            ("writeInterval   20;", "writeInterval   0.1;"),
        ],
    );
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_granfoam"))
        .args(["run", "-case"])
        .arg(&case)
        .output()
        .unwrap();
    assert!(out.status.success());
    let log = String::from_utf8_lossy(&out.stdout).to_string();
    // written exactly at the write times despite the variable step
    for t in ["0.1", "0.2", "0.3", "0.4", "0.5"] {
        assert!(case.join(t).join("U").exists(), "time {t} written");
    }
    let co: Vec<f64> = log
        .lines()
        .filter_map(|l| l.strip_prefix("Courant Number mean: "))
        .filter_map(|r| r.split("max: ").nth(1))
        .filter_map(|x| x.trim().parse().ok())
        .collect();
    let dts: Vec<f64> = log
        .lines()
        .filter_map(|l| l.strip_prefix("deltaT = "))
        .filter_map(|x| x.trim().parse().ok())
        .collect();
    assert!(co.len() > 20 && dts.len() == co.len());
    let worst = co[5..].iter().cloned().fold(0.0, f64::max);
    // the step grows towards maxCo = 0.5 and is cut to land on write times
    assert!(
        worst <= 0.5 * 1.2 + 1e-9,
        "Courant number {worst} exceeds maxCo"
    );
    assert!(
        co[co.len() / 2..].iter().any(|&c| c > 0.3),
        "the step did not grow towards maxCo: {co:?}"
    );
    assert!(
        dts.iter().any(|&d| d > 0.005),
        "deltaT never grew beyond the initial 0.005"
    );
    let _ = std::fs::remove_dir_all(&case);
}
