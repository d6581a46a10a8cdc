//! `SyamlalOBrien`: K = 3/4 α_d α_c ρ_c |U_r| / (V_r² d) · C_D(Re/V_r),
//! C_D(Re_s) = (0.63 + 4.8 / √Re_s)² (Dalla Valle), with the terminal-velocity ratio
//! V_r = ½ (A − 0.06 Re + √((0.06 Re)² + 0.12 Re (2B − A) + A²)), A = α_c^4.14,
//! B = 0.8 α_c^1.28 for α_c <= 0.85, α_c^2.65 above (Garside & Al-Dibouni 1977);
//! in C_D Re form (0.63 √Re + 4.8 √V_r)² α_c / V_r², finite at Re = 0.
//!
//! Source: Syamlal, M. & O'Brien, T. J. (1989), "Computer simulation of bubbles in a
//! fluidized bed", AIChE Symp. Ser. 85, 22–31; MFIX theory guide (Syamlal, Rogers & O'Brien
//! 1993), with MFIX's default constants 0.8 and 2.65 (MFIX keywords C1, D1 let them be
//! calibrated; not here). OpenFOAM's `SyamlalOBrien` is identical (it puts α_c = 0.85 in the
//! upper branch; granfoam follows the paper's <=).

use super::DragModel;

/// Syamlal & O'Brien (1989).
#[derive(Debug, Clone, PartialEq)]
pub struct SyamlalOBrien {
    /// residualAlpha of the continuous phase.
    pub residual_alpha_c: f64,
}

impl SyamlalOBrien {
    /// With the continuous phase's residualAlpha (no keywords).
    pub fn new(residual_alpha_c: f64) -> Self {
        SyamlalOBrien { residual_alpha_c }
    }
}

impl DragModel for SyamlalOBrien {
    fn name(&self) -> &'static str {
        "SyamlalOBrien"
    }
    fn cd_re(&self, alpha_d: f64, re: f64) -> f64 {
        let ac = (1.0 - alpha_d).max(self.residual_alpha_c);
        let a = ac.powf(4.14);
        let b = if ac <= 0.85 {
            0.8 * ac.powf(1.28)
        } else {
            ac.powf(2.65)
        };
        let x = 0.06 * re;
        let vr = 0.5 * (a - x + (x * x + 0.12 * re * (2.0 * b - a) + a * a).sqrt());
        (0.63 * re.sqrt() + 4.8 * vr.sqrt()).powi(2) * ac / (vr * vr)
    }
}
