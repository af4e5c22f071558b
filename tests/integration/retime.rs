//! Coherent retiming: what moves with a baked node keeps moving with it. A rover whose facing
//! and wheel turn by the distance it travelled must still turn by distance once its translation
//! is baked to constant speed (or eased, or stretched); a skinned rig's bob follows its root
//! motion; `--retime node` and `none` leave what they say alone.

use std::path::{Path, PathBuf};

use arcbake::{
    Asset, ChannelInfo, Interpolation, Keys, ReparamOptions, SpeedCurve, Target, TimeWarp, Timing,
    ValueKind, reparameterize,
};
use glam::{DQuat, DVec3};
use serde_json::{Value, json};

use crate::builder::Builder;
use crate::util::{out_dir, run, run_ok, scratch};

/// Rover key times and positions along x: 1, 2, then 1 unit per second (6 units in 4 s).
const ROVER_TIMES: [f32; 4] = [0.0, 1.0, 3.0, 4.0];
const ROVER_X: [f32; 4] = [0.0, 1.0, 5.0, 6.0];
/// Facing turns 0.2 rad per unit travelled; the wheel (radius 0.5) 2 rad per unit.
const FACING_PER_UNIT: f64 = 0.2;
const WHEEL_PER_UNIT: f64 = 2.0;

/// The source's x at time `t` (LINEAR between the rover's keys).
fn rover_x(t: f64) -> f64 {
    let t = t.clamp(0.0, 4.0);
    let k = ROVER_TIMES
        .windows(2)
        .position(|w| t <= f64::from(w[1]))
        .unwrap_or(2);
    let (t0, t1) = (f64::from(ROVER_TIMES[k]), f64::from(ROVER_TIMES[k + 1]));
    let (x0, x1) = (f64::from(ROVER_X[k]), f64::from(ROVER_X[k + 1]));
    x0 + (t - t0) / (t1 - t0) * (x1 - x0)
}

/// Key times every quarter second over the rover's motion (every rover key among them).
fn quarter_times() -> Vec<f32> {
    (0..=16).map(|i| i as f32 * 0.25).collect()
}

fn quat(axis: DVec3, angle: f64) -> [f32; 4] {
    let q = DQuat::from_axis_angle(axis, angle);
    [q.x as f32, q.y as f32, q.z as f32, q.w as f32]
}

/// A rover (root, translation by uneven speed, a facing rotation by distance and a two-target
/// morph weights channel) with a wheel (child, rotation by distance, a STEP scale and a
/// CUBICSPLINE translation bob), all in one animation "Drive".
fn rover() -> Builder {
    let mut b = Builder::new("arcbake retime tests");
    let mat = b.material("grey", [0.5, 0.5, 0.5, 1.0]);
    let body = b.box_mesh("Body", [0.5, 0.25, 0.3], mat);
    // Two morph targets on the body, so that the weights channel has something to move.
    let positions = b.doc["meshes"][body]["primitives"][0]["attributes"]["POSITION"]
        .as_u64()
        .unwrap() as usize;
    let count = b.doc["accessors"][positions]["count"].as_u64().unwrap() as usize;
    let mut targets = Vec::new();
    for axis in 0..2 {
        let d: Vec<f32> = (0..count * 3)
            .map(|i| if i % 3 == axis { 0.1 } else { 0.0 })
            .collect();
        let acc = b.floats(&d, "VEC3", true, Some(34962));
        targets.push(json!({ "POSITION": acc }));
    }
    b.doc["meshes"][body]["primitives"][0]["targets"] = json!(targets);
    b.doc["meshes"][body]["weights"] = json!([0.0, 0.0]);
    let wheel_mesh = b.box_mesh("WheelMesh", [0.1, 0.5, 0.5], mat);
    let wheel = b.node(json!({ "name": "Wheel", "mesh": wheel_mesh, "translation": [0.5, 0, 0] }));
    let root = b.node(json!({ "name": "Rover", "mesh": body, "children": [wheel] }));
    b.scene(&[root]);

    let t_rover = b.times(&ROVER_TIMES);
    let x: Vec<[f32; 3]> = ROVER_X.iter().map(|&x| [x, 0.0, 0.0]).collect();
    let translation = b.vec3s(&x);
    let quarters = quarter_times();
    let t_quarters = b.times(&quarters);
    let facing: Vec<[f32; 4]> = quarters
        .iter()
        .map(|&t| quat(DVec3::Y, FACING_PER_UNIT * rover_x(f64::from(t))))
        .collect();
    let facing = b.quats(&facing);
    let spin: Vec<[f32; 4]> = quarters
        .iter()
        .map(|&t| quat(DVec3::X, WHEEL_PER_UNIT * rover_x(f64::from(t))))
        .collect();
    let spin = b.quats(&spin);
    // Weights: the first target grows over the first half, the second over the rest.
    let weights: Vec<f32> = ROVER_TIMES
        .iter()
        .flat_map(|&t| [(t / 2.0).min(1.0), ((t - 2.0) / 2.0).max(0.0)])
        .collect();
    let weights = b.floats(&weights, "SCALAR", false, None);
    // STEP scale of the wheel: a new size at each rover key.
    let scale: Vec<[f32; 3]> = (0..4).map(|i| [1.0 + 0.1 * i as f32; 3]).collect();
    let scale = b.vec3s(&scale);
    // CUBICSPLINE bob of the wheel: up and down once per second.
    let bob_times: Vec<f32> = (0..=8).map(|i| i as f32 * 0.5).collect();
    let bob = crate::builder::cubic_outputs(&bob_times, |t| {
        [0.5, 0.05 * (std::f32::consts::TAU * t).cos(), 0.0]
    });
    let t_bob = b.times(&bob_times);
    let bob = b.vec3s(&bob);
    b.push(
        "animations",
        json!({
            "name": "Drive",
            "samplers": [
                Builder::sampler(t_rover, translation, "LINEAR"),
                Builder::sampler(t_quarters, facing, "LINEAR"),
                Builder::sampler(t_quarters, spin, "LINEAR"),
                Builder::sampler(t_rover, weights, "LINEAR"),
                Builder::sampler(t_rover, scale, "STEP"),
                Builder::sampler(t_bob, bob, "CUBICSPLINE"),
            ],
            "channels": [
                { "sampler": 0, "target": { "node": root, "path": "translation" } },
                { "sampler": 1, "target": { "node": root, "path": "rotation" } },
                { "sampler": 2, "target": { "node": wheel, "path": "rotation" } },
                { "sampler": 3, "target": { "node": root, "path": "weights" } },
                { "sampler": 4, "target": { "node": wheel, "path": "scale" } },
                { "sampler": 5, "target": { "node": wheel, "path": "translation" } },
            ]
        }),
    );
    b
}

fn write_rover(test: &str) -> PathBuf {
    let dir = scratch(test);
    rover().write_gltf(&dir, "rover");
    dir.join("rover.gltf")
}

fn load(path: &Path) -> Asset {
    arcbake::load(path).expect("loads")
}

fn channel(asset: &Asset, node: &str, target: &str) -> ChannelInfo {
    asset
        .channels()
        .unwrap()
        .into_iter()
        .find(|c| c.node_name.as_deref() == Some(node) && c.target.name() == target)
        .unwrap_or_else(|| panic!("no {target} channel on {node}"))
}

/// A channel's keys as the library re-times them.
fn keys(asset: &Asset, ch: &ChannelInfo) -> Keys {
    let data = asset.channel_data(ch).unwrap();
    let per = if data.interpolation == Interpolation::CubicSpline {
        3
    } else {
        1
    };
    Keys {
        interpolation: data.interpolation,
        width: data.values.len() / (data.times.len() * per),
        times: data.times,
        outputs: data.values,
    }
}

fn kind(ch: &ChannelInfo) -> ValueKind {
    if ch.target == Target::Rotation {
        ValueKind::Rotation
    } else {
        ValueKind::Vector
    }
}

/// The angle between two quaternions (either sign), radians.
fn angle(a: &[f64], b: &[f64]) -> f64 {
    let q = |v: &[f64]| DQuat::from_xyzw(v[0], v[1], v[2], v[3]).normalize();
    let d = q(a).dot(q(b)).abs().min(1.0);
    2.0 * (1.0 - d * d).max(0.0).sqrt().atan2(d)
}

/// The warp the bake of the rover's translation defines under `speed` and `timing`.
fn rover_warp(speed: SpeedCurve, timing: Timing) -> TimeWarp {
    let track = arcbake::Track::linear(
        ROVER_TIMES.to_vec(),
        ROVER_X
            .iter()
            .map(|&x| glam::Vec3::new(x, 0.0, 0.0))
            .collect(),
    )
    .unwrap();
    let options = ReparamOptions {
        speed,
        timing,
        ..ReparamOptions::default()
    };
    reparameterize(&track, &options).unwrap().warp
}

/// The largest deviation of the baked channel from `source(w(t))`, on 4000 points over
/// `[a, b]` (between keys as well as at them): radians for rotations, a fraction of the range
/// for the rest. STEP channels are measured away from their jumps.
fn deviation(baked: &Keys, source: &Keys, w: &TimeWarp, kind: ValueKind, a: f64, b: f64) -> f64 {
    let range = (0..source.width)
        .map(|c| {
            let per = if source.interpolation == Interpolation::CubicSpline {
                3
            } else {
                1
            };
            let vals: Vec<f64> = (0..source.len())
                .map(|k| {
                    let at = k * per * source.width + usize::from(per == 3) * source.width + c;
                    f64::from(source.outputs[at])
                })
                .collect();
            vals.iter().cloned().fold(f64::NEG_INFINITY, f64::max)
                - vals.iter().cloned().fold(f64::INFINITY, f64::min)
        })
        .fold(0.0, f64::max)
        .max(1e-12);
    (0..=4000)
        .map(|i| {
            let t = a + (b - a) * f64::from(i) / 4000.0;
            if baked.interpolation == Interpolation::Step
                && baked.times.iter().any(|&k| (f64::from(k) - t).abs() < 1e-4)
            {
                return 0.0;
            }
            let (x, y) = (baked.sample(t, kind), source.sample(w.eval(t), kind));
            match kind {
                ValueKind::Rotation => angle(&x, &y),
                ValueKind::Vector => {
                    x.iter()
                        .zip(&y)
                        .map(|(p, q)| (p - q).abs())
                        .fold(0.0, f64::max)
                        / range
                }
            }
        })
        .fold(0.0, f64::max)
}

/// The rover baked with `args` into `out/<stem>.gltf`.
fn bake_rover(test: &str, stem: &str, args: &[&str]) -> (PathBuf, PathBuf, Value) {
    let input = write_rover(test);
    // A folder per bake, so that every output stays for the validator.
    let out = out_dir(&format!("{test}_{stem}")).join(format!("{stem}.gltf"));
    let report = out.with_extension("json");
    let mut all = vec![
        "bake".to_string(),
        input.display().to_string(),
        "-o".into(),
        out.display().to_string(),
        "--report".into(),
        report.display().to_string(),
    ];
    all.extend(args.iter().map(|a| a.to_string()));
    run_ok(&all);
    let report: Value = serde_json::from_slice(&std::fs::read(&report).unwrap()).unwrap();
    (input, out, report)
}

fn report_line<'a>(report: &'a Value, node: &str, target: &str) -> &'a Value {
    report["files"][0]["channels"]
        .as_array()
        .expect("channels in the report")
        .iter()
        .find(|c| c["node_name"] == node && c["target"] == target)
        .unwrap_or_else(|| panic!("no report line for {node} {target}: {report}"))
}

#[test]
fn a_rover_turns_and_spins_by_distance_after_every_bake() {
    for (stem, args, speed, timing) in [
        ("constant", vec![], SpeedCurve::Constant, Timing::Keep),
        (
            "eased",
            vec!["--speed", "ease-in-out"],
            SpeedCurve::EaseInOut,
            Timing::Keep,
        ),
        (
            "stretched",
            vec!["--duration", "8"],
            SpeedCurve::Constant,
            Timing::Duration(8.0),
        ),
    ] {
        let (input, out, report) = bake_rover("retime_rover", stem, &args);
        let (src, baked) = (load(&input), load(&out));
        let w = rover_warp(speed.clone(), timing);
        let end = w.span().1;
        let position = keys(&baked, &channel(&baked, "Rover", "translation"));
        for (node, target) in [
            ("Rover", "rotation"),
            ("Wheel", "rotation"),
            ("Rover", "weights"),
            ("Wheel", "scale"),
            ("Wheel", "translation"),
        ] {
            let (s, o) = (channel(&src, node, target), channel(&baked, node, target));
            let (sk, ok) = (keys(&src, &s), keys(&baked, &o));
            assert_eq!(ok.interpolation, sk.interpolation, "{stem} {node} {target}");
            assert!(ok.times.windows(2).all(|p| p[0] < p[1]));
            // Everything ends with the translation.
            assert!(
                (f64::from(*ok.times.last().unwrap()) - end).abs() < 1e-4,
                "{stem} {node} {target} ends at {:?}, the translation at {end}",
                ok.times.last()
            );
            let d = deviation(&ok, &sk, &w, kind(&s), -0.5, end + 0.5);
            let limit = if kind(&s) == ValueKind::Rotation {
                1e-3
            } else {
                1e-4
            };
            assert!(d < limit, "{stem} {node} {target}: deviation {d}");
            let line = report_line(&report, node, target);
            assert_eq!(line["status"], "retimed", "{line}");
            assert_eq!(line["retimed_by"]["node_name"], "Rover");
            assert!(line["max_deviation"].as_f64().unwrap() < limit);
        }
        // What a viewer sees: the facing and the wheel turn by the distance travelled, as the
        // baked translation says it is travelled (its own chords: within 1e-3 of the length).
        let facing = keys(&baked, &channel(&baked, "Rover", "rotation"));
        let wheel = keys(&baked, &channel(&baked, "Wheel", "rotation"));
        let mut worst: f64 = 0.0;
        for i in 0..=2000 {
            let t = end * f64::from(i) / 2000.0;
            let x = position.sample(t, ValueKind::Vector)[0];
            let f = facing.sample(t, ValueKind::Rotation);
            let s = wheel.sample(t, ValueKind::Rotation);
            let qf = quat(DVec3::Y, FACING_PER_UNIT * x).map(f64::from);
            let qs = quat(DVec3::X, WHEEL_PER_UNIT * x).map(f64::from);
            worst = worst
                .max(angle(&f, &qf))
                .max(angle(&s, &qs) / WHEEL_PER_UNIT);
        }
        assert!(worst < 2e-3, "{stem}: turns off the distance by {worst}");
        let root = report_line(&report, "Rover", "translation");
        assert_eq!(root["status"], "baked");
        assert_eq!(root["retimed"], json!([1, 2, 3, 4, 5]));
    }
}

#[test]
fn without_retiming_the_wheel_keeps_the_old_timing_and_slips() {
    // The same check fails on the file as arcbake baked it before retiming existed (`none`):
    // the facing follows the old timing while the rover moves at the new one.
    let (input, out, report) = bake_rover("retime_none", "none", &["--retime", "none"]);
    let (src, baked) = (load(&input), load(&out));
    for (node, target) in [
        ("Rover", "rotation"),
        ("Wheel", "rotation"),
        ("Rover", "weights"),
        ("Wheel", "scale"),
    ] {
        let (s, o) = (channel(&src, node, target), channel(&baked, node, target));
        assert_eq!(
            src.channel_data(&s).unwrap(),
            baked.channel_data(&o).unwrap(),
            "{node} {target} is left as it was"
        );
        assert_eq!(report_line(&report, node, target)["status"], "skipped");
    }
    // With `none` the wheel's bob is baked as a path of its own, as before retiming existed.
    assert_eq!(
        report_line(&report, "Wheel", "translation")["status"],
        "baked"
    );
    let position = keys(&baked, &channel(&baked, "Rover", "translation"));
    let facing = keys(&baked, &channel(&baked, "Rover", "rotation"));
    let slip = (0..=400)
        .map(|i| {
            let t = 4.0 * f64::from(i) / 400.0;
            let x = position.sample(t, ValueKind::Vector)[0];
            let qf = quat(DVec3::Y, FACING_PER_UNIT * x).map(f64::from);
            angle(&facing.sample(t, ValueKind::Rotation), &qf)
        })
        .fold(0.0, f64::max);
    assert!(slip > 0.05, "the old timing slips by {slip} rad");
}

#[test]
fn retime_node_moves_the_node_and_leaves_its_children() {
    let (input, out, report) = bake_rover(
        "retime_node",
        "node",
        &["--retime", "node", "--node", "Rover"],
    );
    let (src, baked) = (load(&input), load(&out));
    let w = rover_warp(SpeedCurve::Constant, Timing::Keep);
    for target in ["rotation", "weights"] {
        let (s, o) = (
            channel(&src, "Rover", target),
            channel(&baked, "Rover", target),
        );
        let d = deviation(&keys(&baked, &o), &keys(&src, &s), &w, kind(&s), 0.0, 4.0);
        assert!(d < 1e-4, "Rover {target}: {d}");
        assert_eq!(report_line(&report, "Rover", target)["status"], "retimed");
    }
    for target in ["rotation", "scale"] {
        let (s, o) = (
            channel(&src, "Wheel", target),
            channel(&baked, "Wheel", target),
        );
        assert_eq!(
            src.channel_data(&s).unwrap(),
            baked.channel_data(&o).unwrap()
        );
        assert_eq!(report_line(&report, "Wheel", target)["status"], "skipped");
    }
    assert_eq!(
        report_line(&report, "Wheel", "translation")["status"],
        "skipped"
    );
    // Without the filter the wheel's own bob is a path of its own under `node`, and the
    // wheel's rotation and scale follow that bake instead.
    let (_, _, report) = bake_rover("retime_node_all", "node", &["--retime", "node"]);
    assert_eq!(
        report_line(&report, "Wheel", "translation")["status"],
        "baked"
    );
    let spin = report_line(&report, "Wheel", "rotation");
    assert_eq!(spin["status"], "retimed");
    assert_eq!(spin["retimed_by"]["node_name"], "Wheel");
    // The bob reverses at its keys, where its speed is zero and the warp stands vertical: there
    // one f32 step of time (1e-7 s) is a step of source time the spin turns 2e-3 rad in. The
    // report measures it; everywhere else the spin is within 1e-3 rad.
    let d = spin["max_deviation"].as_f64().unwrap();
    assert!(d < 5e-3, "{d}");
}

/// A rig: a plain parent "Armature" with root motion (uneven speed along x), its child "Hips",
/// a skin joint, bobbing up and down and swaying (translation and rotation), and "Leg", a
/// joint under it, swinging. One skin over Hips and Leg.
fn rig() -> Builder {
    let mut b = Builder::new("arcbake retime tests");
    let leg = b.node(json!({ "name": "Leg", "translation": [0, -0.5, 0] }));
    let hips = b.node(json!({ "name": "Hips", "translation": [0, 1, 0], "children": [leg] }));
    let root = b.node(json!({ "name": "Armature", "children": [hips] }));
    b.scene(&[root]);
    let ibm: Vec<f32> = [[0.0, -1.0, 0.0], [0.0, -0.5, 0.0]]
        .iter()
        .flat_map(|t| {
            let mut m = [0.0f32; 16];
            m[0] = 1.0;
            m[5] = 1.0;
            m[10] = 1.0;
            m[15] = 1.0;
            m[12] = t[0];
            m[13] = t[1];
            m[14] = t[2];
            m
        })
        .collect();
    let ibm = b.floats(&ibm, "MAT4", false, None);
    b.push(
        "skins",
        json!({ "joints": [hips, leg], "skeleton": hips, "inverseBindMatrices": ibm }),
    );
    let times: Vec<f32> = (0..=16).map(|i| i as f32 * 0.25).collect();
    let t = b.times(&times);
    let root_motion: Vec<[f32; 3]> = times
        .iter()
        .map(|&t| [rover_x(f64::from(t)) as f32, 0.0, 0.0])
        .collect();
    let root_motion = b.vec3s(&root_motion);
    let bob: Vec<[f32; 3]> = times
        .iter()
        .map(|&t| [0.0, 1.0 + 0.05 * (std::f32::consts::TAU * t).cos(), 0.0])
        .collect();
    let bob = b.vec3s(&bob);
    let sway: Vec<[f32; 4]> = times
        .iter()
        .map(|&t| quat(DVec3::Y, 0.2 * f64::from(std::f32::consts::TAU * t).sin()))
        .collect();
    let sway = b.quats(&sway);
    let swing: Vec<[f32; 4]> = times
        .iter()
        .map(|&t| quat(DVec3::X, 0.6 * f64::from(std::f32::consts::TAU * t).sin()))
        .collect();
    let swing = b.quats(&swing);
    b.push(
        "animations",
        json!({
            "name": "Walk",
            "samplers": [
                Builder::sampler(t, root_motion, "LINEAR"),
                Builder::sampler(t, bob, "LINEAR"),
                Builder::sampler(t, sway, "LINEAR"),
                Builder::sampler(t, swing, "LINEAR"),
            ],
            "channels": [
                { "sampler": 0, "target": { "node": root, "path": "translation" } },
                { "sampler": 1, "target": { "node": hips, "path": "translation" } },
                { "sampler": 2, "target": { "node": hips, "path": "rotation" } },
                { "sampler": 3, "target": { "node": leg, "path": "rotation" } },
            ]
        }),
    );
    b
}

fn bake_rig(test: &str, args: &[&str]) -> (PathBuf, PathBuf, Value, i32, String) {
    let dir = scratch(test);
    rig().write_gltf(&dir, "rig");
    let input = dir.join("rig.gltf");
    let out = out_dir(test).join("rig.gltf");
    let report = out.with_extension("json");
    let mut all = vec![
        "bake".to_string(),
        input.display().to_string(),
        "-o".into(),
        out.display().to_string(),
        "--report".into(),
        report.display().to_string(),
    ];
    all.extend(args.iter().map(|a| a.to_string()));
    let r = run(&all);
    let report = std::fs::read(&report)
        .ok()
        .and_then(|b| serde_json::from_slice(&b).ok())
        .unwrap_or(Value::Null);
    (input, out, report, r.code, r.stderr)
}

#[test]
fn a_skinned_rig_bobs_with_its_root_motion_and_the_joint_is_not_reparameterized() {
    let (input, out, report, code, stderr) = bake_rig("retime_rig", &[]);
    assert_eq!(code, 0, "{stderr}");
    let (src, baked) = (load(&input), load(&out));
    let w = rover_warp(SpeedCurve::Constant, Timing::Keep);
    assert_eq!(
        report_line(&report, "Armature", "translation")["status"],
        "baked"
    );
    for (node, target) in [
        ("Hips", "translation"),
        ("Hips", "rotation"),
        ("Leg", "rotation"),
    ] {
        let (s, o) = (channel(&src, node, target), channel(&baked, node, target));
        let d = deviation(&keys(&baked, &o), &keys(&src, &s), &w, kind(&s), 0.0, 4.0);
        assert!(d < 1e-4, "{node} {target}: {d}");
        let line = report_line(&report, node, target);
        assert_eq!(line["status"], "retimed", "{line}");
        assert_eq!(line["retimed_by"]["node_name"], "Armature");
    }
    // The bob is still a bob: it keeps its height range and its 17 keys (the warp of a
    // constant-speed bake of a LINEAR path is linear between the root's keys, all among them).
    let bob = keys(&baked, &channel(&baked, "Hips", "translation"));
    assert_eq!(bob.len(), 17);
}

#[test]
fn retime_none_leaves_the_joint_sampler_byte_identical() {
    let (input, out, report, code, stderr) = bake_rig("retime_rig_none", &["--retime", "none"]);
    assert_eq!(code, 0, "{stderr}");
    let (src, baked) = (load(&input), load(&out));
    for (node, target) in [
        ("Hips", "translation"),
        ("Hips", "rotation"),
        ("Leg", "rotation"),
    ] {
        let (s, o) = (channel(&src, node, target), channel(&baked, node, target));
        assert_eq!(s.input, o.input);
        assert_eq!(s.output, o.output);
        assert_eq!(
            src.channel_data(&s).unwrap(),
            baked.channel_data(&o).unwrap()
        );
    }
    let hips = report_line(&report, "Hips", "translation");
    assert_eq!(hips["status"], "skipped");
    assert_eq!(hips["reason"], "skin-joint");
    assert!(hips["message"].as_str().unwrap().contains("--node"));
}

#[test]
fn node_names_a_joint_to_bake_it_as_a_driver() {
    let (_, _, report, code, stderr) = bake_rig("retime_rig_hips", &["--node", "Hips"]);
    assert_eq!(code, 0, "{stderr}");
    assert_eq!(
        report_line(&report, "Hips", "translation")["status"],
        "baked"
    );
    assert_eq!(
        report_line(&report, "Hips", "rotation")["status"],
        "retimed"
    );
    let leg = report_line(&report, "Leg", "rotation");
    assert_eq!(leg["status"], "retimed");
    assert_eq!(leg["retimed_by"]["node_name"], "Hips");
}

#[test]
fn a_sampler_shared_by_two_drivers_is_refused_naming_both() {
    // Two rovers side by side whose facing rotations share one sampler: re-timing it by either
    // warp would break the other.
    let mut b = rover();
    let other = b.node(json!({ "name": "Rover2", "translation": [0, 0, 3] }));
    b.doc["scenes"][0]["nodes"]
        .as_array_mut()
        .unwrap()
        .push(json!(other));
    let x2: Vec<f32> = [
        0.0f32, 0.0, 3.0, 2.0, 0.0, 3.0, 6.0, 0.0, 3.0, 7.0, 0.0, 3.0,
    ]
    .to_vec();
    let t = b.doc["animations"][0]["samplers"][0]["input"].clone();
    let out = b.floats(&x2, "VEC3", false, None);
    let anim = &mut b.doc["animations"][0];
    anim["samplers"]
        .as_array_mut()
        .unwrap()
        .push(json!({ "input": t, "output": out }));
    let s = anim["samplers"].as_array().unwrap().len() - 1;
    let channels = anim["channels"].as_array_mut().unwrap();
    channels.push(json!({ "sampler": s, "target": { "node": other, "path": "translation" } }));
    channels.push(json!({ "sampler": 1, "target": { "node": other, "path": "rotation" } }));
    let dir = scratch("retime_shared");
    b.write_gltf(&dir, "two");
    let out = out_dir("retime_shared_out").join("two.gltf");
    let r = run([
        "bake",
        dir.join("two.gltf").to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
    ]);
    assert_eq!(r.code, 1, "{}", r.stderr);
    assert!(
        r.stderr.contains("\"Rover\"") && r.stderr.contains("\"Rover2\""),
        "{}",
        r.stderr
    );
    assert!(r.stderr.contains("sampler 1"), "{}", r.stderr);
    assert!(!out.exists(), "no partial output");
    // With --retime none it bakes as before.
    run_ok([
        "bake",
        dir.join("two.gltf").to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "--retime",
        "none",
    ]);
}

#[test]
fn a_pointer_channel_to_a_node_in_the_subtree_follows_too() {
    // A flag on the rover, turned by KHR_animation_pointer to its rotation, by distance.
    let mut b = rover();
    let flag = b.node(json!({ "name": "Flag", "translation": [0, 1, 0] }));
    let root = 1;
    assert_eq!(b.doc["nodes"][root]["name"], "Rover");
    b.doc["nodes"][root]["children"]
        .as_array_mut()
        .unwrap()
        .push(json!(flag));
    let t = b.doc["animations"][0]["samplers"][1]["input"].clone();
    let turns: Vec<[f32; 4]> = quarter_times()
        .iter()
        .map(|&t| quat(DVec3::Z, 0.5 * rover_x(f64::from(t))))
        .collect();
    let out = b.quats(&turns);
    let pointer = format!("/nodes/{flag}/rotation");
    let anim = &mut b.doc["animations"][0];
    anim["samplers"]
        .as_array_mut()
        .unwrap()
        .push(json!({ "input": t, "output": out }));
    let s = anim["samplers"].as_array().unwrap().len() - 1;
    anim["channels"].as_array_mut().unwrap().push(json!({
        "sampler": s,
        "target": { "path": "pointer", "extensions": { "KHR_animation_pointer": { "pointer": pointer } } }
    }));
    b.doc["extensionsUsed"] = json!(["KHR_animation_pointer"]);
    let dir = scratch("retime_pointer");
    b.write_gltf(&dir, "flag");
    let input = dir.join("flag.gltf");
    let out = out_dir("retime_pointer").join("flag.gltf");
    let report = out.with_extension("json");
    run_ok([
        "bake",
        input.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "--speed",
        "ease-in-out",
        "--report",
        report.to_str().unwrap(),
    ]);
    let report: Value = serde_json::from_slice(&std::fs::read(&report).unwrap()).unwrap();
    let line = report["files"][0]["channels"]
        .as_array()
        .unwrap()
        .iter()
        .find(|c| c["target"] == pointer.as_str())
        .expect("the pointer channel's line")
        .clone();
    assert_eq!(line["status"], "retimed", "{line}");
    assert_eq!(line["retimed_by"]["node_name"], "Rover");
    assert_eq!(line["deviation_unit"], "rad");
    let (src, baked) = (load(&input), load(&out));
    let find = |a: &Asset| {
        a.channels()
            .unwrap()
            .into_iter()
            .find(|c| c.target.name() == pointer)
            .unwrap()
    };
    let w = rover_warp(SpeedCurve::EaseInOut, Timing::Keep);
    let d = deviation(
        &keys(&baked, &find(&baked)),
        &keys(&src, &find(&src)),
        &w,
        ValueKind::Rotation,
        0.0,
        4.0,
    );
    assert!(d < 1e-3, "{d} rad");
}

#[test]
fn retime_is_an_arcbake_toml_key_and_the_flag_wins() {
    let dir = scratch("retime_toml");
    rover().write_gltf(&dir, "rover");
    std::fs::write(dir.join("arcbake.toml"), "retime = \"none\"\n").unwrap();
    let status = |args: &[&str], test: &str| {
        let out = out_dir(test);
        let report = out.join("report.json");
        let mut all = vec![
            "bake".to_string(),
            dir.display().to_string(),
            "--out-dir".into(),
            out.display().to_string(),
            "--report".into(),
            report.display().to_string(),
        ];
        all.extend(args.iter().map(|a| a.to_string()));
        run_ok(&all);
        let report: Value = serde_json::from_slice(&std::fs::read(&report).unwrap()).unwrap();
        report_line(&report, "Rover", "rotation")["status"].clone()
    };
    assert_eq!(status(&[], "retime_toml_none"), "skipped");
    assert_eq!(
        status(&["--retime", "subtree"], "retime_toml_flag"),
        "retimed"
    );
    let bad = run([
        "bake",
        dir.join("rover.gltf").to_str().unwrap(),
        "-o",
        out_dir("retime_toml_bad").join("x.gltf").to_str().unwrap(),
        "--retime",
        "all",
    ]);
    assert_eq!(bad.code, 2, "{}", bad.stderr);
    assert!(bad.stderr.contains("retime"), "{}", bad.stderr);
}

/// With `--orient`, the baked node's own rotation is replaced by its orientation along the
/// path, not re-timed (the two would otherwise both claim it); its children still follow.
#[test]
fn an_oriented_rover_faces_its_path_and_its_wheel_still_follows() {
    let (_, out, report) = bake_rover("retime_oriented", "oriented", &["--orient", "up"]);
    let facing = report_line(&report, "Rover", "rotation");
    assert_ne!(facing["status"], "retimed", "{facing}");
    let wheel = report_line(&report, "Wheel", "rotation");
    assert_eq!(wheel["status"], "retimed", "{wheel}");
    let notes = report["files"][0]["notes"].to_string();
    assert!(
        notes.contains("was replaced by its orientation along the path"),
        "{notes}"
    );
    // The rover drives along +X: its forward axis (+Z) turned onto +X at every key.
    let baked = load(&out);
    let k = keys(&baked, &channel(&baked, "Rover", "rotation"));
    assert_eq!(k.width, 4);
    for q in k.outputs.chunks(4) {
        let q = DQuat::from_xyzw(
            f64::from(q[0]),
            f64::from(q[1]),
            f64::from(q[2]),
            f64::from(q[3]),
        );
        let forward = q * DVec3::Z;
        assert!((forward - DVec3::X).length() < 1e-4, "{forward}");
    }
}

/// `inspect` says which translations are skin joints', which `bake` leaves alone by default.
#[test]
fn inspect_names_the_skin_joints() {
    let dir = scratch("retime_inspect_joints");
    rig().write_gltf(&dir, "rig");
    let input = dir.join("rig.gltf");
    let r = run_ok(["inspect", input.to_str().unwrap()]);
    assert!(
        r.stdout.contains(
            "skin joints (1 translation channel, not baked unless --node names the joint):"
        ),
        "{}",
        r.stdout
    );
    let section = &r.stdout[r.stdout.find("skin joints").unwrap()..];
    assert!(section.contains("Hips"), "{}", r.stdout);
    assert!(!section.contains("Armature"), "{}", r.stdout);
}
