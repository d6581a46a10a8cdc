//! Non-conformal (rotor/stator) interfaces, in layers:
//!
//! * [`overlap`]: the geometric overlap engine (parameter-plane polygon intersection; knows
//!   nothing of finite volumes);
//! * [`stitch`]: turns the overlaps of a patch pair into finite-volume faces ("sub-faces"),
//!   one per overlapping (rotor face i, stator face j) pair, each an internal face of the
//!   stitched mesh between the two cells, so that every implicit operator sees it exactly as
//!   an internal face and one flux per sub-face is seen by both sides (conservative).
//!
//! Sub-face geometry: with w^r_ij = A_ij/A_i, w^s_ij = A_ij/A_j (parameter-plane areas, see
//! [`overlap`]) and S_i, S_j the area vectors of the two faces (each out of its own cell),
//!
//! S_ij = ½ (w^r_ij S_i − w^s_ij S_j)   (from the rotor cell to the stator cell),
//!
//! centre = the average of the overlap centroid mapped onto each face's plane. The two facets
//! are different chords of one surface, so a cell next to the interface is not exactly
//! closed with these vectors: the defect E_P = Σ_f S_f (stored in `Geometry::closure`) is
//! subtracted in Gauss gradients, ∇φ_P = (Σ_f φ_f S_f − φ_P E_P)/V_P, which keeps the gradient
//! of a uniform field zero.

pub mod overlap;
pub mod stitch;
