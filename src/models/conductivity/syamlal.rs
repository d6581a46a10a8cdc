//! `Syamlal`: with η = (1 + e)/2,
//! κ_s = 15 ρ d α √(πΘ) / (4 (41 − 33η)) · [1 + 12/5 η² (4η − 3) α g0
//!       + 16/(15π) (41 − 33η) η α g0]
//! (OpenFOAM writes 41 − 33η = (49 − 33e)/2 and expands the bracket).
//!
//! Source: Syamlal, M., Rogers, W. & O'Brien, T. J. (1993), "MFIX documentation: theory
//! guide", DOE/METC-94/1004. OpenFOAM's `Syamlal` is identical. κ_s → 0 as α → 0.

use super::ConductivityModel;
use std::f64::consts::PI;

/// Syamlal et al. (1993).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Syamlal;

impl ConductivityModel for Syamlal {
    fn name(&self) -> &'static str {
        "Syamlal"
    }
    fn kappa(&self, alpha: f64, theta: f64, g0: f64, rho: f64, d: f64, e: f64) -> f64 {
        let a = alpha.max(0.0);
        let eta = 0.5 * (1.0 + e);
        let q = 41.0 - 33.0 * eta;
        15.0 * rho * d * a * (PI * theta.max(0.0)).sqrt() / (4.0 * q)
            * (1.0
                + 2.4 * eta * eta * (4.0 * eta - 3.0) * a * g0
                + 16.0 / (15.0 * PI) * q * eta * a * g0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::models::test_util::assert_close;

    #[test]
    fn values_match_the_expanded_openfoam_form() {
        // python3 from the module-doc formula, rho = 2500, d = 3e-3, e = 0.9
        let m = Syamlal;
        let k = |a, t, g| m.kappa(a, t, g, 2500.0, 3e-3, 0.9);
        assert_close(k(0.1, 0.01, 1.5), 0.08920443663480096, 1e-13);
        assert_close(k(0.3, 0.1, 4.0), 3.3396247347123555, 1e-13);
        assert_close(k(0.55, 1e-4, 14.45), 1.1225376251658439, 1e-13);
        // OpenFOAM's expanded form, checked at one point against the bracket form
        let (a, t, g, e) = (0.3f64, 0.1f64, 4.0f64, 0.9f64);
        let sp = PI.sqrt();
        let q = 49.0 / 16.0 - 33.0 * e / 16.0;
        let of = 2500.0
            * 3e-3
            * t.sqrt()
            * (2.0 * a * a * g * (1.0 + e) / sp
                + 9.0 / 8.0 * sp * g * 0.25 * (1.0 + e).powi(2) * (2.0 * e - 1.0) * a * a / q
                + 15.0 / 32.0 * sp * a / q);
        assert_close(k(a, t, g), of, 1e-13);
        assert_eq!(k(0.0, 0.01, 1.0), 0.0);
        assert!(k(0.64, 0.01, 14.45).is_finite());
    }
}
