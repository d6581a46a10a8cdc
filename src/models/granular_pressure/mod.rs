//! Kinetic–collisional granular pressure, `granularPressureModel` (kineticTheoryCoeffs):
//! p_s = C(α, g0, ρ, e) Θ, and its derivative at fixed Θ,
//! ∂p_s/∂α = Θ dC/dα = Θ C'(α, g0, g0', ρ, e), the kinetic part of OpenFOAM's `pPrime`
//! (the coefficient of the implicit particle-pressure term of the α equation).
//!
//! p_s is the pressure of the particle phase per unit mixture volume (it already contains
//! α): it enters the particle momentum equation as −∇p_s (see the module doc of
//! [`crate::models`]).

use crate::io::foam::{Dict, FoamError};
use std::fmt::Debug;

pub mod lun;
pub mod syamlal_rogers_obrien;

pub use lun::Lun;
pub use syamlal_rogers_obrien::SyamlalRogersOBrien;

/// A granular pressure model.
pub trait GranularPressureModel: Debug + Send + Sync {
    /// The OpenFOAM name.
    fn name(&self) -> &'static str;
    /// C = p_s / Θ \[kg/m³\].
    fn coeff(&self, alpha: f64, g0: f64, rho: f64, e: f64) -> f64;
    /// dC/dα given g0 and dg0/dα.
    fn coeff_prime(&self, alpha: f64, g0: f64, g0_prime: f64, rho: f64, e: f64) -> f64;
    /// p_s = C Θ \[Pa\].
    fn pressure(&self, alpha: f64, theta: f64, g0: f64, rho: f64, e: f64) -> f64 {
        self.coeff(alpha, g0, rho, e) * theta
    }
    /// ∂p_s/∂α at fixed Θ \[Pa\].
    fn pressure_prime(
        &self,
        alpha: f64,
        theta: f64,
        g0: f64,
        g0_prime: f64,
        rho: f64,
        e: f64,
    ) -> f64 {
        theta * self.coeff_prime(alpha, g0, g0_prime, rho, e)
    }
    /// p_s over a field.
    fn pressure_field(
        &self,
        alpha: &[f64],
        theta: &[f64],
        g0: &[f64],
        rho: f64,
        e: f64,
        out: &mut [f64],
    ) {
        assert!(alpha.len() == theta.len() && alpha.len() == g0.len() && alpha.len() == out.len());
        for i in 0..alpha.len() {
            out[i] = self.pressure(alpha[i], theta[i], g0[i], rho, e);
        }
    }
}

/// The valid `granularPressureModel` names.
pub const NAMES: &[&str] = &["Lun", "SyamlalRogersOBrien"];

/// The model `name`, or `None` for an unknown name.
pub fn new(name: &str) -> Option<Box<dyn GranularPressureModel>> {
    Some(match name {
        "Lun" => Box::new(Lun),
        "SyamlalRogersOBrien" => Box::new(SyamlalRogersOBrien),
        _ => return None,
    })
}

/// The model named by `granularPressureModel` in `d` (kineticTheoryCoeffs).
pub fn select(d: &Dict) -> Result<Box<dyn GranularPressureModel>, FoamError> {
    let name = super::coeffs::select(d, "granularPressureModel", NAMES)?;
    Ok(new(&name).expect("name checked"))
}
