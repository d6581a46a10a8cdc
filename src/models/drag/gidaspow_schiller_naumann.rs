//! `GidaspowSchillerNaumann` (keyword `residualRe`):
//! K = 3/4 C_D α_d α_c ρ_c |U_r| / d · α_c^(−2.65), C_D = 24/Re_s (1 + 0.15 Re_s^0.687) for
//! Re_s = α_c Re < 1000, 0.44 above — the same formula as [`super::WenYu`].
//!
//! Source: Enwald, H., Peirano, E. & Almstedt, A.-E. (1996), "Eulerian two-phase flow theory
//! applied to fluidization", Int. J. Multiphase Flow 22 Suppl., 21–66, eq. 86–87 (OpenFOAM's
//! header says the same: identical to Wen & Yu in van Wachem's thesis, Table 3.6).
//!
//! OpenFOAM differs in the Newton branch: its C_D Re there is 0.44 Re_s α_c^(−1.65), α_c times
//! the published value (the division by α_c of its Stokes branch is missing), so its K jumps by
//! a factor α_c at Re_s = 1000. granfoam follows the paper; the two agree for Re_s < 1000,
//! which covers the seed's drums (Re ≈ 200 at 1 m/s slip for 3 mm beads in air).

use super::{DragModel, WenYu};
use crate::io::foam::{Dict, FoamError};

/// Gidaspow's Schiller–Naumann form (Enwald et al. 1996).
#[derive(Debug, Clone, PartialEq)]
pub struct GidaspowSchillerNaumann {
    /// The (identical) Wen–Yu formula.
    pub wen_yu: WenYu,
}

impl GidaspowSchillerNaumann {
    /// From the drag entry.
    pub fn from_dict(d: &Dict, residual_alpha_c: f64) -> Result<Self, FoamError> {
        Ok(GidaspowSchillerNaumann {
            wen_yu: WenYu::from_dict(d, residual_alpha_c)?,
        })
    }
}

impl DragModel for GidaspowSchillerNaumann {
    fn name(&self) -> &'static str {
        "GidaspowSchillerNaumann"
    }
    fn cd_re(&self, alpha_d: f64, re: f64) -> f64 {
        self.wen_yu.cd_re(alpha_d, re)
    }
}
