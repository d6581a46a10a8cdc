//! `SinclairJackson`: g0 = 1 / (1 − (α/α_max)^(1/3)).
//!
//! Source: Sinclair, J. L. & Jackson, R. (1989), "Gas-particle flow in a vertical pipe with
//! particle-particle interactions", AIChE J. 35(9), 1473–1486 (after Bagnold / Ogawa et al.).
//!
//! As published g0 is singular at α_max. OpenFOAM's `SinclairJackson` evaluates it at
//! min(α, alphaMinFriction), so g0 is bounded and the packing limit is left to the frictional
//! model; granfoam does the same. Derivative: granfoam returns the derivative of the clipped
//! function, 0 above alphaMinFriction; OpenFOAM's `g0prime` instead evaluates the unclipped
//! derivative at the clipped α (and at max(α, 1e-3) from below), so its pPrime is larger
//! there. With x = (α/α_max)^(1/3), dg0/dα = 1 / (3 α_max x² (1 − x)²), which is infinite at
//! α → 0 (like α^(−2/3)); it is evaluated at max(α, 1e-6), which keeps α² dg0/dα → 0 finite.

use super::RadialModel;

/// Floor of α in the derivative (dg0/dα ~ α^(−2/3) at 0).
pub const ALPHA_FLOOR: f64 = 1e-6;

/// Sinclair & Jackson (1989), clipped at alphaMinFriction as in OpenFOAM.
#[derive(Debug, Clone, PartialEq)]
pub struct SinclairJackson {
    /// α above which g0 is frozen (alphaMinFriction).
    pub alpha_min_friction: f64,
    /// Packing limit α_max.
    pub alpha_max: f64,
}

impl SinclairJackson {
    /// With kineticTheoryCoeffs' alphaMinFriction and alphaMax.
    pub fn new(alpha_min_friction: f64, alpha_max: f64) -> Self {
        SinclairJackson {
            alpha_min_friction,
            alpha_max,
        }
    }
}

impl RadialModel for SinclairJackson {
    fn name(&self) -> &'static str {
        "SinclairJackson"
    }
    fn g0(&self, alpha: f64) -> f64 {
        let a = alpha.clamp(0.0, self.alpha_min_friction);
        1.0 / (1.0 - (a / self.alpha_max).cbrt())
    }
    fn g0_prime(&self, alpha: f64) -> f64 {
        if alpha > self.alpha_min_friction {
            return 0.0;
        }
        let x = (alpha.max(ALPHA_FLOOR) / self.alpha_max).cbrt();
        1.0 / (3.0 * self.alpha_max * (x * (1.0 - x)).powi(2))
    }
    /// From g0 = 1/(1 − x): x = 1 − 1/g0 (no second cube root) where α is neither clipped
    /// nor below the floor.
    fn g0_prime_with(&self, alpha: f64, g0: f64) -> f64 {
        if alpha > self.alpha_min_friction {
            return 0.0;
        }
        if alpha < ALPHA_FLOOR {
            return self.g0_prime(alpha);
        }
        let x = 1.0 - 1.0 / g0;
        1.0 / (3.0 * self.alpha_max * (x * (1.0 - x)).powi(2))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::models::test_util::{assert_close, fd_check};

    #[test]
    fn values_from_the_published_formula() {
        let m = SinclairJackson::new(0.5, 0.62);
        // python3: 1/(1-(a/0.62)**(1/3)) for a = 0.1, 0.3, 0.45; a = 0.6 -> clipped at 0.5
        assert_close(m.g0(0.1), 2.1946138921088085, 1e-13);
        assert_close(m.g0(0.3), 4.652735264151962, 1e-13);
        assert_close(m.g0(0.45), 9.870095605021833, 1e-13);
        assert_close(m.g0(0.6), m.g0(0.5), 0.0);
        assert_close(m.g0(0.5), 14.452238387875495, 1e-13);
        // alpha -> 0: g0 -> 1; alpha -> alpha_max (and beyond): finite (clipped)
        assert_close(m.g0(0.0), 1.0, 0.0);
        assert!(m.g0(0.62).is_finite() && m.g0(0.7).is_finite());
        assert_eq!(m.g0_prime(0.62), 0.0);
        assert!(m.g0_prime(0.0).is_finite());
        assert_eq!(m.g0_prime(0.0) * 0.0f64.powi(2), 0.0);
    }

    #[test]
    fn derivative_matches_finite_differences() {
        let m = SinclairJackson::new(0.5, 0.62);
        for a in [0.01, 0.1, 0.3, 0.45, 0.55] {
            fd_check(|x| m.g0(x), m.g0_prime(a), a, 1e-6);
        }
    }

    #[test]
    fn derivative_from_g0_is_the_derivative() {
        let m = SinclairJackson::new(0.5, 0.62);
        for a in [0.0, 5e-7, 1e-6, 1e-5, 0.01, 0.1, 0.3, 0.45, 0.5, 0.55, 0.7] {
            let (d, dw) = (m.g0_prime(a), m.g0_prime_with(a, m.g0(a)));
            assert!((d - dw).abs() <= 1e-11 * d.abs(), "{a}: {d} {dw}");
        }
    }
}
