//! Energy equations and the gas density of non-isothermal two-fluid runs (twoPhaseEulerFoam's
//! EEqns and pEqnComp, written in temperature with constant heat capacities):
//!
//! ```text
//! α_k ρ_k Cp_k (∂T_k/∂t + U_k·∇T_k) − ∇·(α_k κ_k ∇T_k) = H (T_o − T_k)        k = d, c
//! H = 6 max(α_d, α_r) κ_c Nu / d²,  Nu = 2 + 0.6 Re^½ Pr^⅓  (RanzMarshall)
//! ρ_c = ρ(p, T_c)   (perfectGas p/(R T), perfectFluid ρ0 + p/(R T), incompressiblePerfectGas pRef/(R T))
//! ∇·(α_d U_d + α_c U_c) = −(α_c/ρ_c) (∂ρ_c/∂t + U_c·∇ρ_c)   (gas continuity, particles incompressible)
//! ```
//!
//! The temperature form equals OpenFOAM's sensible-internal-energy form (hConst) up to the
//! pressure-change work Dp/Dt and the viscous heating, both left out (at constant pressure
//! α ρ Cv DT/Dt + p ∇·(αU) = α ρ Cp DT/Dt for a perfect gas). Discretisation: the
//! non-conservative form as the momentum equations, ρCp/Δt (α floored at the phase's
//! residualAlpha) + H implicit in the phase's own T, the partner's latest T explicit
//! (particles first, then the gas; the outer iterations couple them), convection with the
//! phase's mass flux: implicit upwind, and the scheme fvSchemes names for
//! `div(alphaRhoPhi.<phase>,e.<phase>)` as an explicit correction (the matrix stays an
//! M-matrix where a phase has almost no heat capacity), diffusion uncorrected. The gas density
//! comes from the current p and T_c, cells and boundary faces (an inlet's T gives the
//! density of the gas coming in). The compressibility source of the pressure equation is
//! (1/ρ_c) [α_c (ρ_c − ρ⁰_c)/Δt + Σ_f α_c,f φ_c,f (ρ_f − ρ_c)/V] explicit plus
//! (α_c ψ/ρ_c)(p − p*)/Δt implicit (ψ = ∂ρ/∂p), as OpenFOAM's pEqnComp.

use super::solver::{face_scalar, read_scalar, TwoPhaseCase, TwoPhaseState};
use crate::discretisation::{ConvectionScheme, LaplacianScheme};
use crate::fields::GeoField;
use crate::io::foam::FoamError;
use crate::matrix::FvMatrix;
use crate::solver::log::RunLog;
use crate::{fvc, fvm};
use std::path::Path;

/// The temperature fields and the gas density of a non-isothermal run.
pub struct Thermal {
    /// `T.<phase>`, indexed as the phases.
    pub t: [GeoField<f64>; 2],
    /// The gas density, cells and boundary faces \[kg/m³\].
    pub rho_c: GeoField<f64>,
    /// The gas density at the old time level (cells).
    pub rho_c_old: Vec<f64>,
    /// Whether the gas density depends on p or T (false: the constant of rhoConst).
    pub varies: bool,
}

impl TwoPhaseCase {
    /// The temperatures of a non-isothermal run from time directory `dir`, and the gas
    /// density from them and `p`.
    pub(super) fn read_thermal(
        &self,
        dir: &Path,
        p: &GeoField<f64>,
    ) -> Result<Option<Thermal>, FoamError> {
        if self.setup.energy.is_none() {
            return Ok(None);
        }
        let read = |n: &str| -> Result<GeoField<f64>, FoamError> {
            read_scalar(dir, &format!("T.{n}"), self)
        };
        let t = [
            read(&self.setup.phases[0].name)?,
            read(&self.setup.phases[1].name)?,
        ];
        let c = self.c();
        let varies = !matches!(
            self.setup.phases[c].density,
            super::setup::Density::RhoConst { .. }
        );
        let rho_c = t[c].clone_as("rho_c");
        let mut th = Thermal {
            t,
            rho_c,
            rho_c_old: vec![],
            varies,
        };
        self.gas_density(&mut th, p);
        th.rho_c_old = th.rho_c.internal.clone();
        Ok(Some(th))
    }

    /// ρ_c from p (floored at pMin) and T_c, cells and boundary faces.
    pub(super) fn gas_density(&self, th: &mut Thermal, p: &GeoField<f64>) {
        let ph = &self.setup.phases[self.c()];
        let pmin = self.setup.p_min;
        let tc = &th.t[self.c()];
        for cell in 0..self.mesh.n_cells {
            th.rho_c.internal[cell] =
                ph.density
                    .rho_at(ph.rho, p.internal[cell].max(pmin), tc.internal[cell]);
        }
        for (pi, patch) in self.mesh.patches.iter().enumerate() {
            if th.rho_c.boundary[pi].len() != patch.size {
                continue;
            }
            for j in 0..patch.size {
                let pb = if p.boundary[pi].len() == patch.size {
                    p.boundary[pi][j]
                } else {
                    p.internal[self.mesh.owner[patch.start + j] as usize]
                };
                th.rho_c.boundary[pi][j] =
                    ph.density.rho_at(ph.rho, pb.max(pmin), tc.boundary[pi][j]);
            }
        }
    }

    /// The densities of both phases, per cell and per face (constants repeated where the
    /// phase's density is constant).
    pub(super) fn densities(&self, st: &TwoPhaseState) -> std::sync::Arc<super::solver::Densities> {
        let (nc, nf) = (self.mesh.n_cells, self.mesh.n_faces());
        let varies = st.thermal.as_ref().is_some_and(|th| th.varies);
        // constant densities: the arrays of the last call where the mesh's counts are the same
        // (the arrays only hold the two constants)
        if !varies {
            let mut memo = self.density_memo.lock().unwrap_or_else(|e| e.into_inner());
            if let Some(m) = memo
                .as_ref()
                .filter(|m| m.0[0].len() == nc && m.1[0].len() == nf)
            {
                return m.clone();
            }
            let m = std::sync::Arc::new(self.densities_of(st));
            *memo = Some(m.clone());
            return m;
        }
        std::sync::Arc::new(self.densities_of(st))
    }

    fn densities_of(&self, st: &TwoPhaseState) -> super::solver::Densities {
        let (nc, nf) = (self.mesh.n_cells, self.mesh.n_faces());
        let mut cells = [
            vec![self.setup.phases[0].rho; nc],
            vec![self.setup.phases[1].rho; nc],
        ];
        let mut faces = [
            vec![self.setup.phases[0].rho; nf],
            vec![self.setup.phases[1].rho; nf],
        ];
        if let Some(th) = st.thermal.as_ref().filter(|th| th.varies) {
            let c = self.c();
            cells[c].copy_from_slice(&th.rho_c.internal);
            faces[c] = face_scalar(&self.mesh, &self.geo, &th.rho_c.internal, Some(&th.rho_c));
        }
        (cells, faces)
    }

    /// The gas's compressibility terms of the pressure equation: the explicit source per
    /// cell \[1/s\] and the implicit coefficient α_c ψ/(ρ_c Δt) \[1/(Pa s)\]; `None` for a
    /// gas of constant density.
    pub(super) fn compressibility(
        &self,
        st: &TwoPhaseState,
        rho_cells: &[Vec<f64>; 2],
        rho_faces: &[Vec<f64>; 2],
        alpha_c_f: &dyn Fn(usize) -> f64,
        dt: f64,
    ) -> Option<(Vec<f64>, Vec<f64>)> {
        let th = st.thermal.as_ref().filter(|th| th.varies)?;
        let mesh = &self.mesh;
        let c = self.c();
        let ph = &self.setup.phases[c];
        let (rc, rf) = (&rho_cells[c], &rho_faces[c]);
        let phi = self.relative(&st.phi[c]);
        let mut ex = vec![0.0; mesh.n_cells];
        for f in 0..mesh.n_faces() {
            let flux = alpha_c_f(f) * phi[f];
            let o = mesh.owner[f] as usize;
            ex[o] += flux * (rf[f] - rc[o]);
            if f < mesh.n_internal_faces() {
                let n = mesh.neighbour[f] as usize;
                ex[n] -= flux * (rf[f] - rc[n]);
            }
        }
        let mut imp = vec![0.0; mesh.n_cells];
        for cell in 0..mesh.n_cells {
            let ac = 1.0 - st.alpha.internal[cell].clamp(0.0, 1.0);
            ex[cell] = (ex[cell] / self.geo.cell_volumes[cell]
                + ac * (rc[cell] - th.rho_c_old[cell]) / dt)
                / rc[cell];
            imp[cell] = ac * ph.density.psi(th.t[c].internal[cell]) / (rc[cell] * dt);
        }
        Some((ex, imp))
    }

    /// Solves both phases' temperature equations (see the module documentation).
    pub(super) fn solve_energy(
        &self,
        st: &mut TwoPhaseState,
        rho_cells: &[Vec<f64>; 2],
        rho_faces: &[Vec<f64>; 2],
        dt: f64,
        final_iter: bool,
        log: &mut RunLog,
    ) -> Result<(), FoamError> {
        let Some(ht) = &self.setup.energy else {
            return Ok(());
        };
        let mesh = &self.mesh;
        let geo = &self.geo;
        let (d, c) = (self.d(), self.c());
        let ncells = mesh.n_cells;
        let (pd, pc) = (&self.setup.phases[d], &self.setup.phases[c]);
        // H per cell
        let mut h = vec![0.0; ncells];
        {
            let pr = pc.cp * pc.mu / pc.kappa.max(1e-300);
            for (cell, hc) in h.iter_mut().enumerate() {
                let a = st.alpha.internal[cell].clamp(0.0, 1.0);
                let slip = (st.u[d].internal[cell] - st.u[c].internal[cell]).norm();
                let re = slip * pd.diameter * rho_cells[c][cell] / pc.mu;
                let nu = 2.0 + 0.6 * re.sqrt() * pr.cbrt();
                *hc = 6.0 * a.max(ht.residual_alpha) * pc.kappa * nu / (pd.diameter * pd.diameter);
            }
        }
        let af = face_scalar(mesh, geo, &st.alpha.internal, Some(&st.alpha));
        for k in [d, c] {
            // the partner's latest temperature (Gauss–Seidel between the phases)
            let t_partner = st.thermal.as_ref().expect("T").t[1 - k].internal.clone();
            let ph = &self.setup.phases[k];
            let mass_flux: Vec<f64> = if k == d {
                st.alpha_phi.iter().map(|x| x * ph.rho * ph.cp).collect()
            } else {
                self.relative(&st.phi[k])
                    .iter()
                    .enumerate()
                    .map(|(f, p)| p * (1.0 - af[f]) * rho_faces[k][f] * ph.cp)
                    .collect()
            };
            let rel = self.relative(&st.phi[k]);
            let th = st.thermal.as_mut().expect("T");
            let tk = &mut th.t[k];
            crate::fields::bc::hooks::set_flux(tk, mesh, &rel);
            tk.correct_bcs(mesh, geo);
            let mut m: FvMatrix<f64> = FvMatrix::new(self.addr.clone(), mesh);
            let old = tk.old_values().to_vec();
            for cell in 0..ncells {
                let a = st.alpha.internal[cell].clamp(0.0, 1.0);
                let a = if k == d { a } else { 1.0 - a };
                let cap = (a + (ph.residual_alpha - a).max(0.0)) * rho_cells[k][cell] * ph.cp / dt;
                let v = geo.cell_volumes[cell];
                m.ldu.diag[cell] = (cap + h[cell]) * v;
                m.source[cell] = (cap * old[cell] + h[cell] * t_partner[cell]) * v;
            }
            let name = format!("div(alphaRhoPhi.{},e.{})", ph.name, ph.name);
            let scheme = crate::discretisation::convection_scheme_or_upwind(&self.schemes, &name)?;
            // implicit upwind (an M-matrix whatever the phase fraction: the particles' T in
            // nearly empty cells has almost no capacity) and the scheme's difference from
            // it explicit (deferred correction, converged by the outer iterations)
            m.add_scaled(
                &fvm::div(
                    &self.addr,
                    mesh,
                    geo,
                    &mass_flux,
                    tk,
                    ConvectionScheme::Upwind,
                ),
                1.0,
            );
            if scheme != ConvectionScheme::Upwind {
                let w = fvm::convection_weights(mesh, geo, &mass_flux, tk, scheme);
                let corr = fvm::convection_correction(mesh, geo, &mass_flux, tk, scheme);
                let frac = |cell: usize| {
                    let a = st.alpha.internal[cell];
                    if k == d {
                        a
                    } else {
                        1.0 - a
                    }
                };
                for f in 0..mesh.n_internal_faces() {
                    let (o, n) = (mesh.owner[f] as usize, mesh.neighbour[f] as usize);
                    // upwind alone beside a cell the phase has (almost) left: there its heat
                    // capacity is the residualAlpha floor, and an explicit correction of the
                    // neighbour's flux divided by it drove the particles' T of the laminar
                    // fluidisedBed from 610 K to 4e4 K in six steps (t = 1.4168-1.4192 s)
                    if frac(o).min(frac(n)) < ph.residual_alpha {
                        continue;
                    }
                    let (to, tn) = (tk.internal[o], tk.internal[n]);
                    let mut ho = w[f] * to + (1.0 - w[f]) * tn;
                    if let Some(c) = &corr {
                        ho += c[f];
                    }
                    let up = if mass_flux[f] >= 0.0 { to } else { tn };
                    let flux = mass_flux[f] * (ho - up);
                    m.source[o] -= flux;
                    m.source[n] += flux;
                }
            }
            let dv = fvc::div_flux(mesh, geo, &mass_flux);
            let neg: Vec<f64> = dv.iter().map(|x| -x).collect();
            m.add_sp(&neg, geo);
            if ph.kappa > 0.0 {
                let gamma: Vec<f64> = af
                    .iter()
                    .map(|a| {
                        let a = a.clamp(0.0, 1.0);
                        (if k == d { a } else { 1.0 - a }) * ph.kappa
                    })
                    .collect();
                m.add_scaled(
                    &fvm::laplacian(
                        &self.addr,
                        mesh,
                        geo,
                        &gamma,
                        tk,
                        LaplacianScheme::Uncorrected,
                        None,
                    ),
                    -1.0,
                );
            }
            // relaxationFactors equations e.<phase> / h.<phase> / T.<phase> (EEqn.relax())
            let names = ["e", "h", "T"].map(|e| format!("{e}.{}", ph.name));
            let w = super::solver::relaxation_factor_of(
                &self.solution,
                "equations",
                &names.each_ref().map(|n| n.as_str()),
                final_iter,
            );
            if w < 1.0 {
                crate::solver::piso::relax_matrix(&mut m, tk, mesh, w);
            }
            let (mm, b) = m.component_system(0, mesh);
            let field = format!("T.{}", ph.name);
            let mut controls = None;
            for e in ["e", "h", "T"] {
                let base = format!("{e}.{}", ph.name);
                let key = if final_iter {
                    format!("{base}Final")
                } else {
                    base.clone()
                };
                if let Ok(ctl) = self
                    .solution
                    .solver(&key)
                    .or_else(|_| self.solution.solver(&base))
                {
                    controls = Some(ctl);
                    break;
                }
            }
            let controls = match controls {
                Some(c) => c,
                None => self.solution.solver(&format!("e.{}", ph.name))?,
            };
            // the solver cache is keyed by entry: the final iteration's solver is its own
            let entry = if final_iter {
                format!("{field}Final")
            } else {
                field.clone()
            };
            let perf = self
                .solvers
                .solve(&mm, &mut tk.internal, &b, &controls, &field, &entry)?;
            log.line(&perf.to_string());
            tk.correct_bcs(mesh, geo);
        }
        let th = st.thermal.as_ref().expect("T");
        let (lo, hi) = th.t[c]
            .internal
            .iter()
            .fold((f64::MAX, f64::MIN), |(l, h), &x| (l.min(x), h.max(x)));
        log.line(&format!(
            "T.{} min {} max {}",
            pc.name,
            crate::solver::piso::g6(lo),
            crate::solver::piso::g6(hi)
        ));
        Ok(())
    }
}
