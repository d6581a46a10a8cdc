//! `WenYu` (keyword `residualRe`):
//! K = 3/4 C_D α_d α_c ρ_c |U_r| / d · α_c^(−2.65), with C_D the Schiller–Naumann value at
//! Re_s = α_c Re (24/Re_s (1 + 0.15 Re_s^0.687) below 1000, 0.44 above); in C_D Re form
//! C_D Re = C_D(Re_s) Re_s α_c^(−2.65), α_c floored at the continuous residualAlpha.
//!
//! Source: Wen, C. Y. & Yu, Y. H. (1966), "Mechanics of fluidization", Chem. Eng. Prog.
//! Symp. Ser. 62, 100–111, in the form of Gidaspow (1994), "Multiphase Flow and
//! Fluidization", eq. for β at ε_g > 0.8. OpenFOAM's `WenYu` is identical.

use super::schiller_naumann::cd_re_sphere;
use super::{residual_re, DragModel};
use crate::io::foam::{Dict, FoamError};

/// Wen & Yu (1966).
#[derive(Debug, Clone, PartialEq)]
pub struct WenYu {
    /// `residualRe`.
    pub residual_re: f64,
    /// residualAlpha of the continuous phase.
    pub residual_alpha_c: f64,
}

impl WenYu {
    /// From the drag entry.
    pub fn from_dict(d: &Dict, residual_alpha_c: f64) -> Result<Self, FoamError> {
        Ok(WenYu {
            residual_re: residual_re(d)?,
            residual_alpha_c,
        })
    }
}

impl DragModel for WenYu {
    fn name(&self) -> &'static str {
        "WenYu"
    }
    fn cd_re(&self, alpha_d: f64, re: f64) -> f64 {
        let ac = (1.0 - alpha_d).max(self.residual_alpha_c);
        cd_re_sphere(ac * re, self.residual_re) * ac.powf(-2.65)
    }
}
