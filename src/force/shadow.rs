//! Earth (and Moon) shadow models and the signed functions whose roots are eclipse entries
//! and exits.
//!
//! Each model gives one or two smooth signed functions `g_i(r, r⊙, r☾)`, negative inside a
//! shadow region, used as integrator events (Orekit's `EclipseDetector` works the same
//! way, on apparent angles). The shadow factor `ν_s` a run applies is *latched*: it is
//! set from which side of each root the trajectory is on, changed only at located events
//! followed by a restart, so no step integrates across a discontinuity.
//!
//! | model | functions | `ν_s` |
//! | --- | --- | --- |
//! | `conical` | `c − (a + b)` (penumbra), `c − (b − a)` (umbra) | visible disk fraction |
//! | `conical_penumbra_as_umbra` | `c − (a + b)` | 0 in any shadow (000, 001) |
//! | `cylindrical` | distance from the shadow axis − R⊕ behind the Earth | 0 or 1 |
//! | `segment` | distance of Earth, Moon from the sail–Sun segment − radius (003) | 0 or 1 |
//!
//! `a = asin(R⊙/|r⊙ − r|)` and `b = asin(R⊕/|r|)` are the apparent radii of Sun and Earth
//! seen from the spacecraft and `c` the angle between their centres (Montenbruck & Gill,
//! *Satellite Orbits*, §3.4.2); the umbra condition `c < b − a` and the penumbra condition
//! `c < a + b` place the spacecraft inside the tangent cones of the two spheres. 001's
//! printed test (eqs 33–35) picks the sunward cone; the shadow is on the anti-Sun side, as
//! here.

use crate::model::vec3::{cross, dot, norm, sub, V3};

/// Which shadow model a run uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ShadowModel {
    None,
    Conical,
    ConicalPenumbraAsUmbra,
    Cylindrical,
    Segment,
}

impl ShadowModel {
    pub fn name(self) -> &'static str {
        match self {
            ShadowModel::None => "none",
            ShadowModel::Conical => "conical",
            ShadowModel::ConicalPenumbraAsUmbra => "conical_penumbra_as_umbra",
            ShadowModel::Cylindrical => "cylindrical",
            ShadowModel::Segment => "segment",
        }
    }
    /// Number of event functions.
    pub fn n_functions(self) -> usize {
        match self {
            ShadowModel::None => 0,
            ShadowModel::Conical | ShadowModel::Segment => 2,
            ShadowModel::ConicalPenumbraAsUmbra | ShadowModel::Cylindrical => 1,
        }
    }
}

/// Radii of the bodies involved, km.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Radii {
    pub earth_km: f64,
    pub sun_km: f64,
    pub moon_km: f64,
}

/// Apparent radii `a` (Sun), `b` (Earth) and separation `c`, rad, seen from `r`.
#[inline]
pub fn apparent_angles(r: &V3, sun: &V3, radii: &Radii) -> (f64, f64, f64) {
    let to_sun = sub(sun, r);
    let ds = norm(&to_sun);
    let dr = norm(r);
    let a = (radii.sun_km / ds).min(1.0).asin();
    let b = (radii.earth_km / dr).min(1.0).asin();
    // Angle between −r (towards the Earth) and r⊙ − r, by atan2 for accuracy near 0.
    let m = [-r[0], -r[1], -r[2]];
    let c = norm(&cross(&m, &to_sun)).atan2(dot(&m, &to_sun));
    (a, b, c)
}

/// Visible fraction of the solar disk (Montenbruck & Gill eq 3.87 ff.) for apparent radii
/// `a` (Sun), `b` (occulting body), separation `c`.
#[inline]
pub fn visible_fraction(a: f64, b: f64, c: f64) -> f64 {
    if c >= a + b {
        return 1.0;
    }
    if c <= b - a {
        return 0.0;
    }
    if c <= a - b {
        // Annular: the occulting disk inside the solar disk.
        return 1.0 - (b * b) / (a * a);
    }
    let x = (c * c + a * a - b * b) / (2.0 * c);
    let y = (a * a - x * x).max(0.0).sqrt();
    let area = a * a * (x / a).clamp(-1.0, 1.0).acos()
        + b * b * ((c - x) / b).clamp(-1.0, 1.0).acos()
        - c * y;
    (1.0 - area / (std::f64::consts::PI * a * a)).clamp(0.0, 1.0)
}

/// Distance (km) from point `p` to the segment `[s0, s1]`.
#[inline]
pub fn point_segment_distance(p: &V3, s0: &V3, s1: &V3) -> f64 {
    let d = sub(s1, s0);
    let w = sub(p, s0);
    let t = (dot(&w, &d) / dot(&d, &d)).clamp(0.0, 1.0);
    let q = [s0[0] + t * d[0], s0[1] + t * d[1], s0[2] + t * d[2]];
    norm(&sub(p, &q))
}

/// Value of event function `i` of `model` at spacecraft `r` (km) with Sun `sun` and Moon
/// `moon` (geocentric, km). Negative inside the corresponding shadow region.
#[inline]
pub fn function(model: ShadowModel, i: usize, r: &V3, sun: &V3, moon: &V3, radii: &Radii) -> f64 {
    match model {
        ShadowModel::None => 1.0,
        ShadowModel::Conical | ShadowModel::ConicalPenumbraAsUmbra => {
            let (a, b, c) = apparent_angles(r, sun, radii);
            if i == 0 {
                c - (a + b)
            } else {
                c - (b - a)
            }
        }
        ShadowModel::Cylindrical => {
            let un = norm(sun);
            let u = [sun[0] / un, sun[1] / un, sun[2] / un];
            let along = dot(r, &u);
            if along >= 0.0 {
                norm(r) - radii.earth_km
            } else {
                norm(&cross(r, &u)) - radii.earth_km
            }
        }
        ShadowModel::Segment => {
            if i == 0 {
                point_segment_distance(&[0.0; 3], r, sun) - radii.earth_km
            } else {
                point_segment_distance(moon, r, sun) - radii.moon_km
            }
        }
    }
}

/// Shadow factor `ν_s` of `model` given which regions the trajectory is latched inside
/// (`inside[i]`: the run is on the negative side of function `i`).
#[inline]
pub fn factor(model: ShadowModel, inside: &[bool; 2], r: &V3, sun: &V3, radii: &Radii) -> f64 {
    match model {
        ShadowModel::None => 1.0,
        ShadowModel::Conical => {
            if !inside[0] {
                1.0
            } else if inside[1] {
                0.0
            } else {
                let (a, b, c) = apparent_angles(r, sun, radii);
                visible_fraction(a, b, c)
            }
        }
        ShadowModel::ConicalPenumbraAsUmbra | ShadowModel::Cylindrical => {
            if inside[0] {
                0.0
            } else {
                1.0
            }
        }
        ShadowModel::Segment => {
            if inside[0] || inside[1] {
                0.0
            } else {
                1.0
            }
        }
    }
}

/// Whether latched flags mean "in eclipse" (any part of the Sun hidden, or the indicator
/// of the model off).
#[inline]
pub fn eclipsed(model: ShadowModel, inside: &[bool; 2]) -> bool {
    match model {
        ShadowModel::None => false,
        ShadowModel::Conical | ShadowModel::ConicalPenumbraAsUmbra | ShadowModel::Cylindrical => {
            inside[0]
        }
        ShadowModel::Segment => inside[0] || inside[1],
    }
}
