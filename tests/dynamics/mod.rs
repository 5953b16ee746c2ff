//! Which ν-form is physical: both against an independent Cartesian propagation.

use smartdust::case::Case;
use smartdust::model::Dynamics;
use smartdust::ode::{Adams, Options};
use smartdust::propagate::{fly, fly_cartesian, Scaled, SwitchingLaw};
use smartdust::thrust::Spsd;

#[test]
fn analytic_exact_nu_form_matches_cartesian_paper_form_does_not() {
    let case = Case::from_path(std::path::Path::new("cases/spsd1.toml")).unwrap();
    let law = SwitchingLaw::from_degrees(0, &[119.6, 151.6, 208.4, 240.4]).unwrap();
    let mut scaled = Scaled::from_case(&case);
    let spsd = Spsd {
        n: 1.8,
        a_pmin: scaled.units.accel_from_mm_s2(0.0794),
    };
    let opts = Options::with_tol(1e-12);
    let cart = fly_cartesian(&mut Adams::new(opts.clone()).unwrap(), &scaled, spsd, &law).unwrap();
    scaled.dynamics = Dynamics::Exact;
    let ex = fly(&mut Adams::new(opts.clone()).unwrap(), &scaled, spsd, &law).unwrap();
    scaled.dynamics = Dynamics::Paper;
    let pa = fly(&mut Adams::new(opts).unwrap(), &scaled, spsd, &law).unwrap();
    for k in 0..4 {
        let d = (ex.x_f[k] - cart.x_f[k]).abs();
        assert!(d < 1e-8, "exact − cartesian, component {k}: {d:e}");
    }
    // The paper's first-order form is off by hundredths of a degree in ω.
    let dw = (pa.x_f[2] - cart.x_f[2]).to_degrees().abs();
    assert!(dw > 0.01, "paper − cartesian ω: {dw} deg");
}
