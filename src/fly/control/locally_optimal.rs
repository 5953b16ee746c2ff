//! `attitude = "locally_optimal"`: seed 000's locally optimal laws with drag — maximise the
//! rate of one orbital element, `λ·(a_SRP + a_aero)`, at every right-hand-side call.
//!
//! ```toml
//! [control]
//! attitude = "locally_optimal"
//! primer = "a"            # a | e | i | rp; "-a" etc. to decrease (required)
//! drag_regime = "auto"    # auto | srp | aero | full (default auto)
//! optimum = "exact"       # full-dynamics normal: exact | point (default exact)
//! r_min = 0.25            # full-dynamics band R_min < R < R_max (defaults: 000 §5,
//! r_max = 55.0            #   [1/4, 55] for a, e, rp; [1/100, 30] for i)
//! point_angle_step_deg = 1.0   # POINT table step ΔΛ (default 1° for a, 3° for i)
//! point_ratio_step = 1.21      # POINT table ratio between consecutive R (000: 1.21)
//! target_a_km = 7200.0    # optional: stop when the primer's element reaches this
//! ```
//! A target (`target_a_km` or `target_e`, the engine's terminal events) must be the
//! primer's element; a target already met at the start (at or beyond it in the primer's
//! direction) gives a zero-length run that says so. The engine has no `i` or `r_p`
//! terminal event yet, so those primers take no target.
//!
//! # The law at one call ([`LocallyOptimalLaw::normal`])
//! 1. The primer `λ` of the element (Gauss, [`crate::steering::primers`]) in the case
//!    frame. Where its gradient does not exist the circular/equatorial limit is used
//!    ([`primer_with_limits`]) and counted.
//! 2. Without drag: McInnes' cone law ([`crate::steering::cone`]).
//! 3. With drag: `q = ½ρv²A/m` (the engine's density — orbit-averaged when the case asks —
//!    and velocity relative to the atmosphere), `R = a_c (AU/r)^k / (q C_D(0))` (000
//!    eq 27) and 000 §3's regime: `auto` picks aerodynamic in eclipse (shadow factor 0) or
//!    below `R_min`, SRP above `R_max`, the full dynamics in between; `srp`, `aero`,
//!    `full` force one everywhere. The full dynamics uses the SRP actually available
//!    (`ν a_c (AU/r)^k`) and either the exact optimum ([`crate::steering::full_optimum`])
//!    or 000's POINT table ([`crate::steering::point`], built once per grid and shared by
//!    every run of the process); a POINT lookup outside its table (a co-rotating
//!    atmosphere tilts the flow off the `a` and `i` tables' primer planes; `R` outside the
//!    table with `drag_regime = "full"`) falls back to the exact optimum and is counted.
//!
//! In eclipse the SRP term is zero whatever the normal: the law's choice only shapes the
//! drag (the aerodynamic law with drag, nothing at all without: coast).

use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, Mutex};

use super::{ControlTable, LawContext};
use crate::error::CaseError;
use crate::fly::build::{from_eme2000, to_eme2000};
use crate::fly::case::{CaseFrame, SailModel};
use crate::force::attitude::AttitudeLaw;
use crate::force::drag::Drag;
use crate::force::plate::{dynamic_acceleration_km_s2, FreeMolecular};
use crate::force::Environment;
use crate::model::vec3::{norm, scale, sub, V3};
use crate::steering::cone::locally_optimal_normal;
use crate::steering::drag_aware::{
    aero_optimal_normal, psi_max, select_regime, RatioBounds, Regime,
};
use crate::steering::full_optimum::FullProblem;
use crate::steering::names::{check_tolerance, DragRegime, Element, FullMethod, PrimerChoice};
use crate::steering::point::{PointGrid, PointTable, PrimerDomain};
use crate::steering::primers::{gradient, MIN_ECCENTRICITY, MIN_NODE};
use crate::steering::SteeringError;

/// Keys of `attitude = "locally_optimal"` besides `attitude`.
pub const KEYS: &[&str] = &[
    "primer",
    "drag_regime",
    "optimum",
    "r_min",
    "r_max",
    "point_angle_step_deg",
    "point_ratio_step",
    "target_a_km",
    "target_e",
];

/// Below this fraction of the largest acceleration a full-dynamics optimum counts as no
/// gain (the exact optimum's values are accurate to ~1e-15 of it).
pub const NO_GAIN: f64 = 1e-12;

/// 000's POINT ratio step (§4.4.1: `ΔR = 1.21`).
pub const POINT_RATIO_STEP: f64 = 1.21;

/// Half-width in `cos u` of the band about each antinode (`u = ±90°`) where the `i`
/// law blends its two sides.
///
/// The `i` primer `λ = (r cos u / h²) h` changes sign at the antinodes, and 000's law
/// jumps there between two mirror attitudes (the out-of-plane SRP and lift reverse). The
/// jump is a discontinuity of the right-hand side twice an orbit; where the lift is large
/// (the last revolutions of a re-entry) the integrator cannot step across it: with the
/// orbit-averaging's collapse rule in place (`engine::run::segment_density`), the 000 §5
/// point a_c = 0.1 mm/s², 450 km, LTAN 06:00, solar minimum still ended with "step size
/// too small" (h = 2e-10 s) at 3.367 d, 122 km up, at u = 89.97°. Within
/// `|cos u| < INCLINATION_BAND` the normal is
/// `unit(w n(λ₊) + (1 − w) n(−λ₊))` with `w = ½ + ¾x − ¼x³`, `x = cos u / band`, `λ₊` the
/// primer at `cos u = +1`: continuous with a continuous slope at the band's edges, so the
/// integrator steps across. The gain `di/dt ∝ cos u` is below 2 % of its peak in the
/// band, so the blend costs at most ~band² of an orbit's Δi (relative 4e-4; the shipped
/// drag-free case's 10-day Δi is 0.103072° with it, 0.10307° before).
pub const INCLINATION_BAND: f64 = 0.02;

/// `unit(w a + (1 − w) b)` with `w = ½ + ¾x − ¼x³` (`x` clamped to `[−1, 1]`); `None` when
/// the blend vanishes (opposite normals).
pub fn blend_normals(x: f64, a: &V3, b: &V3) -> Option<V3> {
    let x = x.clamp(-1.0, 1.0);
    let w = 0.5 + 0.75 * x - 0.25 * x * x * x;
    let m = [
        w * a[0] + (1.0 - w) * b[0],
        w * a[1] + (1.0 - w) * b[1],
        w * a[2] + (1.0 - w) * b[2],
    ];
    let n = norm(&m);
    (n > 1e-6).then(|| scale(1.0 / n, &m))
}

/// A value of the primer's element at which the run stops.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Target {
    /// `SemiMajorAxis` or `Eccentricity`.
    pub element: Element,
    /// km for `a`, dimensionless for `e`.
    pub value: f64,
    /// The law lowers the element (`primer = "-…"`).
    pub decrease: bool,
}

impl Target {
    /// The case key of the target.
    pub fn key(&self) -> &'static str {
        match self.element {
            Element::Eccentricity => "target_e",
            _ => "target_a_km",
        }
    }

    /// Whether `current` (same unit) is at or beyond the target in the law's direction.
    pub fn met_by(&self, current: f64) -> bool {
        if self.decrease {
            current <= self.value
        } else {
            current >= self.value
        }
    }
}

/// The validated `locally_optimal` control.
#[derive(Debug, Clone, PartialEq)]
pub struct LocallyOptimal {
    pub primer: PrimerChoice,
    pub regime: DragRegime,
    pub optimum: FullMethod,
    pub bounds: RatioBounds,
    /// POINT table steps: angle (deg) and ratio.
    pub point_angle_step_deg: f64,
    pub point_ratio_step: f64,
    pub target: Option<Target>,
}

impl LocallyOptimal {
    /// One line for reports.
    pub fn describe(&self) -> String {
        let opt = match self.optimum {
            FullMethod::Exact => "exact".to_string(),
            FullMethod::Point => format!(
                "point (ΔΛ {}°, ΔR ×{})",
                self.point_angle_step_deg, self.point_ratio_step
            ),
        };
        let regime = match self.regime {
            DragRegime::Auto => "auto",
            DragRegime::Srp => "srp",
            DragRegime::Aero => "aero",
            DragRegime::Full => "full",
        };
        let mut s = format!(
            "locally_optimal (primer {}, drag_regime {regime}, R_min {}, R_max {}, optimum {opt}",
            self.primer, self.bounds.r_min, self.bounds.r_max
        );
        if let Some(t) = self.target {
            s.push_str(&format!(", {} {}", t.key(), t.value));
        }
        s.push(')');
        s
    }
}

/// Validates the keys of `attitude = "locally_optimal"`.
///
/// # Errors
/// [`CaseError`] naming the `control.*` field: a missing or unknown `primer`, an unknown
/// `drag_regime` or `optimum`, `r_min`/`r_max` not `0 < r_min < r_max`, a POINT step out of
/// bounds, `optimum = "point"` for the `e` and `rp` primers (000 builds tables for `a` and
/// `i` only), a target of another element or out of its range.
pub fn validate(t: &ControlTable) -> Result<LocallyOptimal, CaseError> {
    let primer: PrimerChoice = t
        .primer
        .as_deref()
        .ok_or_else(|| {
            CaseError::invalid(
                "control.primer",
                "required with attitude = \"locally_optimal\": a | e | i | rp, \"-a\" etc. to decrease",
            )
        })?
        .parse()?;
    let regime: DragRegime = t.drag_regime.as_deref().unwrap_or("auto").parse()?;
    let optimum: FullMethod = t.optimum.as_deref().unwrap_or("exact").parse()?;
    let default = match primer.element {
        Element::Inclination => RatioBounds::INCLINATION,
        _ => RatioBounds::SEMI_MAJOR_AXIS,
    };
    let r_min = check_tolerance("control.r_min", t.r_min.unwrap_or(default.r_min), false)?;
    let r_max = check_tolerance("control.r_max", t.r_max.unwrap_or(default.r_max), false)?;
    let bounds = RatioBounds::new(r_min, r_max)?;
    let point_keys = t.point_angle_step_deg.is_some() || t.point_ratio_step.is_some();
    if optimum != FullMethod::Point && point_keys {
        let key = if t.point_angle_step_deg.is_some() {
            "control.point_angle_step_deg"
        } else {
            "control.point_ratio_step"
        };
        return Err(CaseError::invalid(
            key,
            "is used only with optimum = \"point\"",
        ));
    }
    if optimum == FullMethod::Point
        && matches!(
            primer.element,
            Element::Eccentricity | Element::PerigeeRadius
        )
    {
        return Err(CaseError::invalid(
            "control.optimum",
            format!(
                "\"point\" has tables for the a and i primers only (primer is \"{primer}\"): use \"exact\""
            ),
        ));
    }
    let default_step = match primer.element {
        Element::Inclination => 3.0,
        _ => 1.0,
    };
    let point_angle_step_deg = t.point_angle_step_deg.unwrap_or(default_step);
    if !(point_angle_step_deg.is_finite() && (0.1..=30.0).contains(&point_angle_step_deg)) {
        return Err(CaseError::bounds(
            "control.point_angle_step_deg",
            point_angle_step_deg,
            "in [0.1, 30]",
        ));
    }
    let point_ratio_step = t.point_ratio_step.unwrap_or(POINT_RATIO_STEP);
    if !(point_ratio_step.is_finite() && point_ratio_step > 1.0 && point_ratio_step <= 10.0) {
        return Err(CaseError::bounds(
            "control.point_ratio_step",
            point_ratio_step,
            "in (1, 10]",
        ));
    }
    let target = validate_target(t, primer)?;
    Ok(LocallyOptimal {
        primer,
        regime,
        optimum,
        bounds,
        point_angle_step_deg,
        point_ratio_step,
        target,
    })
}

fn validate_target(t: &ControlTable, primer: PrimerChoice) -> Result<Option<Target>, CaseError> {
    let given = [
        (Element::SemiMajorAxis, "target_a_km", t.target_a_km),
        (Element::Eccentricity, "target_e", t.target_e),
    ];
    let mut target = None;
    for (element, key, value) in given {
        let Some(value) = value else { continue };
        if element != primer.element {
            return Err(CaseError::invalid(
                format!("control.{key}"),
                format!(
                    "is a target of the {} primer (primer is \"{primer}\")",
                    element.name()
                ),
            ));
        }
        let (ok, bound) = match element {
            Element::Eccentricity => ((0.0..1.0).contains(&value), "in [0, 1)"),
            _ => (value.is_finite() && value > 0.0, "> 0 km and finite"),
        };
        if !ok {
            return Err(CaseError::bounds(format!("control.{key}"), value, bound));
        }
        target = Some(Target {
            element,
            value,
            decrease: primer.decrease,
        });
    }
    Ok(target)
}

/// The primer of `choice` for `(r, v)` (case frame), with the limits where the gradient
/// does not exist:
/// * `e` at `e < 1e-12`: the perigee put at the current position (`ê = r̂`, so
///   `λ_e = 2 r v / μ` on a circle): the tangential thrust that starts an eccentricity
///   growing fastest there;
/// * `r_p` at `e < 1e-12`: `r_p = a` and `ṙ_p = ȧ − a|ė⃗|` is not linear in the thrust;
///   the `a` primer is used (on a circle it changes `r_p` at the rate `ȧ` minus what it
///   puts into `e`, and nothing does better to first order);
/// * `i` at `i < 1e-12` rad: the node put on the frame's x axis (`r cos u = r·x̂`).
///
/// Returns the primer (negated for a decrease) and whether a limit was used.
///
/// # Errors
/// [`SteeringError::Degenerate`] for an unbound or rectilinear state.
pub fn primer_with_limits(
    choice: &PrimerChoice,
    r: &V3,
    v: &V3,
    mu: f64,
) -> Result<(V3, bool), SteeringError> {
    use crate::model::vec3::cross;
    let sign = if choice.decrease { -1.0 } else { 1.0 };
    let (g, limit) = match gradient(choice.element, r, v, mu) {
        Ok(g) => (g, false),
        Err(SteeringError::Degenerate { what }) => {
            let (el, _) = crate::steering::primers::elements(r, v, mu)?;
            let h = cross(r, v);
            let hn = norm(&h);
            let g = match choice.element {
                Element::Eccentricity if el.e < MIN_ECCENTRICITY => scale(2.0 * norm(r) / mu, v),
                Element::PerigeeRadius if el.e < MIN_ECCENTRICITY => {
                    scale(2.0 * el.a * el.a / mu, v)
                }
                Element::Inclination if hn > 0.0 && h[0].hypot(h[1]) < MIN_NODE * hn => {
                    scale(r[0] / (hn * hn), &h)
                }
                _ => return Err(SteeringError::Degenerate { what }),
            };
            (g, true)
        }
        Err(e) => return Err(e),
    };
    Ok((scale(sign, &g), limit))
}

/// Work and regime counts of a law, over every call (right-hand sides, samples).
#[derive(Debug, Default)]
pub struct LawCounters {
    pub calls: AtomicU64,
    pub srp: AtomicU64,
    pub aero: AtomicU64,
    pub full: AtomicU64,
    pub point_lookups: AtomicU64,
    /// POINT lookups outside the table, answered by the exact optimum.
    pub point_fallbacks: AtomicU64,
    /// Exact optima whose outer search fell back to Brent (see `full_optimum`).
    pub exact_fallbacks: AtomicU64,
    /// Full-dynamics calls where no attitude gains (best `λ̂·a ≤ 1e-12` of the largest
    /// acceleration): the sail is put edge-on by 000's convention.
    pub no_gain: AtomicU64,
    /// Calls at a primer limit ([`primer_with_limits`]).
    pub primer_limits: AtomicU64,
    /// `i` law calls within [`INCLINATION_BAND`] of an antinode (two sides evaluated).
    pub band: AtomicU64,
    /// Calls where no primer or normal could be formed (zero primer: the element's rate
    /// does not depend on the thrust there); the sail is put face-on to the Sun.
    pub undefined: AtomicU64,
}

impl LawCounters {
    fn bump(c: &AtomicU64) {
        c.fetch_add(1, Ordering::Relaxed);
    }
    /// `(name, count)` pairs for reports.
    pub fn snapshot(&self) -> Vec<(&'static str, u64)> {
        let g = |c: &AtomicU64| c.load(Ordering::Relaxed);
        vec![
            ("calls", g(&self.calls)),
            ("srp", g(&self.srp)),
            ("aero", g(&self.aero)),
            ("full", g(&self.full)),
            ("point_lookups", g(&self.point_lookups)),
            ("point_fallbacks", g(&self.point_fallbacks)),
            ("exact_fallbacks", g(&self.exact_fallbacks)),
            ("no_gain", g(&self.no_gain)),
            ("primer_limits", g(&self.primer_limits)),
            ("band", g(&self.band)),
            ("undefined", g(&self.undefined)),
        ]
    }
}

/// The drag side of the law.
#[derive(Debug)]
struct DragSide {
    drag: Drag,
    coeffs: FreeMolecular,
    c_d0: f64,
    psi_max: f64,
}

/// The built law, an [`AttitudeLaw`] for the engine.
#[derive(Debug)]
pub struct LocallyOptimalLaw {
    pub control: LocallyOptimal,
    mu: f64,
    a_c_km_s2: f64,
    distance_exponent: i32,
    au_km: f64,
    frame: CaseFrame,
    drag: Option<DragSide>,
    point: Option<Arc<PointTable>>,
    pub counters: LawCounters,
}

/// POINT tables built in this process, by grid (a sweep builds each once).
static POINT_TABLES: Mutex<Vec<CachedTable>> = Mutex::new(Vec::new());

/// A cached table: its grid, the bits of its accommodation coefficients, the table.
type CachedTable = (PointGrid, [u64; 3], Arc<PointTable>);

fn coeff_key(c: &FreeMolecular) -> [u64; 3] {
    [c.sigma_n.to_bits(), c.sigma_t.to_bits(), c.v_r.to_bits()]
}

/// The POINT table of `grid` for `coeffs`, built on first use.
///
/// # Errors
/// [`CaseError`] from [`PointTable::build`].
pub fn point_table(grid: PointGrid, coeffs: FreeMolecular) -> Result<Arc<PointTable>, CaseError> {
    let key = coeff_key(&coeffs);
    if let Ok(cache) = POINT_TABLES.lock() {
        if let Some((_, _, t)) = cache.iter().find(|(g, k, _)| *g == grid && *k == key) {
            return Ok(t.clone());
        }
    }
    let table = Arc::new(PointTable::build(grid, coeffs)?);
    if let Ok(mut cache) = POINT_TABLES.lock() {
        cache.push((grid, key, table.clone()));
    }
    Ok(table)
}

impl LocallyOptimalLaw {
    /// Builds the law for a case.
    ///
    /// # Errors
    /// [`CaseError::Invalid`] naming `sail.model` when the case has no ideal flat sail;
    /// POINT table errors.
    pub fn new(control: &LocallyOptimal, ctx: &LawContext<'_>) -> Result<Self, CaseError> {
        let a_c_mm_s2 = match ctx.sail {
            SailModel::IdealFlat { a_c_mm_s2 } => *a_c_mm_s2,
            other => {
                return Err(CaseError::invalid(
                    "sail.model",
                    format!(
                        "attitude = \"locally_optimal\" steers an ideal flat sail: needs model = \"ideal_flat\" (model is {:?})",
                        other.name()
                    ),
                ))
            }
        };
        let drag = ctx.drag.map(|d| DragSide {
            drag: d.clone(),
            coeffs: d.plate,
            c_d0: d.plate.c_d_face_on(),
            psi_max: psi_max(&d.plate).1,
        });
        let point = match (&drag, control.optimum, control.regime) {
            (Some(d), FullMethod::Point, r) if r != DragRegime::Srp && r != DragRegime::Aero => {
                let domain = match control.primer.element {
                    Element::Inclination => PrimerDomain::CrossFlow,
                    _ => PrimerDomain::Velocity {
                        increase: !control.primer.decrease,
                    },
                };
                let grid = PointGrid {
                    domain,
                    r_min: control.bounds.r_min,
                    r_max: control.bounds.r_max,
                    ratio_step: control.point_ratio_step,
                    angle_step: control.point_angle_step_deg.to_radians(),
                };
                Some(point_table(grid, d.coeffs)?)
            }
            _ => None,
        };
        Ok(LocallyOptimalLaw {
            control: control.clone(),
            mu: ctx.constants.mu_km3_s2,
            a_c_km_s2: a_c_mm_s2 * 1e-6,
            distance_exponent: ctx.distance_exponent,
            au_km: ctx.constants.au_km,
            frame: ctx.frame,
            drag,
            point,
            counters: LawCounters::default(),
        })
    }

    /// The POINT table in use, if any.
    pub fn point_table(&self) -> Option<&PointTable> {
        self.point.as_deref()
    }

    /// The primer in EME2000 for an EME2000 state (computed in the case frame).
    fn primer(&self, r: &V3, v: &V3) -> Result<(V3, bool), SteeringError> {
        let rf = from_eme2000(self.frame, r);
        let vf = from_eme2000(self.frame, v);
        let (l, limit) = primer_with_limits(&self.control.primer, &rf, &vf, self.mu)?;
        Ok((to_eme2000(self.frame, &l), limit))
    }

    /// The regime the law applies at `(env, r, v)` and the normal (the counters move).
    ///
    /// For the `i` primer within the band `|cos u| < INCLINATION_BAND` of an antinode the
    /// normal is the blend of [`INCLINATION_BAND`]'s docs (both sides are evaluated and
    /// counted).
    pub fn choose(&self, env: &Environment, s_hat: &V3, r: &V3, v: &V3) -> (Option<Regime>, V3) {
        let c = &self.counters;
        LawCounters::bump(&c.calls);
        let lambda = match self.primer(r, v) {
            Ok((l, limit)) => {
                if limit {
                    LawCounters::bump(&c.primer_limits);
                }
                if let (false, Some((cos_u, side))) = (limit, self.antinode_band(r, v)) {
                    LawCounters::bump(&c.band);
                    let (reg_p, n_p) = self.steer(env, s_hat, r, v, &side);
                    let (reg_m, n_m) = self.steer(env, s_hat, r, v, &scale(-1.0, &side));
                    return match blend_normals(cos_u / INCLINATION_BAND, &n_p, &n_m) {
                        Some(n) => (reg_p.or(reg_m), n),
                        // Opposite normals (never met in the runs): the current side's.
                        None if cos_u >= 0.0 => (reg_p, n_p),
                        None => (reg_m, n_m),
                    };
                }
                l
            }
            Err(_) => {
                LawCounters::bump(&c.undefined);
                return (None, *s_hat);
            }
        };
        self.steer(env, s_hat, r, v, &lambda)
    }

    /// For the `i` primer: `(cos u, λ₊)` when `|cos u| < INCLINATION_BAND`, with `λ₊` the
    /// primer's value at `cos u = +1` for this `r`, `h` (EME2000, sign of the law's
    /// direction applied); `None` otherwise.
    fn antinode_band(&self, r: &V3, v: &V3) -> Option<(f64, V3)> {
        use crate::model::vec3::{cross, dot};
        if self.control.primer.element != Element::Inclination {
            return None;
        }
        let rf = from_eme2000(self.frame, r);
        let vf = from_eme2000(self.frame, v);
        let h = cross(&rf, &vf);
        let hn = norm(&h);
        let node = [-h[1], h[0], 0.0];
        let nn = norm(&node);
        let rn = norm(&rf);
        if !(hn > 0.0 && nn >= MIN_NODE * hn && rn > 0.0) {
            return None;
        }
        let cos_u = dot(&rf, &node) / (nn * rn);
        if cos_u.abs() >= INCLINATION_BAND {
            return None;
        }
        let sign = if self.control.primer.decrease {
            -1.0
        } else {
            1.0
        };
        let plus = scale(sign * rn / (hn * hn), &h);
        Some((cos_u, to_eme2000(self.frame, &plus)))
    }

    /// The regime and normal for the primer `lambda` (EME2000) at `(env, r, v)`.
    fn steer(
        &self,
        env: &Environment,
        s_hat: &V3,
        r: &V3,
        v: &V3,
        lambda: &V3,
    ) -> (Option<Regime>, V3) {
        let c = &self.counters;
        let lambda = *lambda;
        let srp_law = |lambda: &V3| match locally_optimal_normal(s_hat, lambda) {
            Ok(n) => {
                LawCounters::bump(&c.srp);
                (Some(Regime::Srp), n.n_hat)
            }
            Err(_) => {
                LawCounters::bump(&c.undefined);
                (None, *s_hat)
            }
        };
        let Some(d) = &self.drag else {
            return srp_law(&lambda);
        };
        let rho = env
            .density_override_kg_m3
            .unwrap_or_else(|| d.drag.density_kg_m3(env.t_s, r));
        let v_rel = d.drag.relative_velocity(r, v);
        let speed = norm(&v_rel);
        let q = dynamic_acceleration_km_s2(rho, speed, d.drag.area_to_mass_m2_kg);
        if !(q > 0.0 && q.is_finite()) {
            return srp_law(&lambda);
        }
        let v_hat = scale(1.0 / speed, &v_rel);
        let a_face = if self.distance_exponent == 0 {
            self.a_c_km_s2
        } else {
            let d_sun = norm(&sub(r, &env.sun_km));
            self.a_c_km_s2 * (self.au_km / d_sun).powi(self.distance_exponent)
        };
        let ratio = a_face / (q * d.c_d0);
        let sunlit = env.shadow_factor > 0.0;
        let regime = match self.control.regime {
            DragRegime::Auto => select_regime(ratio, &self.control.bounds, sunlit),
            DragRegime::Srp => Regime::Srp,
            DragRegime::Aero => Regime::Aero,
            DragRegime::Full => Regime::Full,
        };
        match regime {
            Regime::Srp => srp_law(&lambda),
            Regime::Aero => {
                let r_hat = scale(1.0 / norm(r), r);
                match aero_optimal_normal(&d.coeffs, d.psi_max, &v_hat, &lambda, &r_hat, s_hat) {
                    Ok(n) => {
                        LawCounters::bump(&c.aero);
                        (Some(Regime::Aero), n.n_hat)
                    }
                    Err(_) => {
                        LawCounters::bump(&c.undefined);
                        (None, *s_hat)
                    }
                }
            }
            Regime::Full => {
                let a_srp = env.shadow_factor * a_face;
                if let Some(table) = &self.point {
                    LawCounters::bump(&c.point_lookups);
                    match table.lookup(s_hat, &v_hat, &lambda, a_srp / (q * d.c_d0)) {
                        Ok(p) => {
                            LawCounters::bump(&c.full);
                            return (Some(Regime::Full), p.n_hat);
                        }
                        Err(_) => LawCounters::bump(&c.point_fallbacks),
                    }
                }
                match FullProblem::new(s_hat, &v_hat, &lambda, a_srp, q, d.coeffs) {
                    Ok(p) => {
                        let o = p.solve();
                        LawCounters::bump(&c.full);
                        if o.fallbacks > 0 {
                            LawCounters::bump(&c.exact_fallbacks);
                        }
                        let scale_j = a_srp + q * d.c_d0;
                        if o.best.value <= NO_GAIN * scale_j {
                            // No attitude gains (1/R ≥ 1/R* for λ̂ = v̂): every edge-on
                            // normal gives 0, a whole circle of maxima. Take 000's
                            // edge-on convention (eq 26 with p̂ = r̂, the aero law's), so
                            // the normal does not jump between points of the circle.
                            LawCounters::bump(&c.no_gain);
                            let r_hat = scale(1.0 / norm(r), r);
                            if let Ok(n) = aero_optimal_normal(
                                &d.coeffs,
                                -std::f64::consts::FRAC_PI_2,
                                &v_hat,
                                &lambda,
                                &r_hat,
                                s_hat,
                            ) {
                                return (Some(Regime::Full), n.n_hat);
                            }
                        }
                        (Some(Regime::Full), o.best.n_hat)
                    }
                    Err(_) => {
                        LawCounters::bump(&c.undefined);
                        (None, *s_hat)
                    }
                }
            }
        }
    }
}

impl AttitudeLaw for LocallyOptimalLaw {
    fn name(&self) -> &'static str {
        "locally_optimal"
    }

    fn normal(&self, env: &Environment, s_hat: &V3, r: &V3, v: &V3) -> V3 {
        self.choose(env, s_hat, r, v).1
    }

    fn counts(&self) -> Vec<(&'static str, u64)> {
        self.counters.snapshot()
    }
}
