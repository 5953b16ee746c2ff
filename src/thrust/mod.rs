//! Thrust models: how much acceleration the spacecraft gets for a given control.

pub mod spsd;

pub use spsd::Spsd;
