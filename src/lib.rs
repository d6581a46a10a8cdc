//! granfoam: a finite-volume solver for dense gas-particle flows in rotating equipment,
//! working natively on OpenFOAM case directories.
//!
//! See `ARCHITECTURE.md` for the module map and the data flow of a time step.
#![warn(missing_docs)]
// Index loops over cells and faces are the natural form of FV code.
#![allow(clippy::needless_range_loop)]

pub mod app;
pub mod case;
pub mod discretisation;
pub mod fields;
pub mod fvc;
pub mod fvm;
pub mod io;
pub mod linear;
pub mod matrix;
pub mod mesh;
/// Mesh generators (drum) and importers.
pub mod meshgen;
/// Closures of the two-fluid granular model (issue 5).
pub mod models;
pub mod motion;
pub mod nonconformal;
pub mod solver;
