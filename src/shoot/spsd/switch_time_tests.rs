//! Unit tests of switch-time shooting: arc births and the exact Jacobian.

use super::*;
use std::f64::consts::TAU;

fn probes(switches: &[f64], tau0: u8, g: impl Fn(f64) -> f64) -> Vec<(f64, u8, f64)> {
    // 100 probes per segment, τ alternating from tau0.
    let mut out = Vec::new();
    let mut lo = 0.0;
    let mut tau = tau0;
    for hi in switches.iter().copied().chain([TAU]) {
        for j in 1..=100 {
            let nu = lo + (hi - lo) * j as f64 / 101.0;
            out.push((nu, tau, g(nu)));
        }
        lo = hi;
        tau = 1 - tau;
    }
    out
}

#[test]
fn an_arc_is_born_inside_an_off_segment() {
    // Off everywhere but [1, 2); S_W − 1 > 0 also on (4, 4.5): an arc must be born there.
    let sw = [1.0, 2.0];
    let p = probes(&sw, 0, |nu| {
        if (1.0..2.0).contains(&nu) || (4.0..4.5).contains(&nu) {
            0.1
        } else {
            -0.1
        }
    });
    let vs = violations(&p, &sw);
    assert_eq!(vs.len(), 1);
    let (t0, new) = insert_all(0, &sw, &vs);
    assert_eq!(t0, 0);
    assert_eq!(new.len(), 4);
    assert!(
        (new[2] - 4.0).abs() < 0.05 && (new[3] - 4.5).abs() < 0.05,
        "{new:?}"
    );
}

#[test]
fn a_gap_born_at_perigee_flips_tau0_and_adds_one_switch_at_each_end() {
    // Off on [0, 0.3) and [5.9, 2π), on between; S_W − 1 > 0 near ν = 0 (and 2π) too.
    let sw = [0.3, 5.9];
    let on = |nu: f64| !(0.1..=TAU - 0.1).contains(&nu) || (0.3..5.9).contains(&nu);
    let p = probes(&sw, 0, |nu| if on(nu) { 0.1 } else { -0.1 });
    let vs = violations(&p, &sw);
    assert_eq!(vs.len(), 2);
    assert!(vs[0].at_start && vs[1].at_end);
    let (t0, new) = insert_all(0, &sw, &vs);
    assert_eq!(t0, 1, "on at ν = 0 now");
    assert_eq!(new.len(), 4);
    assert!(
        (new[0] - 0.1).abs() < 0.01 && (new[3] - (TAU - 0.1)).abs() < 0.01,
        "{new:?}"
    );
    assert!(new.windows(2).all(|w| w[0] < w[1]));
}

#[test]
fn a_consistent_law_has_no_violation() {
    let sw = [1.0, 2.0];
    let p = probes(
        &sw,
        0,
        |nu| if (1.0..2.0).contains(&nu) { 0.1 } else { -0.1 },
    );
    assert!(violations(&p, &sw).is_empty());
    // Wrong-sign values within SIGN_TOL are rounding next to a switch.
    let p = probes(
        &sw,
        0,
        |nu| if (1.0..2.0).contains(&nu) { 0.1 } else { 1e-12 },
    );
    assert!(violations(&p, &sw).is_empty());
}

/// A deterministic pseudo-random number in [-1, 1) (64-bit LCG).
fn uniform(state: &mut u64) -> f64 {
    *state = state
        .wrapping_mul(6_364_136_223_846_793_005)
        .wrapping_add(1_442_695_040_888_963_407);
    (*state >> 11) as f64 / (1u64 << 52) as f64 - 1.0
}

#[test]
fn the_exact_switch_time_jacobian_matches_central_differences_at_random_unknowns() {
    use crate::shoot::newton::fd_jacobian_steps;
    let case = Case::from_path(std::path::Path::new("cases/spsd1.toml")).unwrap();
    let opts = SolveOptions::from_settings(&case.solver);
    let sol = crate::shoot::solve_with(&case, &opts).unwrap();
    assert_eq!(sol.law.switches_rad.len(), 4);
    let scaled = Scaled::from_case(&case);
    let lambda_scale = sol
        .lambda0
        .iter()
        .fold(0.0_f64, |m, l| m.max(l.abs()))
        .max(1.0);
    let pb = Problem {
        sys: PmpSystem {
            dynamics: scaled.dynamics,
            problem: ProblemKind::MinOnTime,
            om: scaled.om,
            n: sol.n,
            a_pmin: sol.a_pmin,
            control: Control::Fixed(0.0),
        },
        scaled: &scaled,
        opts: &opts,
        tau0: sol.law.tau0,
        lambda_scale,
        n_switches: 4,
    };
    let at = pb.pack(&sol.lambda0, &sol.law.switches_rad);
    let mut rng = 0x5eed_u64;
    for _ in 0..3 {
        // Costates within 1e-3 relative, switches within 1e-3 rad of the solution.
        let u = DVector::from_iterator(
            at.len(),
            at.iter().enumerate().map(|(j, &x)| {
                let r = uniform(&mut rng);
                if j < 4 {
                    x * (1.0 + 1e-3 * r)
                } else {
                    x + 1e-3 * r
                }
            }),
        );
        let mut stats = SolveStats::default();
        let base = pb.flight(&u, &mut stats).unwrap();
        let exact = pb
            .variational_jacobian(&u, &base, &mut stats)
            .unwrap()
            .unwrap();
        let steps = vec![1e-5; u.len()];
        let central = fd_jacobian_steps(
            |v| {
                pb.flight(v, &mut SolveStats::default())
                    .map(|s| s.residual)
                    .map_err(argmin::core::Error::from)
            },
            &u,
            &base.residual,
            &steps,
            true,
        )
        .unwrap();
        for j in 0..u.len() {
            let c = central.column(j);
            let scale = c.amax();
            let err = (exact.column(j) - c).amax() / scale;
            assert!(
                err < 1e-6,
                "column {j}: exact vs central {err:.2e}\n{exact}{central}"
            );
        }
        // Without the saltation the switch columns of the terminal rows would vanish:
        // each is a sizeable part of its column.
        for k in 0..4 {
            let col = exact.column(4 + k);
            let terminal = col.rows(0, 4).amax();
            assert!(terminal > 1e-2 * col.amax(), "switch {k}: {col}");
        }
    }
}

#[test]
fn the_exact_and_the_difference_jacobian_give_the_same_switch_time_answer() {
    // 1e-3 of the interval below a*: costate shooting fails, switch-time shooting answers.
    let mut case = Case::from_path(std::path::Path::new("cases/spsd1.toml")).unwrap();
    let mut opts = SolveOptions::from_settings(&case.solver);
    let [lo, hi] = crate::shoot::solve_with(&case, &opts)
        .unwrap()
        .admissible_mm_s2
        .unwrap();
    case.thrust.a_pmin_mm_s2 = Some(hi - 1e-3 * (hi - lo));
    let fd = crate::shoot::solve_with(&case, &opts).unwrap();
    opts.switch_time_jacobian = JacobianKind::Variational;
    let exact = crate::shoot::solve_with(&case, &opts).unwrap();
    for s in [&fd, &exact] {
        assert_eq!(s.status, Status::Converged, "{}", s.method);
        assert_eq!(s.fallback, Some(crate::shoot::Fallback::SwitchTime));
    }
    assert!(
        fd.method.contains("forward-difference Jacobian"),
        "{}",
        fd.method
    );
    assert!(
        exact.method.contains("exact variational Jacobian"),
        "{}",
        exact.method
    );
    assert!(exact.stats.variational_rhs_evals > fd.stats.variational_rhs_evals);
    let (a, b) = (fd.law.law().on_fraction(), exact.law.law().on_fraction());
    assert!((a - b).abs() <= 1e-9 * a, "{a} {b}");
}
