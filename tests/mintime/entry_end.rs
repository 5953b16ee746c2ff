//! Ending on a shadow entry (`ActiveSet::entry`) and the walk back from it to the free
//! final longitude (`mintime::entry_end`).

use std::path::Path;
use std::time::{Duration, Instant};

use smartdust::fly::FlyCase;
use smartdust::mintime::case::deorbit_case;
use smartdust::mintime::checkpoint::Checkpoint;
use smartdust::mintime::deorbit::{flight_options, DeorbitShooting};
use smartdust::mintime::entry_end::end_before_entry;
use smartdust::shoot::{ShootingProblem, SolveStats, Status};

/// From the shipped 2018 winter eclipse extremal (eq 43e, found by this route: it ends
/// lit, 1.3 rad before a shadow entry), `end_before_entry` solves the transfer that ends
/// on that next entry — later, its final point on the boundary with the entry not
/// crossed — and walks back from it to the free extremal: the same `t_f` (1e-6 d),
/// crossings and costates. Would fail if the entry end's transversality (`λ + μ ∂S/∂y`)
/// or its row `L_f = L_entry` were wrong (no convergence), if the walk back lost the
/// target raise, or if it went the wrong way in `L_f`.
#[test]
fn regress_entry_end_walks_back_to_the_free_extremal() {
    let fc = FlyCase::from_path(Path::new("cases/geo_deorbit_winter.toml")).unwrap();
    let case = deorbit_case(&fc).unwrap();
    let ck = Checkpoint::read(Path::new("cases/checkpoints/geo_deorbit_winter.json"))
        .unwrap()
        .unwrap();
    let ocp = case.ocp(case.area_to_mass_m2_kg);
    let free = DeorbitShooting {
        ocp: &ocp,
        l0: case.l0_rad,
        y0: case.y0(),
        targets: ck.targets,
        active: ck.active,
        ode: flight_options(case.rtol),
    };
    let mut stats = SolveStats::default();
    let shot = free
        .flight(&free.scale_unknowns(&ck.unknowns), &mut stats)
        .unwrap();
    assert!(shot.residual.norm() < case.tol, "{}", shot.residual.norm());
    let flown = &shot.flown;
    let n = flown.crossings.len();
    assert!(n >= 60 && n.is_multiple_of(2) && flown.lit0, "{n}");
    assert_eq!(flown.corner_holds(1e-8), None);

    let mut path = Vec::new();
    let deadline = Instant::now() + Duration::from_secs(1800);
    let back = end_before_entry(
        &case,
        &ocp,
        (ck.targets, ck.active),
        &ck.unknowns,
        flown.entries(),
        &mut path,
        &mut stats,
        deadline,
    )
    .unwrap();
    for p in &path {
        eprintln!("{p:?}");
    }
    let t_f = flown.y_f[5] / 86400.0;
    let end = &path[0];
    assert_eq!(&*end.parameter, "shadow_entry_end");
    assert!(end.converged, "{end:?}");
    assert_eq!(end.value, f64::from(flown.entries() + 1));
    assert!(end.t_f_days > t_f + 1e-3, "ends later: {end:?}");
    assert_eq!(
        end.crossings, n,
        "the entry it ends on is not crossed: {end:?}"
    );
    let steps: Vec<_> = path
        .iter()
        .filter(|p| p.parameter == "entry_back_revolutions" && p.converged)
        .collect();
    assert!(!steps.is_empty(), "{path:?}");
    assert!(
        steps
            .windows(2)
            .all(|w| w[1].revolutions < w[0].revolutions),
        "walks back"
    );
    let back = back.expect("the walk back reaches the free extremal");
    assert_eq!(back.status, Status::Converged);
    assert_eq!(back.flown.crossings.len(), n);
    assert!(
        (back.flown.y_f[5] / 86400.0 - t_f).abs() < 1e-6,
        "t_f {} vs {t_f} d",
        back.flown.y_f[5] / 86400.0
    );
    for j in 0..6 {
        let (a, b) = (back.u.lam0[j], ck.unknowns.lam0[j]);
        assert!((a - b).abs() <= 1e-4 * b.abs(), "lam0[{j}] {a} vs {b}");
    }
}
