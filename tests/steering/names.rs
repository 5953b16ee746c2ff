//! `[control]` names and tolerances: typed errors naming the field.

use smartdust::error::CaseError;
use smartdust::steering::names::{
    check_tolerance, Attitude, DragRegime, Element, FullMethod, PrimerChoice,
};

#[test]
fn analytic_control_names_parse() {
    for name in [
        "sun_pointing",
        "fixed",
        "locally_optimal",
        "drag_aware",
        "blended",
        "piecewise",
    ] {
        assert_eq!(name.parse::<Attitude>().unwrap().name(), name);
    }
    let p: PrimerChoice = "-rp".parse().unwrap();
    assert_eq!(p.element, Element::PerigeeRadius);
    assert!(p.decrease);
    assert_eq!(p.to_string(), "-rp");
    let p: PrimerChoice = "i".parse().unwrap();
    assert!(!p.decrease && p.element == Element::Inclination);
    assert_eq!("full".parse::<DragRegime>().unwrap(), DragRegime::Full);
    assert_eq!("point".parse::<FullMethod>().unwrap(), FullMethod::Point);
}

#[test]
fn analytic_unknown_names_are_errors_naming_the_field() {
    let cases: [(&str, CaseError); 5] = [
        (
            "control.attitude",
            "optimal".parse::<Attitude>().unwrap_err(),
        ),
        ("control.primer", "--a".parse::<PrimerChoice>().unwrap_err()),
        (
            "control.primer",
            "raan".parse::<PrimerChoice>().unwrap_err(),
        ),
        (
            "control.drag_regime",
            "SRP".parse::<DragRegime>().unwrap_err(),
        ),
        ("control.optimum", "grid".parse::<FullMethod>().unwrap_err()),
    ];
    for (field, err) in cases {
        let msg = err.to_string();
        assert!(msg.starts_with(field), "{msg}");
        assert!(msg.contains("expected one of"), "{msg}");
        assert!(!msg.contains('\n'));
    }
}

#[test]
fn analytic_negative_tolerance_is_error_naming_the_field() {
    let err = check_tolerance("control.tol_a_km", -1.0, false).unwrap_err();
    assert!(
        err.to_string().starts_with("control.tol_a_km = -1"),
        "{err}"
    );
    assert!(check_tolerance("x", 0.0, false).is_err());
    assert!(check_tolerance("x", f64::NAN, true).is_err());
    assert_eq!(check_tolerance("x", 0.0, true), Ok(0.0));
}
