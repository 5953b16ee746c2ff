//! The shooting abstraction: the exact (variational) Jacobian against central differences
//! (`fd_*`), typed errors, option validation, the maximum-principle check and the
//! convergence test on the re-flown law (`regress_*`).

use smartdust::case::{Case, ProblemKind};
use smartdust::error::{Error, ShootError};
use smartdust::shoot::spsd::jacobians_at;
use smartdust::shoot::{solve_with, JacobianKind, SolveOptions, Status};

fn case(name: &str) -> Case {
    Case::from_path(std::path::Path::new(&format!("cases/{name}.toml"))).unwrap()
}

/// Largest entry difference of two Jacobians relative to the largest entry.
fn rel_diff(a: &nalgebra::DMatrix<f64>, b: &nalgebra::DMatrix<f64>) -> f64 {
    (a - b).amax() / a.amax()
}

#[test]
fn fd_variational_jacobian_matches_central_differences() {
    // At the answer and at a point 2 % off it (different switches), for both dynamics and
    // for the problems with a_pmin among the unknowns: the saltation terms at the
    // switches are what makes the two agree.
    let mut worst: f64 = 0.0;
    for name in [
        "spsd1",
        "spsd1_exact",
        "nominal_min_a_pmin",
        "nominal_max_a_pmin",
    ] {
        let c = case(name);
        let mut opts = SolveOptions::from_settings(&c.solver);
        let s = solve_with(&c, &opts).unwrap();
        assert_eq!(s.status, Status::Converged, "{name}");
        // The variational equations at the case's own tolerance, to see the mathematics
        // (the solver integrates them more loosely: they only steer Newton's steps).
        opts.variational_tol = c.solver.rtol;
        for (k, f) in [(0, 1.0), (1, 1.02)] {
            let lam = s.lambda0.map(|l| l * f);
            let (exact, fd) = jacobians_at(&c, &opts, lam, s.a_pmin).unwrap();
            let d = rel_diff(&exact, &fd);
            worst = worst.max(d);
            assert!(
                d < 1e-6,
                "{name} point {k}: relative difference {d:e}\n{exact}\n{fd}"
            );
        }
    }
    eprintln!("largest relative difference variational vs central FD: {worst:e}");
}

#[test]
fn regress_variational_and_forward_difference_jacobians_give_the_same_law() {
    let c = case("spsd1");
    let mut o = SolveOptions::from_settings(&c.solver);
    let exact = solve_with(&c, &o).unwrap();
    o.jacobian = JacobianKind::Forward;
    let fd = solve_with(&c, &o).unwrap();
    assert_eq!(exact.status, Status::Converged);
    assert_eq!(fd.status, Status::Converged);
    assert_eq!(exact.law.switches_rad.len(), fd.law.switches_rad.len());
    for (a, b) in exact.law.switches_rad.iter().zip(&fd.law.switches_rad) {
        assert!((a - b).abs() < 1e-9, "{a} vs {b}");
    }
    // The exact Jacobian costs one augmented integration instead of four flights.
    assert!(exact.stats.integrations < fd.stats.integrations);
    assert!(exact.stats.variational_rhs_evals > 0 && fd.stats.variational_rhs_evals == 0);
}

#[test]
fn regress_every_bang_bang_solution_is_checked_against_the_maximum_principle() {
    for name in ["spsd1", "nominal_min_a_pmin", "nominal_max_a_pmin"] {
        let c = case(name);
        let s = solve_with(&c, &SolveOptions::from_settings(&c.solver)).unwrap();
        assert_eq!(s.pmp_check.probes_per_segment, 128, "{name}");
        assert!(s.pmp_check.passed(), "{name}: {:?}", s.pmp_check);
    }
}

#[test]
fn regress_solve_options_are_validated() {
    let c = case("spsd1");
    for (field, set) in [
        (
            "n_grid",
            (|o: &mut SolveOptions| o.n_grid = 1) as fn(&mut SolveOptions),
        ),
        ("tol_residual", |o| o.tol_residual = 0.0),
        ("fd_step", |o| o.fd_step = f64::NAN),
        ("max_switches", |o| o.max_switches = 0),
        ("max_iterations", |o| o.max_iterations = 0),
    ] {
        let mut o = SolveOptions::from_settings(&c.solver);
        set(&mut o);
        match solve_with(&c, &o) {
            Err(Error::Case(e)) => assert!(e.to_string().contains(field), "{e}"),
            other => panic!("{field}: expected a bad-input error, got {other:?}"),
        }
    }
}

#[test]
fn regress_chattering_is_a_typed_shooting_error() {
    // SPSD1's law has four switches; allowing one makes the very first flight fail.
    let c = case("spsd1");
    let mut o = SolveOptions::from_settings(&c.solver);
    o.max_switches = 1;
    match solve_with(&c, &o) {
        Err(Error::Shoot(ShootError::Chattering { max: 1 })) => {}
        other => panic!("expected Chattering, got {other:?}"),
    }
}

#[test]
fn regress_a_converged_start_reports_the_rank_at_the_answer() {
    let c = case("spsd1");
    let mut o = SolveOptions::from_settings(&c.solver);
    let s = solve_with(&c, &o).unwrap();
    o.warm_start = Some(s.warm_start());
    o.a_star_hint = Some(s.a_star);
    let again = solve_with(&c, &o).unwrap();
    assert_eq!(again.status, Status::Converged);
    assert_eq!(again.stats.iterations, 0, "already converged");
    assert_eq!((again.jacobian_rank, again.jacobian_size), (4, 4));
    assert_eq!(again.singular_values.len(), 4);
}

#[test]
fn regress_loose_tolerances_are_judged_on_the_re_flown_law() {
    // rtol = atol = 1e-3: the costate flight can be driven to a small shooting residual,
    // but the law flown again with the state equations alone misses the terminal
    // conditions by far more than the 1e-10 residual tolerance: not converged.
    let mut c = case("spsd1");
    c.solver.rtol = 1e-3;
    c.solver.atol = 1e-3;
    let o = SolveOptions::from_settings(&c.solver);
    let s = solve_with(&c, &o).unwrap();
    assert!(
        s.status != Status::Converged || s.flight.residual_norm <= o.tol_residual,
        "converged while the re-flown law misses by {:e}",
        s.flight.residual_norm
    );
    assert_ne!(s.status, Status::Converged, "{:e}", s.flight.residual_norm);
    assert_eq!(c.problem, ProblemKind::MinOnTime);
}
