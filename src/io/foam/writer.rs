//! Writer of OpenFOAM files: header, dictionaries, token streams and lists, in ASCII or in
//! binary (`format binary`, little-endian, 32-bit labels, 64-bit scalars), in the layout
//! OpenFOAM itself writes. Scalars are written in their shortest round-trip form, so reading a
//! written file gives back the same numbers bit for bit. Files are written atomically
//! (temporary name, then rename).

use super::error::FoamError;
use super::file::{Format, Header};
use super::parser::Hint;
use super::value::{Dict, EntryValue, Item, List};
use std::io::Write;
use std::path::Path;

const BANNER: &str =
    "/*--------------------------------*- C++ -*----------------------------------*\\
  =========                 |
  \\\\      /  F ield         | granfoam: OpenFOAM-format case I/O
   \\\\    /   O peration     |
    \\\\  /    A nd           |
     \\\\/     M anipulation  |
\\*---------------------------------------------------------------------------*/
";
const RULE: &str =
    "// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //\n";
const END: &str =
    "\n// ************************************************************************* //\n";

/// Lists longer than this are written one element per line.
const SHORT_LIST: usize = 10;

/// Serialises items into a byte buffer.
pub struct Writer {
    /// The output.
    pub out: Vec<u8>,
    /// ASCII or binary lists.
    pub format: Format,
}

fn fmt_scalar(out: &mut Vec<u8>, x: f64) {
    if x.is_finite() {
        if x == x.trunc() && x.abs() < 1e15 {
            // integral values: OpenFOAM style "1" rather than "1.0"
            let mut b = itoa::Buffer::new();
            if x == 0.0 && x.is_sign_negative() {
                // "-0" would read back as the integer 0: keep the sign of -0.0
                out.extend_from_slice(b"-0.0");
            } else {
                out.extend_from_slice(b.format(x as i64).as_bytes());
            }
        } else {
            let mut b = ryu::Buffer::new();
            out.extend_from_slice(b.format_finite(x).as_bytes());
        }
    } else if x.is_nan() {
        out.extend_from_slice(b"nan");
    } else if x > 0.0 {
        out.extend_from_slice(b"inf");
    } else {
        out.extend_from_slice(b"-inf");
    }
}

fn fmt_label(out: &mut Vec<u8>, x: i64) {
    let mut b = itoa::Buffer::new();
    out.extend_from_slice(b.format(x).as_bytes());
}

fn needs_quotes(w: &str) -> bool {
    w.is_empty()
        || w.bytes().any(|c| {
            c.is_ascii_whitespace()
                || matches!(c, b'"' | b'\'' | b';' | b'{' | b'}' | b'/' | b'[' | b']')
        })
}

fn quote(out: &mut Vec<u8>, s: &str) {
    out.push(b'"');
    for c in s.bytes() {
        if c == b'"' || c == b'\\' {
            out.push(b'\\');
        }
        out.push(c);
    }
    out.push(b'"');
}

/// The numbers of a uniform list's tuple value `(x y z)`.
fn uniform_tuple(v: &Item) -> Option<Vec<f64>> {
    match v.as_list()? {
        List::Labels(x) => Some(x.iter().map(|&a| a as f64).collect()),
        List::Scalars(x) => Some(x.clone()),
        List::Items(x) => x.iter().map(|i| i.as_f64()).collect(),
        _ => None,
    }
}

fn list_hint(w: &str) -> Hint {
    w.strip_prefix("List<")
        .and_then(|r| r.strip_suffix('>'))
        .map(Hint::from_type_name)
        .unwrap_or(Hint::None)
}

impl Writer {
    /// A writer for the given list format.
    pub fn new(format: Format) -> Self {
        Writer {
            out: Vec::with_capacity(1 << 16),
            format,
        }
    }

    fn indent(&mut self, n: usize) {
        for _ in 0..n {
            self.out.extend_from_slice(b"    ");
        }
    }

    /// Write the banner and `FoamFile` header.
    pub fn header(&mut self, h: &Header) {
        self.out.extend_from_slice(BANNER.as_bytes());
        self.out.extend_from_slice(b"FoamFile\n{\n");
        let fmt = match h.format {
            Format::Ascii => "ascii",
            Format::Binary => "binary",
        };
        let mut kv = |k: &str, v: &str, q: bool| {
            self.out
                .extend_from_slice(format!("    {k:<12}").as_bytes());
            if q {
                quote(&mut self.out, v);
            } else {
                self.out.extend_from_slice(v.as_bytes());
            }
            self.out.extend_from_slice(b";\n");
        };
        kv("version", "2.0", false);
        kv("format", fmt, false);
        if h.format == Format::Binary {
            kv("arch", "LSB;label=32;scalar=64", true);
        }
        kv("class", &h.class, false);
        if let Some(n) = &h.note {
            kv("note", n, true);
        }
        if let Some(l) = &h.location {
            kv("location", l, true);
        }
        kv("object", &h.object, false);
        self.out.extend_from_slice(b"}\n");
        self.out.extend_from_slice(RULE.as_bytes());
        self.out.push(b'\n');
    }

    /// Write the entries of a dictionary at indentation `level`.
    pub fn dict_entries(&mut self, d: &Dict, level: usize) {
        for e in &d.entries {
            if e.key.starts_with('#') {
                // kept directives (#includeFunc): write back verbatim
                self.indent(level);
                self.out.extend_from_slice(e.key.as_bytes());
                if let EntryValue::Stream(s) = &e.value {
                    for i in s {
                        if let Item::Str(t) = i {
                            self.out.push(b' ');
                            self.out.extend_from_slice(t.as_bytes());
                        }
                    }
                }
                self.out.push(b'\n');
                continue;
            }
            self.indent(level);
            if e.pattern || needs_quotes(&e.key) {
                quote(&mut self.out, &e.key);
            } else {
                self.out.extend_from_slice(e.key.as_bytes());
            }
            match &e.value {
                EntryValue::Dict(sd) => {
                    self.out.push(b'\n');
                    self.indent(level);
                    self.out.extend_from_slice(b"{\n");
                    self.dict_entries(sd, level + 1);
                    self.indent(level);
                    self.out.extend_from_slice(b"}\n");
                }
                EntryValue::Stream(items) => {
                    let pad = 16usize.saturating_sub(e.key.len()).max(1);
                    for _ in 0..pad {
                        self.out.push(b' ');
                    }
                    self.items(items, level);
                    self.out.extend_from_slice(b";\n");
                }
            }
        }
    }

    /// Write a token stream (space separated).
    pub fn items(&mut self, items: &[Item], level: usize) {
        let mut hint = Hint::None;
        for (k, i) in items.iter().enumerate() {
            if k > 0 && !matches!(i, Item::Punct(',')) {
                self.out.push(b' ');
            }
            self.item(i, level, hint);
            hint = match i {
                Item::Word(w) => list_hint(w),
                _ => Hint::None,
            };
        }
    }

    /// Write one item.
    pub fn item(&mut self, i: &Item, level: usize, hint: Hint) {
        match i {
            Item::Word(w) => self.out.extend_from_slice(w.as_bytes()),
            Item::Str(s) => quote(&mut self.out, s),
            Item::Label(x) => fmt_label(&mut self.out, *x),
            Item::Scalar(x) => fmt_scalar(&mut self.out, *x),
            Item::Punct(c) => {
                let mut b = [0u8; 4];
                self.out.extend_from_slice(c.encode_utf8(&mut b).as_bytes());
            }
            Item::Verbatim(v) => {
                self.out.extend_from_slice(b"#{");
                self.out.extend_from_slice(v.as_bytes());
                self.out.extend_from_slice(b"#}");
            }
            Item::Sqr(v) => {
                self.out.push(b'[');
                self.items(v, level);
                self.out.push(b']');
            }
            Item::Dict(d) => {
                // `name { ... }` pairs in lists: the brace goes on the next line
                if self.out.last() == Some(&b'\n') {
                    self.out.pop();
                }
                self.out.push(b'\n');
                self.indent(level);
                self.out.extend_from_slice(b"{\n");
                self.dict_entries(d, level + 1);
                self.indent(level);
                self.out.push(b'}');
            }
            Item::Paren(l) => self.list(l, level, hint, false),
            Item::List(l) => self.list(l, level, hint, true),
        }
    }

    fn binary_ok(&self, l: &List, hint: Hint) -> bool {
        self.format == Format::Binary
            && match l {
                List::Labels(_) => matches!(hint, Hint::Label | Hint::Scalar | Hint::Bool),
                List::Scalars(_) | List::Tuples { .. } => {
                    matches!(hint, Hint::Scalar | Hint::Tuple(_))
                }
                List::Uniform { value, .. } => match hint {
                    Hint::Label | Hint::Scalar | Hint::Bool => {
                        matches!(value.as_ref(), Item::Label(_) | Item::Scalar(_))
                    }
                    Hint::Tuple(w) => uniform_tuple(value).is_some_and(|t| t.len() == w),
                    _ => false,
                },
                // faceList, labelListList: each sub-list `m(<m labels>)` in binary
                List::LabelLists { .. } => hint == Hint::LabelLists,
                _ => false,
            }
    }

    /// Write a list; `sized` adds the element count in front.
    pub fn list(&mut self, l: &List, level: usize, hint: Hint, sized: bool) {
        let n = l.element_count();
        if sized && self.binary_ok(l, hint) {
            match l {
                List::Uniform { len, value } => {
                    fmt_label(&mut self.out, *len as i64);
                    self.out.push(b'{');
                    match (hint, value.as_ref()) {
                        (Hint::Tuple(_), v) => {
                            for x in uniform_tuple(v).unwrap_or_default() {
                                self.out.extend_from_slice(&x.to_le_bytes());
                            }
                        }
                        (Hint::Label, Item::Label(x)) => {
                            self.out.extend_from_slice(&(*x as i32).to_le_bytes())
                        }
                        (Hint::Label, v) => self
                            .out
                            .extend_from_slice(&(v.as_f64().unwrap_or(0.0) as i32).to_le_bytes()),
                        (Hint::Bool, v) => self.out.push((v.as_f64().unwrap_or(0.0) != 0.0) as u8),
                        (_, v) => self
                            .out
                            .extend_from_slice(&v.as_f64().unwrap_or(0.0).to_le_bytes()),
                    }
                    self.out.push(b'}');
                    return;
                }
                List::LabelLists { offsets, data } => {
                    self.out.push(b'\n');
                    fmt_label(&mut self.out, n as i64);
                    self.out.extend_from_slice(b"\n(\n");
                    for w in offsets.windows(2) {
                        let s = &data[w[0]..w[1]];
                        fmt_label(&mut self.out, s.len() as i64);
                        self.out.push(b'(');
                        for &x in s {
                            self.out.extend_from_slice(&(x as i32).to_le_bytes());
                        }
                        self.out.extend_from_slice(b")\n");
                    }
                    self.out.push(b')');
                    return;
                }
                _ => {
                    self.out.push(b'\n');
                    fmt_label(&mut self.out, n as i64);
                    self.out.push(b'\n');
                    self.out.push(b'(');
                    match l {
                        List::Labels(v) if hint == Hint::Bool => {
                            for &x in v {
                                self.out.push((x != 0) as u8);
                            }
                        }
                        List::Labels(v) if hint == Hint::Scalar => {
                            for &x in v {
                                self.out.extend_from_slice(&(x as f64).to_le_bytes());
                            }
                        }
                        List::Labels(v) => {
                            for &x in v {
                                self.out.extend_from_slice(&(x as i32).to_le_bytes());
                            }
                        }
                        List::Scalars(v) | List::Tuples { data: v, .. } => {
                            for &x in v {
                                self.out.extend_from_slice(&x.to_le_bytes());
                            }
                        }
                        _ => {}
                    }
                    self.out.push(b')');
                    return;
                }
            }
        }
        let simple = match l {
            List::Items(v) => v.iter().all(|i| {
                matches!(
                    i,
                    Item::Word(_)
                        | Item::Str(_)
                        | Item::Label(_)
                        | Item::Scalar(_)
                        | Item::Punct(_)
                )
            }),
            List::Labels(_) | List::Scalars(_) => true,
            _ => false,
        };
        let short = n <= SHORT_LIST && simple;
        if let List::Uniform { len, value } = l {
            fmt_label(&mut self.out, *len as i64);
            self.out.push(b'{');
            self.item(value, level, Hint::None);
            self.out.push(b'}');
            return;
        }
        if sized {
            if !short {
                self.out.push(b'\n');
            }
            fmt_label(&mut self.out, n as i64);
            if !short {
                self.out.push(b'\n');
            }
        }
        self.out.push(b'(');
        let sep = if short { b' ' } else { b'\n' };
        if !short {
            self.out.push(b'\n');
        }
        match l {
            List::Items(v) => {
                for (k, i) in v.iter().enumerate() {
                    if short && k > 0 {
                        self.out.push(b' ');
                    }
                    // as the reader types it: after `List<T>`, or a face of a face list
                    let h = match (k.checked_sub(1).map(|j| &v[j]), hint) {
                        (Some(Item::Word(w)), _) => list_hint(w),
                        (_, Hint::LabelLists) => Hint::Label,
                        _ => Hint::None,
                    };
                    self.item(i, level, h);
                    if !short {
                        self.out.push(b'\n');
                    }
                }
            }
            List::Labels(v) => {
                for (k, &x) in v.iter().enumerate() {
                    if short && k > 0 {
                        self.out.push(b' ');
                    }
                    fmt_label(&mut self.out, x);
                    if !short {
                        self.out.push(sep);
                    }
                }
            }
            List::Scalars(v) => {
                for (k, &x) in v.iter().enumerate() {
                    if short && k > 0 {
                        self.out.push(b' ');
                    }
                    fmt_scalar(&mut self.out, x);
                    if !short {
                        self.out.push(sep);
                    }
                }
            }
            List::Tuples { width, data } => {
                for t in data.chunks(*width) {
                    self.out.push(b'(');
                    for (k, &x) in t.iter().enumerate() {
                        if k > 0 {
                            self.out.push(b' ');
                        }
                        fmt_scalar(&mut self.out, x);
                    }
                    self.out.extend_from_slice(b")\n");
                }
            }
            List::LabelLists { offsets, data } => {
                for w in offsets.windows(2) {
                    let s = &data[w[0]..w[1]];
                    fmt_label(&mut self.out, s.len() as i64);
                    self.out.push(b'(');
                    for (k, &x) in s.iter().enumerate() {
                        if k > 0 {
                            self.out.push(b' ');
                        }
                        fmt_label(&mut self.out, x);
                    }
                    self.out.extend_from_slice(b")\n");
                }
            }
            List::Uniform { .. } => unreachable!(),
        }
        self.out.push(b')');
    }

    /// Write bare body items (polyMesh list files), each followed by a newline.
    pub fn body(&mut self, body: &[Item], hint: Hint) {
        for i in body {
            self.item(i, 0, hint);
            self.out.push(b'\n');
        }
    }

    /// Finish with OpenFOAM's closing rule.
    pub fn finish(mut self) -> Vec<u8> {
        self.out.extend_from_slice(END.as_bytes());
        self.out
    }
}

/// Serialise a whole file.
pub fn file_bytes(header: &Header, dict: &Dict, body: &[Item]) -> Vec<u8> {
    let mut w = Writer::new(header.format);
    w.header(header);
    w.dict_entries(dict, 0);
    if !body.is_empty() {
        w.out.push(b'\n');
        w.body(body, Hint::from_class(&header.class));
    }
    w.finish()
}

/// Write bytes to `path` atomically: a temporary file in the same directory, then rename.
/// With `gzip`, compress and append `.gz` to the name.
pub fn write_atomic(path: &Path, bytes: &[u8], gzip: bool) -> Result<(), FoamError> {
    let io = |e: std::io::Error| FoamError::Io {
        file: path.display().to_string(),
        source: e,
    };
    let target = if gzip {
        let mut s = path.as_os_str().to_os_string();
        s.push(".gz");
        std::path::PathBuf::from(s)
    } else {
        path.to_path_buf()
    };
    if let Some(dir) = target.parent() {
        if !dir.as_os_str().is_empty() {
            std::fs::create_dir_all(dir).map_err(io)?;
        }
    }
    let tmp = target.with_file_name(format!(
        ".{}.tmp{}",
        target
            .file_name()
            .and_then(|f| f.to_str())
            .unwrap_or("file"),
        std::process::id()
    ));
    {
        let f = std::fs::File::create(&tmp).map_err(io)?;
        let mut bw = std::io::BufWriter::new(f);
        if gzip {
            let mut gz = flate2::write::GzEncoder::new(bw, flate2::Compression::fast());
            gz.write_all(bytes).map_err(io)?;
            bw = gz.finish().map_err(io)?;
        } else {
            bw.write_all(bytes).map_err(io)?;
        }
        bw.flush().map_err(io)?;
    }
    std::fs::rename(&tmp, &target).map_err(io)?;
    // a stale file of the other compression would shadow or confuse readers
    let other = if gzip {
        path.to_path_buf()
    } else {
        let mut s = path.as_os_str().to_os_string();
        s.push(".gz");
        std::path::PathBuf::from(s)
    };
    if other.exists() {
        let _ = std::fs::remove_file(other);
    }
    Ok(())
}

/// Write a whole file atomically.
pub fn write_file(
    path: &Path,
    header: &Header,
    dict: &Dict,
    body: &[Item],
) -> Result<(), FoamError> {
    write_atomic(path, &file_bytes(header, dict, body), false)
}
