//! Where the sail (flat plate) normal points.
//!
//! [`Attitude`] is an enum with an open end: [`Attitude::Law`] holds any [`AttitudeLaw`],
//! which is how steering laws (McInnes' locally optimal law, 000's drag-aware choice, ...)
//! plug into the engine without the engine knowing them.

use super::Environment;
use crate::model::vec3::{cross, dot, rtn, unit, V3};
use std::sync::Arc;

/// A frame in which fixed cone and clock angles are given.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum AttitudeFrame {
    /// 000's sunlight frame: `x̂ = ŝ` (Sun → sail), `ŷ = ẑ_I × ŝ` (normalised), `ẑ = x̂ × ŷ`.
    Sunlight,
    /// RTN / LVLH: `x̂ = r̂`, `ŷ = t̂ = ŵ × r̂`, `ẑ = ŵ = ĥ`.
    Rtn,
    /// 000's velocity frame: `x̂ = v̂`, `ẑ = ĥ`, `ŷ = ẑ × x̂`.
    Velocity,
}

impl AttitudeFrame {
    pub fn name(self) -> &'static str {
        match self {
            AttitudeFrame::Sunlight => "sunlight",
            AttitudeFrame::Rtn => "rtn",
            AttitudeFrame::Velocity => "velocity",
        }
    }

    /// The frame's unit vectors (inertial) at `(r, v)` with sunlight direction `s_hat`.
    pub fn basis(self, s_hat: &V3, r: &V3, v: &V3) -> [V3; 3] {
        match self {
            AttitudeFrame::Sunlight => {
                let mut y = cross(&[0.0, 0.0, 1.0], s_hat);
                if dot(&y, &y) < 1e-24 {
                    // Sunlight along the pole: any ŷ ⟂ ŝ will do.
                    y = [0.0, 1.0, 0.0];
                }
                let y = unit(&y);
                [*s_hat, y, cross(s_hat, &y)]
            }
            AttitudeFrame::Rtn => rtn(r, v),
            AttitudeFrame::Velocity => {
                let x = unit(v);
                let z = unit(&cross(r, v));
                [x, cross(&z, &x), z]
            }
        }
    }
}

/// A steering law: the unit sail normal at an evaluation.
pub trait AttitudeLaw: Send + Sync + std::fmt::Debug {
    fn name(&self) -> &'static str;
    /// Unit normal (inertial). `env.normal` is not yet set when this is called.
    fn normal(&self, env: &Environment, s_hat: &V3, r: &V3, v: &V3) -> V3;
    /// Work and regime counts since the law was built (`name`, count), for reports.
    fn counts(&self) -> Vec<(&'static str, u64)> {
        Vec::new()
    }
    /// The normal and, for a law that also steers an engine (003's SEP along the primer),
    /// the unit thrust direction. `env.normal` and `env.thrust_dir` are not yet set.
    fn steer(&self, env: &Environment, s_hat: &V3, r: &V3, v: &V3) -> (V3, Option<V3>) {
        (self.normal(env, s_hat, r, v), None)
    }
}

/// The attitude of a run.
#[derive(Debug, Clone)]
pub enum Attitude {
    /// `n̂ = ŝ`, the sail face-on to the Sun (cone angle 0).
    SunPointing,
    /// Fixed cone `α` and clock `δ` in a frame, 000 eq (1):
    /// `n̂ = cos α x̂ + sin α sin δ ŷ + sin α cos δ ẑ`.
    Fixed {
        cone_rad: f64,
        clock_rad: f64,
        frame: AttitudeFrame,
    },
    /// Any steering law.
    Law(Arc<dyn AttitudeLaw>),
}

impl Attitude {
    pub fn name(&self) -> String {
        match self {
            Attitude::SunPointing => "sun_pointing".into(),
            Attitude::Fixed {
                cone_rad,
                clock_rad,
                frame,
            } => format!(
                "fixed (cone {:.4}°, clock {:.4}°, {} frame)",
                cone_rad.to_degrees(),
                clock_rad.to_degrees(),
                frame.name()
            ),
            Attitude::Law(l) => l.name().into(),
        }
    }

    /// A law's work and regime counts (empty for the built-in attitudes).
    pub fn counts(&self) -> Vec<(&'static str, u64)> {
        match self {
            Attitude::Law(l) => l.counts(),
            _ => Vec::new(),
        }
    }

    /// Unit normal at `(r, v)` with sunlight direction `s_hat` (Sun → sail).
    pub fn normal(&self, env: &Environment, s_hat: &V3, r: &V3, v: &V3) -> V3 {
        match self {
            Attitude::SunPointing => *s_hat,
            Attitude::Fixed {
                cone_rad,
                clock_rad,
                frame,
            } => {
                let b = frame.basis(s_hat, r, v);
                let (sa, ca) = cone_rad.sin_cos();
                let (sd, cd) = clock_rad.sin_cos();
                let c = [ca, sa * sd, sa * cd];
                crate::model::vec3::combine(&b, &c)
            }
            Attitude::Law(l) => l.normal(env, s_hat, r, v),
        }
    }

    /// [`Attitude::normal`] and the law's thrust direction (`None` but for a law that
    /// steers an engine).
    pub fn steer(&self, env: &Environment, s_hat: &V3, r: &V3, v: &V3) -> (V3, Option<V3>) {
        match self {
            Attitude::Law(l) => l.steer(env, s_hat, r, v),
            other => (other.normal(env, s_hat, r, v), None),
        }
    }
}
