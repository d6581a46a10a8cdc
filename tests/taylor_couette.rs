//! Taylor–Couette flow through the rotating-mesh layer (SPEC §5): the gap between an inner
//! cylinder (radius R1 = 0.5, turning at ω = 1 rad/s) and a fixed outer one (R2 = 1), split
//! at R_j = 0.75 into a rotating ring (rotor cellZone, the inner wall moving with it) and a
//! static ring, joined by a non-conformal interface with different tangential counts. The
//! steady tangential velocity is u_θ = A r + B / r with A = −ω R1²/(R2² − R1²),
//! B = ω R1² R2²/(R2² − R1²). ν = 0.5 m²/s (Re = ω R1 (R2 − R1)/ν = 0.5), run to t = 1.5 s
//! (the slowest viscous mode has decayed by e⁻²⁰).
//!
//! Variants: `rotor/stator` (rotating rotor ring, dynamicMeshDict solidBody), `sliding
//! wall` (one conformal static mesh, rotatingWallVelocity on the inner wall) and `MRF` (the
//! same conformal mesh, the inner ring an MRF zone of MRFProperties).
//! Acceptance: relative L2 error of u_θ ≤ 0.5 % on the finer of two meshes and observed
//! order ≥ 1.8 (printed; `cargo test --release --test taylor_couette -- --ignored --nocapture`).

mod common;

use granfoam::fields::read_vol_field;
use granfoam::mesh::{read_poly_mesh, write_poly_mesh, Geometry, Vec3};
use granfoam::meshgen::annulus::{annulus_mesh, AnnulusParams};
use std::path::Path;
use std::sync::atomic::AtomicBool;
use std::sync::Arc;

const R1: f64 = 0.5;
const R2: f64 = 1.0;
const OMEGA: f64 = 1.0;

fn exact(r: f64) -> f64 {
    let a = -OMEGA * R1 * R1 / (R2 * R2 - R1 * R1);
    let b = OMEGA * R1 * R1 * R2 * R2 / (R2 * R2 - R1 * R1);
    a * r + b / r
}

fn header(class: &str, object: &str, location: &str) -> String {
    format!("FoamFile\n{{\n    version 2.0;\n    format ascii;\n    class {class};\n    location \"{location}\";\n    object {object};\n}}\n")
}

#[derive(Clone, Copy, PartialEq, Debug)]
enum Variant {
    RotorStator,
    SlidingWall,
    Mrf,
    /// Sliding wall on the non-conformal mesh (static interface, axis inferred).
    SlidingWallInterface,
}

fn write(dir: &Path, name: &str, text: String) {
    let p = dir.join(name);
    std::fs::create_dir_all(p.parent().unwrap()).unwrap();
    std::fs::write(p, text).unwrap();
}

fn make_case(dir: &Path, v: Variant, level: usize) {
    let k = 1 << level;
    let p = AnnulusParams {
        r_inner: R1,
        r_join: 0.75,
        r_outer: R2,
        n_rotor_t: 40 * k,
        n_stator_t: 31 * k,
        n_rotor_r: 3 * k,
        n_stator_r: 3 * k,
        conformal: !matches!(v, Variant::RotorStator | Variant::SlidingWallInterface),
        ..Default::default()
    };
    let mesh = annulus_mesh(&p).unwrap();
    write_poly_mesh(dir, &mesh, granfoam::io::foam::Format::Ascii).unwrap();
    let dt = 0.01 / k as f64;
    write(dir, "system/controlDict", header("dictionary", "controlDict", "system") + &format!(
        "application pimpleFoam;\nstartFrom startTime;\nstartTime 0;\nstopAt endTime;\nendTime 1.5;\ndeltaT {dt};\nwriteControl runTime;\nwriteInterval 1.5;\nwriteFormat ascii;\nwritePrecision 12;\ntimePrecision 6;\nadjustTimeStep no;\n"));
    write(dir, "system/fvSchemes", header("dictionary", "fvSchemes", "system") +
        "ddtSchemes { default Euler; }\ngradSchemes { default Gauss linear; }\ndivSchemes { default none; div(phi,U) Gauss linear; div((nuEff*dev2(T(grad(U))))) Gauss linear; }\nlaplacianSchemes { default Gauss linear corrected; }\ninterpolationSchemes { default linear; }\nsnGradSchemes { default corrected; }\n");
    write(dir, "system/fvSolution", header("dictionary", "fvSolution", "system") +
        "solvers\n{\n    p { solver PCG; preconditioner DIC; tolerance 1e-10; relTol 0; }\n    pFinal { $p; }\n    U { solver smoothSolver; smoother symGaussSeidel; tolerance 1e-10; relTol 0; }\n    UFinal { $U; }\n}\nPIMPLE { nOuterCorrectors 1; nCorrectors 2; nNonOrthogonalCorrectors 1; pRefCell 0; pRefValue 0; }\n");
    write(
        dir,
        "constant/transportProperties",
        header("dictionary", "transportProperties", "constant")
            + "transportModel Newtonian;\nnu 0.5;\n",
    );
    write(
        dir,
        "constant/turbulenceProperties",
        header("dictionary", "turbulenceProperties", "constant") + "simulationType laminar;\n",
    );
    let (inner, ami) = match v {
        Variant::RotorStator => {
            write(dir, "constant/dynamicMeshDict", header("dictionary", "dynamicMeshDict", "constant") + &format!(
                "dynamicFvMesh dynamicMotionSolverFvMesh;\nmotionSolver solidBody;\ncellZone rotor;\nsolidBodyMotionFunction rotatingMotion;\norigin (0 0 0);\naxis (0 0 1);\nomega {OMEGA};\n"));
            (
                "inner { type movingWallVelocity; value uniform (0 0 0); }".to_string(),
                "AMI1 { type cyclicAMI; value $internalField; }\n    AMI2 { type cyclicAMI; value $internalField; }",
            )
        }
        Variant::SlidingWall => (
            format!("inner {{ type rotatingWallVelocity; origin (0 0 0); axis (0 0 1); omega {OMEGA}; }}"),
            "",
        ),
        Variant::SlidingWallInterface => (
            format!("inner {{ type rotatingWallVelocity; origin (0 0 0); axis (0 0 1); omega {OMEGA}; }}"),
            "AMI1 { type cyclicAMI; value $internalField; }\n    AMI2 { type cyclicAMI; value $internalField; }",
        ),
        Variant::Mrf => {
            write(dir, "constant/MRFProperties", header("dictionary", "MRFProperties", "constant") + &format!(
                "MRF1\n{{\n    cellZone rotor;\n    active yes;\n    nonRotatingPatches ();\n    origin (0 0 0);\n    axis (0 0 1);\n    omega {OMEGA};\n}}\n"));
            // the frame sets the inner wall's velocity (it rotates with the zone)
            ("inner { type fixedValue; value uniform (0 0 0); }".to_string(), "")
        }
    };
    write(dir, "0/U", header("volVectorField", "U", "0") + &format!(
        "dimensions [0 1 -1 0 0 0 0];\ninternalField uniform (0 0 0);\nboundaryField\n{{\n    {inner}\n    outer {{ type noSlip; }}\n    {ami}\n    front {{ type empty; }}\n    back {{ type empty; }}\n}}\n"));
    let ami_p = if ami.is_empty() {
        ""
    } else {
        "AMI1 { type cyclicAMI; value $internalField; }\n    AMI2 { type cyclicAMI; value $internalField; }"
    };
    write(dir, "0/p", header("volScalarField", "p", "0") + &format!(
        "dimensions [0 2 -2 0 0 0 0];\ninternalField uniform 0;\nboundaryField\n{{\n    inner {{ type zeroGradient; }}\n    outer {{ type zeroGradient; }}\n    {ami_p}\n    front {{ type empty; }}\n    back {{ type empty; }}\n}}\n"));
}

/// Relative L2 error of u_θ at t = 1.5.
fn run(v: Variant, level: usize) -> f64 {
    let dir =
        std::env::temp_dir().join(format!("granfoam-tc-{v:?}-{level}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    make_case(&dir, v, level);
    let t0 = std::time::Instant::now();
    granfoam::solver::run::run(
        &dir,
        std::env::var("TC_LOG").is_err(),
        Arc::new(AtomicBool::new(false)),
    )
    .unwrap();
    if std::env::var("TC_TIMING").is_ok() {
        eprintln!("{v:?} level {level}: {:.2} s", t0.elapsed().as_secs_f64());
    }
    let mesh = read_poly_mesh(&dir).unwrap();
    let geo = Geometry::new(&mesh);
    let u = read_vol_field::<Vec3>(&dir.join("1.5"), "U", &mesh).unwrap();
    // cell centres at t = 1.5: the rotor cells have turned by ω t
    let turned: Vec<Vec3> = match v {
        Variant::RotorStator => {
            let z = mesh.cell_zone("rotor").unwrap();
            let mut rot = vec![false; mesh.n_cells];
            for &c in &z.labels {
                rot[c as usize] = true;
            }
            let r = granfoam::motion::rotation_matrix(&Vec3::z(), OMEGA * 1.5);
            geo.cell_centres
                .iter()
                .zip(&rot)
                .map(|(c, &m)| if m { r * c } else { *c })
                .collect()
        }
        _ => geo.cell_centres.clone(),
    };
    let (mut e2, mut n2) = (0.0, 0.0);
    for (c, x) in turned.iter().enumerate() {
        let r = x.x.hypot(x.y);
        let et = Vec3::new(-x.y / r, x.x / r, 0.0);
        let ut = u.internal[c].dot(&et);
        let w = geo.cell_volumes[c];
        e2 += w * (ut - exact(r)).powi(2);
        n2 += w * exact(r).powi(2);
    }
    let _ = std::fs::remove_dir_all(&dir);
    (e2 / n2).sqrt()
}

fn study(v: Variant) {
    let e0 = run(v, 1);
    let e1 = run(v, 2);
    let order = (e0 / e1).log2();
    println!("Taylor-Couette {v:?}: relative L2 error of u_theta {e0:.4e} (coarse), {e1:.4e} (fine), order {order:.2}");
    assert!(e1 < 5e-3, "{v:?}: fine-mesh error {e1}");
    assert!(order > 1.8, "{v:?}: order {order}");
}

#[test]
#[ignore = "release study (~30 s): cargo test --release --test taylor_couette -- --ignored --nocapture"]
fn taylor_couette_rotor_stator() {
    study(Variant::RotorStator);
}

#[test]
#[ignore = "release study (~30 s): cargo test --release --test taylor_couette -- --ignored --nocapture"]
fn taylor_couette_sliding_wall() {
    study(Variant::SlidingWall);
}

#[test]
#[ignore = "release study (~30 s): cargo test --release --test taylor_couette -- --ignored --nocapture"]
fn taylor_couette_mrf() {
    study(Variant::Mrf);
}

/// Wall time of the rotor/stator run against the same mesh with a static interface
/// (sliding wall): the cost of moving and re-matching (`TC_TIMING=1`, release).
#[test]
#[ignore = "timing: TC_TIMING=1 cargo test --release --test taylor_couette -- --ignored --nocapture timing"]
fn taylor_couette_timing() {
    for _ in 0..2 {
        run(Variant::RotorStator, 2);
        run(Variant::SlidingWallInterface, 2);
    }
}

/// CI version: the coarsest mesh, both methods (errors 4.5 % and 3.9 % there).
#[test]
fn taylor_couette_coarse() {
    let rs = run(Variant::RotorStator, 0);
    let sw = run(Variant::SlidingWall, 0);
    let mrf = run(Variant::Mrf, 0);
    let swi = run(Variant::SlidingWallInterface, 0);
    println!("coarse: rotor/stator {rs:.4e}, sliding wall {sw:.4e}, MRF {mrf:.4e}, sliding wall with a static interface {swi:.4e}");
    assert!(
        rs < 0.05 && sw < 0.045 && mrf < 0.045 && swi < 0.05,
        "{rs} {sw} {mrf} {swi}"
    );
}
