//! Mesh motion: rigid rotation of cell zones (OpenFOAM's `solidBody` motion solver with
//! `rotatingMotion`), with exact swept-volume mesh fluxes.
//!
//! * Rotation about the axis through `origin` along the unit vector `a` by the angle
//!   θ(t) = ∫₀ᵗ ω dt (Rodrigues): x' = o + R(θ)(x − o),
//!   R(θ) v = v cos θ + (a × v) sin θ + a (a·v)(1 − cos θ). Points move from their original
//!   positions (`constant/polyMesh/points`, OpenFOAM's `points0`), so no drift accumulates.
//! * Geometric conservation law: each face's mesh flux is the volume its polygon sweeps when
//!   every point moves on the straight line from its old to its new position, divided by Δt.
//!   Split into the fan of triangles about the face's vertex average; the volume swept by a
//!   triangle whose vertices move linearly is exact:
//!   V = ū · (S₀ + 4 S_½ + S₁)/6, ū the mean vertex displacement and S₀, S_½, S₁ the triangle's
//!   area vectors at the start, midway and at the end (S(t) is quadratic in t). Neighbouring
//!   faces share their edges' ruled surfaces, so Σ_f V_f over a cell equals its volume change
//!   (zero for a rigid rotation) to round-off: a uniform field stays uniform.
//! * Geometry: rotation leaves volumes, areas, weights and delta coefficients unchanged; only
//!   the rotor's centres and vectors are rotated (no recomputation from points).

pub mod dict;
pub mod moving_mesh;
pub mod rigid;

pub use dict::{read_dynamic_mesh_dict, MotionSpec, RotatingZoneSpec};
pub use moving_mesh::MovingMesh;
pub use rigid::{rotation_matrix, swept_volume};
