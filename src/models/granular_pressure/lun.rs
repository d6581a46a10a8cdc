//! `Lun`: p_s = ρ α Θ \[1 + 2(1 + e) α g0\]  (kinetic + collisional);
//! ∂p_s/∂α = ρ Θ \[1 + (1 + e) α (4 g0 + 2 α dg0/dα)\].
//!
//! Source: Lun, C. K. K., Savage, S. B., Jeffrey, D. J. & Chepurniy, N. (1984), "Kinetic
//! theories for granular flow: inelastic particles in Couette flow and slightly inelastic
//! particles in a general flowfield", J. Fluid Mech. 140, 223–256. Written there (and in
//! MFIX) as ρ α Θ (1 + 4 η α g0) with η = (1 + e)/2: the same. OpenFOAM's `Lun` is identical.

use super::GranularPressureModel;

/// Lun et al. (1984).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Lun;

impl GranularPressureModel for Lun {
    fn name(&self) -> &'static str {
        "Lun"
    }
    fn coeff(&self, alpha: f64, g0: f64, rho: f64, e: f64) -> f64 {
        rho * alpha * (1.0 + 2.0 * (1.0 + e) * alpha * g0)
    }
    fn coeff_prime(&self, alpha: f64, g0: f64, g0_prime: f64, rho: f64, e: f64) -> f64 {
        rho * (1.0 + alpha * (1.0 + e) * (4.0 * g0 + 2.0 * g0_prime * alpha))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::models::radial::{CarnahanStarling, RadialModel, SinclairJackson};
    use crate::models::test_util::{assert_close, fd_check};

    #[test]
    fn values_from_the_published_formula() {
        // python3, eta = (1+e)/2, rho = 2500, e = 0.9: rho*a*(1+4*eta*a*g0)*T
        // (a, T, g0) = (0.1, 0.01, 1.5), (0.3, 0.1, 4.0), (0.55, 1e-4, 14.45)
        let m = Lun;
        assert_close(
            m.pressure(0.1, 0.01, 1.5, 2500.0, 0.9),
            3.9250000000000003,
            1e-14,
        );
        assert_close(m.pressure(0.3, 0.1, 4.0, 2500.0, 0.9), 417.0, 1e-14);
        assert_close(
            m.pressure(0.55, 1e-4, 14.45, 2500.0, 0.9),
            4.2900687500000005,
            1e-14,
        );
        // alpha -> 0: p -> 0, dp/dalpha -> rho Theta (ideal gas of particles)
        assert_eq!(m.pressure(0.0, 0.1, 1.0, 2500.0, 0.9), 0.0);
        assert_close(
            m.pressure_prime(0.0, 0.1, 1.0, 2.5, 2500.0, 0.9),
            250.0,
            1e-14,
        );
    }

    #[test]
    fn derivative_matches_finite_differences() {
        let sj = SinclairJackson::new(0.5, 0.62);
        let cs = CarnahanStarling;
        let radials: [&dyn RadialModel; 2] = [&sj, &cs];
        for g in radials {
            for a in [0.05, 0.2, 0.4, 0.58] {
                let p = |x: f64| Lun.pressure(x, 0.02, g.g0(x), 2500.0, 0.8);
                let dp = Lun.pressure_prime(a, 0.02, g.g0(a), g.g0_prime(a), 2500.0, 0.8);
                fd_check(p, dp, a, 1e-6);
            }
        }
    }
}
