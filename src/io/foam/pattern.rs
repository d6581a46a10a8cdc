//! Keyword patterns: a quoted keyword in an OpenFOAM dictionary is a regular expression that
//! must match the whole looked-up name (`".*Wall"`, `"(U|k|epsilon)Final"`).

use std::collections::HashMap;
use std::sync::{Mutex, OnceLock};

fn cache() -> &'static Mutex<HashMap<String, Option<regex::Regex>>> {
    static C: OnceLock<Mutex<HashMap<String, Option<regex::Regex>>>> = OnceLock::new();
    C.get_or_init(|| Mutex::new(HashMap::new()))
}

/// True when `pattern` (OpenFOAM/POSIX extended regular expression) matches all of `name`.
/// An invalid pattern matches only its literal text.
pub fn matches(pattern: &str, name: &str) -> bool {
    let mut c = cache().lock().unwrap_or_else(|e| e.into_inner());
    let re = c
        .entry(pattern.to_string())
        .or_insert_with(|| regex::Regex::new(&format!("^(?:{pattern})$")).ok());
    match re {
        Some(r) => r.is_match(name),
        None => pattern == name,
    }
}

/// True when `pattern` is valid as a regular expression.
pub fn is_valid(pattern: &str) -> bool {
    regex::Regex::new(pattern).is_ok()
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn anchored() {
        assert!(matches(".*Wall", "leftWall"));
        assert!(!matches(".*Wall", "leftWalls"));
        assert!(matches("(U|k|epsilon)Final", "kFinal"));
        assert!(!matches("(U|k)Final", "pFinal"));
    }
}
