//! `SyamlalRogersOBrien`: p_s = 2 (1 + e) ρ α² g0 Θ  (collisional part only);
//! ∂p_s/∂α = ρ Θ (1 + e) α (4 g0 + 2 α dg0/dα).
//!
//! Source: Syamlal, M., Rogers, W. & O'Brien, T. J. (1993), "MFIX documentation: theory
//! guide", DOE/METC-94/1004, eq. for P_s = K1 ε_s² Θ with K1 = 2 (1 + e) ρ_s g0: the kinetic
//! term ρ α Θ is left out (dense-flow form). OpenFOAM's `SyamlalRogersOBrien` is identical.

use super::GranularPressureModel;

/// Syamlal, Rogers & O'Brien (1993).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SyamlalRogersOBrien;

impl GranularPressureModel for SyamlalRogersOBrien {
    fn name(&self) -> &'static str {
        "SyamlalRogersOBrien"
    }
    fn coeff(&self, alpha: f64, g0: f64, rho: f64, e: f64) -> f64 {
        2.0 * rho * (1.0 + e) * alpha * alpha * g0
    }
    fn coeff_prime(&self, alpha: f64, g0: f64, g0_prime: f64, rho: f64, e: f64) -> f64 {
        rho * alpha * (1.0 + e) * (4.0 * g0 + 2.0 * g0_prime * alpha)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::models::radial::{LunSavage, RadialModel, SinclairJackson};
    use crate::models::test_util::{assert_close, fd_check};

    #[test]
    fn values_from_the_published_formula() {
        // python3, rho = 2500, e = 0.9: 2*(1+e)*rho*g0*a*a*T
        // (a, T, g0) = (0.1, 0.01, 1.5), (0.3, 0.1, 4.0), (0.55, 1e-4, 14.45)
        let m = SyamlalRogersOBrien;
        assert_close(m.pressure(0.1, 0.01, 1.5, 2500.0, 0.9), 1.425, 1e-14);
        assert_close(m.pressure(0.3, 0.1, 4.0, 2500.0, 0.9), 342.0, 1e-14);
        assert_close(
            m.pressure(0.55, 1e-4, 14.45, 2500.0, 0.9),
            4.15256875,
            1e-14,
        );
        assert_eq!(m.pressure(0.0, 0.1, 1.0, 2500.0, 0.9), 0.0);
        assert_eq!(m.pressure_prime(0.0, 0.1, 1.0, 2.5, 2500.0, 0.9), 0.0);
    }

    #[test]
    fn derivative_matches_finite_differences() {
        let sj = SinclairJackson::new(0.5, 0.62);
        let ls = LunSavage::new(0.5, 0.62);
        let radials: [&dyn RadialModel; 2] = [&sj, &ls];
        for g in radials {
            for a in [0.05, 0.2, 0.4, 0.58] {
                let p = |x: f64| SyamlalRogersOBrien.pressure(x, 0.02, g.g0(x), 2500.0, 0.8);
                let dp = SyamlalRogersOBrien.pressure_prime(
                    a,
                    0.02,
                    g.g0(a),
                    g.g0_prime(a),
                    2500.0,
                    0.8,
                );
                fd_check(p, dp, a, 1e-6);
            }
        }
    }
}
