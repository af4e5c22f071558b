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
    // A path alone is measured: one that does not move has zero length, at the origin or not.
    for p in [glam::DVec3::ZERO, glam::DVec3::ONE] {
        let still = Path::polyline(&[p, p, p]);
        assert_eq!(
            reparameterize_path(&still, &[], 0.0, &o),
            Err(Skip::ZeroLength)
        );
    }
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

/// Samples per key interval when a tolerance is measured between keys.
const DENSE: usize = 50;

/// The largest distance, relative to the path length, between `baked` and the true motion
/// `P(u(S(τ)·L))` along `source`'s path, at its keys and `DENSE` instants inside each key
/// interval (times as stored, `f32`).
fn true_motion_error(source: &Track, baked: &Track, speed: &SpeedCurve) -> f64 {
    let path = source.path();
    let table = ArclenTable::new(&path, Method::Gauss, 1e-12);
    let length = table.length();
    let (t0, t1) = (f64::from(baked.start()), f64::from(baked.end()));
    let times = baked.times();
    let mut worst: f64 = 0.0;
    for pair in times.windows(2) {
        let (a, b) = (f64::from(pair[0]), f64::from(pair[1]));
        for j in 0..=DENSE {
            let t = (a + (b - a) * j as f64 / DENSE as f64) as f32;
            let tau = (f64::from(t) - t0) / (t1 - t0);
            let want = path.eval(table.inv_arclen(speed.eval(tau) * length));
            let got = baked.sample(t).as_dvec3();
            worst = worst.max((got - want).length() / length);
        }
    }
    worst
}

/// Curves whose acceleration is smooth, and those whose acceleration jumps where a phase ends.
const SMOOTH: [&str; 6] = [
    "ease-in",
    "ease-out",
    "ease-in-out",
    "smoothstep",
    "smootherstep",
    "cubic-bezier:0.42,0,0.58,1",
];
const PIECEWISE: [&str; 2] = ["trapezoid:0.2,0.7", "sine-ramp:0.3,0.8"];

/// Rounding of positions and times to `f32` on top of a tolerance.
const F32_SLACK: f64 = 1e-6;

fn bake(source: &Track, speed: &str, interp: OutputInterpolation, fps: f64, d: f64) -> Track {
    let opts = ReparamOptions {
        timing: Timing::Duration(d),
        fps,
        ..options(speed, interp)
    };
    reparameterize(source, &opts).unwrap().track
}

/// The README's LINEAR tolerance, measured at 50 instants in every key interval of short and
/// long eased clips at the default 30 fps: the distance travelled (here on paths without curves,
/// where it is the distance from the true motion) is within 2.5e-4 of `S(τ)` under the smooth
/// curves, and 3.9e-4 under the two whose acceleration jumps (3.86e-4 measured: the midpoint
/// test of the refinement does not see the largest stray, which sits next to the jump). Without
/// the refinement a 0.2 s ease-in strays by 9e-3.
#[test]
fn linear_output_follows_s_within_its_tolerance_between_keys() {
    let line = Track::linear(vec![0.0, 0.3], vec![Vec3::ZERO, Vec3::new(3.0, 4.0, 0.0)]).unwrap();
    for (name, source) in [("line", line), ("polyline", uneven_polyline())] {
        for duration in [0.2, 1.0] {
            for (curves, tol) in [(&SMOOTH[..], LINEAR_TOLERANCE), (&PIECEWISE[..], 3.9e-4)] {
                for &speed in curves {
                    let baked = bake(&source, speed, OutputInterpolation::Linear, 30.0, duration);
                    let e = true_motion_error(&source, &baked, &speed.parse().unwrap());
                    assert!(
                        e <= tol + F32_SLACK,
                        "{name} {duration} s {speed}: off S(τ) by {e:e} > {tol:e}"
                    );
                    // The grid alone (7 or 31 keys) is refined.
                    assert!(baked.len() > 31 * duration as usize + 7, "{}", baked.len());
                }
            }
        }
    }
    // On a curved path, the distance travelled along it (of the closest point) is what S(τ)
    // is about.
    let source = cubic_circle(7);
    for &speed in SMOOTH.iter().chain(&PIECEWISE) {
        let baked = bake(&source, speed, OutputInterpolation::Linear, 30.0, 0.2);
        let speed: SpeedCurve = speed.parse().unwrap();
        let d = deviation(&source, &baked, &speed, DENSE).unwrap();
        assert!(
            d.profile <= LINEAR_TOLERANCE + F32_SLACK,
            "loop {speed:?}: {:e}",
            d.profile
        );
    }
}

/// LINEAR chords of a curved path: keys are added until every chord is within 2.5e-4 of the
/// length of the true motion, measured at 50 instants in every key interval, and no more than
/// that takes; at 2 fps around a loop of radius 2 the grid's chords alone are off by 5e-3.
#[test]
fn linear_chords_stay_within_their_tolerance_of_a_curved_path() {
    let source = cubic_circle(7);
    for fps in [2.0, 30.0] {
        for speed in ["constant", "ease-in-out"] {
            let baked = bake(&source, speed, OutputInterpolation::Linear, fps, 6.0);
            let e = true_motion_error(&source, &baked, &speed.parse().unwrap());
            assert!(
                e <= LINEAR_TOLERANCE + F32_SLACK,
                "{fps} fps {speed}: {e:e}"
            );
            // A chord of 1/n of a circle is off it by π/(4n²) of the length at its middle: 48
            // chords are 3.4e-4 off, 96 are 8.5e-5. So the 12 intervals of the 2 fps grid are
            // halved three times, and the 180 of 30 fps (2.4e-5) not at all.
            let want = if fps == 2.0 { 97 } else { 181 };
            assert_eq!(baked.len(), want, "{fps} fps {speed}");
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

/// The README's CUBICSPLINE tolerance, measured at 50 instants in every key interval: within
/// 2.6e-5 of the path length of the true motion at 30 fps (2.52e-5 measured, on a loop of 16
/// segments: the refinement tests interval midpoints only), and so at lower key rates on an
/// unevenly timed loop, now that a key goes where each source key is reached (2.53e-5 at
/// 10 fps; it was 2.91e-5 at 10, 4 and 2 fps without them).
#[test]
fn cubic_output_stays_within_its_tolerance_of_the_true_motion_between_keys() {
    let line = Track::linear(vec![0.0, 0.3], vec![Vec3::ZERO, Vec3::new(3.0, 4.0, 0.0)]).unwrap();
    let sources = [
        ("line", line),
        ("polyline", uneven_polyline()),
        ("uneven loop", cubic_circle(7)),
        ("loop 16", cubic_circle(16)),
    ];
    for (name, source) in &sources {
        for &speed in SMOOTH.iter().chain(&PIECEWISE).chain(&["constant"]) {
            let baked = bake(source, speed, OutputInterpolation::Cubic, 30.0, 0.2);
            let e = true_motion_error(source, &baked, &speed.parse().unwrap());
            assert!(e <= 2.6e-5, "{name} {speed}: off the true motion by {e:e}");
        }
    }
    for fps in [10.0, 4.0, 2.0] {
        let baked = bake(
            &sources[2].1,
            "constant",
            OutputInterpolation::Cubic,
            fps,
            1.0,
        );
        let e = true_motion_error(&sources[2].1, &baked, &SpeedCurve::Constant);
        assert!(e <= 2.6e-5, "uneven loop at {fps} fps: {e:e}");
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
/// Refinement halves a key interval at most 12 times: a curve whose speed is infinite at the
/// start (`S ≈ √τ` there) would need 15 halvings of the first frame to meet the tolerance, and
/// gets 12: the first key after the start is 1/4096 of a frame in. With an infinite speed
/// cubic output stays finite.
#[test]
fn refinement_stops_after_twelve_halvings() {
    let source = Track::linear(vec![0.0, 1.0], vec![Vec3::ZERO, Vec3::new(0.0, 0.0, 6.0)]).unwrap();
    let frame = 1.0 / 30.0;
    for interp in [OutputInterpolation::Linear, OutputInterpolation::Cubic] {
        let baked = bake(&source, "cubic-bezier:0,1,0,1", interp, 30.0, 1.0);
        let times = baked.times();
        let first = f64::from(times[1]);
        assert!(
            (first - frame / 4096.0).abs() < 1e-3 * frame / 4096.0,
            "{interp:?}: first key at {first} s, {} frames",
            first / frame
        );
        let finest = times
            .windows(2)
            .map(|w| f64::from(w[1] - w[0]))
            .fold(f64::INFINITY, f64::min);
        assert!(finest >= 0.999 * frame / 4096.0, "{interp:?}: {finest}");
        assert!(baked.outputs().iter().all(|v| v.is_finite()), "{interp:?}");
    }
}

/// A path whose segments do not join (the library takes any segments) jumps where they meet:
/// no chord across the jump comes within the tolerance, and refinement stops after 12
/// halvings there, for LINEAR and CUBICSPLINE output alike (of the grid's frame for LINEAR;
/// CUBICSPLINE output has a key where the joint is reached, so its intervals there start
/// shorter, from the grid key before it at 13/30 s).
#[test]
fn refinement_of_a_jump_stops_after_twelve_halvings() {
    use crate::math::curve::cubic::Cubic;
    use glam::DVec3;
    let arc = |c: DVec3, r: f64| {
        Cubic::hermite(
            c + r * DVec3::X,
            DVec3::new(0.0, 1.5 * r, 0.0),
            c + r * DVec3::Y,
            DVec3::new(-1.5 * r, 0.0, 0.0),
        )
    };
    // The jump is reached after 1/2.3 of the length: at 0.435 s, between grid keys, so that
    // the halvings around it go both ways.
    let path = Path::new(vec![
        arc(DVec3::ZERO, 1.0),
        arc(DVec3::new(5.0, 5.0, 0.0), 1.3),
    ]);
    let frame = 1.0 / 30.0;
    for interpolation in [OutputInterpolation::Linear, OutputInterpolation::Cubic] {
        let o = ReparamOptions {
            interpolation,
            timing: Timing::Duration(1.0),
            ..ReparamOptions::default()
        };
        let baked = reparameterize_path(&path, &[], 0.0, &o).unwrap().track;
        let finest = baked
            .times()
            .windows(2)
            .map(|w| f64::from(w[1] - w[0]))
            .fold(f64::INFINITY, f64::min);
        let first = match interpolation {
            OutputInterpolation::Linear => frame,
            OutputInterpolation::Cubic => 1.0 / 2.3 - 13.0 / 30.0,
        };
        let want = first / 4096.0;
        assert!(
            finest > 0.9 * want && finest < 1.01 * want,
            "{interpolation:?}: finest interval {finest} s, {} frames",
            finest / frame
        );
    }
}

/// Late in a long timeline `f32` time has few steps in a frame (at 100,000 s one step is
/// 1/128 s): refinement stops where the middle of a key interval rounds onto its ends, and the
/// keys stay strictly increasing.
#[test]
fn refinement_stops_at_the_resolution_of_f32_time() {
    let source = Track::linear(
        vec![100_000.0, 100_000.1],
        vec![Vec3::ZERO, Vec3::new(0.0, 3.0, 4.0)],
    )
    .unwrap();
    let step = 1.0 / 128.0;
    for interp in [OutputInterpolation::Linear, OutputInterpolation::Cubic] {
        for speed in ["ease-in-out", "cubic-bezier:0,1,0,1"] {
            let opts = options(speed, interp);
            let out = reparameterize(&source, &opts).unwrap();
            let times = out.track.times();
            assert!(
                times.windows(2).all(|w| w[1] - w[0] >= step),
                "{interp:?} {speed}: {times:?}"
            );
            // Every f32 step of the clip that the curve needs has its key.
            assert!(times.len() >= 8, "{interp:?} {speed}: {times:?}");
        }
    }
    // The same for the chords of a curved path (a loop of radius 2 in 0.25 s).
    let loop_ = cubic_circle(7);
    let late = Track::cubic(
        loop_.times().iter().map(|t| 100_000.0 + t).collect(),
        loop_.values().to_vec(),
        loop_.in_tangents().to_vec(),
        loop_.out_tangents().to_vec(),
    )
    .unwrap();
    let opts = ReparamOptions {
        timing: Timing::Duration(0.25),
        ..ReparamOptions::default()
    };
    let out = reparameterize(&late, &opts).unwrap();
    let times = out.track.times();
    assert!(
        times.windows(2).all(|w| w[1] - w[0] >= step),
        "loop: {times:?}"
    );
    assert_eq!(times.len(), 33, "every f32 step of the 0.25 s: {times:?}");
}

/// Refinement adds at most as many keys as the grid has plus 1024 (`REFINE_EXTRA`): 1000 jumps
/// back and forth would take 12 halvings each, and the output stops at the budget, within
/// [`key_bound`].
#[test]
fn refinement_stops_at_its_budget() {
    use crate::math::curve::cubic::Cubic;
    use glam::DVec3;
    let arcs: Vec<Cubic> = (0..1000)
        .map(|i| {
            let c = DVec3::new(5.0 * f64::from(i % 2), 0.0, 0.0);
            Cubic::hermite(
                c + DVec3::X,
                DVec3::new(0.0, 1.5, 0.0),
                c + DVec3::Y,
                DVec3::new(-1.5, 0.0, 0.0),
            )
        })
        .collect();
    let path = Path::new(arcs);
    let o = ReparamOptions {
        timing: Timing::Duration(1.0),
        ..ReparamOptions::default()
    };
    let baked = reparameterize_path(&path, &[], 0.0, &o).unwrap().track;
    // 31 keys on the grid (0, 1/30, …, 1 s), and 31 + 1024 added.
    assert_eq!(baked.len(), 31 + 31 + REFINE_EXTRA);
    assert!(baked.len() <= key_bound(1.0, 30.0, 1001, true));
}

/// Constant speed along a straight path needs no refinement: the grid and the end alone.
#[test]
fn constant_speed_on_a_line_adds_no_keys() {
    let source = uneven_polyline();
    for interp in [OutputInterpolation::Linear, OutputInterpolation::Cubic] {
        let baked = bake(&source, "constant", interp, 30.0, 2.0);
        assert_eq!(baked.len(), 61, "{interp:?}");
    }
}

/// Paths that span less than 1024 `f32` steps of their coordinates are skipped as
/// `BelowPrecision`, from a track's keys and from a path alone; one just above is baked.
#[test]
fn rounding_noise_is_skipped_as_below_precision() {
    let o = ReparamOptions::default();
    // At 10,000 an f32 step is 2⁻¹⁰ (0.00098 units); the threshold is
    // 1024·f32::EPSILON·10⁴ = 1.22 units.
    let at = |dx: f32| {
        Track::linear(
            vec![0.0, 1.0, 2.0],
            vec![
                Vec3::new(1e4, 5.0, 0.0),
                Vec3::new(1e4 + dx, 5.0, 0.0),
                Vec3::new(1e4, 5.0, 0.0),
            ],
        )
        .unwrap()
    };
    for dx in [0.0009765625, 0.5, 1.2] {
        assert_eq!(
            reparameterize(&at(dx), &o),
            Err(Skip::BelowPrecision),
            "{dx}"
        );
    }
    for dx in [1.25, 2.0] {
        assert!(reparameterize(&at(dx), &o).is_ok(), "{dx}");
    }
    // Exactly 1024 steps (at 8192 a step is 2⁻¹⁰, so 1 unit) is motion, not noise.
    let edge = Track::linear(
        vec![0.0, 1.0],
        vec![Vec3::new(-8192.0, 0.0, 0.0), Vec3::new(-8191.0, 0.0, 0.0)],
    )
    .unwrap();
    assert!(reparameterize(&edge, &o).is_ok());
    let noise = Path::polyline(&[
        glam::DVec3::new(1e4, 0.0, 0.0),
        glam::DVec3::new(1e4 + 0.25, 0.0, 0.0),
    ]);
    assert_eq!(
        reparameterize_path(&noise, &[], 0.0, &o),
        Err(Skip::BelowPrecision)
    );
    let motion = Path::polyline(&[
        glam::DVec3::new(1e4, 0.0, 0.0),
        glam::DVec3::new(1e4 + 2.0, 0.0, 0.0),
    ]);
    assert!(reparameterize_path(&motion, &[], 0.0, &o).is_ok());
    assert_eq!(
        Skip::BelowPrecision.to_string(),
        "the path spans only f32 rounding noise (under 1024 ulps of its coordinates)"
    );
}

/// The report's "before" statistics are the source's own: speeds 0.5 and 2 over 2 s and 1 s.
#[test]
fn speed_before_is_the_sources() {
    let source = uneven_polyline();
    let out = reparameterize(&source, &ReparamOptions::default()).unwrap();
    let want = source.speed_stats();
    let got = out.speed_before;
    for (name, a, b) in [
        ("min", got.min, want.min),
        ("mean", got.mean, want.mean),
        ("max", got.max, want.max),
        ("cv", got.cv, want.cv),
    ] {
        assert!((a - b).abs() < 1e-9, "{name}: {a} vs {b}");
    }
    assert!(
        (got.min - 0.5).abs() < 1e-9 && (got.max - 2.0).abs() < 1e-9,
        "{got:?}"
    );
    assert_eq!(out.key_lengths, vec![0.0, 1.0, 3.0]);
    // A path alone has no timing to measure.
    let path = source.path();
    let along = reparameterize_path(&path, &[1], 0.0, &ReparamOptions::default()).unwrap();
    assert_eq!(along.speed_before, SpeedStats::default());
    assert_eq!(along.track.end(), 2.0, "one second per segment");
}

/// Keys that share one time have no duration to keep, but a duration asked for gives them one.
#[test]
fn an_instant_track_bakes_with_a_duration_asked_for() {
    let instant = Track::linear(vec![1.0, 1.0], vec![Vec3::ZERO, Vec3::X]).unwrap();
    let keep = ReparamOptions::default();
    assert_eq!(reparameterize(&instant, &keep), Err(Skip::ZeroDuration));
    let timed = ReparamOptions {
        timing: Timing::Duration(2.0),
        ..ReparamOptions::default()
    };
    let out = reparameterize(&instant, &timed).unwrap();
    assert_eq!((out.track.start(), out.track.end()), (1.0, 3.0));
    assert_eq!(out.track.len(), 61);
}

#[test]
fn collapse_messages_name_what_was_asked() {
    let message = |timing| {
        ReparamOptions {
            timing,
            ..ReparamOptions::default()
        }
        .collapse_message()
    };
    assert_eq!(
        message(Timing::Duration(1e-30)),
        "the duration asked for (1e-30 s) makes the motion last less than 1e-3 of a frame at \
         30 fps, so its keys would collapse into one"
    );
    assert!(
        message(Timing::Velocity(1e30)).starts_with("the velocity asked for (1e30 units/s) makes")
    );
    assert!(message(Timing::Keep).starts_with("the timing asked for makes"));
}
