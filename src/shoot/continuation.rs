//! Continuation: solve a family of problems along a path of a parameter (a smoothing
//! width driven to zero, an acceleration walked toward a target — a homotopy), each
//! warm-started from the last converged one.
//!
//! [`walk`] knows nothing of what is solved: the caller's closure solves the problem at
//! one [`Step`] from the previous solution. Used by the SPSD continuation from above
//! ([`super::spsd::solve_with`]).

use crate::error::Error;

/// One point of a continuation path.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Step<P> {
    /// The parameter value of this step.
    pub parameter: P,
    /// Whether this is the target (the last step).
    pub last: bool,
}

/// Something that knows whether it converged.
pub trait Converges {
    fn is_converged(&self) -> bool;
}

impl Converges for super::Solution {
    fn is_converged(&self) -> bool {
        self.status == super::Status::Converged
    }
}

/// Where a walk ended.
#[derive(Debug, Clone)]
pub enum Walk<S> {
    /// Every step converged; the solution at the last one.
    Reached(S),
    /// Step `step` (0-based) did not converge: the last converged solution and the failed one.
    Stopped {
        step: usize,
        last_good: S,
        failed: S,
    },
}

/// Walks `path` from the converged `start`, solving each step with `solve(previous, step)`,
/// and stops at the first step that does not converge.
///
/// # Errors
/// The first error `solve` returns.
pub fn walk<S: Converges, P>(
    start: S,
    path: &[Step<P>],
    mut solve: impl FnMut(&S, &Step<P>) -> Result<S, Error>,
) -> Result<Walk<S>, Error> {
    let mut here = start;
    for (k, step) in path.iter().enumerate() {
        let next = solve(&here, step)?;
        if !next.is_converged() {
            return Ok(Walk::Stopped {
                step: k,
                last_good: here,
                failed: next,
            });
        }
        here = next;
    }
    Ok(Walk::Reached(here))
}

/// `steps` equal steps from `from` (excluded) to `to` (included).
pub fn linear_path(from: f64, to: f64, steps: usize) -> Vec<Step<f64>> {
    let n = steps.max(1);
    (1..=n)
        .map(|k| Step {
            parameter: from + (to - from) * k as f64 / n as f64,
            last: k == n,
        })
        .collect()
}

/// Geometric steps `from·r, from·r², …` down to `to` (included), `0 < to < from`,
/// `0 < ratio < 1`: a smoothing width or a distance driven toward zero.
pub fn geometric_path(from: f64, to: f64, ratio: f64) -> Vec<Step<f64>> {
    let mut out = Vec::new();
    if !(from > to && to > 0.0 && ratio > 0.0 && ratio < 1.0) {
        return out;
    }
    let mut p = from;
    while p * ratio > to {
        p *= ratio;
        out.push(Step {
            parameter: p,
            last: false,
        });
    }
    out.push(Step {
        parameter: to,
        last: true,
    });
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    struct S(f64, bool);
    impl Converges for S {
        fn is_converged(&self) -> bool {
            self.1
        }
    }

    #[test]
    fn a_walk_stops_at_the_first_failure_and_keeps_the_last_good_point() {
        let path = linear_path(0.0, 1.0, 4);
        assert_eq!(path.len(), 4);
        assert!(path[3].last && (path[3].parameter - 1.0).abs() < 1e-15);
        let end = walk(S(0.0, true), &path, |_, st| {
            Ok(S(st.parameter, st.parameter < 0.6))
        })
        .unwrap();
        match end {
            Walk::Stopped {
                step,
                last_good,
                failed,
            } => {
                assert_eq!(step, 2);
                assert_eq!(last_good.0, 0.5);
                assert_eq!(failed.0, 0.75);
            }
            Walk::Reached(_) => panic!("must stop at 0.75"),
        }
    }

    #[test]
    fn a_geometric_path_ends_exactly_at_its_target() {
        let p = geometric_path(0.02, 1e-5, 0.1);
        let v: Vec<f64> = p.iter().map(|s| s.parameter).collect();
        assert_eq!(v.len(), 4, "{v:?}");
        assert_eq!(*v.last().unwrap(), 1e-5);
        assert!(p.last().unwrap().last);
        assert!(geometric_path(1.0, 2.0, 0.5).is_empty());
    }
}
