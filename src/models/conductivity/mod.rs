//! Conductivity of granular temperature κ_s \[kg/(m s)\], `conductivityModel`
//! (kineticTheoryCoeffs): the conduction flux of fluctuation energy is −κ_s ∇Θ, i.e. the
//! term ∇·(κ_s ∇Θ) of the Θ equation written as 3/2 \[∂(αρΘ)/∂t + ∇·(αρUΘ)\] = … (OpenFOAM's
//! `kappa`, which includes ρ).

use crate::io::foam::{Dict, FoamError};
use std::fmt::Debug;

pub mod gidaspow;
pub mod hrenya_sinclair;
pub mod syamlal;

pub use gidaspow::Gidaspow;
pub use hrenya_sinclair::HrenyaSinclair;
pub use syamlal::Syamlal;

/// A granular-temperature conductivity model.
pub trait ConductivityModel: Debug + Send + Sync {
    /// The OpenFOAM name.
    fn name(&self) -> &'static str;
    /// κ_s \[kg/(m s)\] from α, Θ \[m²/s²\], g0, ρ_s, d and e.
    fn kappa(&self, alpha: f64, theta: f64, g0: f64, rho: f64, d: f64, e: f64) -> f64;
    /// κ_s over a field (uniform ρ, d, e).
    #[allow(clippy::too_many_arguments)]
    fn kappa_field(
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
            out[i] = self.kappa(alpha[i], theta[i], g0[i], rho, d, e);
        }
    }
}

/// The valid `conductivityModel` names.
pub const NAMES: &[&str] = &["Gidaspow", "Syamlal", "HrenyaSinclair"];

/// The model named by `conductivityModel` in `d` (kineticTheoryCoeffs); `HrenyaSinclair`
/// reads `L` from `HrenyaSinclairCoeffs` (or `d` itself).
pub fn select(d: &Dict) -> Result<Box<dyn ConductivityModel>, FoamError> {
    let name = super::coeffs::select(d, "conductivityModel", NAMES)?;
    Ok(match name.as_str() {
        "Gidaspow" => Box::new(Gidaspow),
        "Syamlal" => Box::new(Syamlal),
        _ => Box::new(HrenyaSinclair::from_dict(d)?),
    })
}
