//! Solution on the coarsest GAMG level.
//!
//! As in OpenFOAM, the coarsest system A_c e = r_c is solved by PCG with DIC (symmetric) or
//! PBiCGStab with DILU (asymmetric), from e = 0 to the outer solver's tolerance and relTol
//! (on the coarse level's own normalised residual); with `directSolveCoarsest yes` it is
//! solved by dense LU with partial pivoting instead (the coarsest level has only
//! `nCellsInCoarsestLevel`-ish cells). A singular coarsest matrix (all-Neumann problem) falls
//! back to the iterative solve.

use crate::linear::csr::{Csr, Op};
use crate::linear::par::Partials;
use crate::linear::pbicgstab::{pbicgstab_kernel, BiCgStabWork};
use crate::linear::pcg::{pcg_kernel, PcgWork};
use crate::linear::performance::Convergence;
use crate::linear::preconditioner::{Precond, PreconditionerKind};

/// The coarsest-level solver with its workspace.
#[derive(Debug, Clone)]
pub(crate) struct Coarsest {
    direct: bool,
    conv: Convergence,
    pre: Precond,
    pcg: PcgWork,
    bicg: BiCgStabWork,
    lu: Vec<f64>,
    piv: Vec<usize>,
    lu_ok: bool,
    symmetric: bool,
}

impl Coarsest {
    /// With the outer tolerances.
    pub fn new(direct: bool, conv: Convergence) -> Self {
        Coarsest {
            direct,
            conv: Convergence {
                max_iter: 1000,
                min_iter: 0,
                ..conv
            },
            pre: Precond::None,
            pcg: PcgWork::default(),
            bicg: BiCgStabWork::default(),
            lu: Vec::new(),
            piv: Vec::new(),
            lu_ok: false,
            symmetric: true,
        }
    }

    /// Prepare for new values of `a`.
    pub fn update(&mut self, a: &Csr, parts: &mut Partials) {
        self.symmetric = a.symmetric;
        self.pre = Precond::new(
            if a.symmetric {
                PreconditionerKind::Dic
            } else {
                PreconditionerKind::Dilu
            },
            usize::MAX,
        );
        self.pre.update(a, parts);
        self.lu_ok = self.direct && self.factor(a);
    }

    fn factor(&mut self, a: &Csr) -> bool {
        let n = a.n();
        self.lu.clear();
        self.lu.resize(n * n, 0.0);
        self.piv.resize(n, 0);
        let pat = &*a.pat;
        let mut scale = 0.0f64;
        for r in 0..n {
            self.lu[r * n + r] = a.diag[r];
            scale = scale.max(a.diag[r].abs());
            for k in pat.offsets[r] as usize..pat.offsets[r + 1] as usize {
                self.lu[r * n + pat.cols[k] as usize] = a.vals[k];
            }
        }
        let lu = &mut self.lu;
        for k in 0..n {
            let p = (k..n)
                .max_by(|&i, &j| lu[i * n + k].abs().total_cmp(&lu[j * n + k].abs()))
                .unwrap();
            if lu[p * n + k].abs() <= 1e-13 * scale {
                return false;
            }
            self.piv[k] = p;
            if p != k {
                for j in 0..n {
                    lu.swap(k * n + j, p * n + j);
                }
            }
            let d = lu[k * n + k];
            for i in k + 1..n {
                let f = lu[i * n + k] / d;
                lu[i * n + k] = f;
                if f != 0.0 {
                    for j in k + 1..n {
                        lu[i * n + j] -= f * lu[k * n + j];
                    }
                }
            }
        }
        true
    }

    /// e = A⁻¹ r (approximately, iteratively, unless direct).
    pub fn solve(&mut self, a: &Csr, e: &mut [f64], r: &[f64], parts: &mut Partials) {
        let n = a.n();
        if self.lu_ok {
            e.copy_from_slice(r);
            let lu = &self.lu;
            for k in 0..n {
                e.swap(k, self.piv[k]);
            }
            for i in 0..n {
                let mut t = e[i];
                for j in 0..i {
                    t -= lu[i * n + j] * e[j];
                }
                e[i] = t;
            }
            for i in (0..n).rev() {
                let mut t = e[i];
                for j in i + 1..n {
                    t -= lu[i * n + j] * e[j];
                }
                e[i] = t / lu[i * n + i];
            }
            return;
        }
        e.fill(0.0);
        let op = Op::new(a);
        if self.symmetric {
            pcg_kernel(&op, &self.pre, e, r, &self.conv, &mut self.pcg, parts);
        } else {
            pbicgstab_kernel(&op, &self.pre, e, r, &self.conv, &mut self.bicg, parts);
        }
    }
}
