//! `JohnsonJackson` (`JohnsonJacksonCoeffs`: `Fr` \[Pa\], `eta`, `p`, `phi` \[deg\],
//! `alphaDeltaMin`, all required as in OpenFOAM):
//! p_f = Fr max(α − α_min, 0)^eta / max(α_max − α, alphaDeltaMin)^p,
//! μ_f = 0.5 \[s\] · p_f sin φ.
//!
//! Source: Johnson, P. C. & Jackson, R. (1987), "Frictional–collisional constitutive
//! relations for granular materials, with application to plane shearing", J. Fluid Mech.
//! 176, 67–93 (p_f = Fr (α − α_min)^r/(α_max − α)^s); values Fr = 0.05 Pa, r = 2, s = 5 from
//! Johnson, Jackson & Pita (1990), J. Fluid Mech. 210, 501–535.
//!
//! This is OpenFOAM's model, kept for drop-in cases, and it differs from the paper twice:
//! (1) the denominator is floored at alphaDeltaMin (the tutorials' 0.05 is large: with
//! alphaMax 0.62 the floor is active from α = 0.57 on, so p_f grows only like (α − α_min)²
//! beyond that and stays finite at and above α_max); (2) Johnson & Jackson's μ_f = p_f sin φ /
//! (2|D|)-type strain-rate scaling is replaced by the constant 0.5 s, so μ_f does not depend on
//! the strain rate. Derivative: granfoam returns the exact derivative of the floored p_f
//! (Fr eta x^(eta−1)/alphaDeltaMin^p in the floored range); OpenFOAM's
//! `frictionalPressurePrime` keeps the unfloored numerator there,
//! Fr \[eta x^(eta−1)(α_max − α) + p x^eta\] / alphaDeltaMin^(p+1), which is larger.

use super::FrictionalStressModel;
use crate::io::foam::{Dict, FoamError};
use crate::models::coeffs;

/// Johnson & Jackson (1987) as in OpenFOAM.
#[derive(Debug, Clone, PartialEq)]
pub struct JohnsonJackson {
    /// `Fr` \[Pa\].
    pub fr: f64,
    /// `eta` (exponent of α − α_min).
    pub eta: f64,
    /// `p` (exponent of α_max − α).
    pub p: f64,
    /// `phi`, the internal friction angle \[rad\] (read in degrees).
    pub phi: f64,
    /// `alphaDeltaMin`, the floor of α_max − α.
    pub alpha_delta_min: f64,
    /// alphaMinFriction.
    pub alpha_min: f64,
    /// alphaMax.
    pub alpha_max: f64,
}

/// Reads the five coefficients shared by the Johnson–Jackson models.
pub(crate) fn read_jj(
    c: &Dict,
    alpha_min: f64,
    alpha_max: f64,
) -> Result<JohnsonJackson, FoamError> {
    Ok(JohnsonJackson {
        fr: coeffs::req(c, "Fr", coeffs::non_negative, ">= 0 (Pa)")?,
        eta: coeffs::req(
            c,
            "eta",
            |v| v >= 1.0,
            ">= 1 (so that dp/dalpha stays finite)",
        )?,
        p: coeffs::req(c, "p", coeffs::non_negative, ">= 0")?,
        phi: coeffs::req(c, "phi", coeffs::angle, "in [0, 90) degrees")?.to_radians(),
        alpha_delta_min: coeffs::req(c, "alphaDeltaMin", coeffs::positive, "positive")?,
        alpha_min,
        alpha_max,
    })
}

impl JohnsonJackson {
    /// From `JohnsonJacksonCoeffs` (or kineticTheoryCoeffs), with alphaMinFriction and
    /// alphaMax of kineticTheoryCoeffs.
    pub fn from_dict(c: &Dict, alpha_min: f64, alpha_max: f64) -> Result<Self, FoamError> {
        read_jj(c, alpha_min, alpha_max)
    }

    /// The floored Johnson–Jackson pressure.
    pub fn jj_pressure(&self, alpha: f64) -> f64 {
        let x = (alpha - self.alpha_min).max(0.0);
        if x == 0.0 {
            return 0.0;
        }
        self.fr * x.powf(self.eta)
            / (self.alpha_max - alpha)
                .max(self.alpha_delta_min)
                .powf(self.p)
    }

    /// Its exact derivative.
    pub fn jj_pressure_prime(&self, alpha: f64) -> f64 {
        let x = (alpha - self.alpha_min).max(0.0);
        if x == 0.0 {
            return if self.eta == 1.0 {
                self.fr
                    / (self.alpha_max - alpha)
                        .max(self.alpha_delta_min)
                        .powf(self.p)
            } else {
                0.0
            };
        }
        let gap = self.alpha_max - alpha;
        if gap > self.alpha_delta_min {
            self.fr * (self.eta * x.powf(self.eta - 1.0) * gap + self.p * x.powf(self.eta))
                / gap.powf(self.p + 1.0)
        } else {
            self.fr * self.eta * x.powf(self.eta - 1.0) / self.alpha_delta_min.powf(self.p)
        }
    }
}

impl FrictionalStressModel for JohnsonJackson {
    fn name(&self) -> &'static str {
        "JohnsonJackson"
    }
    fn pressure(&self, alpha: f64) -> f64 {
        self.jj_pressure(alpha)
    }
    fn pressure_prime(&self, alpha: f64) -> f64 {
        self.jj_pressure_prime(alpha)
    }
    fn mu(&self, _alpha: f64, pf: f64, _dd: f64, _theta: f64, _d: f64) -> f64 {
        0.5 * pf * self.phi.sin()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::models::test_util::{assert_close, dict, fd_check};

    fn tutorial() -> JohnsonJackson {
        // OpenFOAM's RAS/fluidisedBed: Fr 0.05, eta 2, p 5, phi 28.5, alphaDeltaMin 0.05
        let d = dict("Fr 0.05; eta 2; p 5; phi 28.5; alphaDeltaMin 0.05;");
        JohnsonJackson::from_dict(&d, 0.5, 0.62).unwrap()
    }

    #[test]
    fn values_from_the_formula() {
        // python3: Fr*max(a-0.5,0)**2/max(0.62-a,0.05)**5; mu = 0.5*pf*sin(radians(28.5))
        let m = tutorial();
        assert_eq!(m.pressure(0.45), 0.0);
        assert_close(m.pressure(0.52), 2.000000000000006, 1e-13);
        assert_close(m.pressure(0.56), 231.48148148148303, 1e-13);
        assert_close(m.pressure(0.6), 1599.9999999999989, 1e-13);
        // alpha -> alpha_max and beyond: finite (the floor)
        assert_close(m.pressure(0.62), 2303.9999999999995, 1e-13);
        assert_close(m.pressure(0.65), 3600.0, 1e-13);
        assert_close(
            m.mu(0.56, m.pressure(0.56), 1.0, 0.0, 3e-3),
            55.22670836338097,
            1e-13,
        );
        assert_close(
            m.mu(0.6, m.pressure(0.6), 0.0, 0.0, 3e-3),
            381.7270082076865,
            1e-13,
        );
    }

    #[test]
    fn derivative_matches_finite_differences() {
        let m = tutorial();
        for a in [0.3, 0.51, 0.52, 0.56, 0.6, 0.62, 0.65] {
            fd_check(|x| m.pressure(x), m.pressure_prime(a), a, 1e-6);
        }
    }
}
