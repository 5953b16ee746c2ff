//! The averaged cold start of a minimum-time deorbit case, then the full shooting from its
//! extremal (the `L_f` scan of `full_from_averaged`), printing the path as it is walked
//! and both extremals' unknowns. With `E_MAX` given it replaces the case's `e_max`, and
//! `κ` is held at 0 (the `p` form of the perigee target), so that the free-`e` raise can
//! be tried on its own:
//!
//! ```text
//! cargo run --release --example 07_full_from_averaged -- CASE.toml [E_MAX]
//! ```
use smartdust::fly::case::FlyCase;
use smartdust::mintime::averaged_am::no_checkpoint;
use smartdust::mintime::averaged_cold::{full_from_averaged, solve_averaged_cold, AveragedRoute};
use smartdust::mintime::case::deorbit_case;
use smartdust::mintime::cold::PathStep;
use smartdust::shoot::SolveStats;
use std::time::Instant;

fn show(s: &PathStep) {
    eprintln!(
        "{:24} {:.6} {} {:2} it |r| {:.2e} t_f {:.4} d {:.4} rev cond {:.1e} offset {}",
        s.parameter,
        s.value,
        if s.converged { "ok  " } else { "FAIL" },
        s.iterations,
        s.residual_norm,
        s.t_f_days,
        s.revolutions,
        s.jacobian_condition,
        s.branch_jump_revs
    );
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let path = args
        .get(1)
        .ok_or("usage: 07_full_from_averaged CASE.toml [E_MAX]")?;
    let fc = FlyCase::from_path(std::path::Path::new(path))?;
    let mut case = deorbit_case(&fc)?;
    if let Some(e) = args.get(2) {
        case.targets.e_max = e.parse()?;
        case.targets.kappa = 0.0;
    }
    case.progress = Some(show);
    let route = AveragedRoute::default();
    let mut steps = Vec::new();
    let mut stats = SolveStats::default();
    let t = Instant::now();
    let deadline = t + std::time::Duration::from_secs_f64(case.max_wall_s.min(1e6));
    let st = solve_averaged_cold(
        &case,
        &route,
        &mut steps,
        &mut stats,
        deadline,
        &mut no_checkpoint,
    )?;
    eprintln!(
        "averaged: stop {:?}, {:.1} s",
        st.stop,
        t.elapsed().as_secs_f64()
    );
    let ocp = case.ocp(st.area_to_mass_m2_kg);
    let t1 = Instant::now();
    let (h, offset) = full_from_averaged(
        &ocp,
        &case,
        st.targets,
        st.active,
        &st.unknowns(),
        &mut steps,
        &mut stats,
        deadline,
    )?;
    eprintln!(
        "full: L_f offset {offset:?} rev, |r| {:.3e}, {:?}, {:.1} s",
        h.norm,
        h.status,
        t1.elapsed().as_secs_f64()
    );
    println!("averaged unknowns {:?}\nfull unknowns {:?}", st.here.u, h.u);
    println!("work {stats:?}");
    Ok(())
}
