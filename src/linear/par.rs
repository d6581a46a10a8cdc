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
//! between the sequential path (used below [`PAR_MIN`] entries, where spawning costs more than
//! it saves) and the parallel one. Partials go into a caller-owned buffer (`collect_into_vec`
//! reuses its capacity), so nothing is allocated once the buffer has grown.

use rayon::prelude::*;

/// Entries per chunk (reduction partial / unit of parallel work).
pub(crate) const CHUNK: usize = if cfg!(test) { 256 } else { 4096 };

/// Below this many entries loops run on the calling thread.
pub(crate) const PAR_MIN: usize = if cfg!(test) { 512 } else { 16384 };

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
    if a.len() < PAR_MIN || a.len() <= block {
        a.chunks_mut(block)
            .enumerate()
            .for_each(|(k, c)| f(k * block, c));
    } else {
        a.par_chunks_mut(block)
            .enumerate()
            .for_each(|(k, c)| f(k * block, c));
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
        // the sequential path (short vectors) uses the same chunking
        let short = &x[..PAR_MIN - 1];
        let mut p = Partials::default();
        let s: f64 = short
            .chunks(CHUNK)
            .map(|c| c.iter().sum::<f64>())
            .fold(0.0, |a, b| a + b);
        assert_eq!(sum(short, &mut p).to_bits(), s.to_bits());
    }
}
