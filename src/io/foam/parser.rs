//! Parser of OpenFOAM files (dictionaries, lists, ASCII and binary) into the model of
//! [`super::value`].
//!
//! Directives and macros are expanded while reading, as OpenFOAM does: `$var`, `${var}`,
//! `$:a.b` (from the top), `$..a` (parent scope), `#include`, `#sinclude`/`#includeIfPresent`,
//! `#includeEtc`, `#includeFunc` (kept as an entry, not resolved), `#remove`, `#inputMode`,
//! `#default`/`#overwrite`/`#merge`/`#protect`. Directives that run code (`#calc`,
//! `#codeStream`, `#eval`) are refused. Binary lists (`format binary`) are read when the element
//! type is known from a preceding `List<T>` word or from the file's class.

use super::error::FoamError;
use super::lexer::{self, Tok};
use super::value::{Dict, Entry, EntryValue, Item, List};
use rayon::prelude::*;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// Element type of a list, used to read binary lists and to type ASCII ones.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Hint {
    /// Unknown: parse generically.
    None,
    /// Integers (`label`).
    Label,
    /// `bool` (one byte each in binary).
    Bool,
    /// Floating-point numbers (`scalar`).
    Scalar,
    /// Tuples of scalars (vector 3, symmTensor 6, tensor 9, sphericalTensor 1).
    Tuple(usize),
    /// A list of label lists (faceList, cellList, labelListList).
    LabelLists,
}

impl Hint {
    /// The hint for `List<T>` / a field class element name.
    pub fn from_type_name(t: &str) -> Hint {
        match t {
            "label" | "int" | "int32" | "int64" => Hint::Label,
            "bool" => Hint::Bool,
            "scalar" | "double" | "float" => Hint::Scalar,
            "vector" | "point" => Hint::Tuple(3),
            "symmTensor" => Hint::Tuple(6),
            "tensor" => Hint::Tuple(9),
            "sphericalTensor" => Hint::Tuple(1),
            "vector2D" => Hint::Tuple(2),
            "face" | "labelList" | "cell" => Hint::LabelLists,
            _ => Hint::None,
        }
    }
    /// The hint for the body of a file of class `class`.
    pub fn from_class(class: &str) -> Hint {
        match class {
            "labelList" | "faceCompactList" | "cellCompactList" => Hint::Label,
            "scalarField" | "scalarList" => Hint::Scalar,
            "vectorField" | "pointField" | "vectorList" => Hint::Tuple(3),
            "faceList" | "cellList" | "labelListList" => Hint::LabelLists,
            "symmTensorField" => Hint::Tuple(6),
            "tensorField" => Hint::Tuple(9),
            _ => Hint::None,
        }
    }
}

/// How a repeated keyword is treated (`#inputMode`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum InputMode {
    /// Merge sub-dictionaries, overwrite other entries (OpenFOAM's default).
    Merge,
    /// Replace the earlier entry.
    Overwrite,
    /// Keep the earlier entry.
    Protect,
    /// Keep the earlier entry and note it.
    Warn,
    /// A repeated keyword is an error.
    Error,
}

/// Options for reading a file.
#[derive(Debug, Clone, Default)]
pub struct ParseOptions {
    /// Directories searched by `#includeEtc` (default: `$FOAM_ETC`, `$WM_PROJECT_DIR/etc`,
    /// `/usr/share/openfoam/etc`).
    pub etc_dirs: Option<Vec<PathBuf>>,
    /// Case directory for `$FOAM_CASE` and `<case>` (default: found from the file path).
    pub case_dir: Option<PathBuf>,
    /// Variables consulted after the dictionary and before the environment
    /// (e.g. `FOAM_EXECUTABLE`).
    pub vars: std::collections::HashMap<String, String>,
}

impl ParseOptions {
    fn etc_dirs(&self) -> Vec<PathBuf> {
        if let Some(d) = &self.etc_dirs {
            return d.clone();
        }
        let mut v = vec![];
        if let Ok(e) = std::env::var("FOAM_ETC") {
            v.push(PathBuf::from(e));
        }
        if let Ok(e) = std::env::var("WM_PROJECT_DIR") {
            v.push(PathBuf::from(e).join("etc"));
        }
        v.push(PathBuf::from("/usr/share/openfoam/etc"));
        v
    }
}

/// Directives this parser understands (for error messages).
pub const DIRECTIVES: &[&str] = &[
    "include",
    "includeIfPresent",
    "sinclude",
    "includeEtc",
    "sincludeEtc",
    "includeFunc",
    "remove",
    "inputMode",
    "default",
    "overwrite",
    "merge",
    "protect",
    "warn",
    "eval",
];
/// Directives refused because they run code.
pub const REFUSED: &[&str] = &["calc", "codeStream"];

const MAX_INCLUDE_DEPTH: usize = 32;
/// Deepest nesting of lists, dictionaries and `[...]` together, across `#include`s. Each
/// level costs up to ~10 kB of stack in a debug build, so this keeps the parser inside a
/// 2 MB thread stack (test threads, rayon workers) with room to spare; real case files nest
/// less than ten levels.
const MAX_NESTING: usize = 64;
/// Deepest nesting of `${...}` inside variable names.
const MAX_VAR_NESTING: usize = 16;

/// A parsed file: top-level dictionary (including `FoamFile`) and the bare body items that
/// follow the dictionary entries in list files (points, faces, owner, ...).
#[derive(Debug, Clone, Default)]
pub struct Parsed {
    /// Top-level entries.
    pub dict: Dict,
    /// Items after the entries (the list of a polyMesh file), in order.
    pub body: Vec<Item>,
}

/// The parser of one file's bytes.
pub struct Parser<'a> {
    src: &'a [u8],
    pos: usize,
    file: Arc<PathBuf>,
    opts: &'a ParseOptions,
    binary: bool,
    label_bytes: usize,
    scalar_bytes: usize,
    body_hint: Hint,
    mode: InputMode,
    include_depth: usize,
    nesting: usize,
    line_cache: (usize, usize),
    case_dir: Option<PathBuf>,
    /// Keywords of the dictionaries under construction (scopes[1..]).
    keys: Vec<String>,
}

type Scopes = Vec<Dict>;

impl<'a> Parser<'a> {
    /// A parser of `src`, read from `file`.
    pub fn new(src: &'a [u8], file: &Path, opts: &'a ParseOptions) -> Self {
        Parser {
            src,
            pos: 0,
            file: Arc::new(file.to_path_buf()),
            opts,
            binary: false,
            label_bytes: 4,
            scalar_bytes: 8,
            body_hint: Hint::None,
            mode: InputMode::Merge,
            include_depth: 0,
            nesting: 0,
            line_cache: (0, 1),
            case_dir: None,
            keys: Vec::new(),
        }
    }

    fn line_col(&mut self, pos: usize) -> (usize, usize) {
        let pos = pos.min(self.src.len());
        let (mut p, mut line) = if pos >= self.line_cache.0 {
            self.line_cache
        } else {
            (0, 1)
        };
        line += self.src[p..pos].iter().filter(|&&c| c == b'\n').count();
        p = pos;
        self.line_cache = (p, line);
        let col = pos
            - self.src[..pos]
                .iter()
                .rposition(|&c| c == b'\n')
                .map_or(0, |x| x + 1)
            + 1;
        (line, col)
    }

    fn err_at(&mut self, pos: usize, msg: impl Into<String>) -> FoamError {
        let (line, col) = self.line_col(pos);
        FoamError::Syntax {
            file: self.file.display().to_string(),
            line,
            col,
            msg: msg.into(),
        }
    }

    fn err(&mut self, msg: impl Into<String>) -> FoamError {
        self.err_at(self.pos, msg)
    }

    fn rest(&self) -> &'a [u8] {
        &self.src[self.pos..]
    }

    /// Skip white space and comments. The common case (blanks, no comment) is a tight byte
    /// loop; a `/` hands over to the nom rules of [`lexer::skip_ws`], which consume the same
    /// blanks (`multispace1`: space, tab, CR, LF) so the result is the same.
    #[inline]
    fn skip_ws(&mut self) -> Result<(), FoamError> {
        let s = self.src;
        let mut p = self.pos;
        while p < s.len() && matches!(s[p], b' ' | b'\n' | b'\t' | b'\r') {
            p += 1;
        }
        self.pos = p;
        if p < s.len() && s[p] == b'/' {
            return self.skip_ws_comments();
        }
        Ok(())
    }

    #[cold]
    #[inline(never)]
    fn skip_ws_comments(&mut self) -> Result<(), FoamError> {
        let r = self.rest();
        let (r2, _) = lexer::skip_ws(r).unwrap_or((r, ()));
        self.pos += r.len() - r2.len();
        if r2.starts_with(b"/*") {
            return Err(self.err("unterminated comment '/*' (no matching '*/')"));
        }
        Ok(())
    }

    fn peek_byte(&mut self) -> Result<Option<u8>, FoamError> {
        self.skip_ws()?;
        Ok(self.rest().first().copied())
    }

    fn next_tok(&mut self) -> Result<Option<Tok<'a>>, FoamError> {
        self.skip_ws()?;
        let r = self.rest();
        if r.is_empty() {
            return Ok(None);
        }
        match lexer::token(r) {
            Ok((r2, t)) => {
                self.pos += r.len() - r2.len();
                Ok(Some(t))
            }
            Err(m) => Err(self.err(m)),
        }
    }

    /// Parse the whole input as a top-level file.
    pub fn parse_file(&mut self) -> Result<Parsed, FoamError> {
        let mut scopes: Scopes = vec![Dict {
            file: Some(self.file.clone()),
            ..Default::default()
        }];
        let mut body = Vec::new();
        self.parse_entries(&mut scopes, None, Some(&mut body))?;
        let mut dict = scopes.pop().unwrap_or_default();
        dict.file = Some(self.file.clone());
        Ok(Parsed { dict, body })
    }

    fn configure_from_header(&mut self, h: &Dict) -> Result<(), FoamError> {
        if let Some(f) = h.word("format") {
            self.binary = f == "binary";
        }
        if let Some(arch) = h.word("arch") {
            for part in arch.split(';') {
                if let Some(v) = part.strip_prefix("label=") {
                    self.label_bytes = match v {
                        "32" => 4,
                        "64" => 8,
                        _ => {
                            return Err(FoamError::content(
                                h.location("arch"),
                                format!("unsupported label size '{v}' in arch \"{arch}\" (valid: label=32, label=64)"),
                            ))
                        }
                    };
                }
                if let Some(v) = part.strip_prefix("scalar=") {
                    self.scalar_bytes = match v {
                        "32" => 4,
                        "64" => 8,
                        _ => {
                            return Err(FoamError::content(
                                h.location("arch"),
                                format!("unsupported scalar size '{v}' in arch \"{arch}\" (valid: scalar=32, scalar=64)"),
                            ))
                        }
                    };
                }
                if part == "MSB" {
                    return Err(FoamError::content(
                        h.location("arch"),
                        format!("big-endian (MSB) binary files are not supported (arch \"{arch}\"); convert the case to ascii with foamFormatConvert"),
                    ));
                }
            }
        }
        if let Some(c) = h.word("class") {
            self.body_hint = Hint::from_class(&c);
        }
        Ok(())
    }

    /// Parse entries into `scopes.last()` until `}` (when `closing` is set) or end of input.
    fn parse_entries(
        &mut self,
        scopes: &mut Scopes,
        closing: Option<usize>,
        mut body: Option<&mut Vec<Item>>,
    ) -> Result<(), FoamError> {
        loop {
            let c = match self.peek_byte()? {
                None => {
                    if let Some(open) = closing {
                        return Err(self.err_at(
                            open,
                            "dictionary opened here is not closed: expected '}' before end of file",
                        ));
                    }
                    return Ok(());
                }
                Some(c) => c,
            };
            if c == b'}' {
                if closing.is_some() {
                    self.pos += 1;
                    return Ok(());
                }
                return Err(self.err("unexpected '}' (no dictionary is open)"));
            }
            if c == b';' {
                self.pos += 1;
                continue;
            }
            if c == b')' {
                if let Some(open) = closing {
                    let open_line = self.line_col(open).0;
                    return Err(self.err(format!(
                        "found ')' inside the dictionary opened at line {open_line}: a '}}' is missing"
                    )));
                }
            }
            let start = self.pos;
            // Bare list bodies of polyMesh files: a count or a '(' at top level.
            let negative_count =
                c == b'-' && self.rest().get(1).is_some_and(|d| d.is_ascii_digit());
            if closing.is_none() && (c == b'(' || c.is_ascii_digit() || negative_count) {
                if let Some(b) = body.as_mut() {
                    while self.peek_byte()?.is_some() {
                        let hint = self.body_hint;
                        let at = self.pos;
                        if let Some(items) = self.parse_item(scopes, hint)? {
                            // `N (...)` whose count does not match is a wrong count here, not a
                            // number followed by a list (that is only for values, `arc 0 5 (...)`)
                            if let [Item::Label(n), Item::Paren(l)] = items.as_slice() {
                                return Err(self.err_at(
                                    at,
                                    format!(
                                        "list declares {n} elements but contains {}",
                                        element_count(l)
                                    ),
                                ));
                            }
                            b.extend(items);
                        }
                    }
                    return Ok(());
                }
            }
            let tok = self
                .next_tok()?
                .ok_or_else(|| self.err("unexpected end of file"))?;
            let line = self.line_col(start).0;
            match tok {
                Tok::Directive(d) => self.directive(d, scopes, start)?,
                Tok::Var(v) => {
                    let name = self.expand_name(scopes, v, start)?;
                    // OpenFOAM ignores an undefined variable at keyword position.
                    let val = lookup_scoped(scopes, &self.keys, &name)
                        .unwrap_or(EntryValue::Dict(Dict::default()));
                    match val {
                        EntryValue::Dict(d) => {
                            for e in d.entries {
                                self.insert(scopes, e, self.mode)?;
                            }
                        }
                        EntryValue::Stream(_) => {
                            return Err(self.err_at(
                                start,
                                format!(
                                    "'${v}' at keyword position must name a dictionary, but it is a value"
                                ),
                            ))
                        }
                    }
                    if self.peek_byte()? == Some(b';') {
                        self.pos += 1;
                    }
                }
                Tok::Word(k) => {
                    let e = self.parse_entry_value(scopes, k.to_string(), false, line)?;
                    if closing.is_none() && e.key == "FoamFile" && scopes.len() == 1 {
                        if let EntryValue::Dict(h) = &e.value {
                            self.configure_from_header(h)?;
                        }
                    }
                    self.insert(scopes, e, self.mode)?;
                }
                Tok::Str(k) => {
                    let e = self.parse_entry_value(scopes, k, true, line)?;
                    self.insert(scopes, e, self.mode)?;
                }
                other => {
                    return Err(self.err_at(
                        start,
                        format!("expected a keyword, found {}", describe(&other)),
                    ))
                }
            }
        }
    }

    fn parse_entry_value(
        &mut self,
        scopes: &mut Scopes,
        key: String,
        pattern: bool,
        line: usize,
    ) -> Result<Entry, FoamError> {
        if pattern && !super::pattern::is_valid(&key) {
            // OpenFOAM accepts any quoted keyword; an invalid regex then matches literally.
        }
        match self.peek_byte()? {
            Some(b'{') => {
                let open = self.pos;
                self.pos += 1;
                self.keys.push(key.clone());
                let d = self.parse_sub_dict(scopes, open);
                self.keys.pop();
                let d = d?;
                Ok(Entry {
                    key,
                    pattern,
                    value: EntryValue::Dict(d),
                    line,
                })
            }
            None => {
                let key = short(&key);
                Err(self.err(format!(
                    "keyword '{key}' is not followed by a value: expected a value and ';' or '{{'"
                )))
            }
            _ => {
                let items = self.parse_stream(scopes, &key)?;
                Ok(Entry {
                    key,
                    pattern,
                    value: EntryValue::Stream(items),
                    line,
                })
            }
        }
    }

    fn parse_sub_dict(&mut self, scopes: &mut Scopes, open: usize) -> Result<Dict, FoamError> {
        self.nesting += 1;
        if self.nesting > MAX_NESTING {
            return Err(self.err_at(open, format!("dictionary nested too deeply (more than {MAX_NESTING} levels of lists, dictionaries and '[')")));
        }
        let line = self.line_col(open).0;
        scopes.push(Dict {
            file: Some(self.file.clone()),
            line,
            ..Default::default()
        });
        let saved = self.mode;
        let r = self.parse_entries(scopes, Some(open), None);
        self.mode = saved;
        let d = scopes.pop().unwrap_or_default();
        self.nesting -= 1;
        r.map(|_| d)
    }

    /// Items up to and including ';'.
    fn parse_stream(&mut self, scopes: &mut Scopes, key: &str) -> Result<Vec<Item>, FoamError> {
        let mut items: Vec<Item> = Vec::new();
        // end of the last item: where the missing ';' belongs
        let mut last_end = self.pos;
        loop {
            match self.peek_byte()? {
                None => {
                    let key = short(key);
                    return Err(self.err_at(
                        last_end,
                        format!("entry '{key}' is not terminated: expected ';' before end of file"),
                    ));
                }
                Some(b';') => {
                    self.pos += 1;
                    return Ok(items);
                }
                Some(b'}') => {
                    let key = short(key);
                    return Err(self.err_at(
                        last_end,
                        format!("entry '{key}' is not terminated: expected ';' before '}}'"),
                    ));
                }
                _ => {
                    let hint = match items.last() {
                        Some(Item::Word(w)) => list_hint(w),
                        _ => Hint::None,
                    };
                    if let Some(v) = self.parse_item(scopes, hint)? {
                        items.extend(v);
                    }
                    last_end = self.pos;
                }
            }
        }
    }

    /// One item (a macro may expand to several; a directive to none).
    fn parse_item(
        &mut self,
        scopes: &mut Scopes,
        hint: Hint,
    ) -> Result<Option<Vec<Item>>, FoamError> {
        let start = self.pos;
        let c = self
            .peek_byte()?
            .ok_or_else(|| self.err("unexpected end of file"))?;
        match c {
            b'(' => {
                self.pos += 1;
                let l = self.parse_list_body(scopes, None, hint, start)?;
                return Ok(Some(vec![Item::Paren(l)]));
            }
            b'[' => {
                self.pos += 1;
                self.nesting += 1;
                if self.nesting > MAX_NESTING {
                    return Err(self.err_at(start, format!("'[' nested too deeply (more than {MAX_NESTING} levels of lists, dictionaries and '[')")));
                }
                let mut v = Vec::new();
                loop {
                    match self.peek_byte()? {
                        None => return Err(self.err_at(start, "'[' is not closed by ']'")),
                        Some(b']') => {
                            self.pos += 1;
                            break;
                        }
                        Some(b';') | Some(b'}') => {
                            return Err(self.err_at(start, "'[' is not closed by ']'"))
                        }
                        _ => {
                            if let Some(x) = self.parse_item(scopes, Hint::None)? {
                                v.extend(x);
                            }
                        }
                    }
                }
                self.nesting -= 1;
                return Ok(Some(vec![Item::Sqr(v)]));
            }
            b'{' => {
                self.pos += 1;
                self.keys.push(String::new());
                let d = self.parse_sub_dict(scopes, start);
                self.keys.pop();
                return Ok(Some(vec![Item::Dict(d?)]));
            }
            b')' => return Err(self.err("unexpected ')' (no list is open)")),
            b']' => return Err(self.err("unexpected ']'")),
            _ => {}
        }
        let tok = self
            .next_tok()?
            .ok_or_else(|| self.err("unexpected end of file"))?;
        Ok(Some(match tok {
            Tok::Label(n) => {
                // A sized list `N(...)` or `N{...}`?
                let save = self.pos;
                self.skip_ws()?;
                match self.rest().first() {
                    Some(b'(') if hint != Hint::None => {
                        let open = self.pos;
                        self.pos += 1;
                        let len = self.check_count(n, start)?;
                        vec![Item::List(self.parse_list_body(
                            scopes,
                            Some(len),
                            hint,
                            open,
                        )?)]
                    }
                    Some(b'(') => {
                        // Untyped context: `N(...)` is a sized list when the count matches,
                        // otherwise a number followed by a list (`arc 0 5 (x y z)`).
                        let open = self.pos;
                        self.pos += 1;
                        let list = self.parse_list_body(scopes, None, hint, open)?;
                        if n >= 0 && element_count(&list) == n as usize {
                            vec![Item::List(list)]
                        } else {
                            vec![Item::Label(n), Item::Paren(list)]
                        }
                    }
                    Some(b'{') => {
                        let open = self.pos;
                        self.pos += 1;
                        if n < 0 {
                            return Err(self.err_at(start, format!("negative list size {n}")));
                        }
                        vec![Item::List(
                            self.parse_uniform(scopes, n as usize, hint, open)?,
                        )]
                    }
                    _ => {
                        self.pos = save;
                        vec![Item::Label(n)]
                    }
                }
            }
            Tok::Scalar(x) => vec![Item::Scalar(x)],
            Tok::Word(w) => vec![Item::Word(w.to_string())],
            Tok::Str(s) => vec![Item::Str(s)],
            Tok::Punct(p) => vec![Item::Punct(p as char)],
            Tok::Verbatim(v) => vec![Item::Verbatim(v.to_string())],
            Tok::Var(v) => match self.lookup(scopes, v, start)? {
                EntryValue::Stream(s) => s,
                EntryValue::Dict(d) => vec![Item::Dict(d)],
            },
            Tok::Directive("eval") => vec![self.eval_directive(scopes, start)?],
            Tok::Directive(d) => {
                if REFUSED.contains(&d) {
                    return Err(self.refused(d, start));
                }
                return Err(self.err_at(
                    start,
                    format!(
                        "directive '#{d}' is not allowed inside a value (directives: {})",
                        DIRECTIVES
                            .iter()
                            .map(|x| format!("#{x}"))
                            .collect::<Vec<_>>()
                            .join(", ")
                    ),
                ));
            }
        }))
    }

    /// `#eval{ expr }` or `#eval "expr"`: a scalar expression (see [`super::eval`]).
    fn eval_directive(&mut self, scopes: &Scopes, start: usize) -> Result<Item, FoamError> {
        let text: String = match self.peek_byte()? {
            Some(b'{') => {
                let r = self.rest();
                let mut depth = 0usize;
                let mut end = None;
                for (k, &c) in r.iter().enumerate() {
                    if c == b'{' {
                        depth += 1;
                    } else if c == b'}' {
                        depth -= 1;
                        if depth == 0 {
                            end = Some(k);
                            break;
                        }
                    }
                }
                let end = end.ok_or_else(|| self.err_at(start, "#eval{ is not closed by '}'"))?;
                let t = String::from_utf8_lossy(&r[1..end]).into_owned();
                self.pos += end + 1;
                t
            }
            Some(b'"') | Some(b'#') => match self.next_tok()? {
                Some(Tok::Str(s)) => s,
                Some(Tok::Verbatim(v)) => v.to_string(),
                _ => return Err(self.err_at(start, "#eval expects {expression} or \"expression\"")),
            },
            _ => return Err(self.err_at(start, "#eval expects {expression} or \"expression\"")),
        };
        // substitute $var / ${var}
        let mut out = String::new();
        let mut rest = text.as_str();
        while let Some(i) = rest.find('$') {
            out.push_str(&rest[..i]);
            let after = &rest[i + 1..];
            let (name, tail) = if let Some(b) = after.strip_prefix('{') {
                let e = b.find('}').unwrap_or(b.len());
                (&b[..e], b.get(e + 1..).unwrap_or(""))
            } else {
                let e = after
                    .find(|c: char| {
                        !(c.is_ascii_alphanumeric() || matches!(c, '_' | '.' | ':' | '/'))
                    })
                    .unwrap_or(after.len());
                (&after[..e], &after[e..])
            };
            let v = match lookup_scoped(scopes, &self.keys, name) {
                Some(EntryValue::Stream(items)) if items.len() == 1 => items[0].as_f64(),
                _ => None,
            };
            let v = v.ok_or_else(|| {
                self.err_at(
                    start,
                    format!("#eval: '${name}' is undefined or not a single number"),
                )
            })?;
            out.push_str(&format!("({v:e})"));
            rest = tail;
        }
        out.push_str(rest);
        super::eval::eval_scalar(&out)
            .map(Item::Scalar)
            .map_err(|m| self.err_at(start, format!("#eval: {m}")))
    }

    fn refused(&mut self, d: &str, start: usize) -> FoamError {
        let (line, col) = self.line_col(start);
        FoamError::Refused {
            file: self.file.display().to_string(),
            line,
            col,
            directive: d.to_string(),
        }
    }

    fn check_count(&mut self, n: i64, start: usize) -> Result<usize, FoamError> {
        if n < 0 {
            return Err(self.err_at(start, format!("negative list size {n}")));
        }
        // Every element takes at least one byte of input (ASCII: a digit; binary: a byte).
        let remaining = self.src.len() - self.pos;
        if n as u128 > remaining as u128 {
            return Err(self.err_at(
                start,
                format!(
                    "list size {n} is larger than the rest of the file ({remaining} bytes): truncated file or wrong count"
                ),
            ));
        }
        Ok(n as usize)
    }

    fn parse_uniform(
        &mut self,
        scopes: &mut Scopes,
        len: usize,
        hint: Hint,
        open: usize,
    ) -> Result<List, FoamError> {
        let value = if self.binary && self.elem_bytes(hint).is_some() {
            let l = self.read_binary(1, hint, open)?;
            match l {
                List::Labels(v) => Item::Label(v[0]),
                List::Scalars(v) => Item::Scalar(v[0]),
                List::Tuples { data, .. } => Item::Paren(List::Scalars(data)),
                _ => return Err(self.err_at(open, "bad uniform list")),
            }
        } else {
            self.parse_item(scopes, Hint::None)?
                .and_then(|mut v| if v.len() == 1 { v.pop() } else { None })
                .ok_or_else(|| {
                    self.err_at(open, "expected one value inside '{...}' of a uniform list")
                })?
        };
        if self.peek_byte()? != Some(b'}') {
            return Err(self.err_at(open, "uniform list 'N{value}' is not closed by '}'"));
        }
        self.pos += 1;
        Ok(List::Uniform {
            len,
            value: Box::new(value),
        })
    }

    fn elem_bytes(&self, hint: Hint) -> Option<usize> {
        match hint {
            Hint::Label => Some(self.label_bytes),
            Hint::Bool => Some(1),
            Hint::Scalar => Some(self.scalar_bytes),
            Hint::Tuple(w) => Some(w * self.scalar_bytes),
            _ => None,
        }
    }

    /// Read `n` binary elements at the current position and the closing delimiter.
    fn read_binary(&mut self, n: usize, hint: Hint, open: usize) -> Result<List, FoamError> {
        let eb = self.elem_bytes(hint).unwrap_or(1);
        let nbytes = n.saturating_mul(eb);
        if nbytes > self.src.len() - self.pos {
            return Err(self.err_at(
                open,
                format!(
                    "binary list of {n} elements of {eb} bytes needs {} bytes but only {} remain: truncated file, wrong count or wrong element size (header arch: label={}, scalar={} bits)",
                    n as u128 * eb as u128,
                    self.src.len() - self.pos,
                    self.label_bytes * 8,
                    self.scalar_bytes * 8
                ),
            ));
        }
        let b = &self.src[self.pos..self.pos + nbytes];
        self.pos += nbytes;
        let lb = self.label_bytes;
        let sb = self.scalar_bytes;
        let rd_label = |c: &[u8]| -> i64 {
            if lb == 4 {
                i32::from_le_bytes([c[0], c[1], c[2], c[3]]) as i64
            } else {
                i64::from_le_bytes([c[0], c[1], c[2], c[3], c[4], c[5], c[6], c[7]])
            }
        };
        let rd_scalar = |c: &[u8]| -> f64 {
            if sb == 8 {
                f64::from_le_bytes([c[0], c[1], c[2], c[3], c[4], c[5], c[6], c[7]])
            } else {
                f32::from_le_bytes([c[0], c[1], c[2], c[3]]) as f64
            }
        };
        // long lists are converted in parallel (same values, in order)
        let par = |w: usize| nbytes >= 1 << 20 && rayon::current_num_threads() > 1 && w > 0;
        let labels = |w: usize| -> Vec<i64> {
            if par(w) {
                b.par_chunks_exact(w).map(rd_label).collect()
            } else {
                b.chunks_exact(w).map(rd_label).collect()
            }
        };
        let scalars = |w: usize| -> Vec<f64> {
            if par(w) {
                b.par_chunks_exact(w).map(rd_scalar).collect()
            } else {
                b.chunks_exact(w).map(rd_scalar).collect()
            }
        };
        Ok(match hint {
            Hint::Label => List::Labels(labels(lb)),
            Hint::Bool => List::Labels(b.iter().map(|&x| x as i64).collect()),
            Hint::Scalar => List::Scalars(scalars(sb)),
            Hint::Tuple(w) => List::Tuples {
                width: w,
                data: scalars(sb),
            },
            _ => unreachable!("read_binary called without element size"),
        })
    }

    /// The contents of a list after its '(' up to and including ')'.
    fn parse_list_body(
        &mut self,
        scopes: &mut Scopes,
        len: Option<usize>,
        hint: Hint,
        open: usize,
    ) -> Result<List, FoamError> {
        self.nesting += 1;
        if self.nesting > MAX_NESTING {
            return Err(self.err_at(open, format!("list nested too deeply (more than {MAX_NESTING} levels of lists, dictionaries and '[')")));
        }
        let r = self.parse_list_body_inner(scopes, len, hint, open);
        self.nesting -= 1;
        let list = r?;
        if let Some(n) = len {
            if element_count(&list) != n {
                return Err(self.err_at(
                    open,
                    format!("list declares {n} elements but contains {}", list.len()),
                ));
            }
        }
        Ok(list)
    }

    fn parse_list_body_inner(
        &mut self,
        scopes: &mut Scopes,
        len: Option<usize>,
        hint: Hint,
        open: usize,
    ) -> Result<List, FoamError> {
        if self.binary {
            if let (Some(n), Some(_)) = (len, self.elem_bytes(hint)) {
                let l = self.read_binary(n, hint, open)?;
                if self.rest().first() != Some(&b')') {
                    return Err(self.err_at(open, format!(
                        "binary list of {n} elements is not followed by ')': wrong count or wrong element size (header arch: label={}, scalar={} bits)",
                        self.label_bytes * 8, self.scalar_bytes * 8
                    )));
                }
                self.pos += 1;
                return Ok(l);
            }
            if hint == Hint::LabelLists {
                if let Some(n) = len {
                    return self.binary_label_lists(n, open);
                }
            }
        }
        let start = self.pos;
        let cap = len.unwrap_or(0).min(1 << 20);
        // Fast paths, each falling back to the generic parse on the first surprise.
        match self.peek_byte()? {
            Some(b')') => {
                self.pos += 1;
                return Ok(match hint {
                    Hint::Label | Hint::Bool => List::Labels(vec![]),
                    Hint::Scalar => List::Scalars(vec![]),
                    Hint::Tuple(w) => List::Tuples {
                        width: w,
                        data: vec![],
                    },
                    Hint::LabelLists => List::LabelLists {
                        offsets: vec![0],
                        data: vec![],
                    },
                    Hint::None => List::Items(vec![]),
                });
            }
            Some(c) if c.is_ascii_digit() || c == b'-' || c == b'.' || c == b'+' => {
                if hint != Hint::Scalar {
                    if let Some(l) = self.fast_labels(cap, len) {
                        if hint != Hint::LabelLists {
                            return Ok(List::Labels(l));
                        }
                    }
                    self.pos = start;
                    if hint == Hint::LabelLists || hint == Hint::None {
                        if let Some(l) = self.fast_label_lists(cap, len) {
                            return Ok(l);
                        }
                        self.pos = start;
                    }
                }
                if hint == Hint::Scalar || hint == Hint::None {
                    if let Some(l) = self.fast_scalars(cap, len) {
                        return Ok(List::Scalars(l));
                    }
                    self.pos = start;
                }
            }
            Some(b'(') => {
                if let Some(l) = self.fast_tuples(cap, len, hint) {
                    return Ok(l);
                }
                self.pos = start;
            }
            _ => {}
        }
        let mut items = Vec::with_capacity(cap.min(1024));
        loop {
            match self.peek_byte()? {
                None => {
                    return Err(self.err_at(
                        open,
                        "list opened here is not closed: expected ')' before end of file",
                    ))
                }
                Some(b')') => {
                    self.pos += 1;
                    break;
                }
                Some(b';') => {
                    let at = self.line_col(self.pos).0;
                    return Err(self.err_at(
                        open,
                        format!(
                            "list opened here is not closed: found ';' on line {at} before ')'"
                        ),
                    ));
                }
                Some(b'}') => {
                    let open_line = self.line_col(open).0;
                    return Err(self.err(format!(
                        "unexpected '}}': the list opened at line {open_line} is not closed by ')'"
                    )));
                }
                _ => {
                    let h = match items.last() {
                        Some(Item::Word(w)) => list_hint(w),
                        _ => match hint {
                            Hint::LabelLists => Hint::Label,
                            _ => Hint::None,
                        },
                    };
                    if let Some(v) = self.parse_item(scopes, h)? {
                        items.extend(v);
                    }
                }
            }
        }
        // Type the generic result when a hint says what it must be.
        Ok(type_items(items, hint))
    }

    fn binary_label_lists(&mut self, n: usize, open: usize) -> Result<List, FoamError> {
        let mut offsets = Vec::with_capacity(n.min(1 << 20) + 1);
        offsets.push(0);
        let mut data = Vec::new();
        for _ in 0..n {
            let s = self.pos;
            let m = match self.next_tok()? {
                Some(Tok::Label(m)) => self.check_count(m, s)?,
                _ => return Err(self.err_at(s, "expected the size of a sub-list")),
            };
            if self.peek_byte()? != Some(b'(') {
                return Err(self.err("expected '(' after a sub-list size"));
            }
            let o = self.pos;
            self.pos += 1;
            match self.read_binary(m, Hint::Label, o)? {
                List::Labels(v) => data.extend(v),
                _ => unreachable!(),
            }
            if self.rest().first() != Some(&b')') {
                return Err(self.err_at(o, "binary sub-list is not followed by ')': wrong count or wrong label size in the header's arch"));
            }
            self.pos += 1;
            offsets.push(data.len());
        }
        if self.peek_byte()? != Some(b')') {
            return Err(self.err_at(open, "list opened here is not closed by ')'"));
        }
        self.pos += 1;
        Ok(List::LabelLists { offsets, data })
    }

    // The fast paths live in `fast.rs` (sequential, or chunked in parallel for long lists).

    fn fast_labels(&mut self, cap: usize, len: Option<usize>) -> Option<Vec<i64>> {
        let (v, end) = super::fast::labels(self.src, self.pos, cap, len)?;
        self.pos = end;
        Some(v)
    }

    fn fast_scalars(&mut self, cap: usize, len: Option<usize>) -> Option<Vec<f64>> {
        let (v, end) = super::fast::scalars(self.src, self.pos, cap, len)?;
        self.pos = end;
        Some(v)
    }

    fn fast_label_lists(&mut self, cap: usize, len: Option<usize>) -> Option<List> {
        let (offsets, data, end) = super::fast::label_lists(self.src, self.pos, cap, len)?;
        self.pos = end;
        Some(List::LabelLists { offsets, data })
    }

    fn fast_tuples(&mut self, cap: usize, len: Option<usize>, hint: Hint) -> Option<List> {
        let width = match hint {
            Hint::Tuple(w) => w,
            Hint::None | Hint::Scalar => 0,
            _ => return None,
        };
        let (width, data, end) = super::fast::tuples(self.src, self.pos, cap, len, width)?;
        self.pos = end;
        Some(List::Tuples { width, data })
    }

    // ----- macros -------------------------------------------------------------------------

    /// Expand `$x` / `${x}` occurring inside a variable name (`${:$LESModel}`).
    fn expand_name(&mut self, scopes: &Scopes, name: &str, at: usize) -> Result<String, FoamError> {
        self.expand_name_depth(scopes, name, at, 0)
    }

    fn expand_name_depth(
        &mut self,
        scopes: &Scopes,
        name: &str,
        at: usize,
        depth: usize,
    ) -> Result<String, FoamError> {
        if !name.contains('$') {
            return Ok(name.to_string());
        }
        if depth >= MAX_VAR_NESTING {
            return Err(self.err_at(
                at,
                format!("variable name nested too deeply (more than {MAX_VAR_NESTING} levels of '${{...}}')"),
            ));
        }
        let mut out = String::new();
        let mut rest = name;
        while let Some(i) = rest.find('$') {
            out.push_str(&rest[..i]);
            let after = &rest[i + 1..];
            let (inner, tail) = if let Some(b) = after.strip_prefix('{') {
                // find the matching brace
                let mut depth = 1;
                let mut end = b.len();
                for (k, c) in b.char_indices() {
                    match c {
                        '{' => depth += 1,
                        '}' => {
                            depth -= 1;
                            if depth == 0 {
                                end = k;
                                break;
                            }
                        }
                        _ => {}
                    }
                }
                (&b[..end], b.get(end + 1..).unwrap_or(""))
            } else {
                let end = after
                    .find(|c: char| !(c.is_ascii_alphanumeric() || c == '_'))
                    .unwrap_or(after.len());
                (&after[..end], &after[end..])
            };
            let inner = self.expand_name_depth(scopes, inner, at, depth + 1)?;
            let v = match lookup_scoped(scopes, &self.keys, &inner) {
                Some(EntryValue::Stream(s)) => s.first().and_then(|i| match i {
                    Item::Word(w) | Item::Str(w) => Some(w.clone()),
                    Item::Label(x) => Some(x.to_string()),
                    _ => None,
                }),
                _ => None,
            }
            .or_else(|| self.opts.vars.get(&inner).cloned())
            .or_else(|| std::env::var(&inner).ok())
            .unwrap_or_default();
            out.push_str(&v);
            rest = tail;
        }
        out.push_str(rest);
        Ok(out)
    }

    fn lookup(&mut self, scopes: &Scopes, name: &str, at: usize) -> Result<EntryValue, FoamError> {
        let name = &self.expand_name(scopes, name, at)?;
        if let Some(v) = lookup_scoped(scopes, &self.keys, name) {
            return Ok(v);
        }
        // Environment variables behave as in OpenFOAM's string expansion.
        if let Some(v) = self.opts.vars.get(name) {
            return Ok(EntryValue::Stream(vec![Item::Word(v.clone())]));
        }
        if let Ok(v) = std::env::var(name) {
            return Ok(EntryValue::Stream(vec![Item::Word(v)]));
        }
        Err(self.err_at(at, format!("undefined variable '${}'", short(name))))
    }

    // ----- directives ---------------------------------------------------------------------

    fn insert(&mut self, scopes: &mut Scopes, e: Entry, mode: InputMode) -> Result<(), FoamError> {
        let d = scopes.last_mut().expect("scope");
        insert_entry(d, e, mode).map_err(|(key, line)| FoamError::Syntax {
            file: self.file.display().to_string(),
            line,
            col: 1,
            msg: format!("duplicate keyword '{key}' (#inputMode error)"),
        })
    }

    fn directive(
        &mut self,
        d: &'a str,
        scopes: &mut Scopes,
        start: usize,
    ) -> Result<(), FoamError> {
        match d {
            "include" | "includeIfPresent" | "sinclude" | "includeEtc" | "sincludeEtc" => {
                let s = self.pos;
                let name = match self.next_tok()? {
                    Some(Tok::Str(s)) => s,
                    Some(Tok::Word(w)) => w.to_string(),
                    _ => return Err(self.err_at(s, format!("#{d} expects a file name in quotes"))),
                };
                let optional = matches!(d, "includeIfPresent" | "sinclude" | "sincludeEtc");
                let path = if d.ends_with("Etc") {
                    let dirs = self.opts.etc_dirs();
                    match dirs.iter().map(|e| e.join(&name)).find(|p| p.exists()) {
                        Some(p) => p,
                        None if optional => return Ok(()),
                        None => {
                            return Err(self.err_at(
                                start,
                                format!(
                                    "#includeEtc \"{name}\": not found in the OpenFOAM etc directories ({}); install OpenFOAM or set FOAM_ETC",
                                    dirs.iter().map(|p| p.display().to_string()).collect::<Vec<_>>().join(", ")
                                ),
                            ))
                        }
                    }
                } else {
                    self.resolve_include(&name)
                };
                if !path.exists() && !with_gz(&path).exists() {
                    if optional {
                        return Ok(());
                    }
                    return Err(self.err_at(
                        start,
                        format!("#{d} \"{name}\": file {} not found", path.display()),
                    ));
                }
                if self.include_depth >= MAX_INCLUDE_DEPTH {
                    return Err(
                        self.err_at(start, "#include nested too deeply (recursive include?)")
                    );
                }
                let bytes = super::file::read_bytes(&path)?;
                let mut sub = Parser::new(&bytes, &path, self.opts);
                sub.case_dir = Some(self.case_dir());
                sub.include_depth = self.include_depth + 1;
                // the included file's lists and dictionaries nest inside this one's (stack)
                sub.nesting = self.nesting + 1;
                sub.mode = self.mode;
                sub.parse_entries(scopes, None, None)?;
                self.mode = sub.mode;
                Ok(())
            }
            "includeFunc" | "includeFunction" => {
                // Function objects are not run by granfoam; keep the request verbatim.
                let r = self.rest();
                let end = r.iter().position(|&c| c == b'\n').unwrap_or(r.len());
                let line = String::from_utf8_lossy(&r[..end]).trim().to_string();
                self.pos += end;
                let l = self.line_col(start).0;
                scopes.last_mut().unwrap().entries.push(Entry {
                    key: format!("#{d}"),
                    pattern: false,
                    value: EntryValue::Stream(vec![Item::Str(line)]),
                    line: l,
                });
                Ok(())
            }
            "remove" => {
                let s = self.pos;
                let keys: Vec<(String, bool)> = match self.parse_item(scopes, Hint::None)? {
                    Some(v) => v
                        .into_iter()
                        .flat_map(|i| match i {
                            Item::Word(w) => vec![(w, false)],
                            Item::Str(w) => vec![(w, true)],
                            Item::Paren(List::Items(v)) | Item::List(List::Items(v)) => v
                                .into_iter()
                                .filter_map(|i| match i {
                                    Item::Word(w) => Some((w, false)),
                                    Item::Str(w) => Some((w, true)),
                                    _ => None,
                                })
                                .collect(),
                            _ => vec![],
                        })
                        .collect(),
                    None => vec![],
                };
                if keys.is_empty() {
                    return Err(
                        self.err_at(s, "#remove expects a keyword, a pattern or a list of them")
                    );
                }
                let d = scopes.last_mut().unwrap();
                for (k, pat) in keys {
                    if pat {
                        d.entries.retain(|e| !super::pattern::matches(&k, &e.key));
                    } else {
                        d.remove(&k);
                    }
                }
                Ok(())
            }
            "inputMode" => {
                let s = self.pos;
                let m =
                    match self.next_tok()? {
                        Some(Tok::Word(w)) => w,
                        _ => return Err(self.err_at(
                            s,
                            "#inputMode expects merge, overwrite, protect, warn, error or default",
                        )),
                    };
                self.mode = match m {
                    "merge" | "default" => InputMode::Merge,
                    "overwrite" => InputMode::Overwrite,
                    "protect" => InputMode::Protect,
                    "warn" => InputMode::Warn,
                    "error" => InputMode::Error,
                    other => {
                        return Err(self.err_at(
                            s,
                            format!("unknown #inputMode '{other}' (valid: merge, overwrite, protect, warn, error, default)"),
                        ))
                    }
                };
                Ok(())
            }
            "eval" => Err(self.err_at(
                start,
                "#eval gives a value: write it after a keyword, e.g. 'x #eval{ 2*pi() };'",
            )),
            "default" | "overwrite" | "merge" | "protect" | "warn" => {
                let mode = match d {
                    "overwrite" => InputMode::Overwrite,
                    "merge" => InputMode::Merge,
                    "default" | "protect" => InputMode::Protect,
                    _ => InputMode::Warn,
                };
                let s = self.pos;
                let line = self.line_col(s).0;
                let e = match self.next_tok()? {
                    Some(Tok::Word(k)) => {
                        self.parse_entry_value(scopes, k.to_string(), false, line)?
                    }
                    Some(Tok::Str(k)) => self.parse_entry_value(scopes, k, true, line)?,
                    _ => return Err(self.err_at(s, format!("#{d} expects an entry"))),
                };
                self.insert(scopes, e, mode)
            }
            _ if REFUSED.contains(&d) => Err(self.refused(d, start)),
            _ => Err(self.err_at(
                start,
                format!(
                    "unknown directive '#{d}' (valid: {})",
                    DIRECTIVES
                        .iter()
                        .map(|x| format!("#{x}"))
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
            )),
        }
    }

    fn case_dir(&self) -> PathBuf {
        self.case_dir
            .clone()
            .or_else(|| self.opts.case_dir.clone())
            .unwrap_or_else(|| find_case_dir(&self.file))
    }

    fn resolve_include(&self, name: &str) -> PathBuf {
        let case = self.case_dir();
        let mut s = name.to_string();
        for (tag, dir) in [
            ("<case>", case.clone()),
            ("<system>", case.join("system")),
            ("<constant>", case.join("constant")),
        ] {
            if s.starts_with(tag) {
                s = format!("{}{}", dir.display(), &s[tag.len()..]);
            }
        }
        let s = expand_env(&s, &case);
        let p = PathBuf::from(&s);
        if p.is_absolute() {
            p
        } else {
            self.file.parent().unwrap_or(Path::new(".")).join(p)
        }
    }
}

fn with_gz(p: &Path) -> PathBuf {
    let mut s = p.as_os_str().to_os_string();
    s.push(".gz");
    PathBuf::from(s)
}

/// The case directory of a file: the parent of its `system`/`constant`/time directory.
pub fn find_case_dir(file: &Path) -> PathBuf {
    let mut d = file.parent();
    while let Some(dir) = d {
        if dir.join("system").is_dir() || dir.join("constant").is_dir() {
            return dir.to_path_buf();
        }
        d = dir.parent();
    }
    file.parent().unwrap_or(Path::new(".")).to_path_buf()
}

fn expand_env(s: &str, case: &Path) -> String {
    let mut out = String::new();
    let b = s.as_bytes();
    let mut i = 0;
    while i < b.len() {
        if b[i] == b'$' {
            let (name, n) = if b.get(i + 1) == Some(&b'{') {
                let end = s[i + 2..].find('}').map(|e| i + 2 + e).unwrap_or(b.len());
                (&s[i + 2..end], end + 1 - i)
            } else {
                let end = s[i + 1..]
                    .find(|c: char| !(c.is_ascii_alphanumeric() || c == '_'))
                    .map(|e| i + 1 + e)
                    .unwrap_or(b.len());
                (&s[i + 1..end], end - i)
            };
            let v = if name == "FOAM_CASE" {
                Some(case.display().to_string())
            } else {
                std::env::var(name).ok()
            };
            match v {
                Some(v) => out.push_str(&v),
                None => out.push_str(&s[i..(i + n).min(s.len())]),
            }
            i += n.max(1);
        } else {
            let ch = s[i..].chars().next().unwrap();
            out.push(ch);
            i += ch.len_utf8();
        }
    }
    out
}

fn element_count(l: &List) -> usize {
    l.element_count()
}

/// Hint from a preceding word `List<T>`.
fn list_hint(w: &str) -> Hint {
    w.strip_prefix("List<")
        .and_then(|r| r.strip_suffix('>'))
        .map(Hint::from_type_name)
        .unwrap_or(Hint::None)
}

/// A number of a scalar list: also `nan`, `inf`, `-inf` (which lex as words).
fn list_number(i: &Item) -> Option<f64> {
    match i {
        Item::Word(w)
            if matches!(
                w.trim_start_matches(['-', '+'])
                    .to_ascii_lowercase()
                    .as_str(),
                "nan" | "inf" | "infinity"
            ) =>
        {
            w.parse().ok()
        }
        _ => i.as_f64(),
    }
}

fn type_items(items: Vec<Item>, hint: Hint) -> List {
    match hint {
        Hint::Scalar if items.iter().all(|i| list_number(i).is_some()) => {
            List::Scalars(items.iter().filter_map(list_number).collect())
        }
        Hint::Label | Hint::Bool if items.iter().all(|i| matches!(i, Item::Label(_))) => {
            List::Labels(
                items
                    .iter()
                    .filter_map(|i| match i {
                        Item::Label(x) => Some(*x),
                        _ => None,
                    })
                    .collect(),
            )
        }
        _ => List::Items(items),
    }
}

fn lookup_in(d: &Dict, key: &str) -> Option<EntryValue> {
    d.get(key).map(|e| e.value.clone())
}

fn descend(mut v: EntryValue, parts: &[&str]) -> Option<EntryValue> {
    for p in parts {
        match v {
            EntryValue::Dict(d) => v = lookup_in(&d, p)?,
            _ => return None,
        }
    }
    Some(v)
}

/// Resolve a `$name` against the scopes (innermost last).
pub(crate) fn lookup_scoped(scopes: &[Dict], keys: &[String], name: &str) -> Option<EntryValue> {
    if let Some(rest) = name.strip_prefix(':').or_else(|| name.strip_prefix('/')) {
        let parts: Vec<&str> = rest.split(['.', '/']).filter(|s| !s.is_empty()).collect();
        // follow the chain of dictionaries still being read while the path matches it
        let mut level = 0;
        let mut k = 0;
        while k < parts.len()
            && level < keys.len()
            && level + 1 < scopes.len()
            && keys[level] == parts[k]
        {
            level += 1;
            k += 1;
        }
        if k == parts.len() {
            return Some(EntryValue::Dict(scopes[level].clone()));
        }
        return descend(lookup_in(&scopes[level], parts[k])?, &parts[k + 1..]);
    }
    if name.starts_with('.') {
        let dots = name.chars().take_while(|&c| c == '.').count();
        let up = dots - 1;
        if up >= scopes.len() {
            return None;
        }
        let level = scopes.len() - 1 - up;
        let parts: Vec<&str> = name[dots..].split('.').filter(|s| !s.is_empty()).collect();
        let (first, tail) = parts.split_first()?;
        return descend(lookup_in(&scopes[level], first)?, tail);
    }
    for d in scopes.iter().rev() {
        if let Some(v) = lookup_in(d, name) {
            return Some(v);
        }
    }
    if name.contains('.') || name.contains('/') {
        let parts: Vec<&str> = name.split(['.', '/']).collect();
        let (first, tail) = parts.split_first()?;
        for d in scopes.iter().rev() {
            if let Some(v) = lookup_in(d, first) {
                if let Some(r) = descend(v, tail) {
                    return Some(r);
                }
            }
        }
    }
    None
}

/// Insert with OpenFOAM's rules for a repeated keyword. Returns the key and line on a
/// duplicate in error mode.
pub(crate) fn insert_entry(d: &mut Dict, e: Entry, mode: InputMode) -> Result<(), (String, usize)> {
    if let Some(pos) = d
        .entries
        .iter()
        .position(|x| x.key == e.key && x.pattern == e.pattern)
    {
        match mode {
            InputMode::Protect | InputMode::Warn => {}
            InputMode::Error => return Err((e.key, e.line)),
            InputMode::Overwrite => d.entries[pos] = e,
            InputMode::Merge => {
                let old = &mut d.entries[pos];
                match (&mut old.value, e.value) {
                    (EntryValue::Dict(a), EntryValue::Dict(b)) => {
                        for x in b.entries {
                            insert_entry(a, x, InputMode::Merge)?;
                        }
                    }
                    (_, v) => {
                        old.value = v;
                        old.line = e.line;
                    }
                }
            }
        }
    } else {
        d.entries.push(e);
    }
    Ok(())
}

fn describe(t: &Tok) -> String {
    match t {
        Tok::Punct(c) => format!("'{}'", *c as char),
        Tok::Word(w) => format!("word '{}'", short(w)),
        Tok::Str(s) => format!("string \"{}\"", short(s)),
        Tok::Label(i) => format!("number {i}"),
        Tok::Scalar(x) => format!("number {x}"),
        Tok::Var(v) => format!("'${}'", short(v)),
        Tok::Directive(d) => format!("'#{}'", short(d)),
        Tok::Verbatim(_) => "a verbatim block".into(),
    }
}

/// A name or text cut to a readable length for an error message.
fn short(s: &str) -> String {
    const MAX: usize = 64;
    if s.chars().count() <= MAX {
        s.to_string()
    } else {
        let head: String = s.chars().take(MAX).collect();
        format!("{head}... ({} characters)", s.chars().count())
    }
}
