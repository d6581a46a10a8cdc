//! Solvers, one file per algorithm stage, and the time loop.

pub mod ale;
pub mod fv_options;
pub mod laminar;
pub mod linsolve;
pub mod log;
pub mod mrf;
pub mod piso;
pub mod run;
pub mod two_phase;
