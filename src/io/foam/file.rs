//! Reading OpenFOAM files from disk: plain or gzip-compressed (`name.gz`), with the
//! `FoamFile` header interpreted.

use super::error::FoamError;
use super::parser::{ParseOptions, Parsed, Parser};
use super::value::{Dict, Item};
use std::io::Read;
use std::path::{Path, PathBuf};

/// Storage format of a file.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Format {
    /// Text.
    #[default]
    Ascii,
    /// Binary lists (`format binary`).
    Binary,
}

impl std::str::FromStr for Format {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "ascii" => Ok(Format::Ascii),
            "binary" => Ok(Format::Binary),
            _ => Err(format!("unknown format '{s}' (valid: ascii, binary)")),
        }
    }
}

/// The `FoamFile` header.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Header {
    /// `format`.
    pub format: Format,
    /// `class` (e.g. `volScalarField`, `labelList`, `dictionary`).
    pub class: String,
    /// `object` (file name).
    pub object: String,
    /// `location`, if given.
    pub location: Option<String>,
    /// `note`, if given.
    pub note: Option<String>,
}

/// A file read from disk.
#[derive(Debug, Clone)]
pub struct FoamFile {
    /// Path actually read (may end in `.gz`).
    pub path: PathBuf,
    /// The header (default when the file has none).
    pub header: Header,
    /// Entries (the `FoamFile` entry removed).
    pub dict: Dict,
    /// Bare list items after the entries.
    pub body: Vec<Item>,
}

/// Path to use for `path`: itself if it exists, else `path.gz` if that exists.
pub fn resolve(path: &Path) -> PathBuf {
    if path.exists() {
        return path.to_path_buf();
    }
    let mut s = path.as_os_str().to_os_string();
    s.push(".gz");
    let gz = PathBuf::from(s);
    if gz.exists() {
        gz
    } else {
        path.to_path_buf()
    }
}

/// `std::fs::read`, with a large file read in parallel parts (`pread` into disjoint slices
/// of the buffer, so that the copies from the page cache and the page faults of the new
/// buffer are shared by the threads). Any surprise (the file changed size meanwhile, an
/// error) falls back to `std::fs::read`.
#[cfg(not(unix))]
fn read_whole(p: &Path) -> std::io::Result<Vec<u8>> {
    std::fs::read(p)
}

#[cfg(unix)]
fn read_whole(p: &Path) -> std::io::Result<Vec<u8>> {
    use rayon::prelude::*;
    use std::os::unix::fs::FileExt;
    const PAR_MIN: usize = 8 << 20;
    const PART: usize = 4 << 20;
    let threads = rayon::current_num_threads();
    let f = std::fs::File::open(p)?;
    let len = match f.metadata() {
        Ok(m) if m.is_file() => m.len() as usize,
        _ => return std::fs::read(p),
    };
    if len < PAR_MIN || threads < 2 {
        return std::fs::read(p);
    }
    // zeroed by the allocator: the pages are first touched by the reads
    let mut buf = vec![0u8; len];
    let ok = buf
        .par_chunks_mut(PART)
        .enumerate()
        .all(|(i, part)| f.read_exact_at(part, (i * PART) as u64).is_ok());
    // nothing may follow the size read from the metadata
    let mut probe = [0u8; 1];
    if ok && matches!(f.read_at(&mut probe, len as u64), Ok(0)) {
        Ok(buf)
    } else {
        drop(buf);
        std::fs::read(p)
    }
}

/// Read a file's bytes, decompressing gzip (by magic number).
pub fn read_bytes(path: &Path) -> Result<Vec<u8>, FoamError> {
    let p = resolve(path);
    let raw = read_whole(&p).map_err(|e| FoamError::Io {
        file: p.display().to_string(),
        source: e,
    })?;
    if raw.len() >= 2 && raw[0] == 0x1f && raw[1] == 0x8b {
        let mut out = Vec::with_capacity(raw.len() * 4);
        flate2::read::MultiGzDecoder::new(&raw[..])
            .read_to_end(&mut out)
            .map_err(|e| FoamError::Io {
                file: p.display().to_string(),
                source: std::io::Error::new(
                    e.kind(),
                    format!("gzip data is truncated or corrupt ({e})"),
                ),
            })?;
        Ok(out)
    } else {
        Ok(raw)
    }
}

/// Parse bytes that came from `path`.
pub fn parse_bytes(bytes: &[u8], path: &Path, opts: &ParseOptions) -> Result<FoamFile, FoamError> {
    let Parsed { mut dict, body } = Parser::new(bytes, path, opts).parse_file()?;
    let mut header = Header::default();
    if let Some(h) = dict.sub_dict("FoamFile").cloned() {
        header.format = match h.word("format").as_deref() {
            None | Some("ascii") => Format::Ascii,
            Some("binary") => Format::Binary,
            Some(other) => {
                return Err(FoamError::content(
                    h.location("format"),
                    format!("unknown format '{other}' (valid: ascii, binary)"),
                ))
            }
        };
        header.class = h.word("class").unwrap_or_default();
        header.object = h.word("object").unwrap_or_default();
        header.location = h.word("location");
        header.note = h.word("note");
        dict.remove("FoamFile");
    }
    Ok(FoamFile {
        path: path.to_path_buf(),
        header,
        dict,
        body,
    })
}

/// Read and parse a file (plain or `.gz`).
pub fn read_file(path: &Path) -> Result<FoamFile, FoamError> {
    read_file_with(path, &ParseOptions::default())
}

/// Read and parse a file with options.
pub fn read_file_with(path: &Path, opts: &ParseOptions) -> Result<FoamFile, FoamError> {
    let bytes = read_bytes(path)?;
    parse_bytes(&bytes, &resolve(path), opts)
}

/// Parse a dictionary from a string (for tests and built-in defaults).
pub fn parse_str(text: &str, name: &str) -> Result<FoamFile, FoamError> {
    parse_bytes(text.as_bytes(), Path::new(name), &ParseOptions::default())
}
