//! Solvers, one file per algorithm stage, and the time loop.

pub mod linsolve;
pub mod log;
pub mod piso;
pub mod run;
