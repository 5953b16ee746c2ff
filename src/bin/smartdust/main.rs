//! The `smartdust` command line: a thin dispatcher over one module per command. Each
//! error kind maps to an exit code: 0 success, 1 unexpected failure, 2 bad input (names
//! the field and the bound), 3 a solve that did not converge, 4 a numerical failure
//! (integrator), 5 a file that could not be written or merged. With `--json`, a failure
//! prints a JSON error object ([`smartdust::report::ErrorReport`]) on stdout too.

mod analytic;
mod common;
mod design;
mod ephem;
mod fly;
mod merge;
mod mintime;
mod mission;
mod parametric;
mod phasing;
mod plot;
mod plot_transfer;
mod propagate;
mod region;
mod solve;
mod sweep003;

use std::process::ExitCode;

use clap::{Parser, Subcommand};

use common::Failure;
use smartdust::report::ErrorReport;

#[derive(Parser)]
#[command(
    name = "smartdust",
    version,
    about = "Optimal steering of Sun-pointing smart dust and solar sails in Earth orbit"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// The admissible (n, a_pmin) region from solved TPBVPs, beside eqs (39)/(41).
    #[command(allow_negative_numbers = true)]
    Region(region::Args),
    /// G(e0) exact vs quadrature vs fit (36), eqs (39), (41) and Δt_sp (43)-(45).
    #[command(allow_negative_numbers = true)]
    Analytic(analytic::Args),
    /// Apogee radii on which a given smart dust is admissible (eq 23), by root finding on TPBVPs.
    #[command(allow_negative_numbers = true)]
    Design(design::Args),
    /// Plot a solved law: τ(ν), a/a0 and e/e0, ω and δ, ω − δ, S_W(ν) (Figs 7-9).
    Plot(plot::Args),
    /// Join shard CSVs of a sweep into one, sorted by point index.
    Merge(merge::Args),
    /// Solve the case's optimal-control problem and print the switching law.
    Solve(solve::Args),
    /// Fly a given switching law for one revolution and report the terminal residuals.
    Propagate(propagate::Args),
    /// Geocentric Sun and Moon (analytic series) at ISO-8601 UTC epochs.
    Ephem(ephem::Args),
    /// A year of smart-dust guidance in the real sky: re-solve at every perigee, fly in the full model.
    #[command(allow_negative_numbers = true)]
    Mission(mission::Args),
    /// Propagate a 3D Earth-orbit case (forces, shadow, attitude) for days or to an event.
    #[command(allow_negative_numbers = true)]
    Fly(fly::Args),
    /// Seed 000 §5's sweep: a locally optimal law from circular Sun-synchronous orbits over altitude × a_c × LTAN × solar activity.
    #[command(allow_negative_numbers = true)]
    Parametric(parametric::Args),
    /// Seed 003 sweeps: round trip against start date, or escape time against a_c.
    #[command(allow_negative_numbers = true)]
    Sweep003(sweep003::Args),
}

impl Command {
    fn name(&self) -> &'static str {
        match self {
            Command::Region(_) => "region",
            Command::Analytic(_) => "analytic",
            Command::Design(_) => "design",
            Command::Plot(_) => "plot",
            Command::Merge(_) => "merge",
            Command::Solve(_) => "solve",
            Command::Propagate(_) => "propagate",
            Command::Ephem(_) => "ephem",
            Command::Mission(_) => "mission",
            Command::Fly(_) => "fly",
            Command::Parametric(_) => "parametric",
            Command::Sweep003(_) => "sweep003",
        }
    }

    /// Whether the user asked for JSON on stdout.
    fn json(&self) -> bool {
        match self {
            Command::Region(a) => a.json,
            Command::Analytic(a) => a.json,
            Command::Design(a) => a.json,
            Command::Solve(a) => a.json,
            Command::Propagate(a) => a.json,
            Command::Ephem(a) => a.json,
            Command::Mission(a) => a.json,
            Command::Fly(a) => a.json,
            Command::Parametric(a) => a.json,
            Command::Sweep003(a) => a.json,
            Command::Plot(_) | Command::Merge(_) => false,
        }
    }

    fn run(self) -> Result<(), Failure> {
        match self {
            Command::Region(a) => region::run(a),
            Command::Analytic(a) => analytic::run(a),
            Command::Design(a) => design::run(a),
            Command::Plot(a) => plot::run(a),
            Command::Merge(a) => merge::run(a),
            Command::Solve(a) => solve::run(a),
            Command::Propagate(a) => propagate::run(a),
            Command::Ephem(a) => ephem::run(a),
            Command::Mission(a) => mission::run(a),
            Command::Fly(a) => fly::run(a),
            Command::Parametric(a) => parametric::run(a),
            Command::Sweep003(a) => sweep003::run(a),
        }
    }
}

fn main() -> ExitCode {
    // Rust ignores SIGPIPE, so a closed stdout (`smartdust solve ... | head`) would make
    // every println! panic; behave like any Unix tool instead and end quietly.
    #[cfg(unix)]
    // SAFETY: called first thing, before any thread exists; SIG_DFL is a valid action.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) if e.use_stderr() => {
            // One line, like every other input error; `--help` has the rest.
            let text = e.render().to_string();
            let head: Vec<&str> = text
                .lines()
                .take_while(|l| !l.starts_with("Usage:") && !l.starts_with("For more information"))
                .map(str::trim)
                .filter(|l| !l.is_empty())
                .collect();
            let message = head.join(" ");
            eprintln!("{message} (see smartdust --help)");
            let args: Vec<String> = std::env::args().skip(1).collect();
            if args.iter().any(|a| a == "--json") {
                let command = args.first().map_or("", String::as_str);
                let field = e.get(clap::error::ContextKind::InvalidArg).map(|v| {
                    let s = v.to_string();
                    s.split_whitespace().next().unwrap_or_default().to_string()
                });
                let text = message
                    .strip_prefix("error: ")
                    .unwrap_or(&message)
                    .to_string();
                let r = ErrorReport::new(command, 2, text, field);
                if let Ok(v) = smartdust::report::to_json(&r) {
                    println!("{v}");
                }
            }
            return ExitCode::from(2);
        }
        Err(e) => {
            let _ = e.print();
            return ExitCode::SUCCESS;
        }
    };
    let (name, json) = (cli.command.name(), cli.command.json());
    match cli.command.run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(f) => {
            let message = f.message.replace('\n', " ");
            eprintln!("error: {message}");
            if json && !f.reported {
                let r = ErrorReport::new(name, f.code, message, f.field);
                if let Ok(v) = smartdust::report::to_json(&r) {
                    println!("{v}");
                }
            }
            ExitCode::from(f.code)
        }
    }
}
