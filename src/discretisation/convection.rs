//! divSchemes `[bounded] Gauss <interpolation>`: the face value ψ_f of the convective flux
//! F_f ψ_f, as an owner weight λ_f (ψ_f = λ_f ψ_P + (1 − λ_f) ψ_N, implicit) plus an explicit
//! correction c_f (ψ_f += c_f, deferred):
//!
//! * `linear`:        λ_f = w_f (the linear weight), c_f = 0;
//! * `skewCorrected linear [grad(ψ)]`: λ_f = w_f, c_f = s_f·(w_f (∇ψ)_P + (1 − w_f) (∇ψ)_N)
//!   with s_f = C_f − C_i the intersection skew vector ([`crate::fvc::skew`]), ∇ψ Gauss
//!   linear (OpenFOAM's `skewCorrected linear`) or, when a gradSchemes entry is named after
//!   `linear` (granfoam), that gradient: ψ_f is then ψ(C_f) to second order on skewed meshes;
//! * `upwind`:        λ_f = pos0(F_f), c_f = 0;
//! * `linearUpwind grad(ψ)`: λ_f = pos0(F_f), c_f = (C_f − C_C)·(∇ψ)_C with C the upwind cell and
//!   ∇ψ from the named gradSchemes entry (OpenFOAM's deferred correction);
//! * TVD `limitedLinear k`, `vanLeer`: λ_f = β_f w_f + (1 − β_f) pos0(F_f), with the limiter
//!   β(r) of the NVD/TVD ratio r = 2 (d·(∇ψ)_C)/(ψ_N − ψ_P) − 1 (d = C_N − C_P, C upwind;
//!   |d·∇ψ_C| ≥ 1000 |ψ_N − ψ_P| gives r = 2000 sign·sign − 1):
//!   limitedLinear β = max(min(2r/k, 1), 0); vanLeer β = (r + |r|)/(1 + |r|).
//!   Vector fields are limited with one β from |ψ|² (OpenFOAM's `magSqr` limitFunc);
//! * `limitedLinearV k` (vectors): the limitedLinear β with OpenFOAM's vector ratio
//!   (`NVDVTVDV::r`) along the direction of the face's difference Δψ = ψ_N − ψ_P,
//!   r = 2 (Δψ·(d·∇ψ_C))/(Δψ·Δψ) − 1 (|Δψ·(d·∇ψ_C)| ≥ 1000 Δψ·Δψ: r = 2000 sign·sign − 1),
//!   one β for all components; on a scalar field it is `limitedLinear`;
//! * `bounded`: the operator minus ψ_P Σ_f F_f (OpenFOAM's `fvm::Sp(fvc::div(phi))`), i.e.
//!   ∇·(Fψ) − (∇·F) ψ, for steady transport with a not-yet-conservative flux.

use super::grad::GradScheme;

/// Face interpolation of a convected field (the part after `Gauss`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ConvectionScheme {
    /// Central (linear) interpolation.
    Linear,
    /// Upwind.
    Upwind,
    /// Linear plus the explicit skewness correction s_f·(∇ψ)_f with the given gradient.
    SkewCorrectedLinear(GradScheme),
    /// Upwind plus the explicit second-order correction with the given gradient.
    LinearUpwind(GradScheme),
    /// TVD limitedLinear with coefficient k in [0, 1]; the limiter's gradient.
    LimitedLinear {
        /// The coefficient (0: most linear, 1: most bounded).
        k: f64,
        /// Gradient used in the ratio r.
        grad: GradScheme,
    },
    /// TVD limitedLinearV (vector fields: one limiter from the ratio along Δψ).
    LimitedLinearV {
        /// The coefficient (0: most linear, 1: most bounded).
        k: f64,
        /// Gradient (of each component) used in the ratio r.
        grad: GradScheme,
    },
    /// TVD van Leer; the limiter's gradient.
    VanLeer {
        /// Gradient used in the ratio r.
        grad: GradScheme,
    },
}

/// A full divSchemes convection entry: the interpolation and the `bounded` prefix.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DivScheme {
    /// Interpolation.
    pub scheme: ConvectionScheme,
    /// `bounded Gauss …`: subtract (∇·F) ψ implicitly.
    pub bounded: bool,
}

/// NVD/TVD ratio r of a face (OpenFOAM's `NVDTVD::r`): `phi` the face flux, `psi_p`/`psi_n`
/// the owner/neighbour values, `gc_p`/`gc_n` = d·∇ψ of owner/neighbour.
#[inline]
pub fn nvd_r(phi: f64, psi_p: f64, psi_n: f64, gc_p: f64, gc_n: f64) -> f64 {
    let gradf = psi_n - psi_p;
    let gradcf = if phi > 0.0 { gc_p } else { gc_n };
    if gradcf.abs() >= 1000.0 * gradf.abs() {
        2.0 * 1000.0 * sign(gradcf) * sign(gradf) - 1.0
    } else {
        2.0 * (gradcf / gradf) - 1.0
    }
}

/// The vector ratio r of a face (OpenFOAM's `NVDVTVDV::r`): `dpsi` = ψ_N − ψ_P, `gc_p`/`gc_n`
/// = d·∇ψ of owner/neighbour (vectors), as [`nvd_r`] along Δψ.
#[inline]
pub fn nvd_r_vector(phi: f64, dpsi: &[f64; 3], gc_p: &[f64; 3], gc_n: &[f64; 3]) -> f64 {
    let gradf: f64 = dpsi.iter().map(|x| x * x).sum();
    let gc = if phi > 0.0 { gc_p } else { gc_n };
    let gradcf: f64 = dpsi.iter().zip(gc).map(|(a, b)| a * b).sum();
    if gradcf.abs() >= 1000.0 * gradf.abs() {
        2.0 * 1000.0 * sign(gradcf) * sign(gradf) - 1.0
    } else {
        2.0 * (gradcf / gradf) - 1.0
    }
}

#[inline]
fn sign(x: f64) -> f64 {
    if x >= 0.0 {
        1.0
    } else {
        -1.0
    }
}

#[inline]
fn pos0(phi: f64) -> f64 {
    if phi >= 0.0 {
        1.0
    } else {
        0.0
    }
}

impl ConvectionScheme {
    /// Owner-side weight for a face with linear weight `w` and flux `phi` (for the TVD schemes
    /// this is the upwind weight: use [`ConvectionScheme::limited_weight`] with the limiter).
    #[inline]
    pub fn weight(&self, w: f64, phi: f64) -> f64 {
        match self {
            ConvectionScheme::Linear | ConvectionScheme::SkewCorrectedLinear(_) => w,
            _ => pos0(phi),
        }
    }

    /// Owner-side weight β w + (1 − β) pos0(F) for limiter value `beta`.
    #[inline]
    pub fn limited_weight(&self, w: f64, phi: f64, beta: f64) -> f64 {
        beta * w + (1.0 - beta) * pos0(phi)
    }

    /// Limiter β(r) (1 for linear, 0 for upwind and linearUpwind).
    #[inline]
    pub fn limiter(&self, r: f64) -> f64 {
        match *self {
            ConvectionScheme::Linear | ConvectionScheme::SkewCorrectedLinear(_) => 1.0,
            ConvectionScheme::Upwind | ConvectionScheme::LinearUpwind(_) => 0.0,
            ConvectionScheme::LimitedLinear { k, .. }
            | ConvectionScheme::LimitedLinearV { k, .. } => {
                let two_by_k = 2.0 / k.max(f64::EPSILON);
                (two_by_k * r).clamp(0.0, 1.0)
            }
            ConvectionScheme::VanLeer { .. } => (r + r.abs()) / (1.0 + r.abs()),
        }
    }

    /// True for the TVD schemes (weights depend on the field through β).
    pub fn is_limited(&self) -> bool {
        matches!(
            self,
            ConvectionScheme::LimitedLinear { .. }
                | ConvectionScheme::LimitedLinearV { .. }
                | ConvectionScheme::VanLeer { .. }
        )
    }

    /// The gradient of the explicit correction (linearUpwind), if any.
    pub fn correction_grad(&self) -> Option<GradScheme> {
        match *self {
            ConvectionScheme::LinearUpwind(g) | ConvectionScheme::SkewCorrectedLinear(g) => Some(g),
            _ => None,
        }
    }

    /// The gradient of the limiter (TVD schemes), if any.
    pub fn limiter_grad(&self) -> Option<GradScheme> {
        match *self {
            ConvectionScheme::LimitedLinear { grad, .. }
            | ConvectionScheme::LimitedLinearV { grad, .. }
            | ConvectionScheme::VanLeer { grad } => Some(grad),
            _ => None,
        }
    }
}

/// Valid interpolation names after `Gauss`, for error messages.
pub const VALID_CONVECTION: &str =
    "Gauss linear, Gauss skewCorrected linear [<gradScheme>], Gauss upwind, \
     Gauss linearUpwind <gradScheme>, Gauss limitedLinear <k>, Gauss limitedLinearV <k>, \
     Gauss vanLeer, bounded Gauss <…>";
