//! `swarmCorrection` of a drag entry: `none` (C_s = 1) or `TomiyamaSwarm`
//! (C_s = max(α_c, residualAlpha)^(3 − 2l), keyword `l` required, `residualAlpha` defaulting to
//! the dispersed phase's).
//!
//! Source: OpenFOAM's `TomiyamaSwarm` (a bubble-swarm correction after Tomiyama; the paper was
//! not checked here). Granular cases use `none`.

use crate::io::foam::{Dict, FoamError};
use crate::models::coeffs;

/// A swarm correction.
#[derive(Debug, Clone, PartialEq)]
pub enum SwarmCorrection {
    /// C_s = 1.
    None,
    /// C_s = max(α_c, residual_alpha)^(3 − 2l).
    Tomiyama {
        /// `l`.
        l: f64,
        /// `residualAlpha`.
        residual_alpha: f64,
    },
}

/// The valid swarm correction names.
pub const NAMES: &[&str] = &["none", "TomiyamaSwarm"];

impl SwarmCorrection {
    /// From the `swarmCorrection` sub-dictionary.
    pub fn from_dict(d: &Dict, residual_alpha_dispersed: f64) -> Result<Self, FoamError> {
        match coeffs::select(d, "type", NAMES)?.as_str() {
            "none" => Ok(SwarmCorrection::None),
            _ => Ok(SwarmCorrection::Tomiyama {
                l: d.req_scalar("l")?,
                residual_alpha: coeffs::opt(
                    d,
                    "residualAlpha",
                    residual_alpha_dispersed,
                    coeffs::non_negative,
                    ">= 0",
                )?,
            }),
        }
    }

    /// C_s at continuous fraction `alpha_c`.
    pub fn cs(&self, alpha_c: f64) -> f64 {
        match self {
            SwarmCorrection::None => 1.0,
            SwarmCorrection::Tomiyama { l, residual_alpha } => {
                alpha_c.max(*residual_alpha).powf(3.0 - 2.0 * l)
            }
        }
    }
}
