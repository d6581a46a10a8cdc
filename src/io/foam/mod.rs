//! OpenFOAM's file format: data model, nom-based parser, writer and file access.

pub mod error;
pub mod eval;
mod fast;
pub mod file;
pub mod lexer;
pub mod parser;
pub mod pattern;
pub mod value;
pub mod writer;

pub use error::FoamError;
pub use file::{parse_str, read_file, read_file_with, FoamFile, Format, Header};
pub use parser::{Hint, ParseOptions};
pub use value::{Dict, Entry, EntryValue, Item, List};
pub use writer::{file_bytes, write_atomic, write_file};
