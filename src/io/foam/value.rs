//! The data model of OpenFOAM's file format: dictionaries of entries, token streams and lists.
//!
//! Large numeric lists are kept as flat typed arrays (`List::Labels`, `List::Scalars`,
//! `List::Tuples` with a fixed width, `List::LabelLists` in compact offsets + data form), so a
//! million-cell mesh is never a million small allocations.

use std::path::PathBuf;
use std::sync::Arc;

/// One token or compound item of an entry's value.
#[derive(Debug, Clone, PartialEq)]
pub enum Item {
    /// A word (`uniform`, `div(phi,U)`, `List<scalar>`).
    Word(String),
    /// A quoted string (without the quotes).
    Str(String),
    /// An integer.
    Label(i64),
    /// A floating-point number.
    Scalar(f64),
    /// A punctuation token (`:`, `,`, `=`, `+`, `*`, `/`, `-`).
    Punct(char),
    /// A verbatim block `#{ ... #}` (kept, never executed).
    Verbatim(String),
    /// A list with a declared size, `N( ... )` or `N{v}` (how OpenFOAM writes `List<T>`).
    List(List),
    /// A parenthesised list without size, `( ... )`: vectors, tensors, short word lists.
    Paren(List),
    /// A `[ ... ]` block (dimension sets).
    Sqr(Vec<Item>),
    /// A `{ ... }` dictionary inside a value (e.g. the patches of a `boundary` file).
    Dict(Dict),
}

/// A list's contents.
#[derive(Debug, Clone, PartialEq)]
pub enum List {
    /// Heterogeneous items.
    Items(Vec<Item>),
    /// Integers.
    Labels(Vec<i64>),
    /// Floating-point numbers.
    Scalars(Vec<f64>),
    /// Fixed-width tuples of numbers (vectors: width 3, symmTensors: 6, tensors: 9),
    /// stored row-major.
    Tuples {
        /// Components per element.
        width: usize,
        /// `len * width` numbers.
        data: Vec<f64>,
    },
    /// A list of integer lists (faces, cells), compact form.
    LabelLists {
        /// `len + 1` offsets into `data`.
        offsets: Vec<usize>,
        /// Concatenated members.
        data: Vec<i64>,
    },
    /// `N{value}`: N copies of one value.
    Uniform {
        /// Number of elements.
        len: usize,
        /// The value.
        value: Box<Item>,
    },
}

impl Item {
    /// The list of a sized or unsized list item.
    pub fn as_list(&self) -> Option<&List> {
        match self {
            Item::List(l) | Item::Paren(l) => Some(l),
            _ => None,
        }
    }
    /// A number as `f64`.
    pub fn as_f64(&self) -> Option<f64> {
        match self {
            Item::Label(i) => Some(*i as f64),
            Item::Scalar(x) => Some(*x),
            _ => None,
        }
    }
    /// A word or string.
    pub fn as_word(&self) -> Option<&str> {
        match self {
            Item::Word(w) | Item::Str(w) => Some(w),
            _ => None,
        }
    }
}

impl List {
    /// Number of elements.
    pub fn len(&self) -> usize {
        match self {
            List::Items(v) => v.len(),
            List::Labels(v) => v.len(),
            List::Scalars(v) => v.len(),
            List::Tuples { width, data } => data.len() / (*width).max(1),
            List::LabelLists { offsets, .. } => offsets.len().saturating_sub(1),
            List::Uniform { len, .. } => *len,
        }
    }
    /// Number of elements, counting `name { ... }` pairs (PtrList<entry>, as in `boundary`
    /// files) as one element: the count OpenFOAM writes in front of the list.
    pub fn element_count(&self) -> usize {
        match self {
            List::Items(v) => {
                let pairs = v
                    .windows(2)
                    .filter(|w| {
                        matches!(
                            (&w[0], &w[1]),
                            (Item::Word(_) | Item::Str(_), Item::Dict(_))
                        )
                    })
                    .count();
                v.len() - pairs
            }
            _ => self.len(),
        }
    }
    /// True when empty.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// The value of a dictionary entry.
#[derive(Debug, Clone, PartialEq)]
pub enum EntryValue {
    /// `keyword { ... }`
    Dict(Dict),
    /// `keyword item item ... ;`
    Stream(Vec<Item>),
}

/// One dictionary entry. Equality ignores the line number.
#[derive(Debug, Clone)]
pub struct Entry {
    /// The keyword (a regular expression when `pattern` is set).
    pub key: String,
    /// Keyword was a quoted string: OpenFOAM treats it as a regular expression.
    pub pattern: bool,
    /// The value.
    pub value: EntryValue,
    /// Line of the keyword in its file (1-based; 0 when not read from a file).
    pub line: usize,
}

impl PartialEq for Entry {
    fn eq(&self, other: &Self) -> bool {
        self.key == other.key && self.pattern == other.pattern && self.value == other.value
    }
}

/// A dictionary: ordered entries, with the file it came from for error messages.
#[derive(Debug, Clone, Default)]
pub struct Dict {
    /// Entries in file order.
    pub entries: Vec<Entry>,
    /// File the dictionary was read from (for messages).
    pub file: Option<Arc<PathBuf>>,
    /// Line of the opening brace (0 for a whole file or a built dictionary).
    pub line: usize,
}

impl PartialEq for Dict {
    fn eq(&self, other: &Self) -> bool {
        self.entries == other.entries
    }
}

/// Longest uniform word list `N{word}` that [`Dict::word_list`] expands (groups, names).
pub const MAX_UNIFORM_WORDS: usize = 1 << 16;

impl Dict {
    /// An empty dictionary.
    pub fn new() -> Self {
        Self::default()
    }

    /// Exact-keyword lookup.
    pub fn get_exact(&self, key: &str) -> Option<&Entry> {
        self.entries
            .iter()
            .rev()
            .find(|e| !e.pattern && e.key == key)
    }

    /// OpenFOAM lookup: exact keyword first, then patterns from last to first.
    pub fn get(&self, key: &str) -> Option<&Entry> {
        if let Some(e) = self.get_exact(key) {
            return Some(e);
        }
        self.entries
            .iter()
            .rev()
            .find(|e| e.pattern && super::pattern::matches(&e.key, key))
    }

    /// Mutable exact-keyword lookup.
    pub fn get_mut(&mut self, key: &str) -> Option<&mut Entry> {
        self.entries.iter_mut().rev().find(|e| e.key == key)
    }

    /// True when `key` resolves.
    pub fn contains(&self, key: &str) -> bool {
        self.get(key).is_some()
    }

    /// Sub-dictionary `key`.
    pub fn sub_dict(&self, key: &str) -> Option<&Dict> {
        match &self.get(key)?.value {
            EntryValue::Dict(d) => Some(d),
            _ => None,
        }
    }

    /// Token stream of entry `key`.
    pub fn stream(&self, key: &str) -> Option<&[Item]> {
        match &self.get(key)?.value {
            EntryValue::Stream(s) => Some(s),
            _ => None,
        }
    }

    /// First token of entry `key` as a word or string.
    pub fn word(&self, key: &str) -> Option<String> {
        match self.stream(key)?.first()? {
            Item::Word(w) | Item::Str(w) => Some(w.clone()),
            _ => None,
        }
    }

    /// First token of entry `key` as a number.
    pub fn scalar(&self, key: &str) -> Option<f64> {
        match self.stream(key)?.first()? {
            Item::Label(i) => Some(*i as f64),
            Item::Scalar(x) => Some(*x),
            _ => None,
        }
    }

    /// First token of entry `key` as an integer.
    pub fn label(&self, key: &str) -> Option<i64> {
        match self.stream(key)?.first()? {
            Item::Label(i) => Some(*i),
            _ => None,
        }
    }

    /// Entry `key` as a list of words, e.g. `inGroups List<word> 1(wall);` or `(a b)`.
    pub fn word_list(&self, key: &str) -> Option<Vec<String>> {
        let s = self.stream(key)?;
        let list = s.iter().find_map(|i| i.as_list())?;
        match list {
            List::Items(items) => Some(
                items
                    .iter()
                    .filter_map(|i| match i {
                        Item::Word(w) | Item::Str(w) => Some(w.clone()),
                        _ => None,
                    })
                    .collect(),
            ),
            // a damaged file's N{word} is not expanded into N strings
            List::Uniform { len, .. } if *len > MAX_UNIFORM_WORDS => None,
            List::Uniform { len, value } => match value.as_ref() {
                Item::Word(w) | Item::Str(w) => Some(vec![w.clone(); *len]),
                _ => None,
            },
            l if l.is_empty() => Some(vec![]),
            _ => None,
        }
    }

    /// Add or replace (exact keyword) an entry.
    pub fn set(&mut self, key: &str, value: EntryValue) {
        if let Some(e) = self.entries.iter_mut().find(|e| e.key == key) {
            e.value = value;
        } else {
            self.entries.push(Entry {
                key: key.into(),
                pattern: false,
                value,
                line: 0,
            });
        }
    }

    /// Add or replace a stream entry.
    pub fn set_stream(&mut self, key: &str, items: Vec<Item>) {
        self.set(key, EntryValue::Stream(items));
    }

    /// Remove every entry whose keyword is `key` (exactly). Returns whether any was removed.
    pub fn remove(&mut self, key: &str) -> bool {
        let n = self.entries.len();
        self.entries.retain(|e| e.key != key);
        n != self.entries.len()
    }

    /// Keywords in order.
    pub fn keys(&self) -> impl Iterator<Item = &str> {
        self.entries.iter().map(|e| e.key.as_str())
    }

    /// `file:line` of entry `key` (or of the dictionary), for messages.
    pub fn location(&self, key: &str) -> String {
        let file = self
            .file
            .as_ref()
            .map(|f| f.display().to_string())
            .unwrap_or_else(|| "<dictionary>".into());
        match self.get(key) {
            Some(e) if e.line > 0 => format!("{file}:{}", e.line),
            _ if self.line > 0 => format!("{file}:{}", self.line),
            _ => file,
        }
    }
}

/// Typed access with errors that name the file, line and keyword.
impl Dict {
    fn missing(&self, key: &str, what: &str) -> super::FoamError {
        super::FoamError::content(
            self.location(key),
            format!("missing keyword '{key}' ({what} expected)"),
        )
    }

    /// Required word.
    pub fn req_word(&self, key: &str) -> Result<String, super::FoamError> {
        if !self.contains(key) {
            return Err(self.missing(key, "a word"));
        }
        self.word(key).ok_or_else(|| {
            super::FoamError::content(self.location(key), format!("'{key}' must be a word"))
        })
    }

    /// Required number.
    pub fn req_scalar(&self, key: &str) -> Result<f64, super::FoamError> {
        if !self.contains(key) {
            return Err(self.missing(key, "a number"));
        }
        self.scalar(key).ok_or_else(|| {
            super::FoamError::content(self.location(key), format!("'{key}' must be a number"))
        })
    }

    /// Optional number (error only when present and not a number).
    pub fn opt_scalar(&self, key: &str) -> Result<Option<f64>, super::FoamError> {
        if !self.contains(key) {
            return Ok(None);
        }
        self.req_scalar(key).map(Some)
    }

    /// Optional integer.
    pub fn opt_label(&self, key: &str) -> Result<Option<i64>, super::FoamError> {
        if !self.contains(key) {
            return Ok(None);
        }
        self.label(key).map(Some).ok_or_else(|| {
            super::FoamError::content(self.location(key), format!("'{key}' must be an integer"))
        })
    }

    /// Optional switch (`yes/no`, `on/off`, `true/false`, `1/0`).
    pub fn opt_switch(&self, key: &str) -> Result<Option<bool>, super::FoamError> {
        if !self.contains(key) {
            return Ok(None);
        }
        let v = match self.stream(key).and_then(|s| s.first()) {
            Some(Item::Word(w)) => match w.as_str() {
                "yes" | "on" | "true" | "y" | "t" => Some(true),
                "no" | "off" | "false" | "n" | "f" | "none" => Some(false),
                _ => None,
            },
            Some(Item::Label(1)) => Some(true),
            Some(Item::Label(0)) => Some(false),
            _ => None,
        };
        v.map(Some).ok_or_else(|| {
            super::FoamError::content(
                self.location(key),
                format!("'{key}' must be a switch (valid: yes, no, on, off, true, false)"),
            )
        })
    }

    /// Optional word that must be one of `valid`.
    pub fn opt_enum(&self, key: &str, valid: &[&str]) -> Result<Option<String>, super::FoamError> {
        if !self.contains(key) {
            return Ok(None);
        }
        let w = self.req_word(key)?;
        if valid.contains(&w.as_str()) {
            Ok(Some(w))
        } else {
            Err(super::FoamError::content(
                self.location(key),
                format!("unknown {key} '{w}' (valid: {})", valid.join(", ")),
            ))
        }
    }

    /// Required sub-dictionary.
    pub fn req_dict(&self, key: &str) -> Result<&Dict, super::FoamError> {
        if !self.contains(key) {
            return Err(self.missing(key, "a dictionary"));
        }
        self.sub_dict(key).ok_or_else(|| {
            super::FoamError::content(
                self.location(key),
                format!("'{key}' must be a dictionary {{ ... }}"),
            )
        })
    }
}
