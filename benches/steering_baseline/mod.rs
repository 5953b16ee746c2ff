//! The pre-change full-dynamics optimum (see `nested_brent.rs`).
pub mod nested_brent;
mod v3;
