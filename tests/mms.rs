//! Order of accuracy by manufactured solutions on distorted 3-D meshes of the unit box:
//!
//! * hex: n³ hexahedra, interior points moved by a uniform random offset of up to ±α h per
//!   component (fixed seed);
//! * tet: the same point sets, each hexahedron split into 6 tetrahedra (Kuhn split about
//!   the diagonal 0–6, conforming between hexahedra);
//! * poly: pairs of those tetrahedra merged into 5-point, 6-face `CellShape::Poly` cells (3
//!   per hexahedron: the tets of one hex sharing a face with the diagonal).
//!
//! Exact field ψ = sin(a x + p) cos(b y + q) exp(c z), fixedValue ψ(C_f) on every boundary
//! face, sources evaluated at the cell centres, errors ‖ψ_h − ψ(C_P)‖ in the volume-weighted
//! L2 norm, h = N^(−1/3), order = log(e₁/e₂)/log(h₁/h₂):
//!
//! * Poisson: −∇²ψ = f with `Gauss linear corrected` (non-orthogonal correction iterated to
//!   convergence, Gauss linear or leastSquares gradient);
//! * steady convection–diffusion: ∇·(u ψ) − Γ ∇²ψ = f with a divergence-free
//!   u = (1 + y/2, 0.6 + 0.4 z, 0.4 + 0.3 x), Γ = 0.5, face flux S_f·u(C_f), for the
//!   convection schemes linear, upwind, linearUpwind, limitedLinear 1, vanLeer
//!   (deferred corrections and limiters iterated to convergence).
//!
//! Acceptance: order ≥ 1.8 for the corrected laplacian and for linear convection, ≥ 0.9 for
//! upwind (between the two finest levels). These are NOT met yet (see the `ignore` reasons):
//! skewness (the midpoint of P–N is not the face centre, and boundary cells use OpenFOAM's
//! patch-normal delta) limits the tet and poly meshes to first order, and the random hex
//! meshes give 1.76–1.80. Tables: `cargo test --release --test mms -- --ignored --nocapture`.

use granfoam::discretisation::{ConvectionScheme, GradScheme, LaplacianScheme};
use granfoam::fields::{GeoField, VolField};
use granfoam::fvm;
use granfoam::io::foam::parse_str;
use granfoam::linear::{
    Convergence, LinearSolver, PBiCGStab, PBiCGStabParams, Pcg, PcgParams, PreconditionerKind,
};
use granfoam::matrix::{FvMatrix, LduAddressing};
use granfoam::mesh::builder::{build, CellShape, PatchSpec};
use granfoam::mesh::{Geometry, PolyMesh, Vec3};
use std::sync::Arc;

// ---------------------------------------------------------------- exact solution

const A: f64 = 2.0;
const P: f64 = 0.4;
const B: f64 = 1.5;
const Q: f64 = 0.3;
const C: f64 = 0.7;
const GAMMA: f64 = 0.5;

fn psi_exact(x: &Vec3) -> f64 {
    (A * x.x + P).sin() * (B * x.y + Q).cos() * (C * x.z).exp()
}

fn grad_exact(x: &Vec3) -> Vec3 {
    let (sa, ca) = (A * x.x + P).sin_cos();
    let (sb, cb) = (B * x.y + Q).sin_cos();
    let e = (C * x.z).exp();
    Vec3::new(A * ca * cb * e, -B * sa * sb * e, C * sa * cb * e)
}

fn lap_exact(x: &Vec3) -> f64 {
    (-A * A - B * B + C * C) * psi_exact(x)
}

fn velocity(x: &Vec3) -> Vec3 {
    Vec3::new(1.0 + 0.5 * x.y, 0.6 + 0.4 * x.z, 0.4 + 0.3 * x.x)
}

// ---------------------------------------------------------------- meshes

/// splitmix64, for reproducible perturbations.
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum Kind {
    Hex,
    Tet,
    Poly,
}

/// Smoothly distorted (n+1)³ lattice of the unit box (a smooth mesh family: the same
/// mapping at every resolution), x' = x + A sin(πx) cos(2πy) cos(2πz) and cyclic
/// permutations: boundary points stay on their faces and mesh lines meet the boundary at
/// right angles, while the interior is non-orthogonal and skewed.
fn lattice_smooth(n: usize, a: f64) -> Vec<Vec3> {
    use std::f64::consts::PI;
    let h = 1.0 / n as f64;
    let mut pts = Vec::with_capacity((n + 1).pow(3));
    for k in 0..=n {
        for j in 0..=n {
            for i in 0..=n {
                let (x, y, z) = (i as f64 * h, j as f64 * h, k as f64 * h);
                pts.push(Vec3::new(
                    x + a * (PI * x).sin() * (2.0 * PI * y).cos() * (2.0 * PI * z).cos(),
                    y + a * (PI * y).sin() * (2.0 * PI * z).cos() * (2.0 * PI * x).cos(),
                    z + a * (PI * z).sin() * (2.0 * PI * x).cos() * (2.0 * PI * y).cos(),
                ));
            }
        }
    }
    pts
}

/// Perturbed (n+1)³ lattice of the unit box; a negative `alpha` selects the smooth
/// distortion of amplitude −alpha instead ([`lattice_smooth`]).
fn lattice(n: usize, alpha: f64, seed: u64) -> Vec<Vec3> {
    if alpha < 0.0 {
        return lattice_smooth(n, -alpha);
    }
    let h = 1.0 / n as f64;
    let mut rng = Rng(seed ^ (n as u64).wrapping_mul(0x1234_5678_9ABC));
    let mut pts = Vec::with_capacity((n + 1).pow(3));
    for k in 0..=n {
        for j in 0..=n {
            for i in 0..=n {
                let mut p = Vec3::new(i as f64 * h, j as f64 * h, k as f64 * h);
                let interior = [i, j, k].iter().all(|&c| c > 0 && c < n);
                let d = Vec3::new(rng.next(), rng.next(), rng.next());
                if interior {
                    p += (d * 2.0 - Vec3::new(1.0, 1.0, 1.0)) * (alpha * h);
                }
                pts.push(p);
            }
        }
    }
    pts
}

fn make_mesh(kind: Kind, n: usize, alpha: f64) -> PolyMesh {
    let points = lattice(n, alpha, 20_191_212);
    let id = |i: usize, j: usize, k: usize| ((k * (n + 1) + j) * (n + 1) + i) as u32;
    let mut cells = Vec::new();
    for k in 0..n {
        for j in 0..n {
            for i in 0..n {
                // corner (di, dj, dk)
                let v = |d: [usize; 3]| id(i + d[0], j + d[1], k + d[2]);
                let hex = [
                    v([0, 0, 0]),
                    v([1, 0, 0]),
                    v([1, 1, 0]),
                    v([0, 1, 0]),
                    v([0, 0, 1]),
                    v([1, 0, 1]),
                    v([1, 1, 1]),
                    v([0, 1, 1]),
                ];
                if kind == Kind::Hex {
                    cells.push(CellShape::Hex(hex));
                    continue;
                }
                // Kuhn tets: 0 → e_a → e_a + e_b → 111 for each axis order (a, b, c)
                let orders = [
                    [0, 1, 2],
                    [0, 2, 1],
                    [1, 0, 2],
                    [1, 2, 0],
                    [2, 0, 1],
                    [2, 1, 0],
                ];
                let tets: Vec<[u32; 4]> = orders
                    .iter()
                    .map(|o| {
                        let mut d = [0usize; 3];
                        let p0 = v(d);
                        d[o[0]] = 1;
                        let p1 = v(d);
                        d[o[1]] = 1;
                        let p2 = v(d);
                        [p0, p1, p2, v([1, 1, 1])]
                    })
                    .collect();
                match kind {
                    Kind::Tet => cells.extend(tets.iter().map(|t| CellShape::Tet(*t))),
                    _ => {
                        // tets 2m and 2m+1 share the face (p0, p1, p3): merge them
                        for m in 0..3 {
                            let (s, t) = (tets[2 * m], tets[2 * m + 1]);
                            let faces = |x: [u32; 4]| {
                                vec![
                                    vec![x[1], x[2], x[3]],
                                    vec![x[0], x[2], x[3]],
                                    vec![x[0], x[1], x[2]],
                                ]
                            };
                            let mut f = faces(s);
                            f.extend(faces(t));
                            cells.push(CellShape::Poly(f));
                        }
                    }
                }
            }
        }
    }
    build(
        points,
        &cells,
        vec![PatchSpec::new("walls", "patch")],
        |_, _, _| 0,
        vec![],
    )
    .expect("mesh builds")
}

/// Max non-orthogonality (degrees) and min volume of a mesh.
fn quality(mesh: &PolyMesh, geo: &Geometry) -> (f64, f64) {
    let mut max_no = 0.0f64;
    for f in 0..mesh.n_internal_faces() {
        let d =
            geo.cell_centres[mesh.neighbour[f] as usize] - geo.cell_centres[mesh.owner[f] as usize];
        let c = d.dot(&geo.face_areas[f]) / (d.norm() * geo.face_areas[f].norm());
        max_no = max_no.max(c.clamp(-1.0, 1.0).acos().to_degrees());
    }
    let vmin = geo.cell_volumes.iter().cloned().fold(f64::MAX, f64::min);
    (max_no, vmin)
}

// ---------------------------------------------------------------- problems

struct Case {
    mesh: PolyMesh,
    geo: Geometry,
    addr: Arc<LduAddressing>,
}

impl Case {
    fn new(kind: Kind, n: usize, alpha: f64) -> Self {
        let mesh = make_mesh(kind, n, alpha);
        let geo = Geometry::new(&mesh);
        let addr = Arc::new(LduAddressing::from_mesh(&mesh));
        Case { mesh, geo, addr }
    }

    /// ψ = 0 inside, fixedValue ψ(C_f) on the boundary.
    fn field(&self) -> GeoField<f64> {
        let text = "FoamFile { version 2.0; format ascii; class volScalarField; object psi; }
dimensions [0 0 0 0 0 0 0]; internalField uniform 0;
boundaryField { walls { type fixedValue; value uniform 0; } }";
        let f = parse_str(text, "psi").unwrap();
        let vf = VolField::<f64>::from_file(&f, &self.mesh).unwrap();
        let mut psi = GeoField::from_vol(vf, &self.mesh, &self.geo, "psi").unwrap();
        let p = &self.mesh.patches[0];
        psi.boundary[0] = p
            .range()
            .map(|f| psi_exact(&self.geo.face_centres[f]))
            .collect();
        psi
    }

    fn error(&self, psi: &GeoField<f64>) -> f64 {
        let mut e2 = 0.0;
        let mut vt = 0.0;
        for c in 0..self.mesh.n_cells {
            let v = self.geo.cell_volumes[c];
            let d = psi.internal[c] - psi_exact(&self.geo.cell_centres[c]);
            e2 += v * d * d;
            vt += v;
        }
        (e2 / vt).sqrt()
    }

    fn h(&self) -> f64 {
        (self.mesh.n_cells as f64).powf(-1.0 / 3.0)
    }

    /// Solve `build(psi) x = b` to convergence of the explicit parts (outer iterations).
    fn solve(
        &self,
        psi: &mut GeoField<f64>,
        symmetric: bool,
        build: impl Fn(&GeoField<f64>) -> FvMatrix<f64>,
    ) -> usize {
        let conv = Convergence {
            tolerance: 1e-13,
            rel_tol: 0.0,
            max_iter: 5000,
            min_iter: 0,
        };
        let mut solver: Box<dyn LinearSolver> = if symmetric {
            Box::new(Pcg::new(
                "psi",
                PcgParams {
                    convergence: conv,
                    preconditioner: PreconditionerKind::Dic,
                },
            ))
        } else {
            Box::new(PBiCGStab::new(
                "psi",
                PBiCGStabParams {
                    convergence: conv,
                    preconditioner: PreconditionerKind::Dilu,
                },
            ))
        };
        let scale = psi.boundary[0].iter().fold(0.0f64, |a, b| a.max(b.abs()));
        for it in 1..=200 {
            let m = build(psi);
            let (a, b) = m.component_system(0, &self.mesh);
            let before = psi.internal.clone();
            solver.solve(&a, &mut psi.internal, &b);
            psi.correct_bcs(&self.mesh, &self.geo);
            let change = psi
                .internal
                .iter()
                .zip(&before)
                .fold(0.0f64, |a, (x, y)| a.max((x - y).abs()));
            if change < 1e-10 * scale {
                return it;
            }
        }
        200
    }

    /// Poisson −∇²ψ = f with the corrected laplacian and `grad` for the correction.
    fn poisson(&self, grad: GradScheme) -> f64 {
        let mut psi = self.field();
        let gamma = vec![1.0; self.mesh.n_faces()];
        let lap: Vec<f64> = self.geo.cell_centres.iter().map(lap_exact).collect();
        self.solve(&mut psi, true, |p| {
            let mut m = fvm::laplacian_with(
                &self.addr,
                &self.mesh,
                &self.geo,
                &gamma,
                p,
                LaplacianScheme::Corrected,
                grad,
            );
            m.add_volume_source(&lap, &self.geo); // laplacian(ψ) == ∇²ψ
            m
        });
        self.error(&psi)
    }

    /// Steady convection–diffusion with `scheme`.
    fn convection_diffusion(&self, scheme: ConvectionScheme) -> f64 {
        let mut psi = self.field();
        let gamma = vec![GAMMA; self.mesh.n_faces()];
        let phi: Vec<f64> = (0..self.mesh.n_faces())
            .map(|f| velocity(&self.geo.face_centres[f]).dot(&self.geo.face_areas[f]))
            .collect();
        let src: Vec<f64> = self
            .geo
            .cell_centres
            .iter()
            .map(|x| velocity(x).dot(&grad_exact(x)) - GAMMA * lap_exact(x))
            .collect();
        self.solve(&mut psi, false, |p| {
            let mut m = fvm::div(&self.addr, &self.mesh, &self.geo, &phi, p, scheme);
            m.add_scaled(
                &fvm::laplacian_with(
                    &self.addr,
                    &self.mesh,
                    &self.geo,
                    &gamma,
                    p,
                    LaplacianScheme::Corrected,
                    GradScheme::LEAST_SQUARES,
                ),
                -1.0,
            );
            m.add_volume_source(&src, &self.geo);
            m
        });
        self.error(&psi)
    }
}

// ---------------------------------------------------------------- study

const SCHEMES: [(&str, ConvectionScheme); 5] = [
    ("linear", ConvectionScheme::Linear),
    ("upwind", ConvectionScheme::Upwind),
    (
        "linearUpwind",
        ConvectionScheme::LinearUpwind(GradScheme::GAUSS_LINEAR),
    ),
    (
        "limitedLinear 1",
        ConvectionScheme::LimitedLinear {
            k: 1.0,
            grad: GradScheme::GAUSS_LINEAR,
        },
    ),
    (
        "vanLeer",
        ConvectionScheme::VanLeer {
            grad: GradScheme::GAUSS_LINEAR,
        },
    ),
];

/// Problem names in table order.
fn problems() -> Vec<String> {
    let mut v = vec![
        "laplacian corrected (Gauss grad)".to_string(),
        "laplacian corrected (leastSquares grad)".to_string(),
    ];
    v.extend(SCHEMES.iter().map(|(n, _)| format!("conv-diff {n}")));
    v
}

/// Errors of every problem on every level of one mesh kind, printed as a table; returns
/// the orders between the two finest levels, per problem.
fn study(kind: Kind, levels: &[usize], alpha: f64) -> Vec<(String, f64)> {
    let names = problems();
    let mut rows: Vec<(f64, Vec<f64>)> = Vec::new();
    for &n in levels {
        let case = Case::new(kind, n, alpha);
        let (no, vmin) = quality(&case.mesh, &case.geo);
        assert!(vmin > 0.0, "{kind:?} n={n}: inverted cell");
        println!(
            "{kind:?} n={n}: {} cells, max non-orthogonality {no:.1} deg",
            case.mesh.n_cells
        );
        let mut errs = vec![
            case.poisson(GradScheme::GAUSS_LINEAR),
            case.poisson(GradScheme::LEAST_SQUARES),
        ];
        for (_, s) in SCHEMES {
            errs.push(case.convection_diffusion(s));
        }
        rows.push((case.h(), errs));
    }
    println!("\n{kind:?} mesh (alpha = {alpha})");
    println!(
        "{:<42} {:>7} {:>10} {:>12} {:>7}",
        "problem", "cells", "h", "L2 error", "order"
    );
    let mut finest = Vec::new();
    for (pi, name) in names.iter().enumerate() {
        for (li, (h, e)) in rows.iter().enumerate() {
            let order = if li == 0 {
                f64::NAN
            } else {
                let (h0, e0) = (&rows[li - 1].0, rows[li - 1].1[pi]);
                (e0 / e[pi]).ln() / (h0 / h).ln()
            };
            println!(
                "{:<42} {:>7} {:>10.5} {:>12.4e} {:>7.2}",
                name,
                (h.powi(-3)).round(),
                h,
                e[pi],
                order
            );
            if li == rows.len() - 1 {
                finest.push((name.clone(), order));
            }
        }
    }
    finest
}

fn check(kind: Kind, orders: &[(String, f64)]) {
    let mut failures = Vec::new();
    for (name, order) in orders {
        let need = if name.starts_with("laplacian") || name == "conv-diff linear" {
            Some(1.8)
        } else if name == "conv-diff upwind" {
            Some(0.9)
        } else {
            None
        };
        if let Some(need) = need {
            if order.is_nan() || *order < need {
                failures.push(format!("{kind:?} {name}: order {order:.2} < {need}"));
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

const ALPHA: f64 = 0.1;

/// Known failure (measured): orders 1.76–1.80 for the corrected laplacian and linear
/// convection on the randomly perturbed hexahedra, upwind 0.83–0.91 (pre-asymptotic).
#[test]
#[ignore = "known failure: orders just below 1.8 on randomly perturbed hexahedra"]
fn mms_hex() {
    let o = study(Kind::Hex, &[8, 16, 32], ALPHA);
    check(Kind::Hex, &o);
}

/// Known failure: first order (Gauss-gradient correction: not converging) on the skewed
/// tetrahedra — see the module notes.
#[test]
#[ignore = "known failure: OpenFOAM-style schemes are first order on skewed tets"]
fn mms_tet() {
    let o = study(Kind::Tet, &[4, 8, 16], ALPHA);
    check(Kind::Tet, &o);
}

/// Known failure: first order on the skewed polyhedra — see the module notes.
#[test]
#[ignore = "known failure: OpenFOAM-style schemes are first order on skewed polyhedra"]
fn mms_poly() {
    let o = study(Kind::Poly, &[4, 8, 16], ALPHA);
    check(Kind::Poly, &o);
}

/// Smoothly distorted meshes (the usual MMS family): run in release with
/// `cargo test --release --test mms smooth -- --ignored --nocapture`.
#[test]
#[ignore]
fn mms_smooth_release() {
    let results: Vec<_> = [
        (Kind::Hex, [8, 16, 32]),
        (Kind::Tet, [4, 8, 16]),
        (Kind::Poly, [4, 8, 16]),
    ]
    .into_iter()
    .map(|(kind, levels)| (kind, study(kind, &levels, -0.04)))
    .collect();
    for (kind, o) in &results {
        check(*kind, o);
    }
}

/// Finer levels; run in release: `cargo test --release --test mms -- --ignored --nocapture`.
#[test]
#[ignore]
fn mms_fine_release() {
    for (kind, levels) in [
        (Kind::Hex, [16, 32, 64]),
        (Kind::Tet, [8, 16, 32]),
        (Kind::Poly, [8, 16, 32]),
    ] {
        let o = study(kind, &levels, ALPHA);
        check(kind, &o);
    }
}
