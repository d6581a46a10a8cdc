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
//! sequential result, bit for bit, whatever the number of threads. Any mismatch (a line
//! break inside an element or a comment) falls back to the sequential loop.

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

/// One element parser: from `p`, parse elements into the accumulator until the list closes or
/// the next element starts at or past `stop`.
trait Run: Sync {
    type Acc: Send;
    /// A fresh accumulator sized for about `elems` elements.
    fn acc(&self, elems: usize) -> Self::Acc;
    /// Elements in an accumulator.
    fn count(&self, a: &Self::Acc) -> usize;
    fn run(&self, src: &[u8], p: usize, stop: usize, a: &mut Self::Acc) -> Option<End>;
}

/// Parse the list whose elements start at `start` (just after its `(`), declared with `len`
/// elements; `cap` sizes the sequential accumulator. Returns the accumulators in order and
/// the position after the `)`.
fn drive<R: Run>(
    src: &[u8],
    start: usize,
    cap: usize,
    len: Option<usize>,
    r: &R,
) -> Option<(Vec<R::Acc>, usize)> {
    let remaining = src.len() - start;
    let threads = rayon::current_num_threads();
    let n = match len {
        Some(n) if threads > 1 && remaining >= PAR_MIN_BYTES && n >= 1024 => n,
        _ => {
            let mut a = r.acc(cap);
            return match r.run(src, start, usize::MAX, &mut a)? {
                End::Closed(p) => Some((vec![a], p)),
                End::Boundary(_) => None,
            };
        }
    };
    // sequential prefix
    let mut first = r.acc(cap.min(PREFIX_BYTES / 2));
    let p0 = match r.run(src, start, start + PREFIX_BYTES, &mut first)? {
        End::Closed(p) => return Some((vec![first], p)),
        End::Boundary(p) => p,
    };
    let c0 = r.count(&first);
    if c0 == 0 || c0 >= n {
        return sequential_rest(src, p0, first, r);
    }
    // estimated end of the list from the prefix's density
    let per = (p0 - start) as f64 / c0 as f64;
    let est_end = ((p0 as f64 + (n - c0) as f64 * per) as usize).clamp(p0, src.len());
    let span = est_end - p0;
    let k = (threads * 4).min(64).min(span / MIN_CHUNK_BYTES).max(1);
    if k < 2 {
        return sequential_rest(src, p0, first, r);
    }
    // chunk starts: the first non-blank byte of the line after each cut
    let mut starts = vec![p0];
    for i in 1..k {
        let cut = p0 + span * i / k;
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
        return sequential_rest(src, p0, first, r);
    }
    let stops: Vec<usize> = starts[1..]
        .iter()
        .copied()
        .chain(std::iter::once(usize::MAX))
        .collect();
    let results: Vec<Option<(R::Acc, End)>> = starts
        .par_iter()
        .zip(stops.par_iter())
        .map(|(&s, &e)| {
            let bytes = e.min(src.len()) - s;
            let mut a = r.acc(((bytes as f64 / per) * 1.02) as usize + 16);
            let end = r.run(src, s, e, &mut a)?;
            Some((a, end))
        })
        .collect();
    let mut accs = vec![first];
    for (i, res) in results.into_iter().enumerate() {
        match res {
            // chunk i began at an element boundary (induction); it either closed the list ...
            Some((a, End::Closed(p))) => {
                accs.push(a);
                #[cfg(test)]
                tests::SPLIT_CHUNKS.fetch_add(accs.len(), std::sync::atomic::Ordering::Relaxed);
                return Some((accs, p));
            }
            // ... or stopped exactly where chunk i + 1 begins
            Some((a, End::Boundary(p))) if i + 1 < starts.len() && p == starts[i + 1] => {
                accs.push(a)
            }
            // a cut inside an element or comment, or an element the fast loop refuses:
            // continue sequentially from the last good boundary
            _ => {
                let at = starts[i];
                let mut a = r.acc(16);
                return match r.run(src, at, usize::MAX, &mut a)? {
                    End::Closed(p) => {
                        accs.push(a);
                        Some((accs, p))
                    }
                    End::Boundary(_) => None,
                };
            }
        }
    }
    None
}

fn sequential_rest<R: Run>(
    src: &[u8],
    p0: usize,
    mut first: R::Acc,
    r: &R,
) -> Option<(Vec<R::Acc>, usize)> {
    match r.run(src, p0, usize::MAX, &mut first)? {
        End::Closed(p) => Some((vec![first], p)),
        End::Boundary(_) => None,
    }
}

/// Join the chunks' vectors; the copies run in parallel (each chunk into its own slice of
/// the result), and each chunk is freed as soon as it is copied.
fn concat<T: Copy + Send + Sync + Default>(mut parts: Vec<Vec<T>>) -> Vec<T> {
    if parts.len() == 1 {
        return parts.pop().unwrap();
    }
    let total: usize = parts.iter().map(|v| v.len()).sum();
    // zeros come from the allocator untouched (calloc), so the pages are first touched by
    // the parallel copies below
    let mut out = vec![T::default(); total];
    let mut slices = Vec::with_capacity(parts.len());
    let mut rest: &mut [T] = &mut out;
    for v in &parts {
        let (a, b) = rest.split_at_mut(v.len());
        slices.push(a);
        rest = b;
    }
    slices
        .into_par_iter()
        .zip(parts.into_par_iter())
        .for_each(|(dst, src)| dst.copy_from_slice(&src));
    out
}

struct Labels;
impl Run for Labels {
    type Acc = Vec<i64>;
    fn acc(&self, elems: usize) -> Vec<i64> {
        Vec::with_capacity(elems)
    }
    fn count(&self, a: &Vec<i64>) -> usize {
        a.len()
    }
    #[inline]
    fn run(&self, src: &[u8], mut p: usize, stop: usize, v: &mut Vec<i64>) -> Option<End> {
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
            v.push(x);
            p += n;
        }
    }
}

struct Scalars;
impl Run for Scalars {
    type Acc = Vec<f64>;
    fn acc(&self, elems: usize) -> Vec<f64> {
        Vec::with_capacity(elems)
    }
    fn count(&self, a: &Vec<f64>) -> usize {
        a.len()
    }
    #[inline]
    fn run(&self, src: &[u8], mut p: usize, stop: usize, v: &mut Vec<f64>) -> Option<End> {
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
            v.push(x);
            p += n;
        }
    }
}

/// Accumulator of label lists: offsets relative to this chunk's data (starting with 0).
struct LabelListsAcc {
    offsets: Vec<usize>,
    data: Vec<i64>,
}

struct LabelLists;
impl Run for LabelLists {
    type Acc = LabelListsAcc;
    fn acc(&self, elems: usize) -> LabelListsAcc {
        let mut offsets = Vec::with_capacity(elems + 1);
        offsets.push(0);
        LabelListsAcc {
            offsets,
            data: Vec::with_capacity(elems * 4),
        }
    }
    fn count(&self, a: &LabelListsAcc) -> usize {
        a.offsets.len() - 1
    }
    #[inline]
    fn run(&self, src: &[u8], mut p: usize, stop: usize, a: &mut LabelListsAcc) -> Option<End> {
        let data = &mut a.data;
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
            let before = data.len();
            loop {
                p = skip_blank(src, p)?;
                let r = &src[p..];
                if r.first() == Some(&b')') {
                    p += 1;
                    break;
                }
                let (x, n) = lexer::fast_label(r)?;
                data.push(x);
                p += n;
            }
            if (data.len() - before) as i64 != m {
                return None; // let the generic parse report the count error
            }
            a.offsets.push(data.len());
        }
    }
}

/// Accumulator of tuples: the width found (0 while unknown) and the numbers.
struct TuplesAcc {
    width: usize,
    count: usize,
    data: Vec<f64>,
}

struct Tuples {
    /// Width from the type hint; 0 when it is taken from the first element.
    width: usize,
}
impl Run for Tuples {
    type Acc = TuplesAcc;
    fn acc(&self, elems: usize) -> TuplesAcc {
        TuplesAcc {
            width: self.width,
            count: 0,
            data: Vec::with_capacity(elems * self.width.max(3)),
        }
    }
    fn count(&self, a: &TuplesAcc) -> usize {
        a.count
    }
    #[inline]
    fn run(&self, src: &[u8], mut p: usize, stop: usize, a: &mut TuplesAcc) -> Option<End> {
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
                a.data.push(x);
                p += n;
                k += 1;
            }
            if a.count == 0 && a.width == 0 {
                if k == 0 {
                    return None;
                }
                a.width = k;
            } else if k != a.width {
                return None;
            }
            a.count += 1;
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
    let (parts, end) = drive(src, start, cap, len, &Labels)?;
    Some((concat(parts), end))
}

/// A list of numbers; the position after `)`.
pub(crate) fn scalars(
    src: &[u8],
    start: usize,
    cap: usize,
    len: Option<usize>,
) -> Option<(Vec<f64>, usize)> {
    let (parts, end) = drive(src, start, cap, len, &Scalars)?;
    Some((concat(parts), end))
}

/// A list of integer lists `n(a b ...)` as (offsets, data); the position after `)`.
pub(crate) fn label_lists(
    src: &[u8],
    start: usize,
    cap: usize,
    len: Option<usize>,
) -> Option<(Vec<usize>, Vec<i64>, usize)> {
    let (mut parts, end) = drive(src, start, cap, len, &LabelLists)?;
    if parts.len() == 1 {
        let a = parts.pop().unwrap();
        return Some((a.offsets, a.data, end));
    }
    // each chunk's offsets, shifted by the data before it, and its data
    let mut bases = Vec::with_capacity(parts.len());
    let mut b = 0;
    for a in &parts {
        bases.push(b);
        b += a.data.len();
    }
    let (offs, datas): (Vec<Vec<usize>>, Vec<Vec<i64>>) = parts
        .into_par_iter()
        .zip(bases.into_par_iter())
        .enumerate()
        .map(|(i, (a, base))| {
            let skip = usize::from(i > 0); // the leading 0 of every chunk but the first
            let o: Vec<usize> = a.offsets[skip..].iter().map(|&o| o + base).collect();
            (o, a.data)
        })
        .unzip();
    let offsets = concat(offs);
    let data = concat(datas);
    Some((offsets, data, end))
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
    let (parts, end) = drive(src, start, cap, len, &Tuples { width })?;
    // every chunk that saw an element must agree on the width
    let mut w = 0;
    for a in &parts {
        if a.count > 0 {
            if w == 0 {
                w = a.width;
            } else if a.width != w {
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
    let data = concat(parts.into_iter().map(|a| a.data).collect());
    Some((w, data, end))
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
        let cases: Vec<(&str, Box<dyn Fn(usize) -> Option<String> + Sync>, bool)> = vec![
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
