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

use glam::{DVec3, Vec3};

use crate::math::arclen::{ArclenTable, DEFAULT_ACCURACY, Method};
use crate::math::curve::cubic::{Cubic, Side};
use crate::math::curve::path::Path;
use crate::math::speed::SpeedCurve;
use crate::math::track::{Interpolation, SpeedStats, Track};
use crate::text::short_number;

/// Default output key rate, keys per second.
pub const DEFAULT_FPS: f64 = 30.0;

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
}

impl ReparamOptions {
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
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
enum Kind {
    Grid,
    Corner(usize),
    Start,
    End,
}

impl Kind {
    fn priority(self) -> u8 {
        match self {
            Kind::Grid => 0,
            Kind::Corner(_) => 1,
            Kind::Start | Kind::End => 2,
        }
    }
}

/// Resamples `track` along its own path by arc length under `options.speed`.
///
/// The result starts at the source's first key time and value and ends at its last value, at
/// the source's last key time (or as `options.timing` says); it passes through every corner of
/// the path (for LINEAR sources every key that is not on a straight line through its
/// neighbours). A stationary stretch (hold) has no length, so it takes no time: the motion
/// passes it at the curve's speed. A jump (two keys at one time) becomes part of the path.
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
    if track.interpolation() == Interpolation::Step {
        return Err(Skip::Step);
    }
    if track.len() < 2 {
        return Err(Skip::SingleKey);
    }
    // What the checks of `resample` would find, told before the path and its table are built:
    // a file of many still or instant channels costs a pass over its keys, not a table each.
    if track.is_still() {
        return Err(Skip::ZeroLength);
    }
    if below_precision(track.values()) {
        return Err(Skip::BelowPrecision);
    }
    if options.timing == Timing::Keep && track.start() == track.end() {
        return Err(Skip::ZeroDuration);
    }
    let path = track.path();
    let corners = track.corner_keys(&path);
    let values = track.values();
    let source = Source {
        path: &path,
        corners: &corners,
        vertex: &|k| values[k],
        start: track.start(),
        end: track.end(),
    };
    let mut out = resample(&source, options)?;
    out.speed_before = track
        .speed_stats_with(|k, _| out.key_lengths[k + 1] - out.key_lengths[k])
        .unwrap_or_default();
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
    let source = Source {
        path,
        corners,
        vertex: &|k| path.eval(k as f64).as_vec3(),
        start,
        end,
    };
    resample(&source, options)
}

/// What [`resample`] moves along: a path with the exact positions of its keys, and the time span
/// `Timing::Keep` keeps.
struct Source<'a> {
    path: &'a Path,
    corners: &'a [usize],
    vertex: &'a dyn Fn(usize) -> Vec3,
    start: f32,
    end: f32,
}

fn resample(source: &Source<'_>, options: &ReparamOptions) -> Result<Reparameterized, Skip> {
    let path = source.path;
    let n = path.segment_count() + 1;
    let table = ArclenTable::new(path, options.method, options.accuracy);
    let length = table.length();
    if !length.is_finite() {
        return Err(Skip::LengthOverflow);
    }
    if !(length > 0.0) {
        return Err(Skip::ZeroLength);
    }
    let vertices: Vec<Vec3> = (0..n).map(source.vertex).collect();
    if below_precision(&vertices) {
        return Err(Skip::BelowPrecision);
    }
    let t0 = f64::from(source.start);
    let t1_f32 = match options.timing {
        Timing::Keep => source.end,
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
    let t1 = f64::from(t1_f32);
    let speed = &options.speed;
    let frame = 1.0 / options.fps;
    let merge = MERGE_FRACTION * frame;
    // Every key would merge into the start key: there is no motion left to write.
    if duration < merge {
        return Err(Skip::Collapsed);
    }
    if duration * options.fps + n as f64 > MAX_KEYS as f64 {
        return Err(Skip::TooManyKeys);
    }

    // Candidate keys: start, fps grid, corners, end.
    let mut keys: Vec<(f64, Kind)> = Vec::with_capacity((duration * options.fps) as usize + 2);
    keys.push((t0, Kind::Start));
    for i in 1.. {
        let t = t0 + i as f64 * frame;
        if t >= t1 - merge {
            break;
        }
        keys.push((t, Kind::Grid));
    }
    let corner_keys = source.corners;
    let mut corner_times = Vec::with_capacity(corner_keys.len());
    for &k in corner_keys {
        let sigma = table.arclen_at_key(k) / length;
        if sigma <= 0.0 || sigma >= 1.0 {
            continue;
        }
        let tau = speed.inverse(sigma);
        corner_times.push((t0 + tau * duration, Kind::Corner(k)));
    }
    keys.push((t1, Kind::End));
    merge_sorted(&mut keys, corner_times);
    let mut keys = dedupe(keys, merge);
    // The keys refinement may add: as many again as the grid and corners, plus a few.
    let mut budget = (keys.len() + REFINE_EXTRA).min(MAX_KEYS.saturating_sub(keys.len()));
    if options.interpolation == OutputInterpolation::Linear {
        keys = refine_profile(keys, speed, t0, duration, &mut budget);
    }

    // Times as stored, then τ, the arc length and the path parameter of every key.
    let tau_of = |t: f32| ((f64::from(t) - t0) / duration).clamp(0.0, 1.0);
    let times: Vec<f32> = keys.iter().map(|&(t, _)| t as f32).collect();
    let targets: Vec<f64> = keys
        .iter()
        .zip(&times)
        .map(|(&(_, kind), &t)| match kind {
            Kind::Start => 0.0,
            Kind::End => length,
            Kind::Corner(k) => table.arclen_at_key(k),
            Kind::Grid => speed.eval(tau_of(t)) * length,
        })
        .collect();
    let mut params = Vec::new();
    let mut residual = table.inv_arclen_all(&targets, &mut params);
    let samples: Vec<Sample> = keys
        .iter()
        .zip(times.iter().zip(targets.iter().zip(&params)))
        .map(|(&(_, kind), (&time, (&s, &u)))| {
            let (u, value) = match kind {
                Kind::Start => (0.0, vertices[0]),
                Kind::End => (path.end(), vertices[n - 1]),
                Kind::Corner(k) => (k as f64, vertices[k]),
                Kind::Grid => (u, path.eval(u).as_vec3()),
            };
            Sample {
                time,
                tau: tau_of(time),
                s,
                u,
                value,
            }
        })
        .collect();

    let new_track = match options.interpolation {
        OutputInterpolation::Linear => {
            // Chords of a straight path lie on it; on a curved one, keys are added where a
            // chord's midpoint strays from the true motion.
            let samples = if path.segments().iter().all(Cubic::is_line) {
                samples
            } else {
                let motion = Motion {
                    path,
                    table: &table,
                    speed,
                    t0,
                    duration,
                    length,
                };
                let (refined, r) = motion.refine_linear(samples, &mut budget);
                residual = residual.max(r);
                refined
            };
            let times = samples.iter().map(|k| k.time).collect();
            let values = samples.iter().map(|k| k.value).collect();
            Track::linear(times, values)
        }
        OutputInterpolation::Cubic => {
            let motion = Motion {
                path,
                table: &table,
                speed,
                t0,
                duration,
                length,
            };
            let mut keys: Vec<CubicKey> = samples.iter().map(|k| motion.cubic_key(*k)).collect();
            fix_infinite_rates(&mut keys);
            let (keys, r) = motion.refine_cubic(keys, &mut budget);
            residual = residual.max(r);
            let times = keys.iter().map(|k| k.sample.time).collect();
            let values = keys.iter().map(|k| k.sample.value).collect();
            let ins = keys.iter().map(CubicKey::in_tangent).collect();
            let outs = keys.iter().map(CubicKey::out_tangent).collect();
            Track::cubic(times, values, ins, outs)
        }
    }
    // Keys are strictly increasing and counted per interpolation by construction; a value or
    // tangent can still overflow f32 on a path near the ends of its range.
    .map_err(|_| Skip::OutOfRange)?;
    if new_track.len() < 2 || new_track.start() == new_track.end() {
        return Err(Skip::Collapsed);
    }
    Ok(Reparameterized {
        speed_after: new_track.speed_stats(),
        track: new_track,
        length,
        arclen_error: (table.error() + residual) / length,
        corners: corner_keys.len(),
        speed_before: SpeedStats::default(),
        key_lengths: (0..n).map(|k| table.arclen_at_key(k)).collect(),
    })
}

/// A key of the new motion: its stored time, normalized time, arc length, path parameter and
/// position.
#[derive(Clone, Copy, Debug)]
struct Sample {
    time: f32,
    tau: f64,
    s: f64,
    u: f64,
    value: Vec3,
}

/// A CUBICSPLINE key: a sample with its directions of motion and speed.
#[derive(Clone, Copy, Debug)]
struct CubicKey {
    sample: Sample,
    /// Unit direction of motion arriving at the key.
    before: DVec3,
    /// Unit direction of motion leaving the key (differs from `before` at corners).
    after: DVec3,
    /// `ds/dt` in units per second; infinite where `S'` is, until fixed from the neighbours.
    rate: f64,
}

impl CubicKey {
    fn in_tangent(&self) -> Vec3 {
        (self.before * self.finite_rate()).as_vec3()
    }

    fn out_tangent(&self) -> Vec3 {
        (self.after * self.finite_rate()).as_vec3()
    }

    fn finite_rate(&self) -> f64 {
        if self.rate.is_finite() {
            self.rate
        } else {
            0.0
        }
    }
}

/// The new motion as a function of time, for computing keys one at a time.
struct Motion<'a> {
    path: &'a Path,
    table: &'a ArclenTable,
    speed: &'a SpeedCurve,
    t0: f64,
    duration: f64,
    length: f64,
}

impl Motion<'_> {
    /// The key at the stored time `time` (a grid-like key: position by inversion).
    fn sample_at(&self, time: f32) -> (Sample, f64) {
        let tau = ((f64::from(time) - self.t0) / self.duration).clamp(0.0, 1.0);
        let s = self.speed.eval(tau) * self.length;
        let mut u = Vec::with_capacity(1);
        let residual = self.table.inv_arclen_all(&[s], &mut u);
        let u = u[0];
        let value = self.path.eval(u).as_vec3();
        (
            Sample {
                time,
                tau,
                s,
                u,
                value,
            },
            residual,
        )
    }

    /// Tangents `dP/dt = T̂ · L·S'(τ)/duration`, with the direction of motion taken before and
    /// after the key (they differ at corners).
    fn cubic_key(&self, sample: Sample) -> CubicKey {
        let rate = self.speed.deriv(sample.tau) * self.length / self.duration;
        let before = self
            .path
            .unit_tangent(sample.u, Side::Before)
            .unwrap_or(DVec3::ZERO);
        let after = self
            .path
            .unit_tangent(sample.u, Side::After)
            .unwrap_or(before);
        CubicKey {
            sample,
            before,
            after,
            rate,
        }
    }

    /// Adds keys inside intervals whose Hermite midpoint is off the true motion by more than
    /// [`CUBIC_TOLERANCE`] of the length, halving them (at most [`MAX_REFINE`] times, and at
    /// most `budget` keys in all).
    fn refine_cubic(&self, keys: Vec<CubicKey>, budget: &mut usize) -> (Vec<CubicKey>, f64) {
        let mut out = Vec::with_capacity(keys.len());
        let mut residual: f64 = 0.0;
        for pair in keys.windows(2) {
            out.push(pair[0]);
            self.split_cubic(pair[0], pair[1], 0, &mut out, &mut residual, budget);
        }
        out.push(*keys.last().expect("at least start and end"));
        (out, residual)
    }

    /// Adds keys inside intervals whose chord midpoint is off the true motion by more than
    /// [`LINEAR_TOLERANCE`] of the length, halving them (at most [`MAX_REFINE`] times, and at
    /// most `budget` keys in all).
    fn refine_linear(&self, keys: Vec<Sample>, budget: &mut usize) -> (Vec<Sample>, f64) {
        let mut out = Vec::with_capacity(keys.len());
        let mut residual: f64 = 0.0;
        for pair in keys.windows(2) {
            out.push(pair[0]);
            self.split_linear(pair[0], pair[1], 0, &mut out, &mut residual, budget);
        }
        out.push(*keys.last().expect("at least start and end"));
        (out, residual)
    }

    fn split_linear(
        &self,
        a: Sample,
        b: Sample,
        depth: u32,
        out: &mut Vec<Sample>,
        residual: &mut f64,
        budget: &mut usize,
    ) {
        let mid = (0.5 * (f64::from(a.time) + f64::from(b.time))) as f32;
        if *budget == 0 || depth >= MAX_REFINE || mid <= a.time || mid >= b.time {
            return;
        }
        let (m, r) = self.sample_at(mid);
        let x = (f64::from(mid) - f64::from(a.time)) / (f64::from(b.time) - f64::from(a.time));
        let chord = a.value.as_dvec3().lerp(b.value.as_dvec3(), x);
        if (chord - m.value.as_dvec3()).length() <= LINEAR_TOLERANCE * self.length {
            return;
        }
        *residual = residual.max(r);
        self.split_linear(a, m, depth + 1, out, residual, budget);
        if *budget == 0 {
            return;
        }
        *budget -= 1;
        out.push(m);
        self.split_linear(m, b, depth + 1, out, residual, budget);
    }

    fn split_cubic(
        &self,
        a: CubicKey,
        b: CubicKey,
        depth: u32,
        out: &mut Vec<CubicKey>,
        residual: &mut f64,
        budget: &mut usize,
    ) {
        let (ta, tb) = (f64::from(a.sample.time), f64::from(b.sample.time));
        let mid = (0.5 * (ta + tb)) as f32;
        if *budget == 0 || depth >= MAX_REFINE || mid <= a.sample.time || mid >= b.sample.time {
            return;
        }
        let h = tb - ta;
        let hermite = Cubic::hermite(
            a.sample.value.as_dvec3(),
            a.out_tangent().as_dvec3() * h,
            b.sample.value.as_dvec3(),
            b.in_tangent().as_dvec3() * h,
        );
        let x = (f64::from(mid) - ta) / h;
        let (m, r) = self.sample_at(mid);
        let err = (hermite.eval(x) - m.value.as_dvec3()).length();
        if err <= CUBIC_TOLERANCE * self.length {
            return;
        }
        *residual = residual.max(r);
        let mut key = self.cubic_key(m);
        if !key.rate.is_finite() {
            key.rate = (b.sample.s - a.sample.s) / h;
        }
        self.split_cubic(a, key, depth + 1, out, residual, budget);
        if *budget == 0 {
            return;
        }
        *budget -= 1;
        out.push(key);
        self.split_cubic(key, b, depth + 1, out, residual, budget);
    }
}

/// Where `S'` is infinite (a vertical `cubic-bezier` end), the secant over the neighbouring
/// keys stands in for the speed.
fn fix_infinite_rates(keys: &mut [CubicKey]) {
    let n = keys.len();
    for i in 0..n {
        if keys[i].rate.is_finite() {
            continue;
        }
        let (a, b) = (i.saturating_sub(1), (i + 1).min(n - 1));
        let dt = f64::from(keys[b].sample.time) - f64::from(keys[a].sample.time);
        keys[i].rate = if dt > 0.0 {
            (keys[b].sample.s - keys[a].sample.s) / dt
        } else {
            0.0
        };
    }
}

/// Adds keys inside intervals of LINEAR output where the straight interpolation of the
/// distance strays from `S(τ)` by more than [`LINEAR_TOLERANCE`] (at the midpoint, where a
/// smooth `S` strays most), halving them at most [`MAX_REFINE`] times and adding at most
/// `budget` keys. With constant speed nothing is added; eased curves on short clips get a few
/// keys where `S` bends most.
fn refine_profile(
    keys: Vec<(f64, Kind)>,
    speed: &SpeedCurve,
    t0: f64,
    duration: f64,
    budget: &mut usize,
) -> Vec<(f64, Kind)> {
    if *speed == SpeedCurve::Constant {
        return keys;
    }
    let s = |t: f64| speed.eval(((f64::from(t as f32) - t0) / duration).clamp(0.0, 1.0));
    fn split(
        a: f64,
        b: f64,
        depth: u32,
        s: &impl Fn(f64) -> f64,
        out: &mut Vec<(f64, Kind)>,
        budget: &mut usize,
    ) {
        let mid = 0.5 * (a + b);
        if *budget == 0 || depth >= MAX_REFINE || mid as f32 <= a as f32 || mid as f32 >= b as f32 {
            return;
        }
        if (s(mid) - 0.5 * (s(a) + s(b))).abs() <= LINEAR_TOLERANCE {
            return;
        }
        split(a, mid, depth + 1, s, out, budget);
        if *budget == 0 {
            return;
        }
        *budget -= 1;
        out.push((mid, Kind::Grid));
        split(mid, b, depth + 1, s, out, budget);
    }
    let mut out = Vec::with_capacity(keys.len());
    for pair in keys.windows(2) {
        out.push(pair[0]);
        split(pair[0].0, pair[1].0, 0, &s, &mut out, budget);
    }
    out.push(*keys.last().expect("at least start and end"));
    out
}

/// The most keys [`reparameterize`] (or [`reparameterize_path`]) writes for a motion of
/// `duration` seconds at `fps` along a path of `source_keys` keys (segments + 1): the grid, a
/// key per interior source key (corners) and the start and end keys, and when the output may be
/// refined (`refines`: an eased speed curve, a curved path or CUBICSPLINE output) as many again
/// plus [`REFINE_EXTRA`], never more than [`MAX_KEYS`]. Zero when the motion would be skipped
/// (no duration, collapsed, or too many keys).
///
/// It needs nothing but these four numbers, so a bake can be bounded before any work is done.
pub fn key_bound(duration: f64, fps: f64, source_keys: usize, refines: bool) -> usize {
    let frames = duration * fps;
    if !(frames.is_finite() && frames >= MERGE_FRACTION)
        || frames + source_keys as f64 > MAX_KEYS as f64
    {
        return 0;
    }
    let base = frames.floor() as usize + source_keys + 2;
    if refines {
        (2 * base + REFINE_EXTRA).min(base.max(MAX_KEYS))
    } else {
        base
    }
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

/// Merges the (sorted) `extra` keys into the sorted `keys`.
fn merge_sorted(keys: &mut Vec<(f64, Kind)>, mut extra: Vec<(f64, Kind)>) {
    if extra.is_empty() {
        return;
    }
    extra.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut out = Vec::with_capacity(keys.len() + extra.len());
    let (mut i, mut j) = (0, 0);
    while i < keys.len() || j < extra.len() {
        let take_extra = j < extra.len() && (i >= keys.len() || extra[j].0 < keys[i].0);
        if take_extra {
            out.push(extra[j]);
            j += 1;
        } else {
            out.push(keys[i]);
            i += 1;
        }
    }
    *keys = out;
}

/// Drops keys that are closer than `merge` seconds to a neighbour or that would not be
/// strictly increasing once stored as `f32`, keeping the more important key of each pair
/// (start and end over corners over grid keys).
fn dedupe(keys: Vec<(f64, Kind)>, merge: f64) -> Vec<(f64, Kind)> {
    let mut out: Vec<(f64, Kind)> = Vec::with_capacity(keys.len());
    for key in keys {
        if let Some(last) = out.last_mut() {
            let close = key.0 - last.0 < merge || key.0 as f32 <= last.0 as f32;
            if close {
                if key.1.priority() > last.1.priority() {
                    *last = key;
                }
                continue;
            }
        }
        out.push(key);
    }
    out
}

#[cfg(test)]
mod tests;
