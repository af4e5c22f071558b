//! The keys of [`KeyMode::Fit`](super::KeyMode::Fit): the fewest such that the motion a viewer
//! plays between them is within the tolerance of the exact arc-length motion at every time
//! ([`crate::math::fit`]).
//!
//! Where the motion is not smooth a key is placed when leaving it out could break the
//! tolerance: at each corner of the path whose vertex lies further than the tolerance from the
//! chord of its neighbours (a shallow corner is only measured, at the time it is reached, in
//! every interval that spans it), and, for CUBICSPLINE output, where each source key of a
//! curved stretch is reached (a cubic spline is C1 but not C2 there).

use std::cell::Cell;

use glam::{DVec3, Vec3};

use super::keys::{Kind, check_corners, dedupe, key_bound, merge_sorted, reach_times};
use super::motion::Motion;
use super::{DEFAULT_FIT_TOLERANCE, OutputInterpolation, ReparamOptions, Skip, Span};
use crate::math::curve::cubic::Side;
use crate::math::fit::{Exact, Marks, Played, fit};
use crate::math::speed::SpeedCurve;
use crate::math::track::{Interpolation, Track};

/// The fitted keys of `motion` over `span`, with the sharp `corners` and the `reach` keys of its
/// path (whose key positions are `vertices`) among them, and the largest error measured (scene
/// units).
///
/// The fit may write at most as many keys as [`key_bound`] allows the grid (refined), so that
/// `--max-output`'s estimate bounds it too.
///
/// # Errors
///
/// [`Skip::CornersCollide`] as for the grid, [`Skip::ToleranceTooFine`] when the tolerance
/// would need more keys than that or cannot be reached.
pub(super) fn fit_keys(
    motion: &Motion<'_>,
    corners: &[usize],
    reach: &[usize],
    span: &Span,
    options: &ReparamOptions,
    vertices: &[Vec3],
) -> Result<(Vec<(f64, Kind)>, f64), Skip> {
    let (table, length, speed) = (motion.table, motion.length, motion.speed);
    let tolerance = options.tolerance.unwrap_or(DEFAULT_FIT_TOLERANCE * length);
    let (sharp, shallow): (Vec<usize>, Vec<usize>) = corners
        .iter()
        .partition(|&&k| off_chord(vertices, k) > tolerance);
    let corner_times = reach_times(&sharp, span.t0, span.duration, table, length, speed);
    let mut keys = vec![(span.t0, Kind::Start), (span.t1, Kind::End)];
    let mut extra = corner_times.clone();
    extra.extend(reach_times(
        reach,
        span.t0,
        span.duration,
        table,
        length,
        speed,
    ));
    merge_sorted(&mut keys, extra);
    let keys = dedupe(keys, 0.0);
    check_corners(&keys, corner_times, table, length)?;
    let breaks = corner_breaks(&keys);
    let mut kinks: Vec<f64> = reach_times(&shallow, span.t0, span.duration, table, length, speed)
        .into_iter()
        .map(|(t, _)| f64::from(t as f32))
        .collect();
    kinks.sort_by(f64::total_cmp);
    let curved_before = curved_before(motion);
    let exact = FitMotion {
        motion,
        breaks: &breaks,
        kinks: &kinks,
        curved_before: &curved_before,
        constant: *speed == SpeedCurve::Constant,
        hint: Cell::new(0),
        near: Cell::new(0),
    };
    let played = played(options.interpolation);
    let most = key_bound(span.duration, options.fps, vertices.len(), true).max(keys.len());
    let break_times: Vec<f64> = breaks.iter().map(|b| b.0).collect();
    let fitted = fit(
        &exact,
        Marks {
            breaks: &break_times,
            kinks: &kinks,
        },
        (span.t0, span.t1),
        tolerance,
        played,
        most,
    )
    .map_err(|_| Skip::ToleranceTooFine)?;
    let mut keys = keys;
    merge_sorted(
        &mut keys,
        fitted.times.iter().map(|&t| (t, Kind::Grid)).collect(),
    );
    Ok((dedupe(keys, 0.0), fitted.max_error))
}

/// The largest distance (scene units) between the exact `motion` and `track` (the grid's
/// output, keyed by the schedule `keys`, whose corners are keys of their own at their source
/// keys' positions) as a viewer plays it, at [`GRID_POINTS`] instants inside every key
/// interval, from the written `f32` values and tangents. Intervals straight at constant speed
/// are exact ([`Exact::exact_between`], as for a fit) and cost nothing.
pub(super) fn grid_error(motion: &Motion<'_>, keys: &[(f64, Kind)], track: &Track) -> f64 {
    let breaks = corner_breaks(keys);
    let curved_before = curved_before(motion);
    let exact = FitMotion {
        motion,
        breaks: &breaks,
        kinks: &[],
        curved_before: &curved_before,
        constant: *motion.speed == SpeedCurve::Constant,
        hint: Cell::new(0),
        near: Cell::new(0),
    };
    let (times, values) = (track.times(), track.values());
    let cubic = track.interpolation() == Interpolation::CubicSpline;
    let played = if cubic { Played::Cubic } else { Played::Linear };
    let mut worst: f64 = 0.0;
    for k in 0..times.len().saturating_sub(1) {
        let (a, b) = (f64::from(times[k]), f64::from(times[k + 1]));
        if exact.exact_between(a, b) {
            continue;
        }
        let h = b - a;
        let (pa, pb) = (values[k].as_dvec3(), values[k + 1].as_dvec3());
        let (ma, mb) = if cubic {
            (
                track.out_tangents()[k].as_dvec3() * h,
                track.in_tangents()[k + 1].as_dvec3() * h,
            )
        } else {
            (DVec3::ZERO, DVec3::ZERO)
        };
        for i in 1..=GRID_POINTS {
            let x = i as f64 / (GRID_POINTS + 1) as f64;
            let shown = played.between(pa, ma, pb, mb, x);
            worst = worst.max(shown.distance(exact.position(a + x * h)));
        }
    }
    worst
}

/// The `f32` times of the corner keys among `keys`, with their source keys: the breaks of the
/// exact motion, where it sits on a source key's own position.
fn corner_breaks(keys: &[(f64, Kind)]) -> Vec<(f64, usize)> {
    keys.iter()
        .filter_map(|&(t, kind)| match kind {
            Kind::Corner(k) => Some((f64::from(t as f32), k)),
            _ => None,
        })
        .collect()
}

/// Instants inside every key interval of the grid at which [`grid_error`] measures: the
/// quarters. A grid interval is a frame or less, over which the error of a chord or a Hermite
/// curve of smooth motion is nearly symmetric, with its peak at the midpoint. (A fit's
/// intervals are long, and verified at [`crate::math::fit::VERIFY_POINTS`].)
pub(super) const GRID_POINTS: usize = 3;

/// How `interpolation` is played between keys.
fn played(interpolation: OutputInterpolation) -> Played {
    match interpolation {
        OutputInterpolation::Linear => Played::Linear,
        OutputInterpolation::Cubic => Played::Cubic,
    }
}

/// The number of curved segments of `motion`'s path before each segment index (and after
/// the last).
fn curved_before(motion: &Motion<'_>) -> Vec<usize> {
    let segments = motion.path.segments();
    let mut out = Vec::with_capacity(segments.len() + 1);
    out.push(0usize);
    for c in segments {
        out.push(out.last().copied().unwrap_or(0) + usize::from(!c.is_line()));
    }
    out
}

/// How far vertex `k` lies from the chord of its neighbours: the most that leaving its key out
/// (with keys at the neighbours) cuts the corner.
fn off_chord(vertices: &[Vec3], k: usize) -> f64 {
    let (a, p, b) = (
        vertices[k - 1].as_dvec3(),
        vertices[k].as_dvec3(),
        vertices[k + 1].as_dvec3(),
    );
    let ab = b - a;
    let x = if ab.length_squared() > 0.0 {
        ((p - a).dot(ab) / ab.length_squared()).clamp(0.0, 1.0)
    } else {
        0.0
    };
    p.distance(a + ab * x)
}

/// The exact motion as the fit sees it.
struct FitMotion<'a> {
    motion: &'a Motion<'a>,
    /// The `f32` times of the keys placed at source keys, with those keys.
    breaks: &'a [(f64, usize)],
    /// The `f32` times the shallow corners are reached, sorted.
    kinks: &'a [f64],
    /// The number of curved segments before each segment index.
    curved_before: &'a [usize],
    /// Whether the speed curve is constant.
    constant: bool,
    hint: Cell<usize>,
    /// Where the last lookup of a break stopped ([`FitMotion::key_at`]).
    near: Cell<usize>,
}

impl FitMotion<'_> {
    /// The source key a break at exactly `t` sits on.
    ///
    /// Searched from the break the last call stopped at, doubling the step away from it, then
    /// halving: the instants measured mostly follow each other in time, so a lookup costs a
    /// step or two instead of a search of every break. The same answer as a binary search
    /// (the break times are strictly increasing).
    fn key_at(&self, t: f64) -> Option<usize> {
        let breaks = self.breaks;
        let before = |i: usize| breaks[i].0.total_cmp(&t).is_lt();
        // The first break not before `t` lies in `lo..=hi`.
        let from = self.near.get().min(breaks.len());
        let (mut lo, mut hi) = (from, from);
        let mut step = 1;
        if from < breaks.len() && before(from) {
            lo = from + 1;
            hi = (from + step).min(breaks.len());
            while hi < breaks.len() && before(hi) {
                lo = hi + 1;
                step *= 2;
                hi = (hi + step).min(breaks.len());
            }
        } else {
            while lo > 0 && !before(lo - 1) {
                hi = lo - 1;
                lo = lo.saturating_sub(step);
                step *= 2;
            }
        }
        let first = lo + breaks[lo..hi].partition_point(|b| b.0.total_cmp(&t).is_lt());
        self.near.set(first);
        breaks
            .get(first)
            .filter(|b| b.0.total_cmp(&t).is_eq())
            .map(|b| b.1)
    }

    /// The path parameter at `t`: the source key's own at a break, else by inversion.
    fn param_at(&self, t: f64) -> f64 {
        match self.key_at(t) {
            Some(k) => k as f64,
            None => self.motion.position(t, &self.hint).1,
        }
    }
}

impl Exact for FitMotion<'_> {
    /// At a break, the source key itself (its exact position), not by inversion, which may land
    /// a hair past a corner.
    fn position(&self, t: f64) -> DVec3 {
        match self.key_at(t) {
            Some(k) => self.motion.path.eval(k as f64),
            None => self.motion.position(t, &self.hint).0,
        }
    }

    fn velocity(&self, t: f64, side: Side) -> DVec3 {
        self.motion.velocity(t, self.param_at(t), side)
    }

    /// Constant speed over straight segments only, with no shallow corner between: a motion
    /// linear in time, which both playbacks reproduce.
    fn exact_between(&self, a: f64, b: f64) -> bool {
        if !self.constant {
            return false;
        }
        let lo = self.kinks.partition_point(|&k| k <= a);
        if self.kinks.get(lo).is_some_and(|&k| k < b) {
            return false;
        }
        let (ua, ub) = (self.param_at(a), self.param_at(b));
        let n = self.curved_before.len() - 1;
        let (i, j) = (
            (ua.floor().max(0.0) as usize).min(n),
            (ub.ceil().max(0.0) as usize).min(n),
        );
        i <= j && self.curved_before[j] == self.curved_before[i]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::arclen::{ArclenTable, Method};
    use crate::math::test_rng::uniform;

    /// The lookup from the last break found gives what a binary search of every break gives,
    /// for instants in order, jumping back and forth, on breaks and between them.
    #[test]
    fn a_break_is_found_from_the_last_as_a_search_finds_it() {
        let source = Track::linear(vec![0.0, 1.0], vec![Vec3::ZERO, Vec3::X]).unwrap();
        let path = source.path();
        let table = ArclenTable::new(&path, Method::Gauss, 1e-9);
        let motion = Motion {
            path: &path,
            table: &table,
            speed: &SpeedCurve::Constant,
            t0: 0.0,
            duration: 1.0,
            length: 1.0,
        };
        let mut next = uniform(0x0B5E_55ED);
        for n in [0, 1, 2, 3, 17, 300] {
            let mut t = 0.0;
            let breaks: Vec<(f64, usize)> = (0..n)
                .map(|k| {
                    t += 1e-3 + next();
                    (f64::from(t as f32), k + 1)
                })
                .collect();
            let exact = FitMotion {
                motion: &motion,
                breaks: &breaks,
                kinks: &[],
                curved_before: &[0, 0],
                constant: true,
                hint: Cell::new(0),
                near: Cell::new(0),
            };
            let searched = |t: f64| {
                breaks
                    .binary_search_by(|b| b.0.total_cmp(&t))
                    .ok()
                    .map(|i| breaks[i].1)
            };
            let end = breaks.last().map_or(1.0, |b| b.0 + 1.0);
            for round in 0..2000 {
                let t = match round % 5 {
                    // On a break, at either end, before or after them all, or anywhere.
                    0 | 1 if n > 0 => breaks[(next() * n as f64) as usize % n].0,
                    2 => [-1.0, 0.0, end, f64::INFINITY][(next() * 4.0) as usize % 4],
                    _ => next() * end,
                };
                assert_eq!(exact.key_at(t), searched(t), "{n} breaks, t = {t}");
            }
        }
    }
}
