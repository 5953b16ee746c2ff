//! Time, frames and ephemerides of the Earth-orbit engine.
//!
//! - [`time`]: ISO-8601 UTC epochs ([`Epoch`], hifitime), TT and TDB centuries;
//! - [`frames`]: EME2000, ecliptic of J2000, mean frames of date (IAU 1976 precession),
//!   Earth rotation angle and an approximate Earth-fixed frame, RTN and seed 000's local
//!   frames;
//! - [`ephem`]: geocentric Sun and Moon in EME2000 from Meeus' series ([`sun`], [`moon`]).

pub mod ephem;
pub mod frames;
pub mod moon;
pub mod sun;
pub mod time;

pub use time::Epoch;
