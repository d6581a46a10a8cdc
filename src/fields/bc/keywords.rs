//! Reading a condition's keywords from its patch entry, with errors that name the field
//! file, the line of the entry (or of the keyword) and the keyword.

use crate::fields::vol_field::parse_field_values;
use crate::fields::{FieldValue, PatchField};
use crate::io::foam::FoamError;
use crate::mesh::Vec3;

/// What a condition's constructor needs to read its entry.
pub struct EntryCtx<'a, T: FieldValue> {
    /// The patch entry.
    pub pf: &'a PatchField<T>,
    /// The field name.
    pub field: &'a str,
    /// The field file (for messages).
    pub file: &'a str,
    /// Number of faces of the patch.
    pub n: usize,
}

impl<T: FieldValue> EntryCtx<'_, T> {
    /// `file:line` of keyword `key` of the entry (of the entry itself when absent).
    pub fn location(&self, key: &str) -> String {
        let line = match self.pf.dict.get(key) {
            Some(e) if e.line > 0 => e.line,
            _ => self.pf.dict.line,
        };
        if line > 0 {
            format!("{}:{line}", self.file)
        } else {
            self.file.to_string()
        }
    }

    /// An error at keyword `key`, prefixed with the field, patch and type.
    pub fn error(&self, key: &str, msg: impl std::fmt::Display) -> FoamError {
        FoamError::content(
            self.location(key),
            format!(
                "field {}, patch '{}' (type {}): {msg}",
                self.field, self.pf.patch, self.pf.bc_type
            ),
        )
    }

    /// The error for a missing required keyword.
    pub fn missing(&self, key: &str, what: &str) -> FoamError {
        self.error(key, format!("missing keyword '{key}' ({what} expected)"))
    }

    /// Optional field keyword (`uniform v` / `nonuniform List<T> N(...)`).
    pub fn opt_field(&self, key: &str) -> Result<Option<Vec<T>>, FoamError> {
        let Some(items) = self.pf.dict.stream(key) else {
            if self.pf.dict.contains(key) {
                return Err(self.error(
                    key,
                    format!("'{key}' must be a field value, not a dictionary"),
                ));
            }
            return Ok(None);
        };
        parse_field_values::<T>(
            items,
            self.n,
            &self.location(key),
            &format!("field {}, patch '{}' {key}", self.field, self.pf.patch),
        )
        .map(Some)
    }

    /// Required field keyword.
    pub fn req_field(&self, key: &str) -> Result<Vec<T>, FoamError> {
        self.opt_field(key)?.ok_or_else(|| {
            self.missing(
                key,
                &format!("'uniform' or 'nonuniform' {} values", T::NAME),
            )
        })
    }

    /// Required vector keyword `key (x y z);`.
    pub fn req_vector(&self, key: &str) -> Result<Vec3, FoamError> {
        let Some(items) = self.pf.dict.stream(key) else {
            return Err(self.missing(key, "a vector (x y z)"));
        };
        let c = super::function1::numbers(items);
        match c.as_deref() {
            Some([x, y, z]) => Ok(Vec3::new(*x, *y, *z)),
            _ => Err(self.error(key, format!("'{key}' must be a vector (x y z)"))),
        }
    }

    /// Optional word keyword.
    pub fn opt_word(&self, key: &str) -> Result<Option<String>, FoamError> {
        if !self.pf.dict.contains(key) {
            return Ok(None);
        }
        self.pf
            .dict
            .word(key)
            .map(Some)
            .ok_or_else(|| self.error(key, format!("'{key}' must be a word")))
    }

    /// The error for a condition that only applies to vector fields.
    pub fn vector_only(&self) -> FoamError {
        self.error(
            "type",
            format!(
                "type {} applies to vector fields only, not to a {} field",
                self.pf.bc_type,
                T::NAME
            ),
        )
    }
}
