//! 003's AⁿD weights on hand-computed states, the piecewise alternation and SEP.

use std::f64::consts::FRAC_PI_2;

use smartdust::steering::blending::{blend, BlendTerm, Piecewise, PiecewiseTolerances};
use smartdust::steering::cone::cone_angle_from_primer_angle;
use smartdust::steering::names::Element;
use smartdust::steering::sep::{mass_kg, Sep, SepDirection, G0_M_S2};

#[test]
fn analytic_and_weights_hand_computed() {
    // Sunlight along x. Term 1: primer ⊥ sunlight (α_λ = 90°, α* = atan(1/√2),
    // cos²α* = 2/3). Term 2: primer along the sunlight (α* = 0, cos² = 1).
    let s = [1.0, 0.0, 0.0];
    let a_srp = 1.0;
    let t1 = BlendTerm {
        gradient: [0.0, 2.0, 0.0],
        value: 0.0,
        target: 1.0,
        multiplier: 1.0,
    };
    let t2 = BlendTerm {
        gradient: [1.0, 0.0, 0.0],
        value: 0.0,
        target: 1.0,
        multiplier: 1.0,
    };
    let b = blend(&[t1, t2], &s, a_srp, &[0.0; 3]).unwrap();
    // Accessibility: (2/3)/1 and 1.
    assert!((b.accessibility[0] - 2.0 / 3.0).abs() < 1e-15 && b.accessibility[1] == 1.0);
    // Rates: term 1: λ·a = 2 · (2/3) sin α* = (4/3)(1/√3); t_end = 1/rate.
    let sin_a = (1.0f64 / 3.0).sqrt();
    let rate1 = 2.0 * (2.0 / 3.0) * sin_a;
    let rate2 = 1.0;
    assert!((b.time_to_target[0] - 1.0 / rate1).abs() < 1e-14);
    assert!((b.time_to_target[1] - 1.0 / rate2).abs() < 1e-14);
    // Deficit normalised by the largest (term 1's 1.299 > 1).
    assert!(b.deficit[0] == 1.0 && (b.deficit[1] - rate1).abs() < 1e-14);
    let w1 = 2.0 / 3.0 + 1.0;
    let w2 = 1.0 + rate1;
    assert!((b.weights[0] - w1).abs() < 1e-14 && (b.weights[1] - w2).abs() < 1e-14);
    let d = b.direction.unwrap();
    let n = (w1 * w1 + w2 * w2).sqrt();
    assert!((d[0] - w2 / n).abs() < 1e-14 && (d[1] - w1 / n).abs() < 1e-14);
    // Decreasing an element flips its direction; a met target gives zero deficit.
    let t3 = BlendTerm { target: -1.0, ..t1 };
    let b = blend(&[t3], &s, a_srp, &[0.0; 3]).unwrap();
    assert!((b.direction.unwrap()[1] + 1.0).abs() < 1e-15);
    let met = BlendTerm { target: 0.0, ..t1 };
    let b = blend(&[met, t2], &s, a_srp, &[0.0; 3]).unwrap();
    assert_eq!(b.deficit[0], 0.0);
    let b = blend(&[met], &s, a_srp, &[0.0; 3]).unwrap();
    assert_eq!(b.direction, None);
    // 003 eq 30 with the cos α̃ restored: 35.26° at α̃ = 90°, not the printed −2.46°.
    assert!((cone_angle_from_primer_angle(FRAC_PI_2).to_degrees() - 35.26).abs() < 0.01);
}

#[test]
fn analytic_piecewise_alternation() {
    let tol = PiecewiseTolerances::SEED003;
    let mut p = Piecewise::new(tol, 42164.0, 0.0, 42000.0, 0.01).unwrap();
    assert_eq!(p.update(42100.0, 0.01), Some(Element::SemiMajorAxis));
    assert_eq!(p.update(42163.95, 0.01), Some(Element::Eccentricity));
    // a drifts 2 km off while e is reduced: back to a once e is within its inner tolerance.
    assert_eq!(p.update(42162.0, 1e-3), Some(Element::Eccentricity));
    assert_eq!(p.update(42162.0, 5e-6), Some(Element::SemiMajorAxis));
    assert_eq!(p.update(42164.05, 5e-5), None);
    assert_eq!(p.switches, 3);
    // Targets met at the start: nothing to do.
    let p = Piecewise::new(tol, 42164.0, 0.0, 42164.5, 5e-5).unwrap();
    assert_eq!(p.phase, None);
    let bad = PiecewiseTolerances {
        inner_a_km: -0.1,
        ..tol
    };
    let e = Piecewise::new(bad, 1.0, 0.0, 1.0, 0.0).unwrap_err();
    assert!(
        e.to_string().starts_with("control.inner_a_km = -0.1"),
        "{e}"
    );
    let bad = PiecewiseTolerances {
        outer_e: 1e-6,
        ..tol
    };
    assert!(bad
        .validate()
        .unwrap_err()
        .to_string()
        .starts_with("control.outer_e"));
}

#[test]
fn analytic_sep_thrust_and_mass_flow() {
    let sep = Sep::new(2.5, Some(3000.0), SepDirection::Primer).unwrap();
    // ṁ = −T/(I_sp g0); one year at 2.5 mN, I_sp 3000 s: 2.68 kg.
    assert!((sep.mass_flow_kg_s() + 2.5e-3 / (3000.0 * G0_M_S2)).abs() < 1e-20);
    let a = sep
        .acceleration_km_s2(500.0, &[0.0, 3.0, 0.0], &[1.0, 0.0, 0.0])
        .unwrap();
    assert!((a[1] - 2.5e-3 / 500.0 * 1e-3).abs() < 1e-22 && a[0] == 0.0);
    let n = Sep::new(2.5, Some(3000.0), SepDirection::SailNormal).unwrap();
    let a = n
        .acceleration_km_s2(500.0, &[0.0, 3.0, 0.0], &[1.0, 0.0, 0.0])
        .unwrap();
    assert!(a[1] == 0.0 && a[0] > 0.0);
    let e = Sep::new(0.5, None, SepDirection::Primer).unwrap_err();
    assert!(e.to_string().starts_with("sep.isp_s"), "{e}");
    assert!(Sep::new(0.0, None, SepDirection::Primer).is_ok());
    assert!(Sep::new(-1.0, Some(3000.0), SepDirection::Primer).is_err());
    assert_eq!(mass_kg(500.0, 100.0, true, 1.0), 599.0);
    assert_eq!(mass_kg(500.0, 100.0, false, 1.0), 499.0);
}

#[test]
fn analytic_signed_deficit_reading_hand_computed() {
    use smartdust::steering::blending::{blend_read, DeficitReading};
    // As above: sunlight along x, term 1's primer ⊥ sunlight (cos²α* = 2/3, rate
    // 2·(2/3)·sin α* = 0.7698), term 2's along it (rate 1). Term 1 is to be lowered by 1.
    let s = [1.0, 0.0, 0.0];
    let t1 = BlendTerm {
        gradient: [0.0, 2.0, 0.0],
        value: 0.0,
        target: -1.0,
        multiplier: 1.0,
    };
    let t2 = BlendTerm {
        gradient: [1.0, 0.0, 0.0],
        value: 0.0,
        target: 1.0,
        multiplier: 1.0,
    };
    let rate1 = 2.0 * (2.0 / 3.0) * (1.0f64 / 3.0).sqrt();
    let signed = DeficitReading::Signed;
    let b = blend_read(&[t1, t2], &s, 1.0, 0.0, &[0.0; 3], signed).unwrap();
    // t_end keeps its sign (−1/rate1 under term 1's raising normal), normalised by the
    // largest |t_end|: S_def = −1 and 1/1.299 = rate1.
    assert!((b.time_to_target[0] + 1.0 / rate1).abs() < 1e-14);
    assert!((b.deficit[0] + 1.0).abs() < 1e-15 && (b.deficit[1] - rate1).abs() < 1e-14);
    let (w1, w2) = (2.0 / 3.0 - 1.0, 1.0 + rate1);
    assert!((b.weights[0] - w1).abs() < 1e-14 && (b.weights[1] - w2).abs() < 1e-14);
    // The negative weight lowers term 1 along its raising primer: direction ∝ (w2, w1).
    let d = b.direction.unwrap();
    let n = (w1 * w1 + w2 * w2).sqrt();
    assert!((d[0] - w2 / n).abs() < 1e-14 && (d[1] - w1 / n).abs() < 1e-14);
    // A small gap below: |S_def| < S_acc, so the literal reading still raises term 1,
    // where the towards-target reading lowers it.
    let near = BlendTerm { target: -0.1, ..t1 };
    let b = blend_read(&[near, t2], &s, 1.0, 0.0, &[0.0; 3], signed).unwrap();
    assert!((b.deficit[0] + 0.1 / rate1).abs() < 1e-14);
    assert!(b.weights[0] > 0.0 && b.direction.unwrap()[1] > 0.0);
    let b = blend(&[near, t2], &s, 1.0, &[0.0; 3]).unwrap();
    assert!(b.direction.unwrap()[1] < 0.0);
    // No gradient (no rate at all) with a gap below: t_end = −∞, S_def = −1, the finite
    // one 0 (the towards-target reading: +1, maximally deficient).
    let stuck = BlendTerm {
        gradient: [0.0, 0.0, 0.0],
        value: 0.0,
        target: -1.0,
        multiplier: 1.0,
    };
    let b = blend_read(&[stuck, t2], &s, 1.0, 0.0, &[0.0; 3], signed).unwrap();
    assert_eq!(b.deficit, vec![-1.0, 0.0]);
    let b = blend(&[stuck, t2], &s, 1.0, &[0.0; 3]).unwrap();
    assert_eq!(b.deficit, vec![1.0, 0.0]);
    // Every target met: no direction.
    let met = BlendTerm { target: 0.0, ..t1 };
    let b = blend_read(&[met], &s, 1.0, 0.0, &[0.0; 3], signed).unwrap();
    assert_eq!(b.direction, None);
}
