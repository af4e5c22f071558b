//! What a bake did, channel by channel, as data (the CLI writes it as JSON with `--report`).

use serde::Serialize;

use crate::ops::follow::FollowReport;
use crate::ops::report::{Reason, Status};

/// One channel's line of the report.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ChannelReport {
    /// Animation index.
    pub animation: usize,
    /// Animation name, if any.
    pub animation_name: Option<String>,
    /// Channel index within the animation.
    pub channel: usize,
    /// Target node index, if any.
    pub node: Option<usize>,
    /// Target node name, if any.
    pub node_name: Option<String>,
    /// Animated property (`translation`, `rotation`, … or a pointer).
    pub target: String,
    /// Baked or skipped.
    pub status: Status,
    /// Why it was skipped.
    pub reason: Option<Reason>,
    /// The reason in words.
    pub message: Option<String>,
    /// Interpolation of the source sampler.
    pub interpolation_in: String,
    /// Interpolation written.
    pub interpolation_out: Option<String>,
    /// Keys in the source sampler.
    pub keys_in: Option<usize>,
    /// Keys written.
    pub keys_out: Option<usize>,
    /// Source start time, seconds.
    pub t0_in: Option<f32>,
    /// Source end time, seconds.
    pub t1_in: Option<f32>,
    /// Written start time, seconds.
    pub t0_out: Option<f32>,
    /// Written end time, seconds.
    pub t1_out: Option<f32>,
    /// Path length in scene units.
    pub path_length: Option<f64>,
    /// Speed coefficient of variation of the source sampler.
    pub speed_cv_before: Option<f64>,
    /// Speed coefficient of variation of the written sampler.
    pub speed_cv_after: Option<f64>,
    /// Estimated arc-length error relative to the path length.
    pub arclen_error: Option<f64>,
    /// Corner keys added so the path is followed exactly.
    pub corner_keys: Option<usize>,
    /// Name of the animation written (with `--keep-original`, the `.baked` copy).
    pub written_to: Option<String>,
}

/// Totals over a report's channels.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct Totals {
    /// Channels in the file.
    pub channels: usize,
    /// Channels baked.
    pub baked: usize,
    /// Channels skipped.
    pub skipped: usize,
    /// Source keys of the baked channels.
    pub keys_in: usize,
    /// Written keys of the baked channels.
    pub keys_out: usize,
    /// Largest arc-length error estimate over the baked channels.
    pub max_arclen_error: f64,
    /// Replaced accessors whose slots were reused.
    pub accessors_reused: usize,
    /// Bytes of replaced data removed from the buffers.
    pub bytes_removed: usize,
}

/// The report of one bake.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Report {
    /// `arcbake`.
    pub tool: &'static str,
    /// The tool's version.
    pub version: &'static str,
    /// Speed curve used.
    pub speed: String,
    /// One line per channel, in file order.
    pub channels: Vec<ChannelReport>,
    /// Totals.
    pub totals: Totals,
    /// Things worth knowing that are not errors (e.g. kept data).
    pub notes: Vec<String>,
    /// Movers baked along spline nodes.
    pub follow: Vec<FollowReport>,
}
