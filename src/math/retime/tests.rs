use glam::{Quat, Vec3};

use super::*;
use crate::math::reparam::{Holds, ReparamOptions, Timing, reparameterize};
use crate::math::speed::SpeedCurve;
use crate::math::track::Track;

/// A driver: 1 unit in the first second, 3 units in the next two (uneven speed).
fn warp(speed: SpeedCurve, timing: Timing) -> TimeWarp {
    let track = Track::linear(
        vec![0.0, 1.0, 3.0],
        vec![Vec3::ZERO, Vec3::X, Vec3::X * 4.0],
    )
    .unwrap();
    let options = ReparamOptions {
        speed,
        timing,
        ..ReparamOptions::default()
    };
    reparameterize(&track, &options).unwrap().warp
}

/// A rotation about y by `turns` full turns over 0..3 s, in `n` LINEAR keys.
fn spin(n: usize, turns: f32) -> Keys {
    let mut times = Vec::new();
    let mut outputs = Vec::new();
    for i in 0..n {
        let x = i as f32 / (n - 1) as f32;
        times.push(3.0 * x);
        let q = Quat::from_rotation_y(turns * std::f32::consts::TAU * x);
        outputs.extend(q.to_array());
    }
    Keys {
        interpolation: Interpolation::Linear,
        times,
        width: 4,
        outputs,
    }
}

/// The largest deviation of `out` from `source(w(t))` on a dense grid over the output's keys
/// and beyond (2000 points, between keys as well as at them), measured independently of
/// [`measure`].
fn dense(out: &Keys, source: &Keys, w: &TimeWarp, kind: ValueKind) -> f64 {
    let range = source.range();
    let (a, b) = (
        f64::from(out.times[0]) - 0.1,
        f64::from(*out.times.last().unwrap()) + 0.1,
    );
    (0..=2000)
        .map(|i| {
            let t = a + (b - a) * f64::from(i) / 2000.0;
            distance(
                &out.sample(t, kind),
                &source.sample(w.eval(t), kind),
                kind,
                range,
            )
        })
        .fold(0.0, f64::max)
}

fn increasing(keys: &Keys) -> bool {
    keys.times.windows(2).all(|p| p[0] < p[1])
}

#[test]
fn linear_rotation_under_constant_speed_moves_its_keys_exactly() {
    let w = warp(SpeedCurve::Constant, Timing::Keep);
    let source = spin(13, 1.0);
    let r = retime(&source, ValueKind::Rotation, &w, 10_000);
    // Every source key moved to w⁻¹(t_k); the warp bends at 0.75 s, where the source key at
    // 1 s goes: no key added.
    assert_eq!(r.keys.len(), 13);
    assert!(r.max_deviation < 1e-5, "{}", r.max_deviation);
    // Only the keys are measured here (the warp is linear between them): measured densely,
    // the output is no further off than that, but for rounding.
    let d = dense(&r.keys, &source, &w, ValueKind::Rotation);
    assert!(
        d < 1e-5 && d <= r.max_deviation + 1e-6,
        "{d} vs {}",
        r.max_deviation
    );
    // The source key at 1 s (a third of a turn) is now at 0.75 s, with its value exactly.
    let k = r.keys.times.iter().position(|&t| t == 0.75).unwrap();
    assert_eq!(&r.keys.outputs[4 * k..4 * k + 4], &source.outputs[16..20]);
    assert!(increasing(&r.keys));
}

#[test]
fn eased_curves_and_new_durations_add_keys_until_within_tolerance() {
    for (speed, timing) in [
        (SpeedCurve::EaseInOut, Timing::Keep),
        (SpeedCurve::Constant, Timing::Duration(5.0)),
        (SpeedCurve::EaseIn, Timing::Duration(1.5)),
    ] {
        let w = warp(speed.clone(), timing);
        let source = spin(13, 2.0);
        let r = retime(&source, ValueKind::Rotation, &w, 10_000);
        let d = dense(&r.keys, &source, &w, ValueKind::Rotation);
        assert!(d < ROTATION_TOLERANCE, "{speed:?} {timing:?}: {d} rad");
        assert!(r.max_deviation < ROTATION_TOLERANCE);
        assert!(increasing(&r.keys));
        // It ends when the driver does.
        let end = *r.keys.times.last().unwrap();
        assert!((f64::from(end) - w.span().1).abs() < 1e-6, "{end}");
    }
    // Without added keys (a budget of none) the same eased warp is measured off by far more:
    // the refinement is what keeps it within.
    let w = warp(SpeedCurve::EaseInOut, Timing::Keep);
    let bare = retime(&spin(13, 2.0), ValueKind::Rotation, &w, 0);
    assert!(
        bare.max_deviation > ROTATION_TOLERANCE,
        "{}",
        bare.max_deviation
    );
}

#[test]
fn step_keys_move_to_the_warped_times() {
    let w = warp(SpeedCurve::EaseInOut, Timing::Duration(6.0));
    let source = Keys {
        interpolation: Interpolation::Step,
        times: vec![0.0, 1.0, 2.0, 3.0],
        width: 3,
        outputs: (0..12).map(|i| i as f32).collect(),
    };
    let r = retime(&source, ValueKind::Vector, &w, 100);
    assert_eq!(r.keys.outputs, source.outputs);
    for (k, &t) in r.keys.times.iter().enumerate() {
        assert_eq!(t, w.inverse(f64::from(source.times[k])) as f32);
    }
    assert_eq!(r.max_deviation, 0.0);
    assert!(increasing(&r.keys));
}

#[test]
fn cubic_tangents_follow_the_warp() {
    // A scale that grows and shrinks with CUBICSPLINE keys (in, value, out per key).
    let v = |x: f32| [1.0 + x, 1.0, 1.0 - 0.5 * x];
    let source = Keys {
        interpolation: Interpolation::CubicSpline,
        times: vec![0.0, 1.5, 3.0],
        width: 3,
        outputs: [
            [0.0; 3],
            v(0.0),
            [1.0, 0.0, -0.5],
            [0.0; 3],
            v(1.0),
            [0.0; 3],
            [-1.0, 0.0, 0.5],
            v(0.0),
            [0.0; 3],
        ]
        .concat(),
    };
    for speed in [SpeedCurve::Constant, SpeedCurve::EaseInOut] {
        let w = warp(speed, Timing::Duration(4.0));
        let r = retime(&source, ValueKind::Vector, &w, 10_000);
        assert_eq!(r.keys.interpolation, Interpolation::CubicSpline);
        let d = dense(&r.keys, &source, &w, ValueKind::Vector);
        assert!(d < VALUE_TOLERANCE, "{d}");
        assert!(increasing(&r.keys));
        // The first key's out-tangent is the source's scaled by dw/dt there.
        let rate = w.rate(0.0, Side::After);
        assert!((f64::from(r.keys.outputs[6]) - rate).abs() < 1e-5);
    }
}

#[test]
fn weights_of_any_width_follow_the_warp() {
    let source = Keys {
        interpolation: Interpolation::Linear,
        times: vec![0.0, 0.5, 2.0, 3.0],
        width: 2,
        outputs: vec![0.0, 1.0, 1.0, 0.0, 0.0, 1.0, 1.0, 1.0],
    };
    let w = warp(SpeedCurve::Smoothstep, Timing::Keep);
    let r = retime(&source, ValueKind::Vector, &w, 10_000);
    assert_eq!(r.keys.outputs.len(), 2 * r.keys.len());
    assert!(dense(&r.keys, &source, &w, ValueKind::Vector) < VALUE_TOLERANCE);
}

#[test]
fn keys_inside_a_dropped_hold_happen_over_one_frame_and_none_is_lost() {
    let track = Track::linear(
        vec![0.0, 1.0, 2.0, 3.0],
        vec![Vec3::ZERO, Vec3::X, Vec3::X, Vec3::X * 2.0],
    )
    .unwrap();
    let dropped = ReparamOptions {
        holds: Holds::Drop,
        ..ReparamOptions::default()
    };
    let w = reparameterize(&track, &dropped).unwrap().warp;
    let source = spin(31, 1.0);
    let r = retime(&source, ValueKind::Rotation, &w, 10_000);
    assert!(increasing(&r.keys));
    // The hold is passed at 1.5 s: what the rotation did during it happens over the frame
    // around that time, and every source key is still there.
    assert!(r.keys.len() >= 31, "{}", r.keys.len());
    let at = |t: f64| r.keys.sample(t, ValueKind::Rotation);
    let d = |a: &[f64], b: &[f64]| distance(a, b, ValueKind::Rotation, 0.0);
    let (a, b) = w.hold_frames()[0];
    assert!(b - a <= 1.0 / 30.0 + 1e-9);
    assert!(d(&at(a), &source.sample(w.eval(a), ValueKind::Rotation)) < 1e-3);
    assert!(w.eval(a) < 1.0 && w.eval(b) > 2.0);
    assert!(d(&at(b), &source.sample(w.eval(b), ValueKind::Rotation)) < 1e-3);
    assert!(r.max_deviation < ROTATION_TOLERANCE);
}

/// A warp bends at the new time of every interior key of its driver, and every bend is a key
/// of the re-timed output: a 2-key spin under a driver of 6,000 uneven LINEAR keys gets about
/// 6,000 keys, more than a bound of its own keys alone (four times them plus 4,096) allowed.
/// `key_limit` of its keys and its driver's bounds what is written, also with every halving
/// the budget allows.
#[test]
fn the_key_limit_counts_the_bends_of_the_drivers_warp() {
    let n = 6000;
    let times: Vec<f32> = (0..n).map(|i| i as f32 / 30.0).collect();
    // Straight along x, each step a different length: every interior key is a bend of the warp.
    let values: Vec<Vec3> = (0..n)
        .map(|i| Vec3::X * (i as f32 + 0.3 * ((i * 7919) % 13) as f32))
        .collect();
    let track = Track::linear(times, values).unwrap();
    for speed in [SpeedCurve::Constant, SpeedCurve::EaseInOut] {
        let options = ReparamOptions {
            speed: speed.clone(),
            ..ReparamOptions::default()
        };
        let r = reparameterize(&track, &options).unwrap();
        let mut source = spin(2, 0.25);
        source.times = vec![0.0, (n - 1) as f32 / 30.0];
        let limit = key_limit(source.len(), n);
        let out = retime(&source, ValueKind::Rotation, &r.warp, limit);
        assert!(
            out.keys.len() <= limit,
            "{speed:?}: {} > {limit}",
            out.keys.len()
        );
        assert!(
            out.keys.len() > 4 * 2 + 4096,
            "{speed:?}: {}",
            out.keys.len()
        );
        assert!(
            out.max_deviation < ROTATION_TOLERANCE,
            "{speed:?}: {}",
            out.max_deviation
        );
    }
}

/// `at_near` is `at`, whatever the hint: the same value for times in and out of order, at keys,
/// between keys, at a jump (two keys at one time) and outside the keys.
#[test]
fn a_lookup_from_a_hint_finds_what_a_search_finds() {
    let mut source = spin(9, 0.7);
    // A jump: keys 4 and 5 at one time.
    source.times[5] = source.times[4];
    let (a, b) = (f64::from(source.times[0]), f64::from(source.times[8]));
    let mut next = crate::math::test_rng::uniform(0x9E37_79B9_7F4A_7C15);
    let mut cursor = Cursor::default();
    let mut times: Vec<f64> = source.times.iter().map(|&t| f64::from(t)).collect();
    times.extend((0..400).map(|_| a - 0.5 + (b - a + 1.0) * next()));
    for (i, &t) in times.iter().enumerate() {
        if i % 7 == 0 {
            cursor = Cursor::at((next() * 12.0) as usize);
        }
        // Bit for bit: the debug form tells -0.0 from 0.0.
        let near = source.at_near(t, ValueKind::Rotation, &cursor);
        let at = source.at(t, ValueKind::Rotation);
        assert_eq!(format!("{near:?}"), format!("{at:?}"), "t = {t}");
    }
}
