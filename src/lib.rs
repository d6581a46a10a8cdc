//! granfoam: a finite-volume solver for dense gas-particle flows in rotating equipment,
//! working natively on OpenFOAM case directories.
//!
//! See `ARCHITECTURE.md` for the module map and the data flow of a time step.
#![warn(missing_docs)]

pub mod app;
pub mod case;
pub mod fields;
pub mod io;
pub mod mesh;
/// Mesh generators (drum) and importers.
pub mod meshgen;
pub mod matrix;
