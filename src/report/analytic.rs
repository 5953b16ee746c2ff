//! `analytic --json`: the Section 3 report of seed 002 for one orbit.

use serde::Serialize;

use crate::analytic::AnalyticReport;

/// `smartdust analytic --json`: every field of [`AnalyticReport`] plus `status` and
/// `command`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AnalyticJson<'a> {
    pub status: &'static str,
    pub command: &'static str,
    #[serde(flatten)]
    pub report: &'a AnalyticReport,
}

impl<'a> AnalyticJson<'a> {
    pub fn new(report: &'a AnalyticReport) -> Self {
        Self {
            status: "computed",
            command: "analytic",
            report,
        }
    }
}
