pub mod annulus;
pub mod drum;
pub mod import;
pub mod merge;
