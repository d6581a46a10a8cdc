//! A case directory: control dictionaries and time directories.

pub mod control;
pub mod time_dirs;

pub use control::{ControlDict, FvSchemes, FvSolution, SolverControls};
pub use time_dirs::{latest_time, list_times, time_name, write_time_dir, TimeDir};
