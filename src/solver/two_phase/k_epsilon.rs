//! Gas-phase k–ε: OpenFOAM's `kEpsilon` (Launder & Spalding 1974) on the continuous phase
//! of a two-fluid run, weighted by the phase's α ρ as twoPhaseEulerFoam's phase RAS models
//! (α = α_c, ρ = ρ_c, U = U_c, φ the gas flux, ν = μ_c/ρ_c):
//!
//! ```text
//! ∂(αρk)/∂t + ∇·(αρφ k) − k [∂(αρ)/∂t + ∇·(αρφ)] − ∇·(αρ (ν + ν_t/σ_k) ∇k)
//!     = αρ G − ⅔ αρ (∇·U) k − αρ ε
//! ∂(αρε)/∂t + ∇·(αρφ ε) − ε [∂(αρ)/∂t + ∇·(αρφ)] − ∇·(αρ (ν + ν_t/σ_ε) ∇ε)
//!     = C₁ αρ G ε/k − (⅔ C₁ − C₃) αρ (∇·U) ε − C₂ αρ ε²/k
//! G = ν_t dev(2 sym ∇U) : ∇U = ν_t (2 D:D − ⅔ (tr D)²),   ν_t = C_μ k²/ε
//! ```
//!
//! with OpenFOAM's defaults C_μ 0.09, C₁ 1.44, C₂ 1.92, C₃ 0, σ_k 1.0, σ_ε 1.3 (a
//! `kEpsilonCoeffs` dictionary of the RAS entry overrides them). The destruction terms are
//! implicit (ε/k and ε²/k lagged), the ⅔ ∇·U terms implicit where they are sinks; upwind
//! convection by the gas mass flux; k and ε bounded below by OpenFOAM's kMin = √VSMALL and
//! epsilonMin = VSMALL.
//!
//! Wall functions on the patches whose `epsilon` condition is `epsilonWallFunction`
//! (OpenFOAM's standard high-Reynolds forms, κ = 0.41, E = 9.8): in each wall cell, with y
//! the normal distance of its centre to the wall face and averaged over its wall faces,
//!
//! ```text
//! ε = C_μ^¾ k^{3/2} / (κ y),   G = (ν + ν_t,w) |∂U/∂n|_w C_μ^¼ k^½ / (κ y)
//! ν_t,w = ν (y⁺ κ / ln(E y⁺) − 1) for y⁺ = C_μ^¼ k^½ y / ν above y⁺_lam = 11.53, else 0
//! ```
//!
//! ε is fixed in those cells (the equation's row set to it, OpenFOAM's setValues), and the
//! gas momentum takes α ρ (ν + ν_t,w) as its viscosity on the wall faces (nutkWallFunction);
//! `kqRWallFunction` is a zero gradient. The turbulent heat flux (alphat) is not modelled:
//! the gas energy equation keeps its molecular conductivity.

use super::solver::{TwoPhaseCase, TwoPhaseState};
use crate::discretisation::{ConvectionScheme, LaplacianScheme};
use crate::fields::GeoField;
use crate::fvm;
use crate::io::foam::{Dict, FoamError};
use crate::matrix::FvMatrix;
use crate::models::coeffs;
use crate::solver::log::RunLog;

/// OpenFOAM's kMin = √VSMALL.
pub const K_MIN: f64 = 1.0e-150;
/// OpenFOAM's epsilonMin = VSMALL.
pub const EPSILON_MIN: f64 = 1.0e-300;
const KAPPA: f64 = 0.41;
const E_LOG: f64 = 9.8;

/// The model constants.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KEpsilonCoeffs {
    /// C_μ.
    pub cmu: f64,
    /// C₁.
    pub c1: f64,
    /// C₂.
    pub c2: f64,
    /// C₃.
    pub c3: f64,
    /// σ_k.
    pub sigmak: f64,
    /// σ_ε.
    pub sigma_eps: f64,
}

impl Default for KEpsilonCoeffs {
    fn default() -> Self {
        KEpsilonCoeffs {
            cmu: 0.09,
            c1: 1.44,
            c2: 1.92,
            c3: 0.0,
            sigmak: 1.0,
            sigma_eps: 1.3,
        }
    }
}

impl KEpsilonCoeffs {
    /// From the `RAS` dictionary: the defaults, overridden by `kEpsilonCoeffs` entries.
    pub fn read(ras: &Dict) -> Result<Self, FoamError> {
        let mut c = KEpsilonCoeffs::default();
        if let Some(d) = ras.sub_dict("kEpsilonCoeffs") {
            for (key, slot) in [
                ("Cmu", &mut c.cmu),
                ("C1", &mut c.c1),
                ("C2", &mut c.c2),
                ("C3", &mut c.c3),
                ("sigmak", &mut c.sigmak),
                ("sigmaEps", &mut c.sigma_eps),
            ] {
                if let Some(v) = d.opt_scalar(key)? {
                    *slot = v;
                }
            }
            for (key, v) in [
                ("Cmu", c.cmu),
                ("sigmak", c.sigmak),
                ("sigmaEps", c.sigma_eps),
            ] {
                if v <= 0.0 {
                    return Err(coeffs::out_of_range(d, key, v, "> 0"));
                }
            }
        }
        Ok(c)
    }

    /// ν_t = C_μ k²/ε (0 where ε vanishes).
    pub fn nut(&self, k: f64, eps: f64) -> f64 {
        if eps > 0.0 {
            self.cmu * k * k / eps
        } else {
            0.0
        }
    }

    /// y⁺ of a wall cell.
    pub fn y_plus(&self, k: f64, y: f64, nu: f64) -> f64 {
        self.cmu.powf(0.25) * k.max(0.0).sqrt() * y / nu
    }

    /// ν_t at a wall face (nutkWallFunction).
    pub fn nut_wall(&self, k: f64, y: f64, nu: f64) -> f64 {
        let yp = self.y_plus(k, y, nu);
        if yp > Y_PLUS_LAM {
            nu * (yp * KAPPA / (E_LOG * yp).ln() - 1.0)
        } else {
            0.0
        }
    }

    /// ε of a wall cell (epsilonWallFunction).
    pub fn epsilon_wall(&self, k: f64, y: f64) -> f64 {
        self.cmu.powf(0.75) * k.max(0.0).powf(1.5) / (KAPPA * y)
    }
}

/// OpenFOAM's y⁺_lam for κ = 0.41, E = 9.8: where y⁺ = ln(E y⁺)/κ.
pub const Y_PLUS_LAM: f64 = 11.53;

/// k, ε and ν_t of the gas.
pub struct GasKEpsilon {
    /// The constants.
    pub coeffs: KEpsilonCoeffs,
    /// `k.<gas>`.
    pub k: GeoField<f64>,
    /// `epsilon.<gas>`.
    pub epsilon: GeoField<f64>,
    /// ν_t per cell.
    pub nut: Vec<f64>,
    /// ν_t on the wall-function faces (face index, value).
    pub nut_wall: Vec<(usize, f64)>,
    /// Wall-function faces: (face, patch, owner cell, normal distance of the cell centre).
    walls: Vec<(usize, usize, usize, f64)>,
}

impl GasKEpsilon {
    /// From the fields read at the start time.
    pub fn new(
        coeffs: KEpsilonCoeffs,
        k: GeoField<f64>,
        epsilon: GeoField<f64>,
        case: &TwoPhaseCase,
    ) -> Self {
        let mesh = &case.mesh;
        let geo = &case.geo;
        let mut walls = vec![];
        for (pi, p) in mesh.patches.iter().enumerate() {
            if epsilon.bcs[pi].type_name() != "epsilonWallFunction" {
                continue;
            }
            for f in p.range() {
                let c = mesh.owner[f] as usize;
                let s = geo.face_areas[f];
                let n = s / s.norm().max(1e-300);
                let y = (geo.face_centres[f] - geo.cell_centres[c]).dot(&n).abs();
                if y > 0.0 {
                    walls.push((f, pi, c, y));
                }
            }
        }
        let nut = k
            .internal
            .iter()
            .zip(&epsilon.internal)
            .map(|(&k, &e)| coeffs.nut(k, e))
            .collect();
        let mut t = GasKEpsilon {
            coeffs,
            k,
            epsilon,
            nut,
            nut_wall: vec![],
            walls,
        };
        t.update_nut_wall(case.setup.phases[case.c()].mu, &case_rho_c(case));
        t
    }

    fn update_nut_wall(&mut self, mu: f64, rho: &dyn Fn(usize) -> f64) {
        self.nut_wall = self
            .walls
            .iter()
            .map(|&(f, _, c, y)| (f, self.coeffs.nut_wall(self.k.internal[c], y, mu / rho(c))))
            .collect();
    }
}

fn case_rho_c(case: &TwoPhaseCase) -> impl Fn(usize) -> f64 + '_ {
    let rho = case.setup.phases[case.c()].rho;
    move |_| rho
}

/// Solve k and ε once with the current gas velocity and flux (the end of the final outer
/// iteration, OpenFOAM's turbOnFinalIterOnly), then ν_t.
#[allow(clippy::too_many_arguments)]
pub fn solve_k_epsilon(
    case: &TwoPhaseCase,
    st: &mut TwoPhaseState,
    rho_c: &[f64],
    rho_c_faces: &[f64],
    dt: f64,
    log: &mut RunLog,
) -> Result<(), FoamError> {
    let mesh = &case.mesh;
    let geo = &case.geo;
    let c = case.c();
    let ph = &case.setup.phases[c];
    let n = mesh.n_cells;
    let (g, _) = case.velocity_gradient(&st.u[c]);
    let af = super::solver::face_alpha(case, st);
    let mass: Vec<f64> = case
        .relative(&st.phi[c])
        .iter()
        .zip(&af)
        .zip(rho_c_faces)
        .map(|((p, a), r)| p * (1.0 - a) * r)
        .collect();
    let dv = crate::fvc::div_flux(mesh, geo, &mass);
    let Some(turb) = st.k_eps.as_mut() else {
        return Ok(());
    };
    let co = turb.coeffs;
    let ra = ph.residual_alpha;
    let alpha_c = |cell: usize| {
        let a = 1.0 - st.alpha.internal[cell].clamp(0.0, 1.0);
        a.max(ra)
    };
    // production and the wall-cell values
    let mut prod = vec![0.0; n];
    for cell in 0..n {
        let (tr, dd) = super::solver::strain_invariants(&g[cell]);
        prod[cell] = turb.nut[cell] * (2.0 * dd - 2.0 / 3.0 * tr * tr).max(0.0);
    }
    let nu = |cell: usize| ph.mu / rho_c[cell];
    let mut wall_eps = vec![0.0; n];
    let mut wall_g = vec![0.0; n];
    let mut wall_w = vec![0.0; n];
    for &(f, pi, cell, y) in &turb.walls {
        let k = turb.k.internal[cell];
        let nuw = co.nut_wall(k, y, nu(cell));
        // |∂U/∂n| at the wall from the cell's velocity relative to the wall's
        let uw = st.u[c].boundary[pi]
            .get(f - mesh.patches[pi].start)
            .copied()
            .unwrap_or_default();
        let s = geo.face_areas[f];
        let nrm = s / s.norm().max(1e-300);
        let du = st.u[c].internal[cell] - uw;
        let du_t = du - nrm * du.dot(&nrm);
        let mag_grad = du_t.norm() / y;
        wall_w[cell] += 1.0;
        wall_eps[cell] += co.epsilon_wall(k, y);
        wall_g[cell] +=
            (nu(cell) + nuw) * mag_grad * co.cmu.powf(0.25) * k.max(0.0).sqrt() / (KAPPA * y);
    }
    for cell in 0..n {
        if wall_w[cell] > 0.0 {
            wall_eps[cell] /= wall_w[cell];
            prod[cell] = wall_g[cell] / wall_w[cell];
        }
    }
    let base = |field: &GeoField<f64>, sigma: f64, nut: &[f64]| -> FvMatrix<f64> {
        let old = field.old_values().to_vec();
        let mut m: FvMatrix<f64> = FvMatrix::new(case.addr.clone(), mesh);
        for cell in 0..n {
            let v = geo.cell_volumes[cell];
            let cap = alpha_c(cell) * rho_c[cell] / dt;
            m.ldu.diag[cell] = cap * v;
            m.source[cell] = cap * v * old[cell];
        }
        m.add_scaled(
            &fvm::div(
                &case.addr,
                mesh,
                geo,
                &mass,
                field,
                ConvectionScheme::Upwind,
            ),
            1.0,
        );
        let neg: Vec<f64> = dv.iter().map(|x| -x).collect();
        m.add_sp(&neg, geo);
        let diff: Vec<f64> = (0..n)
            .map(|cell| alpha_c(cell) * rho_c[cell] * (nu(cell) + nut[cell] / sigma))
            .collect();
        let diff_f = crate::fvc::interpolate(mesh, geo, &diff);
        m.add_scaled(
            &fvm::laplacian(
                &case.addr,
                mesh,
                geo,
                &diff_f,
                field,
                LaplacianScheme::Uncorrected,
                None,
            ),
            -1.0,
        );
        m
    };
    // ε
    let mut m = base(&turb.epsilon, co.sigma_eps, &turb.nut);
    let mut src = vec![0.0; n];
    for cell in 0..n {
        let v = geo.cell_volumes[cell];
        let ar = alpha_c(cell) * rho_c[cell];
        let k = turb.k.internal[cell].max(K_MIN);
        let e = turb.epsilon.internal[cell].max(EPSILON_MIN);
        let tr = g[cell][0] + g[cell][4] + g[cell][8];
        src[cell] += co.c1 * ar * prod[cell] * e / k;
        let div_coeff = (2.0 / 3.0 * co.c1 - co.c3) * ar * tr;
        if div_coeff > 0.0 {
            m.ldu.diag[cell] += div_coeff * v;
        } else {
            src[cell] -= div_coeff * e;
        }
        m.ldu.diag[cell] += co.c2 * ar * e / k * v;
    }
    m.add_volume_source(&src, geo);
    let name = format!("epsilon.{}", ph.name);
    // relaxationFactors equations epsilon.<phase> (epsEqn.relax(), before the wall cells'
    // values are fixed); k–ε is solved in the final outer iteration only
    let w = super::solver::relaxation_factor(&case.solution, "equations", &name, true);
    if w < 1.0 {
        crate::solver::piso::relax_matrix(&mut m, &turb.epsilon, mesh, w);
    }
    let (mut mm, mut b) = m.component_system(0, mesh);
    // the wall cells' ε fixed (setValues)
    for cell in 0..n {
        if wall_w[cell] == 0.0 {
            continue;
        }
        let val = wall_eps[cell];
        for (f, owner) in case.addr.faces_of(cell) {
            let partner = if owner {
                case.addr.upper[f]
            } else {
                case.addr.lower[f]
            } as usize;
            if owner {
                b[partner] -= mm.lower[f] * val;
                mm.lower[f] = 0.0;
                mm.upper[f] = 0.0;
            } else {
                b[partner] -= mm.upper[f] * val;
                mm.upper[f] = 0.0;
                mm.lower[f] = 0.0;
            }
        }
        b[cell] = mm.diag[cell] * val;
    }
    let controls = case.solution.solver(&name)?;
    let perf = case
        .solvers
        .solve(&mm, &mut turb.epsilon.internal, &b, &controls, &name, &name)?;
    log.line(&perf.to_string());
    for cell in 0..n {
        if wall_w[cell] > 0.0 {
            turb.epsilon.internal[cell] = wall_eps[cell];
        }
        turb.epsilon.internal[cell] = turb.epsilon.internal[cell].max(EPSILON_MIN);
    }
    turb.epsilon.correct_bcs(mesh, geo);
    // k
    let mut m = base(&turb.k, co.sigmak, &turb.nut);
    let mut src = vec![0.0; n];
    for cell in 0..n {
        let v = geo.cell_volumes[cell];
        let ar = alpha_c(cell) * rho_c[cell];
        let k = turb.k.internal[cell].max(K_MIN);
        let e = turb.epsilon.internal[cell];
        let tr = g[cell][0] + g[cell][4] + g[cell][8];
        src[cell] += ar * prod[cell];
        let div_coeff = 2.0 / 3.0 * ar * tr;
        if div_coeff > 0.0 {
            m.ldu.diag[cell] += div_coeff * v;
        } else {
            src[cell] -= div_coeff * k;
        }
        m.ldu.diag[cell] += ar * e / k * v;
    }
    m.add_volume_source(&src, geo);
    let name = format!("k.{}", ph.name);
    let w = super::solver::relaxation_factor(&case.solution, "equations", &name, true);
    if w < 1.0 {
        crate::solver::piso::relax_matrix(&mut m, &turb.k, mesh, w);
    }
    let (mm, b) = m.component_system(0, mesh);
    let controls = case.solution.solver(&name)?;
    let perf = case
        .solvers
        .solve(&mm, &mut turb.k.internal, &b, &controls, &name, &name)?;
    log.line(&perf.to_string());
    for x in turb.k.internal.iter_mut() {
        *x = x.max(K_MIN);
    }
    turb.k.correct_bcs(mesh, geo);
    for cell in 0..n {
        turb.nut[cell] = co.nut(turb.k.internal[cell], turb.epsilon.internal[cell]);
    }
    turb.update_nut_wall(ph.mu, &|cell| rho_c[cell]);
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wall_functions_follow_the_log_law() {
        let c = KEpsilonCoeffs::default();
        let nu = 1.5e-5;
        // u_τ from k: u_τ = C_μ^¼ √k; y⁺ = u_τ y/ν; ν_t,w makes the wall stress
        // (ν + ν_t,w) U/y equal u_τ² when U = u_τ ln(E y⁺)/κ (the log law)
        let k: f64 = 0.5;
        let y = 0.01;
        let ut = c.cmu.powf(0.25) * k.sqrt();
        let yp = c.y_plus(k, y, nu);
        assert!((yp - ut * y / nu).abs() < 1e-12 * yp);
        let u = ut * (E_LOG * yp).ln() / KAPPA;
        let tau = (nu + c.nut_wall(k, y, nu)) * u / y;
        assert!((tau / (ut * ut) - 1.0).abs() < 1e-12, "{tau} {}", ut * ut);
        // below y⁺_lam: laminar
        assert_eq!(c.nut_wall(k, 1e-6, nu), 0.0);
        // ε_w = u_τ³/(κ y)
        assert!((c.epsilon_wall(k, y) - ut.powi(3) / (KAPPA * y)).abs() < 1e-12);
        // ν_t = C_μ k²/ε
        assert!((c.nut(2.0, 0.5) - 0.09 * 8.0).abs() < 1e-15);
    }

    #[test]
    fn coefficients_are_read_and_checked() {
        let d = crate::models::test_util::dict(
            "RASModel kEpsilon; kEpsilonCoeffs { C1 1.5; sigmaEps 1.2; }",
        );
        let c = KEpsilonCoeffs::read(&d).unwrap();
        assert_eq!((c.c1, c.sigma_eps, c.cmu, c.c2), (1.5, 1.2, 0.09, 1.92));
        let d = crate::models::test_util::dict("kEpsilonCoeffs { Cmu -1; }");
        let e = KEpsilonCoeffs::read(&d).unwrap_err().to_string();
        assert!(e.contains("Cmu"), "{e}");
    }
}
