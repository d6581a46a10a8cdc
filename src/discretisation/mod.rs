//! Schemes selected by their fvSchemes names, with errors listing the valid ones.

use crate::case::FvSchemes;
use crate::io::foam::{FoamError, Item};

/// Time derivative schemes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum DdtScheme {
    /// First-order implicit.
    Euler,
    /// No time derivative.
    Steady,
}

/// Face interpolation of convected values.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ConvectionScheme {
    /// Central (linear) interpolation.
    Linear,
    /// Upwind.
    Upwind,
}

impl ConvectionScheme {
    /// Owner-side weight for a face with linear weight `w` and flux `phi`.
    #[inline]
    pub fn weight(&self, w: f64, phi: f64) -> f64 {
        match self {
            ConvectionScheme::Linear => w,
            ConvectionScheme::Upwind => {
                if phi >= 0.0 {
                    1.0
                } else {
                    0.0
                }
            }
        }
    }
}

/// Laplacian surface-normal gradient treatment.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LaplacianScheme {
    /// Non-orthogonal correction.
    Corrected,
    /// No correction, non-orthogonal delta coefficients.
    Uncorrected,
    /// Orthogonal delta coefficients.
    Orthogonal,
    /// Correction limited by ψ (0 = uncorrected, 1 = corrected).
    Limited(f64),
}

fn words(items: &[Item]) -> Vec<String> {
    items
        .iter()
        .filter_map(|i| match i {
            Item::Word(w) => Some(w.clone()),
            Item::Label(x) => Some(x.to_string()),
            Item::Scalar(x) => Some(x.to_string()),
            _ => None,
        })
        .collect()
}

fn bad(s: &FvSchemes, section: &str, term: &str, got: &str, valid: &str) -> FoamError {
    let loc = s
        .dict
        .sub_dict(section)
        .map(|d| {
            if d.contains(term) {
                d.location(term)
            } else {
                d.location("default")
            }
        })
        .unwrap_or_else(|| s.dict.location(section));
    FoamError::content(
        loc,
        format!("{section} '{term}': unknown or unsupported scheme '{got}' (valid: {valid})"),
    )
}

/// ddtSchemes entry for `term`.
pub fn ddt_scheme(s: &FvSchemes, term: &str) -> Result<DdtScheme, FoamError> {
    let w = words(&s.scheme("ddtSchemes", term)?);
    match w.first().map(|x| x.as_str()) {
        Some("Euler") => Ok(DdtScheme::Euler),
        Some("steadyState") => Ok(DdtScheme::Steady),
        other => Err(bad(
            s,
            "ddtSchemes",
            term,
            other.unwrap_or(""),
            "Euler, steadyState",
        )),
    }
}

/// divSchemes entry for `term` (e.g. `div(phi,U)`).
pub fn convection_scheme(s: &FvSchemes, term: &str) -> Result<ConvectionScheme, FoamError> {
    let mut w = words(&s.scheme("divSchemes", term)?);
    if w.first().map(|x| x.as_str()) == Some("bounded") {
        w.remove(0);
    }
    if w.first().map(|x| x.as_str()) != Some("Gauss") {
        return Err(bad(
            s,
            "divSchemes",
            term,
            &w.join(" "),
            "Gauss <interpolation>",
        ));
    }
    match w.get(1).map(|x| x.as_str()) {
        Some("linear") => Ok(ConvectionScheme::Linear),
        Some("upwind") => Ok(ConvectionScheme::Upwind),
        other => Err(bad(
            s,
            "divSchemes",
            term,
            other.unwrap_or(""),
            "Gauss linear, Gauss upwind",
        )),
    }
}

/// laplacianSchemes entry for `term`.
pub fn laplacian_scheme(s: &FvSchemes, term: &str) -> Result<LaplacianScheme, FoamError> {
    let w = words(&s.scheme("laplacianSchemes", term)?);
    if w.first().map(|x| x.as_str()) != Some("Gauss") {
        return Err(bad(
            s,
            "laplacianSchemes",
            term,
            &w.join(" "),
            "Gauss linear corrected|uncorrected|orthogonal|limited <psi>",
        ));
    }
    if w.get(1).map(|x| x.as_str()) != Some("linear") {
        return Err(bad(
            s,
            "laplacianSchemes",
            term,
            w.get(1).map(|x| x.as_str()).unwrap_or(""),
            "linear",
        ));
    }
    match w.get(2).map(|x| x.as_str()) {
        Some("corrected") => Ok(LaplacianScheme::Corrected),
        Some("uncorrected") => Ok(LaplacianScheme::Uncorrected),
        Some("orthogonal") => Ok(LaplacianScheme::Orthogonal),
        Some("limited") => {
            let v = match w.get(3).map(|x| x.as_str()) {
                Some("corrected") => 1.0,
                Some("uncorrected") => 0.0,
                Some(x) => x
                    .parse()
                    .map_err(|_| bad(s, "laplacianSchemes", term, x, "limited <0..1>"))?,
                None => {
                    return Err(bad(
                        s,
                        "laplacianSchemes",
                        term,
                        "limited",
                        "limited <0..1>",
                    ))
                }
            };
            Ok(LaplacianScheme::Limited(v))
        }
        other => Err(bad(
            s,
            "laplacianSchemes",
            term,
            other.unwrap_or(""),
            "corrected, uncorrected, orthogonal, limited <psi>",
        )),
    }
}
