//! Bad fvSchemes / fvSolution / controlDict / field entries give clear errors that name the
//! file and line and list the valid names, with a non-zero exit of `granfoam run`.

mod common;
use common::{copy_dir, repo};

use std::path::Path;
use std::process::Command;

/// Copy the cavity, apply `edit` (file, from, to), run, return (exit code, stderr).
fn run_with(name: &str, file: &str, from: &str, to: &str) -> (i32, String) {
    let case = std::env::temp_dir().join(format!("gf-badctl-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&case);
    copy_dir(&repo().join("foam-cases/cavity"), &case);
    copy_dir(
        &repo().join("tests/reference/golden/cavity/polyMesh"),
        &case.join("constant/polyMesh"),
    );
    let p = case.join(file);
    let text = std::fs::read_to_string(&p).unwrap();
    assert!(text.contains(from), "{file} has no '{from}'");
    std::fs::write(&p, text.replacen(from, to, 1)).unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_granfoam"))
        .args(["run", "--quiet", "-case"])
        .arg(&case)
        .output()
        .unwrap();
    let _ = std::fs::remove_dir_all(&case);
    let err = String::from_utf8_lossy(&out.stderr).to_string();
    assert!(!err.contains("panicked"), "{name}: panic:\n{err}");
    (out.status.code().unwrap_or(-1), err)
}

fn expect(name: &str, file: &str, from: &str, to: &str, phrases: &[&str]) {
    let (code, err) = run_with(name, file, from, to);
    assert_ne!(code, 0, "{name}: expected failure");
    let fname = Path::new(file).file_name().unwrap().to_str().unwrap();
    assert!(
        err.contains(&format!("{fname}:")),
        "{name}: message must name {fname} and a line: {err}"
    );
    for ph in phrases {
        assert!(err.contains(ph), "{name}: message lacks '{ph}': {err}");
    }
}

#[test]
fn unknown_div_scheme() {
    expect(
        "div",
        "system/fvSchemes",
        "div(phi,U)      Gauss linear;",
        "div(phi,U)      Gauss cubicSpline;",
        &["cubicSpline", "valid:", "Gauss linear"],
    );
}

#[test]
fn unknown_laplacian_scheme() {
    expect(
        "lap",
        "system/fvSchemes",
        "Gauss linear orthogonal",
        "Gauss linear skewed",
        &["skewed", "valid:"],
    );
}

#[test]
fn missing_solver_for_field() {
    expect(
        "nosolver",
        "system/fvSolution",
        "    U\n",
        "    V\n",
        &["no solver for field 'U'", "entries:"],
    );
}

#[test]
fn negative_tolerance() {
    expect(
        "tol",
        "system/fvSolution",
        "tolerance       1e-06;",
        "tolerance       -1e-06;",
        &["tolerance", ">= 0"],
    );
}

#[test]
fn unknown_linear_solver() {
    expect(
        "solver",
        "system/fvSolution",
        "solver          PCG;",
        "solver          FooSolver;",
        &["FooSolver", "PCG", "GAMG"],
    );
}

#[test]
fn unknown_application() {
    expect(
        "app",
        "system/controlDict",
        "application     icoFoam;",
        "application     fooFoam;",
        &["fooFoam", "icoFoam, pimpleFoam"],
    );
}

#[test]
fn unknown_boundary_condition() {
    expect(
        "bc",
        "0/U",
        "type            noSlip;",
        "type            stickyWall;",
        &["stickyWall", "valid:", "fixedValue"],
    );
}
