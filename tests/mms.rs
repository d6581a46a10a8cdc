//! Order of accuracy by manufactured solutions on distorted 3-D meshes of the unit box.
//!
//! Mesh families ([`Family`]), the same (n+1)³ lattice at every level n:
//!
//! * `Smooth`: x' = x + a sin(πx) cos(2πy) cos(2πz) and cyclic permutations (a = 0.04):
//!   mesh lines meet the boundary at right angles, the interior is non-orthogonal;
//! * `Oblique`: x' = x + a sin(πx) sin(2π(y + z) + 0.3) and cyclic permutations: boundary
//!   points slide along the boundary, mesh lines cross it obliquely (boundary cells are
//!   non-orthogonal to their patch faces);
//! * `Random`: interior points moved by independent uniform offsets of up to ±0.1 h per
//!   component, drawn afresh per level (fixed seed). Not a smooth family (the distortion does
//!   not vanish under refinement in a consistent way); kept as a robustness case.
//!
//! Cell kinds ([`Kind`]), built from the lattice the same way at every level: hexahedra; 6
//! tetrahedra per hexahedron (Kuhn split about the diagonal 0–6, conforming); 3 polyhedra per
//! hexahedron (pairs of those tetrahedra merged: square pyramids with apex at corner 0 and a
//! base split into two coplanar triangles, `CellShape::Poly`, 6 faces).
//!
//! Exact field ψ = sin(2x + 0.4) cos(1.5y + 0.3) exp(0.7z); fixedValue ψ(C_f) on every
//! boundary face (face centres); sources evaluated at the cell centres (the volume centroids,
//! so the cell integral of the source is exact to O(h²) on every cell shape); errors
//! ψ_h − ψ(C_P) in the volume-weighted L2 norm (also split into cells with a boundary face
//! and the others), h = N^(−1/3), order = log(e₁/e₂)/log(h₁/h₂) between the two finest levels.
//! Problems ([`Problem`]), explicit parts (non-orthogonal and skew corrections, deferred
//! convection corrections) iterated to convergence:
//!
//! * Poisson −∇²ψ = f;
//! * steady convection–diffusion ∇·(u ψ) − Γ ∇²ψ = f with a divergence-free
//!   u = (1 + y/2, 0.6 + 0.4 z, 0.4 + 0.3 x), Γ = 0.5, face flux S_f·u(C_f);
//! * steady pure convection ∇·(u ψ) = f, same u, inletOutlet boundaries (ψ(C_f) where the
//!   flux enters, zero gradient where it leaves).
//!
//! Acceptance ([`acceptance`], asserted on hexahedra, tetrahedra and polyhedra), with these
//! scheme keywords (the granfoam extensions for skewed meshes, see README "Schemes"):
//!
//! | requirement | problem | fvSchemes entries |
//! |---|---|---|
//! | laplacian ≥ 1.8 | Poisson | `laplacianSchemes Gauss linear skewCorrected`, `gradSchemes leastSquares quadratic` |
//! | linear convection ≥ 1.8 | convection–diffusion | `divSchemes Gauss skewCorrected linear grad(psi)`, `grad(psi) leastSquares quadratic`, laplacian as above |
//! | upwind ≥ 0.9 | pure convection | `divSchemes Gauss upwind` |
//!
//! Upwind in convection–diffusion (laplacian as above) is asserted ≥ 0.9 on the fine levels
//! only ([`upwind_conv_diff`]: its coarse levels are pre-asymptotic). OpenFOAM's schemes
//! (`corrected` with `Gauss linear` or `leastSquares`, plain `linear`), `boundaryCorrected`
//! with `leastSquares faceCentred`, and plain `linear` convection with the skew-corrected
//! laplacian are reported alongside ([`reference`]): they are first order on tetrahedra and
//! polyhedra (skewness), and OpenFOAM's drop towards first order on hexahedra whose
//! distortion reaches the boundary (its patch-normal boundary delta).
//!
//! Tests: `mms_hex`, `mms_tet`, `mms_poly` (coarse levels, part of `cargo test`) assert the
//! acceptance orders on each mesh kind; `mms_fine_hex`, `mms_fine_tet`, `mms_fine_poly` are the
//! fine study (three levels, release: `cargo test --release --test mms -- --ignored
//! --nocapture`, about 70 minutes on one core in all). `gradients_exact` and
//! `skew_schemes_exact_for_linear_fields` check the exactness properties the orders rest on.

use granfoam::discretisation::{ConvectionScheme, GradScheme, LaplacianScheme};
use granfoam::fields::bc::hooks::set_flux;
use granfoam::fields::bc::inlet_outlet::InletOutlet;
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

/// Mesh family of the unit box.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Family {
    /// Interior points moved by independent uniform random offsets of up to ±α h per
    /// component (a fresh draw per level: not a smooth family).
    Random(f64),
    /// Smooth mapping, mesh lines orthogonal to the boundary ([`smooth_orthogonal`]).
    Smooth(f64),
    /// Smooth mapping, boundary points sliding along the boundary so that mesh lines meet
    /// it at an angle ([`smooth_oblique`]).
    Oblique(f64),
}

/// x' = x + a sin(πx) cos(2πy) cos(2πz) and cyclic permutations: boundary points stay on
/// their faces and mesh lines meet the boundary at right angles.
fn smooth_orthogonal(p: Vec3, a: f64) -> Vec3 {
    use std::f64::consts::PI;
    let (x, y, z) = (p.x, p.y, p.z);
    Vec3::new(
        x + a * (PI * x).sin() * (2.0 * PI * y).cos() * (2.0 * PI * z).cos(),
        y + a * (PI * y).sin() * (2.0 * PI * z).cos() * (2.0 * PI * x).cos(),
        z + a * (PI * z).sin() * (2.0 * PI * x).cos() * (2.0 * PI * y).cos(),
    )
}

/// x' = x + a sin(πx) sin(2π(y + z) + 0.3) and cyclic permutations: each coordinate keeps
/// its own boundary planes, but ∂x'/∂y ≠ 0 on y = 0, so mesh lines cross the boundary
/// obliquely (boundary cells are non-orthogonal to their patch faces).
fn smooth_oblique(p: Vec3, a: f64) -> Vec3 {
    use std::f64::consts::PI;
    let (x, y, z) = (p.x, p.y, p.z);
    Vec3::new(
        x + a * (PI * x).sin() * (2.0 * PI * (y + z) + 0.3).sin(),
        y + a * (PI * y).sin() * (2.0 * PI * (z + x) + 0.3).sin(),
        z + a * (PI * z).sin() * (2.0 * PI * (x + y) + 0.3).sin(),
    )
}

/// The (n+1)³ lattice points of a family.
fn lattice(n: usize, family: Family) -> Vec<Vec3> {
    let h = 1.0 / n as f64;
    let mut rng = Rng(20_191_212 ^ (n as u64).wrapping_mul(0x1234_5678_9ABC));
    let mut pts = Vec::with_capacity((n + 1).pow(3));
    for k in 0..=n {
        for j in 0..=n {
            for i in 0..=n {
                let p = Vec3::new(i as f64 * h, j as f64 * h, k as f64 * h);
                let d = Vec3::new(rng.next(), rng.next(), rng.next());
                pts.push(match family {
                    Family::Random(alpha) => {
                        let interior = [i, j, k].iter().all(|&c| c > 0 && c < n);
                        if interior {
                            p + (d * 2.0 - Vec3::new(1.0, 1.0, 1.0)) * (alpha * h)
                        } else {
                            p
                        }
                    }
                    Family::Smooth(a) => smooth_orthogonal(p, a),
                    Family::Oblique(a) => smooth_oblique(p, a),
                });
            }
        }
    }
    pts
}

fn make_mesh(kind: Kind, n: usize, family: Family) -> PolyMesh {
    let points = lattice(n, family);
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

/// One discretised problem.
#[derive(Clone, Copy, Debug)]
enum Problem {
    /// −∇²ψ = f.
    Poisson {
        lap: LaplacianScheme,
        grad: GradScheme,
    },
    /// ∇·(u ψ) − Γ ∇²ψ = f.
    ConvDiff {
        conv: ConvectionScheme,
        lap: LaplacianScheme,
        grad: GradScheme,
        gamma: f64,
    },
    /// ∇·(u ψ) = f (pure convection; the values on outflow faces are not used by upwind).
    Convection { conv: ConvectionScheme },
}

/// Errors of one solution: volume-weighted L2 over all cells, over the cells with a
/// boundary face, over the others.
#[derive(Clone, Copy, Debug, Default)]
struct Errors {
    all: f64,
    boundary: f64,
    interior: f64,
}

/// Outer (deferred-correction) iterations allowed.
const MAX_OUTER: usize = 300;

struct Case {
    mesh: PolyMesh,
    geo: Geometry,
    addr: Arc<LduAddressing>,
    on_boundary: Vec<bool>,
}

impl Case {
    fn new(kind: Kind, n: usize, family: Family) -> Self {
        let mesh = make_mesh(kind, n, family);
        let geo = Geometry::new(&mesh);
        let addr = Arc::new(LduAddressing::from_mesh(&mesh));
        let mut on_boundary = vec![false; mesh.n_cells];
        for f in mesh.n_internal_faces()..mesh.n_faces() {
            on_boundary[mesh.owner[f] as usize] = true;
        }
        Case {
            mesh,
            geo,
            addr,
            on_boundary,
        }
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

    fn errors(&self, psi: &GeoField<f64>) -> Errors {
        let (mut e2, mut vt) = ([0.0; 2], [0.0; 2]);
        for c in 0..self.mesh.n_cells {
            let v = self.geo.cell_volumes[c];
            let d = psi.internal[c] - psi_exact(&self.geo.cell_centres[c]);
            let b = self.on_boundary[c] as usize;
            e2[b] += v * d * d;
            vt[b] += v;
        }
        Errors {
            all: ((e2[0] + e2[1]) / (vt[0] + vt[1])).sqrt(),
            boundary: (e2[1] / vt[1]).sqrt(),
            interior: (e2[0] / vt[0].max(1e-300)).sqrt(),
        }
    }

    fn h(&self) -> f64 {
        (self.mesh.n_cells as f64).powf(-1.0 / 3.0)
    }

    /// Solve `build(psi) x = b` to convergence of the explicit parts (outer iterations);
    /// the number of iterations, 0 when they did not converge.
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
        for it in 1..=MAX_OUTER {
            let m = build(psi);
            let (a, b) = m.component_system(0, &self.mesh);
            let before = psi.internal.clone();
            solver.solve(&a, &mut psi.internal, &b);
            psi.correct_bcs(&self.mesh, &self.geo);
            if psi.internal.iter().any(|x| !x.is_finite()) {
                return 0;
            }
            let change = psi
                .internal
                .iter()
                .zip(&before)
                .fold(0.0f64, |a, (x, y)| a.max((x - y).abs()));
            if change < 1e-10 * scale {
                return it;
            }
        }
        0
    }

    /// The problem's matrix for the current `p` (including the source).
    fn matrix(&self, problem: Problem, p: &GeoField<f64>) -> FvMatrix<f64> {
        match problem {
            Problem::Poisson { lap, grad } => {
                let gamma = vec![1.0; self.mesh.n_faces()];
                let src: Vec<f64> = self.geo.cell_centres.iter().map(lap_exact).collect();
                let mut m =
                    fvm::laplacian_with(&self.addr, &self.mesh, &self.geo, &gamma, p, lap, grad);
                m.add_volume_source(&src, &self.geo); // laplacian(ψ) == ∇²ψ
                m
            }
            Problem::ConvDiff {
                conv,
                lap,
                grad,
                gamma: diffusivity,
            } => {
                let gamma = vec![diffusivity; self.mesh.n_faces()];
                let phi: Vec<f64> = (0..self.mesh.n_faces())
                    .map(|f| velocity(&self.geo.face_centres[f]).dot(&self.geo.face_areas[f]))
                    .collect();
                let src: Vec<f64> = self
                    .geo
                    .cell_centres
                    .iter()
                    .map(|x| velocity(x).dot(&grad_exact(x)) - diffusivity * lap_exact(x))
                    .collect();
                let mut m = fvm::div(&self.addr, &self.mesh, &self.geo, &phi, p, conv);
                m.add_scaled(
                    &fvm::laplacian_with(&self.addr, &self.mesh, &self.geo, &gamma, p, lap, grad),
                    -1.0,
                );
                m.add_volume_source(&src, &self.geo);
                m
            }
            Problem::Convection { conv } => {
                let phi = self.flux();
                // ∇·(u ψ) = u·∇ψ: u is divergence-free
                let src: Vec<f64> = self
                    .geo
                    .cell_centres
                    .iter()
                    .map(|x| velocity(x).dot(&grad_exact(x)))
                    .collect();
                let mut m = fvm::div(&self.addr, &self.mesh, &self.geo, &phi, p, conv);
                m.add_volume_source(&src, &self.geo);
                m
            }
        }
    }

    /// Face fluxes S_f·u(C_f).
    fn flux(&self) -> Vec<f64> {
        (0..self.mesh.n_faces())
            .map(|f| velocity(&self.geo.face_centres[f]).dot(&self.geo.face_areas[f]))
            .collect()
    }

    /// ψ = 0 inside, inletOutlet with inletValue ψ(C_f) on the boundary (pure convection:
    /// the value is fixed where the flux enters, zero-gradient where it leaves).
    fn inlet_outlet_field(&self) -> GeoField<f64> {
        let mut psi = self.field();
        let inlet = psi.boundary[0].clone();
        psi.bcs[0] = Box::new(InletOutlet::new(&inlet));
        set_flux(&mut psi, &self.mesh, &self.flux());
        psi.correct_bcs(&self.mesh, &self.geo);
        psi
    }

    fn run(&self, problem: Problem) -> Errors {
        let mut psi = match problem {
            Problem::Convection { .. } => self.inlet_outlet_field(),
            _ => self.field(),
        };
        let symmetric = matches!(problem, Problem::Poisson { .. });
        if self.solve(&mut psi, symmetric, |p| self.matrix(problem, p)) == 0 {
            println!("  outer iterations did not converge: {problem:?}");
            let nan = f64::NAN;
            return Errors {
                all: nan,
                boundary: nan,
                interior: nan,
            };
        }
        self.errors(&psi)
    }
}

// ---------------------------------------------------------------- study

/// A named problem with its required order (None: reported only).
type Row = (&'static str, Problem, Option<f64>);

const OF_LAPLACIAN: LaplacianScheme = LaplacianScheme::Corrected;
const SKEW_LAPLACIAN: LaplacianScheme = LaplacianScheme::SkewCorrected;
const QUADRATIC: GradScheme = GradScheme::LEAST_SQUARES_QUADRATIC;

/// The acceptance problems and their required orders, with the scheme keywords that reach
/// them on every mesh kind (hexahedra, tetrahedra, polyhedra):
///
/// * laplacian ≥ 1.8: `laplacianSchemes Gauss linear skewCorrected` (non-orthogonal,
///   boundary non-orthogonal and skewness corrections) with `gradSchemes leastSquares
///   quadratic` for its correction gradient;
/// * linear convection ≥ 1.8: `divSchemes Gauss skewCorrected linear grad(psi)` with
///   `grad(psi) leastSquares quadratic`, in ∇·(u ψ) − Γ ∇²ψ = f (laplacian as above);
/// * upwind ≥ 0.9: `divSchemes Gauss upwind` in pure convection ∇·(u ψ) = f (inletOutlet
///   boundaries: no diffusion, so nothing hides or pollutes the upwind error).
fn acceptance() -> Vec<Row> {
    vec![
        (
            "laplacian skewCorrected, leastSquares quadratic",
            Problem::Poisson {
                lap: SKEW_LAPLACIAN,
                grad: QUADRATIC,
            },
            Some(1.8),
        ),
        (
            "conv-diff skewCorrected linear (+ laplacian as above)",
            conv_diff(ConvectionScheme::SkewCorrectedLinear(QUADRATIC)),
            Some(1.8),
        ),
        (
            "convection upwind (inletOutlet)",
            Problem::Convection {
                conv: ConvectionScheme::Upwind,
            },
            Some(0.9),
        ),
    ]
}

/// ∇·(u ψ) − Γ ∇²ψ = f with convection `c` and the acceptance laplacian.
fn conv_diff(c: ConvectionScheme) -> Problem {
    Problem::ConvDiff {
        conv: c,
        lap: SKEW_LAPLACIAN,
        grad: QUADRATIC,
        gamma: GAMMA,
    }
}

/// Upwind in convection–diffusion, asserted on the fine levels only: with Γ = 0.5 the upwind
/// numerical diffusion |u| h/2 is a sizeable part of Γ on coarse levels and the observed
/// order climbs to 1 from below (0.77 between n = 4 and 8 on tetrahedra, 0.88 between 8 and
/// 16).
fn upwind_conv_diff() -> Row {
    (
        "conv-diff upwind (+ laplacian as above)",
        conv_diff(ConvectionScheme::Upwind),
        Some(0.9),
    )
}

/// Reported only: OpenFOAM's schemes (corrected laplacian, plain linear interpolation), the
/// boundary correction alone, plain linear convection with the skew-corrected laplacian.
fn reference() -> Vec<Row> {
    let of_conv = |c| Problem::ConvDiff {
        conv: c,
        lap: OF_LAPLACIAN,
        grad: GradScheme::LEAST_SQUARES,
        gamma: GAMMA,
    };
    vec![
        (
            "OpenFOAM: laplacian corrected, Gauss linear",
            Problem::Poisson {
                lap: OF_LAPLACIAN,
                grad: GradScheme::GAUSS_LINEAR,
            },
            None,
        ),
        (
            "OpenFOAM: laplacian corrected, leastSquares",
            Problem::Poisson {
                lap: OF_LAPLACIAN,
                grad: GradScheme::LEAST_SQUARES,
            },
            None,
        ),
        (
            "OpenFOAM: conv-diff linear (lap. corrected, lsq)",
            of_conv(ConvectionScheme::Linear),
            None,
        ),
        (
            "OpenFOAM: conv-diff upwind (lap. corrected, lsq)",
            of_conv(ConvectionScheme::Upwind),
            None,
        ),
        (
            "laplacian boundaryCorrected, lsq faceCentred",
            Problem::Poisson {
                lap: LaplacianScheme::BoundaryCorrected,
                grad: GradScheme::LEAST_SQUARES_FACE_CENTRED,
            },
            None,
        ),
        (
            "conv-diff linear (lap. skewCorrected)",
            conv_diff(ConvectionScheme::Linear),
            None,
        ),
    ]
}

/// Reported only: the other convection schemes with the skew-corrected laplacian.
fn other_schemes() -> Vec<Row> {
    vec![
        (
            "conv-diff linearUpwind quadratic (lap. skewCorrected)",
            conv_diff(ConvectionScheme::LinearUpwind(QUADRATIC)),
            None,
        ),
        (
            "conv-diff limitedLinear 1 (lap. skewCorrected)",
            conv_diff(ConvectionScheme::LimitedLinear {
                k: 1.0,
                grad: GradScheme::GAUSS_LINEAR,
            }),
            None,
        ),
        (
            "conv-diff vanLeer (lap. skewCorrected)",
            conv_diff(ConvectionScheme::VanLeer {
                grad: GradScheme::GAUSS_LINEAR,
            }),
            None,
        ),
    ]
}

fn order(e0: f64, e1: f64, h0: f64, h1: f64) -> f64 {
    (e0 / e1).ln() / (h0 / h1).ln()
}

/// Errors of `rows` on every level, printed as a table (all cells, cells with a boundary
/// face, the others); returns the orders between the two finest levels.
fn study(
    kind: Kind,
    family: Family,
    levels: &[usize],
    rows: &[Row],
) -> Vec<(String, f64, Option<f64>)> {
    let mut table: Vec<(f64, usize, Vec<Errors>)> = Vec::new();
    for &n in levels {
        let t = std::time::Instant::now();
        let case = Case::new(kind, n, family);
        let (no, vmin) = quality(&case.mesh, &case.geo);
        assert!(vmin > 0.0, "{kind:?} n={n}: inverted cell");
        let errs = rows.iter().map(|(_, p, _)| case.run(*p)).collect();
        println!(
            "{kind:?} {family:?} n={n}: {} cells, max non-orthogonality {no:.1} deg ({:.1} s)",
            case.mesh.n_cells,
            t.elapsed().as_secs_f64()
        );
        table.push((case.h(), case.mesh.n_cells, errs));
    }
    println!("\n{kind:?} mesh, {family:?}");
    println!(
        "{:<56} {:>6} {:>10} {:>5} {:>10} {:>5} {:>10} {:>5}",
        "problem", "cells", "L2", "order", "L2 bnd", "order", "L2 int", "order"
    );
    let mut finest = Vec::new();
    for (pi, (name, _, need)) in rows.iter().enumerate() {
        for (li, (h, nc, e)) in table.iter().enumerate() {
            let o = |f: fn(&Errors) -> f64| {
                if li == 0 {
                    f64::NAN
                } else {
                    let (h0, _, e0) = &table[li - 1];
                    order(f(&e0[pi]), f(&e[pi]), *h0, *h)
                }
            };
            let (oa, ob, oi) = (o(|e| e.all), o(|e| e.boundary), o(|e| e.interior));
            println!(
                "{:<56} {:>6} {:>10.4e} {:>5.2} {:>10.4e} {:>5.2} {:>10.4e} {:>5.2}",
                name, nc, e[pi].all, oa, e[pi].boundary, ob, e[pi].interior, oi
            );
            if li == table.len() - 1 {
                finest.push((name.to_string(), oa, *need));
            }
        }
    }
    finest
}

/// Orders below their requirement, as messages.
fn failures(kind: Kind, family: Family, orders: &[(String, f64, Option<f64>)]) -> Vec<String> {
    orders
        .iter()
        .filter_map(|(name, order, need)| {
            let need = (*need)?;
            (order.is_nan() || *order < need)
                .then(|| format!("{kind:?} {family:?} {name}: order {order:.2} < {need}"))
        })
        .collect()
}

/// Study every (kind, family, levels) with `rows` and assert the required orders.
fn run_studies(cases: &[(Kind, Family, &[usize])], rows: &[Row]) {
    let mut fails = Vec::new();
    for &(kind, family, levels) in cases {
        let o = study(kind, family, levels, rows);
        fails.extend(failures(kind, family, &o));
    }
    assert!(fails.is_empty(), "{}", fails.join("\n"));
}

const SMOOTH: Family = Family::Smooth(0.04);
const OBLIQUE: Family = Family::Oblique(0.04);
const RANDOM: Family = Family::Random(0.1);

/// The acceptance rows that need outer iterations (laplacian, convection–diffusion) and the
/// upwind row, apart: the upwind row is one linear solve, cheap on finer levels.
fn split_acceptance() -> (Vec<Row>, Vec<Row>) {
    acceptance()
        .into_iter()
        .partition(|(_, p, _)| !matches!(p, Problem::Convection { .. }))
}

/// Hexahedra whose distortion reaches the boundary (OpenFOAM's patch-normal delta alone is
/// first order there): laplacian and linear convection on n = 4, 8; upwind on n = 32, 64
/// (one linear solve per level, about 20 s of CPU in a debug build). Upwind on hexahedra
/// climbs to first order slowly: 0.80 between n = 4 and 8, 0.85 between 8 and 16, 0.90
/// between 16 and 32, 0.93 between 32 and 64.
#[test]
fn mms_hex() {
    let (second, upwind) = split_acceptance();
    run_studies(&[(Kind::Hex, OBLIQUE, &[4, 8])], &second);
    run_studies(&[(Kind::Hex, OBLIQUE, &[32, 64])], &upwind);
}

/// Tetrahedra, n = 4, 8.
#[test]
fn mms_tet() {
    run_studies(&[(Kind::Tet, OBLIQUE, &[4, 8])], &acceptance());
}

/// Polyhedra (square pyramids), n = 4, 8, the `Smooth` family: on `Oblique` polyhedra the
/// laplacian's order between n = 4 and 8 is still pre-asymptotic (1.74); `mms_fine_poly`
/// asserts it on the fine levels.
#[test]
fn mms_poly() {
    run_studies(&[(Kind::Poly, SMOOTH, &[4, 8])], &acceptance());
}

/// Gradients: `faceCentred` and `quadratic` least squares are exact for linear fields,
/// `quadratic` also for quadratic fields in every cell with an accepted fit (interior cells
/// always); OpenFOAM's `leastSquares` is not exact at boundary cells of tetrahedra.
#[test]
fn gradients_exact() {
    let lin = |x: &Vec3| 1.0 + 2.0 * x.x - x.y + 0.5 * x.z;
    let quad = |x: &Vec3| lin(x) + x.x * x.x + 2.0 * x.y * x.z - 0.5 * x.z * x.z;
    let dquad = |x: &Vec3| Vec3::new(2.0 + 2.0 * x.x, -1.0 + 2.0 * x.z, 0.5 + 2.0 * x.y - x.z);
    for kind in [Kind::Hex, Kind::Tet, Kind::Poly] {
        let c = Case::new(kind, 3, OBLIQUE);
        let with = |f: &dyn Fn(&Vec3) -> f64| {
            let mut psi = c.field();
            for i in 0..c.mesh.n_cells {
                psi.internal[i] = f(&c.geo.cell_centres[i]);
            }
            let p = &c.mesh.patches[0];
            psi.boundary[0] = p.range().map(|fc| f(&c.geo.face_centres[fc])).collect();
            psi
        };
        let max_err =
            |psi: &GeoField<f64>, g: GradScheme, exact: &dyn Fn(&Vec3) -> Vec3, interior: bool| {
                let gr = granfoam::fvc::grad_with(&c.mesh, &c.geo, psi, g);
                (0..c.mesh.n_cells)
                    .filter(|&i| !interior || !c.on_boundary[i])
                    .map(|i| (gr[i] - exact(&c.geo.cell_centres[i])).norm())
                    .fold(0.0f64, f64::max)
            };
        let glin = |_: &Vec3| Vec3::new(2.0, -1.0, 0.5);
        let psi = with(&lin);
        for g in [GradScheme::LEAST_SQUARES_FACE_CENTRED, QUADRATIC] {
            let e = max_err(&psi, g, &glin, false);
            assert!(
                e < 1e-9,
                "{kind:?} {g:?}: linear field, gradient error {e:e}"
            );
        }
        let e = max_err(&with(&quad), QUADRATIC, &dquad, true);
        assert!(
            e < 1e-8,
            "{kind:?}: quadratic field, interior gradient error {e:e}"
        );
        if kind == Kind::Tet {
            let e = max_err(&psi, GradScheme::LEAST_SQUARES, &glin, false);
            assert!(
                e > 1e-3,
                "{kind:?}: OpenFOAM's leastSquares exact at the boundary? {e:e}"
            );
        }
    }
}

/// On tetrahedra, for a linear field: the `boundaryCorrected` and `skewCorrected` snGrad are
/// exact on every face (OpenFOAM's `corrected` is not on boundary faces), and the
/// skew-corrected linear interpolation and convection face values are ψ(C_f) (plain
/// `linear` is not).
#[test]
fn skew_schemes_exact_for_linear_fields() {
    use granfoam::fvc::sn_grad;
    let lin = |x: &Vec3| 1.0 + 2.0 * x.x - x.y + 0.5 * x.z;
    let glin = Vec3::new(2.0, -1.0, 0.5);
    let c = Case::new(Kind::Tet, 3, OBLIQUE);
    let mut psi = c.field();
    for i in 0..c.mesh.n_cells {
        psi.internal[i] = lin(&c.geo.cell_centres[i]);
    }
    let p = &c.mesh.patches[0];
    psi.boundary[0] = p.range().map(|f| lin(&c.geo.face_centres[f])).collect();
    let max_err = |scheme: LaplacianScheme, g: GradScheme| {
        let sg = sn_grad(&c.mesh, &c.geo, &psi, scheme, g);
        (0..c.mesh.n_faces())
            .map(|f| {
                let n = c.geo.face_areas[f] / c.geo.face_areas[f].norm();
                (sg[f] - n.dot(&glin)).abs()
            })
            .fold(0.0f64, f64::max)
    };
    for scheme in [LaplacianScheme::BoundaryCorrected, SKEW_LAPLACIAN] {
        for g in [GradScheme::LEAST_SQUARES_FACE_CENTRED, QUADRATIC] {
            let e = max_err(scheme, g);
            assert!(
                e < 1e-9,
                "{scheme:?} {g:?}: linear field, snGrad error {e:e}"
            );
        }
    }
    let e = max_err(
        LaplacianScheme::Corrected,
        GradScheme::LEAST_SQUARES_FACE_CENTRED,
    );
    assert!(
        e > 1e-2,
        "OpenFOAM's corrected exact on boundary faces? {e:e}"
    );
}

/// The fine study's rows: the acceptance problems, upwind in convection–diffusion (also
/// asserted) and the reference problems (reported).
fn fine_rows() -> Vec<Row> {
    let mut rows = acceptance();
    rows.push(upwind_conv_diff());
    rows.extend(reference());
    rows
}

/// Hexahedra on the fine levels n = 16, 32, 64, release only (`cargo test --release --test
/// mms -- --ignored --nocapture`; about 35 minutes on one shared core). The `Random`
/// hexahedra are perturbed independently per level (not a smooth family: kept as a
/// robustness case); the other families are smooth mappings of the same lattices.
#[test]
#[ignore = "fine study, release: about 35 minutes"]
fn mms_fine_hex() {
    run_studies(
        &[
            (Kind::Hex, RANDOM, &[16, 32, 64]),
            (Kind::Hex, SMOOTH, &[16, 32, 64]),
            (Kind::Hex, OBLIQUE, &[16, 32, 64]),
        ],
        &fine_rows(),
    );
}

/// Tetrahedra on the fine levels n = 8, 16, 32 (up to 196 608 cells), release only.
#[test]
#[ignore = "fine study, release: about 25 minutes"]
fn mms_fine_tet() {
    run_studies(
        &[
            (Kind::Tet, SMOOTH, &[8, 16, 32]),
            (Kind::Tet, OBLIQUE, &[8, 16, 32]),
        ],
        &fine_rows(),
    );
}

/// Polyhedra on the fine levels n = 8, 16, 32 (up to 98 304 cells), release only.
#[test]
#[ignore = "fine study, release: about 12 minutes"]
fn mms_fine_poly() {
    run_studies(
        &[
            (Kind::Poly, SMOOTH, &[8, 16, 32]),
            (Kind::Poly, OBLIQUE, &[8, 16, 32]),
        ],
        &fine_rows(),
    );
}

/// The other convection schemes (no requirement: a report; fails only if an outer iteration
/// does not converge), release only.
#[test]
#[ignore = "report, minutes in release"]
fn mms_other_schemes_release() {
    let rows: Vec<Row> = other_schemes()
        .into_iter()
        .map(|(n, p, _)| (n, p, Some(0.0)))
        .collect();
    run_studies(
        &[
            (Kind::Hex, OBLIQUE, &[8, 16, 32]),
            (Kind::Tet, OBLIQUE, &[4, 8, 16]),
            (Kind::Poly, SMOOTH, &[4, 8, 16]),
        ],
        &rows,
    );
}
