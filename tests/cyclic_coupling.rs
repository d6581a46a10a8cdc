//! Translational cyclic patches couple the cells on both sides like internal faces: a
//! periodic diffusion problem ∇²T = −sin(2πx/L)·(2π/L)² solved with cyclic x-ends gives
//! T = sin(2πx/L) (up to the reference level) to second order in the mesh size.

use granfoam::case::SolverControls;
use granfoam::discretisation::LaplacianScheme;
use granfoam::fields::{GeoField, VolField};
use granfoam::io::foam::{parse_str, Dict, Item};
use granfoam::matrix::LduAddressing;
use granfoam::mesh::builder::{build, CellShape, PatchSpec};
use granfoam::mesh::{Geometry, PolyMesh, Vec3};
use std::sync::Arc;

fn channel(nx: usize, ny: usize, l: f64) -> PolyMesh {
    let h = 1.0 / ny as f64;
    let mut pts = vec![];
    for k in 0..2 {
        for j in 0..=ny {
            for i in 0..=nx {
                pts.push(Vec3::new(
                    l * i as f64 / nx as f64,
                    j as f64 * h,
                    k as f64 * 0.1,
                ));
            }
        }
    }
    let id = |i: usize, j: usize, k: usize| (k * (ny + 1) * (nx + 1) + j * (nx + 1) + i) as u32;
    let mut cells = vec![];
    for j in 0..ny {
        for i in 0..nx {
            cells.push(CellShape::Hex([
                id(i, j, 0),
                id(i + 1, j, 0),
                id(i + 1, j + 1, 0),
                id(i, j + 1, 0),
                id(i, j, 1),
                id(i + 1, j, 1),
                id(i + 1, j + 1, 1),
                id(i, j + 1, 1),
            ]));
        }
    }
    let cyc = |nb: &str| {
        let mut d = Dict::new();
        d.set_stream("neighbourPatch", vec![Item::Word(nb.into())]);
        PatchSpec {
            name: String::new(),
            patch_type: "cyclic".into(),
            extra: d,
        }
    };
    let mut left = cyc("right");
    left.name = "left".into();
    let mut right = cyc("left");
    right.name = "right".into();
    let patches = vec![
        left,
        right,
        PatchSpec::new("walls", "wall"),
        PatchSpec::new("frontAndBack", "empty"),
    ];
    build(
        pts,
        &cells,
        patches,
        |_, _, c| {
            if c.x < 1e-12 {
                0
            } else if c.x > l - 1e-12 {
                1
            } else if c.z < 1e-12 || c.z > 0.1 - 1e-12 {
                3
            } else {
                2
            }
        },
        vec![],
    )
    .unwrap()
}

fn solve(nx: usize) -> f64 {
    let l = 2.0;
    let mesh = channel(nx, 2, l);
    let geo = Geometry::new(&mesh);
    let field = parse_str(
        "FoamFile { class volScalarField; object T; }\ndimensions [0 0 0 1 0 0 0];\ninternalField uniform 0;\n\
         boundaryField { left { type cyclic; } right { type cyclic; } walls { type zeroGradient; } frontAndBack { type empty; } }",
        "T",
    )
    .unwrap();
    let vf = VolField::<f64>::from_file(&field, &mesh).unwrap();
    let mut t = GeoField::from_vol(vf, &mesh, &geo, "T").unwrap();
    let addr = Arc::new(LduAddressing::from_mesh(&mesh));
    let k = 2.0 * std::f64::consts::PI / l;
    let gamma = vec![1.0; mesh.n_faces()];
    let mut m = granfoam::fvm::laplacian(
        &addr,
        &mesh,
        &geo,
        &gamma,
        &t,
        LaplacianScheme::Corrected,
        None,
    );
    // ∇²T = −k² sin(kx)  ->  laplacian == −k² sin  (source += V·(−k² sin))
    let rhs: Vec<f64> = geo
        .cell_centres
        .iter()
        .map(|c| -k * k * (k * c.x).sin())
        .collect();
    m.add_volume_source(&rhs, &geo);
    // remove the constant level: reference the first cell to its exact value
    m.set_reference(0, (k * geo.cell_centres[0].x).sin());
    let (a, b) = m.component_system(0, &mesh);
    assert!(
        !a.interfaces.is_empty(),
        "cyclic patches enter the matrix as interfaces"
    );
    let controls = SolverControls {
        solver: "PCG".into(),
        tolerance: 1e-13,
        rel_tol: 0.0,
        max_iter: 5000,
        min_iter: 0,
        dict: parse_str(
            "solver PCG; preconditioner DIC; tolerance 1e-13; relTol 0;",
            "fvSolution",
        )
        .unwrap()
        .dict,
    };
    let perf =
        granfoam::solver::linsolve::solve_scalar(&a, &mut t.internal, &b, &controls, "T").unwrap();
    assert!(perf.converged, "{perf}");
    t.correct_bcs(&mesh, &geo);
    // periodic: the face value on `left` equals the one on `right`
    let li = mesh.patch_index("left").unwrap();
    let ri = mesh.patch_index("right").unwrap();
    for (a, b) in t.boundary[li].iter().zip(&t.boundary[ri]) {
        assert!(
            (a - b).abs() < 1e-9,
            "cyclic face values differ: {a} vs {b}"
        );
    }
    t.internal
        .iter()
        .zip(&geo.cell_centres)
        .map(|(v, c)| (v - (k * c.x).sin()).abs())
        .fold(0.0, f64::max)
}

#[test]
fn periodic_diffusion_second_order() {
    let e1 = solve(16);
    let e2 = solve(32);
    let order = (e1 / e2).log2();
    eprintln!(
        "cyclic periodic diffusion: max error {e1:.3e} (16), {e2:.3e} (32), order {order:.2}"
    );
    assert!(e2 < 2e-2, "error {e2}");
    assert!(order > 1.8, "order {order}");
}
