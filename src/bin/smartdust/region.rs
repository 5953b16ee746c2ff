//! `smartdust region`: the admissible region S, and the on-time map inside it.

use std::path::PathBuf;

use smartdust::case::Case;
use smartdust::region::{self, OnTimeRow, RegionRow, SweepSpec};
use smartdust::report::region::RegionReport;
use smartdust::sweep::{self, Shard, SweepOptions};

use crate::common::{place_figures, print_json, Failure};

#[derive(clap::Args)]
pub struct Args {
    /// Case file (TOML): orbit, constants, dynamics, tolerances; its SPSD is marked.
    case: PathBuf,
    #[arg(long, default_value_t = 1.0)]
    n_min: f64,
    #[arg(long, default_value_t = 2.0)]
    n_max: f64,
    /// Number of n values (at most 1001).
    #[arg(long, default_value_t = 51)]
    points: usize,
    /// Region figure (Fig 6); a* /n figure (Fig 5) and the on-time map are written beside it.
    #[arg(long)]
    png: Option<PathBuf>,
    /// Boundary rows as CSV (resumable: rerun to continue an interrupted sweep).
    #[arg(long)]
    csv: Option<PathBuf>,
    /// Also solve min on-time on a grid inside S and colour S by the on-time fraction.
    #[arg(long)]
    on_time_map: bool,
    /// Grid size per axis of the on-time map (2 to 101).
    #[arg(long, default_value_t = 21)]
    map_points: usize,
    /// On-time map cells as CSV (resumable).
    #[arg(long, requires = "on_time_map")]
    map_csv: Option<PathBuf>,
    /// Evaluate only shard i of N (0 ≤ i < N); join shard CSVs with `smartdust merge`.
    #[arg(long)]
    shard: Option<String>,
    /// Worker threads (default: all cores; at most 256).
    #[arg(long)]
    threads: Option<usize>,
    /// No progress bar on stderr.
    #[arg(long)]
    quiet: bool,
    #[arg(long)]
    pub json: bool,
}

pub fn run(a: Args) -> Result<(), Failure> {
    let case = Case::from_path(&a.case)?;
    // The grids are checked before the shard, as the command always has (region::sweep
    // checks them again).
    region::n_grid(a.n_min, a.n_max, a.points)?;
    if a.on_time_map {
        region::on_time_grid(a.n_min, a.n_max, a.map_points)?;
    }
    let shard: Option<Shard> = match &a.shard {
        Some(s) => Some(
            s.parse()
                .map_err(|e: sweep::SweepError| Failure::new(2, e.to_string()))?,
        ),
        None => None,
    };
    let spec = SweepSpec {
        n_min: a.n_min,
        n_max: a.n_max,
        points: a.points,
        map_points: a.on_time_map.then_some(a.map_points),
    };
    let opts = |csv: &Option<PathBuf>| SweepOptions {
        shard,
        out_csv: csv.clone(),
        progress: !a.quiet,
        threads: a.threads,
        ..SweepOptions::default()
    };
    let s = region::sweep(&case, &spec, &opts(&a.csv), &opts(&a.map_csv))?;
    if let Some(png) = &a.png {
        if shard.is_some() {
            eprintln!("note: --png skipped for a shard (plot the merged CSV's sweep unsharded)");
        } else {
            draw(&case, png, &s.rows, &s.map, a.on_time_map)?;
        }
    }
    if a.json {
        print_json(&RegionReport::from_sweep(&case, &s, a.shard.clone()))?;
    } else {
        print_table(
            &case,
            s.a_star_mm_s2,
            &s.rows,
            &s.map,
            a.on_time_map,
            s.wall_ms,
        );
    }
    if let Some(f) = s.first_failure() {
        return Err(Failure::reported(f.exit_code(), f.to_string()));
    }
    if s.all_converged() {
        Ok(())
    } else {
        Err(Failure::reported(
            3,
            "some region points did not converge (see converged = false rows)",
        ))
    }
}

fn draw(
    case: &Case,
    png: &std::path::Path,
    rows: &[(usize, RegionRow)],
    map: &[(usize, OnTimeRow)],
    on_time_map: bool,
) -> Result<(), Failure> {
    let curves = smartdust::plot::RegionCurves {
        n: rows.iter().map(|(_, r)| r.n).collect(),
        a_min_mm_s2: rows.iter().map(|(_, r)| r.a_pmin_min_mm_s2).collect(),
        a_max_mm_s2: rows.iter().map(|(_, r)| r.a_pmin_max_mm_s2).collect(),
        a_min_eq41_mm_s2: rows.iter().map(|(_, r)| r.a_pmin_min_eq41_mm_s2).collect(),
        a_max_eq39_mm_s2: rows.iter().map(|(_, r)| r.a_pmin_max_eq39_mm_s2).collect(),
        case_point: case
            .thrust
            .a_pmin_mm_s2
            .map(|ap| (case.thrust.n, ap, case.name.clone())),
        title: format!(
            "{} (a0 = {:.2} R⊕, e0 = {:.4}, {})",
            case.name,
            case.orbit.a0_km / case.constants.r_earth_km,
            case.orbit.e0,
            case.dynamics.name()
        ),
    };
    let cells_plot: Vec<smartdust::plot::OnTimeCell> = map
        .iter()
        .map(|(_, c)| smartdust::plot::OnTimeCell {
            n: c.n,
            a_pmin_mm_s2: c.a_pmin_mm_s2,
            on_fraction: c.converged.then_some(c.on_fraction),
            n_arcs: c.n_arcs,
        })
        .collect();
    let written = place_figures(png, "region.png", |dir| {
        smartdust::plot::region_figures(&curves, on_time_map.then_some(cells_plot.as_slice()), dir)
    })?;
    for w in written {
        eprintln!("wrote {}", w.display());
    }
    Ok(())
}

fn print_table(
    case: &Case,
    a_star_mm: f64,
    rows: &[(usize, RegionRow)],
    map: &[(usize, OnTimeRow)],
    on_time_map: bool,
    wall_ms: f64,
) {
    println!(
        "smartdust region — {} ({} dynamics, rtol {:e}); a* = {:.9} mm/s² (n-independent)",
        case.name,
        case.dynamics.name(),
        case.solver.rtol,
        a_star_mm
    );
    println!(
        "{:>8} {:>16} {:>16} {:>16} {:>16} {:>10}",
        "n", "a_min [mm/s²]", "eq41 [mm/s²]", "a_max [mm/s²]", "eq39 [mm/s²]", "converged"
    );
    for (_, r) in rows {
        println!(
            "{:>8.4} {:>16.9} {:>16.9} {:>16.9} {:>16.9} {:>10}",
            r.n,
            r.a_pmin_min_mm_s2,
            r.a_pmin_min_eq41_mm_s2,
            r.a_pmin_max_mm_s2,
            r.a_pmin_max_eq39_mm_s2,
            r.converged()
        );
    }
    if on_time_map {
        let ok = map.iter().filter(|(_, c)| c.converged).count();
        let arcs: std::collections::BTreeMap<usize, usize> =
            map.iter().fold(Default::default(), |mut m, (_, c)| {
                *m.entry(c.n_arcs).or_insert(0) += 1;
                m
            });
        let starts: std::collections::BTreeMap<&str, usize> =
            map.iter().fold(Default::default(), |mut m, (_, c)| {
                *m.entry(c.start.as_str()).or_insert(0) += 1;
                m
            });
        println!(
            "on-time map: {} cells, {} converged; cells by number of on-arcs: {:?}; by start: {:?}",
            map.len(),
            ok,
            arcs,
            starts
        );
    }
    println!("wall time {:.1} ms", wall_ms);
}
