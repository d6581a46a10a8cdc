//! Smoothers (fvSolution `smoother`), used by `smoothSolver` and by GAMG on every level.
//!
//! A smoother applies a fixed number of sweeps of a stationary iteration
//! x ← x + M⁻¹ (b − A x):
//!
//! - `GaussSeidel`: M = D + L (forward sweep), see `smoother/gauss_seidel.rs`.
//! - `symGaussSeidel`: a forward then a backward sweep per sweep.
//! - `DIC` / `DILU`: M the diagonal incomplete factorisation of
//!   `preconditioner/dilu.rs`.
//! - `DICGaussSeidel` / `DILUGaussSeidel`: the DIC/DILU sweeps, then as many Gauss-Seidel
//!   sweeps.
//!
//! As in OpenFOAM, the DIC smoothers are selectable for symmetric matrices only and the DILU
//! ones for asymmetric matrices; `nonBlockingGaussSeidel` is accepted as `GaussSeidel` and
//! `FDIC` as `DIC`.

pub(crate) mod gauss_seidel;
pub(crate) mod ilu;

use super::csr::{Csr, Op};
use super::par::Partials;

/// Choice of smoother.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SmootherKind {
    /// Forward Gauss-Seidel.
    GaussSeidel,
    /// Forward + backward Gauss-Seidel.
    SymGaussSeidel,
    /// Diagonal incomplete Cholesky (symmetric matrices).
    Dic,
    /// Diagonal incomplete LU.
    Dilu,
    /// DIC sweeps followed by Gauss-Seidel sweeps (symmetric matrices).
    DicGaussSeidel,
    /// DILU sweeps followed by Gauss-Seidel sweeps.
    DiluGaussSeidel,
}

impl SmootherKind {
    /// OpenFOAM's name.
    pub fn name(self) -> &'static str {
        match self {
            SmootherKind::GaussSeidel => "GaussSeidel",
            SmootherKind::SymGaussSeidel => "symGaussSeidel",
            SmootherKind::Dic => "DIC",
            SmootherKind::Dilu => "DILU",
            SmootherKind::DicGaussSeidel => "DICGaussSeidel",
            SmootherKind::DiluGaussSeidel => "DILUGaussSeidel",
        }
    }

    /// Valid names for a symmetric (`true`) or asymmetric matrix.
    pub fn valid_names(symmetric: bool) -> &'static [&'static str] {
        if symmetric {
            &[
                "GaussSeidel",
                "symGaussSeidel",
                "DIC",
                "FDIC",
                "DICGaussSeidel",
                "nonBlockingGaussSeidel",
            ]
        } else {
            &[
                "GaussSeidel",
                "symGaussSeidel",
                "DILU",
                "DILUGaussSeidel",
                "nonBlockingGaussSeidel",
            ]
        }
    }

    /// From an OpenFOAM name (None when unknown for this matrix type).
    pub fn from_name(name: &str, symmetric: bool) -> Option<Self> {
        Some(match name {
            "GaussSeidel" | "nonBlockingGaussSeidel" => SmootherKind::GaussSeidel,
            "symGaussSeidel" => SmootherKind::SymGaussSeidel,
            "DIC" | "FDIC" if symmetric => SmootherKind::Dic,
            // equal lower and upper coefficients (see PreconditionerKind::from_name): DILU is DIC
            "DILU" if symmetric => SmootherKind::Dic,
            "DILU" => SmootherKind::Dilu,
            "DICGaussSeidel" if symmetric => SmootherKind::DicGaussSeidel,
            "DILUGaussSeidel" if symmetric => SmootherKind::DicGaussSeidel,
            "DILUGaussSeidel" => SmootherKind::DiluGaussSeidel,
            _ => return None,
        })
    }
}

/// A smoother with its workspace (and factorisation).
#[derive(Debug, Clone)]
pub(crate) struct Smoother {
    kind: SmootherKind,
    gs: gauss_seidel::GaussSeidel,
    ilu: ilu::IluSmoother,
}

impl Smoother {
    /// A smoother of `kind` working on blocks of `block` cells.
    pub fn new(kind: SmootherKind, block: usize) -> Self {
        Smoother {
            kind,
            gs: gauss_seidel::GaussSeidel::new(block),
            ilu: ilu::IluSmoother::new(block),
        }
    }

    /// Prepare for new matrix values.
    pub fn update(&mut self, a: &Csr) {
        if !matches!(
            self.kind,
            SmootherKind::GaussSeidel | SmootherKind::SymGaussSeidel
        ) {
            self.ilu.factor(a);
        }
    }

    /// `sweeps` sweeps on A x = b.
    pub fn smooth(
        &mut self,
        op: &Op,
        x: &mut [f64],
        b: &[f64],
        sweeps: usize,
        parts: &mut Partials,
    ) {
        match self.kind {
            SmootherKind::GaussSeidel => self.gs.smooth(op, x, b, sweeps, false, parts),
            SmootherKind::SymGaussSeidel => self.gs.smooth(op, x, b, sweeps, true, parts),
            SmootherKind::Dic | SmootherKind::Dilu => self.ilu.smooth(op, x, b, sweeps, parts),
            SmootherKind::DicGaussSeidel | SmootherKind::DiluGaussSeidel => {
                self.ilu.smooth(op, x, b, sweeps, parts);
                self.gs.smooth(op, x, b, sweeps, false, parts);
            }
        }
    }
}
