//! A case directory: control dictionaries and time directories.

pub mod control;
pub mod time_dirs;

pub use control::{ControlDict, FvSchemes, FvSolution, SolverControls};
pub use time_dirs::{
    latest_time, list_times, read_uniform_time, time_name, write_time_dir, write_uniform_time,
    TimeDir,
};
