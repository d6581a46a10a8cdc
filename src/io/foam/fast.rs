//! Fast paths for the large numeric lists of ASCII files (points, faces, owner, fields):
//! tight loops over the bytes that give up (`None`) at the first thing they do not expect, so
//! that the generic parser handles it (and reports errors) exactly as before.
//!
//! A long list with a declared size is parsed in parallel: after a sequential prefix that
//! measures the bytes per element, the rest is cut at line starts into chunks, each parsed
//! with the same loop on a rayon thread. A chunk stops at the first element boundary at or
//! past the start of the next chunk; the split is accepted only when every chunk stops
//! exactly where the next one starts, so by induction from the list's start every chunk
//! began at an element boundary of the sequential parse and the joined result is the
//! sequential result, bit for bit, whatever the number of threads. A chunk that does not
//! (a line break inside an element or a comment) is parsed again sequentially from where
//! the previous chunk ended.
//!
//! The chunks write into regions of one buffer, sized from the prefix's density with some
//! slack (a chunk that would overflow its region is parsed again sequentially); the regions
//! are then moved together in place, so a list costs its own size in memory, not twice that.

use super::lexer;
use rayon::prelude::*;

/// Where a run over a list's elements stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum End {
    /// The list's `)` was consumed; the position after it.
    Closed(usize),
    /// The next element starts at this position, at or past the chunk's stop.
    Boundary(usize),
}

/// Skip white space and comments as `Parser::skip_ws` does; `None` on an unterminated
/// block comment.
#[inline(always)]
fn skip_blank(src: &[u8], mut p: usize) -> Option<usize> {
    while p < src.len() && matches!(src[p], b' ' | b'\n' | b'\t' | b'\r') {
        p += 1;
    }
    if p < src.len() && src[p] == b'/' {
        return skip_comments(src, p);
    }
    Some(p)
}

#[cold]
#[inline(never)]
fn skip_comments(src: &[u8], p: usize) -> Option<usize> {
    let r = &src[p..];
    let (r2, _) = lexer::skip_ws(r).unwrap_or((r, ()));
    if r2.starts_with(b"/*") {
        return None;
    }
    Some(src.len() - r2.len())
}

/// Lists shorter than this (in bytes after the opening parenthesis) are parsed sequentially.
const PAR_MIN_BYTES: usize = 4 << 20;
/// Bytes parsed sequentially before the split, to measure the bytes per element.
const PREFIX_BYTES: usize = 256 << 10;
/// Smallest chunk.
const MIN_CHUNK_BYTES: usize = 1 << 20;

/// Where parsed values go: a growing vector, or a fixed region of a shared buffer.
trait Sink<T> {
    /// Append; `None` when a region is full.
    fn put(&mut self, x: T) -> Option<()>;
    fn count(&self) -> usize;
}

impl<T> Sink<T> for Vec<T> {
    #[inline(always)]
    fn put(&mut self, x: T) -> Option<()> {
        self.push(x);
        Some(())
    }
    #[inline(always)]
    fn count(&self) -> usize {
        self.len()
    }
}

/// A fixed region of a buffer, filled from its start.
struct Region<'a, T> {
    buf: &'a mut [T],
    n: usize,
}

impl<T> Sink<T> for Region<'_, T> {
    #[inline(always)]
    fn put(&mut self, x: T) -> Option<()> {
        *self.buf.get_mut(self.n)? = x;
        self.n += 1;
        Some(())
    }
    #[inline(always)]
    fn count(&self) -> usize {
        self.n
    }
}

/// For the kinds without sub-list offsets.
struct NoSink;
impl Sink<usize> for NoSink {
    #[inline(always)]
    fn put(&mut self, _: usize) -> Option<()> {
        Some(())
    }
    fn count(&self) -> usize {
        0
    }
}

/// One kind of list: its element loop and its per-chunk state.
trait Kind: Sync {
    /// Data element.
    type D: Copy + Default + Send + Sync;
    /// Whether the kind records sub-list ends (label lists).
    const OFFSETS: bool;
    /// Per-chunk state besides the outputs (tuple width and count).
    type St: Copy + Send + Sync;
    fn init(&self) -> Self::St;
    /// Top-level elements parsed so far.
    fn elements(&self, st: &Self::St, offsets: usize, data: usize) -> usize;
    /// From `p`, parse elements until the list closes or the next element starts at or past
    /// `stop`. Offsets are ends of sub-lists relative to this run's first datum.
    fn run<O: Sink<usize>, S: Sink<Self::D>>(
        &self,
        src: &[u8],
        p: usize,
        stop: usize,
        st: &mut Self::St,
        offsets: &mut O,
        data: &mut S,
    ) -> Option<End>;
}

/// A parsed list: offsets (label lists: `n + 1`, from 0), data, the state of every part
/// (in order) and the position after the `)`.
struct Parsed<K: Kind> {
    offsets: Vec<usize>,
    data: Vec<K::D>,
    states: Vec<K::St>,
    end: usize,
}

/// Sequential run from `p` to the end of the list, appending to the vectors.
fn run_to_end<K: Kind>(
    k: &K,
    src: &[u8],
    p: usize,
    st: &mut K::St,
    offsets: &mut Vec<usize>,
    data: &mut Vec<K::D>,
) -> Option<usize> {
    // offsets of this run are relative to its first datum
    let base = data.len();
    let first_off = offsets.len();
    let r = if K::OFFSETS {
        k.run(src, p, usize::MAX, st, offsets, data)?
    } else {
        k.run(src, p, usize::MAX, st, &mut NoSink, data)?
    };
    if base > 0 {
        for o in &mut offsets[first_off..] {
            *o += base;
        }
    }
    match r {
        End::Closed(e) => Some(e),
        End::Boundary(_) => None,
    }
}

/// Parse the list whose elements start at `start` (just after its `(`), declared with `len`
/// elements; `cap` sizes the sequential vectors (elements), `per_elem` data per element.
fn drive<K: Kind>(
    k: &K,
    src: &[u8],
    start: usize,
    cap: usize,
    per_elem: usize,
    len: Option<usize>,
) -> Option<Parsed<K>> {
    let remaining = src.len() - start;
    let threads = rayon::current_num_threads();
    let mut offsets: Vec<usize> = Vec::new();
    if K::OFFSETS {
        offsets.reserve(cap + 1);
        offsets.push(0);
    }
    let n = match len {
        Some(n) if threads > 1 && remaining >= PAR_MIN_BYTES && n >= 1024 => n,
        _ => {
            let mut data = Vec::with_capacity(cap * per_elem);
            let mut st = k.init();
            let end = run_to_end(k, src, start, &mut st, &mut offsets, &mut data)?;
            return Some(Parsed {
                offsets,
                data,
                states: vec![st],
                end,
            });
        }
    };
    // sequential prefix
    let mut data: Vec<K::D> = Vec::with_capacity(PREFIX_BYTES / 2);
    let mut st0 = k.init();
    let r = if K::OFFSETS {
        k.run(
            src,
            start,
            start + PREFIX_BYTES,
            &mut st0,
            &mut offsets,
            &mut data,
        )?
    } else {
        k.run(
            src,
            start,
            start + PREFIX_BYTES,
            &mut st0,
            &mut NoSink,
            &mut data,
        )?
    };
    let p0 = match r {
        End::Closed(e) => {
            return Some(Parsed {
                offsets,
                data,
                states: vec![st0],
                end: e,
            })
        }
        End::Boundary(p) => p,
    };
    let c0 = k.elements(&st0, offsets.len().saturating_sub(1), data.len());
    let sequential = |mut st0, mut offsets, mut data| {
        let end = run_to_end(k, src, p0, &mut st0, &mut offsets, &mut data)?;
        Some(Parsed {
            offsets,
            data,
            states: vec![st0],
            end,
        })
    };
    if c0 == 0 || c0 >= n || data.is_empty() {
        return sequential(st0, offsets, data);
    }
    // estimated end of the list from the prefix's density; the file's last ')' when that is
    // near (a polyMesh file ends with its list; the density may drift, e.g. labels that
    // grow longer along owner)
    let prefix = (p0 - start) as f64;
    let by_density =
        ((p0 as f64 + (n - c0) as f64 * prefix / c0 as f64) as usize).clamp(p0, src.len());
    let last_paren = src.iter().rposition(|&c| c == b')').unwrap_or(0);
    let (a, b) = (by_density - p0, last_paren.saturating_sub(p0));
    let est_end = if b >= a / 2 && b <= a.saturating_mul(2) {
        last_paren
    } else {
        by_density
    };
    let span = est_end - p0;
    let nk = (threads * 4).min(64).min(span / MIN_CHUNK_BYTES).max(1);
    // chunk starts: the first non-blank byte of the line after each cut
    let mut starts = vec![p0];
    for i in 1..nk {
        let cut = p0 + span * i / nk;
        let Some(nl) = src[cut..].iter().position(|&c| c == b'\n') else {
            break;
        };
        let mut s = cut + nl + 1;
        while s < src.len() && matches!(src[s], b' ' | b'\n' | b'\t' | b'\r') {
            s += 1;
        }
        if s > *starts.last().unwrap() && s < src.len() {
            starts.push(s);
        }
    }
    if starts.len() < 2 {
        return sequential(st0, offsets, data);
    }
    let nc = starts.len();
    let stops: Vec<usize> = starts[1..].to_vec();
    // region sizes from the prefix's densities, with 10% slack (a chunk that overflows its
    // region is parsed again sequentially)
    let d_rate = data.len() as f64 / prefix;
    let o_rate = offsets.len() as f64 / prefix;
    let region = |bytes: usize, rate: f64| (bytes as f64 * rate * 1.1) as usize + 64;
    // the last chunk may run to the end of the file
    let bytes = |i: usize| {
        if i + 1 < nc {
            stops[i] - starts[i]
        } else {
            src.len() - starts[i]
        }
    };
    let d_caps: Vec<usize> = (0..nc).map(|i| region(bytes(i), d_rate)).collect();
    let o_caps: Vec<usize> = (0..nc)
        .map(|i| {
            if K::OFFSETS {
                region(bytes(i), o_rate)
            } else {
                0
            }
        })
        .collect();
    // one buffer for the data: the prefix, then the regions (zeroed by the allocator, so the
    // pages of the slack are never touched)
    let d0 = data.len();
    let mut dbuf: Vec<K::D> = vec![K::D::default(); d0 + d_caps.iter().sum::<usize>()];
    dbuf[..d0].copy_from_slice(&data);
    drop(data);
    let o0 = offsets.len();
    let mut obuf: Vec<usize> = vec![0; o0 + o_caps.iter().sum::<usize>()];
    obuf[..o0].copy_from_slice(&offsets);
    drop(offsets);
    // parse the chunks into their regions
    type ChunkOut<St> = Option<(usize, usize, St, End)>;
    let results: Vec<ChunkOut<K::St>> = {
        let mut dregions = Vec::with_capacity(nc);
        let mut rest: &mut [K::D] = &mut dbuf[d0..];
        for &c in &d_caps {
            let (a, b) = rest.split_at_mut(c);
            dregions.push(a);
            rest = b;
        }
        let mut oregions = Vec::with_capacity(nc);
        let mut rest: &mut [usize] = &mut obuf[o0..];
        for &c in &o_caps {
            let (a, b) = rest.split_at_mut(c);
            oregions.push(a);
            rest = b;
        }
        dregions
            .into_par_iter()
            .zip(oregions.into_par_iter())
            .enumerate()
            .map(|(i, (dr, or))| {
                let stop = if i + 1 < nc {
                    starts[i + 1]
                } else {
                    usize::MAX
                };
                let mut st = k.init();
                let mut d = Region { buf: dr, n: 0 };
                let end = if K::OFFSETS {
                    let mut o = Region { buf: or, n: 0 };
                    let e = k.run(src, starts[i], stop, &mut st, &mut o, &mut d)?;
                    return Some((o.n, d.n, st, e));
                } else {
                    k.run(src, starts[i], stop, &mut st, &mut NoSink, &mut d)?
                };
                Some((0, d.n, st, end))
            })
            .collect()
    };
    // accept the chunks in order; compact them in place
    let mut states = vec![st0];
    let (mut dlen, mut olen) = (d0, o0);
    let (mut dsrc, mut osrc) = (d0, o0);
    for (i, res) in results.into_iter().enumerate() {
        let accepted = match res {
            Some((on, dn, st, End::Closed(e))) => Some((on, dn, st, Some(e))),
            Some((on, dn, st, End::Boundary(p))) if i + 1 < nc && p == starts[i + 1] => {
                Some((on, dn, st, None))
            }
            _ => None,
        };
        match accepted {
            Some((on, dn, st, closed)) => {
                dbuf.copy_within(dsrc..dsrc + dn, dlen);
                obuf.copy_within(osrc..osrc + on, olen);
                for o in &mut obuf[olen..olen + on] {
                    *o += dlen;
                }
                dlen += dn;
                olen += on;
                states.push(st);
                if let Some(end) = closed {
                    dbuf.truncate(dlen);
                    dbuf.shrink_to_fit();
                    obuf.truncate(olen);
                    obuf.shrink_to_fit();
                    #[cfg(test)]
                    tests::SPLIT_CHUNKS.fetch_add(i + 2, std::sync::atomic::Ordering::Relaxed);
                    return Some(Parsed {
                        offsets: obuf,
                        data: dbuf,
                        states,
                        end,
                    });
                }
            }
            // a cut inside an element or a comment, an element the fast loop refuses or a
            // full region: go on sequentially from the last good boundary
            None => {
                dbuf.truncate(dlen);
                obuf.truncate(olen);
                let mut st = k.init();
                let end = run_to_end(k, src, starts[i], &mut st, &mut obuf, &mut dbuf)?;
                states.push(st);
                dbuf.shrink_to_fit();
                obuf.shrink_to_fit();
                return Some(Parsed {
                    offsets: obuf,
                    data: dbuf,
                    states,
                    end,
                });
            }
        }
        dsrc += d_caps[i];
        osrc += o_caps[i];
    }
    None
}

struct Labels;
impl Kind for Labels {
    type D = i64;
    const OFFSETS: bool = false;
    type St = ();
    fn init(&self) {}
    fn elements(&self, _: &(), _: usize, data: usize) -> usize {
        data
    }
    #[inline]
    fn run<O: Sink<usize>, S: Sink<i64>>(
        &self,
        src: &[u8],
        mut p: usize,
        stop: usize,
        _: &mut (),
        _: &mut O,
        v: &mut S,
    ) -> Option<End> {
        loop {
            p = skip_blank(src, p)?;
            if p >= stop {
                return Some(End::Boundary(p));
            }
            let r = &src[p..];
            if r.first() == Some(&b')') {
                return Some(End::Closed(p + 1));
            }
            let (x, n) = lexer::fast_label(r)?;
            if r.get(n) == Some(&b'(') {
                return None;
            }
            v.put(x)?;
            p += n;
        }
    }
}

struct Scalars;
impl Kind for Scalars {
    type D = f64;
    const OFFSETS: bool = false;
    type St = ();
    fn init(&self) {}
    fn elements(&self, _: &(), _: usize, data: usize) -> usize {
        data
    }
    #[inline]
    fn run<O: Sink<usize>, S: Sink<f64>>(
        &self,
        src: &[u8],
        mut p: usize,
        stop: usize,
        _: &mut (),
        _: &mut O,
        v: &mut S,
    ) -> Option<End> {
        loop {
            p = skip_blank(src, p)?;
            if p >= stop {
                return Some(End::Boundary(p));
            }
            let r = &src[p..];
            if r.first() == Some(&b')') {
                return Some(End::Closed(p + 1));
            }
            let (x, n) = lexer::fast_scalar(r)?;
            if r.get(n) == Some(&b'(') {
                return None;
            }
            v.put(x)?;
            p += n;
        }
    }
}

struct LabelLists;
impl Kind for LabelLists {
    type D = i64;
    const OFFSETS: bool = true;
    type St = ();
    fn init(&self) {}
    fn elements(&self, _: &(), offsets: usize, _: usize) -> usize {
        offsets
    }
    #[inline]
    fn run<O: Sink<usize>, S: Sink<i64>>(
        &self,
        src: &[u8],
        mut p: usize,
        stop: usize,
        _: &mut (),
        offsets: &mut O,
        data: &mut S,
    ) -> Option<End> {
        loop {
            p = skip_blank(src, p)?;
            if p >= stop {
                return Some(End::Boundary(p));
            }
            let r = &src[p..];
            if r.first() == Some(&b')') {
                return Some(End::Closed(p + 1));
            }
            let (m, n) = lexer::fast_label(r)?;
            if m < 0 {
                return None;
            }
            p = skip_blank(src, p + n)?;
            if src.get(p) != Some(&b'(') {
                return None;
            }
            p += 1;
            let before = data.count();
            loop {
                p = skip_blank(src, p)?;
                let r = &src[p..];
                if r.first() == Some(&b')') {
                    p += 1;
                    break;
                }
                let (x, n) = lexer::fast_label(r)?;
                data.put(x)?;
                p += n;
            }
            if (data.count() - before) as i64 != m {
                return None; // let the generic parse report the count error
            }
            offsets.put(data.count())?;
        }
    }
}

/// Tuples: width (from the hint, or 0 until the first element) and count.
struct Tuples {
    width: usize,
}
impl Kind for Tuples {
    type D = f64;
    const OFFSETS: bool = false;
    type St = (usize, usize);
    fn init(&self) -> (usize, usize) {
        (self.width, 0)
    }
    fn elements(&self, st: &(usize, usize), _: usize, _: usize) -> usize {
        st.1
    }
    #[inline]
    fn run<O: Sink<usize>, S: Sink<f64>>(
        &self,
        src: &[u8],
        mut p: usize,
        stop: usize,
        st: &mut (usize, usize),
        _: &mut O,
        data: &mut S,
    ) -> Option<End> {
        let (width, count) = st;
        loop {
            p = skip_blank(src, p)?;
            if p >= stop {
                return Some(End::Boundary(p));
            }
            match src.get(p) {
                Some(b')') => return Some(End::Closed(p + 1)),
                Some(b'(') => p += 1,
                _ => return None,
            }
            let mut k = 0;
            loop {
                p = skip_blank(src, p)?;
                let r = &src[p..];
                if r.first() == Some(&b')') {
                    p += 1;
                    break;
                }
                let (x, n) = lexer::fast_scalar(r)?;
                data.put(x)?;
                p += n;
                k += 1;
            }
            if *count == 0 && *width == 0 {
                if k == 0 {
                    return None;
                }
                *width = k;
            } else if k != *width {
                return None;
            }
            *count += 1;
        }
    }
}

/// A list of integers; the position after `)`.
pub(crate) fn labels(
    src: &[u8],
    start: usize,
    cap: usize,
    len: Option<usize>,
) -> Option<(Vec<i64>, usize)> {
    let p = drive(&Labels, src, start, cap, 1, len)?;
    Some((p.data, p.end))
}

/// A list of numbers; the position after `)`.
pub(crate) fn scalars(
    src: &[u8],
    start: usize,
    cap: usize,
    len: Option<usize>,
) -> Option<(Vec<f64>, usize)> {
    let p = drive(&Scalars, src, start, cap, 1, len)?;
    Some((p.data, p.end))
}

/// A list of integer lists `n(a b ...)` as (offsets, data); the position after `)`.
pub(crate) fn label_lists(
    src: &[u8],
    start: usize,
    cap: usize,
    len: Option<usize>,
) -> Option<(Vec<usize>, Vec<i64>, usize)> {
    let p = drive(&LabelLists, src, start, cap, 4, len)?;
    Some((p.offsets, p.data, p.end))
}

/// A list of `(x y ...)` tuples of one width as (width, data); `width` 0 takes it from the
/// first element. The position after `)`.
pub(crate) fn tuples(
    src: &[u8],
    start: usize,
    cap: usize,
    len: Option<usize>,
    width: usize,
) -> Option<(usize, Vec<f64>, usize)> {
    let p = drive(&Tuples { width }, src, start, cap, width.max(3), len)?;
    // every part that saw an element must agree on the width
    let mut w = 0;
    for &(pw, count) in &p.states {
        if count > 0 {
            if w == 0 {
                w = pw;
            } else if pw != w {
                return None;
            }
        }
    }
    if w == 0 {
        w = width;
    }
    if w == 0 {
        return None;
    }
    Some((w, p.data, p.end))
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::atomic::{AtomicUsize, Ordering};

    /// Chunks of the accepted parallel splits (to check that the tests exercise them).
    pub(super) static SPLIT_CHUNKS: AtomicUsize = AtomicUsize::new(0);

    fn pool(n: usize) -> rayon::ThreadPool {
        rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .unwrap()
    }

    /// Run `f` with 1 thread (sequential) and with 4 and 7; all results must agree.
    fn same<T: PartialEq + std::fmt::Debug + Send>(f: impl Fn() -> T + Sync) -> T {
        let seq = pool(1).install(&f);
        for n in [4, 7] {
            let par = pool(n).install(&f);
            assert_eq!(par, seq, "{n} threads");
        }
        seq
    }

    struct Rng(u64);
    impl Rng {
        fn next(&mut self) -> u64 {
            self.0 ^= self.0 << 13;
            self.0 ^= self.0 >> 7;
            self.0 ^= self.0 << 17;
            self.0
        }
    }

    /// `N(` + faces + `)` + trailer, with `odd(i)` deciding a special form for face i.
    fn faces_text(n: usize, odd: impl Fn(usize) -> Option<String>, trailer: &str) -> Vec<u8> {
        let mut s = format!("{n}\n(\n");
        let mut r = Rng(12345);
        for i in 0..n {
            if let Some(t) = odd(i) {
                s += &t;
                continue;
            }
            let a = r.next() % 1_000_000;
            s += &format!("4({} {} {} {})\n", a, a + 1, a + 1001, a + 1000);
        }
        s += ")\n";
        s += trailer;
        s.into_bytes()
    }

    fn start_of(src: &[u8]) -> usize {
        src.iter().position(|&c| c == b'(').unwrap() + 1
    }

    #[test]
    fn big_label_lists_split_like_sequential() {
        let n = 300_000;
        let src = faces_text(n, |_| None, "// end\n");
        assert!(src.len() > PAR_MIN_BYTES);
        let st = start_of(&src);
        let before = SPLIT_CHUNKS.load(Ordering::Relaxed);
        let (off, data, end) = same(|| label_lists(&src, st, 1 << 20, Some(n))).unwrap();
        assert!(
            SPLIT_CHUNKS.load(Ordering::Relaxed) >= before + 8,
            "the parallel split was not used"
        );
        assert_eq!(off.len(), n + 1);
        assert_eq!(data.len(), 4 * n);
        assert_eq!(&src[end..end + 1], b"\n");
        // a wrong declared size changes only the split, not the result
        for claimed in [n / 3, 2 * n, n + 1] {
            let r = same(|| label_lists(&src, st, 1 << 20, Some(claimed)));
            assert_eq!(
                r,
                Some((off.clone(), data.clone(), end)),
                "claimed {claimed}"
            );
        }
    }

    #[test]
    fn big_lists_with_surprises() {
        let n = 300_000;
        type Odd<'a> = Box<dyn Fn(usize) -> Option<String> + Sync + 'a>;
        let cases: Vec<(&str, Odd, bool)> = vec![
            // line breaks inside elements near every cut: the split must be refused or fixed
            (
                "breaks",
                Box::new(|i| (i % 997 == 0).then(|| "4(1\n2\n3\n4)\n".to_string())),
                true,
            ),
            (
                "blank lines",
                Box::new(|i| (i % 5000 == 0).then(|| "\n\n  \t\r\n3(7 8 9)\n".to_string())),
                true,
            ),
            (
                "line comments",
                Box::new(|i| (i % 3001 == 0).then(|| "// c (1 2)\n3(1 2 3)\n".to_string())),
                true,
            ),
            (
                "block comments",
                Box::new(|i| {
                    (i % 40_000 == 7).then(|| "/* x\n4(1 2 3 4)\n y */ 3(1 2 3)\n".to_string())
                }),
                true,
            ),
            (
                "count mismatch",
                Box::new(|i| (i == 250_000).then(|| "4(1 2 3)\n".to_string())),
                false,
            ),
            (
                "word",
                Box::new(|i| (i == 200_001).then(|| "4(1 2 x 3)\n".to_string())),
                false,
            ),
            (
                "unterminated",
                Box::new(|i| (i == n - 1).then(|| "/* 4(1 2 3 4)\n".to_string())),
                false,
            ),
        ];
        for (name, odd, ok) in cases {
            let src = faces_text(n, odd, "");
            let st = start_of(&src);
            let r = same(|| label_lists(&src, st, 1 << 20, Some(n)));
            assert_eq!(r.is_some(), ok, "{name}");
            if let Some((off, _, end)) = r {
                assert_eq!(off.len(), n + 1, "{name}");
                assert_eq!(end, src.len() - 1, "{name}");
            }
        }
    }

    #[test]
    fn density_drift() {
        // labels that grow longer (as in owner) and shorter (regions overflow) along the list
        let n = 1_500_000;
        for grow in [true, false] {
            let mut t = format!("{n}\n(\n");
            for i in 0..n {
                let x = if grow { i } else { n - i };
                t += &format!("{}\n", if x % 3 == 0 { x * 1000 } else { x / 1000 });
            }
            t += ")\n\n// ****\n";
            let t = t.into_bytes();
            let before = SPLIT_CHUNKS.load(Ordering::Relaxed);
            let (v, e) = same(|| labels(&t, start_of(&t), 1 << 20, Some(n))).unwrap();
            assert_eq!(v.len(), n);
            assert_eq!(&t[e - 1..e], b")");
            if grow {
                assert!(
                    SPLIT_CHUNKS.load(Ordering::Relaxed) > before,
                    "split not used"
                );
            }
        }
    }

    #[test]
    fn big_flat_lists_and_tuples() {
        let n = 600_000;
        let mut r = Rng(99);
        let mut lab = format!("{n}\n(\n");
        let mut sca = format!("{n}\n(\n");
        let mut tup = format!("{n}\n(\n");
        for i in 0..n {
            let x = r.next();
            lab += &format!("{}\n", x % 3_000_000);
            sca += &format!("{}\n", (x % 1_000_000_007) as f64 * 1.37e-7);
            tup += &format!(
                "({} {} {:e})\n",
                (x % 1000) as f64 / 7.0,
                i,
                (x >> 20) as f64 * 1e-9
            );
        }
        // more numbers after the list: chunks that run past its end must not matter
        let trailer = format!("{}\n", "1 2 3 4 5 6 7 8 9\n".repeat(200_000));
        for s in [&mut lab, &mut sca, &mut tup] {
            *s += ")\n";
            *s += &trailer;
        }
        let (lab, sca, tup) = (lab.into_bytes(), sca.into_bytes(), tup.into_bytes());
        let (v, e) = same(|| labels(&lab, start_of(&lab), 1 << 20, Some(n))).unwrap();
        assert_eq!((v.len(), &lab[e - 2..e]), (n, &b"\n)"[..]));
        let (v, e) = same(|| scalars(&sca, start_of(&sca), 1 << 20, Some(n))).unwrap();
        assert_eq!((v.len(), &sca[e - 2..e]), (n, &b"\n)"[..]));
        // the first '(' of a tuple list is the list's; the elements start after it
        let st = start_of(&tup);
        for (w, want) in [(0, Some(3)), (3, Some(3)), (2, None)] {
            let r = same(|| tuples(&tup, st, 1 << 20, Some(n), w));
            assert_eq!(r.as_ref().map(|x| x.0), want, "width {w}");
            if let Some((_, d, _)) = r {
                assert_eq!(d.len(), 3 * n);
            }
        }
        // a tuple of another width deep inside the list
        let bad = String::from_utf8(tup.clone())
            .unwrap()
            .replacen("(1 ", "(1 2 ", 1);
        let bad = bad.into_bytes();
        // only if the replacement happened inside the list
        if bad.len() != tup.len() {
            assert_eq!(same(|| tuples(&bad, st, 1 << 20, Some(n), 0)), None);
        }
    }
}
