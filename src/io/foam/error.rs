//! Errors of the OpenFOAM file layer. Every message names the file, and where it applies
//! the line and column, and says what was expected.

use thiserror::Error;

/// An error reading or writing an OpenFOAM file.
#[derive(Debug, Error)]
pub enum FoamError {
    /// The file could not be read or written.
    #[error("{file}: {source}")]
    Io {
        /// The file.
        file: String,
        /// The cause.
        #[source]
        source: std::io::Error,
    },
    /// Malformed input.
    #[error("{file}:{line}:{col}: {msg}")]
    Syntax {
        /// The file.
        file: String,
        /// 1-based line.
        line: usize,
        /// 1-based column.
        col: usize,
        /// What was wrong and what was expected.
        msg: String,
    },
    /// A directive that would run code.
    #[error("{file}:{line}:{col}: directive '#{directive}' is refused: granfoam does not compile or run code embedded in case files (#calc, #codeStream); replace it by its value (#eval expressions are supported)")]
    Refused {
        /// The file.
        file: String,
        /// 1-based line.
        line: usize,
        /// 1-based column.
        col: usize,
        /// The directive name.
        directive: String,
    },
    /// Well-formed input with the wrong content (missing keyword, wrong class, bad value).
    #[error("{location}: {msg}")]
    Content {
        /// `file:line` of the offending entry.
        location: String,
        /// What was wrong and what was expected.
        msg: String,
    },
}

impl FoamError {
    /// A content error at `location`.
    pub fn content(location: impl Into<String>, msg: impl Into<String>) -> Self {
        FoamError::Content {
            location: location.into(),
            msg: msg.into(),
        }
    }
    /// The line number, where known.
    pub fn line(&self) -> Option<usize> {
        match self {
            FoamError::Syntax { line, .. } | FoamError::Refused { line, .. } => Some(*line),
            FoamError::Content { location, .. } => {
                location.rsplit(':').next().and_then(|l| l.parse().ok())
            }
            FoamError::Io { .. } => None,
        }
    }
}
