//! GAMG: geometric-agglomeration algebraic multigrid (OpenFOAM's `GAMG` solver).

pub(crate) mod agglomeration;
pub(crate) mod coarsest;
#[allow(clippy::module_inception)]
pub(crate) mod gamg;

pub use gamg::{face_area_pair_weights, Agglomerator, Gamg, GamgParams};
