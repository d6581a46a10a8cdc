//! `CarnahanStarling`: g0 = (1 − α/2) / (1 − α)³
//! (= 1/(1 − α) + 3α/(2(1 − α)²) + α²/(2(1 − α)³), the form OpenFOAM writes);
//! dg0/dα = (5/2 − α) / (1 − α)⁴.
//!
//! Source: Carnahan, N. F. & Starling, K. E. (1969), "Equation of state for nonattracting
//! rigid spheres", J. Chem. Phys. 51, 635–636. Singular only at α = 1, so finite at α_max;
//! it does not use alphaMax or alphaMinFriction (neither does OpenFOAM's). α is clamped at 0
//! from below.

use super::RadialModel;

/// Carnahan & Starling (1969).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CarnahanStarling;

impl RadialModel for CarnahanStarling {
    fn name(&self) -> &'static str {
        "CarnahanStarling"
    }
    fn g0(&self, alpha: f64) -> f64 {
        let a = alpha.max(0.0);
        (1.0 - 0.5 * a) / (1.0 - a).powi(3)
    }
    fn g0_prime(&self, alpha: f64) -> f64 {
        let a = alpha.max(0.0);
        (2.5 - a) / (1.0 - a).powi(4)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::models::test_util::{assert_close, fd_check};

    #[test]
    fn values_from_the_published_formula() {
        let m = CarnahanStarling;
        // python3: (1-a/2)/(1-a)**3 for a = 0.1, 0.3, 0.5, 0.6
        assert_close(m.g0(0.1), 1.3031550068587103, 1e-14);
        assert_close(m.g0(0.3), 2.4781341107871726, 1e-14);
        assert_close(m.g0(0.5), 6.0, 1e-14);
        assert_close(m.g0(0.6), 10.937499999999996, 1e-14);
        // limits: g0(0) = 1, g0'(0) = 5/2; finite at alpha_max = 0.64
        assert_close(m.g0(0.0), 1.0, 0.0);
        assert_close(m.g0_prime(0.0), 2.5, 0.0);
        assert!(m.g0(0.64).is_finite());
    }

    #[test]
    fn derivative_matches_finite_differences() {
        let m = CarnahanStarling;
        for a in [0.01, 0.1, 0.3, 0.5, 0.63] {
            fd_check(|x| m.g0(x), m.g0_prime(a), a, 1e-6);
        }
    }
}
