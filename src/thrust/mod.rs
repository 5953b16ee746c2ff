//! Thrust models: how much acceleration the spacecraft gets for a given control.

pub mod spsd;
pub mod steered;

pub use spsd::Spsd;
