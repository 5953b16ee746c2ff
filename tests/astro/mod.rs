//! Time, frames and ephemerides (`src/astro/`) against published worked examples, SOFA
//! test values and JPL DE421.

mod ephem;
mod frames;
mod time;
