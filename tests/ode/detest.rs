//! Output at requested points on the DETEST problems: interpolating the dense output of one
//! run against cutting a step at every output point, and the problems themselves checked
//! against the closed forms some of them have.

use super::detest_problems::{all, compare, median};
use super::kepler_exact;
use smartdust::ode::{solve_dense, Adams, Options};

#[test]
fn analytic_detest_closed_forms() {
    // A1: e^{-t}; A3: exp(sin t); A4: 20/(1 + 19 e^{-t/4}); D1–D5: Kepler orbits.
    let probs = all();
    assert_eq!(probs.len(), 25);
    let t = 20.0f64;
    for pb in &probs {
        let exact: Option<Vec<f64>> = match pb.name {
            "A1" => Some(vec![(-t).exp()]),
            "A3" => Some(vec![t.sin().exp()]),
            "A4" => Some(vec![20.0 / (1.0 + 19.0 * (-t / 4.0).exp())]),
            "D1" => Some(kepler_exact(0.1, t).to_vec()),
            "D2" => Some(kepler_exact(0.3, t).to_vec()),
            "D3" => Some(kepler_exact(0.5, t).to_vec()),
            "D4" => Some(kepler_exact(0.7, t).to_vec()),
            "D5" => Some(kepler_exact(0.9, t).to_vec()),
            _ => None,
        };
        let mut st = Adams::new(Options::with_tol(1e-12)).unwrap();
        let tr = solve_dense(&mut st, pb, 0.0, &pb.y0, pb.t_end).unwrap();
        assert!(tr.y_final.iter().all(|v| v.is_finite()), "{}", pb.name);
        if let Some(ex) = exact {
            let err = tr
                .y_final
                .iter()
                .zip(&ex)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max);
            assert!(err < 1e-8, "{}: {err:e}", pb.name);
        }
    }
}

#[test]
fn regress_detest_interpolated_output_saves_work() {
    // 200 output points at tol 1e-7: interpolation never costs more than cutting steps,
    // saves a factor > 1.5 in the median, and is as accurate (within 10x of the cut-step
    // error or of the tolerance).
    let mut ratios = Vec::new();
    for pb in &all() {
        let c = compare(pb, 1e-7, 200).unwrap();
        println!(
            "{}: cut {} interp {} ratio {:.2} err cut {:.1e} interp {:.1e}",
            pb.name,
            c.evals_cut,
            c.evals_interp,
            c.ratio(),
            c.err_cut,
            c.err_interp
        );
        assert!(c.ratio() >= 1.0, "{}: {c:?}", pb.name);
        assert!(
            c.err_interp <= 10.0 * c.err_cut.max(1e-7 * (1.0 + pb.y0[0].abs())),
            "{}: {c:?}",
            pb.name
        );
        ratios.push(c.ratio());
    }
    let med = median(&ratios);
    println!("median ratio {med:.2}");
    assert!(med > 1.5, "median ratio {med}");
}
