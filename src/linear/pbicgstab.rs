//! PBiCGStab: preconditioned bi-conjugate gradients, stabilised (van der Vorst 1992), for
//! asymmetric (or symmetric) matrices (OpenFOAM's `PBiCGStab`).
//!
//! From x₀, r₀ = b − A x₀ and the shadow residual r̂ = r₀:
//!
//! ρ_k = r̂ · r_k,   p_k = r_k + (ρ_k / ρ_{k−1})(α_{k−1} / ω_{k−1}) (p_{k−1} − ω_{k−1} A y_{k−1}),
//! y_k = M⁻¹ p_k,   α_k = ρ_k / (r̂ · A y_k),   s_k = r_k − α_k A y_k,
//! z_k = M⁻¹ s_k,   t_k = A z_k,   ω_k = (t_k · s_k) / (t_k · t_k),
//! x_{k+1} = x_k + α_k y_k + ω_k z_k,   r_{k+1} = s_k − ω_k t_k.
//!
//! As in OpenFOAM, the half-step residual s_k is tested first (and the iteration ends with
//! x + α y when it meets the tolerances), and |ρ| or |ω| below 10⁻³⁰⁰ stops the iteration.
//! Workspace: eight vectors, allocated once.

use super::csr::{Loaded, Op};
use super::par::{self, Partials};
use super::pcg::VSMALL;
use super::performance::{Convergence, Outcome, SolverPerformance};
use super::preconditioner::{Precond, PreconditionerKind};
use super::{blocks, LinearSolver};
use crate::matrix::LduMatrix;

/// Parameters of [`PBiCGStab`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PBiCGStabParams {
    /// Tolerances and iteration limits.
    pub convergence: Convergence,
    /// Preconditioner (`DILU` is the usual choice).
    pub preconditioner: PreconditionerKind,
}

impl Default for PBiCGStabParams {
    fn default() -> Self {
        PBiCGStabParams {
            convergence: Convergence::default(),
            preconditioner: PreconditionerKind::Dilu,
        }
    }
}

/// Work vectors.
#[derive(Debug, Clone, Default)]
pub(crate) struct BiCgStabWork {
    y: Vec<f64>,
    r: Vec<f64>,
    p: Vec<f64>,
    ay: Vec<f64>,
    s: Vec<f64>,
    z: Vec<f64>,
    t: Vec<f64>,
    r0: Vec<f64>,
}

/// The PBiCGStab iteration on `op` (preconditioner already factorised).
pub(crate) fn pbicgstab_kernel(
    op: &Op,
    pre: &Precond,
    x: &mut [f64],
    b: &[f64],
    conv: &Convergence,
    ws: &mut BiCgStabWork,
    parts: &mut Partials,
) -> Outcome {
    let n = op.n();
    let BiCgStabWork {
        y,
        r,
        p,
        ay,
        s: sa,
        z,
        t,
        r0,
    } = ws;
    for v in [
        &mut *y, &mut *r, &mut *p, &mut *ay, &mut *sa, &mut *z, &mut *t, &mut *r0,
    ] {
        v.resize(n, 0.0);
    }
    op.amul(x, y, parts);
    let norm = op.norm_factor(x, b, y, parts);
    let yv: &[f64] = y;
    let s0 = par::map_chunks1::<f64, _>(r, parts, |s, rc| {
        let mut acc = 0.0;
        for (i, v) in rc.iter_mut().enumerate() {
            *v = b[s + i] - yv[s + i];
            acc += v.abs();
        }
        acc
    });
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
    par::copy(r, r0, parts);
    let (mut rho, mut alpha, mut omega) = (0.0f64, 0.0f64, 0.0f64);
    loop {
        let rho_old = rho;
        rho = par::dot(r0, r, parts);
        if rho.abs() < VSMALL {
            break;
        }
        if out.iterations == 0 {
            par::copy(r, p, parts);
        } else {
            if omega.abs() < VSMALL {
                break;
            }
            let beta = (rho / rho_old) * (alpha / omega);
            let (rv, ayv): (&[f64], &[f64]) = (r, ay);
            par::map_chunks1::<(), _>(p, parts, |s, pc| {
                for (i, v) in pc.iter_mut().enumerate() {
                    *v = rv[s + i] + beta * (*v - omega * ayv[s + i]);
                }
            });
        }
        pre.apply(op.a, p, y, false, parts);
        let r0ay = op.amul_dot(y, ay, r0, parts);
        alpha = rho / r0ay;
        let (rv, ayv): (&[f64], &[f64]) = (r, ay);
        let ssum = par::map_chunks1::<f64, _>(sa, parts, |s, sc| {
            let mut acc = 0.0;
            for (i, v) in sc.iter_mut().enumerate() {
                *v = rv[s + i] - alpha * ayv[s + i];
                acc += v.abs();
            }
            acc
        });
        out.final_ = ssum / norm;
        out.converged = conv.converged(out.initial, out.final_);
        if out.converged {
            let yv: &[f64] = y;
            par::map_chunks1::<(), _>(x, parts, |s, xc| {
                for (i, v) in xc.iter_mut().enumerate() {
                    *v += alpha * yv[s + i];
                }
            });
            out.iterations += 1;
            return out;
        }
        pre.apply(op.a, sa, z, false, parts);
        op.amul(z, t, parts);
        let (tv, sv): (&[f64], &[f64]) = (t, sa);
        let [tt, ts] = par::map_ranges::<[f64; 2], _>(n, parts, |a, e| {
            let mut acc = [0.0, 0.0];
            for i in a..e {
                acc[0] += tv[i] * tv[i];
                acc[1] += tv[i] * sv[i];
            }
            acc
        });
        omega = ts / tt;
        let (yv, zv) = (&*y, &*z);
        let rsum = par::map_chunks2::<f64, _>(x, r, parts, |s, xc, rc| {
            let mut acc = 0.0;
            for i in 0..xc.len() {
                let c = s + i;
                xc[i] += alpha * yv[c] + omega * zv[c];
                rc[i] = sv[c] - omega * tv[c];
                acc += rc[i].abs();
            }
            acc
        });
        out.final_ = rsum / norm;
        out.iterations += 1;
        out.converged = conv.converged(out.initial, out.final_);
        if !conv.go_on(out.iterations, out.converged) {
            break;
        }
    }
    out
}

/// Stabilised bi-conjugate gradients (OpenFOAM `solver PBiCGStab;`).
#[derive(Debug)]
pub struct PBiCGStab {
    field: String,
    params: PBiCGStabParams,
    loaded: Loaded,
    pre: Precond,
    ws: BiCgStabWork,
    parts: Partials,
}

impl PBiCGStab {
    /// A PBiCGStab solver for `field`.
    pub fn new(field: &str, params: PBiCGStabParams) -> Self {
        PBiCGStab {
            field: field.into(),
            params,
            loaded: Loaded::default(),
            pre: Precond::new(params.preconditioner, blocks::BLOCK),
            ws: BiCgStabWork::default(),
            parts: Partials::default(),
        }
    }

    /// The parameters.
    pub fn params(&self) -> &PBiCGStabParams {
        &self.params
    }
}

impl LinearSolver for PBiCGStab {
    fn solve(&mut self, m: &LduMatrix, x: &mut [f64], b: &[f64]) -> SolverPerformance {
        assert_eq!(x.len(), m.n(), "PBiCGStab: x has the wrong length");
        assert_eq!(b.len(), m.n(), "PBiCGStab: b has the wrong length");
        self.loaded.load(m, &mut self.parts);
        let a = self.loaded.csr.as_ref().unwrap();
        self.pre.update(a, &mut self.parts);
        let op = Op {
            a,
            interfaces: &m.interfaces,
        };
        let out = pbicgstab_kernel(
            &op,
            &self.pre,
            x,
            b,
            &self.params.convergence,
            &mut self.ws,
            &mut self.parts,
        );
        let name = match self.params.preconditioner {
            PreconditionerKind::None => "PBiCGStab".to_string(),
            k => format!("{}PBiCGStab", k.name()),
        };
        out.named(&name, &self.field)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::linear::test_util::*;

    #[test]
    fn converges_on_convection_diffusion_and_poisson() {
        let (cd, _) = convection_diffusion(12, 10, 8, 20.0);
        let (po, _) = poisson_box(12, 10, 8);
        for (m, pres) in [
            (
                &cd,
                vec![
                    PreconditionerKind::Dilu,
                    PreconditionerKind::Diagonal,
                    PreconditionerKind::None,
                ],
            ),
            (&po, vec![PreconditionerKind::Dic, PreconditionerKind::Dilu]),
        ] {
            let xr = reference_field(m.n());
            let b = rhs_of(m, &xr);
            for pre in pres {
                let mut s = PBiCGStab::new(
                    "U",
                    PBiCGStabParams {
                        convergence: Convergence {
                            tolerance: 1e-10,
                            ..Default::default()
                        },
                        preconditioner: pre,
                    },
                );
                let mut x = vec![0.0; m.n()];
                let perf = s.solve(m, &mut x, &b);
                assert!(
                    perf.converged && perf.final_residual < 1e-10,
                    "{pre:?} {perf}"
                );
                assert!(rel_err(&x, &xr) < 1e-7, "{pre:?}: {}", rel_err(&x, &xr));
            }
        }
    }
}
