//! The averaged dynamics of the minimum-time deorbit ([`smartdust::mintime::average`]):
//! its quadrature against more nodes, its rates against one revolution of the full
//! Pontryagin flight (shadow jumps included), and the averaged extremal as the guess that
//! lands the full shooting.

use smartdust::astro::time::parse_epoch_utc;
use smartdust::mintime::average::{gauss_legendre, AveragedDynamics};
use smartdust::mintime::averaged_am::no_checkpoint;
use smartdust::mintime::averaged_cold::{
    full_from_averaged, solve_averaged_cold, AveragedRoute, AveragedStart,
};
use smartdust::mintime::cold::{
    solve_deorbit_cold, DeorbitCase, DeorbitSolution, FirstStage, PathStep,
};
use smartdust::mintime::deorbit::{ActiveSet, SIGMA};
use smartdust::mintime::flight::{fly, options};
use smartdust::mintime::route::EclipseRoute;
use smartdust::mintime::{GeoOcp, Terms};
use smartdust::shoot::{SolveStats, Status};
use std::time::{Duration, Instant};

const TERMS: Terms = Terms {
    degree2: true,
    sun: true,
    moon: true,
    shadow: true,
};

fn case(area_to_mass: f64, terms: Terms) -> DeorbitCase {
    let epoch = parse_epoch_utc("epoch", "2018-03-20T16:15:00Z").unwrap();
    let mut c = DeorbitCase::seed001(epoch, area_to_mass, terms, 0.0);
    c.max_days = 20.0;
    c
}

/// The averaged cold start of `c` within `secs`, no checkpoint: the extremal, its path and
/// work counts.
fn averaged_cold(
    c: &DeorbitCase,
    route: &AveragedRoute,
    secs: u64,
) -> (AveragedStart, Vec<PathStep>, SolveStats) {
    let mut path = Vec::new();
    let mut stats = SolveStats::default();
    let deadline = Instant::now() + Duration::from_secs(secs);
    let st = solve_averaged_cold(
        c,
        route,
        &mut path,
        &mut stats,
        deadline,
        &mut no_checkpoint,
    )
    .unwrap();
    (st, path, stats)
}

/// Costates of a mid-transfer extremal's size (scaled by `σ` they are O(1)), with a primer
/// that turns through the anti-sunlight direction once a revolution.
fn lam() -> [f64; 6] {
    [
        0.8 / SIGMA[0],
        0.6 / SIGMA[1],
        -0.9 / SIGMA[2],
        0.05 / SIGMA[3],
        -0.02 / SIGMA[4],
        -1.0 / SIGMA[5],
    ]
}

#[test]
fn average_gauss_legendre_is_exact_to_degree_2n_minus_1() {
    for n in [1, 2, 5, 16, 24] {
        let (x, w) = gauss_legendre(n);
        for deg in 0..2 * n {
            let q: f64 = x.iter().zip(&w).map(|(x, w)| w * x.powi(deg as i32)).sum();
            let exact = if deg % 2 == 0 {
                2.0 / (deg as f64 + 1.0)
            } else {
                0.0
            };
            assert!(
                (q - exact).abs() < 1e-13,
                "n {n} degree {deg}: {q} vs {exact}"
            );
        }
    }
}

#[test]
fn average_quadrature_converges_with_the_shadow_and_flip_cuts() {
    let c = case(1.0, TERMS);
    let ocp: GeoOcp = c.ocp(1.0);
    let mut y = c.y0();
    y[1] = 0.002;
    y[2] = -0.001;
    let lam = lam();
    let fine = AveragedDynamics::new(&ocp, 64);
    let flips = fine.sail_flips(1.0, &y, &lam);
    let r64 = fine.rates(1.0, &y, &lam).unwrap();
    assert_eq!(r64.boundaries, 2, "an eclipse at the equinox");
    assert!(
        !flips.is_empty(),
        "the primer passes the anti-sunlight direction"
    );
    // Measured: 5e-3 (12 nodes), 3e-5 (24), 9e-7 (32) relative on <dp/dL>.
    for (n, bound) in [(24, 1e-4), (32, 1e-5)] {
        let r = AveragedDynamics::new(&ocp, n).rates(1.0, &y, &lam).unwrap();
        // Relative to the size of each group of rates: p, the in-plane elements (f, g),
        // the out-of-plane ones (h, k, measured against f, g) and t.
        let eg = r64.f[1].hypot(r64.f[2]);
        let size = [r64.f[0].abs(), eg, eg, eg, eg, r64.f[5].abs()];
        let ef = (0..6)
            .map(|j| (r.f[j] - r64.f[j]).abs() / size[j])
            .fold(0.0, f64::max);
        let el = (0..6)
            .map(|j| (r.lam_dot[j] - r64.lam_dot[j]).abs() * SIGMA[j])
            .fold(0.0, f64::max);
        let scale = (0..6)
            .map(|j| r64.lam_dot[j].abs() * SIGMA[j])
            .fold(0.0, f64::max);
        eprintln!(
            "nodes {n}: rel error of <F> {ef:.2e}, of dλ/dL (scaled) {:.2e}; lit {:.4}, flips {}",
            el / scale,
            r64.lit_fraction,
            flips.len()
        );
        assert!(
            ef < bound && el < bound * scale,
            "nodes {n}: {ef:.2e} {el:.2e}"
        );
    }
}

#[test]
fn average_rates_match_one_revolution_of_the_full_flight_jumps_included() {
    let c = case(1.0, TERMS);
    let ocp = c.ocp(1.0);
    let y0 = c.y0();
    let lam0 = lam();
    let tau = std::f64::consts::TAU;
    let fl = fly(
        &ocp,
        0.0,
        &y0,
        &lam0,
        tau,
        &options(1e-11, &SIGMA.map(|s| 1.0 / s)),
    )
    .unwrap();
    assert_eq!(fl.crossings.len(), 2, "one eclipse in the revolution");
    let z = &fl.trajectory.y_final;
    let avg = AveragedDynamics::new(&ocp, 24);
    let mut ybar = y0;
    ybar[5] = std::f64::consts::PI * avg.clock_rate(&y0);
    let r = avg.rates(std::f64::consts::PI, &ybar, &lam0).unwrap();
    // State: the change over the revolution against 2π⟨F⟩.
    let dp_full = z[0] - y0[0];
    let dp_avg = tau * r.f[0];
    let de_full = (z[1] - y0[1]).hypot(z[2] - y0[2]);
    let de = (z[1] - y0[1] - tau * r.f[1]).hypot(z[2] - y0[2] - tau * r.f[2]);
    // Costates: the change (scaled by σ) against 2π dλ̄/dL.
    let dl_err = (0..6)
        .map(|j| (z[6 + j] - lam0[j] - tau * r.lam_dot[j]).abs() * SIGMA[j])
        .fold(0.0, f64::max);
    let dl_size = (0..6)
        .map(|j| (z[6 + j] - lam0[j]).abs() * SIGMA[j])
        .fold(0.0, f64::max);
    eprintln!(
        "one revolution: dp full {dp_full:.6} km, 2π<dp/dL> {dp_avg:.6} km; |de| full {de_full:.3e}, error {de:.3e}; dt full {:.3} s, avg {:.3} s; scaled dλ full {dl_size:.4e}, error {dl_err:.3e}",
        z[5] - y0[5],
        tau * r.f[5]
    );
    // Measured: 0.09 % in dp, 0.07 % in e, 0.8 % in the costates.
    assert!((dp_full - dp_avg).abs() < 0.005 * dp_full.abs());
    assert!(de < 0.01 * de_full);
    assert!(dl_err < 0.03 * dl_size);
}

#[test]
fn regress_averaged_extremal_lands_the_full_deorbit_shooting() {
    // A/m = 30 m²/kg, p raised 60 km with e free (κ = 0): about 0.2 revolution.
    let mut c = case(30.0, TERMS);
    c.targets.rp_min_km = smartdust::mintime::seed001::r_geo_km() + 60.0;
    c.targets.e_max = 1.0;
    c.targets.kappa = 0.0;
    let route = AveragedRoute::default();
    let (st, mut path, stats) = averaged_cold(&c, &route, 600);
    let deadline = Instant::now() + Duration::from_secs(600);
    assert!(st.stop.is_none(), "{:?}", st.stop);
    assert_eq!(st.here.status, Status::Converged);
    let ocp = c.ocp(30.0);
    let mut s2 = SolveStats::default();
    let (h, dn) = full_from_averaged(
        &ocp,
        &c,
        st.targets,
        ActiveSet {
            e: false,
            ..ActiveSet::BOTH
        },
        &st.here.u,
        &mut path,
        &mut s2,
        deadline,
    )
    .unwrap();
    let dlam = (0..6)
        .map(|j| (h.u.lam0[j] - st.here.u.lam0[j]).abs() * SIGMA[j])
        .fold(0.0, f64::max);
    eprintln!(
        "averaged: t_f {:.5} d, {:.4} rev, {} iterations, {} point evals; full from it: offset {dn:?} rev, |r| {:.2e}, t_f {:.5} d, {:.4} rev, {} iterations; max scaled |Δλ₀| {dlam:.3e}, ΔL_f {:.4} rev",
        st.here.flown.y_f[5] / 86400.0,
        st.here.u.l_f / std::f64::consts::TAU,
        stats.iterations,
        stats.rhs_evals,
        h.norm,
        h.flown.y_f[5] / 86400.0,
        h.u.l_f / std::f64::consts::TAU,
        s2.iterations,
        (h.u.l_f - st.here.u.l_f) / std::f64::consts::TAU,
    );
    assert_eq!(h.status, Status::Converged);
    assert_eq!(dn, Some(0.0));
    // The cold start's `first_stage = "averaged"` solves this eclipse case without the
    // shadow and then walks the shadow in: the same extremal by another route.
    c.first_stage = FirstStage::Averaged;
    let s = solve_deorbit_cold(&c).unwrap();
    assert_eq!(s.status, Status::Converged, "{:?}", s.stop_reason);
    assert!(s.path.iter().any(|p| p.parameter == "avg_delta_rp_km"));
    assert_shadow_walk_ended_sharp(&s);
    eprintln!(
        "by the shadow walk: t_f {:.9} d vs {:.9} d",
        s.t_f_days(),
        h.flown.y_f[5] / 86400.0
    );
    assert_eq!(s.flown.crossings.len(), h.flown.crossings.len());
    assert!((s.t_f_days() - h.flown.y_f[5] / 86400.0).abs() < 1e-8);
}

/// The averaged `e_max` stage walked in the revolutions (`averaged_walk`): A/m = 30 m²/kg,
/// no eclipses, 001's targets (`e ≤ 0.003`, `r_p ≥ r_GEO + 250 km`, `κ → 1`). From the
/// free-`e` end `e_max` is first walked a little way down at free `L_f` (there the
/// fixed-`L_f` problem is singular), then `L_f` is walked up with `e_max` an unknown until
/// it falls to 0.003, and the free-`L_f` problem is solved there. Checks the path (the
/// reachable `e_max` falls as the revolutions grow, no fold on the way), that the polish
/// lands between the walk's last two longitudes, and the necessary conditions at the end.
#[test]
fn regress_averaged_e_max_walk_in_revolutions_reaches_the_target() {
    let mut c = case(
        30.0,
        Terms {
            shadow: false,
            ..TERMS
        },
    );
    let route = AveragedRoute::default();
    c.progress = Some(|p| eprintln!("{p:?}"));
    let (st, path, stats) = averaged_cold(&c, &route, 900);
    eprintln!("{:?}, {stats:?}", st.stop);
    assert!(st.stop.is_none(), "{:?}", st.stop);
    assert_eq!(st.here.status, Status::Converged);
    assert!(st.here.norm <= route.tol, "{}", st.here.norm);
    assert_eq!(st.targets.e_max, 0.003);
    assert_eq!(st.targets.kappa, 1.0);
    let walk: Vec<_> = path
        .iter()
        .filter(|p| p.parameter == "avg_lf_e_max" && p.converged)
        .collect();
    assert!(walk.len() >= 2, "{walk:?}");
    for w in walk.windows(2) {
        assert!(w[1].value < w[0].value && w[1].revolutions > w[0].revolutions);
    }
    assert!(walk.iter().all(|p| p.jacobian_condition < 1e7), "{walk:?}");
    let n = walk.len();
    assert!(walk[n - 1].value <= 0.003 && walk[n - 2].value > 0.003);
    let polish = path
        .iter()
        .rfind(|p| p.parameter == "avg_e_max" && p.converged)
        .unwrap();
    assert_eq!(polish.value, 0.003);
    assert!(
        polish.revolutions > walk[n - 2].revolutions
            && polish.revolutions < walk[n - 1].revolutions,
        "{polish:?}"
    );
    // The free-e end is reached well before: the e stage costs revolutions.
    let free = path
        .iter()
        .rfind(|p| p.parameter == "avg_delta_rp_km" && p.converged)
        .unwrap();
    assert!(st.here.flown.l_f / std::f64::consts::TAU > free.revolutions + 0.2);
    let y = &st.here.flown.y_f;
    let e = y[1].hypot(y[2]);
    assert!((e - 0.003).abs() < 1e-9, "e_f {e}");
    assert!(y[0] / (1.0 + e) >= c.targets.rp_min_km - 1e-6, "{y:?}");
    assert!(
        st.here.u.nu_e > 0.0 && st.here.u.nu_rp > 0.0,
        "{:?}",
        st.here.u
    );
    // In the residual (scaled by 1 and 2π), so within the averaged tolerance.
    assert!((st.here.flown.lam_f[5] * 86400.0 + 1.0).abs() <= route.tol);
    assert!(
        st.here.flown.h_f.abs() <= route.tol,
        "H(L_f) {}",
        st.here.flown.h_f
    );
}

/// The A/m stage: the averaged extremal at 001's targets, reached at A/m 30, is carried
/// down to A/m 24 in the averaged problem (no windows), and the full shooting converges
/// from it. Would fail if the stage did not run, did not end at the case's A/m, moved the
/// revolutions the wrong way (the transfer must take longer at the smaller A/m), or left
/// the full solve a guess outside its basin.
#[test]
fn regress_averaged_area_to_mass_walk_then_full_shooting() {
    let mut c = case(
        24.0,
        Terms {
            shadow: false,
            ..TERMS
        },
    );
    c.start_area_to_mass_m2_kg = 30.0;
    c.first_stage = FirstStage::Averaged;
    c.max_wall_s = 900.0;
    c.progress = Some(keep_checkpoint_at_walk_start);
    for f in ["run", "walk_start"] {
        let _ = std::fs::remove_file(checkpoint_file(f));
    }
    c.checkpoint = Some(checkpoint_file("run"));
    let s = smartdust::mintime::averaged_solve::solve_deorbit_averaged(&c).unwrap();
    eprintln!("{:?} {:?} {:?}", s.status, s.stop_reason, s.stats);
    assert_eq!(s.status, Status::Converged, "{:?}", s.stop_reason);
    assert_eq!(s.area_to_mass_m2_kg, 24.0);
    assert!(s.residual_norm <= c.tol, "{}", s.residual_norm);
    let kappa_end = s
        .path
        .iter()
        .rfind(|p| p.parameter == "avg_kappa" && p.converged)
        .unwrap();
    let am: Vec<_> = s
        .path
        .iter()
        .filter(|p| p.parameter == "avg_area_to_mass_m2_kg" && p.converged)
        .collect();
    assert!(!am.is_empty());
    assert_eq!(am.last().unwrap().value, 24.0);
    assert!(am.windows(2).all(|w| w[1].value < w[0].value));
    // The transfer time grows as the sail shrinks (roughly as 1/(A/m) at these sizes).
    let ratio = am.last().unwrap().t_f_days / kappa_end.t_f_days;
    assert!(ratio > 1.1 && ratio < 1.4, "t_f ratio {ratio}");
    let y = &s.flown.y_f;
    let e = y[1].hypot(y[2]);
    assert!(e <= 0.003 + 1e-9, "e_f {e}");
    assert!(y[0] / (1.0 + e) >= c.targets.rp_min_km - 1e-6, "{y:?}");
    assert!(s.active.e && s.active.rp, "{:?}", s.active);
    assert!(s.unknowns.nu_e > 0.0 && s.unknowns.nu_rp > 0.0);
    let full = s
        .path
        .iter()
        .rfind(|p| p.parameter == "full_from_averaged")
        .unwrap();
    assert!(full.converged);
    // The full t_f is near the averaged one (the averaging error, plus the L_f window).
    let avg_t = am.last().unwrap().t_f_days;
    assert!(
        (full.t_f_days - avg_t).abs() < 0.05 * avg_t,
        "{full:?} vs {avg_t}"
    );
    assert_descent_kept_the_fastest(&s);
    checkpoint_resumes_and_warm_solves(&c, &s);
}

/// The last step of `s` that brought the eclipses in, at the sharp shadow.
fn assert_shadow_walk_ended_sharp(s: &DeorbitSolution) -> &PathStep {
    let last = s
        .path
        .iter()
        .rfind(|p| p.parameter.starts_with("shadow"))
        .unwrap();
    assert_eq!(last.value, 1.0, "{last:?}");
    last
}

/// The revolution descent (`mintime::descent`) that ends the route: each accepted step is
/// faster than the extremal before it, and the solution is the last and fastest of the
/// converged full extremals after the last walk step.
fn assert_descent_kept_the_fastest(s: &DeorbitSolution) {
    let start = s
        .path
        .iter()
        .rposition(|p| p.parameter != "descend_revolutions")
        .unwrap();
    let mut t = s.path[start].t_f_days;
    assert!(s.path[start].converged, "{:?}", s.path[start]);
    for p in &s.path[start + 1..] {
        assert!(p.converged && p.t_f_days < t, "{p:?} after {t} d");
        t = p.t_f_days;
    }
    assert!((s.t_f_days() - t).abs() < 1e-9, "{} vs {t}", s.t_f_days());
    eprintln!(
        "descent: {} steps, {:.6} → {:.6} d",
        s.path.len() - 1 - start,
        s.path[start].t_f_days,
        t
    );
}

fn checkpoint_file(name: &str) -> std::path::PathBuf {
    std::env::temp_dir().join(format!("smartdust_ckpt_{name}_{}.json", std::process::id()))
}

/// Progress hook: when the A/m walk takes its first step, the checkpoint on file is the
/// averaged extremal at the starting A/m (written before the walk); keep a copy.
fn keep_checkpoint_at_walk_start(p: &smartdust::mintime::cold::PathStep) {
    let kept = checkpoint_file("walk_start");
    if p.parameter == "avg_area_to_mass_m2_kg" && !kept.exists() {
        std::fs::copy(checkpoint_file("run"), kept).unwrap();
    }
}

/// The run of `c` (solution `s`) left a converged full extremal in its checkpoint: solved
/// again from it, the full shooting converges at once to the same transfer (the warm
/// re-solve). From the copy kept at the walk's start, the route resumes there (no second
/// cold start: one `avg_resume` step, the raise stage not walked again) and reaches the
/// same extremal. A case other than the file's is refused, naming the field. Would fail
/// if the checkpoint were not written, not read back bit for bit, or resumed elsewhere.
fn checkpoint_resumes_and_warm_solves(c: &DeorbitCase, s: &DeorbitSolution) {
    use smartdust::mintime::checkpoint::{Checkpoint, Stage};
    let run = checkpoint_file("run");
    let ck = Checkpoint::load(&run, c)
        .unwrap()
        .expect("the run's checkpoint");
    assert_eq!(ck.stage, Stage::Full);
    assert_eq!(ck.unknowns, s.unknowns);
    assert_eq!(ck.path, s.path);
    let mut warm_case = c.clone();
    warm_case.progress = None;
    let w = smartdust::mintime::averaged_solve::solve_deorbit_averaged(&warm_case).unwrap();
    assert_eq!(w.status, Status::Converged, "{:?}", w.stop_reason);
    assert!(w.stats.iterations <= 1, "{:?}", w.stats);
    assert_eq!(w.path.last().unwrap().parameter, "warm_full");
    assert!((w.t_f_days() - s.t_f_days()).abs() < 1e-9 * s.t_f_days());

    let kept = checkpoint_file("walk_start");
    let start = Checkpoint::load(&kept, c).unwrap().expect("the copy");
    assert_eq!(start.stage, Stage::Averaged);
    assert_eq!(start.area_to_mass_m2_kg, 30.0);
    let mut resumed = warm_case.clone();
    resumed.checkpoint = Some(kept.clone());
    let r = smartdust::mintime::averaged_solve::solve_deorbit_averaged(&resumed).unwrap();
    assert_eq!(r.status, Status::Converged, "{:?}", r.stop_reason);
    let count =
        |sol: &DeorbitSolution, name: &str| sol.path.iter().filter(|p| p.parameter == name).count();
    assert_eq!(count(&r, "avg_resume"), 1);
    assert_eq!(count(&r, "avg_delta_rp_km"), count(s, "avg_delta_rp_km"));
    assert!(r.stats.iterations > start.stats.iterations);
    assert!((r.t_f_days() - s.t_f_days()).abs() < 1e-6 * s.t_f_days());
    assert_eq!(
        Checkpoint::load(&kept, c).unwrap().map(|k| k.stage),
        Some(Stage::Full)
    );

    let mut other = warm_case;
    other.area_to_mass_m2_kg = 25.0;
    let e = Checkpoint::load(&kept, &other).unwrap_err().to_string();
    assert!(
        e.contains("area_to_mass_m2_kg = 24") && e.contains("25"),
        "{e}"
    );
    for f in [run, kept] {
        let _ = std::fs::remove_file(f);
    }
}

/// The averaged route on an eclipse case (A/m 30, vernal: an eclipse every revolution)
/// solves the case without the shadow, then brings the eclipses in by walking the shadow's
/// depth `d` 0 → 1 in the full shooting. Would fail if the walk did not end at the sharp
/// shadow (`d = 1`), the extremal crossed no shadow boundary, the eclipses did not
/// cost time (thrust is off in them), or the checkpoint did not end with the eclipsed
/// extremal (warm re-solved at once). The `smoothed` route from the same extremal without
/// eclipses must end, sharp, on the same extremal.
#[test]
fn regress_averaged_route_brings_eclipses_in_by_the_shadow_depth_or_smoothed() {
    let mut c = case(30.0, TERMS);
    c.first_stage = FirstStage::Averaged;
    c.max_wall_s = 900.0;
    c.progress = Some(|p| eprintln!("{p:?}"));
    // The case without eclipses once, its converged extremal the start of both routes.
    let lit_file = checkpoint_file("eclipse_lit");
    let _ = std::fs::remove_file(&lit_file);
    let mut lit_case = c.clone();
    lit_case.terms.shadow = false;
    lit_case.checkpoint = Some(lit_file.clone());
    let lit_s = smartdust::mintime::averaged_solve::solve_deorbit_averaged(&lit_case).unwrap();
    assert_eq!(lit_s.status, Status::Converged, "{:?}", lit_s.stop_reason);
    let from_lit = |name: &str| {
        let f = checkpoint_file(name);
        std::fs::copy(&lit_file, &f).unwrap();
        f
    };
    let file = from_lit("eclipse");
    c.checkpoint = Some(file.clone());
    let s = smartdust::mintime::averaged_solve::solve_deorbit_averaged(&c).unwrap();
    eprintln!("{:?} {:?} {:?}", s.status, s.stop_reason, s.stats);
    assert_eq!(s.status, Status::Converged, "{:?}", s.stop_reason);
    assert!(s.residual_norm <= c.tol, "{}", s.residual_norm);
    let lit = s
        .path
        .iter()
        .rfind(|p| p.parameter == "full_from_averaged" && p.converged)
        .expect("the full solve without eclipses");
    assert_eq!(lit.crossings, 0);
    let last = assert_shadow_walk_ended_sharp(&s);
    assert_eq!((last.parameter.as_ref(), last.value), ("shadow_depth", 1.0));
    assert!(last.converged);
    assert_descent_kept_the_fastest(&s);
    assert!(s.flown.crossings.len() >= 2, "{}", s.flown.crossings.len());
    assert!(
        s.t_f_days() > lit_s.t_f_days(),
        "{} vs {}",
        s.t_f_days(),
        lit_s.t_f_days()
    );
    let y = &s.flown.y_f;
    let e = y[1].hypot(y[2]);
    assert!(e <= 0.003 + 1e-9, "e_f {e}");
    assert!(y[0] / (1.0 + e) >= c.targets.rp_min_km - 1e-6, "{y:?}");
    let mut again = c.clone();
    again.progress = None;
    let w = smartdust::mintime::averaged_solve::solve_deorbit_averaged(&again).unwrap();
    assert_eq!(w.status, Status::Converged, "{:?}", w.stop_reason);
    assert_eq!(w.path.last().unwrap().parameter, "warm_full");
    assert!(w.stats.iterations <= 1, "{:?}", w.stats);
    assert!((w.t_f_days() - s.t_f_days()).abs() < 1e-9 * s.t_f_days());

    let mut sm = c.clone();
    sm.eclipse_route = EclipseRoute::Smoothed;
    let sm_file = from_lit("eclipse_smoothed");
    sm.checkpoint = Some(sm_file.clone());
    let t = smartdust::mintime::averaged_solve::solve_deorbit_averaged(&sm).unwrap();
    assert_eq!(t.status, Status::Converged, "{:?}", t.stop_reason);
    assert!(t.path.iter().all(|p| p.parameter != "shadow_depth"));
    assert!(t.path.iter().any(|p| p.parameter == "smooth_shadow_depth"));
    let last = assert_shadow_walk_ended_sharp(&t);
    assert_eq!((last.parameter.as_ref(), last.value), ("shadow_sharp", 1.0));
    assert_eq!(t.flown.crossings.len(), s.flown.crossings.len());
    assert!(
        (t.t_f_days() - s.t_f_days()).abs() < 1e-6,
        "smoothed {} d vs depth {} d",
        t.t_f_days(),
        s.t_f_days()
    );
    for f in [file, lit_file, sm_file] {
        let _ = std::fs::remove_file(f);
    }
}
