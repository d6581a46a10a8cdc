//! PCG: preconditioned conjugate gradients for symmetric matrices (OpenFOAM's `PCG`).
//!
//! For A x = b with A symmetric (positive or negative definite) and a preconditioner
//! M ≈ A, from x₀ with r₀ = b − A x₀:
//!
//! w_k = M⁻¹ r_k,   ρ_k = w_k · r_k,
//! p_k = w_k + (ρ_k / ρ_{k−1}) p_{k−1}   (p₀ = w₀),
//! α_k = ρ_k / (p_k · A p_k),
//! x_{k+1} = x_k + α_k p_k,   r_{k+1} = r_k − α_k A p_k,
//!
//! until the normalised residual |r|₁ / n (see [`crate::linear`]) meets the [`Convergence`]
//! controls. A vanishing p·Ap (|p·Ap| / n < 10⁻³⁰⁰) stops the iteration, as in OpenFOAM.
//! Workspace: three vectors, allocated on the first solve and reused.

use super::csr::{Loaded, Op};
use super::par::{self, Partials};
use super::performance::{Convergence, Outcome, SolverPerformance};
use super::preconditioner::{Precond, PreconditionerKind};
use super::{blocks, LinearSolver};
use crate::matrix::LduMatrix;

/// OpenFOAM's `VSMALL`, the singularity threshold.
pub(crate) const VSMALL: f64 = 1e-300;

/// Parameters of [`Pcg`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PcgParams {
    /// Tolerances and iteration limits.
    pub convergence: Convergence,
    /// Preconditioner (`DIC` is the usual choice).
    pub preconditioner: PreconditionerKind,
}

impl Default for PcgParams {
    fn default() -> Self {
        PcgParams {
            convergence: Convergence::default(),
            preconditioner: PreconditionerKind::Dic,
        }
    }
}

/// Work vectors of the PCG kernel.
#[derive(Debug, Clone, Default)]
pub(crate) struct PcgWork {
    w: Vec<f64>,
    r: Vec<f64>,
    p: Vec<f64>,
}

/// The PCG iteration on `op` (preconditioner already factorised).
pub(crate) fn pcg_kernel(
    op: &Op,
    pre: &Precond,
    x: &mut [f64],
    b: &[f64],
    conv: &Convergence,
    ws: &mut PcgWork,
    parts: &mut Partials,
) -> Outcome {
    pcg_iterate(
        op,
        |r, w, parts| pre.apply(op.a, r, w, false, parts),
        x,
        b,
        conv,
        ws,
        parts,
    )
}

/// The PCG iteration on `op` with the preconditioner `pre(r, w)`: w = M⁻¹ r.
pub(crate) fn pcg_iterate<F>(
    op: &Op,
    mut pre: F,
    x: &mut [f64],
    b: &[f64],
    conv: &Convergence,
    ws: &mut PcgWork,
    parts: &mut Partials,
) -> Outcome
where
    F: FnMut(&[f64], &mut [f64], &mut Partials),
{
    let n = op.n();
    for v in [&mut ws.w, &mut ws.r, &mut ws.p] {
        v.resize(n, 0.0);
    }
    let PcgWork { w, r, p } = ws;
    op.amul(x, w, parts);
    let norm = op.norm_factor(x, b, w, parts);
    let w0: &[f64] = w;
    let s = par::map_chunks1::<f64, _>(r, parts, |s, rc| {
        let mut acc = 0.0;
        for (i, v) in rc.iter_mut().enumerate() {
            *v = b[s + i] - w0[s + i];
            acc += v.abs();
        }
        acc
    });
    let init = s / norm;
    let mut out = Outcome {
        initial: init,
        final_: init,
        iterations: 0,
        converged: conv.converged(init, init),
    };
    if conv.min_iter == 0 && out.converged {
        return out;
    }
    let mut rho = 0.0;
    loop {
        let rho_old = rho;
        pre(r, w, parts);
        rho = par::dot(w, r, parts);
        if out.iterations == 0 {
            par::copy(w, p, parts);
        } else {
            let beta = rho / rho_old;
            let w: &[f64] = w;
            par::map_chunks1::<(), _>(p, parts, |s, pc| {
                for (i, v) in pc.iter_mut().enumerate() {
                    *v = w[s + i] + beta * *v;
                }
            });
        }
        let wp = op.amul_dot(p, w, p, parts);
        if (wp / norm).abs() < VSMALL {
            break;
        }
        let alpha = rho / wp;
        let (p, w): (&[f64], &[f64]) = (p, w);
        let s = par::map_chunks2::<f64, _>(x, r, parts, |s, xc, rc| {
            let mut acc = 0.0;
            for i in 0..xc.len() {
                xc[i] += alpha * p[s + i];
                rc[i] -= alpha * w[s + i];
                acc += rc[i].abs();
            }
            acc
        });
        out.final_ = s / norm;
        out.iterations += 1;
        out.converged = conv.converged(out.initial, out.final_);
        if !conv.go_on(out.iterations, out.converged) {
            break;
        }
    }
    out
}

/// Preconditioned conjugate gradients (OpenFOAM `solver PCG;`).
#[derive(Debug)]
pub struct Pcg {
    field: String,
    params: PcgParams,
    loaded: Loaded,
    pre: Precond,
    ws: PcgWork,
    parts: Partials,
}

impl Pcg {
    /// A PCG solver for `field`.
    pub fn new(field: &str, params: PcgParams) -> Self {
        Pcg {
            field: field.into(),
            params,
            loaded: Loaded::default(),
            pre: Precond::new(params.preconditioner, blocks::BLOCK),
            ws: PcgWork::default(),
            parts: Partials::default(),
        }
    }

    /// The parameters.
    pub fn params(&self) -> &PcgParams {
        &self.params
    }
}

impl LinearSolver for Pcg {
    fn solve(&mut self, m: &LduMatrix, x: &mut [f64], b: &[f64]) -> SolverPerformance {
        assert_eq!(x.len(), m.n(), "PCG: x has the wrong length");
        assert_eq!(b.len(), m.n(), "PCG: b has the wrong length");
        self.loaded.load(m, &mut self.parts);
        let a = self.loaded.csr.as_ref().unwrap();
        self.pre.update(a, &mut self.parts);
        let op = Op {
            a,
            interfaces: &m.interfaces,
        };
        let out = pcg_kernel(
            &op,
            &self.pre,
            x,
            b,
            &self.params.convergence,
            &mut self.ws,
            &mut self.parts,
        );
        let name = match self.params.preconditioner {
            PreconditionerKind::None => "PCG".to_string(),
            k => format!("{}PCG", k.name()),
        };
        out.named(&name, &self.field)
    }
}

/// PCG preconditioned by GAMG V-cycles (OpenFOAM's `solver PCG; preconditioner { preconditioner
/// GAMG; ... }`, the `GAMGPreconditioner`): each preconditioning is `nVcycles` V-cycles (default
/// 2) from zero, the GAMG keywords (smoother, sweeps, agglomeration, coarsest level) read from
/// the preconditioner's dictionary, its tolerance and relTol those of the coarsest-level solve.
/// The agglomeration is kept across solves as GAMG's own. The V-cycle is neither symmetric
/// (Gauss-Seidel post-sweeps only, by default) nor linear (`scaleCorrection`); as OpenFOAM does,
/// CG is run with it regardless (without `scaleCorrection` the pairwise agglomeration's V-cycle
/// over-corrects and the iteration does not converge on the V1 drum's p_rgh).
#[derive(Debug)]
pub struct GamgPcg {
    field: String,
    convergence: Convergence,
    gamg: crate::linear::gamg::Gamg,
    n_vcycles: usize,
    ws: PcgWork,
    parts: Partials,
}

impl GamgPcg {
    /// A GAMG-preconditioned PCG solver for `field`: the outer `convergence`, the GAMG
    /// preconditioner's `params` and its V-cycles per preconditioning.
    pub fn new(
        field: &str,
        convergence: Convergence,
        params: crate::linear::gamg::GamgParams,
        n_vcycles: usize,
    ) -> Self {
        GamgPcg {
            field: field.into(),
            convergence,
            gamg: crate::linear::gamg::Gamg::new(field, params),
            n_vcycles: n_vcycles.max(1),
            ws: PcgWork::default(),
            parts: Partials::default(),
        }
    }
}

impl LinearSolver for GamgPcg {
    fn prepare_addressing(&mut self, addr: &crate::matrix::LduAddressing) {
        self.gamg.prepare_addressing(addr);
    }

    fn solve(&mut self, m: &LduMatrix, x: &mut [f64], b: &[f64]) -> SolverPerformance {
        assert_eq!(x.len(), m.n(), "PCG: x has the wrong length");
        assert_eq!(b.len(), m.n(), "PCG: b has the wrong length");
        let csr = self.gamg.take_matrix(m);
        let op = Op {
            a: &csr,
            interfaces: &m.interfaces,
        };
        let (gamg, nv) = (&mut self.gamg, self.n_vcycles);
        let out = pcg_iterate(
            &op,
            |r, w, _| gamg.precondition(&op, r, w, nv),
            x,
            b,
            &self.convergence,
            &mut self.ws,
            &mut self.parts,
        );
        self.gamg.put_matrix(csr);
        out.named("GAMGPCG", &self.field)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::linear::test_util::*;

    fn solve_with(
        m: &LduMatrix,
        b: &[f64],
        pre: PreconditionerKind,
    ) -> (Vec<f64>, SolverPerformance) {
        let mut s = Pcg::new(
            "p",
            PcgParams {
                convergence: Convergence {
                    tolerance: 1e-10,
                    ..Default::default()
                },
                preconditioner: pre,
            },
        );
        let mut x = vec![0.0; m.n()];
        let perf = s.solve(m, &mut x, b);
        (x, perf)
    }

    #[test]
    fn converges_on_poisson_to_the_reference() {
        let (m, _) = poisson_box(12, 10, 8);
        let xr = reference_field(m.n());
        let b = rhs_of(&m, &xr);
        for pre in [
            PreconditionerKind::Dic,
            PreconditionerKind::Diagonal,
            PreconditionerKind::None,
        ] {
            let (x, perf) = solve_with(&m, &b, pre);
            assert!(perf.converged, "{perf}");
            assert!(perf.final_residual < 1e-10);
            assert!(rel_err(&x, &xr) < 1e-7, "{pre:?}: {}", rel_err(&x, &xr));
        }
        let (_, perf) = solve_with(&m, &b, PreconditionerKind::Dic);
        assert!(perf
            .to_string()
            .starts_with("DICPCG:  Solving for p, Initial residual = 1,"));
    }

    #[test]
    fn reports_non_convergence() {
        let (m, b) = poisson_box(10, 10, 10);
        let mut s = Pcg::new(
            "p",
            PcgParams {
                convergence: Convergence {
                    tolerance: 1e-12,
                    max_iter: 3,
                    ..Default::default()
                },
                preconditioner: PreconditionerKind::Dic,
            },
        );
        let mut x = vec![0.0; m.n()];
        let perf = s.solve(&m, &mut x, &b);
        assert!(!perf.converged);
        assert_eq!(perf.n_iterations, 3);
        assert!(perf.final_residual > 1e-12 && perf.final_residual.is_finite());
    }
}
