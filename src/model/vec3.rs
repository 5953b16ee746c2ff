//! Three-vectors as `[f64; 3]`: the few operations the 3D state forms and force terms need.
//!
//! Plain arrays keep the right-hand sides allocation-free and the frames in the names
//! (`r_eme2000_km`), not in a type.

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

#[inline]
pub fn add(a: &V3, b: &V3) -> V3 {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

#[inline]
pub fn sub(a: &V3, b: &V3) -> V3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

/// `a + s·b`.
#[inline]
pub fn axpy(a: &V3, s: f64, b: &V3) -> V3 {
    [a[0] + s * b[0], a[1] + s * b[1], a[2] + s * b[2]]
}

/// `a/|a|`; the zero vector stays zero.
#[inline]
pub fn unit(a: &V3) -> V3 {
    let n = norm(a);
    if n > 0.0 {
        scale(1.0 / n, a)
    } else {
        *a
    }
}

/// The RTN (LVLH) basis `{r̂, t̂ = ŵ × r̂, ŵ = ĥ}` of a state `(r, v)`.
#[inline]
pub fn rtn(r: &V3, v: &V3) -> [V3; 3] {
    let rh = unit(r);
    let wh = unit(&cross(r, v));
    let th = cross(&wh, &rh);
    [rh, th, wh]
}

/// Components of `a` along each vector of `basis`.
#[inline]
pub fn components(basis: &[V3; 3], a: &V3) -> V3 {
    [dot(&basis[0], a), dot(&basis[1], a), dot(&basis[2], a)]
}

/// `Σ c_i basis_i`.
#[inline]
pub fn combine(basis: &[V3; 3], c: &V3) -> V3 {
    let mut out = [0.0; 3];
    for (b, ci) in basis.iter().zip(c) {
        for k in 0..3 {
            out[k] += ci * b[k];
        }
    }
    out
}

/// Rotation about the x axis by `angle` (rad), active: `R_x(angle)·a`.
#[inline]
pub fn rot_x(angle: f64, a: &V3) -> V3 {
    let (s, c) = angle.sin_cos();
    [a[0], c * a[1] - s * a[2], s * a[1] + c * a[2]]
}

/// Rotation about the z axis by `angle` (rad), active: `R_z(angle)·a`.
#[inline]
pub fn rot_z(angle: f64, a: &V3) -> V3 {
    let (s, c) = angle.sin_cos();
    [c * a[0] - s * a[1], s * a[0] + c * a[1], a[2]]
}
