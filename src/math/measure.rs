//! How closely a baked track follows its source path and the requested speed curve.
//!
//! The check a user would make: play the baked track, and at each moment find where on the
//! source path the object is. Its distance along the path, as a fraction of the length, should
//! be `S(τ)`, and its distance from the path should be nil.

use crate::math::arclen::{ArclenTable, Method};
use crate::math::curve::path::Path;
use crate::math::speed::SpeedCurve;
use crate::math::track::Track;

/// Worst deviations of a baked track from its target motion.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize)]
pub struct Deviation {
    /// Largest `|s/L − S(τ)|`, where `s` is the arc length of the closest source-path point.
    pub profile: f64,
    /// Largest distance from the source path, relative to its length `L`.
    pub path: f64,
    /// The part of `profile` that rounding positions to `f32` can cause on its own:
    /// `√3/2 · ulp / L`, with `ulp` the `f32` spacing at the largest coordinate.
    pub quantization: f64,
    /// Number of instants measured.
    pub samples: usize,
}

/// Measures `baked` against `source`'s path and `speed` at `per_interval` evenly spaced
/// instants inside every key interval of `baked`, plus its keys.
///
/// The closest path point is searched within ±5 % of the length around the expected one, so a
/// path that comes back near itself is not mistaken for its other pass. The source path's arc
/// length is computed to `1e-10` relative accuracy.
///
/// Returns `None` when the source has no length or the baked track no duration.
pub fn deviation(
    source: &Track,
    baked: &Track,
    speed: &SpeedCurve,
    per_interval: usize,
) -> Option<Deviation> {
    deviation_along(&source.path(), source.values(), baked, speed, per_interval)
}

/// [`deviation`] against a path (for example a spline in world space); `points` are the source's
/// key positions, used only for the `f32` quantization estimate (the path's own points will do).
pub fn deviation_along(
    path: &Path,
    points: &[glam::Vec3],
    baked: &Track,
    speed: &SpeedCurve,
    per_interval: usize,
) -> Option<Deviation> {
    let table = ArclenTable::new(path, Method::Gauss, 1e-10);
    let length = table.length();
    let (t0, t1) = (f64::from(baked.start()), f64::from(baked.end()));
    if !(length > 0.0) || !(t1 > t0) {
        return None;
    }
    let times = baked.times();
    let largest = points
        .iter()
        .chain(baked.values())
        .map(|v| v.abs().max_element())
        .fold(0.0f32, f32::max);
    let ulp = f64::from(largest) * f64::from(f32::EPSILON);
    let tie = 1e-5 * length + 8.0 * ulp;
    let mut out = Deviation {
        quantization: 0.5 * 3f64.sqrt() * ulp / length,
        ..Deviation::default()
    };
    let window = 0.05 * length;
    for k in 0..times.len() {
        let steps = if k + 1 < times.len() {
            per_interval.max(1)
        } else {
            1
        };
        for j in 0..steps {
            let t = if k + 1 < times.len() {
                let (a, b) = (f64::from(times[k]), f64::from(times[k + 1]));
                a + (b - a) * j as f64 / steps as f64
            } else {
                t1
            };
            let tau = (t - t0) / (t1 - t0);
            let expected = speed.eval(tau) * length;
            let p = baked.sample(t as f32).as_dvec3();
            let lo = table.inv_arclen(expected - window);
            let hi = table.inv_arclen(expected + window);
            // Where the path passes the same place twice (a back-and-forth, often with f32
            // jitter between the passes), the object's position does not say which pass it is
            // on: of the candidates about as close as the closest (within 1e-5 of the length
            // plus eight f32 steps), take the one nearest the expected distance.
            let candidates = path.closest_per_segment(p, lo, hi);
            let best = candidates
                .iter()
                .map(|c| c.0)
                .fold(f64::INFINITY, f64::min)
                .sqrt();
            let reach = (best + tie).powi(2);
            let (d2, s) = candidates
                .iter()
                .filter(|c| c.0 <= reach)
                .map(|c| (c.0, table.arclen(c.1)))
                .min_by(|a, b| (a.1 - expected).abs().total_cmp(&(b.1 - expected).abs()))
                .unwrap_or((0.0, expected));
            out.profile = out.profile.max((s - expected).abs() / length);
            out.path = out.path.max(d2.sqrt() / length);
            out.samples += 1;
        }
    }
    Some(out)
}
