//! `phasePressure` (`RASModel phasePressure;` with `phasePressureCoeffs`: `preAlphaExp`,
//! `expMax`, `alphaMax`, `g0` \[Pa\], all required as in OpenFOAM): a particle-pressure model
//! without kinetic theory, used by twoPhaseEulerFoam's laminar/fluidisedBed tutorial.
//!
//! OpenFOAM defines only the derivative (its `pPrime`, the coefficient of the implicit
//! particle-pressure term and, through the flux phiP = pPrime ∇α, the whole particle-pressure
//! force):
//!
//! dp/dα = g0 · min(exp(preAlphaExp (α − alphaMax)), expMax),
//!
//! and no viscosity (ν = 0, no stress). Source: OpenFOAM's twoPhaseEulerFoam
//! `phasePressureModel` (OpenFOAM Foundation, 2014); it is an exponential "solids pressure"
//! of the elastic-modulus kind (Gidaspow 1994, ch. 2, G(α) = G0 exp(c (α − α*))), not a
//! published closure with these keywords. granfoam also gives p itself, the integral from
//! p(−∞) = 0: with α_c = alphaMax + ln(expMax)/preAlphaExp (where the cap starts),
//! p = g0/preAlphaExp · exp(preAlphaExp (α − alphaMax)) for α <= α_c and
//! p = g0/preAlphaExp · expMax + g0 expMax (α − α_c) above (C¹, finite for every α).

use super::coeffs;
use crate::io::foam::{Dict, FoamError};

/// OpenFOAM's phasePressure model.
#[derive(Debug, Clone, PartialEq)]
pub struct PhasePressure {
    /// `preAlphaExp` \[-\].
    pub pre_alpha_exp: f64,
    /// `expMax` \[-\].
    pub exp_max: f64,
    /// `alphaMax` \[-\].
    pub alpha_max: f64,
    /// `g0` \[Pa\].
    pub g0: f64,
}

impl PhasePressure {
    /// From `phasePressureCoeffs`.
    pub fn from_dict(d: &Dict) -> Result<Self, FoamError> {
        Ok(PhasePressure {
            pre_alpha_exp: coeffs::req(d, "preAlphaExp", coeffs::positive, "positive")?,
            exp_max: coeffs::req(d, "expMax", coeffs::positive, "positive")?,
            alpha_max: coeffs::req(d, "alphaMax", coeffs::fraction, "in (0, 1)")?,
            g0: coeffs::req(d, "g0", coeffs::non_negative, ">= 0 (Pa)")?,
        })
    }

    /// α_c, where the exponential reaches expMax.
    pub fn alpha_cap(&self) -> f64 {
        self.alpha_max + self.exp_max.ln() / self.pre_alpha_exp
    }

    /// dp/dα \[Pa\] (OpenFOAM's `pPrime`).
    pub fn pressure_prime(&self, alpha: f64) -> f64 {
        self.g0
            * (self.pre_alpha_exp * (alpha - self.alpha_max))
                .exp()
                .min(self.exp_max)
    }

    /// p \[Pa\], the integral of [`Self::pressure_prime`] from −∞.
    pub fn pressure(&self, alpha: f64) -> f64 {
        let ac = self.alpha_cap();
        if alpha <= ac {
            self.g0 / self.pre_alpha_exp * (self.pre_alpha_exp * (alpha - self.alpha_max)).exp()
        } else {
            self.g0 * self.exp_max * (1.0 / self.pre_alpha_exp + (alpha - ac))
        }
    }

    /// Shear viscosity: none.
    pub fn mu(&self) -> f64 {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::models::test_util::{assert_close, dict, fd_check};

    fn tutorial() -> PhasePressure {
        // laminar/fluidisedBed phasePressureCoeffs
        PhasePressure::from_dict(&dict(
            "preAlphaExp 500; expMax 1000; alphaMax 0.62; g0 1000;",
        ))
        .unwrap()
    }

    #[test]
    fn values_from_the_formula() {
        // python3: pp = g0*min(exp(500*(a-0.62)), 1000); p its integral (module doc);
        // alpha_c = 0.62 + ln(1000)/500 = 0.6338155105579643
        let m = tutorial();
        assert_close(m.alpha_cap(), 0.6338155105579643, 1e-15);
        assert_close(m.pressure_prime(0.3), 3.257488532207521e-67, 1e-12);
        assert_close(m.pressure_prime(0.6), 0.04539992976248445, 1e-12);
        assert_close(m.pressure_prime(0.62), 1000.0, 1e-14);
        assert_close(m.pressure_prime(0.63), 148413.15910257725, 1e-12);
        assert_close(m.pressure_prime(0.64), 1e6, 1e-14);
        assert_close(m.pressure(0.6), 9.07998595249689e-05, 1e-12);
        assert_close(m.pressure(0.62), 2.0, 1e-14);
        assert_close(m.pressure(0.63), 296.8263182051545, 1e-12);
        assert_close(m.pressure(0.64), 8184.489442035757, 1e-12);
        // limits: 0 at alpha = 0 (to round-off), finite and linear beyond alpha_max
        assert!(m.pressure(0.0) < 1e-130 && m.pressure(1.0).is_finite());
        assert_eq!(m.mu(), 0.0);
        for a in [0.3, 0.6, 0.62, 0.63, 0.64, 0.7] {
            fd_check(|x| m.pressure(x), m.pressure_prime(a), a, 1e-6);
        }
    }

    #[test]
    fn keywords_are_required() {
        for (drop, key) in [
            ("preAlphaExp 500;", "preAlphaExp"),
            ("expMax 1000;", "expMax"),
            ("alphaMax 0.62;", "alphaMax"),
            ("g0 1000;", "g0"),
        ] {
            let text = "preAlphaExp 500; expMax 1000; alphaMax 0.62; g0 1000;".replace(drop, "");
            let e = PhasePressure::from_dict(&dict(&text))
                .unwrap_err()
                .to_string();
            assert!(e.contains(&format!("missing keyword '{key}'")), "{e}");
        }
        let e = PhasePressure::from_dict(&dict("preAlphaExp 500; expMax 0; alphaMax 0.62; g0 1;"))
            .unwrap_err()
            .to_string();
        assert!(e.contains("'expMax' must be positive"), "{e}");
    }
}
