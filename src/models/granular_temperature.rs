//! The pieces of the granular-temperature (Θ) equation that are closures, as the solver
//! calls them; the transport, production by the stress and conduction terms are assembled by
//! the solver. OpenFOAM's kineticTheoryModel (after van Wachem's thesis, eq. 3.20–3.25) solves
//!
//! 3/2 \[∂(αρΘ)/∂t + ∇·(αρUΘ)\] = ∇·(κ ∇Θ) + (−p_s I + τ) : ∇U − γ − J₁ + J₂,
//!
//! with, per unit mixture volume:
//!
//! - collisional dissipation γ = 12 (1 − e²) α² ρ g0 Θ^(3/2) / (d √π)
//!   (Lun et al. 1984; Gidaspow 1994, ch. 9); [`dissipation`], and the
//!   coefficient γ/Θ that OpenFOAM treats implicitly with α² floored at `residualAlpha`,
//!   [`dissipation_coeff`];
//! - bulk viscosity λ = 4/3 α² ρ d g0 (1 + e) √(Θ/π) (Lun et al. 1984); [`bulk_viscosity`]
//!   (OpenFOAM's `lambda` is λ/ρ);
//! - drag damping J₁ = 3 K Θ, [`drag_damping_coeff`] = 3K, and the slip production
//!   J₂ = K² d |U_s − U_g|² / (4 α ρ √π (√Θ + √Θ_small)), Θ_small = 10⁻⁶ m²/s², α floored
//!   at `residualAlpha` ([`drag_slip_production`]; Gidaspow 1994 / van Wachem 2000 eq. 3.25,
//!   the Θ_small guard is OpenFOAM's). MFIX and Koch (1990) use other slip-production forms.
//!
//! The algebraic local-equilibrium Θ (`equilibrium on`) is [`equilibrium_theta`].
//!
//! Sources: Lun, Savage, Jeffrey & Chepurniy (1984), J. Fluid Mech. 140, 223–256; Gidaspow,
//! D. (1994), "Multiphase Flow and Fluidization", ch. 9; van Wachem, B. G. M. (2000), PhD
//! thesis, TU Delft, ch. 3–4.

use std::f64::consts::PI;

/// OpenFOAM's upper limit of Θ \[m²/s²\] (`Theta_.min(100)`); the lower limit is 0.
pub const THETA_MAX: f64 = 100.0;
/// OpenFOAM's Θ_small \[m²/s²\] of the slip-production term.
pub const THETA_SMALL: f64 = 1e-6;

/// Collisional dissipation rate γ \[W/m³\] = 12 (1 − e²) α² ρ g0 Θ^(3/2) / (d √π).
pub fn dissipation(alpha: f64, theta: f64, g0: f64, rho: f64, d: f64, e: f64) -> f64 {
    let t = theta.max(0.0);
    12.0 * (1.0 - e * e) * alpha * alpha * rho * g0 * t * t.sqrt() / (d * PI.sqrt())
}

/// γ/Θ \[kg/(m³ s)\] with α² floored at `residual_alpha`, the implicit coefficient of
/// OpenFOAM's Θ equation (`gammaCoeff`).
pub fn dissipation_coeff(
    alpha: f64,
    theta: f64,
    g0: f64,
    rho: f64,
    d: f64,
    e: f64,
    residual_alpha: f64,
) -> f64 {
    12.0 * (1.0 - e * e) * (alpha * alpha).max(residual_alpha) * rho * g0 * theta.max(0.0).sqrt()
        / (d * PI.sqrt())
}

/// Bulk viscosity λ \[Pa s\] = 4/3 α² ρ d g0 (1 + e) √(Θ/π).
pub fn bulk_viscosity(alpha: f64, theta: f64, g0: f64, rho: f64, d: f64, e: f64) -> f64 {
    4.0 / 3.0 * alpha * alpha * rho * d * g0 * (1.0 + e) * (theta.max(0.0) / PI).sqrt()
}

/// 3K \[kg/(m³ s)\]: the drag damping J₁ = 3KΘ divided by Θ (implicit).
pub fn drag_damping_coeff(k: f64) -> f64 {
    3.0 * k
}

/// J₂ \[W/m³\] = K² d |U_r|² / (4 max(α, residualAlpha) ρ √π (√Θ + √Θ_small)).
pub fn drag_slip_production(
    k: f64,
    alpha: f64,
    theta: f64,
    rho: f64,
    d: f64,
    slip: f64,
    residual_alpha: f64,
) -> f64 {
    0.25 * k * k * d * slip * slip
        / (alpha.max(residual_alpha)
            * rho
            * PI.sqrt()
            * (theta.max(0.0).sqrt() + THETA_SMALL.sqrt()))
}

/// Algebraic equilibrium Θ \[m²/s²\] (`equilibrium on`), as OpenFOAM's kineticTheoryModel
/// computes it (van Wachem 2000, eq. 4.14): production by the stress equals dissipation,
///
/// −p_s tr D + 2μ D:D + (λ − 2/3 μ)(tr D)² = γ,
///
/// with p_s = (ρα + K₁α²)Θ (Lun's pressure, K₁ = 2(1+e)ρ g0), μ = K₃ α √Θ (Syamlal's
/// viscosity, *whatever viscosityModel is selected*), λ − 2/3 μ = K₂ α √Θ and γ = K₄ α² Θ^(3/2);
/// a quadratic in √Θ whose positive root is
///
/// √Θ = (−(K₁α + ρ) tr D + √((K₁α + ρ)² (tr D)² + 4 K₄ α (2 K₃ D:D + K₂ (tr D)²))) / (2 α K₄).
///
/// `tr_d` is ∇·U_s (OpenFOAM: div(phi) times α/(α + residualAlpha), applied here) and
/// `tr_d2` = tr(D·D) = D:D for D = sym(∇U_s). Drag terms are left out, as in OpenFOAM. Returns
/// 0 at α <= 0; OpenFOAM then clips Θ to [0, [`THETA_MAX`]] (not applied here).
#[allow(clippy::too_many_arguments)]
pub fn equilibrium_theta(
    alpha: f64,
    g0: f64,
    rho: f64,
    d: f64,
    e: f64,
    tr_d: f64,
    tr_d2: f64,
    residual_alpha: f64,
) -> f64 {
    if alpha <= 0.0 {
        return 0.0;
    }
    let sp = PI.sqrt();
    let k1 = 2.0 * (1.0 + e) * rho * g0;
    let k3 = 0.5
        * d
        * rho
        * (sp / (3.0 * (3.0 - e)) * (1.0 + 0.4 * (1.0 + e) * (3.0 * e - 1.0) * alpha * g0)
            + 1.6 * alpha * g0 * (1.0 + e) / sp);
    let k2 = 4.0 * d * rho * (1.0 + e) * alpha * g0 / (3.0 * sp) - 2.0 * k3 / 3.0;
    let k4 = 12.0 * (1.0 - e * e) * rho * g0 / (d * sp);
    let tr = alpha / (alpha + residual_alpha) * tr_d;
    let t1 = k1 * alpha + rho;
    let l1 = -t1 * tr;
    let l2 = t1 * t1 * tr * tr;
    let l3 = 4.0 * k4 * alpha * (2.0 * k3 * tr_d2 + k2 * tr * tr);
    let s = (l1 + (l2 + l3).max(0.0).sqrt()) / (2.0 * alpha.max(residual_alpha) * k4);
    s * s
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::models::test_util::assert_close;
    use crate::models::viscosity::{Syamlal, ViscosityModel};

    #[test]
    fn dissipation_and_bulk_viscosity_from_the_published_formulas() {
        // python3: lam = 4/3*a*a*rho*d*g0*(1+e)*sqrt(T/pi);
        // gam = 12*(1-e*e)*g0/(d*sqrt(pi))*rho*a*a*T**1.5; rho 2500, d 3e-3, e 0.9
        assert_close(
            bulk_viscosity(0.3, 0.1, 4.0, 2500.0, 3e-3, 0.9),
            1.220340895448495,
            1e-14,
        );
        assert_close(
            dissipation(0.3, 0.1, 4.0, 2500.0, 3e-3, 0.9),
            12203.408954484952,
            1e-14,
        );
        assert_close(
            bulk_viscosity(0.55, 1e-4, 14.45, 2500.0, 3e-3, 0.9),
            0.46856720674318536,
            1e-14,
        );
        assert_close(
            dissipation(0.55, 1e-4, 14.45, 2500.0, 3e-3, 0.9),
            4.685672067431855,
            1e-14,
        );
        // implicit coefficient times Theta is the rate (alpha^2 above the floor)
        assert_close(
            dissipation_coeff(0.3, 0.1, 4.0, 2500.0, 3e-3, 0.9, 1e-4) * 0.1,
            12203.408954484952,
            1e-14,
        );
        // elastic particles do not dissipate; alpha -> 0: both vanish
        assert_eq!(dissipation(0.3, 0.1, 4.0, 2500.0, 3e-3, 1.0), 0.0);
        assert_eq!(dissipation(0.0, 0.1, 1.0, 2500.0, 3e-3, 0.9), 0.0);
        assert_eq!(bulk_viscosity(0.0, 0.1, 1.0, 2500.0, 3e-3, 0.9), 0.0);
    }

    #[test]
    fn drag_terms() {
        assert_eq!(drag_damping_coeff(2.0), 6.0);
        // 0.25*K^2*d*Ur^2/(a*rho*sqrt(pi)*(sqrt(T)+1e-3)), K = 1e4, a = 0.3, T = 0.01, Ur = 0.5
        let j2 = drag_slip_production(1e4, 0.3, 0.01, 2500.0, 3e-3, 0.5, 1e-4);
        assert_close(
            j2,
            0.25 * 1e8 * 3e-3 * 0.25 / (0.3 * 2500.0 * PI.sqrt() * 0.101),
            1e-14,
        );
        // finite at Theta = 0 and alpha = 0 (the guards)
        assert!(drag_slip_production(1e4, 0.0, 0.0, 2500.0, 3e-3, 0.5, 1e-4).is_finite());
    }

    // D = sym(GU), GU = [[0.3,1.2,0],[-0.4,-0.1,0.2],[0.05,0,-0.05]]: tr D = 0.15, D:D = 0.44375
    const TR_D: f64 = 0.14999999999999997;
    const TR_D2: f64 = 0.44375;

    #[test]
    fn equilibrium_theta_solves_the_balance() {
        // python3: bisection on  -p_s trD + 2 mu D:D + (lam - 2/3 mu) trD^2 - gam = 0  with
        // Lun's p_s, Syamlal's mu, the bulk viscosity and dissipation above (rho 2500,
        // d 3e-3, e 0.9), for (a, g0, trD):
        for (a, g0, tr, expect) in [
            (0.1, 1.5, TR_D, 4.514514119894638e-06),
            (0.3, 4.0, TR_D, 4.030862898849529e-06),
            (0.55, 14.45, -TR_D, 1.129261524793112e-05),
            (0.3, 4.0, 0.0, 7.181446360575249e-06),
        ] {
            let t = equilibrium_theta(a, g0, 2500.0, 3e-3, 0.9, tr, TR_D2, 0.0);
            assert_close(t, expect, 1e-10);
            // and the balance holds with the library's own closures
            let mu = Syamlal.mu(a, t, g0, 2500.0, 3e-3, 0.9);
            let ps = crate::models::granular_pressure::GranularPressureModel::pressure(
                &crate::models::granular_pressure::Lun,
                a,
                t,
                g0,
                2500.0,
                0.9,
            );
            let lam = bulk_viscosity(a, t, g0, 2500.0, 3e-3, 0.9);
            let prod = -ps * tr + 2.0 * mu * TR_D2 + (lam - 2.0 / 3.0 * mu) * tr * tr;
            assert_close(prod, dissipation(a, t, g0, 2500.0, 3e-3, 0.9), 1e-9);
        }
    }

    #[test]
    fn equilibrium_theta_limits() {
        // no deformation, no fluctuations; alpha = 0 (even with residualAlpha 0) gives 0
        assert_eq!(
            equilibrium_theta(0.3, 4.0, 2500.0, 3e-3, 0.9, 0.0, 0.0, 1e-4),
            0.0
        );
        assert_eq!(
            equilibrium_theta(0.0, 1.0, 2500.0, 3e-3, 0.9, TR_D, TR_D2, 0.0),
            0.0
        );
        // dilute: finite, large (little dissipation)
        let t = equilibrium_theta(1e-8, 1.0, 2500.0, 3e-3, 0.9, TR_D, TR_D2, 1e-6);
        assert!(t.is_finite() && t > 0.0);
        // at alpha_max with a finite g0
        assert!(equilibrium_theta(0.64, 14.45, 2500.0, 3e-3, 0.9, TR_D, TR_D2, 1e-4).is_finite());
    }
}
