//! Gauss-Seidel smoothing (OpenFOAM's `GaussSeidelSmoother`, `symGaussSeidelSmoother`).
//!
//! One forward sweep visits the cells in ascending order and solves each equation for its own
//! unknown with the newest neighbour values:
//!
//! x_P ← ( b_P − Σ_{j<P} a_Pj x_j^{new} − Σ_{j>P} a_Pj x_j^{old} ) / a_PP.
//!
//! A backward sweep visits the cells in descending order (new values for j > P). The symmetric
//! variant does one forward and one backward sweep per sweep. Coupled-interface terms are
//! evaluated with the values at the start of each sweep and moved to the source,
//! b' = b − A_interfaces x^{old}, as OpenFOAM does.
//!
//! Parallelisation ([`crate::linear::blocks`]): the sweep runs independently on fixed blocks of
//! consecutive cells; a neighbour in another block contributes its value from the start of the
//! sweep (like a processor neighbour in a decomposed OpenFOAM run). The new values go to a
//! second buffer, so reading start-of-sweep values while other blocks write is race-free; the
//! buffers swap roles from sweep to sweep, and only an odd number of half-sweeps costs one
//! final copy. A matrix of [`crate::linear::par::TEAM_MIN`] rows up to one block is cut into
//! two blocks where [`crate::linear::par::half`] cuts it (the length alone decides, so the
//! result does not depend on the thread count), which the two-thread team sweeps side by side
//! ([`crate::linear::team`]); below that it is one block, OpenFOAM's sequential sweep.

use crate::linear::csr::{Csr, Op};
use crate::linear::par::{self, Partials};

/// Workspace of a Gauss-Seidel smoother.
#[derive(Debug, Clone)]
pub(crate) struct GaussSeidel {
    block: usize,
    /// Matrices of TEAM_MIN..=block rows in two halves (false: one block up to `block`).
    halve: bool,
    other: Vec<f64>,
    bprime: Vec<f64>,
}

impl GaussSeidel {
    /// With `block` cells per block; a matrix of at most `block` rows (and at least
    /// TEAM_MIN) in two halves.
    pub fn new(block: usize) -> Self {
        GaussSeidel {
            block,
            halve: true,
            other: Vec::new(),
            bprime: Vec::new(),
        }
    }

    /// One block whatever the size: OpenFOAM's sequential sweeps.
    #[cfg(test)]
    pub fn sequential() -> Self {
        GaussSeidel {
            halve: false,
            ..GaussSeidel::new(usize::MAX)
        }
    }

    /// The block length for a matrix of `n` rows.
    fn block_len(&self, n: usize) -> usize {
        if n > self.block || !self.halve {
            self.block
        } else {
            crate::linear::par::half(n).unwrap_or(n)
        }
    }

    /// `sweeps` forward sweeps, or forward+backward pairs when `symmetric`.
    pub fn smooth(
        &mut self,
        op: &Op,
        x: &mut [f64],
        b: &[f64],
        sweeps: usize,
        symmetric: bool,
        parts: &mut Partials,
    ) {
        let n = op.n();
        if self.other.len() != n {
            self.other.resize(n, 0.0);
        }
        let halves = if symmetric { 2 * sweeps } else { sweeps };
        let block = self.block_len(n);
        let mut in_x = true;
        for h in 0..halves {
            let backward = symmetric && h % 2 == 1;
            let (old, new): (&[f64], &mut [f64]) = if in_x {
                (&*x, &mut self.other[..])
            } else {
                (&self.other[..], &mut *x)
            };
            let src: &[f64] = if op.interfaces.is_empty() {
                b
            } else {
                self.bprime.resize(n, 0.0);
                par::fill(&mut self.bprime, 0.0, parts);
                for i in op.interfaces {
                    i.add_product(old, &mut self.bprime);
                }
                for (v, bv) in self.bprime.iter_mut().zip(b) {
                    *v = bv - *v;
                }
                &self.bprime
            };
            if backward {
                sweep_backward(op.a, src, old, new, block);
            } else {
                sweep_forward(op.a, src, old, new, block);
            }
            in_x = !in_x;
        }
        if !in_x {
            par::copy(&self.other, x, parts);
        }
    }
}

/// Forward sweep: `new` ← GS(old) per block.
///
/// The recurrence runs through x_{P−1} (the previous row, usually a neighbour): the terms
/// with start-of-sweep values are summed first, the newest neighbour comes last from a
/// register, and the division is a multiplication by the stored 1/a_PP, which keeps the
/// loop-carried dependency short.
pub(crate) fn sweep_forward(a: &Csr, b: &[f64], old: &[f64], new: &mut [f64], block: usize) {
    let (n, rows) = whole_parts(a, b, old, new);
    if n <= block {
        // SAFETY: the whole matrix, lengths asserted by whole_parts
        return unsafe { forward_rows::<true>(rows, b, old, 0, new) };
    }
    par::for_blocks(new, block, |s, nb| {
        assert!(s + nb.len() <= n);
        // SAFETY: lengths asserted by whole_parts, the block inside the matrix
        unsafe { forward_rows::<false>(rows, b, old, s, nb) }
    });
}

/// Backward sweep: `new` ← GS(old) per block, cells descending (the mirror image of
/// [`sweep_forward`]).
pub(crate) fn sweep_backward(a: &Csr, b: &[f64], old: &[f64], new: &mut [f64], block: usize) {
    let (n, rows) = whole_parts(a, b, old, new);
    if n <= block {
        // SAFETY: the whole matrix, lengths asserted by whole_parts
        return unsafe { backward_rows::<true>(rows, b, old, 0, new) };
    }
    par::for_blocks(new, block, |s, nb| {
        assert!(s + nb.len() <= n);
        // SAFETY: lengths asserted by whole_parts, the block inside the matrix
        unsafe { backward_rows::<false>(rows, b, old, s, nb) }
    });
}

/// A matrix's rows as the sweeps index them: offsets, lo_end, columns, values, 1/diagonal.
type Rows<'a> = (&'a [u32], &'a [u32], &'a [u32], &'a [f64], &'a [f64]);

/// The arrays the sweeps index without bounds checks, with the lengths their SAFETY
/// comments rely on asserted once: (n, rows).
fn whole_parts<'a>(a: &'a Csr, b: &[f64], old: &[f64], new: &[f64]) -> (usize, Rows<'a>) {
    let pat = &*a.pat;
    let n = new.len();
    assert!(pat.n == n && b.len() == n && old.len() == n && a.rdiag.len() == n);
    assert_eq!(
        a.vals.len(),
        pat.cols.len(),
        "Gauss-Seidel: values off the pattern"
    );
    (n, (&pat.offsets, &pat.lo_end, &pat.cols, &a.vals, &a.rdiag))
}

/// Forward Gauss-Seidel over the rows s..s + nb.len() into `nb`: a lower neighbour in the
/// block takes its new value, one before it its start-of-sweep value from `old`. `WHOLE`:
/// the block is the whole matrix (s = 0), every lower neighbour's value is new and the test
/// is compiled away; the same operations in the same order either way.
///
/// # Safety
/// `rows` and the vectors as [`whole_parts`] asserts them, s + nb.len() <= n. A checked
/// pattern (CsrPattern::checked) has ascending offsets to nnz = vals.len(), off[c] <=
/// lo_end[c] <= off[c + 1] and every column below n; a lower column j < c < s + nb.len()
/// taken from the block (j >= s) indexes nb at j - s < nb.len().
#[inline(always)]
unsafe fn forward_rows<const WHOLE: bool>(
    (off, lo_end, cols, vals, rd): Rows,
    b: &[f64],
    old: &[f64],
    s: usize,
    nb: &mut [f64],
) {
    let e = s + nb.len();
    let mut prev = 0.0;
    for c in s..e {
        let k0 = *off.get_unchecked(c) as usize;
        let k1 = *lo_end.get_unchecked(c) as usize;
        let k2 = *off.get_unchecked(c + 1) as usize;
        // start-of-sweep values (upper part), a separate accumulator for a short chain
        let mut tu = 0.0;
        for k in k1..k2 {
            tu += vals.get_unchecked(k) * old.get_unchecked(*cols.get_unchecked(k) as usize);
        }
        let mut t = *b.get_unchecked(c);
        if k1 > k0 {
            for k in k0..k1 - 1 {
                let j = *cols.get_unchecked(k) as usize;
                let xj = if WHOLE || j >= s {
                    *nb.get_unchecked(j - s)
                } else {
                    *old.get_unchecked(j)
                };
                t -= vals.get_unchecked(k) * xj;
            }
            let j = *cols.get_unchecked(k1 - 1) as usize;
            let xj = if j + 1 == c && (WHOLE || j >= s) {
                prev
            } else if WHOLE || j >= s {
                *nb.get_unchecked(j - s)
            } else {
                *old.get_unchecked(j)
            };
            t -= tu;
            t -= vals.get_unchecked(k1 - 1) * xj;
        } else {
            t -= tu;
        }
        prev = t * rd.get_unchecked(c);
        *nb.get_unchecked_mut(c - s) = prev;
    }
}

/// Backward Gauss-Seidel over the rows s..s + nb.len() into `nb`, cells descending (the
/// mirror image of [`forward_rows`]: an upper neighbour in the block takes its new value).
///
/// # Safety
/// As [`forward_rows`]; an upper column s <= c < j taken from the block (j < s + nb.len())
/// indexes nb at j - s < nb.len().
#[inline(always)]
unsafe fn backward_rows<const WHOLE: bool>(
    (off, lo_end, cols, vals, rd): Rows,
    b: &[f64],
    old: &[f64],
    s: usize,
    nb: &mut [f64],
) {
    let e = s + nb.len();
    let mut prev = 0.0;
    for c in (s..e).rev() {
        let k0 = *off.get_unchecked(c) as usize;
        let k1 = *lo_end.get_unchecked(c) as usize;
        let k2 = *off.get_unchecked(c + 1) as usize;
        let mut tl = 0.0;
        for k in k0..k1 {
            tl += vals.get_unchecked(k) * old.get_unchecked(*cols.get_unchecked(k) as usize);
        }
        let mut t = *b.get_unchecked(c);
        if k2 > k1 {
            for k in k1 + 1..k2 {
                let j = *cols.get_unchecked(k) as usize;
                let xj = if WHOLE || j < e {
                    *nb.get_unchecked(j - s)
                } else {
                    *old.get_unchecked(j)
                };
                t -= vals.get_unchecked(k) * xj;
            }
            let j = *cols.get_unchecked(k1) as usize;
            let xj = if j == c + 1 && (WHOLE || j < e) {
                prev
            } else if WHOLE || j < e {
                *nb.get_unchecked(j - s)
            } else {
                *old.get_unchecked(j)
            };
            t -= tl;
            t -= vals.get_unchecked(k1) * xj;
        } else {
            t -= tl;
        }
        prev = t * rd.get_unchecked(c);
        *nb.get_unchecked_mut(c - s) = prev;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::linear::csr::Loaded;
    use crate::linear::test_util::convection_diffusion;

    /// OpenFOAM's `GaussSeidelSmoother::smooth`, transcribed (face loops, `bPrime`).
    fn openfoam_gs(m: &crate::matrix::LduMatrix, psi: &mut [f64], b: &[f64], sweeps: usize) {
        let u = &m.addr.upper;
        let n = m.n();
        let mut own_start = vec![0usize; n + 1];
        for &l in &m.addr.lower {
            own_start[l as usize + 1] += 1;
        }
        for i in 0..n {
            own_start[i + 1] += own_start[i];
        }
        for _ in 0..sweeps {
            let mut bp = b.to_vec();
            for c in 0..n {
                let mut p = bp[c];
                for f in own_start[c]..own_start[c + 1] {
                    p -= m.upper[f] * psi[u[f] as usize];
                }
                p /= m.diag[c];
                for f in own_start[c]..own_start[c + 1] {
                    bp[u[f] as usize] -= m.lower[f] * p;
                }
                psi[c] = p;
            }
        }
    }

    #[test]
    fn mid_size_matrices_are_swept_in_two_halves_on_any_pool() {
        use crate::linear::par::{half, PAR_MIN, TEAM_MIN};
        use crate::linear::test_util::with_threads;
        // 384 rows: from TEAM_MIN to PAR_MIN (the test sizes), the team's range
        let (m, b) = convection_diffusion(8, 8, 6, 4.0);
        let n = m.n();
        assert!((TEAM_MIN..PAR_MIN).contains(&n));
        let h = half(n).unwrap();
        let sweep = |threads: usize, mut gs: GaussSeidel| {
            with_threads(threads, || {
                let mut p = Partials::default();
                let mut l = Loaded::default();
                l.load(&m, &mut p);
                let a = l.csr.as_ref().unwrap();
                let mut x = vec![0.5; n];
                for symmetric in [false, true] {
                    gs.smooth(&Op::new(a), &mut x, &b, 3, symmetric, &mut p);
                }
                x
            })
        };
        let bits = |x: &[f64]| x.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
        let one = bits(&sweep(1, GaussSeidel::new(1 << 20)));
        // the same two blocks on two threads, and as fixed blocks of h rows
        assert_eq!(one, bits(&sweep(2, GaussSeidel::new(1 << 20))));
        let fixed = GaussSeidel {
            halve: false,
            ..GaussSeidel::new(h)
        };
        assert_eq!(one, bits(&sweep(1, fixed)));
        // and not the one-block sweep
        assert_ne!(one, bits(&sweep(1, GaussSeidel::sequential())));
    }

    #[test]
    fn one_block_is_openfoams_gauss_seidel() {
        let (m, b) = convection_diffusion(6, 5, 4, 4.0);
        let mut p = Partials::default();
        let mut l = Loaded::default();
        l.load(&m, &mut p);
        let a = l.csr.as_ref().unwrap();
        let mut gs = GaussSeidel::sequential();
        let mut x = vec![0.5; m.n()];
        let mut x0 = x.clone();
        gs.smooth(&Op::new(a), &mut x, &b, 3, false, &mut p);
        openfoam_gs(&m, &mut x0, &b, 3);
        for (u, v) in x.iter().zip(&x0) {
            assert!((u - v).abs() < 1e-12 * (1.0 + v.abs()));
        }
    }
}
