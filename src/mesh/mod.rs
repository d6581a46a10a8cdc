//! Polyhedral mesh: topology (flat arrays), building from cells, cached geometry, checks.

pub mod builder;
pub mod poly_mesh;

pub use poly_mesh::{Label, Patch, PolyMesh, Vec3, Zone};
pub mod geometry;
pub mod io;

pub use geometry::Geometry;
pub use io::{read_poly_mesh, read_poly_mesh_dir, write_poly_mesh, write_poly_mesh_dir, MeshError};
pub mod check;
