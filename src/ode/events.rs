//! Sign-change detection and bracketed root location shared by both steppers.
//!
//! A root of `g` is reported at the end of the final bracket that lies *past* the crossing,
//! so `g` evaluated at the reported point already has its new sign (or is zero). Restarting
//! there cannot see the same crossing again; in addition each stepper ignores roots located
//! within [`mask_width`] of a restart point (scipy `find_active_events`, SciMLBase's
//! `callbacks.jl` use the same two ideas).

use super::Direction;

/// Number of sub-intervals of one step on which event functions are sampled, so that two
/// roots of one function inside a single step are still separated into two brackets.
pub(crate) const EVENT_SUBINTERVALS: usize = 4;

/// Iteration cap of the bracketing root finder (bisection alone needs ≤ 64 on one binade
/// of `f64`; Illinois needs far fewer).
const MAX_ROOT_ITERATIONS: usize = 200;

/// `true` when going from `ga` at the left to `gb` at the right is a root in direction `dir`.
///
/// A value of exactly zero on the left never counts (that root was handled at the end of
/// the previous interval); zero on the right does.
pub(crate) fn crossing(dir: Direction, ga: f64, gb: f64) -> bool {
    let rising = ga < 0.0 && gb >= 0.0;
    let falling = ga > 0.0 && gb <= 0.0;
    match dir {
        Direction::Rising => rising,
        Direction::Falling => falling,
        Direction::Either => rising || falling,
    }
}

/// Width around a restart point `t0` inside which located roots are ignored: the root that
/// was just handled can only reappear this close to `t0`.
pub(crate) fn mask_width(t0: f64, h: f64) -> f64 {
    16.0 * f64::EPSILON * t0.abs().max(h.abs())
}

/// Sorts event sample points in the direction of integration and drops repeats, so the
/// roots inside a step are located in the order the solution meets them.
pub(crate) fn order_samples(t: &mut Vec<f64>, forward: bool) {
    t.sort_by(|x, y| {
        if forward {
            x.total_cmp(y)
        } else {
            y.total_cmp(x)
        }
    });
    t.dedup();
}

/// Interior extrema of the cubic Hermite model of an event function over one step that
/// head toward zero, as fractions `s ∈ (0, 1)` of the step.
///
/// `g0, g1` are the values at the step ends, `m0, m1` the rates times the step (`h·dg/dt`).
/// The model `p(s)` has `p'(s) = a s² + b s + c`; an extremum counts when the model says it
/// crosses zero or comes within a quarter of the smaller end value. The caller checks each
/// candidate on the real interpolant.
pub(crate) fn extremum_candidates(g0: f64, m0: f64, g1: f64, m1: f64) -> [Option<f64>; 2] {
    let a = 6.0 * g0 + 3.0 * m0 - 6.0 * g1 + 3.0 * m1;
    let b = -6.0 * g0 - 4.0 * m0 + 6.0 * g1 - 2.0 * m1;
    let c = m0;
    let mut roots = [f64::NAN; 2];
    if a.abs() > 1e-300 {
        let disc = b * b - 4.0 * a * c;
        if disc >= 0.0 {
            let q = -0.5 * (b + b.signum() * disc.sqrt());
            roots = [q / a, if q != 0.0 { c / q } else { f64::NAN }];
        }
    } else if b.abs() > 1e-300 {
        roots[0] = -c / b;
    }
    let scale = g0.abs().min(g1.abs());
    roots.map(|sx| {
        if !(sx > 0.0 && sx < 1.0) {
            return None;
        }
        let (s2, s3) = (sx * sx, sx * sx * sx);
        let p = (2.0 * s3 - 3.0 * s2 + 1.0) * g0
            + (s3 - 2.0 * s2 + sx) * m0
            + (-2.0 * s3 + 3.0 * s2) * g1
            + (s3 - s2) * m1;
        (p * g0 <= 0.0 || p.abs() < 0.25 * scale).then_some(sx)
    })
}

/// Stopping width of the bracket `[a, b]`: a few ulps of the larger endpoint.
fn bracket_tol(a: f64, b: f64) -> f64 {
    4.0 * f64::EPSILON * a.abs().max(b.abs())
}

/// Locates a root of `g` bracketed by `[a, b]` (in either order of magnitude, `a` is the
/// side with `g(a) = ga ≠ 0`, `g(b) = gb` of the other sign or zero) with the Illinois
/// variant of regula falsi (Dowell & Jarratt 1971), falling back to bisection when the
/// bracket stops shrinking. Returns the bracket end past the crossing, with
/// `|Δt| ≤ 4 eps·|t|` unless no floating-point number lies between the ends.
///
/// # Errors
/// Whatever `g` returns (re-integration inside `g` may fail).
pub(crate) fn locate_root<E>(
    mut g: impl FnMut(f64) -> Result<f64, E>,
    a: f64,
    ga: f64,
    b: f64,
    gb: f64,
) -> Result<f64, E> {
    let (mut a, mut fa, mut b, mut fb) = (a, ga, b, gb);
    if fb == 0.0 {
        return Ok(b);
    }
    // Which end was replaced last: -1 left, +1 right, 0 none.
    let mut last_side = 0i8;
    let mut width_before = (b - a).abs();
    for iter in 0..MAX_ROOT_ITERATIONS {
        let width = (b - a).abs();
        if width <= bracket_tol(a, b) {
            break;
        }
        let mid = 0.5 * (a + b);
        if mid == a || mid == b {
            break;
        }
        // Every fourth iteration, insist that the bracket has at least halved.
        let bisect = iter % 4 == 3 && width > 0.5 * width_before;
        if iter % 4 == 3 {
            width_before = width;
        }
        let mut c = if bisect {
            mid
        } else {
            b - fb * (b - a) / (fb - fa)
        };
        let (lo, hi) = if a < b { (a, b) } else { (b, a) };
        if !(c > lo && c < hi) {
            c = mid;
        }
        let fc = g(c)?;
        if fc == 0.0 {
            return Ok(c);
        }
        if (fc < 0.0) == (fa < 0.0) {
            a = c;
            fa = fc;
            if last_side == -1 {
                fb *= 0.5;
            }
            last_side = -1;
        } else {
            b = c;
            fb = fc;
            if last_side == 1 {
                fa *= 0.5;
            }
            last_side = 1;
        }
    }
    Ok(b)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn analytic_illinois_finds_cubic_root() {
        let g = |t: f64| Ok::<f64, ()>(t * t * t - 2.0);
        let r = locate_root(g, 0.0, -2.0, 2.0, 6.0).unwrap();
        assert!((r - 2f64.cbrt()).abs() <= 8.0 * f64::EPSILON * r);
        assert!(r * r * r - 2.0 >= 0.0);
    }

    #[test]
    fn analytic_crossing_directions() {
        assert!(crossing(Direction::Rising, -1.0, 0.0));
        assert!(!crossing(Direction::Rising, 0.0, 1.0));
        assert!(!crossing(Direction::Rising, 1.0, -1.0));
        assert!(crossing(Direction::Falling, 1.0, -1.0));
        assert!(crossing(Direction::Either, 1.0, -1.0));
        assert!(crossing(Direction::Either, -1.0, 1.0));
        assert!(!crossing(Direction::Either, f64::NAN, 1.0));
    }
}
