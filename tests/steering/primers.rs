//! Primers against central differences of the element rates: `λ·a = dk/dt`.

use smartdust::steering::names::{Element, PrimerChoice};
use smartdust::steering::primers::{elements, gradient, primer};
use smartdust::steering::SteeringError;

use super::{dot, Rng};

const MU: f64 = 398600.4415;

/// A random bound state from elements (test-only conversion, independent of the crate).
fn state(rng: &mut Rng) -> ([f64; 3], [f64; 3]) {
    let a = rng.range(6800.0, 45000.0);
    let e = rng.range(0.001, 0.7);
    let i = rng.range(0.05, 3.0);
    let raan = rng.range(0.0, std::f64::consts::TAU);
    let argp = rng.range(0.0, std::f64::consts::TAU);
    let nu = rng.range(0.0, std::f64::consts::TAU);
    let p = a * (1.0 - e * e);
    let r = p / (1.0 + e * nu.cos());
    let (rp, vp) = (
        [r * nu.cos(), r * nu.sin(), 0.0],
        [
            -(MU / p).sqrt() * nu.sin(),
            (MU / p).sqrt() * (e + nu.cos()),
            0.0,
        ],
    );
    let rot = |x: [f64; 3]| {
        let (co, so) = (raan.cos(), raan.sin());
        let (cw, sw) = (argp.cos(), argp.sin());
        let (ci, si) = (i.cos(), i.sin());
        let m = [
            [co * cw - so * sw * ci, -co * sw - so * cw * ci, so * si],
            [so * cw + co * sw * ci, -so * sw + co * cw * ci, -co * si],
            [sw * si, cw * si, ci],
        ];
        [
            m[0][0] * x[0] + m[0][1] * x[1] + m[0][2] * x[2],
            m[1][0] * x[0] + m[1][1] * x[1] + m[1][2] * x[2],
            m[2][0] * x[0] + m[2][1] * x[1] + m[2][2] * x[2],
        ]
    };
    (rot(rp), rot(vp))
}

fn element_value(el: Element, r: &[f64; 3], v: &[f64; 3]) -> f64 {
    let (e, _) = elements(r, v, MU).unwrap();
    match el {
        Element::SemiMajorAxis => e.a,
        Element::Eccentricity => e.e,
        Element::Inclination => e.i_rad,
        Element::PerigeeRadius => e.rp,
    }
}

#[test]
fn fd_primers_equal_element_rates() {
    // An acceleration only changes v instantaneously: dk/dt = ∂k/∂v · a, checked by a
    // fourth-order central difference in v along a.
    let mut rng = Rng::new(2024);
    let mut worst = 0.0f64;
    for _ in 0..500 {
        let (r, v) = state(&mut rng);
        let a_dir = rng.unit();
        for el in [
            Element::SemiMajorAxis,
            Element::Eccentricity,
            Element::Inclination,
            Element::PerigeeRadius,
        ] {
            let g = gradient(el, &r, &v, MU).unwrap();
            let h = 1e-4; // km/s
            let at = |s: f64| {
                let vs = [
                    v[0] + s * a_dir[0],
                    v[1] + s * a_dir[1],
                    v[2] + s * a_dir[2],
                ];
                element_value(el, &r, &vs)
            };
            let fd = (at(-2.0 * h) - 8.0 * at(-h) + 8.0 * at(h) - at(2.0 * h)) / (12.0 * h);
            let scale = dot(&g, &g).sqrt();
            let err = (dot(&g, &a_dir) - fd).abs() / scale;
            worst = worst.max(err);
            assert!(err < 1e-7, "{el:?}: {} vs {fd}", dot(&g, &a_dir));
        }
    }
    eprintln!("primers vs central differences: worst relative error {worst:.2e}");
}

#[test]
fn analytic_primer_signs_and_degenerate_orbits() {
    let (r, v) = ([7000.0, 0.0, 0.0], [0.0, 7.0, 2.0]);
    let up: PrimerChoice = "e".parse().unwrap();
    let down: PrimerChoice = "-e".parse().unwrap();
    let lu = primer(&up, &r, &v, MU).unwrap();
    let ld = primer(&down, &r, &v, MU).unwrap();
    for k in 0..3 {
        assert_eq!(lu[k], -ld[k]);
    }
    // λ_a is along v̂ (exact for any e).
    let la = gradient(Element::SemiMajorAxis, &r, &v, MU).unwrap();
    assert!((la[2] / la[1] - 2.0 / 7.0).abs() < 1e-15 && la[0] == 0.0);
    // Circular: no e primer; equatorial: no i primer.
    let vc = (MU / 7000.0f64).sqrt();
    assert!(matches!(
        gradient(Element::Eccentricity, &r, &[0.0, vc, 0.0], MU),
        Err(SteeringError::Degenerate { .. })
    ));
    assert!(matches!(
        gradient(Element::Inclination, &r, &[0.0, 7.0, 0.0], MU),
        Err(SteeringError::Degenerate { .. })
    ));
    assert!(elements(&r, &[0.0, 20.0, 0.0], MU).is_err());
}
