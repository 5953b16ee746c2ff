//! [`super::cold::FirstStage::Averaged`] end to end: the averaged continuation to the
//! case's targets ([`super::averaged_cold::solve_averaged_cold`], or resumed from the
//! case's checkpoint, [`super::checkpoint`]), then the full shooting from its extremal
//! with the `L_f` scan ([`super::averaged_cold::full_from_averaged`]), then the descent
//! to the fastest neighbouring revolution count ([`super::descent`]; with eclipses, once
//! without them and once after they are walked in); or, when the checkpoint holds a
//! converged full extremal, one warm full solve from it.
//!
//! Work counts: a resumed solve reports those of the runs before it plus its own (the
//! cold start's totals, however often it was interrupted); a warm re-solve reports its
//! own only.

use std::time::{Duration, Instant};

use super::averaged_am::{walk_area_to_mass, walk_route, AmWalk, WalkPoint};
use super::averaged_cold::{
    full_from_averaged, solve_averaged_at, solve_averaged_cold, AveragedRoute, AveragedStart,
};
use super::checkpoint::{CaseKey, Checkpoint, Stage, FORMAT};
use super::cold::{finish, record, solve_at, DeorbitCase, DeorbitSolution, Here, PathStep};
use super::deorbit::{ActiveSet, Targets, Unknowns};
use super::depth_arc::walk_past_fold;
use super::descent::descend;
use super::entry_end::end_before_entry;
use super::forces::Terms;
use super::parameter_walk::walk;
use super::route::EclipseRoute;
use crate::error::Error;
use crate::shoot::{SolveStats, Status};

/// Writes checkpoints of one run to the case's file (nothing without one).
struct Writer<'a> {
    case: &'a DeorbitCase,
    started: Instant,
    /// Wall time of the runs before this one, ms.
    wall_before_ms: f64,
}

impl Writer<'_> {
    #[allow(clippy::too_many_arguments)]
    fn save(
        &self,
        stage: Stage,
        area_to_mass_m2_kg: f64,
        (targets, active): (Targets, ActiveSet),
        unknowns: Unknowns,
        walk: AmWalk,
        path: &[PathStep],
        stats: &SolveStats,
    ) -> Result<(), Error> {
        let Some(file) = self.case.checkpoint.as_deref() else {
            return Ok(());
        };
        let mut stats = *stats;
        stats.wall_ms = self.wall_before_ms + self.started.elapsed().as_secs_f64() * 1e3;
        Checkpoint {
            format: FORMAT.into(),
            case: CaseKey::of(self.case),
            stage,
            area_to_mass_m2_kg,
            targets,
            active,
            unknowns,
            walk,
            path: path.to_vec(),
            stats,
        }
        .save(file)?;
        Ok(())
    }

    /// The full extremal `here` as a [`Stage::Full`] checkpoint, when the solve reached
    /// its target (`stop` is `None`) and converged.
    fn save_if_converged(
        &self,
        here: &Here,
        stop: Option<&str>,
        am: f64,
        pair: (Targets, ActiveSet),
        path: &[PathStep],
        stats: &SolveStats,
    ) -> Result<(), Error> {
        if stop.is_some() || here.status != Status::Converged {
            return Ok(());
        }
        let walk = AmWalk {
            previous: None,
            factor: 1.0,
        };
        self.save(Stage::Full, am, pair, here.u, walk, path, stats)
    }

    fn on_step(&self, p: &WalkPoint, path: &[PathStep], stats: &SolveStats) -> Result<(), Error> {
        self.save(
            Stage::Averaged,
            p.area_to_mass_m2_kg,
            (p.targets, p.active),
            p.here.u,
            p.walk,
            path,
            stats,
        )
    }
}

/// The averaged route resumed from checkpoint `c` ([`Stage::Averaged`]): the extremal
/// re-solved at its A/m (path step `avg_resume`), then the A/m walk from there.
fn resume_averaged(
    case: &DeorbitCase,
    route: &AveragedRoute,
    c: &Checkpoint,
    path: &mut Vec<PathStep>,
    stats: &mut SolveStats,
    deadline: Instant,
    w: &Writer,
) -> Result<AveragedStart, Error> {
    let am = c.area_to_mass_m2_kg;
    let ocp = case.ocp(am);
    let it0 = stats.iterations;
    let h = solve_averaged_at(
        &ocp,
        case,
        &walk_route(route),
        c.targets,
        c.active,
        &c.unknowns,
        stats,
    )?;
    record(
        path,
        "avg_resume",
        am,
        &h,
        stats.iterations - it0,
        0.0,
        case,
    );
    let done = |here: Here, am: f64, stop: Option<String>| AveragedStart {
        here,
        targets: c.targets,
        active: c.active,
        area_to_mass_m2_kg: am,
        stop,
    };
    if h.status != Status::Converged {
        let why = format!(
            "the checkpoint's averaged extremal at A/m {am} did not re-converge (|r| = {:.3e})",
            h.norm
        );
        return Ok(done(h, am, Some(why)));
    }
    if am <= case.area_to_mass_m2_kg {
        return Ok(done(h, am, None));
    }
    let (h, am, stop) = walk_area_to_mass(
        case,
        route,
        (c.targets, c.active),
        h,
        (am, case.area_to_mass_m2_kg),
        c.walk,
        path,
        stats,
        deadline,
        &mut |p, path, stats| w.on_step(p, path, stats),
    )?;
    Ok(done(h, am, stop))
}

/// The warm re-solve from the converged full extremal of checkpoint `c`: its own work
/// counts, the earlier path kept. With [`DeorbitCase::descend_warm`] the revolution
/// descent follows, and a faster extremal it finds replaces the checkpoint's (its work
/// counts those of the checkpoint plus this run's).
fn warm(case: &DeorbitCase, c: &Checkpoint, t0: Instant) -> Result<DeorbitSolution, Error> {
    let am = case.area_to_mass_m2_kg;
    let mut stats = SolveStats::default();
    let mut path = c.path.clone();
    let mut h = solve_at(
        &case.ocp(am),
        case,
        c.targets,
        c.active,
        &c.unknowns,
        &mut stats,
    )?;
    record(&mut path, "warm_full", am, &h, stats.iterations, 0.0, case);
    if case.descend_warm {
        let deadline = t0 + Duration::from_secs_f64(case.max_wall_s.clamp(0.0, 1e9));
        let steps = path.len();
        let pair = (c.targets, c.active);
        h = descend(case, am, pair, h, &mut path, &mut stats, deadline)?;
        if path.len() > steps {
            let w = Writer {
                case,
                started: t0,
                wall_before_ms: c.stats.wall_ms,
            };
            let mut all = c.stats;
            all.absorb(&stats);
            all.wall_ms = c.stats.wall_ms;
            w.save_if_converged(&h, None, am, pair, &path, &all)?;
        }
    }
    let wall = t0.elapsed().as_secs_f64() * 1e3;
    Ok(finish(
        case.terms,
        h,
        (c.targets, c.active),
        am,
        path,
        stats,
        wall,
        None,
    ))
}

/// [`super::cold::FirstStage::Averaged`] (module docs). With the shadow on, the averaged
/// stages and the first full solve are those of the case without it, as 001 started its
/// eclipsed solutions from the non-eclipsed ones. The eclipses are then brought in along
/// the case's [`EclipseRoute`] (`auto`: each route below from the same start, the next
/// one only when the last stalled short of the budget):
/// - `depth`: the full shooting walked in the shadow's depth `d` from 0 to 1
///   ([`super::forces::GeoModel::shadow_depth`]; path steps `shadow_depth`, the first
///   step straight to 1, halved on a failure): the whole cone from the first step, its
///   boundaries crossed with no effect at `d = 0`, the jumps growing with `d`;
/// - `smoothed`: the same walk with the shadow smoothed over [`SMOOTH_WIDTH`]`.0`
///   ([`super::forces::GeoModel::shadow_width`]; steps `smooth_shadow_depth`), no
///   boundary located and the share of sunlight's gradient in the costates; then the
///   width walked down to [`SMOOTH_WIDTH`]`.1` in log10 (`smooth_shadow_width_log10`);
///   then the sharp problem solved from there (`shadow_sharp`). Nothing in it is
///   singular where an eclipse appears or vanishes grazing, where the sharp flight's
///   jump multipliers blow up;
/// - `scale`: the cone's scale `σ` walked from 0 to 1
///   ([`super::forces::GeoModel::shadow_scale`], steps `shadow_scale`), which grows the
///   eclipses from nothing instead (it stalls where an eclipse appears grazing).
///
/// The revolution descent follows a route that reached the sharp shadow. A checkpoint
/// holding the case's converged eclipsed extremal is warm re-solved; one written for the
/// same case without eclipses (any stage) is resumed from, and then holds the eclipsed
/// extremal.
///
/// # Errors
/// [`Error`] when the first averaged solve or every full guess cannot be flown, or the
/// checkpoint cannot be read (or was written for another case) or written.
pub fn solve_deorbit_averaged(case: &DeorbitCase) -> Result<DeorbitSolution, Error> {
    if !case.terms.shadow {
        return solve_unshadowed(case);
    }
    let t0 = Instant::now();
    let deadline = t0 + Duration::from_secs_f64(case.max_wall_s.clamp(0.0, 1e9));
    if let Some(p) = case.checkpoint.as_deref() {
        if let Some(c) = Checkpoint::read(p)? {
            if c.stage == Stage::Full && c.fits(p, case).is_ok() {
                return warm(case, &c, t0);
            }
        }
    }
    let lit = DeorbitCase {
        terms: Terms {
            shadow: false,
            ..case.terms
        },
        ..case.clone()
    };
    let s = solve_unshadowed(&lit)?;
    if s.status != Status::Converged {
        let why = format!(
            "without eclipses, before the shadow walk: {}",
            s.stop_reason.as_deref().unwrap_or("not converged")
        );
        return Ok(DeorbitSolution {
            status: Status::NotConverged(why.clone()),
            stop_reason: Some(why),
            ..s
        });
    }
    let t_walk = Instant::now();
    let start = Here {
        u: s.unknowns,
        flown: s.flown,
        residual: s.residual,
        norm: s.residual_norm,
        status: s.status,
        condition: 0.0,
    };
    let am = case.area_to_mass_m2_kg;
    let pair = (s.targets, s.active);
    let mut path = s.path;
    let mut stats = s.stats;
    let ocp_at = |h: Homotopy, v: f64| {
        let mut ocp = case.ocp(am);
        let m = &mut ocp.model;
        match h {
            Homotopy::Scale => m.shadow_scale = v,
            Homotopy::Depth => m.shadow_depth = v,
            Homotopy::SmoothDepth => {
                m.shadow_width = SMOOTH_WIDTH.0;
                m.shadow_depth = v;
            }
            Homotopy::SmoothWidth => m.shadow_width = 10f64.powf(v),
        }
        ocp
    };
    let walk_in = |h: Homotopy,
                   from: &Here,
                   (a, b, steps): (f64, f64, usize),
                   path: &mut Vec<PathStep>,
                   stats: &mut SolveStats| {
        let make = |v: f64| (ocp_at(h, v), pair.0, pair.1);
        let (here, at, stop) = walk(
            case,
            h.name(),
            a,
            b,
            steps,
            from.clone(),
            &make,
            &|u, _, _| *u,
            path,
            stats,
            deadline,
        )?;
        // A sharp depth walk whose final point ran into a shadow entry (where the walk
        // stalled, or where its walk in L_f past the fold did): the transfer that ends on
        // one of the next entries at the full depth, walked back.
        let past_entry = |from: &Here, path: &mut Vec<PathStep>, stats: &mut SolveStats| {
            let f = &from.flown;
            if h != Homotopy::Depth || !f.ends_lit() || Instant::now() >= deadline {
                return Ok(None);
            }
            end_before_entry(
                case,
                &ocp_at(h, b),
                pair,
                &from.u,
                f.entries(),
                path,
                stats,
                deadline,
            )
        };
        if stop.is_some() {
            if let Some(h2) = past_entry(&here, path, stats)? {
                return Ok::<_, Error>((h2, b, None));
            }
        }
        // A depth walk that stalled at a fold goes on in L_f with the depth an unknown.
        let depth = matches!(h, Homotopy::Depth | Homotopy::SmoothDepth);
        if depth && stop.is_some() && Instant::now() < deadline {
            let (h2, _, s2) = walk_past_fold(
                case,
                &ocp_at(h, at),
                pair,
                here.clone(),
                (at, b),
                h.fold_name(),
                path,
                stats,
                deadline,
            )?;
            if s2.is_none() {
                return Ok::<_, Error>((h2, b, None));
            }
            if let Some(h3) = past_entry(&h2, path, stats)? {
                return Ok::<_, Error>((h3, b, None));
            }
        }
        Ok((here, at, stop))
    };
    let (mut here, mut stop) = (start.clone(), None::<String>);
    for (k, route) in case.eclipse_route.sequence().iter().enumerate() {
        if k > 0 && (stop.is_none() || Instant::now() >= deadline) {
            break;
        }
        let unit = (0.0, 1.0, 1);
        (here, stop) = match route {
            EclipseRoute::Depth | EclipseRoute::Auto => {
                let (h, _, s) = walk_in(Homotopy::Depth, &start, unit, &mut path, &mut stats)?;
                (h, s)
            }
            EclipseRoute::Scale => {
                let (h, _, s) = walk_in(Homotopy::Scale, &start, unit, &mut path, &mut stats)?;
                (h, s)
            }
            EclipseRoute::Smoothed => {
                // The depth walked in at the widest smoothing, the width walked down (in
                // log10), then the sharp problem solved from the narrowest.
                let (w0, w1) = (SMOOTH_WIDTH.0.log10(), SMOOTH_WIDTH.1.log10());
                let (h, _, s) =
                    walk_in(Homotopy::SmoothDepth, &start, unit, &mut path, &mut stats)?;
                let (h, _, s) = match s {
                    None => walk_in(
                        Homotopy::SmoothWidth,
                        &h,
                        (w0, w1, SMOOTH_STEPS),
                        &mut path,
                        &mut stats,
                    )?,
                    s => (h, 0.0, s),
                };
                match s {
                    None => sharpen(case, am, pair, &h, &mut path, &mut stats)?,
                    s => (h, s),
                }
            }
        };
    }
    if stop.is_none() {
        here = descend(case, am, pair, here, &mut path, &mut stats, deadline)?;
    }
    let w = Writer {
        case,
        started: t_walk,
        wall_before_ms: s.stats.wall_ms,
    };
    w.save_if_converged(&here, stop.as_deref(), am, pair, &path, &stats)?;
    let wall = s.stats.wall_ms + t_walk.elapsed().as_secs_f64() * 1e3;
    Ok(finish(case.terms, here, pair, am, path, stats, wall, stop))
}

/// The sharp problem solved from the smoothed extremal `h` at the narrowest width (path
/// step `shadow_sharp`), with the reason when it does not converge.
fn sharpen(
    case: &DeorbitCase,
    am: f64,
    pair: (Targets, ActiveSet),
    h: &Here,
    path: &mut Vec<PathStep>,
    stats: &mut SolveStats,
) -> Result<(Here, Option<String>), Error> {
    let it0 = stats.iterations;
    let sharp = solve_at(&case.ocp(am), case, pair.0, pair.1, &h.u, stats)?;
    record(
        path,
        "shadow_sharp",
        1.0,
        &sharp,
        stats.iterations - it0,
        0.0,
        case,
    );
    let stop = (sharp.status != Status::Converged).then(|| {
        format!(
            "the sharp shadow did not converge from the smoothed extremal at width {:e} rad (|r| = {:.3e})",
            SMOOTH_WIDTH.1, sharp.norm
        )
    });
    Ok((sharp, stop))
}

/// Widest and narrowest width of the smoothed route's shadow (rad of the shadow
/// function, [`super::forces::GeoModel::shadow_width`]): at 0.05 rad the sunlight fades
/// over about 11 min of a GEO orbit, at 1e-5 rad over 0.1 s.
pub const SMOOTH_WIDTH: (f64, f64) = (0.05, 1e-5);
/// First steps of the width walk, from the widest to the narrowest (a factor 2.9 each).
const SMOOTH_STEPS: usize = 8;

/// The ways [`solve_deorbit_averaged`] brings the eclipses in: the sharp shadow's depth,
/// the smoothed shadow's depth then width, the sharp shadow's cone scale.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Homotopy {
    Depth,
    SmoothDepth,
    SmoothWidth,
    Scale,
}

impl Homotopy {
    /// Its path steps' parameter name.
    fn name(self) -> &'static str {
        match self {
            Homotopy::Depth => "shadow_depth",
            Homotopy::SmoothDepth => "smooth_shadow_depth",
            Homotopy::SmoothWidth => "smooth_shadow_width_log10",
            Homotopy::Scale => "shadow_scale",
        }
    }

    /// The path steps' name of its walk past a fold in `L_f` ([`walk_past_fold`]).
    fn fold_name(self) -> &'static str {
        match self {
            Homotopy::SmoothDepth => "smooth_shadow_depth_in_longitude",
            _ => "shadow_depth_in_longitude",
        }
    }
}

/// [`solve_deorbit_averaged`] without the shadow (module docs).
fn solve_unshadowed(case: &DeorbitCase) -> Result<DeorbitSolution, Error> {
    let t0 = Instant::now();
    let deadline = t0 + Duration::from_secs_f64(case.max_wall_s.clamp(0.0, 1e9));
    let resumed = match case.checkpoint.as_deref() {
        Some(p) => Checkpoint::load(p, case)?,
        None => None,
    };
    let route = AveragedRoute::default();
    if let Some(c) = resumed.as_ref().filter(|c| c.stage == Stage::Full) {
        return warm(case, c, t0);
    }
    let w = Writer {
        case,
        started: t0,
        wall_before_ms: resumed.as_ref().map_or(0.0, |c| c.stats.wall_ms),
    };
    let (mut path, mut stats) = match &resumed {
        Some(c) => (c.path.clone(), c.stats),
        None => (Vec::new(), SolveStats::default()),
    };
    let st = match &resumed {
        Some(c) => resume_averaged(case, &route, c, &mut path, &mut stats, deadline, &w)?,
        None => solve_averaged_cold(
            case,
            &route,
            &mut path,
            &mut stats,
            deadline,
            &mut |p, path, stats| w.on_step(p, path, stats),
        )?,
    };
    let am = st.area_to_mass_m2_kg;
    let (here, done) = full_from_averaged(
        &case.ocp(am),
        case,
        st.targets,
        st.active,
        &st.unknowns(),
        &mut path,
        &mut stats,
        deadline,
    )?;
    let stop = if st.stop.is_some() {
        // The averaged walk stopped short: the full problem was solved from where it got
        // to, at the targets it had reached, and the walk's reason stands.
        st.stop.clone()
    } else {
        match done {
            Some(_) => None,
            None => Some(format!(
                "the full shooting did not converge from the averaged extremal at any L_f offset tried (best |r| = {:.3e})",
                here.norm
            )),
        }
    };
    let pair = (st.targets, st.active);
    let here = match stop {
        None => descend(case, am, pair, here, &mut path, &mut stats, deadline)?,
        Some(_) => here,
    };
    w.save_if_converged(&here, stop.as_deref(), am, pair, &path, &stats)?;
    let wall = w.wall_before_ms + t0.elapsed().as_secs_f64() * 1e3;
    Ok(finish(
        case.terms,
        here,
        (st.targets, st.active),
        am,
        path,
        stats,
        wall,
        stop,
    ))
}
