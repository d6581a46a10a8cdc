//! `Ergun`: K = 150 α_d² μ_c / (α_c d²) + 1.75 α_d ρ_c |U_r| / d, i.e.
//! C_D Re = 4/3 (150 α_d/α_c + 1.75 Re), α_c (and α_d in the numerator, as OpenFOAM does)
//! floored at the continuous residualAlpha.
//!
//! Source: Ergun, S. (1952), "Fluid flow through packed columns", Chem. Eng. Prog. 48, 89–94,
//! written for the interstitial slip velocity as in Gidaspow (1994), "Multiphase Flow and
//! Fluidization" (β for ε_g < 0.8). Forms with α_c² in the first denominator are for the
//! superficial velocity. OpenFOAM's `Ergun` is identical.

use super::DragModel;

/// Ergun (1952).
#[derive(Debug, Clone, PartialEq)]
pub struct Ergun {
    /// residualAlpha of the continuous phase.
    pub residual_alpha_c: f64,
}

impl Ergun {
    /// With the continuous phase's residualAlpha (no keywords).
    pub fn new(residual_alpha_c: f64) -> Self {
        Ergun { residual_alpha_c }
    }
}

impl DragModel for Ergun {
    fn name(&self) -> &'static str {
        "Ergun"
    }
    fn cd_re(&self, alpha_d: f64, re: f64) -> f64 {
        let ac = (1.0 - alpha_d).max(self.residual_alpha_c);
        let ad = alpha_d.max(self.residual_alpha_c);
        4.0 / 3.0 * (150.0 * ad / ac + 1.75 * re)
    }
}
