//! `smartdust ephem`: geocentric Sun and Moon at given UTC epochs.

use smartdust::astro::ephem::SunEphemeris;
use smartdust::astro::time::parse_epoch_utc;
use smartdust::report::ephem::{EphemFrame, EphemReport};

use crate::common::{print_json, Failure};

/// `--frame` values.
#[derive(Clone, Copy, clap::ValueEnum)]
pub enum FrameArg {
    #[value(name = "eme2000")]
    Eme2000,
    #[value(name = "ecliptic_j2000")]
    EclipticJ2000,
}

/// `--sun` values.
#[derive(Clone, Copy, clap::ValueEnum)]
pub enum SunArg {
    /// Meeus ch. 25 with the perihelion moving (default).
    #[value(name = "analytic")]
    Analytic,
    /// A fixed two-body ellipse, as seed 003 used.
    #[value(name = "two_body")]
    TwoBody,
}

#[derive(clap::Args)]
pub struct Args {
    /// ISO-8601 UTC epoch (e.g. 2018-03-20T16:15:00Z); repeat for several.
    #[arg(long = "epoch", required = true, value_name = "ISO")]
    epochs: Vec<String>,
    /// Inertial frame of the printed vectors.
    #[arg(long, value_enum, default_value = "eme2000")]
    frame: FrameArg,
    /// Sun ephemeris.
    #[arg(long, value_enum, default_value = "analytic")]
    sun: SunArg,
    #[arg(long)]
    pub json: bool,
}

pub fn run(a: Args) -> Result<(), Failure> {
    let epochs = a
        .epochs
        .iter()
        .map(|s| parse_epoch_utc("--epoch", s))
        .collect::<Result<Vec<_>, _>>()?;
    let frame = match a.frame {
        FrameArg::Eme2000 => EphemFrame::Eme2000,
        FrameArg::EclipticJ2000 => EphemFrame::EclipticJ2000,
    };
    let sun = match a.sun {
        SunArg::Analytic => SunEphemeris::Analytic,
        SunArg::TwoBody => SunEphemeris::TwoBody,
    };
    let report = EphemReport::new(&epochs, frame, sun);
    if a.json {
        return print_json(&report);
    }
    println!(
        "geocentric Sun and Moon, frame {}, km (geometric)",
        report.frame
    );
    println!("  Sun:  {}", report.model.sun);
    println!("  Moon: {}", report.model.moon);
    println!(
        "{:<24} {:>16} {:>16} {:>16} {:>10}  {:>12} {:>12} {:>12} {:>10}",
        "epoch (UTC)",
        "sun x",
        "sun y",
        "sun z",
        "|sun| AU",
        "moon x",
        "moon y",
        "moon z",
        "|moon|"
    );
    for r in &report.rows {
        println!(
            "{:<24} {:>16.1} {:>16.1} {:>16.1} {:>10.7}  {:>12.1} {:>12.1} {:>12.1} {:>10.1}",
            r.epoch,
            r.sun_km[0],
            r.sun_km[1],
            r.sun_km[2],
            r.sun_distance_au,
            r.moon_km[0],
            r.moon_km[1],
            r.moon_km[2],
            r.moon_distance_km
        );
    }
    Ok(())
}
