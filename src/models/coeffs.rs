//! Reading model names and coefficients from OpenFOAM-style dictionaries, with errors that
//! name the file, line and keyword (the style of `crate::case::control`).

use crate::io::foam::{Dict, FoamError};

/// The model name under `key` (e.g. `radialModel`), which must be one of `valid`; an unknown
/// name is an error listing the valid ones.
pub fn select(d: &Dict, key: &str, valid: &[&str]) -> Result<String, FoamError> {
    let w = d.req_word(key)?;
    if valid.contains(&w.as_str()) {
        Ok(w)
    } else {
        Err(unknown(d, key, &w, valid))
    }
}

/// The error for an unknown model name `name` under `key`.
pub fn unknown(d: &Dict, key: &str, name: &str, valid: &[&str]) -> FoamError {
    FoamError::content(
        d.location(key),
        format!("unknown {key} '{name}' (valid: {})", valid.join(", ")),
    )
}

/// OpenFOAM's `optionalSubDict(model + "Coeffs")`: the sub-dictionary `<model>Coeffs` when
/// present, else `d` itself.
pub fn coeffs_dict<'a>(d: &'a Dict, model: &str) -> &'a Dict {
    d.sub_dict(&format!("{model}Coeffs")).unwrap_or(d)
}

/// A value-range error at `key`.
pub fn out_of_range(d: &Dict, key: &str, v: f64, expected: &str) -> FoamError {
    FoamError::content(
        d.location(key),
        format!("'{key}' must be {expected}, found {v}"),
    )
}

/// Required number satisfying `ok` (`expected` says what is allowed, for the message).
pub fn req(
    d: &Dict,
    key: &str,
    ok: impl Fn(f64) -> bool,
    expected: &str,
) -> Result<f64, FoamError> {
    let v = d.req_scalar(key)?;
    check(d, key, v, ok, expected)
}

/// Optional number (default `default`) satisfying `ok`.
pub fn opt(
    d: &Dict,
    key: &str,
    default: f64,
    ok: impl Fn(f64) -> bool,
    expected: &str,
) -> Result<f64, FoamError> {
    let v = d.opt_scalar(key)?.unwrap_or(default);
    check(d, key, v, ok, expected)
}

fn check(
    d: &Dict,
    key: &str,
    v: f64,
    ok: impl Fn(f64) -> bool,
    expected: &str,
) -> Result<f64, FoamError> {
    if v.is_finite() && ok(v) {
        Ok(v)
    } else {
        Err(out_of_range(d, key, v, expected))
    }
}

/// A positive number.
pub fn positive(v: f64) -> bool {
    v > 0.0
}

/// A non-negative number.
pub fn non_negative(v: f64) -> bool {
    v >= 0.0
}

/// A friction angle in degrees, in [0, 90).
pub fn angle(v: f64) -> bool {
    (0.0..90.0).contains(&v)
}

/// A volume fraction strictly between 0 and 1.
pub fn fraction(v: f64) -> bool {
    v > 0.0 && v < 1.0
}

/// The restitution coefficient `e` (required, in \[0, 1\]).
pub fn restitution(d: &Dict) -> Result<f64, FoamError> {
    req(
        d,
        "e",
        |e| (0.0..=1.0).contains(&e),
        "in [0, 1] (coefficient of restitution)",
    )
}

/// `alphaMinFriction < alphaMax`, as an error naming both keywords (at `alphaMinFriction`).
pub fn check_friction_range(d: &Dict, alpha_min: f64, alpha_max: f64) -> Result<(), FoamError> {
    if alpha_min < alpha_max {
        Ok(())
    } else {
        Err(FoamError::content(
            d.location("alphaMinFriction"),
            format!("'alphaMinFriction' ({alpha_min}) must be below 'alphaMax' ({alpha_max})"),
        ))
    }
}
