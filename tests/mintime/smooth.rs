//! The smoothed shadow (`GeoModel::shadow_width`, the `smoothed` eclipse route): its
//! costates against central differences of the maximised Hamiltonian where the sunlight
//! fades, the adjoint identity over a flight through eclipses with no jump applied, and
//! its flight narrowing to the sharp one with its Bryson–Ho jumps.

use smartdust::mintime::flight::{fly, options};
use smartdust::mintime::{seed001, GeoOcp, Steering};

use super::{adjoint_identity, minus_dh_dy_by_differences, model, ALL};

fn smoothed(width: f64, depth: f64) -> GeoOcp {
    let mut m = model(5.0, ALL);
    m.shadow_width = width;
    m.shadow_depth = depth;
    GeoOcp {
        model: m,
        steering: Steering::InPlane,
    }
}

/// The true longitude, on the first revolution of GEO from the 2018 vernal epoch, where the
/// shadow function is `s` on the way into the eclipse (bisection on `S(L) − s`).
fn longitude_where_shadow_is(o: &GeoOcp, y: &[f64; 6], s: f64) -> f64 {
    let f = |l: f64| o.model.shadow_function(y, l) - s;
    // Sampled for the first fall through `s`.
    let n = 720;
    let step = std::f64::consts::TAU / n as f64;
    let (mut a, mut b) = (0.0, 0.0);
    for i in 0..n {
        let (l0, l1) = (i as f64 * step, (i + 1) as f64 * step);
        if f(l0) > 0.0 && f(l1) <= 0.0 {
            (a, b) = (l0, l1);
            break;
        }
    }
    assert!(b > a, "no shadow entry on the first revolution");
    for _ in 0..80 {
        let m = 0.5 * (a + b);
        if f(m) > 0.0 {
            a = m;
        } else {
            b = m;
        }
    }
    0.5 * (a + b)
}

/// Where the smoothed share of sunlight changes (`S/ε` from −1.5 to 1.5), `λ'` is the
/// gradient of the maximised `H` including the share's own gradient: without that term
/// it would be off by `λ·F_sail ∂ν/∂y`, of the order of the sail's whole contribution.
#[test]
fn fd_smoothed_shadow_costates_match_central_differences_where_the_light_fades() {
    let width = 0.01;
    let o = smoothed(width, 1.0);
    let y = [seed001::r_geo_km() + 20.0, 1e-4, -2e-4, 1e-3, -5e-4, 0.0];
    let lam = [30.0, 2e3, -1e3, 10.0, -5.0, -1.0];
    let lit = smoothed(0.0, 1.0);
    for ratio in [-1.5, -0.3, 0.4, 1.5] {
        let l = longitude_where_shadow_is(&o, &y, ratio * width);
        let e = o.eval(l, &y, &lam, true).unwrap();
        let share = o.light_at(l, &y, true);
        assert!(share > 0.02 && share < 0.98, "S/ε {ratio}: share {share}");
        // The share's gradient matters here: the sharp lit flight's λ' differs.
        let e_lit = lit.eval(l, &y, &lam, true).unwrap();
        let gap = (0..6)
            .map(|j| (e.lam_dot[j] - e_lit.lam_dot[j]).abs())
            .fold(0.0, f64::max);
        assert!(gap > 1e-3, "S/ε {ratio}: λ' gap to the lit one {gap}");
        let steps = [1e-3, 1e-6, 1e-6, 1e-6, 1e-6, 1e-2];
        let fds = minus_dh_dy_by_differences(&o, l, &y, &lam, &steps);
        for (j, (fd, rounding)) in fds.into_iter().enumerate() {
            assert!(
                (e.lam_dot[j] - fd).abs() <= 1e-5 * fd.abs() + rounding,
                "S/ε {ratio}, λ'[{j}] {} vs FD {fd}",
                e.lam_dot[j]
            );
        }
    }
}

/// A smoothed flight locates no boundary and applies no jump; its costates still keep the
/// adjoint identity through the eclipses (the share's gradient is in `λ'`).
#[test]
fn fd_smoothed_shadow_keeps_the_adjoint_identity_through_eclipses() {
    adjoint_identity(&smoothed(3e-3, 1.0), 0);
}

/// As the width goes to 0 the smoothed flight, with no jump, tends to the sharp one with
/// its located boundaries and Bryson–Ho jumps: the smoothed route's last step is a small
/// one, and the jump conditions are the limit of the smoothing.
#[test]
fn regress_smoothed_flight_narrows_to_the_sharp_one_with_its_jumps() {
    let y0 = [seed001::r_geo_km(), 0.0, 0.0, 0.0, 0.0, 0.0];
    let lam0 = [30.0, 2e3, -1e3, 10.0, -5.0, -1.0];
    let opts = options(1e-12, &[1e2, 1e4, 1e4, 1e4, 1e4, 1.0]);
    let lf = 2.0 * std::f64::consts::TAU;
    let sharp = fly(&smoothed(0.0, 1.0), 0.0, &y0, &lam0, lf, &opts).unwrap();
    assert!(sharp.crossings.len() >= 2, "{:?}", sharp.crossings);
    let zs = &sharp.trajectory.y_final;
    let gap = |w: f64| {
        let s = fly(&smoothed(w, 1.0), 0.0, &y0, &lam0, lf, &opts).unwrap();
        assert!(s.crossings.is_empty());
        let z = &s.trajectory.y_final;
        (0..12)
            .map(|j| (z[j] - zs[j]).abs() / zs[j].abs().max(1.0))
            .fold(0.0, f64::max)
    };
    let (wide, narrow) = (gap(1e-2), gap(1e-5));
    assert!(wide > 1e-6, "width 1e-2 barely changes the flight: {wide}");
    assert!(
        narrow < 1e-7,
        "width 1e-5 still {narrow} from the sharp flight"
    );
    assert!(narrow < 1e-2 * wide, "{narrow} vs {wide}");
}
