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
use super::cold::{finish, record, solve_at, walk, DeorbitCase, DeorbitSolution, Here, PathStep};
use super::deorbit::{ActiveSet, Targets, Unknowns};
use super::descent::descend;
use super::forces::Terms;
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
/// counts, the earlier path kept.
fn warm(case: &DeorbitCase, c: &Checkpoint, t0: Instant) -> Result<DeorbitSolution, Error> {
    let am = case.area_to_mass_m2_kg;
    let mut stats = SolveStats::default();
    let mut path = c.path.clone();
    let h = solve_at(
        &case.ocp(am),
        case,
        c.targets,
        c.active,
        &c.unknowns,
        &mut stats,
    )?;
    record(&mut path, "warm_full", am, &h, stats.iterations, 0.0, case);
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
/// eclipsed solutions from the non-eclipsed ones. The eclipses are then brought in by the
/// full shooting walked in the shadow's depth `d` from 0 to 1
/// ([`super::forces::GeoModel::shadow_depth`]; path steps `shadow_depth`, the first step
/// straight to 1, halved on a failure): the whole cone from the first step, its
/// boundaries crossed with no effect at `d = 0`, the jumps growing with `d`. When that
/// walk stalls short of the budget, it is walked again from the same start in the cone's
/// scale `σ` ([`super::forces::GeoModel::shadow_scale`], steps `shadow_scale`), which
/// grows the eclipses from nothing instead (it stalls where an eclipse appears grazing:
/// the 2018 summer case at `σ` 0.5864, whose depth walk goes through). A checkpoint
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
    let walk_in = |h: Homotopy, path: &mut Vec<PathStep>, stats: &mut SolveStats| {
        let make = |v: f64| {
            let mut ocp = case.ocp(am);
            match h {
                Homotopy::Scale => ocp.model.shadow_scale = v,
                Homotopy::Depth => ocp.model.shadow_depth = v,
            }
            (ocp, pair.0, pair.1)
        };
        let name = match h {
            Homotopy::Scale => "shadow_scale",
            Homotopy::Depth => "shadow_depth",
        };
        let start = start.clone();
        walk(
            case,
            name,
            0.0,
            1.0,
            1,
            start,
            &make,
            &|u, _, _| *u,
            path,
            stats,
            deadline,
        )
    };
    let (mut here, _, mut stop) = walk_in(Homotopy::Depth, &mut path, &mut stats)?;
    if stop.is_some() && Instant::now() < deadline {
        (here, _, stop) = walk_in(Homotopy::Scale, &mut path, &mut stats)?;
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

/// The two ways [`solve_deorbit_averaged`] brings the eclipses in.
#[derive(Clone, Copy)]
enum Homotopy {
    Scale,
    Depth,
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
