//! The default resampling of a LINEAR track: constant speed, keys on the grid and at the
//! corners, LINEAR output, no speed statistics and no time warp.
//!
//! It is the general resampling's result to the bit, built without the track's [`Path`]: the
//! arc-length table is the polyline's chords ([`ChordTable::polyline`]) and positions between
//! vertices are evaluated from them with the arithmetic of the path's [`Cubic::line`]
//! segments. For a file of many long LINEAR channels, building a path of cubic segments (96
//! bytes a segment) for every channel, and the passes over it, were a large part of the
//! resampling's time.
//!
//! [`Path`]: crate::math::curve::path::Path

use glam::Vec3;

use super::motion::Pace;
use super::{
    KeyMode, OutputInterpolation, ReparamOptions, Reparameterized, Skip, Span, finish, keys,
    placed_linear_along,
};
use crate::math::arclen::{ArclenTable, ChordTable, Method};
use crate::math::curve::cubic::Cubic;
use crate::math::curve::path::locate;
use crate::math::speed::SpeedCurve;
use crate::math::track::{Interpolation, Track};

/// The resampling of `track` when it and `options` are the default case above and no segment
/// stands still (a hold, which the general resampling keeps as `options.holds` says); `None`
/// otherwise, for the general resampling.
///
/// `track` has passed the general resampling's first checks (two keys or more, not still, not
/// below precision, not of zero duration when its timing is kept).
pub(super) fn constant_grid(
    track: &Track,
    options: &ReparamOptions,
    stats: bool,
    warp: bool,
) -> Option<Result<Reparameterized, Skip>> {
    let default_case = track.interpolation() == Interpolation::Linear
        && options.speed == SpeedCurve::Constant
        && options.keys == KeyMode::Grid
        && options.interpolation == OutputInterpolation::Linear
        && options.method == Method::Gauss
        && !stats
        && !warp;
    let vertices = track.values();
    if !default_case || vertices.windows(2).any(|w| w[0] == w[1]) {
        return None;
    }
    Some(resample(track, options, vertices))
}

/// The steps of the general resampling for this case: measure, time, schedule, place.
fn resample(
    track: &Track,
    options: &ReparamOptions,
    vertices: &[Vec3],
) -> Result<Reparameterized, Skip> {
    // The path of a LINEAR track is all lines, so the general table is its chords.
    let table = ArclenTable::Chord(ChordTable::polyline(vertices));
    let length = table.length();
    if !length.is_finite() {
        return Err(Skip::LengthOverflow);
    }
    if !(length > 0.0) {
        return Err(Skip::ZeroLength);
    }
    let n = vertices.len();
    let span = Span::new(track.start(), track.end(), options, length, n)?;
    let corners = track.polyline_corners();
    let speed = &options.speed;
    // At constant speed the grid is not refined (`refine_profile` keeps it).
    let (keys, _) = keys::schedule(
        span.t0,
        span.t1,
        span.duration,
        options.fps,
        &corners,
        &[],
        &table,
        length,
        speed,
    )?;
    let pace = Pace {
        table: &table,
        speed,
        t0: span.t0,
        duration: span.duration,
        length,
    };
    let segments = n - 1;
    let along = |u: f64| {
        let (k, x) = locate(segments, u);
        let line = Cubic::line(vertices[k].as_dvec3(), vertices[k + 1].as_dvec3());
        line.eval(x).as_vec3()
    };
    let (built, residual) = placed_linear_along(pace, along, segments as f64, &keys, vertices);
    finish(built, residual, &table, length, n, corners.len())
}

#[cfg(test)]
mod tests {
    use glam::Vec3;

    use super::super::{Timing, by_path, first_checks, reparameterize_with};
    use super::*;
    use crate::math::test_rng::uniform;

    /// What the general resampling writes for `track`.
    fn general(track: &Track, options: &ReparamOptions) -> Result<Reparameterized, Skip> {
        first_checks(track, options).and_then(|()| by_path(track, options, false, false))
    }

    /// A LINEAR track of `n` keys from `next`: uneven times (some repeated: jumps) and
    /// positions that wander, run straight, take tiny steps or sit far from the origin.
    fn track(next: &mut impl FnMut() -> f64, n: usize) -> Track {
        let scale = [1.0, 1e-3, 1e5][(next() * 3.0) as usize];
        let mut t = next() * 10.0 - 5.0;
        let mut p = Vec3::new(next() as f32, next() as f32, next() as f32) * scale;
        let mut times = Vec::with_capacity(n);
        let mut values = Vec::with_capacity(n);
        let mut step = Vec3::X;
        for _ in 0..n {
            times.push(t as f32);
            values.push(p);
            t += match next() {
                x if x < 0.05 => 0.0,
                x if x < 0.1 => 1e-6,
                x => x * 0.2,
            };
            if next() < 0.7 {
                step = Vec3::new(
                    next() as f32 - 0.5,
                    next() as f32 - 0.5,
                    next() as f32 - 0.5,
                ) * scale
                    * [1.0, 1e-4, 10.0][(next() * 3.0) as usize];
            }
            p += step;
        }
        Track::linear(times, values).expect("increasing times")
    }

    /// The length of the polyline of `track`.
    fn length(track: &Track) -> f64 {
        let v = track.values();
        v.windows(2)
            .map(|w| f64::from((w[1] - w[0]).length()))
            .sum()
    }

    #[test]
    fn the_polyline_table_is_the_one_of_its_path() {
        let mut next = uniform(0x51ED_2701);
        for n in [2, 3, 17, 400] {
            let t = track(&mut next, n);
            let a = ChordTable::polyline(t.values());
            let b = ChordTable::uniform(&t.path(), 1);
            assert_eq!(format!("{a:?}"), format!("{b:?}"), "{n} keys");
        }
    }

    #[test]
    fn the_default_case_writes_what_the_general_resampling_writes() {
        let mut next = uniform(0xA11C_E5ED);
        let mut fast = 0;
        for case in 0..200 {
            let n = 2 + (next() * next() * 200.0) as usize;
            let t = track(&mut next, n);
            let options = ReparamOptions {
                fps: [30.0, 24.0, 60.0, 1.0, 120.0][case % 5],
                timing: match case % 7 {
                    0 => Timing::Duration(next() * 5.0 + 1e-3),
                    // A few seconds along the polyline, at whatever scale.
                    1 => Timing::Velocity(length(&t) / (next() * 5.0 + 1e-2)),
                    _ => Timing::Keep,
                },
                ..ReparamOptions::default()
            };
            let ours = reparameterize_with(&t, &options, false, false);
            if first_checks(&t, &options).is_err()
                || constant_grid(&t, &options, false, false).is_none()
            {
                continue;
            }
            fast += 1;
            // Bit for bit: the debug form tells -0.0 from 0.0, as the written bytes do.
            let theirs = general(&t, &options);
            assert_eq!(format!("{ours:?}"), format!("{theirs:?}"), "case {case}");
        }
        assert!(fast > 130, "only {fast} of 200 cases took this path");
    }

    #[test]
    fn holds_stats_warps_and_other_options_take_the_general_path() {
        let mut next = uniform(0x0DD_BA11);
        let t = track(&mut next, 50);
        let default = ReparamOptions::default();
        assert!(constant_grid(&t, &default, false, false).is_some());
        assert!(constant_grid(&t, &default, true, false).is_none());
        assert!(constant_grid(&t, &default, false, true).is_none());
        let others = [
            ReparamOptions {
                speed: SpeedCurve::EaseInOut,
                ..default.clone()
            },
            ReparamOptions {
                keys: KeyMode::Fit,
                ..default.clone()
            },
            ReparamOptions {
                interpolation: OutputInterpolation::Cubic,
                ..default.clone()
            },
            ReparamOptions {
                method: Method::Adaptive,
                ..default.clone()
            },
        ];
        for options in &others {
            assert!(
                constant_grid(&t, options, false, false).is_none(),
                "{options:?}"
            );
        }
        // A hold: two keys at one place.
        let mut values = t.values().to_vec();
        values[20] = values[19];
        let held = Track::linear(t.times().to_vec(), values).expect("a track");
        assert!(constant_grid(&held, &default, false, false).is_none());
    }
}
