use smartdust::constants::*;
use smartdust::mission::{resolve, ResolveOptions, Revolution};
use smartdust::model::Dynamics;
use smartdust::propagate::Scaled;
use smartdust::units::Units;
fn main() {
    let a0 = 17.0 * R_EARTH_KM;
    let e0 = 12.0 / 34.0;
    let units = Units::new(a0, MU_EARTH_KM3_S2);
    let scaled = Scaled { dynamics: Dynamics::Exact, e0, om: units.rate_from_rad_s(OMEGA_SUN_RAD_S), units, day_s: 86400.0 };
    let lam = [ -0.2, 0.5, -1.0, 0.3];
    // design first
    let mut rev = Revolution { scaled, n: 1.8, a_pmin: units.accel_from_mm_s2(0.0794), nu0: 0.0, x0: [1.0, e0, 0.0, 0.0], target: [1.0, e0, 0.0] };
    // get lambda from the design solve via library
    let d = {
        let txt = std::fs::read_to_string("cases/spsd1_exact.toml").unwrap();
        let c = smartdust::case::Case::from_toml_str(&txt, "x").unwrap();
        smartdust::shoot::solve(&c).unwrap()
    };
    let _ = lam;
    let l0 = d.lambda0;
    let args: Vec<f64> = std::env::args().skip(1).map(|s| s.parse().unwrap()).collect();
    let (da, de, dw, nu0) = (args[0], args[1], args[2], args[3]);
    rev.x0 = [1.0 + da / a0, e0 + de, dw.to_radians(), 0.0];
    rev.nu0 = nu0.to_radians();
    let r = resolve(&rev, l0, &ResolveOptions::default()).unwrap();
    println!("da {da} de {de} dw {dw}: conv {} res {:.2e} it {} on {:.4} sw {:?} lam {:?}", r.converged, r.residual_norm, r.iterations, r.law.on_fraction(rev.nu0), r.law.switches_rad.iter().map(|x| x.to_degrees()).collect::<Vec<_>>(), r.lambda0);
}
