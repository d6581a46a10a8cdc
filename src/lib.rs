//! granfoam: a finite-volume solver for dense gas-particle flows in rotating equipment,
//! working natively on OpenFOAM case directories.
//!
//! See `ARCHITECTURE.md` for the module map and the data flow of a time step.
#![warn(missing_docs)]

pub mod io;
pub mod mesh;
pub mod meshgen;
