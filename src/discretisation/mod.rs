//! Schemes selected by their fvSchemes names, with errors listing the valid ones.
//!
//! | section                | entries understood |
//! |------------------------|--------------------|
//! | `ddtSchemes`           | `Euler`, `backward`, `steadyState` |
//! | `divSchemes`           | `[bounded] Gauss linear / skewCorrected linear [<grad>] / upwind / linearUpwind <grad> / limitedLinear <k> / vanLeer` |
//! | `laplacianSchemes`     | `Gauss linear corrected / uncorrected / orthogonal / limited [corrected] <ψ> / boundaryCorrected / skewCorrected` |
//! | `gradSchemes`          | `Gauss linear`, `leastSquares`, `leastSquares faceCentred`, `leastSquares quadratic`, `cellLimited <scheme> <k>` |
//! | `interpolationSchemes` | `linear`, `skewCorrected linear [<grad>]` |
//! | `snGradSchemes`        | `corrected`, `uncorrected`, `orthogonal`, `limited [corrected] <ψ>`, `boundaryCorrected`, `skewCorrected` |
//!
//! `<grad>` names a gradSchemes entry (e.g. `grad(T)`). Entries marked (granfoam) below are
//! not OpenFOAM's; every OpenFOAM entry gives OpenFOAM's result.
//!
//! The time schemes (matrices in [`crate::fvm`]):
//!
//! * `Euler`:    ∂ψ/∂t ≈ (ψ − ψ⁰)/Δt;
//! * `backward`: ∂ψ/∂t ≈ (c ψ − c₀ ψ⁰ + c₀₀ ψ⁰⁰)/Δt with c = 1 + Δt/(Δt + Δt⁰),
//!   c₀₀ = Δt²/(Δt⁰ (Δt + Δt⁰)), c₀ = c + c₀₀ (second order; Euler while ψ⁰⁰ is missing);
//! * `steadyState`: 0.
//!
//! The surface-normal gradient (laplacian and snGrad):
//! (∂ψ/∂n)_f = Δ⊥_f (ψ_N − ψ_P) + λ_f k_f·(∇ψ)_f with Δ⊥ = 1/max(n·d, 0.05|d|),
//! k = n − Δ⊥ d and λ = 1 (corrected), 0 (uncorrected; `orthogonal` also uses Δ = 1/|d|) or
//! min(1, ψ/(1 − ψ) |Δ⊥ (ψ_N − ψ_P)| / |k·(∇ψ)_f|) (limited ψ); on patches the condition's
//! gic ψ_P + gbc (fixedValue: Δ (ψ_b − ψ_P) with Δ = 1/(n·(C_f − C_P)), OpenFOAM's
//! patch-normal delta). Two extensions (granfoam) for skewed meshes, terms in
//! [`crate::fvc::skew`]:
//!
//! * `boundaryCorrected`: `corrected`, plus on the faces of value-fixing patches the boundary
//!   non-orthogonal correction gic t_f·(∇ψ)_P, t_f = d − n (n·d), d = C_f − C_P; for
//!   fixedValue (∂ψ/∂n)_b = (ψ_b − ψ_P − (∇ψ)_P·(d − n (n·d)))/(n·d), exact for linear ψ
//!   (OpenFOAM's is first order in the solution once cell centres are off their boundary
//!   faces' normals). Needs a gradient that is consistent at boundary cells: `leastSquares
//!   faceCentred` or `leastSquares quadratic` (OpenFOAM's `leastSquares` is not);
//! * `skewCorrected`: `boundaryCorrected`, plus the skewness terms Δ⊥ m_f·((∇ψ)_N − (∇ψ)_P) +
//!   k·(H_f s_f) inside (m_f = C_f − ½ (C_P + C_N), s_f = C_f − C_i, H the Hessian of the cell
//!   gradient) and n·(H_P d) + ½ gic dᵀ H_P d on value-fixing patches: exact for quadratic ψ
//!   with exact cell gradients. Second order on tetrahedra and polyhedra with the
//!   second-order `leastSquares quadratic` gradient.

pub mod convection;
pub mod grad;

pub use convection::{ConvectionScheme, DivScheme};
pub use grad::{GradBase, GradScheme};

use crate::case::FvSchemes;
use crate::io::foam::{FoamError, Item};

/// Time derivative schemes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum DdtScheme {
    /// First-order implicit.
    Euler,
    /// Second-order backward differencing (three time levels).
    Backward,
    /// No time derivative.
    Steady,
}

/// Laplacian / snGrad surface-normal gradient treatment.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LaplacianScheme {
    /// Non-orthogonal correction.
    Corrected,
    /// No correction, non-orthogonal delta coefficients.
    Uncorrected,
    /// Orthogonal delta coefficients.
    Orthogonal,
    /// Correction limited by ψ (0 = uncorrected, 1 = corrected).
    Limited(f64),
    /// `corrected`, plus the non-orthogonal correction of value-fixing boundary faces
    /// (granfoam).
    BoundaryCorrected,
    /// `boundaryCorrected`, plus the skewness (Hessian) terms inside and on value-fixing
    /// boundary faces (granfoam).
    SkewCorrected,
}

impl LaplacianScheme {
    /// True when the scheme has an explicit (gradient) correction.
    pub fn needs_grad(&self) -> bool {
        !matches!(
            self,
            LaplacianScheme::Uncorrected | LaplacianScheme::Orthogonal
        )
    }
    /// True when fixed-value boundary faces are corrected.
    pub fn corrects_boundary(&self) -> bool {
        matches!(
            self,
            LaplacianScheme::BoundaryCorrected | LaplacianScheme::SkewCorrected
        )
    }
}

/// snGradSchemes entries are the laplacian's surface-normal gradient schemes.
pub type SnGradScheme = LaplacianScheme;

/// interpolationSchemes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum InterpolationScheme {
    /// ψ_f = w ψ_P + (1 − w) ψ_N.
    Linear,
    /// ψ_f = w ψ_P + (1 − w) ψ_N + s_f·(∇ψ)_f, the correction gradient by the scheme
    /// (`skewCorrected linear`: Gauss linear, as OpenFOAM).
    SkewCorrectedLinear(GradScheme),
}

fn words(items: &[Item]) -> Vec<String> {
    items
        .iter()
        .filter_map(|i| match i {
            Item::Word(w) => Some(w.clone()),
            Item::Label(x) => Some(x.to_string()),
            Item::Scalar(x) => Some(x.to_string()),
            _ => None,
        })
        .collect()
}

fn bad(s: &FvSchemes, section: &str, term: &str, got: &str, valid: &str) -> FoamError {
    let loc = s
        .dict
        .sub_dict(section)
        .map(|d| {
            if d.contains(term) {
                d.location(term)
            } else {
                d.location("default")
            }
        })
        .unwrap_or_else(|| s.dict.location(section));
    FoamError::content(
        loc,
        format!("{section} '{term}': unknown or unsupported scheme '{got}' (valid: {valid})"),
    )
}

/// ddtSchemes entry for `term`.
pub fn ddt_scheme(s: &FvSchemes, term: &str) -> Result<DdtScheme, FoamError> {
    let w = words(&s.scheme("ddtSchemes", term)?);
    match w.first().map(|x| x.as_str()) {
        Some("Euler") => Ok(DdtScheme::Euler),
        Some("backward") => Ok(DdtScheme::Backward),
        Some("steadyState") => Ok(DdtScheme::Steady),
        other => Err(bad(
            s,
            "ddtSchemes",
            term,
            other.unwrap_or(""),
            "Euler, backward, steadyState",
        )),
    }
}

/// gradSchemes entry for `term` (e.g. `grad(p)`).
pub fn grad_scheme(s: &FvSchemes, term: &str) -> Result<GradScheme, FoamError> {
    let w = words(&s.scheme("gradSchemes", term)?);
    grad::parse_grad(&w).map_err(|got| bad(s, "gradSchemes", term, &got, grad::VALID_GRAD))
}

/// The convected field of a divSchemes term: `div(phi,U)` → `U`.
fn convected_field(term: &str) -> &str {
    let inner = term
        .strip_prefix("div(")
        .and_then(|t| t.strip_suffix(')'))
        .unwrap_or(term);
    inner.rsplit(',').next().unwrap_or(inner)
}

/// divSchemes entry for `term` (e.g. `div(phi,U)`), with the `bounded` prefix.
pub fn div_scheme(s: &FvSchemes, term: &str) -> Result<DivScheme, FoamError> {
    let mut w = words(&s.scheme("divSchemes", term)?);
    let bounded = w.first().map(|x| x.as_str()) == Some("bounded");
    if bounded {
        w.remove(0);
    }
    if w.first().map(|x| x.as_str()) != Some("Gauss") {
        return Err(bad(
            s,
            "divSchemes",
            term,
            &w.join(" "),
            convection::VALID_CONVECTION,
        ));
    }
    let field = convected_field(term);
    let limiter_grad = || grad_scheme(s, &format!("grad({field})"));
    let name = w.get(1).map(|x| x.as_str()).unwrap_or("");
    let arg = w.get(2).map(|x| x.as_str());
    let n_args = w.len() - 2.min(w.len());
    let unsupported = |got: &str| bad(s, "divSchemes", term, got, convection::VALID_CONVECTION);
    let scheme = match (name, n_args) {
        ("linear", 0) => ConvectionScheme::Linear,
        ("skewCorrected", 1) if arg == Some("linear") => {
            ConvectionScheme::SkewCorrectedLinear(GradScheme::GAUSS_LINEAR)
        }
        ("skewCorrected", 2) if arg == Some("linear") => {
            ConvectionScheme::SkewCorrectedLinear(grad_scheme(s, &w[3])?)
        }
        ("upwind", 0) => ConvectionScheme::Upwind,
        ("linearUpwind", 1) => ConvectionScheme::LinearUpwind(grad_scheme(s, arg.unwrap_or(""))?),
        (lim @ ("limitedLinear" | "limitedLinearV"), 1) => {
            let a = arg.unwrap_or("");
            let k: f64 = a.parse().map_err(|_| unsupported(&w[1..].join(" ")))?;
            if !(0.0..=1.0).contains(&k) {
                return Err(bad(
                    s,
                    "divSchemes",
                    term,
                    &w[1..].join(" "),
                    &format!("{lim} <k> with 0 <= k <= 1"),
                ));
            }
            let grad = limiter_grad()?;
            if lim == "limitedLinear" {
                ConvectionScheme::LimitedLinear { k, grad }
            } else {
                ConvectionScheme::LimitedLinearV { k, grad }
            }
        }
        ("vanLeer", 0) => ConvectionScheme::VanLeer {
            grad: limiter_grad()?,
        },
        _ => return Err(unsupported(&w[1..].join(" "))),
    };
    Ok(DivScheme { scheme, bounded })
}

/// divSchemes entry for `term` (e.g. `div(phi,U)`): the interpolation only. A `bounded`
/// prefix is accepted and dropped here (it vanishes for a conservative flux); use
/// [`div_scheme`] and [`crate::fvm::div_bounded`] to honour it.
pub fn convection_scheme(s: &FvSchemes, term: &str) -> Result<ConvectionScheme, FoamError> {
    div_scheme(s, term).map(|d| d.scheme)
}

/// [`convection_scheme`] where the solver has a default: `Gauss upwind` when fvSchemes has no
/// entry for `term` (nor a usable `default`), an error naming the entry when it has one the
/// solver cannot run (not upwind in its place).
pub fn convection_scheme_or_upwind(
    s: &FvSchemes,
    term: &str,
) -> Result<ConvectionScheme, FoamError> {
    if s.scheme("divSchemes", term).is_err() {
        return Ok(ConvectionScheme::Upwind);
    }
    convection_scheme(s, term)
}

/// Parse the snGrad part (`corrected`, `limited corrected 0.33`, …); Err(word) when unknown.
fn parse_sn_grad(w: &[String]) -> Result<LaplacianScheme, String> {
    let at = |i: usize| w.get(i).map(|x| x.as_str());
    match at(0) {
        Some("corrected") if w.len() == 1 => Ok(LaplacianScheme::Corrected),
        Some("uncorrected") if w.len() == 1 => Ok(LaplacianScheme::Uncorrected),
        Some("orthogonal") if w.len() == 1 => Ok(LaplacianScheme::Orthogonal),
        Some("boundaryCorrected") if w.len() == 1 => Ok(LaplacianScheme::BoundaryCorrected),
        Some("skewCorrected") if w.len() == 1 => Ok(LaplacianScheme::SkewCorrected),
        Some("limited") => {
            // `limited <psi>` or `limited corrected <psi>` (the OpenFOAM ≥ v1712 form)
            let num = match (at(1), at(2)) {
                (Some("corrected"), Some(x)) if w.len() == 3 => x,
                (Some(x), None) => x,
                _ => return Err(w.join(" ")),
            };
            let v: f64 = num.parse().map_err(|_| w.join(" "))?;
            if !(0.0..=1.0).contains(&v) {
                return Err(format!("{} (psi must be in [0, 1])", w.join(" ")));
            }
            Ok(LaplacianScheme::Limited(v))
        }
        _ => Err(w.join(" ")),
    }
}

const VALID_SN_GRAD: &str = "corrected, uncorrected, orthogonal, limited [corrected] <psi>, \
     boundaryCorrected, skewCorrected";

/// laplacianSchemes entry for `term`.
pub fn laplacian_scheme(s: &FvSchemes, term: &str) -> Result<LaplacianScheme, FoamError> {
    let w = words(&s.scheme("laplacianSchemes", term)?);
    if w.first().map(|x| x.as_str()) != Some("Gauss") {
        return Err(bad(
            s,
            "laplacianSchemes",
            term,
            &w.join(" "),
            "Gauss linear corrected|uncorrected|orthogonal|limited [corrected] <psi>|\
             boundaryCorrected|skewCorrected",
        ));
    }
    if w.get(1).map(|x| x.as_str()) != Some("linear") {
        return Err(bad(
            s,
            "laplacianSchemes",
            term,
            w.get(1).map(|x| x.as_str()).unwrap_or(""),
            "linear",
        ));
    }
    parse_sn_grad(&w[2..]).map_err(|got| bad(s, "laplacianSchemes", term, &got, VALID_SN_GRAD))
}

/// snGradSchemes entry for `term`.
pub fn sn_grad_scheme(s: &FvSchemes, term: &str) -> Result<SnGradScheme, FoamError> {
    let w = words(&s.scheme("snGradSchemes", term)?);
    parse_sn_grad(&w).map_err(|got| bad(s, "snGradSchemes", term, &got, VALID_SN_GRAD))
}

const VALID_INTERPOLATION: &str = "linear, skewCorrected linear [<gradSchemes entry>]";

/// interpolationSchemes entry for `term`.
pub fn interpolation_scheme(s: &FvSchemes, term: &str) -> Result<InterpolationScheme, FoamError> {
    let w = words(&s.scheme("interpolationSchemes", term)?);
    let at = |i: usize| w.get(i).map(|x| x.as_str());
    match (at(0), at(1), w.len()) {
        (Some("linear"), _, 1) => Ok(InterpolationScheme::Linear),
        (Some("skewCorrected"), Some("linear"), 2) => Ok(InterpolationScheme::SkewCorrectedLinear(
            GradScheme::GAUSS_LINEAR,
        )),
        (Some("skewCorrected"), Some("linear"), 3) => Ok(InterpolationScheme::SkewCorrectedLinear(
            grad_scheme(s, &w[2])?,
        )),
        _ => Err(bad(
            s,
            "interpolationSchemes",
            term,
            &w.join(" "),
            VALID_INTERPOLATION,
        )),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::io::foam::parse_str;

    fn schemes(text: &str) -> FvSchemes {
        FvSchemes {
            dict: parse_str(text, "fvSchemes").unwrap().dict,
        }
    }

    const TEXT: &str = "ddtSchemes { default backward; }
gradSchemes { default Gauss linear; grad(U) cellLimited leastSquares 0.5; grad(T) leastSquares;
  grad(q) leastSquares quadratic; grad(c) leastSquares faceCentred; grad(e) leastSquares cubic; }
divSchemes { default none; div(phi,U) bounded Gauss linearUpwind grad(U);
  div(phi,T) Gauss limitedLinear 1; div(phi,k) Gauss vanLeer; div(phi,e) Gauss upwind;
  div(phi,f) Gauss cubic; div(phi,g) Gauss limitedLinear 2; div(phi,s) Gauss skewCorrected linear;
  div(phi,q) Gauss skewCorrected linear grad(q); div(phi,r) Gauss skewCorrected upwind; }
laplacianSchemes { default Gauss linear limited corrected 0.33; lap(a) Gauss linear limited 0.5;
  lap(b) Gauss linear skewed; lap(c) Gauss linear boundaryCorrected;
  lap(d) Gauss linear skewCorrected; }
interpolationSchemes { default linear; interpolate(s) skewCorrected linear;
  interpolate(q) skewCorrected linear grad(q); interpolate(r) skewCorrected; }
snGradSchemes { default corrected; sn(a) limited 0.5; sn(c) boundaryCorrected; sn(d) skewCorrected; }
";

    /// `limitedLinearV k` is read (with the limiter's gradient of the convected field); where
    /// a solver defaults to upwind, a missing entry gives upwind and one it cannot run an
    /// error naming it (it used to give upwind too, silently).
    #[test]
    fn limited_linear_v_and_the_upwind_default() {
        let s = schemes(
            "gradSchemes { default Gauss linear; grad(U.a) leastSquares; }
divSchemes { default none; div(alphaRhoPhi.a,U.a) Gauss limitedLinearV 1;
  div(alphaRhoPhi.b,U.b) Gauss limitedLinearW 1; div(phi,q) Gauss limitedLinearV 2; }",
        );
        assert_eq!(
            convection_scheme_or_upwind(&s, "div(alphaRhoPhi.a,U.a)").unwrap(),
            ConvectionScheme::LimitedLinearV {
                k: 1.0,
                grad: GradScheme::LEAST_SQUARES
            }
        );
        assert_eq!(
            convection_scheme_or_upwind(&s, "div(alphaRhoPhi.c,U.c)").unwrap(),
            ConvectionScheme::Upwind
        );
        let e = convection_scheme_or_upwind(&s, "div(alphaRhoPhi.b,U.b)")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("limitedLinearW") && e.contains("limitedLinearV <k>"),
            "{e}"
        );
        let e = convection_scheme(&s, "div(phi,q)").unwrap_err().to_string();
        assert!(e.contains("0 <= k <= 1"), "{e}");
    }

    #[test]
    fn selects_all_schemes() {
        let s = schemes(TEXT);
        assert_eq!(ddt_scheme(&s, "ddt(U)").unwrap(), DdtScheme::Backward);
        assert_eq!(
            div_scheme(&s, "div(phi,U)").unwrap(),
            DivScheme {
                scheme: ConvectionScheme::LinearUpwind(GradScheme::LEAST_SQUARES.cell_limited(0.5)),
                bounded: true
            }
        );
        assert_eq!(
            convection_scheme(&s, "div(phi,T)").unwrap(),
            ConvectionScheme::LimitedLinear {
                k: 1.0,
                grad: GradScheme::LEAST_SQUARES
            }
        );
        assert_eq!(
            convection_scheme(&s, "div(phi,k)").unwrap(),
            ConvectionScheme::VanLeer {
                grad: GradScheme::GAUSS_LINEAR
            }
        );
        assert_eq!(
            convection_scheme(&s, "div(phi,e)").unwrap(),
            ConvectionScheme::Upwind
        );
        assert_eq!(
            laplacian_scheme(&s, "lap(x)").unwrap(),
            LaplacianScheme::Limited(0.33)
        );
        assert_eq!(
            laplacian_scheme(&s, "lap(a)").unwrap(),
            LaplacianScheme::Limited(0.5)
        );
        assert_eq!(
            sn_grad_scheme(&s, "sn(a)").unwrap(),
            LaplacianScheme::Limited(0.5)
        );
        assert_eq!(
            sn_grad_scheme(&s, "sn(b)").unwrap(),
            LaplacianScheme::Corrected
        );
        assert_eq!(
            interpolation_scheme(&s, "interpolate(U)").unwrap(),
            InterpolationScheme::Linear
        );
    }

    #[test]
    fn selects_skew_schemes() {
        let s = schemes(TEXT);
        assert_eq!(
            convection_scheme(&s, "div(phi,s)").unwrap(),
            ConvectionScheme::SkewCorrectedLinear(GradScheme::GAUSS_LINEAR)
        );
        assert_eq!(
            convection_scheme(&s, "div(phi,q)").unwrap(),
            ConvectionScheme::SkewCorrectedLinear(GradScheme::LEAST_SQUARES_QUADRATIC)
        );
        assert_eq!(
            laplacian_scheme(&s, "lap(c)").unwrap(),
            LaplacianScheme::BoundaryCorrected
        );
        assert_eq!(
            laplacian_scheme(&s, "lap(d)").unwrap(),
            LaplacianScheme::SkewCorrected
        );
        assert_eq!(
            sn_grad_scheme(&s, "sn(c)").unwrap(),
            LaplacianScheme::BoundaryCorrected
        );
        assert_eq!(
            sn_grad_scheme(&s, "sn(d)").unwrap(),
            LaplacianScheme::SkewCorrected
        );
        assert_eq!(
            interpolation_scheme(&s, "interpolate(s)").unwrap(),
            InterpolationScheme::SkewCorrectedLinear(GradScheme::GAUSS_LINEAR)
        );
        assert_eq!(
            interpolation_scheme(&s, "interpolate(q)").unwrap(),
            InterpolationScheme::SkewCorrectedLinear(GradScheme::LEAST_SQUARES_QUADRATIC)
        );
        assert_eq!(
            grad_scheme(&s, "grad(c)").unwrap(),
            GradScheme::LEAST_SQUARES_FACE_CENTRED
        );
        assert_eq!(
            grad_scheme(&s, "grad(q)").unwrap(),
            GradScheme::LEAST_SQUARES_QUADRATIC
        );
        // OpenFOAM's defaults are unchanged
        assert!(!LaplacianScheme::Corrected.corrects_boundary());
        assert!(LaplacianScheme::Corrected.needs_grad());
        assert!(!LaplacianScheme::Uncorrected.needs_grad());
    }

    #[test]
    fn errors_name_location_and_valid_names() {
        let s = schemes(TEXT);
        for (e, want) in [
            (convection_scheme(&s, "div(phi,f)").unwrap_err(), "cubic"),
            (convection_scheme(&s, "div(phi,g)").unwrap_err(), "k <= 1"),
            (convection_scheme(&s, "div(phi,h)").unwrap_err(), "default"),
            (laplacian_scheme(&s, "lap(b)").unwrap_err(), "skewed"),
            (
                convection_scheme(&s, "div(phi,r)").unwrap_err(),
                "skewCorrected upwind",
            ),
            (
                interpolation_scheme(&s, "interpolate(r)").unwrap_err(),
                "skewCorrected",
            ),
            (grad_scheme(&s, "grad(e)").unwrap_err(), "cubic"),
        ] {
            let m = e.to_string();
            assert!(m.contains(want), "{m}");
            assert!(m.contains("fvSchemes:") || m.contains("default"), "{m}");
        }
        let m = convection_scheme(&s, "div(phi,f)").unwrap_err().to_string();
        assert!(m.contains("fvSchemes:6"), "{m}");
        assert!(m.contains("valid:") && m.contains("Gauss linear"), "{m}");
        let bad_grad = schemes("gradSchemes { default fourth; }");
        let m = grad_scheme(&bad_grad, "grad(p)").unwrap_err().to_string();
        assert!(m.contains("fourth") && m.contains("leastSquares"), "{m}");
        assert!(m.contains("leastSquares quadratic"), "{m}");
        // the new names are listed
        let m = laplacian_scheme(&s, "lap(b)").unwrap_err().to_string();
        assert!(
            m.contains("boundaryCorrected") && m.contains("skewCorrected"),
            "{m}"
        );
        let m = convection_scheme(&s, "div(phi,f)").unwrap_err().to_string();
        assert!(m.contains("skewCorrected linear"), "{m}");
        let m = interpolation_scheme(&s, "interpolate(r)")
            .unwrap_err()
            .to_string();
        assert!(m.contains("skewCorrected linear"), "{m}");
    }
}
