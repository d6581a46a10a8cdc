//! `SchillerNaumann` (keyword `residualRe`): a single sphere,
//! C_D = 24/Re (1 + 0.15 Re^0.687) for Re < 1000, 0.44 above, so
//! C_D Re = 24 (1 + 0.15 Re^0.687) | 0.44 max(Re, residualRe), and
//! K = 3/4 C_D α_d ρ_c |U_r| / d (no voidage function: for dilute suspensions).
//!
//! Source: Schiller, L. & Naumann, A. (1933), "Über die grundlegenden Berechnungen bei der
//! Schwerkraftaufbereitung", Z. Ver. Dtsch. Ing. 77, 318–320 (the 0.44 Newton value as
//! commonly appended, e.g. by Clift, Grace & Weber 1978). OpenFOAM's `SchillerNaumann` is
//! identical (its residualRe only enters the Newton branch, where Re > 1000 anyway).

use super::{residual_re, DragModel};
use crate::io::foam::{Dict, FoamError};

/// Schiller & Naumann (1933).
#[derive(Debug, Clone, PartialEq)]
pub struct SchillerNaumann {
    /// `residualRe`.
    pub residual_re: f64,
}

/// C_D Re of a single sphere (Schiller–Naumann with the Newton value above Re = 1000).
pub fn cd_re_sphere(re: f64, residual_re: f64) -> f64 {
    if re < 1000.0 {
        24.0 * (1.0 + 0.15 * re.powf(0.687))
    } else {
        0.44 * re.max(residual_re)
    }
}

impl SchillerNaumann {
    /// From the drag entry.
    pub fn from_dict(d: &Dict) -> Result<Self, FoamError> {
        Ok(SchillerNaumann {
            residual_re: residual_re(d)?,
        })
    }
}

impl DragModel for SchillerNaumann {
    fn name(&self) -> &'static str {
        "SchillerNaumann"
    }
    fn cd_re(&self, _alpha_d: f64, re: f64) -> f64 {
        cd_re_sphere(re, self.residual_re)
    }
}
