//! `Syamlal`:
//! μ_s = α ρ d √(πΘ) / (6 (3 − e)) · \[1 + 2/5 (1 + e)(3e − 1) α g0\]
//!     + 4/5 α² ρ d g0 (1 + e) √(Θ/π).
//!
//! Source: Syamlal, M., Rogers, W. & O'Brien, T. J. (1993), "MFIX documentation: theory
//! guide", DOE/METC-94/1004 (kinetic + collisional solids viscosity). OpenFOAM's `Syamlal` is
//! identical (as ν = μ/ρ). μ_s → 0 as α → 0.

use super::ViscosityModel;
use std::f64::consts::PI;

/// Syamlal et al. (1993).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Syamlal;

impl ViscosityModel for Syamlal {
    fn name(&self) -> &'static str {
        "Syamlal"
    }
    fn mu(&self, alpha: f64, theta: f64, g0: f64, rho: f64, d: f64, e: f64) -> f64 {
        let sp = PI.sqrt();
        let a = alpha.max(0.0);
        rho * d
            * theta.max(0.0).sqrt()
            * (0.8 * a * a * g0 * (1.0 + e) / sp
                + sp / 15.0 * g0 * (1.0 + e) * (3.0 * e - 1.0) * a * a / (3.0 - e)
                + sp / 6.0 * a / (3.0 - e))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::models::test_util::assert_close;

    #[test]
    fn values_from_the_published_formula() {
        // python3 (MFIX form): a*rho*d*sqrt(T*pi)/(6*(3-e))*(1+0.4*(1+e)*(3*e-1)*a*g0)
        //   + 0.8*a*a*rho*d*g0*(1+e)*sqrt(T/pi); rho = 2500, d = 3e-3, e = 0.9
        let m = Syamlal;
        let mu = |a, t, g| m.mu(a, t, g, 2500.0, 3e-3, 0.9);
        assert_close(mu(0.1, 0.01, 1.5), 0.022242614540636904, 1e-13);
        assert_close(mu(0.3, 0.1, 4.0), 0.9874718515244773, 1e-13);
        assert_close(mu(0.55, 1e-4, 14.45), 0.34652586702232147, 1e-13);
        assert_eq!(mu(0.0, 0.01, 1.0), 0.0);
        assert!(mu(0.64, 0.01, 14.45).is_finite());
    }
}
