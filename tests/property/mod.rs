//! The property-test runner shared by the modules that check derivatives on random states.

use std::cell::Cell;
use std::fmt::Debug;

use proptest::strategy::Strategy;
use proptest::test_runner::{Config, RngAlgorithm, TestCaseError, TestRng, TestRunner};

/// Runs `check` on `cases` states drawn from `strategy` with a fixed seed (the same states
/// on every run, so that CI cannot be unlucky), panics with `name` and the failing state
/// if one fails, and prints the largest error `check` reported.
pub fn run_fixed_seed<T: Debug>(
    name: &str,
    cases: u32,
    strategy: impl Strategy<Value = T>,
    check: impl Fn(&T) -> Result<f64, TestCaseError>,
) {
    let worst = Cell::new(0.0f64);
    let mut runner = TestRunner::new_with_rng(
        Config {
            cases,
            failure_persistence: None,
            ..Config::default()
        },
        TestRng::deterministic_rng(RngAlgorithm::ChaCha),
    );
    let result = runner.run(&strategy, |c| {
        let e = check(&c)?;
        worst.set(worst.get().max(e));
        Ok(())
    });
    if let Err(e) = result {
        panic!("{name}: {e}");
    }
    eprintln!("{name}: max relative error {:.3e}", worst.get());
}

/// `∂g/∂x` by the fourth-order central stencil
/// `(−g(x+2h) + 8 g(x+h) − 8 g(x−h) + g(x−2h)) / 12h`, where `at(k) = g(x + k h)`.
pub fn central4<const N: usize>(h: f64, at: impl Fn(f64) -> [f64; N]) -> [f64; N] {
    let (p2, p1, m1, m2) = (at(2.0), at(1.0), at(-1.0), at(-2.0));
    std::array::from_fn(|i| (-p2[i] + 8.0 * p1[i] - 8.0 * m1[i] + m2[i]) / (12.0 * h))
}
