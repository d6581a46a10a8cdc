//! DIC and DILU: diagonal incomplete Cholesky / LU preconditioning.
//!
//! Write A = L + D_A + U (strict lower part, diagonal, strict upper part in cell order). The
//! diagonal-based incomplete factorisation keeps the off-diagonal coefficients of A and
//! modifies only the diagonal:
//!
//! M = (D + L) D⁻¹ (D + U),   D_P = a_PP − Σ_{j<P, j~P} a_Pj a_jP / D_j,
//!
//! so that M agrees with A on the pattern except for the diagonal fill-in. With A symmetric
//! (a_Pj = a_jP) this is DIC (OpenFOAM's `DICPreconditioner`, D_P = a_PP − Σ a_Pj² / D_j); for
//! an asymmetric A it is DILU (`DILUPreconditioner`). Applying w = M⁻¹ r is one forward and one
//! backward substitution:
//!
//! forward  (P ascending):  w_P = D_P⁻¹ (r_P − Σ_{j<P} a_Pj w_j),
//! backward (P descending): w_P ← w_P − D_P⁻¹ Σ_{j>P} a_Pj w_j,
//!
//! and Mᵀ⁻¹ (for PBiCG) the same with a_Pj replaced by a_jP.
//!
//! Both recurrences run per cell block ([`super::super::blocks`]): couplings between blocks
//! are left out of the factorisation (block-Jacobi, as between processors in OpenFOAM), which
//! makes the kernels parallel and independent of the thread count. A matrix of one block gets
//! OpenFOAM's factorisation exactly.

use crate::linear::csr::Csr;
use crate::linear::par;

/// The factorised diagonal, 1/D, per block.
#[derive(Debug, Clone, Default)]
pub(crate) struct DiagonalIlu {
    /// 1/D_P.
    pub rd: Vec<f64>,
    /// a_Pj / D_P for every stored entry of row P (the row order of the matrix's values):
    /// the substitutions then chain one fused multiply–add per neighbour and no division
    /// or scaling on the recurrence's critical path.
    scaled: Vec<f64>,
    /// Cells per block.
    pub block: usize,
}

impl DiagonalIlu {
    /// Empty, with `block` cells per block.
    pub fn new(block: usize) -> Self {
        DiagonalIlu {
            rd: Vec::new(),
            scaled: Vec::new(),
            block,
        }
    }

    /// Factorise `a`.
    pub fn factor(&mut self, a: &Csr) {
        let pat = &*a.pat;
        self.rd.resize(a.n(), 0.0);
        par::for_blocks(&mut self.rd, self.block, |s, rd| {
            for (i, r) in (s..s + rd.len()).enumerate() {
                let mut d = a.diag[r];
                for k in pat.offsets[r] as usize..pat.lo_end[r] as usize {
                    let j = pat.cols[k] as usize;
                    if j >= s {
                        d -= a.vals[k] * a.val_t(k) * rd[j - s];
                    }
                }
                rd[i] = 1.0 / d;
            }
        });
        self.scaled.resize(a.vals.len(), 0.0);
        let rd = &self.rd;
        for (r, &d) in rd.iter().enumerate() {
            let (o, e) = (pat.offsets[r] as usize, pat.offsets[r + 1] as usize);
            for (s, &v) in self.scaled[o..e].iter_mut().zip(&a.vals[o..e]) {
                *s = d * v;
            }
        }
    }

    /// w = M⁻¹ r (`transpose`: w = M⁻ᵀ r).
    pub fn apply(&self, a: &Csr, r: &[f64], w: &mut [f64], transpose: bool) {
        if transpose && !a.symmetric {
            // M⁻ᵀ (PBiCG only): the coefficients a_jP, not pre-scaled
            self.substitute::<false>(a, &a.vals_t, r, w);
        } else {
            self.substitute::<true>(a, &self.scaled, r, w);
        }
    }

    /// The forward and backward substitutions with the coefficients `vals` (row order of
    /// the matrix's values). `SCALED`: `vals` are a_Pj/D_P, so w_P = r_P/D_P − Σ_{j<P} vals w_j
    /// and w_P ← w_P − Σ_{j>P} vals w_j (one fused multiply–add per neighbour on the
    /// recurrence); otherwise they are a_Pj and each row is scaled by 1/D_P.
    fn substitute<const SCALED: bool>(&self, a: &Csr, vals: &[f64], r: &[f64], w: &mut [f64]) {
        if w.len() <= self.block {
            return self.substitute_whole::<SCALED>(a, vals, r, w);
        }
        let pat = &*a.pat;
        let rd = &self.rd;
        par::for_blocks(w, self.block, |s, wb| {
            let e = s + wb.len();
            for c in s..e {
                let (o, l) = (pat.offsets[c] as usize, pat.lo_end[c] as usize);
                let mut t = if SCALED { rd[c] * r[c] } else { r[c] };
                for (&j, &v) in pat.cols[o..l].iter().zip(&vals[o..l]) {
                    let j = j as usize;
                    if j >= s {
                        t -= v * wb[j - s];
                    }
                }
                wb[c - s] = if SCALED { t } else { rd[c] * t };
            }
            for c in (s..e).rev() {
                let (l, o) = (pat.lo_end[c] as usize, pat.offsets[c + 1] as usize);
                let mut t = if SCALED { wb[c - s] } else { 0.0 };
                for (&j, &v) in pat.cols[l..o].iter().zip(&vals[l..o]) {
                    let j = j as usize;
                    if j < e {
                        if SCALED {
                            t -= v * wb[j - s];
                        } else {
                            t += v * wb[j - s];
                        }
                    }
                }
                wb[c - s] = if SCALED { t } else { wb[c - s] - rd[c] * t };
            }
        });
    }
}

impl DiagonalIlu {
    /// [`DiagonalIlu::substitute`] of a matrix that is one block (every neighbour in it):
    /// the same operations in the same order (bit-identical), indexed without bounds checks.
    fn substitute_whole<const SCALED: bool>(
        &self,
        a: &Csr,
        vals: &[f64],
        r: &[f64],
        w: &mut [f64],
    ) {
        let pat = &*a.pat;
        let rd = &self.rd;
        let n = w.len();
        let (off, lo_end, cols) = (&pat.offsets, &pat.lo_end, &pat.cols);
        assert!(pat.n == n && r.len() == n && rd.len() == n);
        assert_eq!(vals.len(), cols.len(), "DILU: values off the pattern");
        // SAFETY: a checked pattern (CsrPattern::checked): offsets ascending to nnz =
        // vals.len(), off[c] <= lo_end[c] <= off[c + 1], every column below n; r, rd and w
        // have n entries (asserted above)
        unsafe {
            for c in 0..n {
                let (o, l) = (
                    *off.get_unchecked(c) as usize,
                    *lo_end.get_unchecked(c) as usize,
                );
                let mut t = if SCALED {
                    rd.get_unchecked(c) * r.get_unchecked(c)
                } else {
                    *r.get_unchecked(c)
                };
                for k in o..l {
                    t -= vals.get_unchecked(k) * w.get_unchecked(*cols.get_unchecked(k) as usize);
                }
                *w.get_unchecked_mut(c) = if SCALED { t } else { rd.get_unchecked(c) * t };
            }
            for c in (0..n).rev() {
                let (l, o) = (
                    *lo_end.get_unchecked(c) as usize,
                    *off.get_unchecked(c + 1) as usize,
                );
                let mut t = if SCALED { *w.get_unchecked(c) } else { 0.0 };
                for k in l..o {
                    let v =
                        vals.get_unchecked(k) * w.get_unchecked(*cols.get_unchecked(k) as usize);
                    if SCALED {
                        t -= v;
                    } else {
                        t += v;
                    }
                }
                *w.get_unchecked_mut(c) = if SCALED {
                    t
                } else {
                    w.get_unchecked(c) - rd.get_unchecked(c) * t
                };
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::linear::csr::Loaded;
    use crate::linear::par::Partials;
    use crate::linear::test_util::{convection_diffusion, poisson_box};

    /// OpenFOAM's face-loop DILU (`DILUPreconditioner::calcReciprocalD` / `precondition`),
    /// transcribed, on a one-block matrix.
    fn openfoam_dilu(m: &crate::matrix::LduMatrix, r: &[f64]) -> Vec<f64> {
        let (l, u) = (&m.addr.lower, &m.addr.upper);
        let mut rd = m.diag.clone();
        for f in 0..l.len() {
            rd[u[f] as usize] -= m.upper[f] * m.lower[f] / rd[l[f] as usize];
        }
        for v in &mut rd {
            *v = 1.0 / *v;
        }
        let mut w: Vec<f64> = rd.iter().zip(r).map(|(a, b)| a * b).collect();
        // faces sorted by neighbour (OpenFOAM's losort)
        let mut losort: Vec<usize> = (0..l.len()).collect();
        losort.sort_by_key(|&f| (u[f], f));
        for &f in &losort {
            let (lf, uf) = (l[f] as usize, u[f] as usize);
            w[uf] -= rd[uf] * m.lower[f] * w[lf];
        }
        for f in (0..l.len()).rev() {
            let (lf, uf) = (l[f] as usize, u[f] as usize);
            w[lf] -= rd[lf] * m.upper[f] * w[uf];
        }
        w
    }

    #[test]
    fn matches_openfoam_on_one_block() {
        for m in [poisson_box(6, 5, 4).0, convection_diffusion(7, 5, 4, 5.0).0] {
            let mut p = Partials::default();
            let mut l = Loaded::default();
            l.load(&m, &mut p);
            let a = l.csr.as_ref().unwrap();
            let mut ilu = DiagonalIlu::new(usize::MAX);
            ilu.factor(a);
            let r: Vec<f64> = (0..m.n()).map(|i| (i as f64).cos()).collect();
            let mut w = vec![0.0; m.n()];
            ilu.apply(a, &r, &mut w, false);
            let w0 = openfoam_dilu(&m, &r);
            for (x, y) in w.iter().zip(&w0) {
                assert!((x - y).abs() <= 1e-12 * (1.0 + y.abs()), "{x} vs {y}");
            }
        }
    }
}
