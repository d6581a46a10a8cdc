//! Reading and writing `constant/polyMesh` (points, faces, owner, neighbour, boundary,
//! cellZones, faceZones, pointZones) in ASCII, binary and gzip form, with topology checks
//! whose errors name the file and line.

use super::poly_mesh::{Label, Patch, PolyMesh, Vec3, Zone};
use crate::io::foam::file::{read_bytes, resolve};
use crate::io::foam::{
    file_bytes, write_atomic, Dict, FoamError, FoamFile, Format, Header, Item, List, ParseOptions,
};
use rayon::prelude::*;
use std::path::{Path, PathBuf};
use thiserror::Error;

/// Errors of the mesh layer.
#[derive(Debug, Error)]
pub enum MeshError {
    /// A file-level error (syntax, I/O).
    #[error(transparent)]
    Foam(#[from] FoamError),
    /// A mesh whose contents are inconsistent.
    #[error("{location}: {msg}")]
    Invalid {
        /// `file:line` (or the file) where the problem is.
        location: String,
        /// What is wrong and what was expected.
        msg: String,
    },
}

/// Line of the `idx`-th element of the `list_no`-th top-level list of an ASCII file
/// (for error messages; `None` for binary or when not found).
pub fn element_line(bytes: &[u8], list_no: usize, idx: usize) -> Option<usize> {
    // skip the header dictionary
    let start = bytes.windows(8).position(|w| w == b"FoamFile").unwrap_or(0);
    let mut i = start;
    let mut brace = 0i32;
    let mut seen_header = start == 0 && !bytes.starts_with(b"FoamFile");
    let mut line = 1 + bytes[..i].iter().filter(|&&c| c == b'\n').count();
    let mut depth = 0i32;
    let mut list_seen = 0usize;
    let mut count = 0usize;
    let mut after_number = false;
    while i < bytes.len() {
        let c = bytes[i];
        if c == b'\n' {
            line += 1;
        }
        if c == b'/' && bytes.get(i + 1) == Some(&b'/') {
            while i < bytes.len() && bytes[i] != b'\n' {
                i += 1;
            }
            continue;
        }
        if c == b'/' && bytes.get(i + 1) == Some(&b'*') {
            i += 2;
            while i + 1 < bytes.len() && !(bytes[i] == b'*' && bytes[i + 1] == b'/') {
                if bytes[i] == b'\n' {
                    line += 1;
                }
                i += 1;
            }
            i += 2;
            continue;
        }
        if !seen_header {
            if c == b'{' {
                brace += 1;
            } else if c == b'}' {
                brace -= 1;
                if brace == 0 {
                    seen_header = true;
                }
            }
            i += 1;
            continue;
        }
        match c {
            b'(' => {
                if depth == 1 && !after_number {
                    if list_seen == list_no && count == idx {
                        return Some(line);
                    }
                    count += 1;
                }
                depth += 1;
                after_number = false;
            }
            b')' => {
                depth -= 1;
                if depth == 0 {
                    list_seen += 1;
                    count = 0;
                }
            }
            b'0'..=b'9' | b'-' | b'.' => {
                let s = i;
                while i < bytes.len()
                    && !bytes[i].is_ascii_whitespace()
                    && bytes[i] != b'('
                    && bytes[i] != b')'
                {
                    i += 1;
                }
                if depth == 1 && s < i {
                    if list_seen == list_no && count == idx {
                        return Some(line);
                    }
                    count += 1;
                    after_number = true;
                } else {
                    after_number = false;
                }
                continue;
            }
            c if c.is_ascii_whitespace() => {}
            _ => after_number = false,
        }
        i += 1;
    }
    None
}

/// Line where the body of a list file begins (the count or '(' of its first list), or the
/// file's last line when there is no body; for messages about a whole list.
pub fn body_line(bytes: &[u8]) -> usize {
    let line_at = |i: usize| {
        1 + bytes[..i.min(bytes.len())]
            .iter()
            .filter(|&&c| c == b'\n')
            .count()
    };
    let mut i = 0;
    // skip the header dictionary
    if let Some(h) = bytes.windows(8).position(|w| w == b"FoamFile") {
        if let Some(open) = bytes[h..].iter().position(|&c| c == b'{') {
            let mut depth = 0usize;
            i = h + open;
            while i < bytes.len() {
                match bytes[i] {
                    b'{' => depth += 1,
                    b'}' => {
                        depth -= 1;
                        if depth == 0 {
                            i += 1;
                            break;
                        }
                    }
                    _ => {}
                }
                i += 1;
            }
        }
    }
    // skip white space and comments
    while i < bytes.len() {
        if bytes[i].is_ascii_whitespace() {
            i += 1;
        } else if bytes[i..].starts_with(b"//") {
            while i < bytes.len() && bytes[i] != b'\n' {
                i += 1;
            }
        } else if bytes[i..].starts_with(b"/*") {
            i = bytes[i + 2..]
                .windows(2)
                .position(|w| w == b"*/")
                .map_or(bytes.len(), |k| i + 2 + k + 2);
        } else {
            return line_at(i);
        }
    }
    // no body: the last line
    line_at(bytes.len().saturating_sub(1))
}

struct Src {
    path: PathBuf,
    file: FoamFile,
    bytes: Vec<u8>,
}

impl Src {
    fn read(path: &Path) -> Result<Src, MeshError> {
        let p = resolve(path);
        let bytes = read_bytes(&p)?;
        Src::parse(p, bytes)
    }
    /// Parse the `bytes` read from `p` (a resolved path).
    fn parse(p: PathBuf, bytes: Vec<u8>) -> Result<Src, MeshError> {
        let file = crate::io::foam::file::parse_bytes(&bytes, &p, &ParseOptions::default())?;
        Ok(Src {
            path: p,
            file,
            bytes,
        })
    }
    fn name(&self) -> String {
        self.path.display().to_string()
    }
    fn at(&self, list_no: usize, idx: usize) -> String {
        match (
            self.file.header.format,
            element_line(&self.bytes, list_no, idx),
        ) {
            (Format::Ascii, Some(l)) => format!("{}:{l}", self.name()),
            _ => self.name(),
        }
    }
    fn invalid(&self, list_no: usize, idx: usize, msg: String) -> MeshError {
        MeshError::Invalid {
            location: self.at(list_no, idx),
            msg,
        }
    }
    /// An error about the file's list as a whole, at the line where its body begins.
    fn invalid_list(&self, msg: String) -> MeshError {
        MeshError::Invalid {
            location: format!("{}:{}", self.name(), body_line(&self.bytes)),
            msg,
        }
    }
    fn lists(&self) -> Vec<&List> {
        self.file.body.iter().filter_map(|i| i.as_list()).collect()
    }
    fn one_list(&self, what: &str) -> Result<&List, MeshError> {
        let l = self.lists();
        if l.is_empty() {
            return Err(self.invalid_list(format!(
                "expected a list of {what} after the header, found none"
            )));
        }
        Ok(l[0])
    }
}

/// The labels of list `l`; a uniform list `N{x}` longer than `limit` is an error (it would
/// otherwise be expanded, whatever N a damaged file claims).
fn to_labels(
    src: &Src,
    l: &List,
    list_no: usize,
    what: &str,
    limit: usize,
) -> Result<Vec<Label>, MeshError> {
    let conv = |i: usize, x: i64| -> Result<Label, MeshError> {
        if x < 0 || x > Label::MAX as i64 {
            Err(src.invalid(
                list_no,
                i,
                format!("{what} {i}: invalid label {x} (must be >= 0)"),
            ))
        } else {
            Ok(x as Label)
        }
    };
    match l {
        List::Labels(v) => match labels_u32(v) {
            Some(l) => Ok(l),
            None => v.iter().enumerate().map(|(i, &x)| conv(i, x)).collect(),
        },
        List::Items(v) if v.is_empty() => Ok(vec![]),
        List::Uniform { len, .. } if *len > limit => Err(src.invalid_list(format!(
            "{what}: uniform list of {len} entries, but at most {limit} are possible here"
        ))),
        List::Uniform { len, value } => match value.as_ref() {
            Item::Label(x) => Ok(vec![conv(0, *x)?; *len]),
            _ => Err(src.invalid(list_no, 0, format!("expected a list of labels for {what}"))),
        },
        List::Items(v) => {
            let i = v
                .iter()
                .position(|x| !matches!(x, Item::Label(_)))
                .unwrap_or(0);
            let found = match &v[i] {
                Item::Scalar(x) => format!("the number {x} (not an integer, or too large)"),
                Item::Word(w) | Item::Str(w) => format!("'{w}'"),
                _ => "a list or other value".to_string(),
            };
            Err(src.invalid(
                list_no,
                i,
                format!("{what} {i}: expected an integer label, found {found}"),
            ))
        }
        _ => Err(src.invalid_list(format!(
            "expected a list of integer labels for {what}, found another kind of list"
        ))),
    }
}

/// The labels of `v` when all are valid (0..=Label::MAX), converted in parallel; `None`
/// when one is not (the caller then finds and reports it).
fn labels_u32(v: &[i64]) -> Option<Vec<Label>> {
    let ok = |c: &[i64]| c.iter().all(|&x| (x as u64) <= Label::MAX as u64);
    if v.par_chunks(1 << 16).all(ok) {
        Some(v.par_iter().map(|&x| x as Label).collect())
    } else {
        None
    }
}

/// The first `i < n` with `bad(i)`, searched in parallel blocks.
fn first_index(n: usize, bad: impl Fn(usize) -> bool + Sync) -> Option<usize> {
    const BLOCK: usize = 1 << 15;
    (0..n.div_ceil(BLOCK))
        .into_par_iter()
        .find_map_first(|b| (b * BLOCK..((b + 1) * BLOCK).min(n)).find(|&i| bad(i)))
}

/// A label-list file (owner, neighbour) read and parsed, with its labels already converted
/// when its first list is a plain list of valid labels (what `to_labels` would return); the
/// parsed list is then dropped, and the caller converts (and reports) any other case.
fn read_label_src(path: &Path) -> Result<(Src, Option<Vec<Label>>), MeshError> {
    let mut src = Src::read(path)?;
    let labels = match src.lists().first() {
        Some(List::Labels(v)) => labels_u32(v),
        _ => None,
    };
    if labels.is_some() {
        src.file.body = Vec::new();
    }
    Ok((src, labels))
}

fn read_points(path: &Path) -> Result<Vec<Vec3>, MeshError> {
    let src = Src::read(path)?;
    let l = src.one_list("points")?;
    match l {
        List::Tuples { width: 3, data } => Ok(data
            .par_chunks_exact(3)
            .map(|c| Vec3::new(c[0], c[1], c[2]))
            .collect()),
        List::Tuples { width, .. } => Err(src.invalid(
            0,
            0,
            format!("points must have 3 components, found {width}"),
        )),
        List::Items(v) if v.is_empty() => Ok(vec![]),
        List::Items(v) => {
            let mut out = Vec::with_capacity(v.len());
            for (i, it) in v.iter().enumerate() {
                let p = it
                    .as_list()
                    .and_then(|l| match l {
                        List::Labels(x) if x.len() == 3 => {
                            Some(Vec3::new(x[0] as f64, x[1] as f64, x[2] as f64))
                        }
                        List::Scalars(x) if x.len() == 3 => Some(Vec3::new(x[0], x[1], x[2])),
                        _ => None,
                    })
                    .ok_or_else(|| src.invalid(0, i, format!("point {i}: expected (x y z)")))?;
                out.push(p);
            }
            Ok(out)
        }
        _ => Err(src.invalid(0, 0, "expected a list of points (x y z)".into())),
    }
}

fn read_faces(mut src: Src) -> Result<(Vec<usize>, Vec<Label>, Src), MeshError> {
    let lists = src.lists();
    let compact = src.file.header.class == "faceCompactList"
        || (lists.len() == 2 && matches!(lists[0], List::Labels(_)));
    if compact {
        if lists.len() != 2 {
            return Err(MeshError::Invalid {
                location: src.name(),
                msg: format!(
                    "faceCompactList needs two lists (offsets, point labels), found {}",
                    lists.len()
                ),
            });
        }
        let off = to_labels(&src, lists[0], 0, "face offset", src.bytes.len())?;
        let pts = to_labels(&src, lists[1], 1, "face point", src.bytes.len())?;
        if off.first().copied().unwrap_or(0) != 0 {
            return Err(src.invalid(0, 0, "the first face offset must be 0".into()));
        }
        for (i, w) in off.windows(2).enumerate() {
            if w[1] < w[0] {
                return Err(src.invalid(0, i + 1, format!("face offsets decrease at face {i}")));
            }
        }
        if *off.last().unwrap_or(&0) as usize != pts.len() {
            return Err(src.invalid(
                0,
                off.len().saturating_sub(1),
                format!(
                    "last face offset {} does not match the {} point labels",
                    off.last().unwrap_or(&0),
                    pts.len()
                ),
            ));
        }
        let off: Vec<usize> = if off.is_empty() {
            vec![0]
        } else {
            off.iter().map(|&x| x as usize).collect()
        };
        // the parsed lists are converted; only the bytes are kept (for messages)
        src.file.body = Vec::new();
        return Ok((off, pts, src));
    }
    // the common case, a faceList of valid labels: its offsets are moved out, not copied
    let first = src.file.body.iter_mut().find_map(|i| match i {
        Item::List(l) | Item::Paren(l) => Some(l),
        _ => None,
    });
    if let Some(List::LabelLists { offsets, data }) = first {
        if let Some(data) = labels_u32(data) {
            let offsets = std::mem::take(offsets);
            src.file.body = Vec::new();
            return Ok((offsets, data, src));
        }
    }
    let l = src.one_list("faces")?;
    let mut offsets = vec![0usize];
    let mut data: Vec<Label> = Vec::new();
    match l {
        List::LabelLists {
            offsets: o,
            data: d,
        } => {
            match labels_u32(d) {
                Some(v) => data = v,
                None => {
                    data.reserve(d.len());
                    for (i, &x) in d.iter().enumerate() {
                        if x < 0 || x > Label::MAX as i64 {
                            let f = o.partition_point(|&s| s <= i) - 1;
                            return Err(src.invalid(
                                0,
                                f,
                                format!("face {f}: invalid point label {x}"),
                            ));
                        }
                        data.push(x as Label);
                    }
                }
            }
            offsets = o.clone();
        }
        List::Items(v) => {
            for (i, it) in v.iter().enumerate() {
                match it.as_list() {
                    Some(List::Labels(x)) => {
                        for &p in x {
                            if p < 0 {
                                return Err(src.invalid(
                                    0,
                                    i,
                                    format!("face {i}: invalid point label {p}"),
                                ));
                            }
                            data.push(p as Label);
                        }
                        offsets.push(data.len());
                    }
                    _ => {
                        return Err(src.invalid(
                            0,
                            i,
                            format!("face {i}: expected a list of point labels like 4(0 1 2 3)"),
                        ))
                    }
                }
            }
        }
        _ => return Err(src.invalid(0, 0, "expected a list of faces like 4(0 1 2 3)".into())),
    }
    src.file.body = Vec::new();
    Ok((offsets, data, src))
}

fn stream_label(d: &Dict, key: &str, loc: &str) -> Result<usize, MeshError> {
    match d.label(key) {
        Some(x) if x >= 0 => Ok(x as usize),
        Some(x) => Err(MeshError::Invalid {
            location: d.location(key),
            msg: format!("{key} must be >= 0, found {x}"),
        }),
        None => Err(MeshError::Invalid {
            location: if d.contains(key) {
                d.location(key)
            } else {
                loc.to_string()
            },
            msg: format!("missing or non-integer '{key}'"),
        }),
    }
}

/// Name + dictionary pairs of a list file (boundary, zones).
fn named_dicts(src: &Src) -> Result<Vec<(String, Dict)>, MeshError> {
    let l = src.one_list("entries")?;
    let items = match l {
        List::Items(v) => v,
        l if l.is_empty() => return Ok(vec![]),
        _ => {
            return Err(MeshError::Invalid {
                location: src.name(),
                msg: "expected a list of 'name { ... }' entries".into(),
            })
        }
    };
    let mut out = vec![];
    let mut it = items.iter();
    while let Some(a) = it.next() {
        let name = a.as_word().ok_or_else(|| MeshError::Invalid {
            location: src.name(),
            msg: "expected an entry name".into(),
        })?;
        match it.next() {
            Some(Item::Dict(d)) => out.push((name.to_string(), d.clone())),
            _ => {
                return Err(MeshError::Invalid {
                    location: src.name(),
                    msg: format!("entry '{name}' must be followed by a dictionary {{ ... }}"),
                })
            }
        }
    }
    Ok(out)
}

fn read_boundary(path: &Path, n_faces: usize, n_internal: usize) -> Result<Vec<Patch>, MeshError> {
    let src = Src::read(path)?;
    let mut patches = vec![];
    let mut expect = n_internal;
    for (name, mut d) in named_dicts(&src)? {
        let loc = format!("{}:{} (patch {name})", src.name(), d.line);
        let patch_type = d.word("type").ok_or_else(|| MeshError::Invalid {
            location: loc.clone(),
            msg: format!("patch '{name}' has no 'type'"),
        })?;
        let size = stream_label(&d, "nFaces", &loc)?;
        let start = stream_label(&d, "startFace", &loc)?;
        if start != expect {
            return Err(MeshError::Invalid {
                location: d.location("startFace"),
                msg: format!(
                    "patch '{name}': startFace {start} but the previous patch ends at face {expect} (patches must be contiguous, starting after the {n_internal} internal faces)"
                ),
            });
        }
        expect = start + size;
        if expect > n_faces {
            return Err(MeshError::Invalid {
                location: d.location("nFaces"),
                msg: format!("patch '{name}': faces {start}..{expect} run past the {n_faces} faces of the mesh"),
            });
        }
        for k in ["type", "nFaces", "startFace"] {
            d.remove(k);
        }
        d.file = None;
        patches.push(Patch {
            name,
            patch_type,
            start,
            size,
            extra: d,
        });
    }
    if expect != n_faces {
        return Err(MeshError::Invalid {
            location: src.name(),
            msg: format!(
                "the patches cover faces up to {expect}, but the mesh has {n_faces} faces"
            ),
        });
    }
    Ok(patches)
}

fn read_zones(path: &Path, key: &str, limit: usize) -> Result<Vec<Zone>, MeshError> {
    let src = Src::read(path)?;
    let mut zones = vec![];
    for (name, mut d) in named_dicts(&src)? {
        let labels = match d
            .stream(key)
            .and_then(|s| s.iter().find_map(|i| i.as_list()))
        {
            Some(l) => to_labels(&src, l, 0, key, limit).map_err(|_| MeshError::Invalid {
                location: d.location(key),
                msg: format!("zone '{name}': '{key}' must be a list of labels"),
            })?,
            None => {
                return Err(MeshError::Invalid {
                    location: src.name(),
                    msg: format!("zone '{name}' has no '{key}' list"),
                })
            }
        };
        if let Some(&bad) = labels.iter().find(|&&x| x as usize >= limit) {
            return Err(MeshError::Invalid {
                location: d.location(key),
                msg: format!("zone '{name}': label {bad} is out of range (only {limit} available)"),
            });
        }
        let flip_map = match d
            .stream("flipMap")
            .and_then(|s| s.iter().find_map(|i| i.as_list()))
        {
            Some(List::Labels(v)) => v.iter().map(|&x| x != 0).collect(),
            Some(List::Items(v)) => v
                .iter()
                .map(|i| matches!(i, Item::Word(w) if w == "true" || w == "on" || w == "yes"))
                .collect(),
            Some(List::Uniform { len, value }) => {
                vec![matches!(value.as_ref(), Item::Label(1)); *len]
            }
            _ => vec![],
        };
        if !flip_map.is_empty() && flip_map.len() != labels.len() {
            return Err(MeshError::Invalid {
                location: d.location("flipMap"),
                msg: format!(
                    "zone '{name}': flipMap has {} entries for {} faces",
                    flip_map.len(),
                    labels.len()
                ),
            });
        }
        d.remove(key);
        d.remove("flipMap");
        d.file = None;
        zones.push(Zone {
            name,
            labels,
            flip_map,
            extra: d,
        });
    }
    Ok(zones)
}

fn exists(p: &Path) -> bool {
    resolve(p).exists()
}

/// Read the mesh in `dir` (a `polyMesh` directory).
pub fn read_poly_mesh_dir(dir: &Path) -> Result<PolyMesh, MeshError> {
    for f in ["points", "faces", "owner", "boundary"] {
        if !exists(&dir.join(f)) {
            return Err(MeshError::Invalid {
                location: dir.display().to_string(),
                msg: format!("polyMesh file '{f}' not found (is this a case with a mesh? run blockMesh or granfoam mesh first)"),
            });
        }
    }
    // Each big file is read and parsed in parallel inside (see io::foam::fast); points and
    // faces one after the other, so that the faces' text is freed before owner and neighbour
    // are read, which keeps the peak memory that of the largest file. Errors come in the
    // order of a sequential read (points, faces, owner, neighbour).
    // The faces' bytes are read (decompressed) while the points are parsed.
    let faces_path = resolve(&dir.join("faces"));
    let (points, faces_bytes) = rayon::join(
        || read_points(&dir.join("points")),
        || read_bytes(&faces_path),
    );
    let points = points?;
    let (face_offsets, face_points, fsrc) = read_faces(Src::parse(faces_path, faces_bytes?)?)?;
    let n_faces = face_offsets.len() - 1;
    let np = points.len();
    // the first bad face, found in parallel; the loop below reports it
    let first_bad = first_index(n_faces, |f| {
        let s = &face_points[face_offsets[f]..face_offsets[f + 1]];
        s.len() < 3 || s.iter().any(|&p| p as usize >= np)
    })
    .unwrap_or(n_faces);
    for f in first_bad..n_faces {
        let s = &face_points[face_offsets[f]..face_offsets[f + 1]];
        if s.len() < 3 {
            return Err(fsrc.invalid(
                0,
                f,
                format!("face {f} has {} points (at least 3 needed)", s.len()),
            ));
        }
        if let Some(&p) = s.iter().find(|&&p| p as usize >= np) {
            return Err(fsrc.invalid(
                0,
                f,
                format!("face {f} refers to point {p}, but the mesh has only {np} points"),
            ));
        }
    }
    drop(fsrc);
    // owner and neighbour concurrently; their errors are reported in that order
    let has_neighbour = exists(&dir.join("neighbour"));
    let (owner_src, neighbour_src) = rayon::join(
        || read_label_src(&dir.join("owner")),
        || has_neighbour.then(|| read_label_src(&dir.join("neighbour"))),
    );
    let (mut osrc, owner) = owner_src?;
    let owner = match owner {
        Some(o) => o,
        None => to_labels(&osrc, osrc.one_list("owner cells")?, 0, "owner", n_faces)?,
    };
    osrc.file.body = Vec::new(); // converted; the bytes stay for messages
    if owner.len() != n_faces {
        return Err(osrc.invalid_list(format!(
            "owner has {} entries but there are {n_faces} faces",
            owner.len()
        )));
    }
    let neighbour = if let Some(nsrc) = neighbour_src {
        let (mut nsrc, nb) = nsrc?;
        let nb = match nb {
            Some(nb) => nb,
            None => to_labels(
                &nsrc,
                nsrc.one_list("neighbour cells")?,
                0,
                "neighbour",
                n_faces,
            )?,
        };
        nsrc.file.body = Vec::new();
        if nb.len() > n_faces {
            return Err(nsrc.invalid_list(format!(
                "neighbour has {} entries but there are only {n_faces} faces",
                nb.len()
            )));
        }
        let first_bad = first_index(nb.len(), |f| nb[f] <= owner[f]).unwrap_or(nb.len());
        for (f, (&o, &n)) in owner.iter().zip(&nb).enumerate().skip(first_bad) {
            if n <= o {
                return Err(nsrc.invalid(
                    0,
                    f,
                    format!("internal face {f}: neighbour {n} is not greater than owner {o} (owner/neighbour inconsistent or not upper-triangular)"),
                ));
            }
        }
        nb
    } else {
        vec![]
    };
    let n_cells = owner
        .par_iter()
        .chain(neighbour.par_iter())
        .map(|&c| c as usize + 1)
        .max()
        .unwrap_or(0);
    // every cell must have at least 4 faces; a cell label beyond what the faces can bound is
    // refused before a per-cell array is allocated for it
    let n_entries = owner.len() + neighbour.len();
    if n_cells > n_entries / 4 {
        let m = n_cells - 1;
        let msg = format!(
            "owner/neighbour refer to cell {m}, but their {n_entries} entries can bound at most {} cells (a closed cell needs at least 4 faces)",
            n_entries / 4
        );
        return Err(match owner.iter().position(|&c| c as usize == m) {
            Some(i) => osrc.invalid(0, i, format!("owner {i}: {msg}")),
            None => osrc.invalid_list(msg),
        });
    }
    let mut nf = vec![0u32; n_cells];
    for &c in owner.iter().chain(neighbour.iter()) {
        nf[c as usize] += 1;
    }
    if let Some(c) = nf.iter().position(|&n| n < 4) {
        return Err(osrc.invalid_list(format!(
            "cell {c} has {} faces (a closed cell needs at least 4): owner/neighbour are inconsistent",
            nf[c]
        )));
    }
    let patches = read_boundary(&dir.join("boundary"), n_faces, neighbour.len())?;
    let cell_zones = if exists(&dir.join("cellZones")) {
        read_zones(&dir.join("cellZones"), "cellLabels", n_cells)?
    } else {
        vec![]
    };
    let face_zones = if exists(&dir.join("faceZones")) {
        read_zones(&dir.join("faceZones"), "faceLabels", n_faces)?
    } else {
        vec![]
    };
    let point_zones = if exists(&dir.join("pointZones")) {
        read_zones(&dir.join("pointZones"), "pointLabels", np)?
    } else {
        vec![]
    };
    Ok(PolyMesh {
        points,
        face_offsets,
        face_points,
        owner,
        neighbour,
        n_cells,
        patches,
        cell_zones,
        face_zones,
        point_zones,
    })
}

/// Read a `points` file alone (`path` may name `points` or `points.gz`): the point
/// positions a moving-mesh run writes into `<time>/polyMesh/`.
pub fn read_points_file(path: &Path) -> Result<Vec<Vec3>, MeshError> {
    read_points(path)
}

/// Read the mesh of a case (`CASE/constant/polyMesh`).
pub fn read_poly_mesh(case: &Path) -> Result<PolyMesh, MeshError> {
    read_poly_mesh_dir(&case.join("constant").join("polyMesh"))
}

fn header(format: Format, class: &str, object: &str, note: Option<String>) -> Header {
    Header {
        format,
        class: class.into(),
        object: object.into(),
        location: Some("constant/polyMesh".into()),
        note,
    }
}

fn labels(v: &[Label]) -> Item {
    Item::List(List::Labels(v.iter().map(|&x| x as i64).collect()))
}

fn zones_body(zones: &[Zone], key: &str, ztype: &str, faces: bool) -> Vec<Item> {
    let mut items = vec![];
    for z in zones {
        let mut d = Dict::new();
        d.set_stream("type", vec![Item::Word(ztype.into())]);
        for e in &z.extra.entries {
            if e.key != "type" {
                d.entries.push(e.clone());
            }
        }
        d.set_stream(
            key,
            vec![Item::Word("List<label>".into()), labels(&z.labels)],
        );
        if faces {
            let fm: Vec<i64> = if z.flip_map.is_empty() {
                vec![0; z.labels.len()]
            } else {
                z.flip_map.iter().map(|&b| b as i64).collect()
            };
            d.set_stream(
                "flipMap",
                vec![
                    Item::Word("List<bool>".into()),
                    Item::List(List::Labels(fm)),
                ],
            );
        }
        items.push(Item::Word(z.name.clone()));
        items.push(Item::Dict(d));
    }
    vec![Item::List(List::Items(items))]
}

/// Write only the `points` file into `dir` (a `polyMesh` directory of a time, for a moving
/// mesh).
pub fn write_points(dir: &Path, points: &[Vec3], format: Format) -> Result<(), MeshError> {
    let empty = Dict::new();
    let pts: Vec<f64> = points.iter().flat_map(|p| [p.x, p.y, p.z]).collect();
    write_atomic(
        &dir.join("points"),
        &file_bytes(
            &header(format, "vectorField", "points", None),
            &empty,
            &[Item::List(List::Tuples {
                width: 3,
                data: pts,
            })],
        ),
        false,
    )?;
    Ok(())
}

/// Write the mesh into `dir` (a `polyMesh` directory), each file atomically.
pub fn write_poly_mesh_dir(
    dir: &Path,
    mesh: &PolyMesh,
    format: Format,
    gzip: bool,
) -> Result<(), MeshError> {
    let empty = Dict::new();
    let pts: Vec<f64> = mesh.points.iter().flat_map(|p| [p.x, p.y, p.z]).collect();
    let w = |name: &str, h: Header, body: Vec<Item>| -> Result<(), MeshError> {
        write_atomic(&dir.join(name), &file_bytes(&h, &empty, &body), gzip)?;
        Ok(())
    };
    w(
        "points",
        header(format, "vectorField", "points", None),
        vec![Item::List(List::Tuples {
            width: 3,
            data: pts,
        })],
    )?;
    match format {
        Format::Binary => w(
            "faces",
            header(format, "faceCompactList", "faces", None),
            vec![
                Item::List(List::Labels(
                    mesh.face_offsets.iter().map(|&x| x as i64).collect(),
                )),
                labels(&mesh.face_points),
            ],
        )?,
        Format::Ascii => w(
            "faces",
            header(format, "faceList", "faces", None),
            vec![Item::List(List::LabelLists {
                offsets: mesh.face_offsets.clone(),
                data: mesh.face_points.iter().map(|&x| x as i64).collect(),
            })],
        )?,
    }
    let note = format!(
        "nPoints:{}  nCells:{}  nFaces:{}  nInternalFaces:{}",
        mesh.n_points(),
        mesh.n_cells,
        mesh.n_faces(),
        mesh.n_internal_faces()
    );
    w(
        "owner",
        header(format, "labelList", "owner", Some(note.clone())),
        vec![labels(&mesh.owner)],
    )?;
    w(
        "neighbour",
        header(format, "labelList", "neighbour", Some(note)),
        vec![labels(&mesh.neighbour)],
    )?;
    let mut b = vec![];
    for p in &mesh.patches {
        let mut d = Dict::new();
        d.set_stream("type", vec![Item::Word(p.patch_type.clone())]);
        for e in &p.extra.entries {
            d.entries.push(e.clone());
        }
        d.set_stream("nFaces", vec![Item::Label(p.size as i64)]);
        d.set_stream("startFace", vec![Item::Label(p.start as i64)]);
        b.push(Item::Word(p.name.clone()));
        b.push(Item::Dict(d));
    }
    // boundary is always ASCII in OpenFOAM
    w(
        "boundary",
        header(Format::Ascii, "polyBoundaryMesh", "boundary", None),
        vec![Item::List(List::Items(b))],
    )?;
    let zfiles = [
        (
            "cellZones",
            &mesh.cell_zones,
            "cellLabels",
            "cellZone",
            false,
        ),
        (
            "faceZones",
            &mesh.face_zones,
            "faceLabels",
            "faceZone",
            true,
        ),
        (
            "pointZones",
            &mesh.point_zones,
            "pointLabels",
            "pointZone",
            false,
        ),
    ];
    for (name, zones, key, ztype, faces) in zfiles {
        let path = dir.join(name);
        if zones.is_empty() {
            // a stale zone file from an earlier mesh would not match this one
            for p in [
                path.clone(),
                PathBuf::from(format!("{}.gz", path.display())),
            ] {
                if p.exists() {
                    let _ = std::fs::remove_file(p);
                }
            }
            continue;
        }
        w(
            name,
            header(format, "regIOobject", name, None),
            zones_body(zones, key, ztype, faces),
        )?;
    }
    Ok(())
}

/// Write the mesh of a case (`CASE/constant/polyMesh`).
pub fn write_poly_mesh(case: &Path, mesh: &PolyMesh, format: Format) -> Result<(), MeshError> {
    write_poly_mesh_dir(&case.join("constant").join("polyMesh"), mesh, format, false)
}
