//! Exact accounting of [`solve_accounted`]: the work of every attempt — converged, not
//! converged or failed with an error — reaches the reported stats, checked against the
//! counters of the attempts run one by one.

use std::time::Instant;

use super::costate::{fly_bang, solve_costate};
use super::*;
use crate::ocp::pmp::Control;

fn spsd1() -> Case {
    Case::from_path(std::path::Path::new("cases/spsd1.toml")).expect("cases/spsd1.toml")
}

/// SPSD1's min on-time at `n = 1.05`, 35.75 % into `[a*/n, a*]`: the two on-arcs are about
/// to merge at apogee and the cold costate shooting stalls (see the region regression
/// test of the same point); continuation from above answers.
fn where_the_arcs_merge() -> Case {
    let mut c = spsd1();
    c.thrust.n = 1.05;
    let opts = SolveOptions::from_settings(&c.solver);
    let scaled = Scaled::from_case(&c);
    let a = a_star(&scaled, &opts, &mut SolveStats::default())
        .unwrap()
        .a_star;
    let (lo, hi) = (a / c.thrust.n, a);
    c.thrust.a_pmin_mm_s2 = Some(scaled.units.accel_to_mm_s2(lo + 0.3575 * (hi - lo)));
    c
}

/// Every count but the wall time, to compare sums exactly.
fn counts(s: &SolveStats) -> [u64; 10] {
    [
        s.rhs_evals as u64,
        s.integrations as u64,
        s.iterations,
        s.linear_newton_iterations as u64,
        s.accepted_steps as u64,
        s.rejected_steps as u64,
        s.events_located as u64,
        s.restarts as u64,
        s.variational_rhs_evals as u64,
        s.jacobians as u64,
    ]
}

fn sum(parts: &[&SolveStats]) -> [u64; 10] {
    let mut out = [0; 10];
    for p in parts {
        for (o, c) in out.iter_mut().zip(counts(p)) {
            *o += c;
        }
    }
    out
}

/// A fallback that stops with an error after doing work: costate shooting allowed one
/// switch per revolution, which the two-arc law's start already exceeds (chattering).
fn chatters(
    case: &Case,
    opts: &SolveOptions,
    _failed: &Solution,
    stats: &mut SolveStats,
) -> Result<Option<Solution>, Error> {
    let mut o = opts.clone();
    o.max_switches = 1;
    match solve_costate(case, &o) {
        Ok(s) => {
            stats.absorb(&s.stats);
            Ok(Some(s))
        }
        Err(f) => {
            stats.absorb(&f.stats);
            Err(f.error)
        }
    }
}

#[test]
fn a_fallback_that_converges_adds_its_work_to_the_first_attempts() {
    let c = where_the_arcs_merge();
    let opts = SolveOptions::from_settings(&c.solver);
    let first = solve_costate(&c, &opts).unwrap();
    assert_ne!(first.status, Status::Converged, "{}", first.method);
    let mut p1 = SolveStats::default();
    let near = switch_time::solve_near_end(&c, &opts, &first, &mut p1).unwrap();
    assert!(near.is_none(), "not near an end of the interval");
    let mut p2 = SolveStats::default();
    let above = solve_from_above(&c, &opts, &first, &mut p2)
        .unwrap()
        .expect("continuation from above answers");
    assert_eq!(above.status, Status::Converged);
    assert!(p2.rhs_evals > 0 && p2.iterations > 0);
    assert_eq!(
        counts(&above.stats),
        counts(&p2),
        "its own work, as it reports it"
    );

    let total = solve_accounted(&c, &opts).unwrap();
    assert_eq!(total.status, Status::Converged);
    assert_eq!(total.fallback, Some(Fallback::FromAbove));
    assert_eq!(counts(&total.stats), sum(&[&first.stats, &p1, &p2]));
    assert!(total.stats.wall_ms > 0.0);
}

#[test]
fn a_fallback_that_fails_with_an_error_keeps_its_work_and_the_next_one_is_tried() {
    let c = where_the_arcs_merge();
    let opts = SolveOptions::from_settings(&c.solver);
    let first = solve_costate(&c, &opts).unwrap();
    assert_ne!(first.status, Status::Converged);
    let mut failing = SolveStats::default();
    let e = chatters(&c, &opts, &first, &mut failing).unwrap_err();
    assert!(
        matches!(e, Error::Shoot(ShootError::Chattering { max: 1 })),
        "{e}"
    );
    assert!(failing.rhs_evals > 0, "the failed attempt did work");
    let mut above = SolveStats::default();
    solve_from_above(&c, &opts, &first, &mut above).unwrap();

    let attempts: [(&str, Attempt); 2] =
        [("chattering", chatters), ("from above", solve_from_above)];
    let t0 = Instant::now();
    let total = with_fallbacks(&c, &opts, first.clone(), &attempts, t0).unwrap();
    assert_eq!(total.status, Status::Converged);
    assert_eq!(counts(&total.stats), sum(&[&first.stats, &failing, &above]));
    // Not converged anywhere: the error is reported in `method`, the work still counted.
    let only: [(&str, Attempt); 1] = [("chattering", chatters)];
    let t0 = Instant::now();
    let lone = with_fallbacks(&c, &opts, first.clone(), &only, t0).unwrap();
    assert_ne!(lone.status, Status::Converged);
    assert!(
        lone.method.contains("chattering: more than 1 switches"),
        "{}",
        lone.method
    );
    assert_eq!(counts(&lone.stats), sum(&[&first.stats, &failing]));
}

#[test]
fn an_error_that_ends_the_solve_carries_the_work_before_it() {
    // The first attempt cannot be flown (chattering at its start): the solve ends with the
    // error and the work of a*, the cold start's sensitivities and the failed flight.
    let c = where_the_arcs_merge();
    let mut opts = SolveOptions::from_settings(&c.solver);
    opts.max_switches = 1;
    let f = solve_accounted(&c, &opts).unwrap_err();
    assert!(matches!(
        f.error,
        Error::Shoot(ShootError::Chattering { max: 1 })
    ));
    assert_eq!(f.error.exit_code(), 4);
    assert!(f.stats.wall_ms > 0.0);

    // The same three pieces of work, done one by one.
    let scaled = Scaled::from_case(&c);
    let mut s_star = SolveStats::default();
    let a = a_star(&scaled, &opts, &mut s_star).unwrap().a_star;
    let mut s_sens = SolveStats::default();
    let sens = cold_start_sensitivity(&c, &opts, a).unwrap();
    s_sens.add(sens.stats);
    let a_pmin = scaled
        .units
        .accel_from_mm_s2(c.thrust.a_pmin_mm_s2.unwrap());
    let g = crate::shoot::linear::solve_linear(&sens, c.problem, c.thrust.n, a_pmin).unwrap();
    let scale = g
        .lambda0
        .iter()
        .fold(0.0_f64, |m, l| m.max(l.abs()))
        .max(1.0);
    let lam0 = g.lambda0.map(|l| (l / scale) * scale);
    let sys = PmpSystem {
        dynamics: scaled.dynamics,
        problem: c.problem,
        om: scaled.om,
        n: c.thrust.n,
        a_pmin,
        control: Control::Bang(0),
    };
    let (r, st) = fly_bang(sys, &scaled, &opts, lam0, None);
    assert!(matches!(
        r,
        Err(Error::Shoot(ShootError::Chattering { .. }))
    ));
    let mut s_fly = SolveStats::default();
    s_fly.add(st.expect("the flight started"));
    let mut expected = sum(&[&s_star, &s_sens, &s_fly]);
    expected[3] = g.newton_iterations as u64; // the linearised start's Newton iterations
    assert_eq!(counts(&f.stats), expected);
    assert!(s_fly.rhs_evals > 0);

    // `solve_with` keeps the plain error (and its exit code).
    let e = solve_with(&c, &opts).unwrap_err();
    assert_eq!(e, f.error);
}
