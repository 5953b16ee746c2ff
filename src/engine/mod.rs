//! The Earth-orbit engine: a 3D case ([`case`]), its constant presets ([`presets`]), the
//! model behind the integrator ([`system`]) and the propagation driver with shadow events
//! and the fly report ([`run`]).

pub mod run;
pub mod system;
