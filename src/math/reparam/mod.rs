//! Resampling a track so that it moves along the same path by arc length under a speed curve.
//!
//! For normalized time `τ = (t − t0)/(t1 − t0)`, the new position is `P(u(S(τ)·L))`: the point
//! reached after the fraction `S(τ)` of the path length `L`. Keys go on an fps grid from `t0`
//! with one exactly at `t1`, plus one at the time each corner of the path is reached, so that
//! a LINEAR source's polyline is followed exactly. Cubic output gets the exact derivative
//! `dP/dt = T̂ · L·S'(τ)/(t1 − t0)` as tangents, with separate in- and out-tangents at corners.
//!
//! Example: a LINEAR track with keys at 0, 1, 3 s over 1 + 3 units (speeds 1, 1.5 m/s) comes
//! back at constant speed: 4 units over 3 s, 1.33 m/s throughout, with its corner at 0.75 s.

mod fitted;
mod holds;
mod keys;
mod motion;
mod polyline;

use glam::Vec3;

use crate::math::arclen::{ArclenTable, DEFAULT_ACCURACY, Method};
use crate::math::curve::cubic::{Cubic, Side};
use crate::math::curve::path::Path;
use crate::math::speed::SpeedCurve;
use crate::math::track::{Interpolation, SpeedStats, Track, TrackError};
use crate::math::warp::TimeWarp;
use crate::text::short_number;

pub use holds::Holds;
pub(crate) use holds::{hold_keys, moving_stretches};
pub use keys::key_bound;
use keys::{Kind, refine_profile};
use motion::{CubicKey, Motion, Pace, Sample, fix_infinite_rates};

/// Default output key rate, keys per second.
pub const DEFAULT_FPS: f64 = 30.0;

/// Default tolerance of [`KeyMode::Fit`], as a fraction of the path length.
pub const DEFAULT_FIT_TOLERANCE: f64 = 1e-4;

/// Default bound of the arc-length error at each key as a fraction of the mean key spacing
/// (see [`ReparamOptions::spacing_accuracy`]): the spacing of consecutive keys then varies by
/// at most twice this from the arc length's error alone.
pub const DEFAULT_SPACING_ACCURACY: f64 = 1e-4;

/// Grid keys closer than this fraction of a frame to a corner key (or to `t1`) are merged into
/// it, so that already-baked input does not grow near-duplicate keys.
const MERGE_FRACTION: f64 = 1e-3;

/// LINEAR output: keys are added between grid keys until the straight interpolation of the
/// distance is within this of `S(τ)`, and (on curved paths) each chord's midpoint within this
/// fraction of the length of the true motion (a quarter of the 1e-3 the output is checked
/// against).
pub const LINEAR_TOLERANCE: f64 = 2.5e-4;

/// CUBICSPLINE output: keys are added between grid keys until the Hermite curve through them
/// is within this fraction of the path length of the true motion.
pub const CUBIC_TOLERANCE: f64 = 2.5e-5;

/// Most halvings of one key interval by the refinements above.
const MAX_REFINE: u32 = 12;

/// Most keys the refinements above may add to a channel beyond as many as its grid and corner
/// keys: so that [`key_bound`] bounds the output before any work is done.
pub const REFINE_EXTRA: usize = 1024;

/// Most keys one resampled channel may have (16 bytes each for LINEAR, 40 for CUBICSPLINE): a
/// channel that would need more (a huge time range at the fps asked) is skipped, not baked.
pub const MAX_KEYS: usize = 10_000_000;

/// Paths whose keys span fewer `f32` steps than this (at their largest coordinate) are rounding
/// noise rather than motion: resampled positions could not be stored to 1e-3 of their length.
pub const PRECISION_ULPS: f32 = 1024.0;

/// Interpolation of the written sampler.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum OutputInterpolation {
    /// LINEAR keys.
    #[default]
    Linear,
    /// CUBICSPLINE keys with exact tangents.
    Cubic,
}

/// How the new keys are chosen.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum KeyMode {
    /// A grid at the key rate, plus a key where each corner is reached (and, for CUBICSPLINE
    /// output, each source key), refined where the output would stray.
    #[default]
    Grid,
    /// The fewest keys such that the motion a viewer plays is within the tolerance of the exact
    /// motion at every time ([`crate::math::fit`]).
    Fit,
}

/// When the new motion ends.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub enum Timing {
    /// Keep the source's start and end times.
    #[default]
    Keep,
    /// Keep the start time; last this many seconds.
    Duration(f64),
    /// Keep the start time; travel at this mean speed (scene units per second), so the duration
    /// is `L / v`.
    Velocity(f64),
}

/// Options of [`reparameterize`]. Field names follow the command-line flags.
#[derive(Clone, Debug, PartialEq)]
pub struct ReparamOptions {
    /// The speed curve `S(τ)`.
    pub speed: SpeedCurve,
    /// Output keys per second (`> 0`).
    pub fps: f64,
    /// Output interpolation.
    pub interpolation: OutputInterpolation,
    /// Start and end time of the new motion.
    pub timing: Timing,
    /// Arc-length accuracy relative to the path length (`> 0`).
    pub accuracy: f64,
    /// How the arc-length table is built.
    pub method: Method,
    /// What happens to the source's holds (stretches that do not move).
    pub holds: Holds,
    /// How the keys are chosen.
    pub keys: KeyMode,
    /// With [`KeyMode::Fit`]: the largest distance (scene units) between the played and the exact
    /// motion at any time; `None` is [`DEFAULT_FIT_TOLERANCE`] of the path length.
    pub tolerance: Option<f64>,
    /// When set, the arc-length accuracy is also at most this fraction of the mean spacing of
    /// the grid's keys (the path length over `duration × fps`), so the spacing of many keys on
    /// one path does not jitter with the table's error. `None` (as when `--accuracy` is given)
    /// holds `accuracy` alone.
    pub spacing_accuracy: Option<f64>,
}

impl ReparamOptions {
    /// Why `skip` is the fault of these options (the caller's) rather than of the file's data,
    /// if it is: a duration or velocity asked for that does not fit `f32` time, makes the
    /// motion collapse or its corners collide, or (with a key rate other than
    /// [`DEFAULT_FPS`]) needs more than [`MAX_KEYS`] keys. The caller refuses the channel
    /// with this message instead of skipping it.
    pub(crate) fn refusal(&self, skip: Skip) -> Option<String> {
        let timed = self.timing != Timing::Keep;
        let asked = self.asked();
        match skip {
            Skip::Collapsed if timed && self.holds == Holds::Keep => Some(format!(
                "{asked} leaves the motion no time once the kept holds (--holds keep) have \
                 theirs, or makes it last less than 1e-3 of a frame"
            )),
            Skip::Collapsed if timed => Some(self.collapse_message()),
            Skip::DurationOutOfRange if timed => Some(format!(
                "{asked} puts the end of the motion out of the range of 32-bit float time"
            )),
            Skip::CornersCollide if timed => Some(format!(
                "{asked} makes two corners of the path fall on one 32-bit float time, so one \
                 would be cut; ask for a longer motion"
            )),
            Skip::ToleranceTooFine => Some(format!(
                "{} is finer than the motion can be fitted to: it would need more keys than \
                 the grid would write at {} fps (refined, the most --max-output allows for), \
                 or it is below what 32-bit floats store; ask for a larger tolerance or \
                 --keys grid",
                match self.tolerance {
                    Some(d) => format!("the tolerance asked for (--tolerance {})", short_number(d)),
                    None =>
                        "the default tolerance of --keys fit (1e-4 of the path length)".to_string(),
                },
                short_number(self.fps)
            )),
            Skip::TooManyKeys if timed || self.fps != DEFAULT_FPS => Some(format!(
                "{} makes the motion need more than 10,000,000 keys (the most one channel may \
                 have); ask for fewer keys per second or a shorter motion",
                if timed {
                    format!("{asked} at {} fps (--fps)", short_number(self.fps))
                } else {
                    format!("--fps {}", short_number(self.fps))
                }
            )),
            _ => None,
        }
    }

    /// The relative accuracy the arc-length table of `source` (along `path`) is built to:
    /// `accuracy`, and with `spacing_accuracy` at most that fraction of the mean grid spacing
    /// `L / (duration × fps)` (a velocity's duration taken from the path's length bound, at
    /// least its length), and with a fit's `tolerance` at most 5 % of it (over the length
    /// bound); never below 1e-12.
    fn table_accuracy(&self, source: &Source<'_>, path: &Path) -> f64 {
        let Some(fraction) = self.spacing_accuracy.filter(|f| *f > 0.0) else {
            return self.accuracy;
        };
        let duration = match self.timing {
            Timing::Keep => f64::from(source.end) - f64::from(source.start),
            Timing::Duration(d) => d,
            Timing::Velocity(v) => path.length_bound() / v,
        };
        let intervals = duration * self.fps;
        let mut accuracy = self.accuracy;
        if intervals > 1.0 && intervals.is_finite() {
            accuracy = accuracy.min((fraction / intervals).max(1e-12));
        }
        // A fit's tolerance is of the motion as computed: the table must be finer than it.
        if let (KeyMode::Fit, Some(d)) = (self.keys, self.tolerance) {
            let bound = path.length_bound();
            if bound > 0.0 {
                accuracy = accuracy.min((0.05 * d / bound).max(1e-12));
            }
        }
        accuracy
    }

    /// The timing asked for, naming its option: `--duration 1e-30 s`.
    fn asked(&self) -> String {
        match self.timing {
            Timing::Duration(d) => {
                format!("the duration asked for (--duration {} s)", short_number(d))
            }
            Timing::Velocity(v) => {
                format!(
                    "the velocity asked for (--velocity {} units/s)",
                    short_number(v)
                )
            }
            Timing::Keep => "the timing asked for".to_string(),
        }
    }

    /// Why a motion collapsed into one key when it is these options' duration or velocity (the
    /// caller's, not the file's) that made it last less than 1e-3 of a frame.
    pub(crate) fn collapse_message(&self) -> String {
        let asked = match self.timing {
            Timing::Duration(d) => format!("the duration asked for ({} s)", short_number(d)),
            Timing::Velocity(v) => {
                format!("the velocity asked for ({} units/s)", short_number(v))
            }
            Timing::Keep => "the timing asked for".to_string(),
        };
        format!(
            "{asked} makes the motion last less than 1e-3 of a frame at {} fps, so its keys \
             would collapse into one",
            short_number(self.fps)
        )
    }
}

impl Default for ReparamOptions {
    fn default() -> Self {
        ReparamOptions {
            speed: SpeedCurve::Constant,
            fps: DEFAULT_FPS,
            interpolation: OutputInterpolation::Linear,
            timing: Timing::Keep,
            accuracy: DEFAULT_ACCURACY,
            method: Method::Gauss,
            holds: Holds::default(),
            keys: KeyMode::Grid,
            tolerance: None,
            spacing_accuracy: Some(DEFAULT_SPACING_ACCURACY),
        }
    }
}

/// Why a track is left as it is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, thiserror::Error)]
#[serde(rename_all = "kebab-case")]
pub enum Skip {
    /// STEP interpolation jumps between keys: there is no path to move along.
    #[error("STEP interpolation jumps from key to key, so there is no path to move along")]
    Step,
    /// A single key never moves.
    #[error("a single key never moves")]
    SingleKey,
    /// Every key is at the same position.
    #[error("the path has zero length")]
    ZeroLength,
    /// The keys span less than [`PRECISION_ULPS`] `f32` steps of their own coordinates:
    /// rounding noise (e.g. a motion-capture bone that does not really move), which `f32`
    /// cannot store resampled to the requested accuracy.
    #[error("the path spans only f32 rounding noise (under 1024 ulps of its coordinates)")]
    BelowPrecision,
    /// All keys are at the same time, or the requested duration rounds to zero.
    #[error("the motion takes no time")]
    ZeroDuration,
    /// The requested duration (or length over velocity) does not fit in glTF's `f32` time.
    #[error("the requested duration does not fit in a 32-bit float")]
    DurationOutOfRange,
    /// A resampled position or tangent does not fit in `f32` (a path near the ends of its range,
    /// or a speed beyond it).
    #[error("the resampled positions or tangents do not fit in 32-bit floats")]
    OutOfRange,
    /// The output would need more than [`MAX_KEYS`] keys.
    #[error("the motion would need more than 10,000,000 keys at the fps asked")]
    TooManyKeys,
    /// The path's length is infinite or not a number: its coordinates are so large (near the
    /// end of the floating-point range) that their differences overflow.
    #[error("the path's length overflows: its coordinates are too large to measure it")]
    LengthOverflow,
    /// With [`KeyMode::Fit`], the motion would need more keys at the tolerance asked than the
    /// grid would write (refined), or cannot be brought within it where `f32` time cannot split
    /// an interval further: the tolerance is too fine for it.
    #[error("the tolerance asked for is finer than the motion can be fitted to")]
    ToleranceTooFine,
    /// Two corners of the path (or a corner and an end) at different places would be reached
    /// at one `f32` time, so one of them would be cut.
    #[error(
        "two corners of the path would be reached at one 32-bit float time, so one would be cut"
    )]
    CornersCollide,
    /// The motion lasts less than 1e-3 of a frame (e.g. key times a subnormal
    /// `f32` apart, or a duration of 1e-30 s): its keys would all collapse into one.
    #[error(
        "the motion lasts less than 1e-3 of a frame at the fps asked, so its keys would collapse \
         into one"
    )]
    Collapsed,
}

/// The result of [`reparameterize`].
#[derive(Clone, Debug, PartialEq)]
pub struct Reparameterized {
    /// The new track.
    pub track: Track,
    /// Path length `L` in scene units.
    pub length: f64,
    /// Achieved arc-length error relative to `L`: the table's error estimate plus the largest
    /// inversion residual at the written keys.
    pub arclen_error: f64,
    /// Number of corner keys added.
    pub corners: usize,
    /// Speed statistics of the source track (with its arc lengths from the same table).
    pub speed_before: SpeedStats,
    /// Speed statistics of the new track, as written.
    pub speed_after: SpeedStats,
    /// Arc length at each of the source's keys (the path's integer parameters), from the table.
    pub key_lengths: Vec<f64>,
    /// The time warp of the new motion: for each new time, the source time at the same point
    /// of the path, to re-time whatever moves with the node.
    pub warp: TimeWarp,
    /// The path parameter `u` of every key of the new track (exactly the integer `k` at the
    /// key of corner `k`), for what follows the motion (its orientation).
    pub params: Vec<f64>,
    /// The largest distance (scene units) between the motion as played and the exact motion,
    /// with the key values rounded to `f32`: with [`KeyMode::Fit`] measured at
    /// [`crate::math::fit::VERIFY_POINTS`] instants in every key interval; with the grid at its
    /// quarters (its intervals are a frame or less), from the written values, and only when
    /// speeds are measured (the report, `-v`: [`reparameterize`] always), else `None`.
    pub max_error: Option<f64>,
}

/// Resamples `track` along its own path by arc length under `options.speed`.
///
/// The result starts at the source's first key time and value and ends at its last value, at
/// the source's last key time (or as `options.timing` says); it passes through every corner of
/// the path (for LINEAR sources every key that is not on a straight line through its
/// neighbours). A stationary stretch (hold) is kept as `options.holds` says ([`Holds`]): with
/// `Pin` at its own (scaled) times, with `Keep` for its duration, each moving stretch between
/// holds resampled on its own, and the hold written as two keys at one position; with `Drop`
/// it has no length, so it takes no time: the motion passes it at the curve's speed. Holds are
/// dropped, whatever `options.holds` says, when a moving stretch between two holds takes no
/// time. A jump (two keys at one time) becomes part of the path.
///
/// Accuracy: at every key, the arc length travelled is `S(τ)·L` within `options.accuracy × L`
/// (before rounding positions to `f32`). Between keys LINEAR output follows chords; CUBICSPLINE
/// output follows the cubic Hermite through the keys' exact positions and derivatives.
///
/// # Errors
///
/// [`Skip`] when there is nothing to move along (STEP, one key, zero length) or no time to do
/// it in.
pub fn reparameterize(track: &Track, options: &ReparamOptions) -> Result<Reparameterized, Skip> {
    reparameterize_with(track, options, true, true)
}

/// [`reparameterize`], measuring the speed of the source and of the result
/// ([`Reparameterized::speed_before`] and `speed_after`) only when `stats`, and building the
/// time warp ([`Reparameterized::warp`]) only when `warp`: the stats cost a pass over both
/// tracks, the warp a copy of the whole path. Left out, they are [`SpeedStats::default`] and
/// an empty warp (of no motion, which must not be evaluated). Everything else is the same, to
/// the bit.
pub(crate) fn reparameterize_with(
    track: &Track,
    options: &ReparamOptions,
    stats: bool,
    warp: bool,
) -> Result<Reparameterized, Skip> {
    first_checks(track, options)?;
    if let Some(out) = polyline::constant_grid(track, options, stats, warp) {
        return out;
    }
    by_path(track, options, stats, warp)
}

/// What the checks of `resample` would find, told before the path and its table are built:
/// a file of many still or instant channels costs a pass over its keys, not a table each.
fn first_checks(track: &Track, options: &ReparamOptions) -> Result<(), Skip> {
    if track.interpolation() == Interpolation::Step {
        return Err(Skip::Step);
    }
    if track.len() < 2 {
        return Err(Skip::SingleKey);
    }
    if track.is_still() {
        return Err(Skip::ZeroLength);
    }
    if below_precision(track.values()) {
        return Err(Skip::BelowPrecision);
    }
    if options.timing == Timing::Keep && track.start() == track.end() {
        return Err(Skip::ZeroDuration);
    }
    Ok(())
}

/// [`reparameterize_with`] of a track that passed [`first_checks`], along its [`Path`]: every
/// case (the default one of a polyline too, which [`polyline::constant_grid`] takes faster).
fn by_path(
    track: &Track,
    options: &ReparamOptions,
    stats: bool,
    warp: bool,
) -> Result<Reparameterized, Skip> {
    let path = track.path();
    if let Some(out) = holds::by_stretch(track, &path, options, stats, warp) {
        let mut out = out?;
        if stats {
            out.speed_before = track
                .speed_stats_with(|k, _| out.key_lengths[k + 1] - out.key_lengths[k])
                .unwrap_or_default();
        }
        return Ok(out);
    }
    let corners = track.corner_keys(&path);
    let source = Source {
        path: &path,
        corners: &corners,
        vertices: track.values(),
        key_time: &|k| f64::from(track.times()[k]),
        start: track.start(),
        end: track.end(),
        stats,
        warp,
    };
    let mut out = resample(&source, options)?;
    if stats {
        out.speed_before = track
            .speed_stats_with(|k, _| out.key_lengths[k + 1] - out.key_lengths[k])
            .unwrap_or_default();
    }
    Ok(out)
}

/// Moves along `path` from its start to its end by arc length under `options.speed`, from
/// time `start` for as long as `options.timing` says (`Keep`, which has no source duration to
/// keep, takes one second per segment).
///
/// The path's corners (the keys where it turns, see [`Track::corner_keys`]) get keys of their
/// own, at exactly the path's positions there. The result's `speed_before` is left at zero: a
/// path alone has no timing to measure.
///
/// # Errors
///
/// As [`reparameterize`].
pub fn reparameterize_path(
    path: &Path,
    corners: &[usize],
    start: f32,
    options: &ReparamOptions,
) -> Result<Reparameterized, Skip> {
    let end = (f64::from(start) + path.end()) as f32;
    let vertices: Vec<Vec3> = (0..=path.segment_count())
        .map(|k| path.eval(k as f64).as_vec3())
        .collect();
    let source = Source {
        path,
        corners,
        vertices: &vertices,
        key_time: &|k| f64::from(start) + k as f64,
        start,
        end,
        stats: true,
        warp: true,
    };
    resample(&source, options)
}

/// What [`resample`] moves along: a path with the exact positions of its keys, and the time span
/// `Timing::Keep` keeps.
struct Source<'a> {
    path: &'a Path,
    corners: &'a [usize],
    /// The position of every key (one per segment, and the end), exactly as stored.
    vertices: &'a [Vec3],
    /// The source time of each key (for the warp).
    key_time: &'a dyn Fn(usize) -> f64,
    start: f32,
    end: f32,
    /// Whether the result's `speed_after` is measured.
    stats: bool,
    /// Whether the result's warp is built (else it is empty).
    warp: bool,
}

/// The steps of both entry points: measure the path, time the motion, place its keys, build
/// the track (refined where it would stray from the true motion between keys).
fn resample(source: &Source<'_>, options: &ReparamOptions) -> Result<Reparameterized, Skip> {
    let path = source.path;
    let n = path.segment_count() + 1;
    let table = ArclenTable::new(path, options.method, options.table_accuracy(source, path));
    let length = table.length();
    if !length.is_finite() {
        return Err(Skip::LengthOverflow);
    }
    if !(length > 0.0) {
        return Err(Skip::ZeroLength);
    }
    let vertices = source.vertices;
    if below_precision(vertices) {
        return Err(Skip::BelowPrecision);
    }
    let span = Span::new(source.start, source.end, options, length, n)?;
    let speed = &options.speed;
    let motion = Motion {
        path,
        table: &table,
        speed,
        t0: span.t0,
        duration: span.duration,
        length,
    };
    let cubic = options.interpolation == OutputInterpolation::Cubic;
    // CUBICSPLINE output gets a key where each source key of a curved stretch is reached: the
    // path is C1 but not C2 there, so no one Hermite curve fits across it.
    let reach = if cubic {
        smooth_joins(path, source.corners)
    } else {
        Vec::new()
    };
    let (keys, max_error, mut budget) = match options.keys {
        KeyMode::Grid => {
            let (mut keys, mut budget) = keys::schedule(
                span.t0,
                span.t1,
                span.duration,
                options.fps,
                source.corners,
                &reach,
                &table,
                length,
                speed,
            )?;
            if !cubic {
                keys = refine_profile(keys, speed, span.t0, span.duration, &mut budget);
            }
            (keys, None, budget)
        }
        KeyMode::Fit => {
            let (keys, error) =
                fitted::fit_keys(&motion, source.corners, &reach, &span, options, vertices)?;
            (keys, Some(error), 0)
        }
    };
    let refine = options.keys == KeyMode::Grid;
    let straight = !refine || path.segments().iter().all(Cubic::is_line);
    let (built, residual) = if options.interpolation == OutputInterpolation::Linear && straight {
        // Nothing to refine: the keys go straight into the track's lists.
        placed_linear(&motion, &keys, vertices)
    } else {
        let (samples, residual) = place(&motion, &keys, vertices);
        let built = match options.interpolation {
            OutputInterpolation::Linear => linear_track(&motion, samples, &mut budget, refine),
            OutputInterpolation::Cubic => cubic_track(&motion, samples, &mut budget, refine),
        };
        (built, residual)
    };
    let mut out = finish(built, residual, &table, length, n, source.corners.len())?;
    if source.stats {
        out.speed_after = out.track.speed_stats();
    }
    // The grid's error is measured for the report only, as the speeds are.
    let max_error = if options.keys == KeyMode::Grid && source.stats {
        Some(fitted::grid_error(&motion, &keys, &out.track))
    } else {
        max_error
    };
    if source.warp {
        out.warp = TimeWarp::new(
            path.clone(),
            table,
            speed.clone(),
            span.t0,
            span.duration,
            length,
            (0..n).map(source.key_time).collect(),
            1.0 / options.fps,
        );
    }
    out.max_error = max_error;
    Ok(out)
}

/// The result of a resampling from the track it built (with the residual of placing its keys,
/// and of refining them when it did) along a path of `keys` keys and `corners` corners: refused
/// when a value overflowed `f32` or every key collapsed into one time. No speeds, no warp and
/// no `max_error` yet.
#[allow(clippy::type_complexity, reason = "what linear_track returns")]
fn finish(
    built: Result<(Track, Option<f64>, Vec<f64>), TrackError>,
    residual: f64,
    table: &ArclenTable,
    length: f64,
    keys: usize,
    corners: usize,
) -> Result<Reparameterized, Skip> {
    // Keys are strictly increasing and counted per interpolation by construction; a value or
    // tangent can still overflow f32 on a path near the ends of its range.
    let (track, refined, params) = built.map_err(|_| Skip::OutOfRange)?;
    let residual = refined.map_or(residual, |r| residual.max(r));
    if track.len() < 2 || track.start() == track.end() {
        return Err(Skip::Collapsed);
    }
    Ok(Reparameterized {
        track,
        length,
        arclen_error: (table.error() + residual) / length,
        corners,
        speed_before: SpeedStats::default(),
        speed_after: SpeedStats::default(),
        key_lengths: (0..keys).map(|k| table.arclen_at_key(k)).collect(),
        warp: TimeWarp::default(),
        params,
        max_error: None,
    })
}

/// The interior keys of `path` that are not `corners` but join a curved segment: where a
/// spline is C1 but not C2.
fn smooth_joins(path: &Path, corners: &[usize]) -> Vec<usize> {
    let segments = path.segments();
    (1..segments.len())
        .filter(|&k| !(segments[k - 1].is_line() && segments[k].is_line()))
        .filter(|k| corners.binary_search(k).is_err())
        .collect()
}

/// When the new motion starts and ends, as stored (time is `f32` in glTF).
pub(super) struct Span {
    t0: f64,
    t1: f64,
    duration: f64,
}

impl Span {
    /// The time span of a motion from `start` (to `end` with `Timing::Keep`) along a path of
    /// `length` and `keys` keys, as `options` ask.
    fn new(
        start: f32,
        end: f32,
        options: &ReparamOptions,
        length: f64,
        keys: usize,
    ) -> Result<Span, Skip> {
        let t0 = f64::from(start);
        let t1_f32 = match options.timing {
            Timing::Keep => end,
            Timing::Duration(d) => (t0 + d) as f32,
            Timing::Velocity(v) => (t0 + length / v) as f32,
        };
        // The duration as stored: time is f32 in glTF.
        let duration = f64::from(t1_f32) - t0;
        if !duration.is_finite() {
            return Err(Skip::DurationOutOfRange);
        }
        if !(duration > 0.0) {
            return Err(Skip::ZeroDuration);
        }
        // Every key would merge into the start key: there is no motion left to write.
        let frame = 1.0 / options.fps;
        if duration < MERGE_FRACTION * frame {
            return Err(Skip::Collapsed);
        }
        if duration * options.fps + keys as f64 > MAX_KEYS as f64 {
            return Err(Skip::TooManyKeys);
        }
        Ok(Span {
            t0,
            t1: f64::from(t1_f32),
            duration,
        })
    }
}

/// The sample of every key: its time as stored, τ, the arc length it should reach and the path
/// parameter there (by one sorted inversion), and its position: the source's own vertices at
/// the start, the end and the corners, exactly. Also returns the inversion's residual.
fn place(motion: &Motion<'_>, keys: &[(f64, Kind)], vertices: &[Vec3]) -> (Vec<Sample>, f64) {
    let mut samples = Vec::with_capacity(keys.len());
    let residual = place_each(motion, keys, vertices, |sample| samples.push(sample));
    (samples, residual)
}

/// [`place`] and [`linear_track`] of a motion that is not refined: the LINEAR track of the
/// samples, and their path parameters, without the list of samples between.
#[allow(
    clippy::type_complexity,
    reason = "the residual, and what linear_track returns"
)]
fn placed_linear(
    motion: &Motion<'_>,
    keys: &[(f64, Kind)],
    vertices: &[Vec3],
) -> (Result<(Track, Option<f64>, Vec<f64>), TrackError>, f64) {
    let path = motion.path;
    placed_linear_along(
        motion.pace(),
        |u| path.eval(u).as_vec3(),
        path.end(),
        keys,
        vertices,
    )
}

/// [`placed_linear`] of a motion whose path is at `along(u)`, over `[0, end]`: the path's own
/// evaluation, or the same arithmetic from the vertices of a polyline.
#[allow(
    clippy::type_complexity,
    reason = "the residual, and what linear_track returns"
)]
fn placed_linear_along(
    pace: Pace<'_>,
    along: impl Fn(f64) -> Vec3,
    end: f64,
    keys: &[(f64, Kind)],
    vertices: &[Vec3],
) -> (Result<(Track, Option<f64>, Vec<f64>), TrackError>, f64) {
    let mut times = Vec::with_capacity(keys.len());
    let mut values = Vec::with_capacity(keys.len());
    let mut params = Vec::with_capacity(keys.len());
    let residual = place_each_along(pace, along, end, keys, vertices, |k| {
        times.push(k.time);
        values.push(k.value);
        params.push(k.u);
    });
    let track = Track::linear(times, values).map(|track| (track, None, params));
    (track, residual)
}

/// The samples of [`place`], handed to `sink` in key order; returns the residual.
fn place_each(
    motion: &Motion<'_>,
    keys: &[(f64, Kind)],
    vertices: &[Vec3],
    sink: impl FnMut(Sample),
) -> f64 {
    let path = motion.path;
    let along = |u| path.eval(u).as_vec3();
    place_each_along(motion.pace(), along, path.end(), keys, vertices, sink)
}

/// [`place_each`] along `along` over `[0, end]` (see [`placed_linear_along`]).
fn place_each_along(
    motion: Pace<'_>,
    along: impl Fn(f64) -> Vec3,
    end: f64,
    keys: &[(f64, Kind)],
    vertices: &[Vec3],
    mut sink: impl FnMut(Sample),
) -> f64 {
    let (t0, duration, length) = (motion.t0, motion.duration, motion.length);
    let last = vertices.len() - 1;
    // One pass over the keys: every length is inverted in key order (non-decreasing), from
    // the place the previous one was found.
    let mut hint = 0;
    let mut residual: f64 = 0.0;
    // A chord table's inverse is exact (no residual) and its hint only speeds the search: the
    // keys placed at source keys need no inversion.
    let exact = matches!(motion.table, ArclenTable::Chord(_));
    for &(t, kind) in keys {
        let time = t as f32;
        let tau = ((f64::from(time) - t0) / duration).clamp(0.0, 1.0);
        let (s, u, value) = match kind {
            Kind::Grid => {
                let s = motion.speed.eval(tau) * length;
                let (u, r) = motion.table.inv_arclen_residual(s, &mut hint);
                residual = residual.max(r);
                (s, u, along(u))
            }
            Kind::Start => (0.0, 0.0, vertices[0]),
            Kind::End => (length, end, vertices[last]),
            Kind::Corner(k) => (motion.table.arclen_at_key(k), k as f64, vertices[k]),
        };
        if kind != Kind::Grid && !exact {
            let (_, r) = motion.table.inv_arclen_residual(s, &mut hint);
            residual = residual.max(r);
        }
        sink(Sample {
            time,
            tau,
            s,
            u,
            value,
        });
    }
    residual
}

/// LINEAR output: chords of a straight path lie on it; on a curved one, keys are added where a
/// chord's midpoint strays from the true motion. Also returns the refinement's residual, if it
/// refined, and the keys' path parameters.
fn linear_track(
    motion: &Motion<'_>,
    samples: Vec<Sample>,
    budget: &mut usize,
    refine: bool,
) -> Result<(Track, Option<f64>, Vec<f64>), TrackError> {
    let (samples, residual) = if !refine || motion.path.segments().iter().all(Cubic::is_line) {
        (samples, None)
    } else {
        let (refined, r) = motion.refine_linear(samples, budget);
        (refined, Some(r))
    };
    // One pass over the samples for the three lists.
    let mut times = Vec::with_capacity(samples.len());
    let mut values = Vec::with_capacity(samples.len());
    let mut params = Vec::with_capacity(samples.len());
    for k in &samples {
        times.push(k.time);
        values.push(k.value);
        params.push(k.u);
    }
    Ok((Track::linear(times, values)?, residual, params))
}

/// CUBICSPLINE output: tangents from the exact derivative, keys added where the Hermite curve
/// strays from the true motion. Also returns the refinement's residual and the keys' path
/// parameters.
fn cubic_track(
    motion: &Motion<'_>,
    samples: Vec<Sample>,
    budget: &mut usize,
    refine: bool,
) -> Result<(Track, Option<f64>, Vec<f64>), TrackError> {
    let mut keys: Vec<CubicKey> = samples.iter().map(|k| motion.cubic_key(*k)).collect();
    let (keys, residual) = if refine {
        fix_infinite_rates(&mut keys);
        motion.refine_cubic(keys, budget)
    } else {
        // Fitted keys: where S' is infinite, the speed the fit assumed (`Motion::state`).
        let hint = std::cell::Cell::new(0);
        for key in &mut keys {
            if !key.rate.is_finite() {
                let side = if key.sample.tau < 0.5 {
                    Side::After
                } else {
                    Side::Before
                };
                let t = f64::from(key.sample.time);
                let (_, u) = motion.position(t, &hint);
                key.rate = motion.velocity(t, u, side).length();
            }
        }
        (keys, 0.0)
    };
    let times = keys.iter().map(|k| k.sample.time).collect();
    let values = keys.iter().map(|k| k.sample.value).collect();
    let ins = keys.iter().map(CubicKey::in_tangent).collect();
    let outs = keys.iter().map(CubicKey::out_tangent).collect();
    let params = keys.iter().map(|k| k.sample.u).collect();
    Ok((
        Track::cubic(times, values, ins, outs)?,
        Some(residual),
        params,
    ))
}

/// Whether the extent of `values` is under [`PRECISION_ULPS`] `f32` steps of their largest
/// coordinate.
pub(crate) fn below_precision(values: &[Vec3]) -> bool {
    let (lo, hi) = values.iter().fold(
        (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY)),
        |(lo, hi), v| (lo.min(*v), hi.max(*v)),
    );
    let largest = lo.abs().max(hi.abs()).max_element();
    (hi - lo).length() < PRECISION_ULPS * f32::EPSILON * largest
}

#[cfg(test)]
mod fit_tests;
#[cfg(test)]
mod tests;
