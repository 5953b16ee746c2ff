//! POINT (000 §3.3) against the exact full-dynamics optimum on random targets.

use std::f64::consts::PI;

use smartdust::force::plate::FreeMolecular;
use smartdust::steering::full_optimum::FullProblem;
use smartdust::steering::point::{PointGrid, PointTable, PrimerDomain};

use super::{angle, cross, dot, norm, Rng};

fn rms_error(
    table: &PointTable,
    rng: &mut Rng,
    primer: &dyn Fn(&mut Rng, &[f64; 3]) -> [f64; 3],
) -> (f64, f64, usize) {
    let fm = FreeMolecular::SEED000;
    let g = *table.grid();
    let (mut sum2, mut worst_loss, mut n) = (0.0, 0.0f64, 0);
    for _ in 0..300 {
        let v = rng.unit();
        let s = rng.unit();
        let l = primer(rng, &v);
        let ratio = (g.r_min.ln() + (g.r_max / g.r_min).ln() * rng.uniform()).exp();
        let p = table.lookup(&s, &v, &l, ratio).unwrap();
        let prob = FullProblem::new(&s, &v, &l, ratio * fm.c_d_face_on(), 1.0, fm).unwrap();
        let exact = prob.solve().best;
        let scale = (ratio * fm.c_d_face_on()).max(fm.c_d_face_on());
        // Edge-on optima (value 0) form a family of equal normals: no angle to compare.
        if exact.value > 1e-9 * scale {
            let a = angle(&p.n_hat, &exact.n_hat);
            sum2 += a * a;
            n += 1;
        }
        // Value lost against the exact optimum, relative to the largest acceleration.
        let loss = (exact.value - prob.objective(&p.n_hat)) / scale;
        assert!(loss >= -1e-12, "POINT beats the exact optimum: {loss}");
        worst_loss = worst_loss.max(loss);
    }
    eprintln!("{n} of 300 samples not edge-on");
    ((sum2 / n.max(1) as f64).sqrt(), worst_loss, table.len())
}

#[test]
fn analytic_point_velocity_table_against_exact() {
    // 000's grid steps (ΔR = 1.21, ΔΛ = 1°) on its semi-major-axis domain R ∈ [1/4, 55].
    let grid = PointGrid {
        domain: PrimerDomain::Velocity { increase: true },
        r_min: 0.25,
        r_max: 55.0,
        ratio_step: 1.21,
        angle_step: 1f64.to_radians(),
    };
    let table = PointTable::build(grid, FreeMolecular::SEED000).unwrap();
    let mut rng = Rng::new(31);
    let (rms, loss, len) = rms_error(&table, &mut rng, &|_, v| *v);
    eprintln!(
        "POINT (velocity, {len} entries, {} kB): RMS angle {:.4}°, worst relative loss {loss:.2e}",
        table.bytes() / 1024,
        rms.to_degrees()
    );
    assert!(rms.to_degrees() < 1.5 && loss < 1e-2, "{rms} {loss}");
}

#[test]
fn analytic_point_cross_flow_table_against_exact() {
    // Inclination-type primers (λ̂ ⊥ v̂) on R ∈ [1/100, 30], coarser angles (5°) for speed.
    let grid = PointGrid {
        domain: PrimerDomain::CrossFlow,
        r_min: 0.01,
        r_max: 30.0,
        ratio_step: 1.21,
        angle_step: 5f64.to_radians(),
    };
    let table = PointTable::build(grid, FreeMolecular::SEED000).unwrap();
    let mut rng = Rng::new(32);
    let perp = |rng: &mut Rng, v: &[f64; 3]| {
        let u = rng.unit();
        let c = cross(v, &u);
        let n = norm(&c);
        [c[0] / n, c[1] / n, c[2] / n]
    };
    let (rms, loss, len) = rms_error(&table, &mut rng, &perp);
    eprintln!(
        "POINT (cross-flow 5°, {len} entries, multi-optimum entries {}): RMS angle {:.4}°, worst relative loss {loss:.2e}",
        table.multi_optimum_entries,
        rms.to_degrees()
    );
    assert!(rms.to_degrees() < 5.0 && loss < 2e-2, "{rms} {loss}");
    // Outside the domain: a primer along the flow is rejected.
    let v = [1.0, 0.0, 0.0];
    assert!(table.lookup(&[0.0, 1.0, 0.0], &v, &v, 1.0).is_err());
    assert!(table
        .lookup(&[0.0, 1.0, 0.0], &v, &[0.0, 0.0, 1.0], 100.0)
        .is_err());
    let _ = (PI, dot(&v, &v));
}

#[test]
fn analytic_point_grid_validation_names_fields() {
    let mut g = PointGrid {
        domain: PrimerDomain::General,
        r_min: 0.25,
        r_max: 55.0,
        ratio_step: 1.0,
        angle_step: 0.1,
    };
    let e = PointTable::build(g, FreeMolecular::SEED000).unwrap_err();
    assert!(e.to_string().starts_with("point.ratio_step"), "{e}");
    g.ratio_step = 1.21;
    g.r_max = 0.1;
    let e = PointTable::build(g, FreeMolecular::SEED000).unwrap_err();
    assert!(e.to_string().starts_with("point.r_max"), "{e}");
}
