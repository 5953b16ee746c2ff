//! The walk past a fold of the shadow-depth walk (`mintime::depth_arc`): at fixed `L_f`
//! with the depth `d` an unknown, an extremal is still a regular solution.

use std::path::Path;

use smartdust::fly::FlyCase;
use smartdust::mintime::case::deorbit_case;
use smartdust::mintime::checkpoint::Checkpoint;
use smartdust::mintime::deorbit::{flight_options, DeorbitShooting};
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
    let base = DeorbitShooting {
        ocp: &ocp,
        l0: case.l0_rad,
        y0: case.y0(),
        targets: ck.targets,
        active: ck.active,
        ode: flight_options(case.rtol),
    };
    let want = base.scale_unknowns(&ck.unknowns);
    let pb = DepthAtLongitude {
        ocp: &ocp,
        case: &case,
        pair: (ck.targets, ck.active),
        l_f: ck.unknowns.l_f,
    };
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
