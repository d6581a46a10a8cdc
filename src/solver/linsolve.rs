//! Solve one scalar system with the solver fvSolution names for the field. Solver objects
//! (workspace, GAMG agglomeration) are kept per field and control set and reused every
//! time step.

use crate::case::SolverControls;
use crate::io::foam::FoamError;
use crate::linear::{self, LinearSolver, SolverPerformance};
use crate::matrix::LduMatrix;
use std::collections::{HashMap, HashSet};
use std::sync::{Arc, Condvar, Mutex};

/// The cached solvers, and the keys of those out for [`SolverCache::prepare_addressing`].
#[derive(Default)]
struct Solvers {
    map: HashMap<String, Box<dyn LinearSolver>>,
    preparing: HashSet<String>,
}

/// Linear solvers of a run, by field and fvSolution entry.
#[derive(Default)]
pub struct SolverCache {
    solvers: Mutex<Solvers>,
    /// Signalled when a solver out for preparation is back.
    back: Condvar,
    /// OpenFOAM's `faceAreaPair` weights of the mesh's internal faces, given to every GAMG
    /// created ([`SolverCache::set_face_weights`]).
    face_weights: Mutex<Option<Arc<Vec<f64>>>>,
}

impl SolverCache {
    /// The mesh whose face areas GAMG's `faceAreaPair` agglomerates on (OpenFOAM's: the
    /// geometry, not the matrix). Set once at the start of a run: a GAMG builds its
    /// agglomeration on its first solve and keeps it (a re-stitched mesh's GAMG keeps its cell
    /// agglomeration, see [`crate::linear::Gamg`]). A solver created later on a mesh with
    /// another number of faces falls back to the matrix coefficients (`algebraicPair`'s).
    pub fn set_face_weights(&self, face_areas: &[crate::mesh::Vec3], n_internal_faces: usize) {
        *self.face_weights.lock().unwrap_or_else(|e| e.into_inner()) = Some(Arc::new(
            linear::face_area_pair_weights(face_areas, n_internal_faces),
        ));
    }

    /// Forget every solver (the matrix pattern changed: a re-stitched mesh).
    pub fn clear(&self) {
        self.solvers
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .map
            .clear();
    }

    /// Every cached solver does ahead the work of its next solve that depends on the
    /// addressing `addr` alone ([`linear::LinearSolver::prepare_addressing`]: GAMG's coarse
    /// levels of a re-stitched mesh), e.g. beside another field's solve. Each solver is taken
    /// out of the cache for it, one at a time, so solves of other fields go on meanwhile; a
    /// solve that wants one while it is out waits for it (never makes a fresh one: results
    /// do not depend on the timing), and one out for a solve is passed over.
    pub fn prepare_addressing(&self, addr: &crate::matrix::LduAddressing) {
        let keys: Vec<String> = self
            .solvers
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .map
            .keys()
            .cloned()
            .collect();
        for key in keys {
            let taken = {
                let mut g = self.solvers.lock().unwrap_or_else(|e| e.into_inner());
                let s = g.map.remove(&key);
                if s.is_some() {
                    g.preparing.insert(key.clone());
                }
                s
            };
            if let Some(mut s) = taken {
                s.prepare_addressing(addr);
                let mut g = self.solvers.lock().unwrap_or_else(|e| e.into_inner());
                g.preparing.remove(&key);
                g.map.entry(key).or_insert(s);
                drop(g);
                self.back.notify_all();
            }
        }
    }

    /// Solve `m x = b` for `field` with `controls` (entry `entry` of fvSolution's solvers).
    pub fn solve(
        &self,
        m: &LduMatrix,
        x: &mut [f64],
        b: &[f64],
        controls: &SolverControls,
        field: &str,
        entry: &str,
    ) -> Result<SolverPerformance, FoamError> {
        // the kind of matrix is part of the key: a matrix that was diagonal (or symmetric)
        // on one call may not be on the next (a field at rest that starts to move)
        let kind = if m.upper.iter().chain(&m.lower).all(|&v| v == 0.0) {
            "diagonal"
        } else if m.symmetric() {
            "symmetric"
        } else {
            "asymmetric"
        };
        let key = format!("{field}/{entry}/{}/{kind}", m.n());
        // the solver is taken out of the map for the solve, so that solves of other fields
        // (a vector's components) can run at the same time
        let taken = {
            let mut g = self.solvers.lock().unwrap_or_else(|e| e.into_inner());
            loop {
                if let Some(s) = g.map.remove(&key) {
                    break Some(s);
                }
                if !g.preparing.contains(&key) {
                    break None;
                }
                g = self.back.wait(g).unwrap_or_else(|e| e.into_inner());
            }
        };
        let mut solver = match taken {
            Some(s) => s,
            None => linear::select_with(
                controls,
                field,
                m,
                self.face_weights
                    .lock()
                    .unwrap_or_else(|e| e.into_inner())
                    .clone(),
            )
            .map_err(|e| {
                FoamError::content(
                    controls.dict.location("solver"),
                    strip_location(&e.to_string()),
                )
            })?,
        };
        let perf = solve_about_mean(solver.as_mut(), m, x, b);
        self.solvers
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .map
            .insert(key, solver);
        Ok(perf)
    }
}

/// Solve the components of a vector equation (those of `directions`) for `u`'s internal
/// values, each as its own scalar system with the solver of fvSolution's `entry` (cached as
/// `<name>x`, `<name>y`, `<name>z`). The components are independent systems and are solved
/// side by side (a small mesh is below the size where the kernels themselves go parallel);
/// each is solved exactly as alone, so the result does not depend on the number of threads.
/// The performance lines are logged in component order. Boundary values are not corrected.
/// `plus`: a volume source added to `m`'s (bit for bit as `FvMatrix::add_volume_source`,
/// without a copy of `m`).
#[allow(clippy::too_many_arguments)]
pub fn solve_components(
    cache: &SolverCache,
    m: &crate::matrix::FvMatrix<crate::mesh::Vec3>,
    plus: Option<(&[crate::mesh::Vec3], &crate::mesh::Geometry)>,
    u: &mut crate::fields::GeoField<crate::mesh::Vec3>,
    mesh: &crate::mesh::PolyMesh,
    directions: [bool; 3],
    controls: &SolverControls,
    (name, entry): (&str, &str),
    log: &mut crate::solver::log::RunLog,
) -> Result<(), FoamError> {
    use rayon::prelude::*;
    let ks: Vec<usize> = (0..3).filter(|&k| directions[k]).collect();
    let internal = &u.internal;
    // the components side by side (rayon): the team is held, so their kernels run on one
    // thread each
    let solved: Vec<Result<(Vec<f64>, String), FoamError>> = crate::linear::team::reserve(|| {
        ks.par_iter()
            .map(|&k| {
                let (mk, bk) = match plus {
                    Some((su, geo)) => m.component_system_plus(k, mesh, su, geo),
                    None => m.component_system(k, mesh),
                };
                let mut x: Vec<f64> = internal.iter().map(|v| v[k]).collect();
                let cname = format!("{name}{}", ["x", "y", "z"][k]);
                let perf = cache.solve(&mk, &mut x, &bk, controls, &cname, entry)?;
                Ok((x, perf.to_string()))
            })
            .collect()
    });
    for (&k, r) in ks.iter().zip(solved) {
        let (x, line) = r?;
        log.line(&line);
        for (v, xi) in u.internal.iter_mut().zip(&x) {
            v[k] = *xi;
        }
    }
    Ok(())
}

/// Solve `m x = b` for the deviation of x from its mean when that mean dwarfs x's spread
/// (a pressure of 1e5 Pa that varies by a few Pa): x = x̄ + x′ with m x′ = b − m x̄. The
/// normalised residuals (OpenFOAM's, which measure A x − A x̄) are the same quantities, but
/// A x is no longer the difference of terms a thousand times larger than it, so their
/// round-off floor drops with it: the V1 drum's closed-domain p_rgh (about 1e5 Pa, pRefValue)
/// stalled at normalised residuals of 1.4e-7 to 1.8e-7 against a tolerance of 1e-7 and ran
/// GAMG to maxIter (200 cycles) in most final solves.
fn solve_about_mean(
    solver: &mut dyn LinearSolver,
    m: &LduMatrix,
    x: &mut [f64],
    b: &[f64],
) -> SolverPerformance {
    let n = x.len();
    if n == 0 {
        return solver.solve(m, x, b);
    }
    let mean = x.iter().sum::<f64>() / n as f64;
    let (lo, hi) = x
        .iter()
        .fold((f64::MAX, f64::MIN), |(l, h), &v| (l.min(v), h.max(v)));
    if !(mean.is_finite() && mean.abs() > 1e3 * (hi - lo)) {
        return solver.solve(m, x, b);
    }
    let xm = vec![mean; n];
    let mut am = vec![0.0; n];
    m.amul(&xm, &mut am);
    let bp: Vec<f64> = b.iter().zip(&am).map(|(bi, ai)| bi - ai).collect();
    for v in x.iter_mut() {
        *v -= mean;
    }
    let perf = solver.solve(m, x, &bp);
    for v in x.iter_mut() {
        *v += mean;
    }
    perf
}

/// The linear layer's messages already start with `file:line: `; keep them once.
fn strip_location(msg: &str) -> String {
    match msg.split_once(": ") {
        Some((loc, rest)) if loc.contains(':') && !loc.contains(' ') => rest.to_string(),
        _ => msg.to_string(),
    }
}

/// Select and run a solver once (no reuse).
pub fn solve_scalar(
    m: &LduMatrix,
    x: &mut [f64],
    b: &[f64],
    controls: &SolverControls,
    field: &str,
) -> Result<SolverPerformance, FoamError> {
    SolverCache::default().solve(m, x, b, controls, field, field)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::case::FvSolution;
    use crate::io::foam::parse_str;
    use crate::linear::test_util::poisson_box;

    #[test]
    fn a_large_common_level_leaves_the_residual_floor_where_the_variation_puts_it() {
        // a closed-domain pressure: Neumann Laplacian with a reference cell, the solution
        // 1e5 Pa plus variations of a few mPa (OpenFOAM's setReference: diag doubled, the
        // source raised by diag * value)
        let (mut m, _) = poisson_box(12, 10, 8);
        let n = m.n();
        // a pure Neumann operator (OpenFOAM's sign: negative diagonal), the row sums zero
        let rs = m.sum_mag_off_diag();
        for (d, r) in m.diag.iter_mut().zip(&rs) {
            *d = -r;
        }
        let exact: Vec<f64> = (0..n)
            .map(|i| 1e5 + 1e-3 * (0.7 * i as f64).sin())
            .collect();
        m.diag[0] *= 2.0;
        let mut b = vec![0.0; n];
        m.amul(&exact, &mut b);
        let text = "FoamFile { version 2.0; format ascii; class dictionary; object fvSolution; }\n\
                    solvers { p { solver GAMG; smoother DIC; tolerance 1e-9; relTol 0; maxIter 200; } }\n";
        let sol = FvSolution {
            dict: parse_str(text, "system/fvSolution").unwrap().dict,
        };
        let controls = sol.solver("p").unwrap();
        let cache = SolverCache::default();
        let mut x = vec![1e5; n];
        let perf = cache.solve(&m, &mut x, &b, &controls, "p", "p").unwrap();
        println!("{perf}");
        assert!(perf.converged, "{perf}");
        assert!(perf.n_iterations < 50, "{perf}");
        let err = x
            .iter()
            .zip(&exact)
            .fold(0.0f64, |a, (u, v)| a.max((u - v).abs()));
        assert!(err < 1e-7, "max error {err:e}");
    }

    /// A solve that wants a solver while `prepare_addressing` has it out (on another thread,
    /// as beside the Θ solve) waits for that one and never makes a fresh one, so results do
    /// not depend on the timing.
    #[test]
    fn a_solve_waits_for_its_solver_out_for_preparation() {
        use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
        struct Slow {
            solves: Arc<AtomicUsize>,
            out: Arc<AtomicBool>,
        }
        impl LinearSolver for Slow {
            fn solve(&mut self, _m: &LduMatrix, _x: &mut [f64], _b: &[f64]) -> SolverPerformance {
                self.solves.fetch_add(1, Ordering::SeqCst);
                SolverPerformance {
                    solver: "slow".into(),
                    field: "p".into(),
                    initial_residual: 0.0,
                    final_residual: 0.0,
                    n_iterations: 0,
                    converged: true,
                }
            }
            fn prepare_addressing(&mut self, _addr: &crate::matrix::LduAddressing) {
                self.out.store(true, Ordering::SeqCst);
                std::thread::sleep(std::time::Duration::from_millis(150));
            }
        }
        let (m, b) = poisson_box(4, 4, 2);
        let text = "FoamFile { version 2.0; format ascii; class dictionary; object fvSolution; }\n\
                    solvers { p { solver PCG; preconditioner DIC; tolerance 1e-9; relTol 0; } }\n";
        let sol = FvSolution {
            dict: parse_str(text, "system/fvSolution").unwrap().dict,
        };
        let controls = sol.solver("p").unwrap();
        let cache = SolverCache::default();
        let (solves, out) = (
            Arc::new(AtomicUsize::new(0)),
            Arc::new(AtomicBool::new(false)),
        );
        let kind = if m.symmetric() {
            "symmetric"
        } else {
            "asymmetric"
        };
        cache.solvers.lock().unwrap().map.insert(
            format!("p/p/{}/{kind}", m.n()),
            Box::new(Slow {
                solves: solves.clone(),
                out: out.clone(),
            }),
        );
        std::thread::scope(|sc| {
            sc.spawn(|| cache.prepare_addressing(&m.addr));
            while !out.load(Ordering::SeqCst) {
                std::thread::yield_now();
            }
            let mut x = vec![0.0; m.n()];
            let perf = cache.solve(&m, &mut x, &b, &controls, "p", "p").unwrap();
            assert_eq!(perf.solver, "slow", "a fresh solver was made: {perf}");
        });
        assert_eq!(solves.load(Ordering::SeqCst), 1);
        assert_eq!(cache.solvers.lock().unwrap().map.len(), 1);
        assert!(cache.solvers.lock().unwrap().preparing.is_empty());
    }
}

/// PIMPLE's `extrapolatePressure` (granfoam's own switch): the pressure at the end of the step
/// before the last one, with the last step's Δt, so that a step's first pressure solve can
/// start from p + (Δt/Δt⁰)(p − p⁰). Only the solver's starting vector changes.
#[derive(Debug, Clone, Default)]
pub struct PressureHistory(Option<(Vec<f64>, f64)>);

impl PressureHistory {
    /// At the start of a step of `dt`, `p` the pressure at the end of the last one: with `on`,
    /// the extrapolated starting vector (none on the first step), and `p` kept for the next
    /// step; without, nothing is kept.
    pub fn start_step(&mut self, p: &[f64], dt: f64, on: bool) -> Option<Vec<f64>> {
        if !on {
            self.0 = None;
            return None;
        }
        let guess = self.0.as_ref().map(|(p0, dt0)| {
            let r = dt / dt0;
            p.iter().zip(p0).map(|(a, b)| a + r * (a - b)).collect()
        });
        self.0 = Some((p.to_vec(), dt));
        guess
    }
}

#[cfg(test)]
mod pressure_history_tests {
    use super::PressureHistory;

    #[test]
    fn extrapolates_linearly_in_time_and_only_when_on() {
        let mut h = PressureHistory::default();
        assert_eq!(h.start_step(&[1.0, 2.0], 0.1, true), None);
        // p went 1 → 2 over Δt⁰ = 0.1; over Δt = 0.2 it is expected at 4
        let g = h.start_step(&[2.0, 2.0], 0.2, true).unwrap();
        assert!(
            (g[0] - 4.0).abs() < 1e-12 && (g[1] - 2.0).abs() < 1e-12,
            "{g:?}"
        );
        assert_eq!(h.start_step(&[3.0, 3.0], 0.2, false), None);
        assert_eq!(h.start_step(&[3.0, 3.0], 0.2, true), None);
    }
}
