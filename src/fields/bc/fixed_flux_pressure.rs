//! `fixedFluxPressure`: a fixed-gradient pressure condition whose gradient the solver sets so
//! that the pressure-corrected face flux equals the flux of the velocity boundary values
//! (OpenFOAM's `constrainPressure`).
//!
//! ```text
//! walls
//! {
//!     type            fixedFluxPressure;
//!     gradient        uniform 0;      // optional (with value): the last gradient set
//!     value           uniform 0;      // optional
//! }
//! ```
//!
//! Coefficients as `fixedGradient`: vic = 1, vbc = g/Δ, gic = 0, gbc = g.
//!
//! How a solver drives it: before each pressure equation, with φ_HbyA the predicted face
//! flux, φ_U = S_f·U_b the flux of the velocity boundary values and rAU_f the face value of
//! 1/A, set on every `fixedFluxPressure` patch
//!
//! snGrad = (φ_HbyA − φ_U) / (|S_f| rAU_f),
//!
//! so that φ = φ_HbyA − rAU_f |S_f| snGrad(p) = φ_U on the patch: [`constrain_gradient`]
//! computes it and [`super::hooks::constrain_pressure`] applies it to a pressure field. Without
//! it the gradient stays as read (zero when absent), i.e. a plain zero-gradient pressure.
//! Unlike OpenFOAM's, `gradient` and `value` need not be given together: the value is always
//! recomputed from the cell values and the gradient.

use super::fixed_gradient::FixedGradient;
use super::PatchCtx;

/// The condition (a [`FixedGradient`] under this name) with the gradient read (or zero).
pub fn new(gradient: &[f64]) -> FixedGradient {
    FixedGradient::new("fixedFluxPressure", gradient)
}

/// snGrad = (φ_HbyA − φ_U)/(|S_f| rAU_f) on the faces of the patch of `ctx`. The slices are
/// indexed by patch face: `phi_hbya` the predicted flux, `phi_u` the wanted flux (S_f·U_b),
/// `rau_f` the face values of 1/A.
pub fn constrain_gradient(
    ctx: &PatchCtx,
    phi_hbya: &[f64],
    phi_u: &[f64],
    rau_f: &[f64],
) -> Vec<f64> {
    ctx.faces()
        .enumerate()
        .map(|(j, f)| {
            let ms = ctx.geo.face_areas[f].norm();
            let den = ms * rau_f[j];
            if den != 0.0 {
                (phi_hbya[j] - phi_u[j]) / den
            } else {
                0.0
            }
        })
        .collect()
}
