//! `HrenyaSinclair` (coefficient `L` \[m\], in `HrenyaSinclairCoeffs` or kineticTheoryCoeffs):
//! with the mean-free-path factor λ = 1 + d / (6√2 (α + 10⁻⁵) L),
//! μ_s = ρ d √Θ [4/5 α² g0 (1+e)/√π + 1/15 √π g0 (1+e)(3e−1) α²/(3−e)
//!       + 1/6 √π α (λ/2 + (3e−1)/4) / ((3−e) λ/2) + 10/96 √π / ((1+e)(3−e)/2 g0 λ)].
//!
//! Source: Hrenya, C. M. & Sinclair, J. L. (1997), "Effects of particle-phase turbulence in
//! gas-solid flows", AIChE J. 43(4), 853–869: the kinetic part of the viscosity of Lun et al.
//! (1984) with the mean free path limited by a length L of the system. The formula above is
//! OpenFOAM's (it cites van Wachem's thesis, Table 3.2); the original paper was not available
//! here. Checked: for L → ∞ (λ = 1) it reduces exactly to the viscosity of Lun et al. (1984),
//! μ_dil/(η(2−η) g0) (1 + 8/5 η α g0)(1 + 8/5 η(3η−2) α g0) + 3/5 η μ_b with η = (1+e)/2,
//! μ_dil = 5/96 ρ d √(πΘ), μ_b = 256/(5π) μ_dil α² g0 (test below). The 10⁻⁵ in λ is
//! OpenFOAM's guard against α = 0.

use super::ViscosityModel;
use crate::io::foam::{Dict, FoamError};
use crate::models::coeffs;
use std::f64::consts::PI;

/// Hrenya & Sinclair (1997).
#[derive(Debug, Clone, PartialEq)]
pub struct HrenyaSinclair {
    /// Characteristic length L \[m\] limiting the mean free path.
    pub l: f64,
}

/// λ = 1 + d / (6√2 (α + 10⁻⁵) L), shared with the conductivity model.
pub fn mean_free_path_factor(alpha: f64, d: f64, l: f64) -> f64 {
    1.0 + d / (6.0 * 2f64.sqrt() * (alpha.max(0.0) + 1e-5)) / l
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

impl ViscosityModel for HrenyaSinclair {
    fn name(&self) -> &'static str {
        "HrenyaSinclair"
    }
    fn mu(&self, alpha: f64, theta: f64, g0: f64, rho: f64, d: f64, e: f64) -> f64 {
        let sp = PI.sqrt();
        let a = alpha.max(0.0);
        let lam = mean_free_path_factor(a, d, self.l);
        rho * d
            * theta.max(0.0).sqrt()
            * (0.8 * a * a * g0 * (1.0 + e) / sp
                + sp / 15.0 * g0 * (1.0 + e) * (3.0 * e - 1.0) * a * a / (3.0 - e)
                + sp / 6.0 * a * (0.5 * lam + 0.25 * (3.0 * e - 1.0)) / (0.5 * (3.0 - e) * lam)
                + 10.0 / 96.0 * sp / ((1.0 + e) * 0.5 * (3.0 - e) * g0 * lam))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::models::test_util::{assert_close, dict};

    #[test]
    fn large_l_is_lun_et_al() {
        // python3, Lun et al. (1984) in MFIX's form (module doc), rho = 2500, d = 3e-3,
        // e = 0.9, (a, T, g0) as below
        let m = HrenyaSinclair { l: 1e12 };
        let mu = |a, t, g| m.mu(a, t, g, 2500.0, 3e-3, 0.9);
        assert_close(mu(0.1, 0.01, 1.5), 0.07748372270717317, 1e-9);
        assert_close(mu(0.3, 0.1, 4.0), 1.1274210369715054, 1e-9);
        assert_close(mu(0.55, 1e-4, 14.45), 0.35193848792068483, 1e-9);
    }

    #[test]
    fn finite_l() {
        // python3, the formula of the module doc with L = 0.01, same inputs
        let m = HrenyaSinclair { l: 0.01 };
        let mu = |a, t, g| m.mu(a, t, g, 2500.0, 3e-3, 0.9);
        assert_close(mu(0.1, 0.01, 1.5), 0.06305559714110869, 1e-13);
        assert_close(mu(0.3, 0.1, 4.0), 1.1126671243685067, 1e-13);
        assert_close(mu(0.55, 1e-4, 14.45), 0.35161157234456153, 1e-13);
        // limits: finite at alpha = 0 and at alpha_max
        assert!(mu(0.0, 0.01, 1.0).is_finite() && mu(0.64, 0.01, 14.45).is_finite());
    }

    #[test]
    fn l_is_read_and_checked() {
        let d = dict("viscosityModel HrenyaSinclair; HrenyaSinclairCoeffs { L 0.05; }");
        assert_eq!(HrenyaSinclair::from_dict(&d).unwrap().l, 0.05);
        let err = HrenyaSinclair::from_dict(&dict("viscosityModel HrenyaSinclair;"))
            .unwrap_err()
            .to_string();
        assert!(err.contains("'L'"), "{err}");
        let err = HrenyaSinclair::from_dict(&dict("L -1;"))
            .unwrap_err()
            .to_string();
        assert!(err.contains("'L' must be positive"), "{err}");
    }
}
