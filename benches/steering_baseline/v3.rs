#![allow(dead_code)]
//! The few three-vector operations the steering laws need, on `[f64; 3]` (the form the
//! Earth-orbit force terms use), kept private to the crate.

pub type V3 = [f64; 3];

#[inline]
pub fn dot(a: &V3, b: &V3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

#[inline]
pub fn cross(a: &V3, b: &V3) -> V3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

#[inline]
pub fn norm(a: &V3) -> f64 {
    dot(a, a).sqrt()
}

#[inline]
pub fn scale(s: f64, a: &V3) -> V3 {
    [s * a[0], s * a[1], s * a[2]]
}

/// `a + s·b`.
#[inline]
pub fn axpy(a: &V3, s: f64, b: &V3) -> V3 {
    [a[0] + s * b[0], a[1] + s * b[1], a[2] + s * b[2]]
}

/// `a/|a|`, or `None` for a zero or non-finite vector.
#[inline]
pub fn unit(a: &V3) -> Option<V3> {
    let n = norm(a);
    (n > 0.0 && n.is_finite()).then(|| scale(1.0 / n, a))
}

/// The part of `a` perpendicular to the unit vector `u`.
#[inline]
pub fn reject(a: &V3, u: &V3) -> V3 {
    axpy(a, -dot(a, u), u)
}

/// A unit vector perpendicular to the unit vector `u`, built from the coordinate axis
/// least aligned with it (deterministic; used where any perpendicular is as good).
pub fn any_perpendicular(u: &V3) -> V3 {
    let k = (0..3)
        .min_by(|&i, &j| u[i].abs().total_cmp(&u[j].abs()))
        .unwrap_or(0);
    let mut e = [0.0; 3];
    e[k] = 1.0;
    let p = reject(&e, u);
    scale(1.0 / norm(&p), &p)
}

/// Angle in `[0, π]` between two unit vectors, accurate near 0 and π (atan2 form).
#[inline]
pub fn angle(a: &V3, b: &V3) -> f64 {
    norm(&cross(a, b)).atan2(dot(a, b))
}
