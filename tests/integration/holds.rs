//! Holds: a walker that stops and turns while it stands still. `--holds pin` keeps the stop at
//! its times and the turn with it; `keep` keeps its duration; `drop` passes it without stopping.

use std::path::{Path, PathBuf};

use arcbake::{Asset, ChannelInfo, Interpolation, Keys, Track, ValueKind};
use glam::{DQuat, DVec3, Vec3};
use serde_json::{Value, json};

use crate::builder::Builder;
use crate::util::{out_dir, run, run_ok, scratch};

/// Walker key times and positions: 3 units along x at uneven speeds, a stop from 1.5 to 2.5 s
/// (three equal keys), then 5 units along y at uneven speeds.
const TIMES: [f32; 7] = [0.0, 0.5, 1.5, 2.0, 2.5, 3.0, 4.0];
const POSITIONS: [[f32; 3]; 7] = [
    [0.0, 0.0, 0.0],
    [1.5, 0.0, 0.0],
    [3.0, 0.0, 0.0],
    [3.0, 0.0, 0.0],
    [3.0, 0.0, 0.0],
    [3.0, 0.5, 0.0],
    [3.0, 5.0, 0.0],
];
const HOLD: (f64, f64) = (1.5, 2.5);
const STOP: [f64; 3] = [3.0, 0.0, 0.0];

/// The facing's angle about y at source time `t`: still while walking, a quarter turn during
/// the stop.
fn facing(t: f64) -> f64 {
    std::f64::consts::FRAC_PI_2 * ((t - HOLD.0) / (HOLD.1 - HOLD.0)).clamp(0.0, 1.0)
}

fn walker(test: &str) -> PathBuf {
    let mut b = Builder::new("arcbake holds tests");
    let mat = b.material("grey", [0.5, 0.5, 0.5, 1.0]);
    let mesh = b.box_mesh("Body", [0.2, 0.5, 0.2], mat);
    let n = b.node(json!({ "name": "Walker", "mesh": mesh }));
    b.scene(&[n]);
    let t = b.times(&TIMES);
    let p = b.vec3s(&POSITIONS);
    let quarters: Vec<f32> = (0..=16).map(|i| i as f32 * 0.25).collect();
    let tq = b.times(&quarters);
    let q: Vec<[f32; 4]> = quarters
        .iter()
        .map(|&t| {
            let q = DQuat::from_axis_angle(DVec3::Y, facing(f64::from(t)));
            [q.x as f32, q.y as f32, q.z as f32, q.w as f32]
        })
        .collect();
    let q = b.quats(&q);
    b.push(
        "animations",
        json!({ "name": "Walk",
            "samplers": [Builder::sampler(t, p, "LINEAR"), Builder::sampler(tq, q, "LINEAR")],
            "channels": [
                { "sampler": 0, "target": { "node": n, "path": "translation" } },
                { "sampler": 1, "target": { "node": n, "path": "rotation" } },
            ] }),
    );
    let dir = scratch(test);
    b.write_gltf(&dir, "walker");
    dir.join("walker.gltf")
}

/// The walker baked with `args` into its own output folder (validated with the rest).
fn bake(test: &str, stem: &str, args: &[&str]) -> PathBuf {
    let input = walker(test);
    let out = out_dir(&format!("{test}_{stem}")).join(format!("{stem}.gltf"));
    let mut all = vec![
        "bake".to_string(),
        input.display().to_string(),
        "-o".into(),
        out.display().to_string(),
        "-q".into(),
    ];
    all.extend(args.iter().map(|a| a.to_string()));
    run_ok(&all);
    out
}

fn channel(asset: &Asset, target: &str) -> ChannelInfo {
    asset
        .channels()
        .unwrap()
        .into_iter()
        .find(|c| c.target.name() == target)
        .unwrap()
}

fn translation(path: &Path) -> Track {
    let asset = arcbake::load(path).unwrap();
    asset.track(&channel(&asset, "translation")).unwrap()
}

/// The baked rotation's angle about y at `t`.
fn turned(path: &Path, t: f64) -> f64 {
    let asset = arcbake::load(path).unwrap();
    let data = asset.channel_data(&channel(&asset, "rotation")).unwrap();
    assert_eq!(data.interpolation, Interpolation::Linear);
    let keys = Keys {
        interpolation: data.interpolation,
        width: 4,
        times: data.times,
        outputs: data.values,
    };
    let v = keys.sample(t, ValueKind::Rotation);
    let q = DQuat::from_xyzw(v[0], v[1], v[2], v[3]).normalize();
    let (axis, angle) = q.to_axis_angle();
    if axis.y < 0.0 { -angle } else { angle }
}

fn at(track: &Track, t: f64) -> DVec3 {
    track.sample(t as f32).as_dvec3()
}

/// Speeds over 400 steps of `[a, b]` (finite differences between samples, so between keys as
/// well as at them).
fn speeds(track: &Track, a: f64, b: f64) -> Vec<f64> {
    let h = (b - a) / 400.0;
    (0..400)
        .map(|i| {
            let t = a + h * f64::from(i);
            (at(track, t + h) - at(track, t)).length() / h
        })
        .collect()
}

fn assert_constant(track: &Track, a: f64, b: f64, speed: f64) {
    for (i, v) in speeds(track, a, b).into_iter().enumerate() {
        assert!(
            (v - speed).abs() < 1e-3 * speed,
            "speed {v} at step {i} of [{a}, {b}], expected {speed}"
        );
    }
}

/// The position stays at the stop over `[a, b]`, and the facing turns as the source did `shift`
/// seconds later.
fn assert_stop(out: &Path, track: &Track, (a, b): (f64, f64), shift: f64) {
    for i in 0..=200 {
        let t = a + (b - a) * f64::from(i) / 200.0;
        let p = at(track, t);
        assert!(
            (p - DVec3::from(STOP)).length() < 1e-6,
            "at {t} the walker is at {p}, not at the stop"
        );
        let (got, want) = (turned(out, t), facing(t + shift));
        assert!(
            (got - want).abs() < 1e-3,
            "at {t} the facing is {got} rad, the source's {want}"
        );
    }
}

fn has_time(track: &Track, t: f64) -> bool {
    track.times().contains(&(t as f32))
}

fn record(out: &Path) -> Value {
    let doc: Value = serde_json::from_slice(&std::fs::read(out).unwrap()).unwrap();
    doc["animations"][0]["samplers"][0]["extras"]["arcbake"].clone()
}

fn check_passes(out: &Path) {
    let r = run(["check", out.to_str().unwrap()]);
    assert_eq!(r.code, 0, "{}{}", r.stdout, r.stderr);
}

#[test]
fn pinned_hold_keeps_its_times_and_the_turn() {
    let out = bake("holds_pin", "pin", &[]);
    let track = translation(&out);
    assert!(has_time(&track, HOLD.0) && has_time(&track, HOLD.1));
    assert_stop(&out, &track, HOLD, 0.0);
    // 3 units in the 1.5 s before the stop, 5 in the 1.5 s after: each at its own speed.
    assert_constant(&track, 0.0, 1.5, 2.0);
    assert_constant(&track, 2.5, 4.0, 5.0 / 1.5);
    assert!((at(&track, 0.75) - DVec3::new(1.5, 0.0, 0.0)).length() < 1e-4);
    // The turn before and after the stop: none.
    assert!(turned(&out, 1.0).abs() < 1e-3 && (turned(&out, 3.5) - facing(4.0)).abs() < 1e-3);
    assert_eq!(record(&out)["holds"], "pin");
    check_passes(&out);
}

#[test]
fn pinned_ease_stops_at_both_sides_of_the_hold() {
    let out = bake("holds_pin_eased", "eased", &["--speed", "ease-in-out"]);
    let track = translation(&out);
    assert_stop(&out, &track, HOLD, 0.0);
    let slow = |a: f64, b: f64| speeds(&track, a, b).into_iter().fold(0.0, f64::max);
    // Near each end of each stretch the walker nearly stands still; in its middle it is faster
    // than its mean speed.
    for (a, b, mean) in [
        (0.0, 0.02, 2.0),
        (1.48, 1.5, 2.0),
        (2.5, 2.52, 5.0 / 1.5),
        (3.98, 4.0, 5.0 / 1.5),
    ] {
        let v = slow(a, b);
        assert!(v < 0.12 * mean, "speed {v} over [{a}, {b}] (mean {mean})");
    }
    let mid = speeds(&track, 0.7, 0.8)[0];
    assert!(mid > 2.5, "speed {mid} in the middle of the first stretch");
    check_passes(&out);
}

#[test]
fn pinned_hold_scales_with_a_new_duration() {
    let out = bake("holds_pin_duration", "doubled", &["--duration", "8"]);
    let track = translation(&out);
    assert!(has_time(&track, 3.0) && has_time(&track, 5.0) && has_time(&track, 8.0));
    assert_constant(&track, 0.0, 3.0, 1.0);
    assert_constant(&track, 5.0, 8.0, 5.0 / 3.0);
    for t in [3.0, 4.0, 5.0] {
        assert!((at(&track, t) - DVec3::from(STOP)).length() < 1e-6);
    }
    // The turn is stretched with the stop.
    assert!((turned(&out, 4.0) - facing(2.0)).abs() < 1e-3);
}

#[test]
fn kept_hold_keeps_its_duration_and_shifts() {
    let out = bake("holds_keep", "keep", &["--holds", "keep"]);
    let track = translation(&out);
    // 8 units over the 3 s that are not the stop: 8/3 units/s, so the stop starts at 1.125 s
    // and lasts its 1 s.
    let v = 8.0 / 3.0;
    let hold = (3.0 / v, 3.0 / v + 1.0);
    assert!(has_time(&track, hold.0) && has_time(&track, hold.1));
    assert_stop(&out, &track, hold, HOLD.0 - hold.0);
    assert_constant(&track, 0.0, hold.0, v);
    assert_constant(&track, hold.1, 4.0, v);
    assert_eq!(record(&out)["holds"], "keep");
    check_passes(&out);
}

#[test]
fn dropped_hold_is_passed_without_stopping() {
    let out = bake("holds_drop", "drop", &["--holds", "drop"]);
    let track = translation(&out);
    // 8 units in 4 s at one speed: the stop is passed at 1.5 s without stopping.
    assert_constant(&track, 0.0, 1.45, 2.0);
    assert_constant(&track, 1.55, 4.0, 2.0);
    assert!((at(&track, 1.5) - DVec3::from(STOP)).length() < 1e-4);
    assert!(!has_time(&track, 2.5) || (at(&track, 2.5) - DVec3::from(STOP)).length() > 0.5);
    assert_eq!(record(&out)["holds"], "drop");
    check_passes(&out);
}

#[test]
fn kept_holds_longer_than_the_duration_are_refused() {
    let input = walker("holds_keep_short");
    let out = input.with_file_name("out.gltf");
    let r = run([
        "bake",
        input.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "--holds",
        "keep",
        "--duration",
        "0.5",
    ]);
    assert_ne!(r.code, 0, "{}", r.stderr);
    assert!(r.stderr.contains("--holds keep"), "{}", r.stderr);
    assert!(!out.exists());
}

#[test]
fn an_unknown_holds_mode_is_a_usage_error() {
    let input = walker("holds_usage");
    let out = input.with_file_name("out.gltf");
    let r = run([
        "bake",
        input.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "--holds",
        "stay",
    ]);
    assert_eq!(r.code, 2, "{}", r.stderr);
    assert!(r.stderr.contains("holds"), "{}", r.stderr);
}

#[test]
fn the_library_pins_holds_by_default() {
    let track = Track::linear(
        TIMES.to_vec(),
        POSITIONS.iter().map(|&p| Vec3::from(p)).collect(),
    )
    .unwrap();
    let baked = arcbake::reparameterize(&track, &arcbake::ReparamOptions::default()).unwrap();
    let w = &baked.warp;
    assert_eq!(w.holds(), vec![HOLD]);
    assert!(w.hold_frames().is_empty());
    for t in [1.5, 1.75, 2.0, 2.5] {
        assert!((w.eval(t) - t).abs() < 1e-9 && (w.inverse(t) - t).abs() < 1e-9);
    }
    assert!((baked.length - 8.0).abs() < 1e-9);
}

/// `inspect` shows where a path stands still, so a user knows what `--holds` will act on.
#[test]
fn inspect_lists_the_holds_of_a_path() {
    let input = walker("holds_inspect");
    let r = crate::util::run_ok(["inspect", input.to_str().unwrap()]);
    assert!(
        r.stdout.contains("holds (kept in place by --holds pin"),
        "{}",
        r.stdout
    );
    assert!(r.stdout.contains("1.500–2.500 s"), "{}", r.stdout);
    let r = crate::util::run_ok(["inspect", input.to_str().unwrap(), "--json"]);
    let v: serde_json::Value = serde_json::from_str(&r.stdout).unwrap();
    let translation = v["paths"]
        .as_array()
        .unwrap()
        .iter()
        .find(|p| {
            p["interpolation"] == "LINEAR" && p["holds"].as_array().is_some_and(|h| !h.is_empty())
        })
        .unwrap_or_else(|| panic!("a path with holds: {v}"));
    assert_eq!(translation["holds"], serde_json::json!([[1.5, 2.5]]));
    assert_eq!(translation["skin_joint"], false);
}
