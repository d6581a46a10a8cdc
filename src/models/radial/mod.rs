//! Radial distribution function at contact, `radialModel` (kineticTheoryCoeffs): g0(α) and its
//! derivative dg0/dα (for the derivative of the granular pressure, `pPrime`).
//!
//! Every model is built with the `alphaMax` and `alphaMinFriction` of kineticTheoryCoeffs, as
//! OpenFOAM passes them. The derivative is the exact derivative of the g0 returned (clipping
//! included), so that p' = dp/dα holds; where OpenFOAM's `g0prime` differs it says so.

use crate::io::foam::{Dict, FoamError};
use std::fmt::Debug;

pub mod carnahan_starling;
pub mod lun_savage;
pub mod sinclair_jackson;

pub use carnahan_starling::CarnahanStarling;
pub use lun_savage::LunSavage;
pub use sinclair_jackson::SinclairJackson;

/// A radial distribution function model.
pub trait RadialModel: Debug + Send + Sync {
    /// The OpenFOAM name.
    fn name(&self) -> &'static str;
    /// g0(α) (dimensionless, >= 1).
    fn g0(&self, alpha: f64) -> f64;
    /// dg0/dα.
    fn g0_prime(&self, alpha: f64) -> f64;
    /// dg0/dα where g0(α) = `g0` is known (a model may derive it from g0 more cheaply).
    fn g0_prime_with(&self, alpha: f64, g0: f64) -> f64 {
        let _ = g0;
        self.g0_prime(alpha)
    }
    /// g0 and dg0/dα over a field.
    fn g0_field(&self, alpha: &[f64], g0: &mut [f64], g0_prime: &mut [f64]) {
        assert!(alpha.len() == g0.len() && alpha.len() == g0_prime.len());
        for i in 0..alpha.len() {
            g0[i] = self.g0(alpha[i]);
            g0_prime[i] = self.g0_prime_with(alpha[i], g0[i]);
        }
    }
}

/// The valid `radialModel` names.
pub const NAMES: &[&str] = &["SinclairJackson", "CarnahanStarling", "LunSavage"];

/// The model `name`, or `None` for an unknown name.
pub fn new(name: &str, alpha_min_friction: f64, alpha_max: f64) -> Option<Box<dyn RadialModel>> {
    Some(match name {
        "SinclairJackson" => Box::new(SinclairJackson::new(alpha_min_friction, alpha_max)),
        "CarnahanStarling" => Box::new(CarnahanStarling),
        "LunSavage" => Box::new(LunSavage::new(alpha_min_friction, alpha_max)),
        _ => return None,
    })
}

/// The model named by `radialModel` in `d` (kineticTheoryCoeffs).
pub fn select(
    d: &Dict,
    alpha_min_friction: f64,
    alpha_max: f64,
) -> Result<Box<dyn RadialModel>, FoamError> {
    let name = super::coeffs::select(d, "radialModel", NAMES)?;
    Ok(new(&name, alpha_min_friction, alpha_max).expect("name checked"))
}
