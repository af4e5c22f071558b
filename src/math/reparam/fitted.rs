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
    let breaks: Vec<(f64, usize)> = keys
        .iter()
        .filter_map(|&(t, kind)| match kind {
            Kind::Corner(k) => Some((f64::from(t as f32), k)),
            _ => None,
        })
        .collect();
    let mut kinks: Vec<f64> = reach_times(&shallow, span.t0, span.duration, table, length, speed)
        .into_iter()
        .map(|(t, _)| f64::from(t as f32))
        .collect();
    kinks.sort_by(f64::total_cmp);
    let segments = motion.path.segments();
    let mut curved_before = Vec::with_capacity(segments.len() + 1);
    curved_before.push(0usize);
    for c in segments {
        curved_before.push(curved_before.last().copied().unwrap_or(0) + usize::from(!c.is_line()));
    }
    let exact = FitMotion {
        motion,
        breaks: &breaks,
        kinks: &kinks,
        curved_before: &curved_before,
        constant: *speed == SpeedCurve::Constant,
        hint: Cell::new(0),
    };
    let played = match options.interpolation {
        OutputInterpolation::Linear => Played::Linear,
        OutputInterpolation::Cubic => Played::Cubic,
    };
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
}

impl FitMotion<'_> {
    /// The source key a break at exactly `t` sits on.
    fn key_at(&self, t: f64) -> Option<usize> {
        self.breaks
            .binary_search_by(|b| b.0.total_cmp(&t))
            .ok()
            .map(|i| self.breaks[i].1)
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
