//! `HrenyaSinclair` (coefficient `L` \[m\], in `HrenyaSinclairCoeffs` or kineticTheoryCoeffs):
//! with λ = 1 + d / (6√2 (α + 10⁻⁵) L) and q = (49 − 33e)/16,
//! κ_s = ρ d √Θ [2 α² g0 (1+e)/√π + 9/32 √π g0 (1+e)² (2e−1) α²/q
//!       + 15/16 √π α (e²/2 + e/4 − 3/4 + λ)/(q λ) + 25/64 √π/((1+e) q λ g0)].
//!
//! Source: Hrenya, C. M. & Sinclair, J. L. (1997), AIChE J. 43(4), 853–869, as written in
//! OpenFOAM (van Wachem's thesis, Table 3.3); the original paper was not available here.
//! Checked: for L → ∞ it reduces exactly to the conductivity of Lun et al. (1984) in MFIX's
//! form, κ_dil \[(1/g0 + 12/5 η α)(1 + 12/5 η² (4η−3) α g0) + 64/(25π)(41−33η)(η α)² g0\],
//! κ_dil = 75 ρ d √(πΘ)/(48 η (41 − 33η)), η = (1+e)/2 (test below).

use super::ConductivityModel;
use crate::io::foam::{Dict, FoamError};
use crate::models::coeffs;
use crate::models::viscosity::hrenya_sinclair::mean_free_path_factor;
use std::f64::consts::PI;

/// Hrenya & Sinclair (1997).
#[derive(Debug, Clone, PartialEq)]
pub struct HrenyaSinclair {
    /// Characteristic length L \[m\] limiting the mean free path.
    pub l: f64,
}

impl HrenyaSinclair {
    /// `L` (required, > 0) from `HrenyaSinclairCoeffs` or `d` (kineticTheoryCoeffs).
    pub fn from_dict(d: &Dict) -> Result<Self, FoamError> {
        let c = coeffs::coeffs_dict(d, "HrenyaSinclair");
        Ok(HrenyaSinclair {
            l: coeffs::req(c, "L", coeffs::positive, "positive (a length in m)")?,
        })
    }
}

impl ConductivityModel for HrenyaSinclair {
    fn name(&self) -> &'static str {
        "HrenyaSinclair"
    }
    fn kappa(&self, alpha: f64, theta: f64, g0: f64, rho: f64, d: f64, e: f64) -> f64 {
        let sp = PI.sqrt();
        let a = alpha.max(0.0);
        let lam = mean_free_path_factor(a, d, self.l);
        let q = (49.0 - 33.0 * e) / 16.0;
        rho * d
            * theta.max(0.0).sqrt()
            * (2.0 * a * a * g0 * (1.0 + e) / sp
                + 9.0 / 32.0 * sp * g0 * (1.0 + e).powi(2) * (2.0 * e - 1.0) * a * a / q
                + 15.0 / 16.0 * sp * a * (0.5 * e * e + 0.25 * e - 0.75 + lam) / (q * lam)
                + 25.0 / 64.0 * sp / ((1.0 + e) * q * lam * g0))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::models::test_util::assert_close;

    #[test]
    fn large_l_is_lun_et_al() {
        // python3, Lun et al. (1984) in MFIX's form (module doc), rho = 2500, d = 3e-3, e = 0.9
        let m = HrenyaSinclair { l: 1e12 };
        let k = |a, t, g| m.kappa(a, t, g, 2500.0, 3e-3, 0.9);
        assert_close(k(0.1, 0.01, 1.5), 0.27951242475800087, 1e-9);
        assert_close(k(0.3, 0.1, 4.0), 3.891201266707828, 1e-9);
        assert_close(k(0.55, 1e-4, 14.45), 1.145698765712693, 1e-9);
    }

    #[test]
    fn finite_l() {
        // python3, OpenFOAM's form (module doc) with L = 0.01, same inputs
        let m = HrenyaSinclair { l: 0.01 };
        let k = |a, t, g| m.kappa(a, t, g, 2500.0, 3e-3, 0.9);
        assert_close(k(0.1, 0.01, 1.5), 0.24329926574060282, 1e-13);
        assert_close(k(0.3, 0.1, 4.0), 3.88471743330374, 1e-13);
        assert_close(k(0.55, 1e-4, 14.45), 1.146015915198535, 1e-13);
        assert!(k(0.0, 0.01, 1.0).is_finite() && k(0.64, 0.01, 14.45).is_finite());
    }
}
