//! The solvers' working copy of an [`LduMatrix`]: compressed rows.
//!
//! OpenFOAM's LDU storage keeps one `upper`/`lower` coefficient per internal face f with owner
//! O(f) < neighbour N(f):
//!
//! (A x)_P = d_P x_P + Σ_{f: O(f)=P} u_f x_{N(f)} + Σ_{f: N(f)=P} l_f x_{O(f)}.
//!
//! Row P of the compressed-row copy holds the same terms with the column indices sorted: first
//! the *lower part* (columns j < P, coefficients l_f), then the *upper part* (j > P,
//! coefficients u_f). Products, Gauss-Seidel sweeps and triangular solves then stream through
//! contiguous memory, and each row is an independent, fixed-order sum, so parallel products are
//! exact. The pattern (columns, the map back to faces, the transposed entry of each entry) is
//! built once per mesh and shared; the values are refilled from the LDU matrix on every solve.
//!
//! Coupled-interface terms ([`LduInterface`]) are not copied: [`Op`] adds them after the rows.

use super::par::{self, Partials};
use crate::matrix::{LduAddressing, LduInterface, LduMatrix};
use std::sync::Arc;

/// Bit marking an entry whose row is the face owner (coefficient `upper`).
const OWN: u32 = 1 << 31;

/// Sparsity pattern in compressed rows, with the map back to LDU faces.
#[derive(Debug, Clone)]
pub(crate) struct CsrPattern {
    /// Number of rows.
    pub n: usize,
    /// `n + 1` row offsets.
    pub offsets: Vec<u32>,
    /// End of the lower part (columns < row) of each row.
    pub lo_end: Vec<u32>,
    /// Column of each entry.
    pub cols: Vec<u32>,
    /// LDU face of each entry, with [`OWN`] set for upper coefficients.
    pub src: Vec<u32>,
}

impl CsrPattern {
    /// From owner ("lower") and neighbour ("upper") addresses of the faces.
    pub fn new(n: usize, lower: &[u32], upper: &[u32]) -> Self {
        let nf = lower.len();
        let mut count = vec![0u32; n + 1];
        for (&l, &u) in lower.iter().zip(upper) {
            count[l as usize + 1] += 1;
            count[u as usize + 1] += 1;
        }
        for i in 0..n {
            count[i + 1] += count[i];
        }
        let offsets = count;
        let mut fill: Vec<u32> = offsets[..n].to_vec();
        let nnz = 2 * nf;
        let mut cols = vec![0u32; nnz];
        let mut src = vec![0u32; nnz];
        for f in 0..nf {
            let (l, u) = (lower[f] as usize, upper[f] as usize);
            let k = fill[l] as usize;
            cols[k] = u as u32;
            src[k] = f as u32 | OWN;
            fill[l] += 1;
            let k = fill[u] as usize;
            cols[k] = l as u32;
            src[k] = f as u32;
            fill[u] += 1;
        }
        let mut lo_end = vec![0u32; n];
        let mut row: Vec<(u32, u32)> = Vec::new();
        for r in 0..n {
            let (a, b) = (offsets[r] as usize, offsets[r + 1] as usize);
            if cols[a..b].windows(2).all(|w| w[0] < w[1]) {
                // upper-triangular face order gives sorted rows
                lo_end[r] = (a + cols[a..b].partition_point(|&c| (c as usize) < r)) as u32;
                continue;
            }
            row.clear();
            row.extend(cols[a..b].iter().copied().zip(src[a..b].iter().copied()));
            row.sort_unstable();
            let mut le = a;
            for (k, &(c, s)) in row.iter().enumerate() {
                cols[a + k] = c;
                src[a + k] = s;
                if (c as usize) < r {
                    le = a + k + 1;
                }
            }
            lo_end[r] = le as u32;
        }
        CsrPattern {
            n,
            offsets,
            lo_end,
            cols,
            src,
        }
        .checked()
    }

    /// This pattern with the faces (`lower[k]`, `upper[k]`) added, numbered from `nb` (this
    /// pattern's number of faces) on: what [`CsrPattern::new`] of the joined face lists
    /// gives, by copying the rows that gain nothing and merging the new entries into the
    /// others (rows sorted by column, then by entry, as `new` sorts them).
    pub fn with_appended_faces(&self, nb: usize, lower: &[u32], upper: &[u32]) -> Self {
        let n = self.n;
        // the new entries (row, column, source), as `new` orders a row's entries
        let mut ex: Vec<(u32, u32, u32)> = Vec::with_capacity(2 * lower.len());
        for (k, (&l, &u)) in lower.iter().zip(upper).enumerate() {
            let f = (nb + k) as u32;
            ex.push((l, u, f | OWN));
            ex.push((u, l, f));
        }
        ex.sort_unstable();
        let nnz = self.cols.len() + ex.len();
        let mut offsets = Vec::with_capacity(n + 1);
        let mut lo_end = Vec::with_capacity(n);
        let mut cols = Vec::with_capacity(nnz);
        let mut src = Vec::with_capacity(nnz);
        // rows from..to copied as they are, their offsets shifted to where they land
        let copy = |from: usize,
                    to: usize,
                    offsets: &mut Vec<u32>,
                    lo_end: &mut Vec<u32>,
                    cols: &mut Vec<u32>,
                    src: &mut Vec<u32>| {
            let (a, b) = (self.offsets[from] as usize, self.offsets[to] as usize);
            let shift = cols.len() as i64 - a as i64;
            offsets.extend(
                self.offsets[from..to]
                    .iter()
                    .map(|&o| (o as i64 + shift) as u32),
            );
            lo_end.extend(
                self.lo_end[from..to]
                    .iter()
                    .map(|&o| (o as i64 + shift) as u32),
            );
            cols.extend_from_slice(&self.cols[a..b]);
            src.extend_from_slice(&self.src[a..b]);
        };
        let mut next = 0usize;
        let mut i = 0;
        while i < ex.len() {
            let r = ex[i].0 as usize;
            let mut j = i;
            while j < ex.len() && ex[j].0 as usize == r {
                j += 1;
            }
            copy(next, r, &mut offsets, &mut lo_end, &mut cols, &mut src);
            // row r: its entries and the new ones, merged by (column, source)
            offsets.push(cols.len() as u32);
            let (a, b) = (self.offsets[r] as usize, self.offsets[r + 1] as usize);
            let (mut p, mut q) = (a, i);
            while p < b || q < j {
                let take_old =
                    q == j || (p < b && (self.cols[p], self.src[p]) < (ex[q].1, ex[q].2));
                if take_old {
                    cols.push(self.cols[p]);
                    src.push(self.src[p]);
                    p += 1;
                } else {
                    cols.push(ex[q].1);
                    src.push(ex[q].2);
                    q += 1;
                }
            }
            let row = &cols[offsets[r] as usize..];
            lo_end.push(offsets[r] + row.partition_point(|&c| (c as usize) < r) as u32);
            next = r + 1;
            i = j;
        }
        copy(next, n, &mut offsets, &mut lo_end, &mut cols, &mut src);
        offsets.push(cols.len() as u32);
        CsrPattern {
            n,
            offsets,
            lo_end,
            cols,
            src,
        }
        .checked()
    }

    /// The invariants the row kernels index by without bounds checks ([`row_dot`], the
    /// one-block Gauss-Seidel and DILU sweeps), checked once when a pattern is made (both
    /// constructors; a pattern is immutable once shared through its `Arc`): n + 1
    /// ascending offsets from 0 to nnz, off[r] <= lo_end[r] <= off[r + 1], every column
    /// below n, the columns below lo_end[r] below r and the others above it.
    fn checked(self) -> Self {
        let n = self.n;
        assert!(
            self.offsets.len() == n + 1
                && self.lo_end.len() == n
                && self.offsets[0] == 0
                && self.offsets[n] as usize == self.cols.len()
                && self.src.len() == self.cols.len(),
            "CsrPattern: inconsistent lengths"
        );
        for r in 0..n {
            let (a, l, b) = (
                self.offsets[r] as usize,
                self.lo_end[r] as usize,
                self.offsets[r + 1] as usize,
            );
            assert!(a <= l && l <= b, "CsrPattern: row {r}'s offsets");
            assert!(
                self.cols[a..l].iter().all(|&c| (c as usize) < r)
                    && self.cols[l..b]
                        .iter()
                        .all(|&c| (c as usize) > r && (c as usize) < n),
                "CsrPattern: row {r}'s columns"
            );
        }
        self
    }

    /// From an LDU addressing.
    pub fn from_ldu(a: &LduAddressing) -> Self {
        Self::new(a.n_cells, &a.lower, &a.upper)
    }

    /// Number of off-diagonal entries.
    pub fn nnz(&self) -> usize {
        self.cols.len()
    }
}

/// Values on a [`CsrPattern`].
#[derive(Debug, Clone)]
pub(crate) struct Csr {
    /// The pattern.
    pub pat: Arc<CsrPattern>,
    /// Diagonal.
    pub diag: Vec<f64>,
    /// Off-diagonal values, per entry.
    pub vals: Vec<f64>,
    /// Row sums Σⱼ a_ij including interface coefficients (OpenFOAM's `sumA`).
    pub row_sum: Vec<f64>,
    /// 1 / a_PP.
    pub rdiag: Vec<f64>,
    /// Transposed values (entry (P, j) holds a_jP), kept for asymmetric matrices only
    /// (empty when symmetric: then a_jP = a_Pj).
    pub vals_t: Vec<f64>,
    /// True when the values are symmetric.
    pub symmetric: bool,
}

impl Csr {
    /// Zero values on `pat`.
    pub fn zeros(pat: Arc<CsrPattern>) -> Self {
        let (n, nnz) = (pat.n, pat.nnz());
        Csr {
            pat,
            diag: vec![0.0; n],
            vals: vec![0.0; nnz],
            row_sum: vec![0.0; n],
            rdiag: vec![0.0; n],
            vals_t: Vec::new(),
            symmetric: true,
        }
    }

    /// Number of rows.
    pub fn n(&self) -> usize {
        self.pat.n
    }

    /// Move to another pattern with the same rows (values to be filled again).
    pub fn set_pattern(&mut self, pat: Arc<CsrPattern>) {
        assert_eq!(pat.n, self.pat.n, "set_pattern: another number of rows");
        self.vals.resize(pat.nnz(), 0.0);
        self.pat = pat;
    }

    /// Copy the values of an LDU matrix given by its coefficient arrays.
    pub fn fill(
        &mut self,
        diag: &[f64],
        lower: &[f64],
        upper: &[f64],
        interfaces: &[Arc<dyn LduInterface>],
        parts: &mut Partials,
    ) {
        let pat = &*self.pat;
        par::copy(diag, &mut self.diag, parts);
        fill_vals(pat, &mut self.vals, lower, upper, parts);
        let (vals, d) = (&self.vals, &self.diag);
        par::map_chunks2::<(), _>(&mut self.row_sum, &mut self.rdiag, parts, |s, rc, dc| {
            for i in 0..rc.len() {
                let c = s + i;
                let (a, b) = (pat.offsets[c] as usize, pat.offsets[c + 1] as usize);
                rc[i] = d[c] + vals[a..b].iter().sum::<f64>();
                dc[i] = 1.0 / d[c];
            }
        });
        if !interfaces.is_empty() {
            let ones = vec![1.0; pat.n];
            let mut extra = vec![0.0; pat.n];
            for i in interfaces {
                i.add_product(&ones, &mut extra);
            }
            for (r, e) in self.row_sum.iter_mut().zip(&extra) {
                *r += e;
            }
        }
        self.symmetric = lower == upper;
        if self.symmetric {
            self.vals_t = Vec::new();
        } else {
            self.vals_t.resize(pat.nnz(), 0.0);
            // the transposed entry comes from the same face, other side
            fill_vals(pat, &mut self.vals_t, upper, lower, parts);
        }
    }

    /// a_jP for entry k = (P, j).
    #[inline]
    pub fn val_t(&self, k: usize) -> f64 {
        if self.symmetric {
            self.vals[k]
        } else {
            self.vals_t[k]
        }
    }

    /// Load `m` (values only; the pattern must be `m`'s).
    pub fn fill_from(&mut self, m: &LduMatrix, parts: &mut Partials) {
        self.fill(&m.diag, &m.lower, &m.upper, &m.interfaces, parts);
    }
}

fn fill_vals(
    pat: &CsrPattern,
    vals: &mut [f64],
    lower: &[f64],
    upper: &[f64],
    parts: &mut Partials,
) {
    // entries are split into fixed chunks; each entry depends on its own index only
    par::map_chunks1::<(), _>(vals, parts, |s, vc| {
        for (i, v) in vc.iter_mut().enumerate() {
            let src = pat.src[s + i];
            let f = (src & !OWN) as usize;
            *v = if src & OWN != 0 { upper[f] } else { lower[f] };
        }
    });
}

/// Σ_k v_k x_{j_k} over one row, with two accumulators (a shorter dependency chain).
/// `cols` is a row of a [`CsrPattern`] and `x` has its `n` entries, so every column indexes
/// `x` (checked in debug builds; the pattern's invariant, [`CsrPattern::checked`]).
#[inline(always)]
pub(crate) fn row_dot(cols: &[u32], vals: &[f64], x: &[f64]) -> f64 {
    debug_assert!(cols.iter().all(|&c| (c as usize) < x.len()));
    let (mut s0, mut s1) = (0.0, 0.0);
    let mut it = cols.chunks_exact(2).zip(vals.chunks_exact(2));
    for (c, v) in &mut it {
        // SAFETY: every column of a checked pattern is below n = x.len() (the callers
        // assert the length)
        unsafe {
            s0 += v[0] * x.get_unchecked(c[0] as usize);
            s1 += v[1] * x.get_unchecked(c[1] as usize);
        }
    }
    if cols.len() % 2 == 1 {
        let k = cols.len() - 1;
        s0 += vals[k] * x[cols[k] as usize];
    }
    s0 + s1
}

/// A matrix with its coupled interfaces: the operator the Krylov methods and smoothers see.
#[derive(Clone, Copy)]
pub(crate) struct Op<'a> {
    /// Rows.
    pub a: &'a Csr,
    /// Interface terms, added after the rows.
    pub interfaces: &'a [Arc<dyn LduInterface>],
}

impl<'a> Op<'a> {
    /// Without interfaces.
    pub fn new(a: &'a Csr) -> Self {
        Op { a, interfaces: &[] }
    }

    /// Number of rows.
    pub fn n(&self) -> usize {
        self.a.n()
    }

    /// y = A x, returning Σᵢ g(i, yᵢ) accumulated in the same pass (deterministic).
    pub fn amul_with<P, G>(&self, x: &[f64], y: &mut [f64], parts: &mut Partials, g: G) -> P
    where
        P: par::Acc,
        Partials: par::HasBuf<P>,
        G: Fn(usize, f64) -> P + Sync + Send,
    {
        let a = self.a;
        let pat = &*a.pat;
        // (row_dot indexes x by the pattern's columns, all below n)
        assert_eq!(x.len(), pat.n, "amul: x has the wrong length");
        let rows = |s: usize, yc: &mut [f64], fused: bool| -> P {
            let mut acc = P::default();
            for (i, yv) in yc.iter_mut().enumerate() {
                let c = s + i;
                let (lo, hi) = (pat.offsets[c] as usize, pat.offsets[c + 1] as usize);
                let t = a.diag[c] * x[c] + row_dot(&pat.cols[lo..hi], &a.vals[lo..hi], x);
                *yv = t;
                if fused {
                    acc = acc.add(g(c, t));
                }
            }
            acc
        };
        if self.interfaces.is_empty() {
            par::map_chunks1::<P, _>(y, parts, |s, yc| rows(s, yc, true))
        } else {
            par::map_chunks1::<(), _>(y, parts, |s, yc| {
                rows(s, yc, false);
            });
            for i in self.interfaces {
                i.add_product(x, y);
            }
            let y: &[f64] = y;
            par::map_ranges::<P, _>(y.len(), parts, |s, e| {
                (s..e).fold(P::default(), |acc, c| acc.add(g(c, y[c])))
            })
        }
    }

    /// y = A x.
    pub fn amul(&self, x: &[f64], y: &mut [f64], parts: &mut Partials) {
        self.amul_with::<(), _>(x, y, parts, |_, _| ());
    }

    /// y = A x and Σ yᵢ wᵢ.
    pub fn amul_dot(&self, x: &[f64], y: &mut [f64], w: &[f64], parts: &mut Partials) -> f64 {
        self.amul_with::<f64, _>(x, y, parts, |c, yc| yc * w[c])
    }

    /// y = Aᵀ x (interfaces are taken as symmetric, as OpenFOAM's `Tmul` does).
    pub fn tmul(&self, x: &[f64], y: &mut [f64], parts: &mut Partials) {
        let a = self.a;
        let pat = &*a.pat;
        par::map_chunks1::<(), _>(y, parts, |s, yc| {
            for (i, yv) in yc.iter_mut().enumerate() {
                let c = s + i;
                let (lo, hi) = (pat.offsets[c] as usize, pat.offsets[c + 1] as usize);
                let mut t = a.diag[c] * x[c];
                for k in lo..hi {
                    t += a.val_t(k) * x[pat.cols[k] as usize];
                }
                *yv = t;
            }
        });
        for i in self.interfaces {
            i.add_product(x, y);
        }
    }

    /// r = b − A x and Σ |rᵢ|.
    pub fn residual_mag(&self, x: &[f64], b: &[f64], r: &mut [f64], parts: &mut Partials) -> f64 {
        if self.interfaces.is_empty() {
            let a = self.a;
            let pat = &*a.pat;
            assert_eq!(x.len(), pat.n, "residual: x has the wrong length");
            par::map_chunks1::<f64, _>(r, parts, |s, rc| {
                let mut acc = 0.0;
                for (i, rv) in rc.iter_mut().enumerate() {
                    let c = s + i;
                    let (lo, hi) = (pat.offsets[c] as usize, pat.offsets[c + 1] as usize);
                    let t =
                        b[c] - a.diag[c] * x[c] - row_dot(&pat.cols[lo..hi], &a.vals[lo..hi], x);
                    *rv = t;
                    acc += t.abs();
                }
                acc
            })
        } else {
            self.amul(x, r, parts);
            par::map_chunks1::<f64, _>(r, parts, |s, rc| {
                let mut acc = 0.0;
                for (i, rv) in rc.iter_mut().enumerate() {
                    *rv = b[s + i] - *rv;
                    acc += rv.abs();
                }
                acc
            })
        }
    }

    /// OpenFOAM's normalisation factor (`lduMatrix::solver::normFactor`):
    ///
    /// n = Σᵢ ( |(A x)ᵢ − (A x̄)ᵢ| + |bᵢ − (A x̄)ᵢ| ) + 10⁻²⁰,   x̄ = average(x),
    ///
    /// with A x̄ evaluated as OpenFOAM does, `sumA · x̄` (row sums times the average).
    pub fn norm_factor(&self, x: &[f64], b: &[f64], ax: &[f64], parts: &mut Partials) -> f64 {
        let n = self.n();
        if n == 0 {
            return 1e-20;
        }
        let xref = par::sum(x, parts) / n as f64;
        let rs = &self.a.row_sum;
        par::map_ranges::<f64, _>(n, parts, |s, e| {
            let mut acc = 0.0;
            for i in s..e {
                let pa = rs[i] * xref;
                acc += (ax[i] - pa).abs() + (b[i] - pa).abs();
            }
            acc
        }) + 1e-20
    }
}

/// The compressed-row copy of a user's [`LduMatrix`], with its pattern cached per addressing.
#[derive(Debug, Default)]
pub(crate) struct Loaded {
    addr: Option<Arc<LduAddressing>>,
    /// The values (None before the first load).
    pub csr: Option<Csr>,
}

impl Loaded {
    /// Load `m`'s values; rebuilds the pattern when `m` lives on another addressing. Returns
    /// true when the pattern is new.
    pub fn load(&mut self, m: &LduMatrix, parts: &mut Partials) -> bool {
        let (same, ptr) = match &self.addr {
            Some(a) if Arc::ptr_eq(a, &m.addr) => (true, true),
            // (two re-stitchings of one base: only the appended faces can differ)
            Some(a) => {
                let from = match (a.appended_at, m.addr.appended_at) {
                    (Some(x), Some(y)) if x == y => x.0,
                    _ => 0,
                };
                let same = a.n_cells == m.addr.n_cells
                    && a.lower.len() == m.addr.lower.len()
                    && a.lower[from..] == m.addr.lower[from..]
                    && a.upper[from..] == m.addr.upper[from..];
                (same, false)
            }
            None => (false, false),
        };
        if !same || self.csr.is_none() {
            let pat = m.addr.csr_pattern();
            match &mut self.csr {
                // same sizes: keep the value arrays
                Some(c) if c.pat.n == pat.n && c.pat.nnz() == pat.nnz() => c.pat = pat,
                _ => self.csr = Some(Csr::zeros(pat)),
            }
        }
        if !ptr {
            self.addr = Some(m.addr.clone());
        }
        self.csr.as_mut().unwrap().fill_from(m, parts);
        !same
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::linear::test_util::{convection_diffusion, poisson_box};

    #[test]
    #[should_panic(expected = "columns")]
    fn a_pattern_with_a_column_out_of_range_is_refused() {
        // the unchecked row kernels rely on every column being below n
        let mut p = CsrPattern::new(3, &[0, 1], &[1, 2]);
        p.cols[0] = 7;
        let _ = p.checked();
    }

    #[test]
    fn csr_products_match_ldu() {
        for m in [poisson_box(5, 4, 3).0, convection_diffusion(6, 5, 4, 3.0).0] {
            let mut p = Partials::default();
            let mut l = Loaded::default();
            l.load(&m, &mut p);
            let a = l.csr.as_ref().unwrap();
            let op = Op::new(a);
            let n = m.n();
            let x: Vec<f64> = (0..n).map(|i| (i as f64 * 0.37).sin()).collect();
            let (mut y1, mut y2) = (vec![0.0; n], vec![0.0; n]);
            m.amul(&x, &mut y1);
            op.amul(&x, &mut y2, &mut p);
            for (a, b) in y1.iter().zip(&y2) {
                assert!((a - b).abs() < 1e-12 * (1.0 + a.abs()));
            }
            m.tmul(&x, &mut y1);
            op.tmul(&x, &mut y2, &mut p);
            for (a, b) in y1.iter().zip(&y2) {
                assert!((a - b).abs() < 1e-12 * (1.0 + a.abs()));
            }
            // lower parts hold columns below the row, sorted
            let pat = &a.pat;
            for r in 0..n {
                let (s, le, e) = (
                    pat.offsets[r] as usize,
                    pat.lo_end[r] as usize,
                    pat.offsets[r + 1] as usize,
                );
                assert!(pat.cols[s..le].iter().all(|&c| (c as usize) < r));
                assert!(pat.cols[le..e].iter().all(|&c| (c as usize) > r));
                assert!(pat.cols[s..e].windows(2).all(|w| w[0] < w[1]));
            }
        }
    }
}
