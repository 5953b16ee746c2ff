//! The SPSD switching-law solver against seed 002's printed numbers (`paper_*`) and
//! against itself across tolerances and integrators (`regress_*`).

use smartdust::case::{Case, IntegratorKind, ProblemKind};
use smartdust::model::Dynamics;
use smartdust::shoot::{solve_with, Solution, SolveOptions, Status};

mod shooting;

fn case(name: &str) -> Case {
    Case::from_path(std::path::Path::new(&format!("cases/{name}.toml"))).unwrap()
}

fn solve(c: &Case) -> Solution {
    let s = solve_with(c, &SolveOptions::from_settings(&c.solver)).unwrap();
    assert_eq!(s.status, Status::Converged, "{:?}", s.status);
    assert!(s.residual_norm <= 1e-10, "{}", s.residual_norm);
    s
}

fn switches_deg(s: &Solution) -> Vec<f64> {
    s.law.switches_rad.iter().map(|x| x.to_degrees()).collect()
}

#[test]
fn paper_a_star_and_min_a_pmin_is_a_star_over_n() {
    let mut c = case("nominal_min_a_pmin");
    let mut a_star = None;
    for k in 0..=5 {
        let n = 1.0 + 0.2 * k as f64;
        c.thrust.n = n;
        let s = solve(&c);
        // τ ≡ 1 is found, not assumed: no switch, ECS on from the start. (At n = 1 the
        // ECS changes nothing and S_W ≡ 0, so τ is immaterial.)
        assert!(s.law.switches_rad.is_empty(), "n = {n}: {:?}", s.law);
        if n > 1.0 {
            assert_eq!(s.law.tau0, 1, "n = {n}");
        }
        let a = s.a_pmin_mm_s2 * n;
        let a0 = *a_star.get_or_insert(a);
        assert!((a - a0).abs() < 1e-9 * a0, "n a_min(n) = {a} vs a* = {a0}");
        // Rank-deficient shooting Jacobian (a family of costates, one trajectory).
        assert!(
            s.jacobian_rank < s.jacobian_size,
            "rank {}",
            s.jacobian_rank
        );
    }
    // Eq (21): a* ≈ 0.0974 mm/s² (printed to 3 significant digits).
    let a = a_star.unwrap();
    assert!((a - 0.0974).abs() < 5e-5, "a* = {a}");
}

#[test]
fn paper_max_a_pmin_is_a_star_with_ecs_off() {
    let c = case("nominal_max_a_pmin");
    let s = solve(&c);
    assert!(
        s.law.switches_rad.is_empty() && s.law.tau0 == 0,
        "{:?}",
        s.law
    );
    assert!((s.a_pmin_mm_s2 - 0.0974).abs() < 5e-5, "{}", s.a_pmin_mm_s2);
    let [lo, hi] = s.admissible_mm_s2.unwrap();
    assert!(
        (hi - s.a_pmin_mm_s2).abs() < 1e-9,
        "{hi} vs {}",
        s.a_pmin_mm_s2
    );
    // The lower end of the reported interval against an independent computation: the
    // `min_a_pmin` problem solved by shooting (τ ≡ 1) at the same n.
    let mut m = case("nominal_min_a_pmin");
    m.thrust.n = c.thrust.n;
    let amin = solve(&m).a_pmin_mm_s2;
    assert!(
        (lo - amin).abs() < 1e-9 * amin,
        "interval lower end {lo} vs min_a_pmin {amin}"
    );
}

/// The work of the flagship solve, pinned so that a change in cost is seen in review (a
/// faster solver updates these numbers on purpose and says so; a slower one is caught).
#[test]
fn regress_spsd1_solve_work_counts() {
    let s = solve(&case("spsd1"));
    let w = &s.stats;
    let got = (
        w.integrations,
        w.rhs_evals,
        w.events_located,
        w.iterations,
        w.jacobians,
    );
    assert_eq!(
        got,
        // Was (14, 9011, 34, 3, 3): the switching function is now sampled at step ends
        // only (with its rate) and the a* secant flights locate no extremum events.
        // Was (14, 9101, 18, 3, 3): Adams rebuilds its history after each switch from one
        // DOP853 step (order 8) instead of climbing from order 1.
        (14, 7294, 18, 3, 3),
        "SPSD1 work (integrations, rhs_evals, events, iterations, jacobians) changed: update \
         this snapshot if intended and record before/after"
    );
    assert!(w.variational_rhs_evals > 0 && w.variational_rhs_evals < w.rhs_evals);
}

/// The DOP853 cross-check path's work on the same solve, pinned (it is the path a look-ahead
/// regression shows on first).
#[test]
fn regress_spsd1_dop853_solve_work_counts() {
    let mut c = case("spsd1");
    c.solver.integrator = IntegratorKind::Dop853;
    let s = solve(&c);
    let w = &s.stats;
    assert_eq!(
        (
            w.integrations,
            w.rhs_evals,
            w.accepted_steps,
            w.rejected_steps,
            w.restarts
        ),
        // Was (14, 14278, 897, 110, 37) after the flight loops moved onto the trajectory
        // driver: DOP853 integrated up to 32 steps past each switch (the driver hid the
        // switch functions from it) and those steps were thrown away at the restart. It now
        // ends its run ahead at their sign change (the driver shows them as watched
        // functions), as before the move (24a852c: 10 834 evaluations, 604 steps).
        // Was (14, 10544, 604, 89, 37): DOP853 now hands the driver f(t, y) of each
        // restart (`Stepper::start_derivative`) for the event rates, as Adams does.
        (14, 10524, 604, 89, 37),
        "SPSD1 DOP853 work (integrations, rhs_evals, accepted, rejected, restarts) changed: \
         update this snapshot if intended and record before/after"
    );
}

#[test]
fn paper_spsd1_law_eq27() {
    let s = solve(&case("spsd1"));
    let sw = switches_deg(&s);
    let printed = [119.6, 151.6, 208.4, 240.4];
    assert_eq!(s.law.tau0, 0);
    assert_eq!(sw.len(), 4, "{sw:?}");
    for (a, b) in sw.iter().zip(printed) {
        // Printed to 0.1 deg: ours must round to the printed value.
        assert!((a - b).abs() <= 0.05, "switch {a} vs printed {b}");
    }
    // Fig. 9: max |ω − δ| < 0.25 deg.
    assert!(s.flight.max_abs_omega_minus_delta_deg < 0.25);
    assert!(s.flight.max_abs_omega_minus_delta_deg > 0.2);
    // The symmetry about apogee comes out of the solve (it is not imposed).
    assert!((sw[0] + sw[3] - 360.0).abs() < 1e-6, "{sw:?}");
    assert!((sw[1] + sw[2] - 360.0).abs() < 1e-6, "{sw:?}");
    assert_eq!(s.jacobian_rank, 4);
}

#[test]
fn regress_spsd1_switches_settled_over_tolerances() {
    let mut c = case("spsd1");
    let mut laws = Vec::new();
    for tol in [1e-11, 1e-12, 1e-13] {
        c.solver.rtol = tol;
        c.solver.atol = tol;
        laws.push(switches_deg(&solve(&c)));
    }
    assert_eq!(laws[1].len(), 4);
    for (k, (a, b)) in laws[1].iter().zip(&laws[2]).enumerate() {
        let d = (a - b).abs();
        assert!(d < 1e-6, "switch {k}: 1e-12 vs 1e-13 differ by {d:e} deg");
    }
}

#[test]
fn regress_spsd1_adams_and_dop853_give_the_same_law() {
    let mut c = case("spsd1");
    let a = switches_deg(&solve(&c));
    c.solver.integrator = IntegratorKind::Dop853;
    let d = switches_deg(&solve(&c));
    for k in 0..4 {
        assert!(
            (a[k] - d[k]).abs() < 1e-6,
            "switch {k}: {} vs {}",
            a[k],
            d[k]
        );
    }
}

#[test]
fn regress_exact_dynamics_shift_the_law_by_more_than_a_degree() {
    let p = solve(&case("spsd1"));
    let e = solve(&case("spsd1_exact"));
    assert_eq!(e.dynamics, Dynamics::Exact);
    let (sp, se) = (switches_deg(&p), switches_deg(&e));
    assert_eq!(se.len(), 4);
    assert!((sp[0] - se[0]).abs() > 1.0, "{sp:?} vs {se:?}");
    let (ip, ie) = (p.admissible_mm_s2.unwrap(), e.admissible_mm_s2.unwrap());
    let rel = (ip[1] - ie[1]).abs() / ip[1];
    assert!(
        rel > 5e-3 && rel < 5e-2,
        "a* paper {} exact {}",
        ip[1],
        ie[1]
    );
}

#[test]
fn regress_on_time_map_structures() {
    // Near a*, a short on-time; near a*/n almost always on. Each solve finds its own
    // structure from a cold start.
    let mut c = case("spsd1");
    let probe = solve(&c);
    let [lo, hi] = probe.admissible_mm_s2.unwrap();
    let mut last = 2.0;
    for (frac, arcs) in [(0.05, 1), (0.3, 2), (0.6, 2), (0.9, 2)] {
        c.thrust.a_pmin_mm_s2 = Some(lo + frac * (hi - lo));
        let s = solve(&c);
        // Near a*/n one wide arc centred on apogee, higher up two symmetric arcs.
        assert_eq!(
            s.law.law().on_arcs().len(),
            arcs,
            "frac {frac}: {:?}",
            s.law
        );
        let f = s.law.law().on_fraction();
        assert!(
            f < last,
            "on-fraction must fall as a_pmin grows: {f} after {last}"
        );
        assert!(f > 0.0 && f < 1.0);
        last = f;
    }
}

#[test]
fn regress_not_converged_is_reported() {
    let c = case("spsd1");
    let mut o = SolveOptions::from_settings(&c.solver);
    o.max_iterations = 1;
    o.tol_residual = 1e-300;
    let s = solve_with(&c, &o).unwrap();
    match s.status {
        Status::NotConverged(why) => assert!(why.contains("residual norm"), "{why}"),
        Status::Converged => panic!("cannot converge to 1e-300"),
    }
    assert_eq!(c.problem, ProblemKind::MinOnTime);
}

#[test]
fn regress_min_on_time_where_the_arcs_merge_is_solved_by_continuation_from_above() {
    // n = 1.05, 35.75 % into [a*/n, a*]: the two on-arcs are about to merge at apogee (the
    // off-gap is a few hundredths of a degree) and the cold start stalls. Both the solve's
    // own fallback (continuation from a little higher up, where the gap is wider) and the
    // on-time map's (warm start from the converged cell above) must give a converged,
    // nearly symmetric two-arc law whose on-time lies between its neighbours'.
    use smartdust::region::RegionSetup;
    let setup = RegionSetup::new(&case("spsd1")).unwrap();
    let above = setup.on_time_cell(1.05, 0.405, &[]).unwrap();
    let below = setup.on_time_cell(1.05, 0.31, &[]).unwrap();
    assert!(above.converged && below.converged);
    assert_eq!((above.n_arcs, below.n_arcs), (2, 1));
    let alone = setup.on_time_cell(1.05, 0.3575, &[]).unwrap();
    let mut warm_first = setup.clone();
    warm_first.warm_first = true;
    let chained = warm_first.on_time_cell(1.05, 0.3575, &[&above]).unwrap();
    assert_eq!(chained.start, "warm");
    assert!(alone.start.starts_with("cold"), "{}", alone.start);
    for cell in [&alone, &chained] {
        assert!(cell.converged, "{cell:?}");
        assert!(cell.residual_norm <= 1e-10);
        assert_eq!(cell.n_arcs, 2, "{}", cell.switches_deg);
        assert!(cell.asymmetry_deg < 0.01, "{}", cell.switches_deg);
        assert!(
            above.on_fraction < cell.on_fraction && cell.on_fraction < below.on_fraction,
            "{} {} {}",
            below.on_fraction,
            cell.on_fraction,
            above.on_fraction
        );
        // The gap is thin: the arcs nearly touch at 180 deg.
        let sw: Vec<f64> = cell
            .switches_deg
            .split(';')
            .map(|x| x.parse().unwrap())
            .collect();
        assert!(
            sw[2] - sw[1] < 0.5 && (sw[1] + sw[2] - 360.0).abs() < 0.01,
            "{sw:?}"
        );
    }
    // The on-time is well determined even though the gap's position is not.
    assert!((alone.on_fraction - chained.on_fraction).abs() < 1e-7);
}

/// SPSD1's min on-time at `d` (fraction of `[a*/n, a*]`) from the upper end (`top`) or the
/// lower one.
fn near_end(d: f64, top: bool) -> Solution {
    let mut c = case("spsd1");
    let [lo, hi] = solve(&c).admissible_mm_s2.unwrap();
    c.thrust.a_pmin_mm_s2 = Some(if top {
        hi - d * (hi - lo)
    } else {
        lo + d * (hi - lo)
    });
    solve(&c)
}

#[test]
fn regress_min_on_time_near_a_star_has_on_time_proportional_to_the_distance() {
    // Near a* the two on-arcs shrink to the points where S_W peaks and the on-time falls
    // linearly with the distance d to a*. Below d ≈ 0.5 % the costate shooting cannot see
    // arcs that thin; the switch-time fallback must answer, consistently with it.
    let inner = near_end(1e-2, true);
    assert!(
        inner.method.starts_with("costate shooting"),
        "{}",
        inner.method
    );
    let slope = |s: &Solution, d: f64| s.law.law().on_fraction() / d;
    let c0 = slope(&inner, 1e-2);
    for d in [1e-3, 1e-4, 1e-7] {
        let s = near_end(d, true);
        assert!(s.method.starts_with("switch-time"), "{}", s.method);
        let sw = switches_deg(&s);
        assert_eq!(sw.len(), 4, "{sw:?}");
        assert_eq!(s.law.tau0, 0);
        // Symmetric about apogee, which nothing imposes, to a small part of the arc width
        // while the arcs are not too thin (a thin arc's position is weakly determined:
        // S_W' at its ends ∝ its width; at d = 1e-7 only its width is).
        let w = sw[1] - sw[0];
        assert!(w > 0.0 && w < 0.1, "{sw:?}");
        if d >= 1e-4 {
            assert!((sw[0] + sw[3] - 360.0).abs() < 1e-3 * w, "{sw:?}");
            assert!((sw[1] + sw[2] - 360.0).abs() < 1e-3 * w, "{sw:?}");
        }
        let c = slope(&s, d);
        assert!(
            (c / c0 - 1.0).abs() < 0.01,
            "d {d}: on-time/d {c} against {c0} at 1e-2"
        );
        // The law flown with the state alone meets the terminal conditions.
        assert!(
            s.flight.terminal_residual[2].abs() < 1e-6,
            "{:?}",
            s.flight.terminal_residual
        );
    }
}

#[test]
fn regress_min_on_time_near_a_star_over_n_finds_the_two_gaps_born_at_perigee() {
    // Near a*/n the law is on almost everywhere; the single off-gap around perigee splits
    // into two (S_W has a local maximum at perigee that rises above the threshold) and the
    // off-time falls linearly with the distance d to a*/n.
    let off = |s: &Solution| 1.0 - s.law.law().on_fraction();
    let at_1e3 = near_end(1e-3, false);
    assert_eq!(at_1e3.law.tau0, 1);
    assert_eq!(at_1e3.law.switches_rad.len(), 4);
    let c0 = off(&at_1e3) / 1e-3;
    for d in [1e-4, 1e-5, 1e-8] {
        let s = near_end(d, false);
        assert!(s.method.starts_with("switch-time"), "{}", s.method);
        assert_eq!(s.law.tau0, 1);
        let sw = switches_deg(&s);
        assert_eq!(sw.len(), 4, "{sw:?}");
        assert!(sw[1] < 2.0 && sw[2] > 358.0, "gaps next to perigee: {sw:?}");
        let w = sw[1] - sw[0];
        if d >= 1e-5 {
            assert!((sw[0] + sw[3] - 360.0).abs() < 1e-2 * w, "{sw:?}");
            assert!((sw[1] + sw[2] - 360.0).abs() < 1e-2 * w, "{sw:?}");
        }
        let c = off(&s) / d;
        assert!(
            (c / c0 - 1.0).abs() < 0.02,
            "d {d}: off-time/d {c} against {c0} at 1e-3"
        );
    }
}

#[test]
fn regress_min_and_max_a_pmin_converge_from_a_first_guess_far_off() {
    // The case's a_pmin is the first guess of the unknown: from 0.02 or 0.5 mm/s² (the
    // answers are 0.0541 and 0.0974) the solver must land on a*/n and a*.
    let a_star = solve(&case("nominal_max_a_pmin")).a_pmin_mm_s2;
    for (name, want) in [
        ("nominal_min_a_pmin", a_star / 1.8),
        ("nominal_max_a_pmin", a_star),
    ] {
        for guess in [0.02, 0.5] {
            let mut c = case(name);
            assert_eq!(c.thrust.n, 1.8);
            c.thrust.a_pmin_mm_s2 = Some(guess);
            let s = solve(&c);
            assert!(
                (s.a_pmin_mm_s2 / want - 1.0).abs() < 1e-8,
                "{name} from {guess}: {} vs {want}",
                s.a_pmin_mm_s2
            );
            assert!(s.stats.iterations >= 2, "it must have had to move");
        }
    }
}
