#![doc = include_str!("../README.md")]

pub mod analytic;
pub mod constants;
pub mod model;
pub mod ode;
pub mod plot;
