//! PBiCG: preconditioned bi-conjugate gradients for asymmetric matrices (OpenFOAM's `PBiCG`).
//!
//! The CG recurrences run on A and Aᵀ together, with residuals r (for A x = b) and r̃ (for
//! Aᵀ x̃ = b), from x₀: r₀ = b − A x₀, r̃₀ = b − Aᵀ x₀,
//!
//! w = M⁻¹ r,  w̃ = M⁻ᵀ r̃,  ρ_k = w · r̃,
//! p_k = w + (ρ_k/ρ_{k−1}) p_{k−1},  p̃_k = w̃ + (ρ_k/ρ_{k−1}) p̃_{k−1},
//! α_k = ρ_k / (A p_k · p̃_k),  x += α p,  r −= α A p,  r̃ −= α Aᵀ p̃,
//!
//! until the normalised residual of r meets the controls. Workspace: six vectors.

use super::csr::{Loaded, Op};
use super::par::{self, Partials};
use super::pcg::VSMALL;
use super::performance::{Convergence, Outcome, SolverPerformance};
use super::preconditioner::{Precond, PreconditionerKind};
use super::{blocks, LinearSolver};
use crate::matrix::LduMatrix;

/// Parameters of [`PBiCG`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PBiCGParams {
    /// Tolerances and iteration limits.
    pub convergence: Convergence,
    /// Preconditioner (`DILU` is the usual choice).
    pub preconditioner: PreconditionerKind,
}

impl Default for PBiCGParams {
    fn default() -> Self {
        PBiCGParams {
            convergence: Convergence::default(),
            preconditioner: PreconditionerKind::Dilu,
        }
    }
}

#[derive(Debug, Clone, Default)]
struct Work {
    wa: Vec<f64>,
    ra: Vec<f64>,
    pa: Vec<f64>,
    wt: Vec<f64>,
    rt: Vec<f64>,
    pt: Vec<f64>,
}

fn sub_mag(b: &[f64], ax: &[f64], r: &mut [f64], parts: &mut Partials) -> f64 {
    par::map_chunks1::<f64, _>(r, parts, |s, rc| {
        let mut acc = 0.0;
        for (i, v) in rc.iter_mut().enumerate() {
            *v = b[s + i] - ax[s + i];
            acc += v.abs();
        }
        acc
    })
}

fn kernel(
    op: &Op,
    pre: &Precond,
    x: &mut [f64],
    b: &[f64],
    conv: &Convergence,
    ws: &mut Work,
    parts: &mut Partials,
) -> Outcome {
    let n = op.n();
    let Work {
        wa,
        ra,
        pa,
        wt,
        rt,
        pt,
    } = ws;
    for v in [&mut *wa, &mut *ra, &mut *pa, &mut *wt, &mut *rt, &mut *pt] {
        v.resize(n, 0.0);
    }
    op.amul(x, wa, parts);
    op.tmul(x, wt, parts);
    let norm = op.norm_factor(x, b, wa, parts);
    let s0 = sub_mag(b, wa, ra, parts);
    sub_mag(b, wt, rt, parts);
    let init = s0 / norm;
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
        pre.apply(op.a, ra, wa, false, parts);
        pre.apply(op.a, rt, wt, true, parts);
        rho = par::dot(wa, rt, parts);
        let beta = if out.iterations == 0 {
            0.0
        } else {
            rho / rho_old
        };
        let (wav, wtv): (&[f64], &[f64]) = (wa, wt);
        par::map_chunks2::<(), _>(pa, pt, parts, |s, pc, tc| {
            for i in 0..pc.len() {
                pc[i] = wav[s + i] + beta * pc[i];
                tc[i] = wtv[s + i] + beta * tc[i];
            }
        });
        let wapt = op.amul_dot(pa, wa, pt, parts);
        op.tmul(pt, wt, parts);
        if (wapt / norm).abs() < VSMALL {
            break;
        }
        let alpha = rho / wapt;
        let (pav, wav, wtv): (&[f64], &[f64], &[f64]) = (pa, wa, wt);
        par::map_chunks1::<(), _>(rt, parts, |s, rc| {
            for (i, v) in rc.iter_mut().enumerate() {
                *v -= alpha * wtv[s + i];
            }
        });
        let s = par::map_chunks2::<f64, _>(x, ra, parts, |s, xc, rc| {
            let mut acc = 0.0;
            for i in 0..xc.len() {
                xc[i] += alpha * pav[s + i];
                rc[i] -= alpha * wav[s + i];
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

/// Bi-conjugate gradients (OpenFOAM `solver PBiCG;`, asymmetric matrices).
#[derive(Debug)]
pub struct PBiCG {
    field: String,
    params: PBiCGParams,
    loaded: Loaded,
    pre: Precond,
    ws: Work,
    parts: Partials,
}

impl PBiCG {
    /// A PBiCG solver for `field`.
    pub fn new(field: &str, params: PBiCGParams) -> Self {
        PBiCG {
            field: field.into(),
            params,
            loaded: Loaded::default(),
            pre: Precond::new(params.preconditioner, blocks::BLOCK),
            ws: Work::default(),
            parts: Partials::default(),
        }
    }
}

impl LinearSolver for PBiCG {
    fn solve(&mut self, m: &LduMatrix, x: &mut [f64], b: &[f64]) -> SolverPerformance {
        assert_eq!(x.len(), m.n(), "PBiCG: x has the wrong length");
        assert_eq!(b.len(), m.n(), "PBiCG: b has the wrong length");
        self.loaded.load(m, &mut self.parts);
        let a = self.loaded.csr.as_ref().unwrap();
        self.pre.update(a, &mut self.parts);
        let op = Op {
            a,
            interfaces: &m.interfaces,
        };
        let out = kernel(
            &op,
            &self.pre,
            x,
            b,
            &self.params.convergence,
            &mut self.ws,
            &mut self.parts,
        );
        let name = match self.params.preconditioner {
            PreconditionerKind::None => "PBiCG".to_string(),
            k => format!("{}PBiCG", k.name()),
        };
        out.named(&name, &self.field)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::linear::test_util::*;

    #[test]
    fn converges_on_convection_diffusion() {
        let (m, _) = convection_diffusion(12, 10, 8, 20.0);
        let xr = reference_field(m.n());
        let b = rhs_of(&m, &xr);
        let mut s = PBiCG::new(
            "U",
            PBiCGParams {
                convergence: Convergence {
                    tolerance: 1e-10,
                    ..Default::default()
                },
                ..Default::default()
            },
        );
        let mut x = vec![0.0; m.n()];
        let perf = s.solve(&m, &mut x, &b);
        assert!(perf.converged, "{perf}");
        assert!(rel_err(&x, &xr) < 1e-7);
        assert!(perf.to_string().starts_with("DILUPBiCG:  Solving for U"));
    }
}
