//! McInnes' cone-angle law: the identities listed in the spec and brute force.

use std::f64::consts::{FRAC_PI_2, PI};

use smartdust::steering::cone::{cone_angle_from_primer_angle, locally_optimal_normal};
use smartdust::steering::SteeringError;

use super::{angle, cross, dot, norm, Rng};

#[test]
fn analytic_cone_angle_identities() {
    let f = cone_angle_from_primer_angle;
    assert!((f(FRAC_PI_2) - (1.0 / 2f64.sqrt()).atan()).abs() < 1e-15);
    assert_eq!(f(0.0), 0.0);
    assert_eq!(f(PI), FRAC_PI_2);
    // α* → 90° as α_λ → 180°: monotone approach.
    let mut last = 0.0;
    for k in 1..=6 {
        let a = f(PI - 10f64.powi(-k));
        assert!(a > last && FRAC_PI_2 - a < 10f64.powi(-k), "k = {k}: {a}");
        last = a;
    }
    // α*/α_λ → 1/3 as α_λ → 0 (series: α* = x/3 − O(x³)).
    for k in 2..=8 {
        let x = 10f64.powi(-k);
        assert!((f(x) / x - 1.0 / 3.0).abs() < x, "k = {k}: {}", f(x) / x);
    }
    // α*(π − x) = α*(x) + π/2 − x on [0, π].
    for i in 0..=1000 {
        let x = PI * i as f64 / 1000.0;
        let lhs = f(PI - x);
        let rhs = f(x) + FRAC_PI_2 - x;
        assert!((lhs - rhs).abs() < 4e-15, "x = {x}: {lhs} vs {rhs}");
    }
}

#[test]
fn analytic_cone_angle_maximises_cos2_cos() {
    // λ̂·a ∝ cos²α cos(α_λ − α): brute force over α on a fine grid.
    for i in 0..=180 {
        let al = PI * i as f64 / 180.0;
        let star = cone_angle_from_primer_angle(al);
        let j = |a: f64| a.cos().powi(2) * (al - a).cos();
        let best = (0..=200_000)
            .map(|k| FRAC_PI_2 * k as f64 / 200_000.0)
            .fold(f64::NEG_INFINITY, |m, a| m.max(j(a)));
        assert!(j(star) >= best - 1e-15, "α_λ = {al}: {} < {best}", j(star));
    }
}

#[test]
fn analytic_normal_in_plane_on_primer_side() {
    let mut rng = Rng::new(11);
    for _ in 0..2000 {
        let s = rng.unit();
        let l = rng.unit();
        let c = locally_optimal_normal(&s, &[3.0 * l[0], 3.0 * l[1], 3.0 * l[2]]).unwrap();
        let n = c.n_hat;
        assert!((norm(&n) - 1.0).abs() < 1e-14);
        // Coplanar with ŝ and λ̂, on λ̂'s side of ŝ.
        assert!(dot(&n, &cross(&s, &l)).abs() < 1e-14);
        let side = dot(&cross(&s, &n), &cross(&s, &l));
        assert!(side >= 0.0);
        assert!((angle(&n, &s) - c.alpha).abs() < 1e-13);
        assert!((angle(&l, &s) - c.alpha_lambda).abs() < 1e-13);
        assert!((c.alpha - cone_angle_from_primer_angle(c.alpha_lambda)).abs() < 1e-15);
        // No other unit normal in the sunlit hemisphere does better (random probes).
        let j = |m: &[f64; 3]| dot(m, &s).max(0.0).powi(2) * dot(m, &l);
        for _ in 0..50 {
            let m = rng.unit();
            assert!(j(&m) <= j(&n) + 1e-15);
        }
    }
}

#[test]
fn analytic_degenerate_primers() {
    let s = [0.0, 0.0, 1.0];
    let along = locally_optimal_normal(&s, &[0.0, 0.0, 2.0]).unwrap();
    assert_eq!(along.n_hat, s);
    let against = locally_optimal_normal(&s, &[0.0, 0.0, -1.0]).unwrap();
    assert!(dot(&against.n_hat, &s).abs() < 1e-15 && against.alpha == FRAC_PI_2);
    assert_eq!(
        locally_optimal_normal(&s, &[0.0; 3]),
        Err(SteeringError::ZeroPrimer)
    );
    assert!(matches!(
        locally_optimal_normal(&[2.0, 0.0, 0.0], &[1.0, 0.0, 0.0]),
        Err(SteeringError::BadSunDirection { .. })
    ));
}
