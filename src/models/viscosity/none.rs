//! `none`: μ_s = 0 (no kinetic–collisional viscosity; a frictional one may still be added).
//! OpenFOAM's `none` viscosityModel is the same.

use super::ViscosityModel;

/// No kinetic-theory viscosity.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NoViscosity;

impl ViscosityModel for NoViscosity {
    fn name(&self) -> &'static str {
        "none"
    }
    fn mu(&self, _alpha: f64, _theta: f64, _g0: f64, _rho: f64, _d: f64, _e: f64) -> f64 {
        0.0
    }
}
