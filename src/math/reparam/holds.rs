//! Holds: stretches of the source that do not move (two or more equal consecutive keys over a
//! positive time), and what a bake does with them.
//!
//! With [`Holds::Pin`] or [`Holds::Keep`] the path is cut at its holds into moving stretches,
//! each resampled on its own over a time range of its own, and the holds are written as two
//! keys at the same position: the hold's start and end. The bake's warp is then the warp of
//! each stretch, joined across the holds by a line (the identity for pinned holds, a shift for
//! kept ones).

use glam::Vec3;

use super::{OutputInterpolation, ReparamOptions, Reparameterized, Skip, Source, Timing, resample};
use crate::math::curve::path::Path;
use crate::math::track::{SpeedStats, Track};
use crate::math::warp::TimeWarp;

/// What a bake does with the holds of its source.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Holds {
    /// Every hold keeps its source start and end times (scaled with the whole timeline by a
    /// new duration or velocity); each moving stretch between holds is resampled over its own
    /// time range, with the speed curve applied to that stretch.
    #[default]
    Pin,
    /// Every hold keeps its duration; the moving time (the whole time less the holds) is
    /// shared by the moving stretches in proportion to their lengths (one constant speed
    /// across them), the speed curve applied to each stretch; holds shift in time.
    Keep,
    /// Holds take no time: the motion passes them at the curve's speed.
    Drop,
}

impl Holds {
    /// The name `--holds` takes and the bake record says.
    pub fn name(self) -> &'static str {
        match self {
            Holds::Pin => "pin",
            Holds::Keep => "keep",
            Holds::Drop => "drop",
        }
    }
}

/// The holds of `path` (one segment per key interval of a source whose key `k` is at
/// `times[k]`): the `(first, last)` key of every run of segments that do not move, spanning a
/// positive time.
pub(crate) fn hold_keys(path: &Path, times: &[f64]) -> Vec<(usize, usize)> {
    let mut runs: Vec<(usize, usize)> = Vec::new();
    for (k, seg) in path.segments().iter().enumerate() {
        if !stands_still(seg) {
            continue;
        }
        match runs.last_mut() {
            Some(last) if last.1 == k => last.1 = k + 1,
            _ => runs.push((k, k + 1)),
        }
    }
    runs.retain(|&(a, b)| times[b] > times[a]);
    runs
}

/// Whether `seg` is a single point: it does not move at all.
fn stands_still(seg: &crate::math::curve::cubic::Cubic) -> bool {
    seg.c[1..].iter().all(|c| *c == glam::DVec3::ZERO)
}

/// The moving stretches between `holds` (as [`hold_keys`] finds them) of a track of `n` keys,
/// as `(first, last)` keys.
fn between(holds: &[(usize, usize)], n: usize) -> Vec<(usize, usize)> {
    let mut stretches: Vec<(usize, usize)> = Vec::with_capacity(holds.len() + 1);
    let mut from = 0;
    for &(a, b) in holds {
        if a > from {
            stretches.push((from, a));
        }
        from = b;
    }
    if from < n - 1 {
        stretches.push((from, n - 1));
    }
    stretches
}

/// The moving stretches of `track` between its holds, as `(first, last)` keys: the whole track
/// when it has no hold (none when it never moves).
pub(crate) fn moving_stretches(track: &Track) -> Vec<(usize, usize)> {
    let times: Vec<f64> = track.times().iter().map(|&t| f64::from(t)).collect();
    between(&hold_keys(&track.path(), &times), track.len())
}

/// [`reparameterize`](super::reparameterize) with `options.holds` pinning or keeping the holds
/// of `track` (whose path is `path`), measuring the speed of each stretch only when `stats`
/// and building the warp only when `warp` (as `reparameterize_with`). `None` when the track has no hold (or `options.holds` is [`Holds::Drop`]), or
/// when a moving stretch between two holds takes no time (a jump): the bake then drops holds.
///
/// # Errors
///
/// [`Skip`] as [`reparameterize`](super::reparameterize), for any one stretch; and
/// [`Skip::Collapsed`] when a new duration leaves a kept hold no moving time.
pub(super) fn by_stretch(
    track: &Track,
    path: &Path,
    options: &ReparamOptions,
    stats: bool,
    warp: bool,
) -> Option<Result<Reparameterized, Skip>> {
    if options.holds == Holds::Drop {
        return None;
    }
    // Most tracks have no hold: no segment that stands still, found without a copy of times.
    if !path.segments().iter().any(stands_still) {
        return None;
    }
    let times: Vec<f64> = track.times().iter().map(|&t| f64::from(t)).collect();
    let holds = hold_keys(path, &times);
    if holds.is_empty() {
        return None;
    }
    let n = times.len();
    let stretches = between(&holds, n);
    if stretches.iter().any(|&(a, b)| times[b] <= times[a]) || stretches.is_empty() {
        return None;
    }
    let corners = track.corner_keys(path);
    let values = track.values();
    let lengths: Vec<f64> = stretches
        .iter()
        .map(|&(a, b)| {
            let sub = Path::new(path.segments()[a..b].to_vec());
            crate::math::arclen::ArclenTable::new(&sub, options.method, options.accuracy).length()
        })
        .collect();
    let total_length: f64 = lengths.iter().sum();
    let (t0, t1) = (times[0], times[n - 1]);
    let source_duration = t1 - t0;
    let duration = match options.timing {
        Timing::Keep => source_duration,
        Timing::Duration(d) => d,
        Timing::Velocity(v) => total_length / v,
    };
    // The whole motion as one bake would find it: out of f32 time, none, collapsed, too long.
    let end = (t0 + duration) as f32;
    if !end.is_finite() || !duration.is_finite() {
        return Some(Err(Skip::DurationOutOfRange));
    }
    let whole = f64::from(end) - t0;
    if !(whole > 0.0) {
        return Some(Err(Skip::ZeroDuration));
    }
    if whole < super::MERGE_FRACTION / options.fps {
        return Some(Err(Skip::Collapsed));
    }
    if whole * options.fps + n as f64 > super::MAX_KEYS as f64 {
        return Some(Err(Skip::TooManyKeys));
    }
    // The new start and end time of every key that starts or ends a stretch or a hold.
    let mut new_time = vec![f64::NAN; n];
    match options.holds {
        Holds::Pin | Holds::Drop => {
            let scale = duration / source_duration;
            for k in stretches
                .iter()
                .flat_map(|&(a, b)| [a, b])
                .chain([0, n - 1])
            {
                new_time[k] = t0 + (times[k] - t0) * scale;
            }
        }
        Holds::Keep => {
            let held: f64 = holds.iter().map(|&(a, b)| times[b] - times[a]).sum();
            let moving = duration - held;
            if !(moving > 0.0) {
                return Some(Err(Skip::Collapsed));
            }
            let mut t = t0;
            let mut i = 0;
            let mut k = 0;
            new_time[0] = t0;
            while k < n - 1 {
                if let Some(&(a, b)) = holds.iter().find(|h| h.0 == k) {
                    t += times[b] - times[a];
                    k = b;
                } else {
                    let (_, b) = stretches[i];
                    t += moving * lengths[i] / total_length;
                    i += 1;
                    k = b;
                }
                new_time[k] = t;
            }
        }
    }
    // A fit's tolerance is of the whole path's length, not of each stretch's.
    let stretch_options = ReparamOptions {
        timing: Timing::Keep,
        holds: Holds::Drop,
        tolerance: Some(
            options
                .tolerance
                .unwrap_or(super::DEFAULT_FIT_TOLERANCE * total_length),
        ),
        ..options.clone()
    };
    let mut parts = Vec::with_capacity(stretches.len());
    for &(a, b) in &stretches {
        let sub = Path::new(path.segments()[a..b].to_vec());
        let sub_corners: Vec<usize> = corners
            .iter()
            .filter(|&&c| c > a && c < b)
            .map(|&c| c - a)
            .collect();
        let source = Source {
            path: &sub,
            corners: &sub_corners,
            vertices: &values[a..=b],
            key_time: &|k| times[a + k],
            start: new_time[a] as f32,
            end: new_time[b] as f32,
            stats,
            warp,
        };
        match resample(&source, &stretch_options) {
            Ok(r) => parts.push(r),
            Err(skip) => return Some(Err(skip)),
        }
    }
    Some(join(
        track,
        path,
        &stretches,
        parts,
        (new_time[0] as f32, new_time[n - 1] as f32),
        options.interpolation,
    ))
}

/// One track of the resampled `parts` (of the `stretches` of `track`'s `path`), with the holds
/// between them as two keys at one position, and a key at `span`'s start or end where the
/// track starts or ends with a hold.
fn join(
    track: &Track,
    path: &Path,
    stretches: &[(usize, usize)],
    parts: Vec<Reparameterized>,
    span: (f32, f32),
    interpolation: OutputInterpolation,
) -> Result<Reparameterized, Skip> {
    let n = track.len();
    let cubic = interpolation == OutputInterpolation::Cubic;
    let (mut times, mut values, mut ins, mut outs, mut params) =
        (Vec::new(), Vec::new(), Vec::new(), Vec::new(), Vec::new());
    let mut push = |t: f32, v: Vec3, i: Vec3, o: Vec3, u: f64| {
        times.push(t);
        values.push(v);
        ins.push(i);
        outs.push(o);
        params.push(u);
    };
    let first = stretches[0].0;
    if first > 0 {
        push(span.0, track.values()[0], Vec3::ZERO, Vec3::ZERO, 0.0);
    }
    let last_part = parts.len() - 1;
    for (i, (part, &(a, b))) in parts.iter().zip(stretches).enumerate() {
        let t = &part.track;
        let m = t.len();
        for j in 0..m {
            let (mut tin, mut tout) = if cubic {
                (t.in_tangents()[j], t.out_tangents()[j])
            } else {
                (Vec3::ZERO, Vec3::ZERO)
            };
            // Tangents into and out of a hold are nil, so that the hold stands still.
            if j == 0 && (i > 0 || a > 0) {
                tin = Vec3::ZERO;
            }
            if j == m - 1 && (i < last_part || b < n - 1) {
                tout = Vec3::ZERO;
            }
            push(
                t.times()[j],
                t.values()[j],
                tin,
                tout,
                part.params[j] + a as f64,
            );
        }
    }
    if stretches[last_part].1 < n - 1 {
        push(
            span.1,
            track.values()[n - 1],
            Vec3::ZERO,
            Vec3::ZERO,
            path.end(),
        );
    }
    let new_track = if cubic {
        Track::cubic(times, values, ins, outs)
    } else {
        Track::linear(times, values)
    }
    .map_err(|_| Skip::CornersCollide)?;
    // Arc length at every source key: each stretch's own, after the stretches before it;
    // keys inside a hold where the stretch before it ended.
    let mut key_lengths = vec![f64::NAN; n];
    let mut before = 0.0;
    for (part, &(a, b)) in parts.iter().zip(stretches) {
        for (l, own) in key_lengths[a..=b].iter_mut().zip(&part.key_lengths) {
            *l = before + own;
        }
        before += part.length;
    }
    let mut last = 0.0;
    for l in &mut key_lengths {
        if l.is_nan() {
            *l = last;
        }
        last = *l;
    }
    let length: f64 = parts.iter().map(|p| p.length).sum();
    let moving: f64 = parts
        .iter()
        .map(|p| f64::from(p.track.end()) - f64::from(p.track.start()))
        .sum();
    let speed_after = SpeedStats {
        min: parts
            .iter()
            .map(|p| p.speed_after.min)
            .fold(f64::INFINITY, f64::min),
        mean: length / moving,
        max: parts.iter().map(|p| p.speed_after.max).fold(0.0, f64::max),
        cv: parts.iter().map(|p| p.speed_after.cv).fold(0.0, f64::max),
    };
    Ok(Reparameterized {
        arclen_error: parts
            .iter()
            .map(|p| p.arclen_error * p.length)
            .fold(0.0, f64::max)
            / length,
        corners: parts.iter().map(|p| p.corners).sum(),
        speed_before: SpeedStats::default(),
        speed_after,
        key_lengths,
        length,
        params,
        max_error: parts
            .iter()
            .map(|p| p.max_error)
            .reduce(|a, b| Some(a?.max(b?)))
            .flatten(),
        warp: TimeWarp::joined(parts.into_iter().map(|p| p.warp).collect()),
        track: new_track,
    })
}
