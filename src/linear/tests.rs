//! Cross-solver tests: selection from fvSolution, residual normalisation, thread-count
//! independence, non-convergence.

use super::csr::{Loaded, Op};
use super::par::Partials;
use super::test_util::*;
use super::*;
use crate::case::control::FvSolution;
use crate::io::foam::parse_str;
use crate::matrix::{LduAddressing, LduMatrix};
use std::sync::Arc;

fn fv_solution(entries: &str) -> FvSolution {
    let text = format!("FoamFile {{ version 2.0; format ascii; class dictionary; object fvSolution; }}\nsolvers\n{{\n{entries}\n}}\n");
    FvSolution {
        dict: parse_str(&text, "system/fvSolution").unwrap().dict,
    }
}

#[test]
fn norm_factor_is_openfoams_on_a_hand_example() {
    // 3 cells in a row: A = [[4,-1,0],[-2,5,-1],[0,-3,6]], x = (1,2,3), b = (1,1,1)
    let addr = Arc::new(LduAddressing::new(3, vec![0, 1], vec![1, 2]));
    let mut m = LduMatrix::new(addr);
    m.diag = vec![4.0, 5.0, 6.0];
    m.upper = vec![-1.0, -1.0];
    m.lower = vec![-2.0, -3.0];
    let x = [1.0, 2.0, 3.0];
    let b = [1.0, 1.0, 1.0];
    // A x = (2, 5, 12); x̄ = 2; sumA = (3, 2, 3); A x̄ = (6, 4, 6)
    // n = (|2-6| + |1-6|) + (|5-4| + |1-4|) + (|12-6| + |1-6|) = 9 + 4 + 11 = 24
    let mut p = Partials::default();
    let mut l = Loaded::default();
    l.load(&m, &mut p);
    let op = Op::new(l.csr.as_ref().unwrap());
    let mut ax = [0.0; 3];
    op.amul(&x, &mut ax, &mut p);
    assert_eq!(ax, [2.0, 5.0, 12.0]);
    assert_eq!(op.norm_factor(&x, &b, &ax, &mut p), 24.0 + 1e-20);
    assert_eq!(m.norm_factor(&x, &b, &ax), 24.0 + 1e-20);
    // initial residual Σ|b − Ax| / n = (1 + 4 + 11) / 24
    let mut s = Pcg::new(
        "T",
        PcgParams {
            convergence: Convergence {
                max_iter: 0,
                min_iter: 0,
                tolerance: 0.0,
                rel_tol: 0.0,
            },
            preconditioner: PreconditionerKind::None,
        },
    );
    // symmetric variant for PCG: lower = upper
    m.lower = m.upper.clone();
    let mut x2 = x;
    let perf = s.solve(&m, &mut x2, &b);
    // A x = (2, 6, 16); sumA = (3, 3, 5), A x̄ = (6, 6, 10)
    // n = (4 + 5) + (0 + 5) + (6 + 9) = 29; |b − A x| = 1 + 5 + 15 = 21
    assert_eq!(perf.initial_residual, 21.0 / (29.0 + 1e-20));
    // as in OpenFOAM (a do-while loop), maxIter 0 still does one iteration
    assert_eq!(perf.n_iterations, 1);
}

fn all_solvers(symmetric: bool) -> Vec<(&'static str, String)> {
    let tol = "tolerance 1e-10; relTol 0; maxIter 5000;";
    let both = [
        ("GAMG-GS", "solver GAMG; smoother GaussSeidel;"),
        (
            "GAMG-symGS",
            "solver GAMG; smoother symGaussSeidel; nPreSweeps 1;",
        ),
        (
            "smooth-symGS",
            "solver smoothSolver; smoother symGaussSeidel; nSweeps 2;",
        ),
        ("smooth-GS", "solver smoothSolver; smoother GaussSeidel;"),
    ];
    let sym = [
        ("PCG-DIC", "solver PCG; preconditioner DIC;"),
        ("GAMG-DICGS", "solver GAMG; smoother DICGaussSeidel;"),
        (
            "PBiCGStab-DIC",
            "solver PBiCGStab; preconditioner { preconditioner DIC; }",
        ),
        ("smooth-DIC", "solver smoothSolver; smoother DIC;"),
        (
            "PCG-GAMG",
            "solver PCG; preconditioner { preconditioner GAMG; smoother GaussSeidel; }",
        ),
        (
            "PCG-GAMG-word",
            "solver PCG; preconditioner GAMG; smoother symGaussSeidel; nVcycles 1;",
        ),
    ];
    let asym = [
        ("PBiCG-DILU", "solver PBiCG; preconditioner DILU;"),
        ("PBiCGStab-DILU", "solver PBiCGStab; preconditioner DILU;"),
        ("GAMG-DILU", "solver GAMG; smoother DILU;"),
        (
            "smooth-DILUGS",
            "solver smoothSolver; smoother DILUGaussSeidel;",
        ),
    ];
    let extra: &[(&str, &str)] = if symmetric { &sym } else { &asym };
    both.iter()
        .chain(extra.iter())
        .map(|(l, e)| (*l, format!("x {{ {e} {tol} }}")))
        .collect()
}

#[test]
fn every_solver_from_fvsolution_converges_to_the_reference() {
    for (m, sym) in [
        (poisson_box(10, 8, 7).0, true),
        (convection_diffusion(10, 8, 7, 20.0).0, false),
    ] {
        assert_eq!(m.symmetric(), sym);
        let xr = reference_field(m.n());
        let b = rhs_of(&m, &xr);
        for (label, entry) in all_solvers(sym) {
            let c = fv_solution(&entry).solver("x").unwrap();
            let mut s = select(&c, "x", &m).unwrap_or_else(|e| panic!("{label}: {e}"));
            let mut x = vec![0.0; m.n()];
            let perf = s.solve(&m, &mut x, &b);
            assert!(
                perf.converged && perf.final_residual < 1e-10,
                "{label}: {perf}"
            );
            assert!(
                rel_err(&x, &xr) < 1e-6,
                "{label}: error {}",
                rel_err(&x, &xr)
            );
        }
    }
}

#[test]
fn results_do_not_depend_on_the_thread_count() {
    // large enough for several smoother blocks and parallel chunks (test sizes are small)
    // and small enough for the two-thread team (TEAM_MIN..PAR_MIN rows: two halves)
    for (m, sym) in [
        (poisson_box(20, 18, 16).0, true),
        (convection_diffusion(20, 18, 16, 10.0).0, false),
        (poisson_box(8, 8, 6).0, true),
        (convection_diffusion(8, 8, 6, 10.0).0, false),
    ] {
        let b = rhs_of(&m, &reference_field(m.n()));
        for (label, entry) in all_solvers(sym) {
            let entry = entry
                .replace("tolerance 1e-10", "tolerance 1e-8")
                .replace("maxIter 5000", "maxIter 300");
            let c = fv_solution(&entry).solver("x").unwrap();
            let run = |t: usize| {
                with_threads(t, || {
                    let mut s = select(&c, "x", &m).unwrap();
                    let mut x = vec![0.0; m.n()];
                    let p1 = s.solve(&m, &mut x, &b);
                    // a second solve reuses workspace and agglomeration
                    let p2 = s.solve(&m, &mut x, &b);
                    (x, p1, p2)
                })
            };
            let (x1, a1, b1) = run(1);
            let (x2, a2, b2) = run(2);
            assert_eq!(a1, a2, "{label}");
            assert_eq!(b1, b2, "{label}");
            assert!(
                x1.iter().zip(&x2).all(|(u, v)| u.to_bits() == v.to_bits()),
                "{label}: solutions differ between 1 and 2 threads"
            );
        }
    }
}

#[test]
fn non_convergence_is_a_value() {
    let (m, b) = poisson_box(10, 10, 10);
    for entry in [
        "x { solver GAMG; smoother GaussSeidel; tolerance 1e-14; relTol 0; maxIter 2; }",
        "x { solver PCG; preconditioner DIC; tolerance 1e-14; relTol 0; maxIter 2; }",
        "x { solver PBiCGStab; preconditioner DIC; tolerance 1e-14; relTol 0; maxIter 2; }",
        "x { solver smoothSolver; smoother GaussSeidel; tolerance 1e-14; relTol 0; maxIter 2; }",
    ] {
        let c = fv_solution(entry).solver("x").unwrap();
        let mut s = select(&c, "x", &m).unwrap();
        let mut x = vec![0.0; m.n()];
        let perf = s.solve(&m, &mut x, &b);
        assert!(!perf.converged, "{entry}: {perf}");
        assert_eq!(perf.n_iterations, 2);
        assert!(perf.final_residual.is_finite() && perf.final_residual < perf.initial_residual);
    }
    // relTol stops early and counts as converged; minIter forces iterations
    let c = fv_solution("x { solver PCG; preconditioner DIC; tolerance 0; relTol 0.1; }")
        .solver("x")
        .unwrap();
    let mut x = vec![0.0; m.n()];
    let perf = select(&c, "x", &m).unwrap().solve(&m, &mut x, &b);
    assert!(perf.converged && perf.final_residual < 0.1 * perf.initial_residual);
    let c = fv_solution("x { solver PCG; preconditioner DIC; tolerance 1; minIter 3; }")
        .solver("x")
        .unwrap();
    let mut x = vec![0.0; m.n()];
    let perf = select(&c, "x", &m).unwrap().solve(&m, &mut x, &b);
    assert_eq!(perf.n_iterations, 3);
}

#[test]
fn bad_names_are_errors_listing_the_valid_ones() {
    let (sym, _) = poisson_box(3, 3, 3);
    let (asym, _) = convection_diffusion(3, 3, 3, 5.0);
    let cases: [(&LduMatrix, &str, &str); 9] = [
        (&sym, "x { solver PCGG; preconditioner DIC; }", "unknown symmetric matrix solver 'PCGG' for field 'x' (valid: GAMG, PBiCGStab, PCG, smoothSolver)"),
        (&asym, "x { solver PCG; preconditioner DIC; }", "unknown asymmetric matrix solver 'PCG' for field 'x' (valid: GAMG, PBiCG, PBiCGStab, smoothSolver)"),
        (&sym, "x { solver diagonal; }", "unknown symmetric matrix solver 'diagonal' for field 'x' (valid: GAMG, PBiCGStab, PCG, smoothSolver)"),
        (&sym, "x { solver PCG; preconditioner DICC; }", "unknown symmetric matrix preconditioner 'DICC' for field 'x' (valid: DIC, FDIC, diagonal, none)"),
        (&asym, "x { solver PBiCGStab; preconditioner DIC; }", "unknown asymmetric matrix preconditioner 'DIC' for field 'x' (valid: DILU, diagonal, none)"),
        (&sym, "x { solver smoothSolver; smoother Jacobi; }", "unknown symmetric matrix smoother 'Jacobi' for field 'x' (valid: GaussSeidel, symGaussSeidel, DIC, FDIC, DICGaussSeidel, nonBlockingGaussSeidel)"),
        (&asym, "x { solver GAMG; smoother DICGaussSeidel; }", "unknown asymmetric matrix smoother 'DICGaussSeidel' for field 'x' (valid: GaussSeidel, symGaussSeidel, DILU, DILUGaussSeidel, nonBlockingGaussSeidel)"),
        (&sym, "x { solver GAMG; smoother GaussSeidel; agglomerator faceAreaPairs; }", "unknown symmetric matrix agglomerator 'faceAreaPairs' for field 'x' (valid: faceAreaPair, algebraicPair)"),
        (&sym, "x { solver PBiCGStab; preconditioner GAMG; }", "the GAMG preconditioner is provided by granfoam for solver PCG only (field 'x'; valid here: DIC, FDIC, diagonal, none; or use solver GAMG)"),
    ];
    for (m, entry, msg) in cases {
        let c = fv_solution(entry).solver("x").unwrap();
        let e = select(&c, "x", m).err().unwrap().to_string();
        assert!(e.contains(msg), "{e}");
        assert!(e.starts_with("system/fvSolution:"), "location missing: {e}");
    }
    // a missing preconditioner is reported with the keyword
    let c = fv_solution("x { solver PCG; }").solver("x").unwrap();
    let e = select(&c, "x", &sym).err().unwrap().to_string();
    assert!(e.contains("preconditioner"), "{e}");
    // a diagonal matrix gets the diagonal solver, whatever the entry
    let mut diag = sym.clone();
    diag.upper.fill(0.0);
    diag.lower.fill(0.0);
    let c = fv_solution("x { solver PCG; preconditioner DIC; }")
        .solver("x")
        .unwrap();
    let mut x = vec![0.0; sym.n()];
    let b = vec![1.0; sym.n()];
    let perf = select(&c, "x", &diag).unwrap().solve(&diag, &mut x, &b);
    assert!(perf.converged && perf.n_iterations == 0);
    assert_eq!(x[0], 1.0 / diag.diag[0]);
    assert_eq!(
        perf.to_string(),
        "diagonal:  Solving for x, Initial residual = 0, Final residual = 0, No Iterations 0"
    );
}

#[test]
fn gamg_preconditioned_pcg_takes_fewer_iterations_than_dic() {
    // OpenFOAM's `preconditioner GAMG` in PCG: each iteration is nVcycles V-cycles
    let (m, _) = poisson_box(24, 20, 16);
    let b = rhs_of(&m, &reference_field(m.n()));
    let run = |entry: &str| {
        let c = fv_solution(entry).solver("x").unwrap();
        let mut x = vec![0.0; m.n()];
        let perf = select(&c, "x", &m).unwrap().solve(&m, &mut x, &b);
        assert!(perf.converged, "{entry}: {perf}");
        perf
    };
    let tol = "tolerance 1e-9; relTol 0; maxIter 1000;";
    let dic = run(&format!("x {{ solver PCG; preconditioner DIC; {tol} }}"));
    let gamg = run(&format!("x {{ solver GAMG; smoother GaussSeidel; {tol} }}"));
    let pg = run(&format!(
        "x {{ solver PCG; preconditioner {{ preconditioner GAMG; smoother GaussSeidel; }} {tol} }}"
    ));
    let pg1 = run(&format!(
        "x {{ solver PCG; preconditioner {{ preconditioner GAMG; smoother GaussSeidel; \
         nVcycles 1; }} {tol} }}"
    ));
    assert!(
        pg.to_string().starts_with("GAMGPCG:  Solving for x,"),
        "{pg}"
    );
    assert!(4 * pg.n_iterations < dic.n_iterations, "{pg} vs {dic}");
    // two V-cycles a preconditioning: more V-cycles per iteration, fewer iterations
    assert!(pg.n_iterations < pg1.n_iterations, "{pg} vs {pg1}");
    eprintln!("{dic}\n{gamg}\n{pg}\n{pg1}");
    // a bad nVcycles is an error naming the entry
    let c = fv_solution(
        "x { solver PCG; preconditioner { preconditioner GAMG; smoother GaussSeidel; \
         nVcycles 0; } tolerance 1e-6; }",
    )
    .solver("x")
    .unwrap();
    let e = select(&c, "x", &m).err().unwrap().to_string();
    assert!(e.contains("'nVcycles' must be >= 1, found 0"), "{e}");
}

/// A cyclic-like coupling between the first and last cell of each x-row:
/// result[P] += c · x[N].
struct Pairs {
    pairs: Vec<(usize, usize, f64)>,
}

impl crate::matrix::LduInterface for Pairs {
    fn add_product(&self, x: &[f64], result: &mut [f64]) {
        for &(p, n, c) in &self.pairs {
            result[p] += c * x[n];
        }
    }
}

#[test]
fn interfaces_take_part_in_every_solver() {
    let (nx, ny, nz) = (10, 8, 7);
    let (mut m, _) = poisson_box(nx, ny, nz);
    let mut pairs = vec![];
    for r in 0..ny * nz {
        let (a, b) = (r * nx, r * nx + nx - 1);
        // same sign as the off-diagonal coefficients, balanced on the diagonal
        pairs.push((a, b, 0.5));
        pairs.push((b, a, 0.5));
        m.diag[a] -= 0.5;
        m.diag[b] -= 0.5;
    }
    m.interfaces.push(Arc::new(Pairs { pairs }));
    let xr = reference_field(m.n());
    let b = rhs_of(&m, &xr);
    for (label, entry) in all_solvers(true) {
        let c = fv_solution(&entry).solver("x").unwrap();
        let mut s = select(&c, "x", &m).unwrap();
        let mut x = vec![0.0; m.n()];
        let perf = s.solve(&m, &mut x, &b);
        assert!(perf.converged, "{label}: {perf}");
        assert!(
            rel_err(&x, &xr) < 1e-6,
            "{label}: error {}",
            rel_err(&x, &xr)
        );
    }
}

#[test]
fn dilu_on_a_matrix_with_equal_lower_and_upper_is_dic() {
    // a momentum matrix at zero flux has equal coefficients: OpenFOAM stores it asymmetric
    // and accepts DILU, which on equal coefficients is DIC
    let (sym, b) = poisson_box(4, 4, 4);
    let solve = |entry: &str| {
        let c = fv_solution(entry).solver("x").unwrap();
        let mut x = vec![0.0; sym.n()];
        let perf = select(&c, "x", &sym).unwrap().solve(&sym, &mut x, &b);
        (x, perf.n_iterations)
    };
    let dic = solve("x { solver PBiCGStab; preconditioner DIC; tolerance 1e-10; relTol 0; }");
    let dilu = solve("x { solver PBiCGStab; preconditioner DILU; tolerance 1e-10; relTol 0; }");
    assert_eq!(dic, dilu);
    let dic = solve("x { solver smoothSolver; smoother DIC; tolerance 1e-10; relTol 0; }");
    let dilu = solve("x { solver smoothSolver; smoother DILU; tolerance 1e-10; relTol 0; }");
    assert_eq!(dic, dilu);
}
