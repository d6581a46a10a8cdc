pub mod drum;
