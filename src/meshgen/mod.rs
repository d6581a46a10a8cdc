pub mod drum;
pub mod import;
