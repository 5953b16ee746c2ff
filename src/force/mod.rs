//! Force terms of the Earth-orbit engine.

pub mod plate;
