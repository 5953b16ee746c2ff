//! How a deorbit with eclipses brings them into the converged extremal without them
//! ([`super::averaged_solve`], `[problem] eclipse_route` of the case file).

/// The homotopy that brings the eclipses in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum EclipseRoute {
    /// [`EclipseRoute::Depth`]; when it stalls, [`EclipseRoute::Smoothed`]; when that
    /// stalls too, [`EclipseRoute::Scale`] (each from the extremal without eclipses).
    Auto,
    /// The sharp shadow's depth `d` walked from 0 to 1
    /// ([`super::forces::GeoModel::shadow_depth`]); where it stalls with the final point
    /// run into a shadow entry, the transfer that ends on a later entry at `d` = 1,
    /// walked back to the free final longitude ([`super::entry_end`]); where it stalls
    /// at a fold, `L_f` walked with `d` an unknown ([`super::depth_arc`]).
    Depth,
    /// A smoothed shadow ([`super::forces::GeoModel::shadow_width`]): its depth walked
    /// from 0 to 1 at the widest width, the width walked down to the narrowest, then the
    /// sharp problem solved from there.
    Smoothed,
    /// The sharp shadow cone's scale `σ` walked from 0 to 1
    /// ([`super::forces::GeoModel::shadow_scale`]).
    Scale,
}

impl EclipseRoute {
    /// The routes tried, in order.
    pub fn sequence(self) -> &'static [EclipseRoute] {
        match self {
            EclipseRoute::Auto => &[
                EclipseRoute::Depth,
                EclipseRoute::Smoothed,
                EclipseRoute::Scale,
            ],
            EclipseRoute::Depth => &[EclipseRoute::Depth],
            EclipseRoute::Smoothed => &[EclipseRoute::Smoothed],
            EclipseRoute::Scale => &[EclipseRoute::Scale],
        }
    }

    /// The case-file name.
    pub fn name(self) -> &'static str {
        match self {
            EclipseRoute::Auto => "auto",
            EclipseRoute::Depth => "depth",
            EclipseRoute::Smoothed => "smoothed",
            EclipseRoute::Scale => "scale",
        }
    }

    /// The route named `s` in a case file.
    pub fn parse(s: &str) -> Option<EclipseRoute> {
        [
            EclipseRoute::Auto,
            EclipseRoute::Depth,
            EclipseRoute::Smoothed,
            EclipseRoute::Scale,
        ]
        .into_iter()
        .find(|r| r.name() == s)
    }
}
