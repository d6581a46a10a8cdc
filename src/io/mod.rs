//! File input and output: OpenFOAM format and VTK.

pub mod foam;
pub mod vtk;
