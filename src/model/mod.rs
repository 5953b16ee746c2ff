//! Dynamics only: the Gauss ν-form (paper and exact variants) and the Cartesian check.

pub mod gauss;

pub use gauss::{rates, rates_rt, sun_pointing_components, Dynamics};
pub mod cartesian;
pub mod kepler;
pub mod meoe;
pub mod vec3;
