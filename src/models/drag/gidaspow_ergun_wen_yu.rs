//! `GidaspowErgunWenYu` (keyword `residualRe`): Ergun for α_c < 0.8, Wen–Yu for α_c >= 0.8
//! (discontinuous at the switch).
//!
//! Source: Gidaspow, D. (1994), "Multiphase Flow and Fluidization", Academic Press (the
//! combination, with Ergun (1952) and Wen & Yu (1966)). OpenFOAM's `GidaspowErgunWenYu` is
//! identical (its switch `pos0(alpha_c − 0.8)` picks Wen–Yu at exactly 0.8). This is the drag
//! of OpenFOAM's fluidisedBed tutorials.

use super::{DragModel, Ergun, WenYu};
use crate::io::foam::{Dict, FoamError};

/// Gidaspow (1994): Ergun + Wen–Yu.
#[derive(Debug, Clone, PartialEq)]
pub struct GidaspowErgunWenYu {
    /// The dense branch.
    pub ergun: Ergun,
    /// The dilute branch.
    pub wen_yu: WenYu,
}

impl GidaspowErgunWenYu {
    /// From the drag entry.
    pub fn from_dict(d: &Dict, residual_alpha_c: f64) -> Result<Self, FoamError> {
        Ok(GidaspowErgunWenYu {
            ergun: Ergun::new(residual_alpha_c),
            wen_yu: WenYu::from_dict(d, residual_alpha_c)?,
        })
    }
}

impl DragModel for GidaspowErgunWenYu {
    fn name(&self) -> &'static str {
        "GidaspowErgunWenYu"
    }
    fn cd_re(&self, alpha_d: f64, re: f64) -> f64 {
        if 1.0 - alpha_d >= 0.8 {
            self.wen_yu.cd_re(alpha_d, re)
        } else {
            self.ergun.cd_re(alpha_d, re)
        }
    }
}
