//! Integrators checked against analytic solutions: convergence order, Kepler orbit,
//! events, restart, dense output, errors and work counts.

use smartdust::ode::{
    Adams, Direction, EventSpec, OdeError, OdeSystem, Options, Stepper, Stop,
};
use std::cell::Cell;
use std::f64::consts::PI;

/// `y' = y cos t`, `y(0) = 1`: `y = exp(sin t)`.
struct ExpSin;
impl OdeSystem for ExpSin {
    fn dim(&self) -> usize {
        1
    }
    fn rhs(&self, t: f64, y: &[f64], dy: &mut [f64]) {
        dy[0] = y[0] * t.cos();
    }
}

/// `y' = y`: `y = e^t`.
struct Growth;
impl OdeSystem for Growth {
    fn dim(&self) -> usize {
        1
    }
    fn rhs(&self, _t: f64, y: &[f64], dy: &mut [f64]) {
        dy[0] = y[0];
    }
}

/// Planar two-body problem with `μ = 1`; state `(x, y, vx, vy)`.
struct Kepler;
impl OdeSystem for Kepler {
    fn dim(&self) -> usize {
        4
    }
    fn rhs(&self, _t: f64, s: &[f64], ds: &mut [f64]) {
        let r2 = s[0] * s[0] + s[1] * s[1];
        let r3 = r2 * r2.sqrt();
        ds[0] = s[2];
        ds[1] = s[3];
        ds[2] = -s[0] / r3;
        ds[3] = -s[1] / r3;
    }
}

/// Exact Kepler state at time `t` for `a = 1`, `μ = 1`, periapsis on +x at `t = 0`.
fn kepler_exact(e: f64, t: f64) -> [f64; 4] {
    let m = t.rem_euclid(2.0 * PI);
    let mut ea = if e < 0.8 { m } else { PI };
    for _ in 0..50 {
        let d = (ea - e * ea.sin() - m) / (1.0 - e * ea.cos());
        ea -= d;
        if d.abs() < 1e-16 {
            break;
        }
    }
    let b = (1.0 - e * e).sqrt();
    let edot = 1.0 / (1.0 - e * ea.cos());
    [
        ea.cos() - e,
        b * ea.sin(),
        -ea.sin() * edot,
        b * ea.cos() * edot,
    ]
}

fn energy(s: &[f64]) -> f64 {
    0.5 * (s[2] * s[2] + s[3] * s[3]) - 1.0 / (s[0] * s[0] + s[1] * s[1]).sqrt()
}

/// Least-squares slope of `log err` against `log h`.
fn fitted_slope(hs: &[f64], errs: &[f64]) -> f64 {
    let n = hs.len() as f64;
    let xs: Vec<f64> = hs.iter().map(|h| h.ln()).collect();
    let ys: Vec<f64> = errs.iter().map(|e| e.ln()).collect();
    let mx = xs.iter().sum::<f64>() / n;
    let my = ys.iter().sum::<f64>() / n;
    let sxy: f64 = xs.iter().zip(&ys).map(|(x, y)| (x - mx) * (y - my)).sum();
    let sxx: f64 = xs.iter().map(|x| (x - mx) * (x - mx)).sum();
    sxy / sxx
}

#[test]
fn analytic_adams_fixed_order_convergence() {
    let t_end: f64 = 1.0;
    let exact = t_end.exp();
    for k in 1..=6usize {
        // Coarsest step per order, chosen so the finest error stays above round-off.
        let h0 = [0.02, 0.04, 0.05, 0.05, 0.07, 0.1][k - 1];
        let hs: Vec<f64> = (0..4).map(|j| h0 / 2f64.powi(j)).collect();
        let errs: Vec<f64> = hs
            .iter()
            .map(|&h| {
                let opts = Options {
                    fixed: Some((h, k)),
                    max_steps: 10_000_000,
                    ..Options::default()
                };
                let mut s = Adams::new(opts).unwrap();
                s.restart(&Growth, 0.0, &[1.0]).unwrap();
                assert_eq!(s.advance(&Growth, t_end).unwrap(), Stop::Reached);
                assert_eq!(s.stats().max_order_used, k);
                (s.y()[0] - exact).abs()
            })
            .collect();
        // Fit the three finest steps (the coarsest is still pre-asymptotic at high k).
        let slope = fitted_slope(&hs[1..], &errs[1..]);
        println!("order k = {k}: errors {errs:?}, fitted slope {slope:.3} (expected {})", k + 1);
        assert!(
            (slope - (k + 1) as f64).abs() <= 0.3,
            "k = {k}: slope {slope} errors {errs:?}"
        );
    }
}

fn kepler_run<T: Stepper>(s: &mut T, e: f64, revs: f64) -> (f64, f64) {
    let r0 = 1.0 - e;
    let v0 = ((1.0 + e) / (1.0 - e)).sqrt();
    let y0 = [r0, 0.0, 0.0, v0];
    s.restart(&Kepler, 0.0, &y0).unwrap();
    let t_end = 2.0 * PI * revs;
    assert_eq!(s.advance(&Kepler, t_end).unwrap(), Stop::Reached);
    assert_eq!(s.t(), t_end);
    let ex = kepler_exact(e, t_end);
    let y = s.y();
    let dr = ((y[0] - ex[0]).powi(2) + (y[1] - ex[1]).powi(2)).sqrt();
    let rel_pos = dr / (ex[0] * ex[0] + ex[1] * ex[1]).sqrt();
    let rel_en = ((energy(y) - energy(&y0)) / energy(&y0)).abs();
    (rel_pos, rel_en)
}

#[test]
fn analytic_kepler_adams() {
    let mut a = Adams::new(Options::with_tol(1e-12)).unwrap();
    let (pos_a, en_a) = kepler_run(&mut a, 0.35, 10.0);
    println!("Adams : rel pos {pos_a:.3e}, rel energy {en_a:.3e}, {:?}", a.stats());
    assert!(pos_a <= 1e-9 && en_a <= 1e-9);
    assert!(a.stats().max_order_used >= 10);
}
