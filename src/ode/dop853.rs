//! placeholder
pub struct Dop853;
