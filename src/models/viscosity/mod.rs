//! Kinetic–collisional shear viscosity of the particle phase, `viscosityModel`
//! (kineticTheoryCoeffs).
//!
//! Returned as a dynamic viscosity μ_s \[Pa s\] per unit mixture volume: the particle stress is
//! τ_s = 2 μ_s D + (λ_s − 2/3 μ_s) tr(D) I with D = sym(∇U_s), entering the momentum equation
//! as ∇·τ_s. OpenFOAM's models return the kinematic ν_s = μ_s/ρ_s (its `nut`, used as
//! ρ nut without α); μ_s here is ρ_s times that.

use crate::io::foam::{Dict, FoamError};
use std::fmt::Debug;

pub mod gidaspow;
pub mod hrenya_sinclair;
pub mod none;
pub mod syamlal;

pub use gidaspow::Gidaspow;
pub use hrenya_sinclair::HrenyaSinclair;
pub use none::NoViscosity;
pub use syamlal::Syamlal;

/// A kinetic-theory viscosity model.
pub trait ViscosityModel: Debug + Send + Sync {
    /// The OpenFOAM name.
    fn name(&self) -> &'static str;
    /// μ_s \[Pa s\] from α, Θ \[m²/s²\], g0, ρ_s \[kg/m³\], d \[m\] and e.
    fn mu(&self, alpha: f64, theta: f64, g0: f64, rho: f64, d: f64, e: f64) -> f64;
    /// μ_s over a field (uniform ρ, d, e).
    #[allow(clippy::too_many_arguments)]
    fn mu_field(
        &self,
        alpha: &[f64],
        theta: &[f64],
        g0: &[f64],
        rho: f64,
        d: f64,
        e: f64,
        out: &mut [f64],
    ) {
        assert!(alpha.len() == theta.len() && alpha.len() == g0.len() && alpha.len() == out.len());
        for i in 0..alpha.len() {
            out[i] = self.mu(alpha[i], theta[i], g0[i], rho, d, e);
        }
    }
}

/// The valid `viscosityModel` names.
pub const NAMES: &[&str] = &["Gidaspow", "Syamlal", "HrenyaSinclair", "none"];

/// The model named by `viscosityModel` in `d` (kineticTheoryCoeffs); `HrenyaSinclair` reads
/// `L` from `HrenyaSinclairCoeffs` (or `d` itself).
pub fn select(d: &Dict) -> Result<Box<dyn ViscosityModel>, FoamError> {
    let name = super::coeffs::select(d, "viscosityModel", NAMES)?;
    Ok(match name.as_str() {
        "Gidaspow" => Box::new(Gidaspow),
        "Syamlal" => Box::new(Syamlal),
        "HrenyaSinclair" => Box::new(HrenyaSinclair::from_dict(d)?),
        _ => Box::new(NoViscosity),
    })
}
