//! Deterministic data-parallel kernels.
//!
//! Every loop over cells is cut into chunks of [`CHUNK`] consecutive entries, a size fixed
//! independently of the number of threads. Element-wise work is trivially exact. A reduction
//! Σᵢ f(i) is evaluated as
//!
//! S = ((0 + S₀) + S₁) + … + S_{m−1},   S_k = Σ_{i ∈ chunk k} f(i) (sequential, in order),
//!
//! with the chunk partials S_k computed in parallel (rayon) and added in chunk order on the
//! calling thread. The result is therefore bit-identical for any thread count, and identical
//! between the sequential path and the parallel one. Partials go into a caller-owned buffer
//! (`collect_into_vec` reuses its capacity), so nothing is allocated once the buffer has grown.
//!
//! Below [`PAR_MIN`] entries, where handing work to rayon costs more than it saves, a loop is
//! one part below [`TEAM_MIN`] entries and two parts from there on, cut where [`half`] says
//! (the length alone decides): S = (0 + S₀) + S₁. The two parts run side by side on the
//! two-thread team ([`crate::linear::team`]) where there is one, one after the other
//! otherwise, with the same result.

use crate::linear::team::{self, Halves};
use rayon::prelude::*;

/// Entries per chunk (reduction partial / unit of parallel work).
pub(crate) const CHUNK: usize = if cfg!(test) { 256 } else { 4096 };

/// Below this many entries loops do not use rayon.
pub(crate) const PAR_MIN: usize = if cfg!(test) { 512 } else { 16384 };

/// From this many entries (and below [`PAR_MIN`]) loops are two parts (the team's halves).
/// 512 rather than 2048 (session 32): V1's GAMG levels of 1274 and 630 rows on the team too,
/// 3-5 % less wall time at 2 threads over four `scripts/bench-builds.sh` invocations (every
/// round-by-round ratio below 1, each within that day's noise); 256 was no better.
pub(crate) const TEAM_MIN: usize = if cfg!(test) { 64 } else { 512 };

/// Up to this many entries the element-wise loops of [`for_cells`] run as the team's two
/// halves in a pool of at most two threads, whatever [`PAR_MIN`] says.
pub(crate) const TEAM_MAX_ELEMENTWISE: usize = if cfg!(test) { 2048 } else { 65536 };

/// Where a loop of `n` < [`PAR_MIN`] entries is cut in two (None: one part): at the first
/// multiple of 8 from n/2 (whole cache lines of f64 to each part).
#[inline]
pub(crate) fn half(n: usize) -> Option<usize> {
    (n >= TEAM_MIN).then(|| n.div_ceil(2).next_multiple_of(8).min(n))
}

/// A reduction partial: `f64` (one sum), `[f64; 2]` (two fused sums) or `()` (no reduction).
pub(crate) trait Acc: Copy + Send + Sync + Default {
    /// `self + other`, component-wise.
    fn add(self, other: Self) -> Self;
}

impl Acc for () {
    #[inline]
    fn add(self, _: Self) -> Self {}
}

impl Acc for f64 {
    #[inline]
    fn add(self, o: Self) -> Self {
        self + o
    }
}

impl Acc for [f64; 2] {
    #[inline]
    fn add(self, o: Self) -> Self {
        [self[0] + o[0], self[1] + o[1]]
    }
}

/// Reusable buffers for chunk partials.
#[derive(Debug, Default, Clone)]
pub(crate) struct Partials {
    one: Vec<f64>,
    two: Vec<[f64; 2]>,
    unit: Vec<()>,
}

/// Gives access to the partial buffer of one accumulator type.
pub(crate) trait HasBuf<P> {
    /// The buffer for partials of type `P`.
    fn buf(&mut self) -> &mut Vec<P>;
}

impl HasBuf<f64> for Partials {
    fn buf(&mut self) -> &mut Vec<f64> {
        &mut self.one
    }
}

impl HasBuf<[f64; 2]> for Partials {
    fn buf(&mut self) -> &mut Vec<[f64; 2]> {
        &mut self.two
    }
}

impl HasBuf<()> for Partials {
    fn buf(&mut self) -> &mut Vec<()> {
        &mut self.unit
    }
}

#[inline]
fn fold<P: Acc>(v: &[P]) -> P {
    v.iter().fold(P::default(), |s, &p| s.add(p))
}

/// Σ over chunks of `f(start, end)` for `0..n`.
pub(crate) fn map_ranges<P, F>(n: usize, parts: &mut Partials, f: F) -> P
where
    P: Acc,
    Partials: HasBuf<P>,
    F: Fn(usize, usize) -> P + Sync + Send,
{
    let nc = n.div_ceil(CHUNK);
    let range = |c: usize| (c * CHUNK, ((c + 1) * CHUNK).min(n));
    if n < PAR_MIN {
        if let Some(h) = half(n) {
            let [a, b] = team::map2(|i| if i == 0 { f(0, h) } else { f(h, n) });
            return P::default().add(a).add(b);
        }
        (0..nc).fold(P::default(), |s, c| {
            let (a, b) = range(c);
            s.add(f(a, b))
        })
    } else {
        let buf: &mut Vec<P> = parts.buf();
        (0..nc)
            .into_par_iter()
            .map(|c| {
                let (a, b) = range(c);
                f(a, b)
            })
            .collect_into_vec(buf);
        fold(buf)
    }
}

/// Σ over chunks of `f(start, chunk_of_a)`, with write access to the chunk of `a`.
pub(crate) fn map_chunks1<P, F>(a: &mut [f64], parts: &mut Partials, f: F) -> P
where
    P: Acc,
    Partials: HasBuf<P>,
    F: Fn(usize, &mut [f64]) -> P + Sync + Send,
{
    if a.len() < PAR_MIN {
        if let Some(h) = half(a.len()) {
            let ha = Halves::new(a, h);
            let [p, q] = team::map2(|i| {
                // SAFETY: map2 calls each part once
                let (s, ac) = unsafe { ha.part(i) };
                f(s, ac)
            });
            return P::default().add(p).add(q);
        }
        a.chunks_mut(CHUNK)
            .enumerate()
            .fold(P::default(), |s, (c, ac)| s.add(f(c * CHUNK, ac)))
    } else {
        let buf: &mut Vec<P> = parts.buf();
        a.par_chunks_mut(CHUNK)
            .enumerate()
            .map(|(c, ac)| f(c * CHUNK, ac))
            .collect_into_vec(buf);
        fold(buf)
    }
}

/// Σ over chunks of `f(start, chunk_of_a, chunk_of_b)`, with write access to both chunks.
pub(crate) fn map_chunks2<P, F>(a: &mut [f64], b: &mut [f64], parts: &mut Partials, f: F) -> P
where
    P: Acc,
    Partials: HasBuf<P>,
    F: Fn(usize, &mut [f64], &mut [f64]) -> P + Sync + Send,
{
    debug_assert_eq!(a.len(), b.len());
    if a.len() < PAR_MIN {
        if let Some(h) = half(a.len()) {
            let (ha, hb) = (Halves::new(a, h), Halves::new(b, h));
            let [p, q] = team::map2(|i| {
                // SAFETY: map2 calls each part once
                let ((s, ac), (_, bc)) = unsafe { (ha.part(i), hb.part(i)) };
                f(s, ac, bc)
            });
            return P::default().add(p).add(q);
        }
        a.chunks_mut(CHUNK)
            .zip(b.chunks_mut(CHUNK))
            .enumerate()
            .fold(P::default(), |s, (c, (ac, bc))| s.add(f(c * CHUNK, ac, bc)))
    } else {
        let buf: &mut Vec<P> = parts.buf();
        a.par_chunks_mut(CHUNK)
            .zip(b.par_chunks_mut(CHUNK))
            .enumerate()
            .map(|(c, (ac, bc))| f(c * CHUNK, ac, bc))
            .collect_into_vec(buf);
        fold(buf)
    }
}

/// `f(start, chunk)` over blocks of `block` entries of `a` (the unit of the block-sequential
/// smoothers and preconditioners), in parallel when `a` is long enough.
pub(crate) fn for_blocks<F>(a: &mut [f64], block: usize, f: F)
where
    F: Fn(usize, &mut [f64]) + Sync + Send,
{
    let block = block.max(1);
    if a.len() <= block {
        if !a.is_empty() {
            f(0, a);
        }
    } else if a.len() < PAR_MIN {
        // blocks 0, 2, 4, … on one thread of the team, 1, 3, … on the other
        let nb = a.len().div_ceil(block);
        let len = a.len();
        let ptr = SendPtr(a.as_mut_ptr());
        team::run2(|i| {
            for k in (i..nb).step_by(2) {
                let s = k * block;
                let e = (s + block).min(len);
                // SAFETY: the blocks are disjoint and each is visited by one part only
                let c = unsafe { std::slice::from_raw_parts_mut(ptr.get().add(s), e - s) };
                f(s, c);
            }
        });
    } else {
        a.par_chunks_mut(block)
            .enumerate()
            .for_each(|(k, c)| f(k * block, c));
    }
}

/// Whether an element-wise loop of `n` entries (no reduction: where the cut falls cannot
/// change a result) goes to rayon's chunks rather than the team's halves: from [`PAR_MIN`]
/// entries, but in a pool of at most two threads only from [`TEAM_MAX_ELEMENTWISE`] (a 2-D
/// mesh's face loops, half of them empty faces, pass PAR_MIN at a few thousand cells).
fn elementwise_on_rayon(n: usize) -> bool {
    n >= PAR_MIN && !(n < TEAM_MAX_ELEMENTWISE && rayon::current_num_threads() <= 2)
}

/// `f(start, parts)` over the same entries of the `K` equal-length slices `outs`, each entry
/// written once from its own index (no reduction, so the split cannot change a result):
/// rayon over chunks of [`CHUNK`] from [`PAR_MIN`] entries on (from
/// [`TEAM_MAX_ELEMENTWISE`] in a pool of at most two threads), the team's two halves from
/// [`TEAM_MIN`], one part below.
pub(crate) fn for_cells<T: Send, const K: usize, F>(outs: [&mut [T]; K], f: F)
where
    F: Fn(usize, [&mut [T]; K]) + Sync + Send,
{
    let n = outs.first().map_or(0, |s| s.len());
    assert!(
        outs.iter().all(|s| s.len() == n),
        "for_cells: slices of unequal length"
    );
    let ptrs: [SendPtr<T>; K] = outs.map(|s| SendPtr(s.as_mut_ptr()));
    let part = |a: usize, b: usize| {
        // SAFETY: the parts are disjoint ranges of slices borrowed mutably for this call,
        // each range handed to one call only
        let sl: [&mut [T]; K] = std::array::from_fn(|k| unsafe {
            std::slice::from_raw_parts_mut(ptrs[k].get().add(a), b - a)
        });
        f(a, sl);
    };
    if elementwise_on_rayon(n) {
        (0..n.div_ceil(CHUNK))
            .into_par_iter()
            .for_each(|c| part(c * CHUNK, ((c + 1) * CHUNK).min(n)));
    } else if let Some(h) = half(n) {
        team::run2(|i| if i == 0 { part(0, h) } else { part(h, n) });
    } else if n > 0 {
        part(0, n);
    }
}

/// `(a(), b())` side by side for work on `n` cells: on the team below [`PAR_MIN`] (a
/// hand-over of ~0.1 µs instead of waking a rayon worker), by `rayon::join` from there on
/// (the team held, so that the branches' smaller loops do not start a third thread).
pub(crate) fn join<A, B, RA, RB>(n: usize, a: A, b: B) -> (RA, RB)
where
    A: FnOnce() -> RA + Send,
    B: FnOnce() -> RB + Send,
    RA: Send,
    RB: Send,
{
    if n < PAR_MIN {
        team::join(a, b)
    } else {
        team::reserve(|| rayon::join(a, b))
    }
}

/// `(0..n).map(f).collect()` by [`for_cells`] (no zeroed array first).
pub(crate) fn map_cells<F>(n: usize, f: F) -> Vec<f64>
where
    F: Fn(usize) -> f64 + Sync + Send,
{
    let [v] = new_cells(n, |s, [p]| {
        for (i, x) in p.iter_mut().enumerate() {
            x.write(f(s + i));
        }
    });
    v
}

/// `K` new arrays of `n` entries filled by [`for_cells`]: `f(start, parts)` must write every
/// entry of its parts (`MaybeUninit::write`); nothing is zeroed first (a zeroed array is a
/// memset of its size: 165 kB for a face array of the 2-D drum).
pub(crate) fn new_cells<const K: usize, F>(n: usize, f: F) -> [Vec<f64>; K]
where
    F: Fn(usize, [&mut [std::mem::MaybeUninit<f64>]; K]) + Sync + Send,
{
    let mut vs: [Vec<f64>; K] = std::array::from_fn(|_| Vec::with_capacity(n));
    {
        let outs: [&mut [std::mem::MaybeUninit<f64>]; K] = {
            let mut it = vs.iter_mut();
            std::array::from_fn(|_| &mut it.next().unwrap().spare_capacity_mut()[..n])
        };
        for_cells(outs, f);
    }
    for v in vs.iter_mut() {
        // SAFETY: for_cells hands every index of 0..n to exactly one call of `f`, which
        // writes every entry of its parts (the contract above); f64 has no invalid values
        unsafe { v.set_len(n) };
    }
    vs
}

/// Whether every entry of `x` passes `ok` (the team's two halves from [`TEAM_MIN`] entries;
/// no order to keep: the answer is the same however the entries are cut).
pub(crate) fn all<T: Sync, F: Fn(&T) -> bool + Sync>(x: &[T], ok: F) -> bool {
    let scan = |p: &[T]| p.iter().fold(true, |a, v| a & ok(v));
    let n = x.len();
    if elementwise_on_rayon(n) {
        x.par_chunks(CHUNK).all(scan)
    } else if let Some(h) = half(n) {
        let [a, b] = team::map2(|i| if i == 0 { scan(&x[..h]) } else { scan(&x[h..]) });
        a && b
    } else {
        scan(x)
    }
}

/// A pointer the parts of a parallel loop share (each writes its own entries).
struct SendPtr<T>(*mut T);
impl<T> Clone for SendPtr<T> {
    fn clone(&self) -> Self {
        *self
    }
}
impl<T> Copy for SendPtr<T> {}
// SAFETY: used only to hand disjoint parts of one slice to the parts of one loop
unsafe impl<T: Send> Sync for SendPtr<T> {}
unsafe impl<T: Send> Send for SendPtr<T> {}
impl<T> SendPtr<T> {
    fn get(self) -> *mut T {
        self.0
    }
}

/// Σ xᵢ.
pub(crate) fn sum(x: &[f64], p: &mut Partials) -> f64 {
    map_ranges(x.len(), p, |a, b| x[a..b].iter().sum::<f64>())
}

/// Σ |xᵢ|.
#[allow(dead_code)]
pub(crate) fn sum_mag(x: &[f64], p: &mut Partials) -> f64 {
    map_ranges(x.len(), p, |a, b| {
        x[a..b].iter().map(|v| v.abs()).sum::<f64>()
    })
}

/// Σ xᵢ yᵢ.
pub(crate) fn dot(x: &[f64], y: &[f64], p: &mut Partials) -> f64 {
    debug_assert_eq!(x.len(), y.len());
    map_ranges(x.len(), p, |a, b| {
        x[a..b]
            .iter()
            .zip(&y[a..b])
            .map(|(u, v)| u * v)
            .sum::<f64>()
    })
}

/// y ← x.
pub(crate) fn copy(x: &[f64], y: &mut [f64], p: &mut Partials) {
    map_chunks1::<(), _>(y, p, |s, yc| yc.copy_from_slice(&x[s..s + yc.len()]));
}

/// y ← v.
pub(crate) fn fill(y: &mut [f64], v: f64, p: &mut Partials) {
    map_chunks1::<(), _>(y, p, |_, yc| yc.fill(v));
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn for_cells_writes_every_entry_once_on_any_pool() {
        // one part, the team's halves, rayon's chunks (from PAR_MIN with 3 threads, from
        // TEAM_MAX_ELEMENTWISE with 1 or 2)
        for n in [
            TEAM_MIN - 1,
            TEAM_MIN,
            PAR_MIN - 1,
            PAR_MIN + 3 * CHUNK + 5,
            TEAM_MAX_ELEMENTWISE + 3 * CHUNK + 5,
        ] {
            for t in [1, 2, 3] {
                let (a, b) = rayon::ThreadPoolBuilder::new()
                    .num_threads(t)
                    .build()
                    .unwrap()
                    .install(|| {
                        let mut a = vec![-1.0; n];
                        let mut b = vec![[0u32; 2]; n];
                        for_cells([&mut a[..]], |s, [p]| {
                            for (i, x) in p.iter_mut().enumerate() {
                                *x += 1.0 + (s + i) as f64;
                            }
                        });
                        let c = map_cells(n, |i| 2.0 * i as f64);
                        assert!(c.iter().enumerate().all(|(i, &v)| v == 2.0 * i as f64));
                        for_cells([&mut b[..]], |s, [p]| {
                            for (i, x) in p.iter_mut().enumerate() {
                                x[0] += (s + i) as u32;
                                x[1] += 1;
                            }
                        });
                        (a, b)
                    });
                assert!(a.iter().enumerate().all(|(i, &v)| v == i as f64), "n = {n}");
                assert!(
                    b.iter().enumerate().all(|(i, v)| *v == [i as u32, 1]),
                    "n = {n}"
                );
            }
        }
    }

    #[test]
    fn all_finds_a_failing_entry_anywhere_on_any_pool() {
        for n in [
            0,
            TEAM_MIN - 1,
            PAR_MIN - 1,
            TEAM_MAX_ELEMENTWISE + 3 * CHUNK + 5,
        ] {
            for t in [1, 2, 3] {
                rayon::ThreadPoolBuilder::new()
                    .num_threads(t)
                    .build()
                    .unwrap()
                    .install(|| {
                        let mut x = vec![1.0f64; n];
                        assert!(all(&x, |v| v.is_finite()), "n = {n}");
                        for bad in [0, n / 2, n.saturating_sub(1)] {
                            if n == 0 {
                                continue;
                            }
                            x[bad] = f64::NAN;
                            assert!(!all(&x, |v| v.is_finite()), "n = {n}, bad = {bad}");
                            x[bad] = 1.0;
                        }
                    });
            }
        }
    }

    #[test]
    fn sums_do_not_depend_on_threads() {
        let x: Vec<f64> = (0..100_000)
            .map(|i| ((i * 7919) % 1000) as f64 * 1e-3 + 1e-9)
            .collect();
        let run = |t: usize| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(t)
                .build()
                .unwrap()
                .install(|| {
                    let mut p = Partials::default();
                    (sum(&x, &mut p), sum_mag(&x, &mut p), dot(&x, &x, &mut p))
                })
        };
        let a = run(1);
        let b = run(2);
        assert_eq!(a.0.to_bits(), b.0.to_bits());
        assert_eq!(a.1.to_bits(), b.1.to_bits());
        assert_eq!(a.2.to_bits(), b.2.to_bits());
        // short vectors: two halves from TEAM_MIN on, one part below, on any pool
        for n in [PAR_MIN - 1, TEAM_MIN, TEAM_MIN - 1, 7] {
            let short = &x[..n];
            let want: f64 = match half(n) {
                Some(h) => 0.0 + short[..h].iter().sum::<f64>() + short[h..].iter().sum::<f64>(),
                None => 0.0 + short.iter().sum::<f64>(),
            };
            for t in [1, 2] {
                let got = rayon::ThreadPoolBuilder::new()
                    .num_threads(t)
                    .build()
                    .unwrap()
                    .install(|| sum(short, &mut Partials::default()));
                assert_eq!(got.to_bits(), want.to_bits(), "n = {n}, {t} threads");
            }
        }
        assert_eq!(half(TEAM_MIN - 1), None);
        assert!(half(PAR_MIN - 1).is_some_and(|h| h % 8 == 0 && h < PAR_MIN - 1));
    }
}
