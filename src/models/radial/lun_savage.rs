//! `LunSavage`: g0 = (1 − α/α_max)^(−5/2 α_max); dg0/dα = 5/2 (1 − α/α_max)^(−5/2 α_max − 1).
//!
//! Source: Lun, C. K. K. & Savage, S. B. (1986), "The effects of an impact velocity dependent
//! coefficient of restitution on stresses developed by sheared granular materials", Acta
//! Mechanica 63, 15–44.
//!
//! Singular at α_max. OpenFOAM's `LunSavage` does not clip (it returns inf/NaN at and beyond
//! alphaMax); granfoam freezes it above alphaMinFriction as OpenFOAM does for
//! `SinclairJackson` (derivative 0 there), leaving the packing limit to the frictional model.
//! This differs from OpenFOAM for alphaMinFriction < α < alphaMax.

use super::RadialModel;

/// Lun & Savage (1986), clipped at alphaMinFriction.
#[derive(Debug, Clone, PartialEq)]
pub struct LunSavage {
    /// α above which g0 is frozen (alphaMinFriction).
    pub alpha_min_friction: f64,
    /// Packing limit α_max.
    pub alpha_max: f64,
}

impl LunSavage {
    /// With kineticTheoryCoeffs' alphaMinFriction and alphaMax.
    pub fn new(alpha_min_friction: f64, alpha_max: f64) -> Self {
        LunSavage {
            alpha_min_friction,
            alpha_max,
        }
    }
}

impl RadialModel for LunSavage {
    fn name(&self) -> &'static str {
        "LunSavage"
    }
    fn g0(&self, alpha: f64) -> f64 {
        let a = alpha.clamp(0.0, self.alpha_min_friction);
        (1.0 - a / self.alpha_max).powf(-2.5 * self.alpha_max)
    }
    fn g0_prime(&self, alpha: f64) -> f64 {
        if alpha > self.alpha_min_friction {
            return 0.0;
        }
        let a = alpha.max(0.0);
        2.5 * (1.0 - a / self.alpha_max).powf(-2.5 * self.alpha_max - 1.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::models::test_util::{assert_close, fd_check};

    #[test]
    fn values_from_the_published_formula() {
        let m = LunSavage::new(0.5, 0.62);
        // python3: (1-a/0.62)**(-2.5*0.62) for a = 0.1, 0.3, 0.45, 0.5
        assert_close(m.g0(0.1), 1.3134148917340196, 1e-13);
        assert_close(m.g0(0.3), 2.7875627492660064, 1e-13);
        assert_close(m.g0(0.45), 7.430384548137975, 1e-13);
        assert_close(m.g0(0.5), 12.749001944127118, 1e-13);
        // limits: g0(0) = 1; at and beyond alpha_max finite (frozen at alphaMinFriction)
        assert_close(m.g0(0.0), 1.0, 0.0);
        assert_close(m.g0(0.62), m.g0(0.5), 0.0);
        assert!(m.g0(0.7).is_finite());
        assert_eq!(m.g0_prime(0.62), 0.0);
    }

    #[test]
    fn derivative_matches_finite_differences() {
        let m = LunSavage::new(0.5, 0.62);
        for a in [0.01, 0.1, 0.3, 0.45, 0.55] {
            fd_check(|x| m.g0(x), m.g0_prime(a), a, 1e-6);
        }
    }
}
