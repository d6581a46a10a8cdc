//! `Gidaspow`:
//! μ_s = 4/5 α² ρ d g0 (1 + e) √(Θ/π)
//!     + 10 ρ d √(πΘ) / (96 (1 + e) g0) · \[1 + 4/5 g0 α (1 + e)\]²
//! (expanded: ρ d √Θ [4/5 α² g0 (1+e)/√π + 1/15 √π g0 (1+e) α² + 1/6 √π α
//! + 10/96 √π/((1+e) g0)], the form OpenFOAM writes).
//!
//! Source: Gidaspow, D. (1994), "Multiphase Flow and Fluidization", Academic Press, ch. 9
//! (solids viscosity, kinetic part 2 μ_dil/((1+e) g0) \[1 + 4/5 (1+e) g0 α\]² with
//! μ_dil = 5/96 ρ d √(πΘ)). OpenFOAM's `Gidaspow` is identical (as ν = μ/ρ). Note the
//! dilute limit: μ_s → 10/96 √π ρ d √Θ/((1+e) g0) > 0 as α → 0 (the mixture-weighted form
//! keeps the dilute-gas viscosity).

use super::ViscosityModel;
use std::f64::consts::PI;

/// Gidaspow (1994).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Gidaspow;

impl ViscosityModel for Gidaspow {
    fn name(&self) -> &'static str {
        "Gidaspow"
    }
    fn mu(&self, alpha: f64, theta: f64, g0: f64, rho: f64, d: f64, e: f64) -> f64 {
        let sp = PI.sqrt();
        let a = alpha.max(0.0);
        rho * d
            * theta.max(0.0).sqrt()
            * (0.8 * a * a * g0 * (1.0 + e) / sp
                + sp / 15.0 * g0 * (1.0 + e) * a * a
                + sp / 6.0 * a
                + 10.0 / 96.0 * sp / ((1.0 + e) * g0))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::models::test_util::assert_close;

    #[test]
    fn values_from_the_published_formula() {
        // python3 (book form): 0.8*a*a*rho*d*g0*(1+e)*sqrt(T/pi)
        //   + 10*rho*d*sqrt(pi*T)/(96*(1+e)*g0)*(1+0.8*g0*a*(1+e))**2
        // rho = 2500, d = 3e-3, e = 0.9; (a, T, g0) as below
        let m = Gidaspow;
        let mu = |a, t, g| m.mu(a, t, g, 2500.0, 3e-3, 0.9);
        assert_close(mu(0.1, 0.01, 1.5), 0.08291606424445348, 1e-13);
        assert_close(mu(0.3, 0.1, 4.0), 1.1916995046928667, 1e-13);
        assert_close(mu(0.55, 1e-4, 14.45), 0.36743267233942783, 1e-13);
        // limits: finite (dilute value) at alpha = 0, zero at Theta = 0, finite at alpha_max
        assert_close(
            mu(0.0, 0.01, 1.0),
            10.0 / 96.0 * PI.sqrt() * 2500.0 * 3e-3 * 0.1 / 1.9,
            1e-14,
        );
        assert_eq!(mu(0.3, 0.0, 4.0), 0.0);
        assert!(mu(0.64, 0.01, 14.45).is_finite());
    }
}
