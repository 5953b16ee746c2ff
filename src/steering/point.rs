//! Seed 000's POINT method (§3.3.2–3.3.3): a table of full-dynamics optima computed before
//! the run, interpolated in the run by normalised inverse-distance weights (eqs 29–31),
//! with single-linkage clustering of the neighbours' normals so that distinct local optima
//! are interpolated separately and the best is kept.
//!
//! # Table
//! Each entry solves the problem in 000's optimisation frame `O_O` (`x̂ = D̂ = −v̂`,
//! `ẑ = D̂ × ŝ / |D̂ × ŝ|`): `ŝ = (cos η, sin η, 0)`, the primer `λ̂_O` from the domain's
//! angles, `a_SRP = R C_D(0)`, `q = 1` (only `R` matters, eq 27). Entries are solved by
//! [`super::full_optimum`] (exact), not the paper's grid search. Axes:
//! * `R`: geometric from `R_min` to `R_max` with ratio `ΔR` (the last step ends at `R_max`);
//!   normalised for the distances by `ln R`;
//! * `η ∈ [0, π]` with step `ΔΛ`;
//! * the primer, by [`PrimerDomain`]: `Velocity` (λ̂ = ±v̂, the semi-major-axis laws: no
//!   axis), `CrossFlow` (λ̂ ⊥ v̂, the inclination law: `β ∈ [0, π]` with
//!   `λ̂_O = (0, cos β, sin β)`), or `General` (`θ ∈ [0, 2π)` periodic, `φ ∈ [0, π/2]`,
//!   `λ̂_O = (cos φ cos θ, cos φ sin θ, sin φ)`); targets with `λ_O,z < 0` use the mirror
//!   image (000: the envelope is symmetric about the `(x̂_O, ŷ_O)` plane).
//!
//! Memory: 24 bytes per entry. With 000's steps (`ΔR = 1.21`, `ΔΛ = 1°`) on `R ∈ [1/4, 55]`
//! `Velocity` has 30 × 181 entries (130 kB), `CrossFlow` on `[1/100, 30]` 44 × 181 × 181
//! (35 MB); `General` at 1° would need 181 × 360 × 91 per `R` (143 MB each) and is meant
//! for coarse steps (5°: 37 × 72 × 19 per `R`).

use rayon::prelude::*;

use crate::error::CaseError;
use crate::force::plate::FreeMolecular;

use super::full_optimum::FullProblem;
use super::v3::{any_perpendicular, cross, dot, norm, scale, unit, V3};
use super::SteeringError;

/// 000's cluster threshold: chord `2 sin(π/60)`, 6° between normals of different clusters.
pub const CLUSTER_CHORD: f64 = 0.104_671_912_485_891_3;

/// Which primers a table covers.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PrimerDomain {
    /// `λ̂ = +v̂` (`increase = true`, raise `a`) or `−v̂`.
    Velocity { increase: bool },
    /// `λ̂ ⊥ v̂`.
    CrossFlow,
    /// Any primer.
    General,
}

/// Table resolution and range.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PointGrid {
    pub domain: PrimerDomain,
    pub r_min: f64,
    pub r_max: f64,
    /// Ratio of consecutive `R` values, `> 1`.
    pub ratio_step: f64,
    /// Angular step `ΔΛ` of `η` and the primer angles, radians.
    pub angle_step: f64,
}

impl PointGrid {
    /// # Errors
    /// [`CaseError::OutOfBounds`] naming `point.r_min`, `point.r_max`, `point.ratio_step`
    /// or `point.angle_step_deg`.
    pub fn validate(&self) -> Result<(), CaseError> {
        if !(self.r_min.is_finite() && self.r_min > 0.0) {
            return Err(CaseError::bounds("point.r_min", self.r_min, "> 0"));
        }
        if !(self.r_max.is_finite() && self.r_max > self.r_min) {
            return Err(CaseError::bounds(
                "point.r_max",
                self.r_max,
                "> point.r_min",
            ));
        }
        if !(self.ratio_step.is_finite() && self.ratio_step > 1.0) {
            return Err(CaseError::bounds(
                "point.ratio_step",
                self.ratio_step,
                "> 1",
            ));
        }
        let deg = self.angle_step.to_degrees();
        if !(0.05..=30.0).contains(&deg) {
            return Err(CaseError::bounds(
                "point.angle_step_deg",
                deg,
                "in [0.05, 30]",
            ));
        }
        Ok(())
    }
}

/// One grid axis: sorted values and their normalised coordinates in `[0, 1]`.
#[derive(Debug, Clone)]
struct Axis {
    values: Vec<f64>,
    norm: Vec<f64>,
    periodic: bool,
}

impl Axis {
    fn uniform(lo: f64, hi: f64, step: f64, periodic: bool) -> Axis {
        let n = ((hi - lo) / step - 1e-9).ceil().max(1.0) as usize;
        let count = if periodic { n } else { n + 1 };
        let values: Vec<f64> = (0..count)
            .map(|k| lo + (hi - lo) * k as f64 / n as f64)
            .collect();
        let norm = values.iter().map(|v| (v - lo) / (hi - lo)).collect();
        Axis {
            values,
            norm,
            periodic,
        }
    }
    fn ratio(lo: f64, hi: f64, step: f64) -> Axis {
        let n = ((hi / lo).ln() / step.ln() - 1e-9).ceil().max(1.0) as usize;
        let values: Vec<f64> = (0..=n)
            .map(|k| (lo.ln() + (hi / lo).ln() * k as f64 / n as f64).exp())
            .collect();
        let norm = (0..=n).map(|k| k as f64 / n as f64).collect();
        Axis {
            values,
            norm,
            periodic: false,
        }
    }
    /// Two bracketing indices and the target's normalised coordinate (and the neighbours'
    /// coordinates, unwrapped across a periodic seam).
    fn bracket(&self, t: f64) -> [(usize, f64); 2] {
        let n = self.values.len();
        if self.periodic {
            let lo = self.values[0];
            let span = self.values[1] - lo;
            let period = span * n as f64;
            let u = (t - lo).rem_euclid(period) / span;
            let i = (u.floor() as usize).min(n - 1);
            let j = (i + 1) % n;
            // The upper neighbour's coordinate is unwrapped (1.0 past the seam).
            [(i, i as f64 / n as f64), (j, (i + 1) as f64 / n as f64)]
        } else {
            let i = match self.values.partition_point(|v| *v <= t) {
                0 => 0,
                k => (k - 1).min(n - 2),
            };
            [(i, self.norm[i]), (i + 1, self.norm[i + 1])]
        }
    }
    fn coord(&self, t: f64) -> f64 {
        let lo = self.values[0];
        if self.periodic {
            let n = self.values.len() as f64;
            let span = self.values[1] - lo;
            (t - lo).rem_euclid(span * n) / (span * n)
        } else {
            let hi = self.values[self.values.len() - 1];
            (t - lo) / (hi - lo)
        }
    }
}

/// The pre-computed table.
#[derive(Debug, Clone)]
pub struct PointTable {
    grid: PointGrid,
    coeffs: FreeMolecular,
    axes: Vec<Axis>,
    /// `ln R` axis is `axes[0]`; optimal `n̂_O` per entry, row-major over `axes`.
    normals: Vec<V3>,
    /// Entries whose exact solve reported more than one local maximum.
    pub multi_optimum_entries: usize,
}

/// A POINT lookup.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PointNormal {
    pub n_hat: V3,
    /// Clusters among the neighbours (1 when all agree within 6°).
    pub clusters: usize,
}

impl PointTable {
    /// Build the table (parallel over entries).
    ///
    /// # Errors
    /// [`CaseError`] from [`PointGrid::validate`].
    pub fn build(grid: PointGrid, coeffs: FreeMolecular) -> Result<PointTable, CaseError> {
        grid.validate()?;
        let d = grid.angle_step;
        let mut axes = vec![
            Axis::ratio(grid.r_min, grid.r_max, grid.ratio_step),
            Axis::uniform(0.0, std::f64::consts::PI, d, false),
        ];
        match grid.domain {
            PrimerDomain::Velocity { .. } => {}
            PrimerDomain::CrossFlow => {
                axes.push(Axis::uniform(0.0, std::f64::consts::PI, d, false));
            }
            PrimerDomain::General => {
                axes.push(Axis::uniform(0.0, std::f64::consts::TAU, d, true));
                axes.push(Axis::uniform(0.0, std::f64::consts::FRAC_PI_2, d, false));
            }
        }
        let dims: Vec<usize> = axes.iter().map(|a| a.values.len()).collect();
        let total: usize = dims.iter().product();
        let solved: Result<Vec<(V3, bool)>, SteeringError> = (0..total)
            .into_par_iter()
            .map(|flat| {
                let idx = unflatten(flat, &dims);
                let vals: Vec<f64> = idx.iter().zip(&axes).map(|(i, a)| a.values[*i]).collect();
                let lambda = primer_o(grid.domain, &vals[2..]);
                solve_o(&coeffs, vals[0], vals[1], &lambda)
            })
            .collect();
        let solved = solved.map_err(|e| CaseError::invalid("point", e.to_string()))?;
        let multi = solved.iter().filter(|s| s.1).count();
        Ok(PointTable {
            grid,
            coeffs,
            axes,
            normals: solved.into_iter().map(|s| s.0).collect(),
            multi_optimum_entries: multi,
        })
    }

    pub fn grid(&self) -> &PointGrid {
        &self.grid
    }

    pub fn len(&self) -> usize {
        self.normals.len()
    }

    pub fn is_empty(&self) -> bool {
        self.normals.is_empty()
    }

    /// Bytes held by the normals.
    pub fn bytes(&self) -> usize {
        self.normals.len() * std::mem::size_of::<V3>()
    }

    /// The interpolated optimal normal for unit `s_hat` (Sun → sail), unit `v_hat` (flow),
    /// primer `lambda` and ratio `ratio` (000 eq 27).
    ///
    /// # Errors
    /// [`SteeringError::OutsideTable`] when `R` or the primer lies outside the table's
    /// domain (a `Velocity` or `CrossFlow` table checks the primer to `1e-6`), or
    /// [`SteeringError::ZeroPrimer`].
    pub fn lookup(
        &self,
        s_hat: &V3,
        v_hat: &V3,
        lambda: &V3,
        ratio: f64,
    ) -> Result<PointNormal, SteeringError> {
        let l_hat = unit(lambda).ok_or(SteeringError::ZeroPrimer)?;
        let (lo, hi) = (self.grid.r_min, self.grid.r_max);
        if !(ratio >= lo * (1.0 - 1e-12) && ratio <= hi * (1.0 + 1e-12)) {
            return Err(SteeringError::OutsideTable {
                what: "R",
                value: ratio,
                lo,
                hi,
            });
        }
        let ratio = ratio.clamp(lo, hi);
        // Optimisation frame O_O.
        let x_o = scale(-1.0, v_hat);
        let z_o = unit(&cross(&x_o, s_hat)).unwrap_or_else(|| any_perpendicular(&x_o));
        let y_o = cross(&z_o, &x_o);
        let eta = dot(s_hat, &y_o).atan2(dot(s_hat, &x_o));
        let mut lo_vec = [dot(&l_hat, &x_o), dot(&l_hat, &y_o), dot(&l_hat, &z_o)];
        let mirrored = lo_vec[2] < 0.0;
        if mirrored {
            lo_vec[2] = -lo_vec[2];
        }
        let mut target = vec![ratio, eta.clamp(0.0, std::f64::consts::PI)];
        match self.grid.domain {
            PrimerDomain::Velocity { increase } => {
                let want = if increase { -1.0 } else { 1.0 };
                if (lo_vec[0] - want).abs() > 1e-6 {
                    return Err(SteeringError::OutsideTable {
                        what: "primer component along the drag direction",
                        value: lo_vec[0],
                        lo: want,
                        hi: want,
                    });
                }
            }
            PrimerDomain::CrossFlow => {
                if lo_vec[0].abs() > 1e-6 {
                    return Err(SteeringError::OutsideTable {
                        what: "primer component along the flow",
                        value: lo_vec[0],
                        lo: 0.0,
                        hi: 0.0,
                    });
                }
                target.push(lo_vec[2].atan2(lo_vec[1]));
            }
            PrimerDomain::General => {
                target.push(lo_vec[1].atan2(lo_vec[0]));
                target.push(lo_vec[2].clamp(-1.0, 1.0).asin());
            }
        }
        let n_o = self.interpolate(&target, &lo_vec);
        let mut n = n_o.n_hat;
        if mirrored {
            n[2] = -n[2];
        }
        let n_i = [
            n[0] * x_o[0] + n[1] * y_o[0] + n[2] * z_o[0],
            n[0] * x_o[1] + n[1] * y_o[1] + n[2] * z_o[1],
            n[0] * x_o[2] + n[1] * y_o[2] + n[2] * z_o[2],
        ];
        Ok(PointNormal {
            n_hat: n_i,
            clusters: n_o.clusters,
        })
    }

    /// Eqs 29–31 with clustering, in `O_O` (target `[R, η, primer angles…]`).
    fn interpolate(&self, target: &[f64], lambda_o: &V3) -> PointNormal {
        let d = self.axes.len();
        let dims: Vec<usize> = self.axes.iter().map(|a| a.values.len()).collect();
        let brackets: Vec<[(usize, f64); 2]> = self
            .axes
            .iter()
            .zip(target)
            .map(|(a, t)| a.bracket(*t))
            .collect();
        let coords: Vec<f64> = self
            .axes
            .iter()
            .zip(target)
            .enumerate()
            .map(|(k, (a, t))| {
                if k == 0 {
                    let lo = a.values[0].ln();
                    let hi = a.values[a.values.len() - 1].ln();
                    (t.ln() - lo) / (hi - lo)
                } else {
                    a.coord(*t)
                }
            })
            .collect();
        let m = 1usize << d;
        let mut normals = [[0.0; 3]; 16];
        let mut rho = [0.0; 16];
        let mut exact = None;
        for corner in 0..m {
            let mut flat = 0;
            let mut dist2 = 0.0;
            for k in 0..d {
                let (i, c) = brackets[k][(corner >> k) & 1];
                flat = flat * dims[k] + i;
                let dc = coords[k] - c;
                dist2 += dc * dc;
            }
            normals[corner] = self.normals[flat];
            if dist2 == 0.0 {
                exact = Some(corner);
            }
            rho[corner] = 1.0 / dist2.sqrt();
        }
        // Single-linkage clusters: union-find on pairs closer than the chord threshold.
        let mut parent: [usize; 16] = std::array::from_fn(|i| i);
        fn find(p: &mut [usize; 16], mut i: usize) -> usize {
            while p[i] != i {
                p[i] = p[p[i]];
                i = p[i];
            }
            i
        }
        for i in 0..m {
            for j in i + 1..m {
                let dn = [
                    normals[i][0] - normals[j][0],
                    normals[i][1] - normals[j][1],
                    normals[i][2] - normals[j][2],
                ];
                if norm(&dn) < CLUSTER_CHORD {
                    let (a, b) = (find(&mut parent, i), find(&mut parent, j));
                    parent[a] = b;
                }
            }
        }
        let label: Vec<usize> = (0..m).map(|i| find(&mut parent, i)).collect();
        let roots: Vec<usize> = {
            let mut r = label.clone();
            r.sort_unstable();
            r.dedup();
            r
        };
        let ratio = target[0];
        let eta = target[1];
        let problem = FullProblem::new(
            &[eta.cos(), eta.sin(), 0.0],
            &[-1.0, 0.0, 0.0],
            lambda_o,
            ratio * self.coeffs.c_d_face_on(),
            1.0,
            self.coeffs,
        );
        let mut best = (f64::NEG_INFINITY, normals[0]);
        for root in &roots {
            let members = (0..m).filter(|&i| label[i] == *root);
            let cand = match exact {
                Some(e) if label[e] == *root => normals[e],
                _ => {
                    // Eq 29 weights ϱ∘ϱ/(ϱᵀϱ) over the cluster; eq 31 normalises N·w.
                    let mut s = [0.0; 3];
                    let mut rr = 0.0;
                    for i in members {
                        let w = rho[i] * rho[i];
                        rr += w;
                        for k in 0..3 {
                            s[k] += w * normals[i][k];
                        }
                    }
                    let sn = norm(&s);
                    if sn == 0.0 || rr == 0.0 {
                        continue;
                    }
                    scale(1.0 / sn, &s)
                }
            };
            let value = match &problem {
                Ok(p) if roots.len() > 1 => p.objective(&cand),
                _ => 0.0,
            };
            if value > best.0 || best.0 == f64::NEG_INFINITY {
                best = (value, cand);
            }
        }
        PointNormal {
            n_hat: best.1,
            clusters: roots.len(),
        }
    }
}

fn unflatten(mut flat: usize, dims: &[usize]) -> Vec<usize> {
    let mut idx = vec![0; dims.len()];
    for k in (0..dims.len()).rev() {
        idx[k] = flat % dims[k];
        flat /= dims[k];
    }
    idx
}

fn primer_o(domain: PrimerDomain, angles: &[f64]) -> V3 {
    match domain {
        PrimerDomain::Velocity { increase } => [if increase { -1.0 } else { 1.0 }, 0.0, 0.0],
        PrimerDomain::CrossFlow => [0.0, angles[0].cos(), angles[0].sin()],
        PrimerDomain::General => {
            let (st, ct) = angles[0].sin_cos();
            let (sp, cp) = angles[1].sin_cos();
            [cp * ct, cp * st, sp]
        }
    }
}

/// The exact optimum in `O_O` for `R`, `η`, `λ̂_O`, and whether several maxima were found.
fn solve_o(
    coeffs: &FreeMolecular,
    ratio: f64,
    eta: f64,
    lambda_o: &V3,
) -> Result<(V3, bool), SteeringError> {
    let p = FullProblem::new(
        &[eta.cos(), eta.sin(), 0.0],
        &[-1.0, 0.0, 0.0],
        lambda_o,
        ratio * coeffs.c_d_face_on(),
        1.0,
        *coeffs,
    )?;
    let s = p.solve();
    Ok((s.best.n_hat, s.local_maxima > 1))
}
