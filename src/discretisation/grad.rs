//! gradSchemes: which cell-gradient reconstruction to use (the computations are in
//! [`crate::fvc::grad`]).
//!
//! * `Gauss linear`:   (∇ψ)_P = (1/V_P) Σ_f S_f ψ_f, ψ_f = w ψ_P + (1−w) ψ_N;
//! * `leastSquares`:   (∇ψ)_P = G_P⁻¹ Σ_f w_f d_f (ψ_f′ − ψ_P), G_P = Σ_f w_f d_f ⊗ d_f,
//!   w_f = 1/|d_f|², d_f = C_N − C_P (boundary: the patch-normal delta n (n·(C_f − C_P)));
//! * `leastSquares faceCentred` (granfoam): as `leastSquares` with the full boundary delta
//!   d_f = C_f − C_P, the boundary value sitting where it belongs (OpenFOAM's patch-normal
//!   delta makes the gradient of a cell whose centre is off its boundary faces' normals
//!   O(1) wrong: use this one with the `boundaryCorrected`/`skewCorrected` snGrad);
//! * `leastSquares quadratic` (granfoam): (g, H) = argmin Σ_j w_j (ψ_j − ψ_P − d_j·g −
//!   ½ d_jᵀ H d_j)², w_j = 1/|d_j|⁴, over the cells of the two face-neighbour rings of P and
//!   the boundary faces (at C_f) of P and of its neighbours; (∇ψ)_P = g is second-order
//!   accurate on any mesh (cells whose fit is ill-conditioned fall back to `faceCentred`);
//! * `cellLimited <scheme> <k>`: the gradient scaled by the cell's minmod limiter
//!   λ_P = min_f min(1, Δ±_P / ((C_f − C_P)·∇ψ_P)) with Δ+_P = max_N ψ_N − ψ_P, Δ−_P = min_N
//!   ψ_N − ψ_P (neighbours and boundary face values), each widened by (1/k − 1)(Δ+ − Δ−) when
//!   k < 1.

/// The unlimited reconstruction.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum GradBase {
    /// Green-Gauss with linear face interpolation.
    GaussLinear,
    /// Inverse-distance-squared weighted least squares over face neighbours.
    LeastSquares,
    /// Least squares with the full boundary delta C_f − C_P (`leastSquares faceCentred`).
    LeastSquaresFaceCentred,
    /// Quadratic least squares over two face-neighbour rings, second-order accurate
    /// (`leastSquares quadratic`).
    LeastSquaresQuadratic,
}

/// A gradient scheme: a reconstruction and an optional cell limiter.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GradScheme {
    /// Reconstruction.
    pub base: GradBase,
    /// `cellLimited` coefficient k in [0, 1] (1: fully limited to the neighbour range).
    pub cell_limited: Option<f64>,
}

impl GradScheme {
    /// `Gauss linear`.
    pub const GAUSS_LINEAR: GradScheme = GradScheme {
        base: GradBase::GaussLinear,
        cell_limited: None,
    };
    /// `leastSquares`.
    pub const LEAST_SQUARES: GradScheme = GradScheme {
        base: GradBase::LeastSquares,
        cell_limited: None,
    };
    /// `leastSquares faceCentred`.
    pub const LEAST_SQUARES_FACE_CENTRED: GradScheme = GradScheme {
        base: GradBase::LeastSquaresFaceCentred,
        cell_limited: None,
    };
    /// `leastSquares quadratic`.
    pub const LEAST_SQUARES_QUADRATIC: GradScheme = GradScheme {
        base: GradBase::LeastSquaresQuadratic,
        cell_limited: None,
    };
    /// This scheme with `cellLimited … k`.
    pub fn cell_limited(self, k: f64) -> GradScheme {
        GradScheme {
            cell_limited: Some(k),
            ..self
        }
    }
}

impl Default for GradScheme {
    fn default() -> Self {
        GradScheme::GAUSS_LINEAR
    }
}

/// Valid gradSchemes entries, for error messages.
pub const VALID_GRAD: &str = "Gauss linear, leastSquares, leastSquares faceCentred, \
     leastSquares quadratic, cellLimited <one of these> <k>";

/// Parse the words of a gradSchemes entry; `Err(word)` names the offending word.
pub(crate) fn parse_grad(w: &[String]) -> Result<GradScheme, String> {
    let first = w.first().map(|x| x.as_str()).unwrap_or("");
    match first {
        "Gauss" => match w.get(1).map(|x| x.as_str()) {
            Some("linear") if w.len() == 2 => Ok(GradScheme::GAUSS_LINEAR),
            Some(x) => Err(x.to_string()),
            None => Err("Gauss".into()),
        },
        "leastSquares" => match (w.get(1).map(|x| x.as_str()), w.len()) {
            (None, _) => Ok(GradScheme::LEAST_SQUARES),
            (Some("faceCentred"), 2) => Ok(GradScheme::LEAST_SQUARES_FACE_CENTRED),
            (Some("quadratic"), 2) => Ok(GradScheme::LEAST_SQUARES_QUADRATIC),
            _ => Err(w.join(" ")),
        },
        "cellLimited" => {
            if w.len() < 3 {
                return Err(w.join(" "));
            }
            let base = parse_grad(&w[1..w.len() - 1])?;
            if base.cell_limited.is_some() {
                return Err(w.join(" "));
            }
            let last = &w[w.len() - 1];
            let k: f64 = last.parse().map_err(|_| last.clone())?;
            if !(0.0..=1.0).contains(&k) {
                return Err(format!("{last} (k must be in [0, 1])"));
            }
            Ok(base.cell_limited(k))
        }
        _ => Err(w.join(" ")),
    }
}
