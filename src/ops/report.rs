//! What a bake did, channel by channel, as data (the CLI writes it as JSON with `--report`).

use serde::Serialize;

/// The tool's version, as written into reports.
pub const VERSION: &str = env!("CARGO_PKG_VERSION");

/// Whether a channel was baked.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Status {
    /// Resampled and written.
    Baked,
    /// Left exactly as it was; see the reason.
    Skipped,
}

/// Why a channel was left alone, as a stable code (the message says it in words).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Reason {
    /// Not a translation channel (rotation, scale, weights or another pointer).
    NotTranslation,
    /// Excluded by `--animation` / `--node`.
    Filtered,
    /// STEP interpolation.
    Step,
    /// One key only.
    SingleKey,
    /// The path has zero length.
    ZeroLength,
    /// The path spans only `f32` rounding noise.
    BelowPrecision,
    /// The motion takes no time.
    ZeroDuration,
    /// The requested duration does not fit `f32` time.
    DurationOutOfRange,
    /// A resampled value or tangent does not fit `f32`.
    OutOfRange,
    /// The output would need more keys than one channel may have.
    TooManyKeys,
    /// The path's length overflows: coordinates too large to measure it.
    LengthOverflow,
    /// The motion lasts less than 1e-3 of a frame: its keys would collapse into one.
    Collapsed,
}

impl From<crate::math::reparam::Skip> for Reason {
    fn from(skip: crate::math::reparam::Skip) -> Self {
        use crate::math::reparam::Skip;
        match skip {
            Skip::Step => Reason::Step,
            Skip::SingleKey => Reason::SingleKey,
            Skip::ZeroLength => Reason::ZeroLength,
            Skip::BelowPrecision => Reason::BelowPrecision,
            Skip::ZeroDuration => Reason::ZeroDuration,
            Skip::DurationOutOfRange => Reason::DurationOutOfRange,
            Skip::TooManyKeys => Reason::TooManyKeys,
            Skip::OutOfRange => Reason::OutOfRange,
            Skip::LengthOverflow => Reason::LengthOverflow,
            Skip::Collapsed => Reason::Collapsed,
        }
    }
}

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
    pub follow: Vec<crate::ops::follow::FollowReport>,
}
