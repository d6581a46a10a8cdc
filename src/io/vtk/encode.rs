//! `<DataArray>` encoding: ASCII, inline base64 (UInt64 byte-count header) and
//! zlib-compressed inline base64 (VTK's block header), all little-endian.

use super::Encoding;
use flate2::{write::ZlibEncoder, Compression};
use rayon::prelude::*;
use std::io::{self, Write};

const B64: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

/// Uncompressed size of a zlib block (VTK's default).
pub(crate) const ZLIB_BLOCK: usize = 1 << 15;
/// Blocks compressed in parallel at a time.
const ZLIB_BATCH_BLOCKS: usize = 64;
/// Raw bytes gathered before they go to the base64 encoder.
const CHUNK: usize = 1 << 16;

/// Append the base64 text (standard alphabet, `=` padded) of `input` to `out`.
pub(crate) fn base64_encode_into(input: &[u8], out: &mut Vec<u8>) {
    out.reserve(input.len().div_ceil(3) * 4);
    let sym = |n: u32, shift: u32| B64[((n >> shift) & 63) as usize];
    let mut chunks = input.chunks_exact(3);
    for c in &mut chunks {
        let n = (c[0] as u32) << 16 | (c[1] as u32) << 8 | c[2] as u32;
        out.extend_from_slice(&[sym(n, 18), sym(n, 12), sym(n, 6), sym(n, 0)]);
    }
    match *chunks.remainder() {
        [a] => {
            let n = (a as u32) << 16;
            out.extend_from_slice(&[sym(n, 18), sym(n, 12), b'=', b'=']);
        }
        [a, b] => {
            let n = (a as u32) << 16 | (b as u32) << 8;
            out.extend_from_slice(&[sym(n, 18), sym(n, 12), sym(n, 6), b'=']);
        }
        _ => {}
    }
}

/// Streaming base64 encoder: the bytes of all `push` calls are encoded as one stream
/// (padding only at `finish`), whatever their chunking.
pub(crate) struct Base64Writer<'w, W: Write> {
    out: &'w mut W,
    carry: [u8; 3],
    n_carry: usize,
    buf: Vec<u8>,
}

impl<'w, W: Write> Base64Writer<'w, W> {
    pub(crate) fn new(out: &'w mut W) -> Self {
        Self {
            out,
            carry: [0; 3],
            n_carry: 0,
            buf: Vec::with_capacity(CHUNK / 3 * 4 + 8),
        }
    }

    pub(crate) fn push(&mut self, mut data: &[u8]) -> io::Result<()> {
        if self.n_carry > 0 {
            let take = (3 - self.n_carry).min(data.len());
            self.carry[self.n_carry..self.n_carry + take].copy_from_slice(&data[..take]);
            self.n_carry += take;
            data = &data[take..];
            if self.n_carry < 3 {
                return Ok(());
            }
            let c = self.carry;
            base64_encode_into(&c, &mut self.buf);
            self.n_carry = 0;
        }
        let full = data.len() / 3 * 3;
        for piece in data[..full].chunks(CHUNK / 3 * 3) {
            base64_encode_into(piece, &mut self.buf);
            if self.buf.len() >= CHUNK {
                self.out.write_all(&self.buf)?;
                self.buf.clear();
            }
        }
        let rest = &data[full..];
        self.carry[..rest.len()].copy_from_slice(rest);
        self.n_carry = rest.len();
        Ok(())
    }

    pub(crate) fn finish(mut self) -> io::Result<()> {
        let c = self.carry;
        base64_encode_into(&c[..self.n_carry], &mut self.buf);
        self.out.write_all(&self.buf)
    }
}

/// A number type of a VTK data array.
pub(crate) trait Elem: Copy {
    /// VTK's name of the type (`type="..."`).
    const VTK_TYPE: &'static str;
    /// Bytes per value.
    const SIZE: usize;
    /// Append the little-endian bytes.
    fn put_le(self, out: &mut Vec<u8>);
    /// Append the decimal text.
    fn put_ascii(self, out: &mut Vec<u8>);
}

impl Elem for f64 {
    const VTK_TYPE: &'static str = "Float64";
    const SIZE: usize = 8;
    #[inline]
    fn put_le(self, out: &mut Vec<u8>) {
        out.extend_from_slice(&self.to_le_bytes());
    }
    fn put_ascii(self, out: &mut Vec<u8>) {
        if self.is_finite() {
            out.extend_from_slice(ryu::Buffer::new().format_finite(self).as_bytes());
        } else if self.is_nan() {
            out.extend_from_slice(b"nan");
        } else if self > 0.0 {
            out.extend_from_slice(b"inf");
        } else {
            out.extend_from_slice(b"-inf");
        }
    }
}

impl Elem for i64 {
    const VTK_TYPE: &'static str = "Int64";
    const SIZE: usize = 8;
    #[inline]
    fn put_le(self, out: &mut Vec<u8>) {
        out.extend_from_slice(&self.to_le_bytes());
    }
    fn put_ascii(self, out: &mut Vec<u8>) {
        out.extend_from_slice(itoa::Buffer::new().format(self).as_bytes());
    }
}

impl Elem for u8 {
    const VTK_TYPE: &'static str = "UInt8";
    const SIZE: usize = 1;
    #[inline]
    fn put_le(self, out: &mut Vec<u8>) {
        out.push(self);
    }
    fn put_ascii(self, out: &mut Vec<u8>) {
        out.extend_from_slice(itoa::Buffer::new().format(self).as_bytes());
    }
}

/// How a file's arrays are encoded.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Format {
    pub encoding: Encoding,
    pub zlib_level: u32,
}

/// Attributes of one `<DataArray>` besides its type and format.
pub(crate) struct ArrayHead<'a> {
    /// `Name` (already XML-escaped).
    pub name: &'a str,
    /// `NumberOfComponents` (omitted when 1).
    pub n_components: usize,
    /// Further attributes, each with a leading space (e.g. ` ComponentName0="XX"`).
    pub extra: &'a str,
}

/// Write one `<DataArray>` element holding the `n_values` numbers of `values`
/// (all components of all tuples, flattened).
pub(crate) fn write_data_array<W: Write, T: Elem>(
    w: &mut W,
    fmt: Format,
    indent: &str,
    head: &ArrayHead,
    n_values: usize,
    values: impl IntoIterator<Item = T>,
) -> io::Result<()> {
    let format = match fmt.encoding {
        Encoding::Ascii => "ascii",
        Encoding::Binary | Encoding::Zlib => "binary",
    };
    write!(
        w,
        "{indent}<DataArray type=\"{}\" Name=\"{}\"",
        T::VTK_TYPE,
        head.name
    )?;
    if head.n_components != 1 {
        write!(w, " NumberOfComponents=\"{}\"", head.n_components)?;
    }
    writeln!(w, "{} format=\"{format}\">", head.extra)?;
    write!(w, "{indent}  ")?;
    let written = match fmt.encoding {
        Encoding::Ascii => write_ascii(w, indent, values)?,
        Encoding::Binary => write_binary(w, n_values, values)?,
        Encoding::Zlib => write_zlib(w, fmt.zlib_level, values)?,
    };
    if written != n_values {
        return Err(io::Error::other(format!(
            "internal error: array '{}' has {written} values, {n_values} announced",
            head.name
        )));
    }
    writeln!(w)?;
    writeln!(w, "{indent}</DataArray>")
}

fn write_ascii<W: Write, T: Elem>(
    w: &mut W,
    indent: &str,
    values: impl IntoIterator<Item = T>,
) -> io::Result<usize> {
    const PER_LINE: usize = 12;
    let mut buf = Vec::with_capacity(CHUNK + 64);
    let mut n = 0;
    for v in values {
        if n > 0 {
            if n % PER_LINE == 0 {
                buf.push(b'\n');
                buf.extend_from_slice(indent.as_bytes());
                buf.extend_from_slice(b"  ");
            } else {
                buf.push(b' ');
            }
        }
        v.put_ascii(&mut buf);
        n += 1;
        if buf.len() >= CHUNK {
            w.write_all(&buf)?;
            buf.clear();
        }
    }
    w.write_all(&buf)?;
    Ok(n)
}

fn write_binary<W: Write, T: Elem>(
    w: &mut W,
    n_values: usize,
    values: impl IntoIterator<Item = T>,
) -> io::Result<usize> {
    let mut b64 = Base64Writer::new(w);
    b64.push(&((n_values * T::SIZE) as u64).to_le_bytes())?;
    let mut buf = Vec::with_capacity(CHUNK + 16);
    let mut n = 0;
    for v in values {
        v.put_le(&mut buf);
        n += 1;
        if buf.len() >= CHUNK {
            b64.push(&buf)?;
            buf.clear();
        }
    }
    b64.push(&buf)?;
    b64.finish()?;
    Ok(n)
}

fn zlib_block(data: &[u8], level: u32) -> io::Result<Vec<u8>> {
    let mut e = ZlibEncoder::new(
        Vec::with_capacity(data.len() / 2 + 64),
        Compression::new(level.min(9)),
    );
    e.write_all(data)?;
    e.finish()
}

/// Compress `raw` (a whole number of blocks, or the final remainder) in parallel.
fn compress_blocks(raw: &[u8], level: u32, blocks: &mut Vec<Vec<u8>>) -> io::Result<()> {
    let done: Vec<io::Result<Vec<u8>>> = raw
        .par_chunks(ZLIB_BLOCK)
        .map(|c| zlib_block(c, level))
        .collect();
    for b in done {
        blocks.push(b?);
    }
    Ok(())
}

/// VTK's compressed layout: a header `[n_blocks, block_size, last_block_size,
/// compressed_size_0, ...]` (UInt64) base64-encoded on its own, then the concatenated
/// compressed blocks base64-encoded as a second stream.
fn write_zlib<W: Write, T: Elem>(
    w: &mut W,
    level: u32,
    values: impl IntoIterator<Item = T>,
) -> io::Result<usize> {
    let batch = ZLIB_BLOCK * ZLIB_BATCH_BLOCKS;
    let mut raw = Vec::with_capacity(batch + 16);
    let mut blocks = Vec::new();
    let mut total = 0usize;
    let mut n = 0;
    for v in values {
        v.put_le(&mut raw);
        n += 1;
        if raw.len() >= batch {
            compress_blocks(&raw[..batch], level, &mut blocks)?;
            raw.drain(..batch);
            total += batch;
        }
    }
    total += raw.len();
    compress_blocks(&raw, level, &mut blocks)?;
    let last = if blocks.is_empty() {
        0
    } else {
        total - (blocks.len() - 1) * ZLIB_BLOCK
    };
    let mut header = Vec::with_capacity((3 + blocks.len()) * 8);
    for x in [blocks.len(), ZLIB_BLOCK, last]
        .into_iter()
        .chain(blocks.iter().map(|b| b.len()))
    {
        header.extend_from_slice(&(x as u64).to_le_bytes());
    }
    let mut text = Vec::new();
    base64_encode_into(&header, &mut text);
    w.write_all(&text)?;
    let mut b64 = Base64Writer::new(w);
    for b in &blocks {
        b64.push(b)?;
    }
    b64.finish()?;
    Ok(n)
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// Reference decoder for tests.
    pub(crate) fn base64_decode(s: &[u8]) -> Vec<u8> {
        let val = |c: u8| B64.iter().position(|&b| b == c).unwrap() as u32;
        let mut out = Vec::new();
        for q in s.chunks(4) {
            let pad = q.iter().filter(|&&c| c == b'=').count();
            let mut n = 0u32;
            for &c in q {
                n = n << 6 | if c == b'=' { 0 } else { val(c) };
            }
            let bytes = [(n >> 16) as u8, (n >> 8) as u8, n as u8];
            out.extend_from_slice(&bytes[..3 - pad]);
        }
        out
    }

    fn b64(s: &[u8]) -> String {
        let mut out = Vec::new();
        base64_encode_into(s, &mut out);
        String::from_utf8(out).unwrap()
    }

    #[test]
    fn base64_rfc4648_vectors() {
        for (plain, enc) in [
            ("", ""),
            ("f", "Zg=="),
            ("fo", "Zm8="),
            ("foo", "Zm9v"),
            ("foob", "Zm9vYg=="),
            ("fooba", "Zm9vYmE="),
            ("foobar", "Zm9vYmFy"),
        ] {
            assert_eq!(b64(plain.as_bytes()), enc);
        }
        // All byte values: round trip, and known text of 0xff 0xfe 0xfd.
        let all: Vec<u8> = (0..=255u8).collect();
        assert_eq!(base64_decode(b64(&all).as_bytes()), all);
        assert_eq!(b64(&[0xff, 0xfe, 0xfd]), "//79");
        assert_eq!(b64(&[0xfb, 0xff]), "+/8=");
    }

    #[test]
    fn streaming_matches_one_shot() {
        let data: Vec<u8> = (0..200_000u32).map(|i| (i * 7919 % 251) as u8).collect();
        let mut one = Vec::new();
        base64_encode_into(&data, &mut one);
        for split in [1usize, 2, 5, 4096, 65537] {
            let mut out = Vec::new();
            let mut w = Base64Writer::new(&mut out);
            for c in data.chunks(split) {
                w.push(c).unwrap();
            }
            w.finish().unwrap();
            assert_eq!(out, one, "split {split}");
        }
    }

    fn array_text<T: Elem>(fmt: Format, values: &[T]) -> String {
        let mut out = Vec::new();
        let head = ArrayHead {
            name: "x",
            n_components: 1,
            extra: "",
        };
        write_data_array(
            &mut out,
            fmt,
            "",
            &head,
            values.len(),
            values.iter().copied(),
        )
        .unwrap();
        let s = String::from_utf8(out).unwrap();
        s.lines().nth(1).unwrap().trim().to_string()
    }

    #[test]
    fn binary_array_has_uint64_header() {
        let fmt = Format {
            encoding: Encoding::Binary,
            zlib_level: 6,
        };
        let text = array_text(fmt, &[1.5f64, -2.0]);
        let bytes = base64_decode(text.as_bytes());
        assert_eq!(bytes.len(), 8 + 16);
        assert_eq!(u64::from_le_bytes(bytes[..8].try_into().unwrap()), 16);
        assert_eq!(f64::from_le_bytes(bytes[8..16].try_into().unwrap()), 1.5);
        assert_eq!(f64::from_le_bytes(bytes[16..24].try_into().unwrap()), -2.0);
        // One continuous stream: 24 bytes -> 32 characters, no padding.
        assert_eq!(text.len(), 32);
        assert_eq!(array_text(fmt, &[7u8]), b64(&[1, 0, 0, 0, 0, 0, 0, 0, 7]));
    }

    #[test]
    fn zlib_array_round_trips() {
        let fmt = Format {
            encoding: Encoding::Zlib,
            zlib_level: 6,
        };
        let values: Vec<i64> = (0..20_000).map(|i| i * i - 5).collect(); // 5 blocks
        let text = array_text(fmt, &values);
        let head = base64_decode(&text.as_bytes()[..4 * 3 * 8 / 3]);
        let nb = u64::from_le_bytes(head[..8].try_into().unwrap()) as usize;
        assert_eq!(nb, 5);
        let header_chars = (3 + nb) * 8;
        let header_chars = header_chars.div_ceil(3) * 4;
        let header = base64_decode(&text.as_bytes()[..header_chars]);
        let h: Vec<u64> = header
            .chunks(8)
            .map(|c| u64::from_le_bytes(c.try_into().unwrap()))
            .collect();
        assert_eq!(h[1] as usize, ZLIB_BLOCK);
        assert_eq!(h[2] as usize, 160_000 - 4 * ZLIB_BLOCK);
        let data = base64_decode(&text.as_bytes()[header_chars..]);
        assert_eq!(data.len() as u64, h[3..].iter().sum::<u64>());
        let mut raw = Vec::new();
        let mut at = 0;
        for &cs in &h[3..] {
            let mut d = flate2::read::ZlibDecoder::new(&data[at..at + cs as usize]);
            std::io::Read::read_to_end(&mut d, &mut raw).unwrap();
            at += cs as usize;
        }
        let back: Vec<i64> = raw
            .chunks(8)
            .map(|c| i64::from_le_bytes(c.try_into().unwrap()))
            .collect();
        assert_eq!(back, values);
    }

    #[test]
    fn ascii_array() {
        let fmt = Format {
            encoding: Encoding::Ascii,
            zlib_level: 6,
        };
        assert_eq!(array_text(fmt, &[1.0f64, 0.1, -1e-300]), "1.0 0.1 -1e-300");
        assert_eq!(array_text(fmt, &[-3i64, 42]), "-3 42");
    }

    #[test]
    fn announced_length_is_checked() {
        let fmt = Format {
            encoding: Encoding::Binary,
            zlib_level: 6,
        };
        let head = ArrayHead {
            name: "x",
            n_components: 1,
            extra: "",
        };
        let mut out = Vec::new();
        assert!(write_data_array(&mut out, fmt, "", &head, 3, [1.0f64, 2.0]).is_err());
    }
}
