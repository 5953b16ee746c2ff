//! The walk past a fold of the shadow-depth walk (`mintime::depth_arc`): at fixed `L_f`
//! with the depth `d` an unknown, an extremal is still a regular solution.

use std::path::Path;

use smartdust::fly::FlyCase;
use smartdust::mintime::case::deorbit_case;
use smartdust::mintime::checkpoint::Checkpoint;
use smartdust::mintime::depth_arc::DepthAtLongitude;
use smartdust::shoot::{solve_problem, GaussNewton, JacobianKind, SolveStats, Status};

/// At the final longitude of the shipped autumnal eq 48 eclipse extremal (`d` = 1, 46
/// shadow crossings), the problem with the depth an unknown in place of `L_f` converges
/// from that extremal's costates with `d` guessed 0.95 back to `d` = 1 and the same
/// costates and multipliers (to the 1e-3 that the 1e-8 residual tolerance leaves): the nine conditions fix the depth at a given `L_f`, which is
/// what lets the walk go on in `L_f` where `d` folds. Would fail if the depth did not
/// reach the flight (the residuals would not move with it) or the unknowns were laid out
/// differently from `DeorbitShooting`'s.
#[test]
fn regress_depth_at_longitude_recovers_the_depth_of_an_extremal() {
    let fc = FlyCase::from_path(Path::new("cases/geo_deorbit_autumnal_eq48.toml")).unwrap();
    let case = deorbit_case(&fc).unwrap();
    let ck = Checkpoint::read(Path::new(
        "cases/checkpoints/geo_deorbit_autumnal_eq48.json",
    ))
    .unwrap()
    .unwrap();
    let ocp = case.ocp(case.area_to_mass_m2_kg);
    let base = case.shooting(&ocp, ck.targets, ck.active);
    let want = base.scale_unknowns(&ck.unknowns);
    let pb = DepthAtLongitude::depth(base, ck.unknowns.l_f);
    let mut guess = want.clone();
    guess[6] = 0.95;
    let gn = GaussNewton {
        tol: case.tol,
        rank_rtol: 1e-13,
        max_iterations: 15,
        jacobian: JacobianKind::Forward,
        fd_step: 1e-7,
    };
    let mut stats = SolveStats::default();
    let s = solve_problem(&pb, guess, &gn, &mut stats).unwrap();
    assert_eq!(s.status, Status::Converged, "|r| {}", s.residual_norm);
    assert!(stats.iterations >= 1, "{stats:?}");
    // The residuals move little with d near d = 1 (the shooting tolerance 1e-8 allows
    // 2.7e-4 in d here): 1e-3 still tells d = 1 from the guess's 0.95.
    assert!((s.unknowns[6] - 1.0).abs() < 1e-3, "d = {}", s.unknowns[6]);
    assert!(
        s.shot.flown.crossings.len() >= 40,
        "{}",
        s.shot.flown.crossings.len()
    );
    for j in [0, 1, 2, 3, 4, 5, 7, 8] {
        assert!(
            (s.unknowns[j] - want[j]).abs() <= 1e-3 * want[j].abs().max(1.0),
            "unknown {j}: {} vs {}",
            s.unknowns[j],
            want[j]
        );
    }
}

/// A flight that ends inside an eclipse offers final longitudes beside it: past its exit
/// (1.1 and 1.5 eclipse lengths after its entry, the length measured on the eclipse
/// before) and before its entry (0.05 and 0.2 lengths), none at or before the earlier
/// eclipse's exit; a flight that ends lit offers none.
#[test]
fn regress_guesses_beside_the_final_eclipse() {
    use smartdust::mintime::deorbit::DeorbitFlown;
    use smartdust::mintime::flight::Crossing;
    let c = |l_rad: f64, entry: bool| Crossing {
        l_rad,
        t_s: l_rad * 1e4,
        entry,
        pi: 0.0,
        h_residual: 0.0,
    };
    let flown = |crossings: Vec<Crossing>, l_f: f64| DeorbitFlown {
        l_f,
        y_f: [0.0; 6],
        lam_f: [0.0; 6],
        h_f: 0.0,
        entry_mu: None,
        crossings,
        lit0: true,
    };
    let inside = flown(vec![c(10.0, true), c(10.1, false), c(16.0, true)], 16.05);
    let got = inside.beside_final_eclipse();
    let want = [16.11, 16.15, 15.995, 15.98];
    assert_eq!(got.len(), want.len(), "{got:?}");
    for (g, w) in got.iter().zip(want) {
        assert!((g - w).abs() < 1e-12, "{got:?}");
    }
    let lit = flown(vec![c(10.0, true), c(10.1, false)], 12.0);
    assert!(lit.beside_final_eclipse().is_empty());
}
