#![doc = include_str!("../README.md")]

pub mod analytic;
pub mod case;
pub mod constants;
pub mod design;
pub mod direct;
pub mod error;
pub mod model;
pub mod ocp;
pub mod ode;
pub mod plot;
pub mod propagate;
pub mod region;
pub mod report;
pub mod shoot;
pub mod sweep;
pub mod thrust;
