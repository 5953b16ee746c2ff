//! Direct shooting for the steered sail's minimum `a_c` (`smartdust::direct`), checked
//! against the indirect SPSD solver (`regress_*`: the `α ≡ 0` limit is `a*`), against
//! itself across basis sizes, against central differences of its own flights (`fd_*`),
//! and against Pontryagin's principle (`analytic_*`: the optimal law is McInnes'
//! cone-angle law of the adjoint built from the SQP multipliers).

use std::f64::consts::TAU;

use smartdust::case::Case;
use smartdust::direct::{
    cone_angle, min_ac_direct, terminal_sensitivity, DirectOptions, DirectResult, DirectStart,
};
use smartdust::error::Error;
use smartdust::model::Dynamics;
use smartdust::ocp::steered_generated::paper;
use smartdust::ode::{Adams, OdeSystem, Options, Stepper, Stop};
use smartdust::propagate::Scaled;
use smartdust::shoot::steered::solve_min_ac;
use smartdust::shoot::{solve_with, SolveOptions, Status};
use smartdust::thrust::steered::optimal_alpha;

fn scaled(name: &str) -> Scaled {
    let c = Case::from_path(std::path::Path::new(&format!("cases/{name}.toml"))).unwrap();
    Scaled::from_case(&c)
}

/// Solves on the nominal orbit with `n` terms, warm-started, and checks the tolerances.
fn solve(s: &Scaled, n: usize, warm: Option<&DirectResult>) -> DirectResult {
    let opts = DirectOptions {
        warm_start: warm.map(|r| DirectStart {
            coefficients: r.coefficients.clone(),
            a_c: r.a_c,
        }),
        ..DirectOptions::default()
    };
    let r = min_ac_direct(s.dynamics, s.e0, s.om, n, &opts).unwrap();
    assert!(r.converged, "N = {n}: {r:?}");
    assert!(r.psi_norm <= 1e-10, "N = {n}: |ψ| = {:e}", r.psi_norm);
    assert!(
        r.kkt_norm <= opts.tol_kkt,
        "N = {n}: KKT = {:e}",
        r.kkt_norm
    );
    r
}

#[test]
fn regress_sun_pointing_limit_is_a_star_of_the_indirect_solver() {
    let c = Case::from_path(std::path::Path::new("cases/nominal_max_a_pmin.toml")).unwrap();
    let sol = solve_with(&c, &SolveOptions::from_settings(&c.solver)).unwrap();
    assert_eq!(sol.status, Status::Converged);
    let s = Scaled::from_case(&c);
    let r = solve(&s, 0, None);
    assert!(r.coefficients.is_empty() && r.multipliers.len() == 1);
    let rel = (r.a_c - sol.a_pmin).abs() / sol.a_pmin;
    assert!(
        rel <= 1e-8,
        "direct {:e} vs shoot {:e}: {rel:e}",
        r.a_c,
        sol.a_pmin
    );
    assert!((s.units.accel_to_mm_s2(r.a_c) - 0.0974).abs() < 5e-5);
    // The a and e constraints are met by the symmetry about apogee, not imposed.
    assert!(
        r.psi[0].abs() < 1e-9 && r.psi[1].abs() < 1e-9,
        "{:?}",
        r.psi
    );
}

#[test]
fn regress_steered_sail_needs_less_than_sun_pointing_and_settles_in_the_basis() {
    let s = scaled("spsd1");
    let sun = solve(&s, 0, None);
    let mut prev: Option<DirectResult> = None;
    let mut a = vec![];
    for n in [12, 24, 36] {
        let r = solve(&s, n, prev.as_ref());
        // Nested bases: the minimum can only go down (up to the solve's accuracy).
        if let Some(p) = &prev {
            assert!(
                r.a_c <= p.a_c * (1.0 + 1e-9),
                "N = {n}: {} > {}",
                r.a_c,
                p.a_c
            );
        }
        a.push(r.a_c);
        prev = Some(r);
    }
    let best = a[2];
    // A clear margin: more than 1 % below a* (it is 1.41 %).
    assert!(best < 0.99 * sun.a_c, "a_c / a* = {}", best / sun.a_c);
    // Four significant digits settled between N = 24 and 36.
    let rel = (a[1] - a[2]).abs() / a[2];
    assert!(rel < 5e-5, "N = 24 vs 36: {rel:e}");
    // Regression on the value (paper dynamics, N = 48 gives 0.0959910733 mm/s²).
    let mm = s.units.accel_to_mm_s2(best);
    assert!((mm - 0.09599107).abs() < 2e-7, "{mm}");
    // The direct optimum against the indirect one (costates + McInnes' law, no basis):
    // the same minimum a_c to 5 digits and the same cone-angle law.
    let c = Case::from_path(std::path::Path::new("cases/geosail_steered.toml")).unwrap();
    let ind = solve_min_ac(
        &Scaled::from_case(&c),
        &SolveOptions::from_settings(&c.solver),
        73,
    )
    .unwrap();
    assert_eq!(ind.status, Status::Converged);
    let rel = (mm - ind.a_c_mm_s2).abs() / ind.a_c_mm_s2;
    assert!(
        rel < 1e-5,
        "direct {mm} vs indirect {} mm/s²: {rel:e}",
        ind.a_c_mm_s2
    );
    let law = prev.as_ref().unwrap();
    let worst = ind
        .samples
        .iter()
        .map(|p| {
            (cone_angle(&law.coefficients, p.nu_deg.to_radians()).to_degrees() - p.alpha_deg).abs()
        })
        .fold(0.0_f64, f64::max);
    // N = 36 terms: 0.067 deg at worst, against |α| up to 8.6 deg.
    assert!(
        worst < 0.1,
        "direct and indirect α(ν) differ by {worst} deg"
    );
    // The optimal law is antisymmetric about apogee: even Chebyshev terms vanish.
    let r = prev.unwrap();
    let odd = r
        .coefficients
        .iter()
        .skip(1)
        .step_by(2)
        .fold(0.0_f64, |m, c| m.max(c.abs()));
    let even = r
        .coefficients
        .iter()
        .step_by(2)
        .fold(0.0_f64, |m, c| m.max(c.abs()));
    assert!(even < 1e-6 * odd, "even {even:e}, odd {odd:e}");
}

#[test]
fn fd_terminal_sensitivities_match_central_differences() {
    let s = scaled("spsd1");
    let ode = Options::with_tol(1e-12);
    let c = [0.05, -0.1, 0.03, 0.08, -0.02];
    let a_c = s.units.accel_from_mm_s2(0.097);
    let (_, jac) = terminal_sensitivity(Dynamics::Paper, s.e0, s.om, &c, a_c, &ode).unwrap();
    let fly = |c: &[f64], a: f64| {
        terminal_sensitivity(Dynamics::Paper, s.e0, s.om, c, a, &ode)
            .unwrap()
            .0
    };
    for j in 0..=c.len() {
        let h = if j < c.len() { 1e-4 } else { 1e-4 * a_c };
        let (mut cp, mut cm) = (c.to_vec(), c.to_vec());
        let (mut ap, mut am) = (a_c, a_c);
        if j < c.len() {
            cp[j] += h;
            cm[j] -= h;
        } else {
            ap += h;
            am -= h;
        }
        let (xp, xm) = (fly(&cp, ap), fly(&cm, am));
        for i in 0..4 {
            let fd = (xp[i] - xm[i]) / (2.0 * h);
            let scale = jac.column(j).amax();
            assert!(
                (fd - jac[(i, j)]).abs() <= 1e-6 * scale,
                "∂x_{i}/∂z_{j}: fd {fd:e} vs {:e}",
                jac[(i, j)]
            );
        }
    }
}

/// State and adjoint `p` of `μᵀψ` under the series law, integrated backward.
struct Adjoint<'a> {
    om: f64,
    a_c: f64,
    coefficients: &'a [f64],
}

impl OdeSystem for Adjoint<'_> {
    fn dim(&self) -> usize {
        8
    }
    fn rhs(&self, nu: f64, y: &[f64], dy: &mut [f64]) {
        let x = [y[0], y[1], y[2], y[3]];
        let p = [y[4], y[5], y[6], y[7]];
        let al = cone_angle(self.coefficients, nu);
        dy[..4].copy_from_slice(&paper::state_rhs(nu, &x, self.a_c, al, 1.0, self.om));
        dy[4..].copy_from_slice(&paper::costate_rhs(nu, &x, &p, self.a_c, al, 1.0, self.om));
    }
}

/// Largest `|α_direct − α_PMP|` in degrees over `ν = 0, 5, …, 360°`, with the adjoint
/// `p(2π) = (∂ψ/∂x_f)ᵀ μ` of the direct solution's multipliers.
fn pmp_gap_deg(s: &Scaled, r: &DirectResult) -> f64 {
    let mu = &r.multipliers;
    let p_f = [mu[0], mu[1], mu[2], -s.om * mu[2]];
    let sys = Adjoint {
        om: s.om,
        a_c: r.a_c,
        coefficients: &r.coefficients,
    };
    let mut y: Vec<f64> = r.x_f.iter().chain(p_f.iter()).copied().collect();
    let mut st = Adams::new(Options::with_tol(1e-12)).unwrap();
    st.restart(&sys, TAU, &y).unwrap();
    let mut worst = 0.0_f64;
    for k in (0..=72).rev() {
        let nu = (5.0 * k as f64).to_radians();
        assert_eq!(st.advance(&sys, nu).unwrap(), Stop::Reached);
        y.copy_from_slice(st.y());
        let x = [y[0], y[1], y[2], y[3]];
        let p = [y[4], y[5], y[6], y[7]];
        let pmp = optimal_alpha(Dynamics::Paper, nu, &x, &p, r.a_c, 1.0, s.om);
        worst = worst.max((cone_angle(&r.coefficients, nu) - pmp).abs().to_degrees());
    }
    // Back at ν = 0 the state is the initial one.
    assert!(
        (y[0] - 1.0).abs() < 1e-9 && (y[1] - s.e0).abs() < 1e-9,
        "{y:?}"
    );
    worst
}

#[test]
fn analytic_direct_law_is_mcinnes_law_of_its_adjoint() {
    let s = scaled("spsd1");
    let r12 = solve(&s, 12, None);
    let r36 = solve(&s, 36, Some(&r12));
    let (g12, g36) = (pmp_gap_deg(&s, &r12), pmp_gap_deg(&s, &r36));
    // The direct law converges to Pontryagin's: the gap shrinks with the basis.
    assert!(
        g36 < 0.1 && g36 < 0.05 * g12,
        "gap {g12}° (N = 12), {g36}° (N = 36)"
    );
}

#[test]
fn regress_bad_inputs_are_refused_with_the_field() {
    let s = scaled("spsd1");
    let o = DirectOptions::default();
    for (n, e0) in [(1, s.e0), (2, s.e0), (49, s.e0), (8, 1.2)] {
        match min_ac_direct(Dynamics::Paper, e0, s.om, n, &o) {
            Err(Error::Case(e)) => {
                assert!(e
                    .to_string()
                    .contains(if e0 > 1.0 { "e0" } else { "n_basis" }))
            }
            other => panic!("N = {n}, e0 = {e0}: {other:?}"),
        }
    }
    let bad = DirectOptions { tol_psi: 0.0, ..o };
    assert!(matches!(
        min_ac_direct(Dynamics::Paper, s.e0, s.om, 8, &bad),
        Err(Error::Case(_))
    ));
}
