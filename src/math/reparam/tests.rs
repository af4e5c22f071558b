//! Resampling against the motion a user asked for.

use glam::Vec3;

use super::*;
use crate::math::measure::deviation;

fn uneven_polyline() -> Track {
    // 1 unit along x in 2 s, then 2 units along y in 1 s: speeds 0.5 and 2.
    Track::linear(
        vec![0.0, 2.0, 3.0],
        vec![Vec3::ZERO, Vec3::X, Vec3::new(1.0, 2.0, 0.0)],
    )
    .unwrap()
}

/// A circle of radius 2 as an unevenly timed CUBICSPLINE track with exact tangents.
fn cubic_circle(segments: usize) -> Track {
    let mut times = Vec::new();
    let mut values = Vec::new();
    let mut tangents = Vec::new();
    let mut t = 0.0f32;
    for i in 0..=segments {
        let theta = std::f32::consts::TAU * i as f32 / segments as f32;
        times.push(t);
        values.push(Vec3::new(2.0 * theta.cos(), 2.0 * theta.sin(), 0.0));
        tangents.push(Vec3::new(-theta.sin(), theta.cos(), 0.0));
        t += if i % 2 == 0 { 0.4 } else { 1.3 };
    }
    // Scale tangents per key to dθ/dt of the intervals around it (units per second).
    let dtheta = std::f32::consts::TAU / segments as f32;
    let mut ins = Vec::new();
    let mut outs = Vec::new();
    for i in 0..=segments {
        let before = if i > 0 { times[i] - times[i - 1] } else { 1.0 };
        let after = if i < segments {
            times[i + 1] - times[i]
        } else {
            1.0
        };
        ins.push(tangents[i] * 2.0 * dtheta / before);
        outs.push(tangents[i] * 2.0 * dtheta / after);
    }
    Track::cubic(times, values, ins, outs).unwrap()
}

fn options(speed: &str, interpolation: OutputInterpolation) -> ReparamOptions {
    ReparamOptions {
        speed: speed.parse().unwrap(),
        interpolation,
        ..ReparamOptions::default()
    }
}

#[test]
fn uneven_linear_becomes_constant_speed_through_its_corner() {
    let source = uneven_polyline();
    let out = reparameterize(&source, &ReparamOptions::default()).unwrap();
    let t = &out.track;
    assert!((out.length - 3.0).abs() < 1e-12);
    assert_eq!(t.start(), 0.0);
    assert_eq!(t.end(), 3.0);
    assert_eq!(t.values()[0], Vec3::ZERO);
    assert_eq!(*t.values().last().unwrap(), Vec3::new(1.0, 2.0, 0.0));
    // The corner is reached after 1 of 3 units: at 1 s, on the 30 fps grid.
    let corner = t.times().iter().position(|&x| (x - 1.0).abs() < 1e-6);
    let corner = corner.expect("a key at the corner");
    assert_eq!(
        t.values()[corner],
        Vec3::X,
        "the corner key is the original vertex"
    );
    assert_eq!(t.len(), 91, "the corner replaces the grid key at 1 s");
    let stats = t.speed_stats();
    assert!((stats.mean - 1.0).abs() < 1e-5, "{stats:?}");
    assert!(stats.cv < 1e-5, "constant speed: {stats:?}");
    let before = source.speed_stats();
    assert!(before.cv > 0.1);
}

#[test]
fn corner_off_the_grid_gets_its_own_key() {
    let source = Track::linear(
        vec![0.0, 1.0, 2.0],
        vec![Vec3::ZERO, Vec3::X * 0.7, Vec3::new(0.7, 1.0, 0.0)],
    )
    .unwrap();
    let out = reparameterize(&source, &ReparamOptions::default()).unwrap();
    // Corner at 0.7/1.7 of the length: t = 2·0.7/1.7 ≈ 0.8235 s, between grid keys.
    let want = 2.0 * 0.7 / 1.7;
    let k = out
        .track
        .times()
        .iter()
        .position(|&x| (f64::from(x) - want).abs() < 1e-6);
    assert!(k.is_some(), "{:?}", out.track.times());
    assert_eq!(out.track.len(), 62);
}

#[test]
fn follows_every_speed_curve_on_a_cubic_path() {
    let source = cubic_circle(7);
    let curves = [
        "constant",
        "ease-in",
        "ease-out",
        "ease-in-out",
        "smoothstep",
        "smootherstep",
        "trapezoid:0.2,0.7",
        "sine-ramp:0.3,0.8",
        "cubic-bezier:0.42,0,0.58,1",
    ];
    for name in curves {
        for (interp, tol) in [
            (OutputInterpolation::Linear, 1e-3),
            (OutputInterpolation::Cubic, 1e-4),
        ] {
            let opts = options(name, interp);
            let out = reparameterize(&source, &opts).unwrap();
            let d = deviation(&source, &out.track, &opts.speed, 8).unwrap();
            assert!(
                d.profile < tol,
                "{name} {interp:?}: profile off by {:e}",
                d.profile
            );
            if interp == OutputInterpolation::Cubic {
                assert!(d.path < 1e-4, "{name}: path off by {:e}", d.path);
            }
            // Same start and end.
            assert_eq!(out.track.start(), source.start());
            assert_eq!(out.track.end(), source.end());
            assert_eq!(out.track.values()[0], source.values()[0]);
            assert_eq!(out.track.values().last(), source.values().last());
        }
    }
}

#[test]
fn cubic_output_keeps_linear_corners_sharp() {
    let source = uneven_polyline();
    let opts = options("ease-in-out", OutputInterpolation::Cubic);
    let out = reparameterize(&source, &opts).unwrap();
    let t = &out.track;
    let k = t.values().iter().position(|&v| v == Vec3::X).unwrap();
    // Into the corner along +x, out of it along +y.
    assert!(t.in_tangents()[k].y.abs() < 1e-6 && t.in_tangents()[k].x > 0.0);
    assert!(t.out_tangents()[k].x.abs() < 1e-6 && t.out_tangents()[k].y > 0.0);
    let d = deviation(&source, t, &opts.speed, 16).unwrap();
    assert!(d.path < 1e-7, "left the polyline by {:e}", d.path);
    assert!(d.profile < 1e-4, "{:e}", d.profile);
}

#[test]
fn holds_vanish_and_jumps_become_path() {
    // Moves 1 unit, holds for 2 s, jumps 1 unit at t = 3, moves 1 more.
    let source = Track::linear(
        vec![0.0, 1.0, 3.0, 3.0, 4.0],
        vec![
            Vec3::ZERO,
            Vec3::X,
            Vec3::X,
            Vec3::new(2.0, 0.0, 0.0),
            Vec3::new(3.0, 0.0, 0.0),
        ],
    )
    .unwrap();
    let dropped = ReparamOptions {
        holds: Holds::Drop,
        ..ReparamOptions::default()
    };
    let out = reparameterize(&source, &dropped).unwrap();
    assert!((out.length - 3.0).abs() < 1e-12);
    // Straight line at constant speed: 3 units in 4 s.
    for i in 0..=40 {
        let t = i as f32 * 0.1;
        let p = out.track.sample(t);
        assert!((p.x - 0.75 * t).abs() < 1e-5, "at {t}: {p}");
    }
}

#[test]
fn duration_and_velocity_move_the_end() {
    let source = uneven_polyline();
    let d = ReparamOptions {
        timing: Timing::Duration(8.0),
        ..ReparamOptions::default()
    };
    let out = reparameterize(&source, &d).unwrap();
    assert_eq!((out.track.start(), out.track.end()), (0.0, 8.0));
    assert_eq!(out.track.len(), 241);
    let v = ReparamOptions {
        timing: Timing::Velocity(2.0),
        ..ReparamOptions::default()
    };
    let out = reparameterize(&source, &v).unwrap();
    assert_eq!(out.track.end(), 1.5, "3 units at 2 units/s");
    assert!((out.track.speed_stats().mean - 2.0).abs() < 1e-5);
}

#[test]
fn skips_what_is_not_a_path() {
    let step = Track::new(
        Interpolation::Step,
        vec![0.0, 1.0],
        vec![Vec3::ZERO, Vec3::X],
    )
    .unwrap();
    let o = ReparamOptions::default();
    assert_eq!(reparameterize(&step, &o), Err(Skip::Step));
    let one = Track::linear(vec![0.0], vec![Vec3::X]).unwrap();
    assert_eq!(reparameterize(&one, &o), Err(Skip::SingleKey));
    let still = Track::linear(vec![0.0, 1.0, 2.0], vec![Vec3::X; 3]).unwrap();
    assert_eq!(reparameterize(&still, &o), Err(Skip::ZeroLength));
    let instant = Track::linear(vec![1.0, 1.0], vec![Vec3::ZERO, Vec3::X]).unwrap();
    assert_eq!(reparameterize(&instant, &o), Err(Skip::ZeroDuration));
}

/// Baking an already constant-speed track again gives the same motion (under an easing
/// curve a second bake would ease the eased motion again, so idempotence is for `constant`).
#[test]
fn baking_twice_changes_nothing_beyond_f32_noise() {
    let cases = [
        (uneven_polyline(), OutputInterpolation::Linear),
        (uneven_polyline(), OutputInterpolation::Cubic),
        (cubic_circle(5), OutputInterpolation::Cubic),
    ];
    for (source, interp) in cases {
        let opts = options("constant", interp);
        let once = reparameterize(&source, &opts).unwrap().track;
        let twice = reparameterize(&once, &opts).unwrap().track;
        let scale = 1.0
            + source
                .values()
                .iter()
                .map(|v| v.length())
                .fold(0.0, f32::max);
        for i in 0..=400 {
            let t = source.start() + (source.end() - source.start()) * i as f32 / 400.0;
            let (a, b) = (once.sample(t), twice.sample(t));
            assert!(
                (a - b).length() < 2e-6 * scale,
                "{interp:?} at {t}: {a} vs {b}"
            );
        }
        assert!(
            twice.len() <= once.len() + 1,
            "{} keys became {}",
            once.len(),
            twice.len()
        );
    }
}

#[test]
fn the_warp_is_the_schedule_the_keys_were_placed_with() {
    // Where the baked motion is at time t, the source was at w(t): the warp is built from the
    // same arc-length schedule as the keys, under any curve and duration.
    let source = Track::linear(
        vec![0.0, 1.0, 3.0, 3.5],
        vec![
            Vec3::ZERO,
            Vec3::X,
            Vec3::new(1.0, 3.0, 0.0),
            Vec3::new(2.0, 3.0, 0.0),
        ],
    )
    .unwrap();
    for (speed, timing) in [
        (SpeedCurve::Constant, Timing::Keep),
        (SpeedCurve::EaseInOut, Timing::Duration(5.0)),
        (SpeedCurve::Smoothstep, Timing::Velocity(2.0)),
    ] {
        let options = ReparamOptions {
            speed,
            timing,
            ..ReparamOptions::default()
        };
        let baked = reparameterize(&source, &options).unwrap();
        let (t0, t1) = baked.warp.span();
        assert_eq!(t1 as f32, baked.track.end());
        for i in 0..=1000 {
            let t = t0 + (t1 - t0) * f64::from(i) / 1000.0;
            let at = baked.track.sample(t as f32);
            let there = source.sample(baked.warp.eval(t) as f32);
            // Between keys LINEAR output follows chords: within its tolerance of the length.
            assert!(
                (at - there).length() < 2.0 * LINEAR_TOLERANCE as f32 * baked.length as f32,
                "{options:?} at {t}: {at} vs {there}"
            );
        }
    }
}

#[test]
fn corners_closer_than_a_frame_keep_their_keys() {
    // A zig-zag of 6 corners baked into 1e-4 s: corner keys microseconds apart.
    let points: Vec<Vec3> = (0..8)
        .map(|i| Vec3::new(i as f32, (i % 2) as f32, 0.0))
        .collect();
    let times: Vec<f32> = (0..8).map(|i| i as f32).collect();
    let source = Track::linear(times, points.clone()).unwrap();
    for interpolation in [OutputInterpolation::Linear, OutputInterpolation::Cubic] {
        let options = ReparamOptions {
            timing: Timing::Duration(1e-4),
            interpolation,
            ..ReparamOptions::default()
        };
        let out = reparameterize(&source, &options).unwrap();
        assert_eq!(
            out.track.len(),
            8,
            "{interpolation:?}: {:?}",
            out.track.times()
        );
        assert_eq!(out.track.values(), &points[..], "every vertex, bit for bit");
        let d = deviation(&source, &out.track, &SpeedCurve::Constant, 16).unwrap();
        assert!(
            d.path < 1e-6 && d.profile < 1e-3,
            "{interpolation:?}: {d:?}"
        );
    }
}

#[test]
fn corners_that_would_share_an_f32_time_refuse_the_channel() {
    // At 1e6 s, f32 time steps are 1/16 s: a 0.05 s motion puts its corner on the start's time.
    let source = Track::linear(
        vec![1.0e6, 1.0e6 + 1.0, 1.0e6 + 3.0],
        vec![Vec3::ZERO, Vec3::X, Vec3::new(1.0, 4.0, 0.0)],
    )
    .unwrap();
    let options = ReparamOptions {
        timing: Timing::Duration(0.05),
        ..ReparamOptions::default()
    };
    assert_eq!(
        reparameterize(&source, &options).map(|r| r.track.len()),
        Err(Skip::CornersCollide)
    );
    assert!(
        options
            .refusal(Skip::CornersCollide)
            .unwrap()
            .contains("--duration 0.05 s")
    );
    // Its own timing is fine.
    assert!(reparameterize(&source, &ReparamOptions::default()).is_ok());
    // A corner a hair from the end (a jump of 1e-7 at the last time) keeps its key one f32
    // step before the end.
    let end = Vec3::new(1.0, 1.0, 1e-7);
    let hair = Track::linear(
        vec![0.0, 1.0, 2.0, 2.0],
        vec![Vec3::ZERO, Vec3::X, Vec3::new(1.0, 1.0, 0.0), end],
    )
    .unwrap();
    let out = reparameterize(&hair, &ReparamOptions::default()).unwrap();
    let t = &out.track;
    assert_eq!((t.end(), *t.values().last().unwrap()), (2.0, end));
    assert_eq!(t.values()[t.len() - 2], Vec3::new(1.0, 1.0, 0.0));
}
