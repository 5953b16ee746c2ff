//! Unit tests of the steered sail's exact Jacobian: the generic Hamiltonian against the
//! generated one, and the variational Jacobian (with `dα/dy` by the implicit-function
//! theorem) against central differences at random unknowns.

use super::*;
use crate::case::Case;

/// A deterministic pseudo-random number in [-1, 1) (64-bit LCG).
fn uniform(state: &mut u64) -> f64 {
    *state = state
        .wrapping_mul(6_364_136_223_846_793_005)
        .wrapping_add(1_442_695_040_888_963_407);
    (*state >> 11) as f64 / (1u64 << 52) as f64 - 1.0
}

fn steered() -> Case {
    Case::from_path(std::path::Path::new("cases/geosail_steered.toml")).unwrap()
}

#[test]
fn the_generic_hamiltonian_is_the_generated_one() {
    let mut rng = 7_u64;
    for dynamics in [Dynamics::Paper, Dynamics::Exact] {
        for _ in 0..20 {
            let mut r = || uniform(&mut rng);
            let nu = 3.0 * (1.0 + r());
            let x = [1.0 + 0.1 * r(), 0.5 + 0.2 * r(), 0.3 * r(), 4.0 + r()];
            let lam = [r(), r(), r(), r()];
            let (ac, al, om) = (1e-3 * (1.5 + r()), 1.2 * r(), 0.01 + 0.005 * r());
            let z = [
                x[0], x[1], x[2], x[3], lam[0], lam[1], lam[2], lam[3], ac, al,
            ];
            let g = hamiltonian_generic(dynamics, nu, &z, om);
            let h = crate::thrust::steered::hamiltonian(dynamics, nu, &x, &lam, ac, al, 1.0, om);
            let size: f64 = lam.iter().map(|l| l.abs()).sum::<f64>() * ac;
            assert!((g - h).abs() <= 1e-12 * size, "{dynamics:?}: {g} vs {h}");
        }
    }
}

#[test]
fn the_exact_steered_jacobian_matches_central_differences_at_random_unknowns() {
    use crate::shoot::newton::fd_jacobian_steps;
    let case = steered();
    let opts = SolveOptions::from_settings(&case.solver);
    let base_scaled = Scaled::from_case(&case);
    let sol = solve_min_ac(&base_scaled, &opts, 8).unwrap();
    assert_eq!(sol.status, Status::Converged);
    let mut rng = 0x5eed_u64;
    for dynamics in [Dynamics::Exact, Dynamics::Paper] {
        let mut scaled = base_scaled;
        scaled.dynamics = dynamics;
        let lambda_scale = sol
            .lambda0
            .iter()
            .fold(0.0_f64, |m, l| m.max(l.abs()))
            .max(1.0);
        let pb = SteeredProblem {
            scaled: &scaled,
            opts: &opts,
            scale: [
                lambda_scale,
                lambda_scale,
                lambda_scale,
                lambda_scale,
                sol.a_c,
            ],
            lambda_scale,
        };
        let mut worst_without = 0.0_f64;
        for _ in 0..2 {
            let u = DVector::from_iterator(
                5,
                (0..5).map(|j| {
                    let x = if j < 4 {
                        sol.lambda0[j] / lambda_scale
                    } else {
                        1.0
                    };
                    x * (1.0 + 1e-3 * uniform(&mut rng))
                }),
            );
            let mut stats = SolveStats::default();
            let base = pb.flight(&u, &mut stats).unwrap();
            let exact = pb.variational(&u, &mut stats, true).unwrap();
            let without = pb.variational(&u, &mut stats, false).unwrap();
            let central = fd_jacobian_steps(
                |v| {
                    pb.flight(v, &mut SolveStats::default())
                        .map(|s| s.residual)
                        .map_err(argmin::core::Error::from)
                },
                &u,
                &base.residual,
                &[1e-5; 5],
                true,
            )
            .unwrap();
            for j in 0..5 {
                let c = central.column(j);
                let err = (exact.column(j) - c).amax() / c.amax();
                assert!(
                    err < 1e-5,
                    "{dynamics:?} column {j}: exact vs central {err:.2e}\n{exact}{central}"
                );
                worst_without = worst_without.max((without.column(j) - c).amax() / c.amax());
            }
        }
        // Dropping dα/dy is seen far above that tolerance.
        assert!(worst_without > 1e-2, "{dynamics:?}: {worst_without:.2e}");
    }
}

#[test]
fn the_exact_and_the_difference_jacobian_give_the_same_steered_answer() {
    let case = steered();
    let scaled = Scaled::from_case(&case);
    let mut opts = SolveOptions::from_settings(&case.solver);
    let fd = solve_min_ac(&scaled, &opts, 2).unwrap();
    opts.steered_jacobian = JacobianKind::Variational;
    let exact = solve_min_ac(&scaled, &opts, 2).unwrap();
    assert_eq!(
        (&fd.status, &exact.status),
        (&Status::Converged, &Status::Converged)
    );
    assert_eq!(fd.jacobian, JacobianKind::Forward);
    assert!(fd.method.contains("forward-difference"), "{}", fd.method);
    assert!(exact.method.contains("exact"), "{}", exact.method);
    assert!(exact.stats.variational_rhs_evals > 0 && fd.stats.variational_rhs_evals == 0);
    assert!(
        (exact.a_c - fd.a_c).abs() <= 1e-10 * fd.a_c,
        "{} {}",
        exact.a_c,
        fd.a_c
    );
}
