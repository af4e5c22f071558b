//! The keys of [`KeyMode::Fit`](super::KeyMode::Fit): the fewest such that the motion a viewer plays
//! between them is within the tolerance of the exact arc-length motion at every time
//! ([`crate::math::fit`]), with a key wherever the motion is not smooth: each corner of the path
//! and, for CUBICSPLINE output, each source key of a curved stretch (a cubic spline is C1 but
//! not C2 there, so no one Hermite curve fits across it).

use std::cell::Cell;

use glam::DVec3;

use super::keys::{Kind, check_corners, dedupe, key_bound, merge_sorted, reach_times};
use super::motion::Motion;
use super::{DEFAULT_FIT_TOLERANCE, OutputInterpolation, ReparamOptions, Skip, Span};
use crate::math::curve::cubic::Side;
use crate::math::fit::{Played, fit};

/// The fitted keys of `motion` over `span`, with the `corners` and `reach` keys of its path
/// (`source_keys` keys in all) among them, and the largest error measured (scene units).
///
/// The fit may write at most as many keys as [`key_bound`] allows the grid (refined), so that
/// `--max-output`'s estimate bounds it too.
///
/// # Errors
///
/// [`Skip::CornersCollide`] as for the grid, [`Skip::ToleranceTooFine`] when the tolerance
/// would need more keys than that.
pub(super) fn fit_keys(
    motion: &Motion<'_>,
    corners: &[usize],
    reach: &[usize],
    span: &Span,
    options: &ReparamOptions,
    source_keys: usize,
) -> Result<(Vec<(f64, Kind)>, f64), Skip> {
    let (table, length, speed) = (motion.table, motion.length, motion.speed);
    let corner_times = reach_times(corners, span.t0, span.duration, table, length, speed);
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
    // The motion at a break is taken at the source key itself (its exact position and the
    // direction on either side), not by inversion, which may land a hair past a corner.
    let breaks: Vec<(f64, usize)> = keys
        .iter()
        .filter_map(|&(t, kind)| match kind {
            Kind::Corner(k) => Some((f64::from(t as f32), k)),
            _ => None,
        })
        .collect();
    let hint = Cell::new(0);
    let state = |t: f64, side: Side| -> (DVec3, DVec3) {
        let (p, v) = motion.state(t, side, &hint);
        match breaks.binary_search_by(|b| b.0.total_cmp(&t)) {
            Ok(i) => {
                let k = breaks[i].1 as f64;
                let dir = motion
                    .path
                    .unit_tangent(k, side)
                    .unwrap_or_else(|| v.normalize_or_zero());
                (motion.path.eval(k), dir * v.length())
            }
            Err(_) => (p, v),
        }
    };
    let tolerance = options.tolerance.unwrap_or(DEFAULT_FIT_TOLERANCE * length);
    let played = match options.interpolation {
        OutputInterpolation::Linear => Played::Linear,
        OutputInterpolation::Cubic => Played::Cubic,
    };
    let most = key_bound(span.duration, options.fps, source_keys, true).max(keys.len());
    let break_times: Vec<f64> = breaks.iter().map(|b| b.0).collect();
    let fitted = fit(
        &state,
        &break_times,
        span.t0,
        span.t1,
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
