//! Time, frames and ephemerides (`src/astro/`) against published worked examples, SOFA
//! test values and JPL DE421.

mod cli;
mod ephem;
mod frames;
mod time;
