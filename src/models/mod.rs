//! Closures of the Eulerian two-fluid model with kinetic theory of granular flow (SPEC §4,
//! the seed's section 2), selected by OpenFOAM's names and read from OpenFOAM's dictionaries.
//! No solver here: pointwise functions (f64 in, f64 out, no allocation) the solver calls per
//! cell or face, plus slice versions.
//!
//! # Models and keywords
//!
//! | family (selector keyword, dictionary) | models | coefficients (sub-dictionary) | file |
//! |---|---|---|---|
//! | `granularPressureModel` (kineticTheoryCoeffs) | `Lun`, `SyamlalRogersOBrien` | — | [`granular_pressure`] |
//! | `radialModel` (kineticTheoryCoeffs) | `SinclairJackson`, `CarnahanStarling`, `LunSavage` | alphaMax, alphaMinFriction | [`radial`] |
//! | `viscosityModel` (kineticTheoryCoeffs) | `Gidaspow`, `Syamlal`, `HrenyaSinclair`, `none` | `L` (HrenyaSinclairCoeffs) | [`viscosity`] |
//! | `conductivityModel` (kineticTheoryCoeffs) | `Gidaspow`, `Syamlal`, `HrenyaSinclair` | `L` (HrenyaSinclairCoeffs) | [`conductivity`] |
//! | `frictionalStressModel` (kineticTheoryCoeffs) | `JohnsonJackson`, `JohnsonJacksonSchaeffer` | `Fr eta p phi alphaDeltaMin` (&lt;Name&gt;Coeffs), all required | [`frictional_stress`] |
//! | | `Schaeffer` | `phi` (SchaefferCoeffs) | [`frictional_stress::schaeffer`] |
//! | | `SrivastavaSundaresan` (the seed's eq. 3–4) | `Fr` 0.05, `eta` 2, `p` 5, `phi` 25, `fluctuationCoeff` 8/3, `alphaDelta` 0.01 (SrivastavaSundaresanCoeffs), all optional | [`frictional_stress::srivastava_sundaresan`] |
//! | Θ-equation pieces | γ, λ, J₁, J₂, equilibrium Θ | — | [`granular_temperature`] |
//! | kineticTheoryCoeffs | the above together | `equilibrium e alphaMax alphaMinFriction residualAlpha`, `maxNut` 1000 | [`kinetic_theory`] |
//! | `type` of a `drag` entry (phaseProperties) | `SchillerNaumann`, `WenYu`, `GidaspowSchillerNaumann`, `GidaspowErgunWenYu` | `residualRe`, `swarmCorrection {type none \| TomiyamaSwarm; l;}` | [`drag`] |
//! | | `Ergun`, `SyamlalOBrien` | `swarmCorrection` | [`drag`] |
//! | `RASModel` (turbulenceProperties.particles) | `kineticTheory`, `phasePressure` | kineticTheoryCoeffs; `preAlphaExp expMax alphaMax g0` (phasePressureCoeffs) | [`particle_stress`], [`phase_pressure`] |
//!
//! Each model's file opens with its formula and source, and says where OpenFOAM or MFIX
//! differ. A `<Name>Coeffs` sub-dictionary is optional as in OpenFOAM (`optionalSubDict`):
//! without it the coefficients are read from the parent dictionary. Errors name the file,
//! line and keyword; an unknown model name lists the valid ones.
//!
//! # Conventions
//!
//! - SI units. Θ \[m²/s²\] is the granular temperature, Θ = 2/3 q_p² (the seed's notation).
//! - Pressures p_s, p_f \[Pa\] and viscosities μ, λ \[Pa s\], κ \[kg/(m s)\] are *per unit mixture
//!   volume* (they already contain α, as in Gidaspow's book and OpenFOAM, which uses ρ·nut
//!   without α): the particle stress is τ_p = −(p_s + p_f) I + 2 (μ_s + μ_f) D_dev + λ tr(D) I
//!   and enters the particle momentum equation as ∇·τ_p. If the solver writes the seed's
//!   −∇·(α_p Σ_p) (SPEC §4), then Σ_p = −τ_p/α_p. Viscosities are dynamic (OpenFOAM's
//!   kinematic `nut` times ρ_s).
//! - Strain rate: D = sym(∇U), D_dev = D − tr(D)/3 I, and the invariant passed to the frictional
//!   viscosities is dd = D_dev:D_dev ([`frictional_stress::dev_strain_sq`]); the seed's
//!   S = 2 D_dev, Schaeffer's I_2D = dd/2.
//! - Derivatives with respect to α (for the implicit particle-pressure term, OpenFOAM's
//!   `pPrime`) are the exact derivatives of the functions returned, regularisations and clips
//!   included (checked against finite differences in the tests). OpenFOAM's `g0prime` of
//!   `SinclairJackson` and `frictionalPressurePrime` of the Johnson–Jackson models are not
//!   (they are larger in the clipped/floored ranges); each file says how.
//! - Functions clamp α at 0 and Θ at 0 where a negative value would give NaN; they do not
//!   clamp Θ from above (OpenFOAM's \[0, 100\] limit is [`granular_temperature::THETA_MAX`]) nor
//!   cap viscosities ([`kinetic_theory::KineticTheory::limit_viscosity`] applies `maxNut`).

pub mod coeffs;
pub mod conductivity;
pub mod drag;
pub mod frictional_stress;
pub mod granular_pressure;
pub mod granular_temperature;
pub mod kinetic_theory;
pub mod particle_stress;
pub mod phase_pressure;
pub mod radial;
pub mod viscosity;

pub use drag::Drag;
pub use kinetic_theory::KineticTheory;
pub use particle_stress::ParticleStress;
pub use phase_pressure::PhasePressure;

#[cfg(test)]
pub(crate) mod test_util {
    use crate::io::foam::{parse_str, Dict};

    /// A dictionary from OpenFOAM text.
    pub fn dict(text: &str) -> Dict {
        parse_str(text, "test").unwrap().dict
    }

    /// |got − want| <= rtol |want| (exact when rtol = 0).
    #[track_caller]
    pub fn assert_close(got: f64, want: f64, rtol: f64) {
        let ok = if rtol == 0.0 {
            got == want
        } else {
            (got - want).abs() <= rtol * want.abs()
        };
        assert!(ok, "got {got:e}, want {want:e} (rtol {rtol:e})");
    }

    /// The analytic derivative `d` of `f` at `x` against a central finite difference, within
    /// `tol` relative to |d| + |f(x)| (the scale of the function).
    #[track_caller]
    pub fn fd_check(f: impl Fn(f64) -> f64, d: f64, x: f64, tol: f64) {
        let h = 1e-6 * x.abs().max(1e-3);
        let fd = (f(x + h) - f(x - h)) / (2.0 * h);
        let scale = d.abs() + f(x).abs();
        assert!(
            (fd - d).abs() <= tol * scale.max(1e-300),
            "at {x}: analytic {d:e}, finite difference {fd:e}"
        );
    }
}
