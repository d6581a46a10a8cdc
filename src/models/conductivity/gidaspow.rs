//! `Gidaspow`:
//! κ_s = 150 ρ d √(πΘ) / (384 (1 + e) g0) · \[1 + 6/5 α g0 (1 + e)\]²
//!     + 2 α² ρ d g0 (1 + e) √(Θ/π)
//! (expanded: ρ d √Θ [2 α² g0 (1+e)/√π + 9/16 √π g0 (1+e) α² + 15/16 √π α
//! + 25/64 √π/((1+e) g0)], the form OpenFOAM writes).
//!
//! Source: Gidaspow, D. (1994), "Multiphase Flow and Fluidization", Academic Press, ch. 9
//! (2 κ_dil/((1+e) g0) \[1 + 6/5 (1+e) g0 α\]² with κ_dil = 75/384 ρ d √(πΘ)). OpenFOAM's
//! `Gidaspow` is identical. Dilute limit κ_s → 25/64 √π ρ d √Θ/((1+e) g0) > 0 as α → 0.

use super::ConductivityModel;
use std::f64::consts::PI;

/// Gidaspow (1994).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Gidaspow;

impl ConductivityModel for Gidaspow {
    fn name(&self) -> &'static str {
        "Gidaspow"
    }
    fn kappa(&self, alpha: f64, theta: f64, g0: f64, rho: f64, d: f64, e: f64) -> f64 {
        let sp = PI.sqrt();
        let a = alpha.max(0.0);
        rho * d
            * theta.max(0.0).sqrt()
            * (2.0 * a * a * g0 * (1.0 + e) / sp
                + 9.0 / 16.0 * sp * g0 * (1.0 + e) * a * a
                + 15.0 / 16.0 * sp * a
                + 25.0 / 64.0 * sp / ((1.0 + e) * g0))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::models::test_util::assert_close;

    #[test]
    fn values_from_the_published_formula() {
        // python3 (book form): 150*rho*d*sqrt(pi*T)/(384*(1+e)*g0)*(1+1.2*a*g0*(1+e))**2
        //   + 2*a*a*rho*d*g0*(1+e)*sqrt(T/pi); rho = 2500, d = 3e-3, e = 0.9
        let m = Gidaspow;
        let k = |a, t, g| m.kappa(a, t, g, 2500.0, 3e-3, 0.9);
        assert_close(k(0.1, 0.01, 1.5), 0.35225701353118577, 1e-13);
        assert_close(k(0.3, 0.1, 4.0), 4.846268570293651, 1e-13);
        assert_close(k(0.55, 1e-4, 14.45), 1.3943062387663914, 1e-13);
        // limits: the dilute value at alpha = 0 (python3: 25/64*sqrt(pi)*2500*3e-3*0.1/1.9)
        assert_close(k(0.0, 0.01, 1.0), 0.2733018890170923, 1e-13);
        assert_eq!(k(0.3, 0.0, 4.0), 0.0);
        assert!(k(0.64, 0.01, 14.45).is_finite());
    }
}
