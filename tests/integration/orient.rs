//! Orientation along the path (`--orient`): the rotation channel written beside a mover's
//! translation, played as a viewer plays it (slerp between LINEAR keys) and compared with frames
//! computed here from the analytic curve: its tangent at the arc length the speed curve asks
//! for, the no-roll up from the world up, rotation-minimizing frames by dense projection, and
//! the bank formula.

use arcbake::{ArclenTable, Method, SpeedCurve, SplineKind, Target, Track};
use glam::{DMat4, DQuat, DVec3};
use serde_json::{Value, json};

use crate::builder::Builder;
use crate::util::{out_dir, run_ok, scratch};

const CR: SplineKind = SplineKind::CatmullRom {
    alpha: 0.5,
    tension: 0.5,
};

/// The world matrix of `node` from the JSON (translation, rotation, scale; parents by their
/// `children`).
fn world(doc: &Value, node: usize) -> DMat4 {
    let nodes = doc["nodes"].as_array().unwrap();
    let f = |v: &Value, key: &str, d: &[f64]| -> Vec<f64> {
        v[key].as_array().map_or(d.to_vec(), |a| {
            a.iter().map(|x| x.as_f64().unwrap()).collect()
        })
    };
    let mut m = DMat4::IDENTITY;
    let mut at = Some(node);
    while let Some(n) = at {
        let v = &nodes[n];
        let (t, r, s) = (
            f(v, "translation", &[0.0; 3]),
            f(v, "rotation", &[0.0, 0.0, 0.0, 1.0]),
            f(v, "scale", &[1.0; 3]),
        );
        m = DMat4::from_scale_rotation_translation(
            DVec3::new(s[0], s[1], s[2]),
            DQuat::from_xyzw(r[0], r[1], r[2], r[3]).normalize(),
            DVec3::new(t[0], t[1], t[2]),
        ) * m;
        at = nodes.iter().position(|p| {
            p["children"]
                .as_array()
                .is_some_and(|c| c.iter().any(|c| c.as_u64() == Some(n as u64)))
        });
    }
    m
}

fn parent_rotation(doc: &Value, node: usize) -> DQuat {
    let nodes = doc["nodes"].as_array().unwrap();
    nodes
        .iter()
        .position(|p| {
            p["children"]
                .as_array()
                .is_some_and(|c| c.iter().any(|c| c.as_u64() == Some(node as u64)))
        })
        .map_or(DQuat::IDENTITY, |p| {
            world(doc, p).to_scale_rotation_translation().1
        })
}

fn node_named(doc: &Value, name: &str) -> usize {
    doc["nodes"]
        .as_array()
        .unwrap()
        .iter()
        .position(|n| n["name"] == name)
        .unwrap()
}

/// The analytic spline of a path node in world space (its points through the node's world
/// matrix).
fn world_path(doc: &Value, node: usize, points: &[DVec3], closed: bool) -> arcbake::Path {
    let local = arcbake::spline_path(&CR, points, closed).unwrap();
    let m = world(doc, node);
    arcbake::Path::new(
        local
            .segments()
            .iter()
            .map(|c| arcbake::Cubic {
                c: [
                    m.transform_point3(c.c[0]),
                    m.transform_vector3(c.c[1]),
                    m.transform_vector3(c.c[2]),
                    m.transform_vector3(c.c[3]),
                ],
            })
            .collect(),
    )
}

/// A rotation channel as written: its key times and unit quaternions.
struct Rotation {
    times: Vec<f32>,
    keys: Vec<DQuat>,
}

impl Rotation {
    /// The rotation a viewer plays at `t` (slerp between LINEAR keys), in the node's parent
    /// space.
    fn at(&self, t: f64) -> DQuat {
        let i = self
            .times
            .partition_point(|&k| f64::from(k) <= t)
            .clamp(1, self.times.len() - 1);
        let (a, b) = (f64::from(self.times[i - 1]), f64::from(self.times[i]));
        let s = ((t - a) / (b - a)).clamp(0.0, 1.0);
        self.keys[i - 1].slerp(self.keys[i], s)
    }
}

/// The mover's rotation channel in `animation`, checked as glTF asks for one (LINEAR, float
/// VEC4, unit, strictly increasing times) and sign-continuous; `None` when it has none.
fn rotation(asset: &arcbake::Asset, mover: usize, animation: &str) -> Option<Rotation> {
    let ch = asset.channels().unwrap().into_iter().find(|c| {
        c.node == Some(mover)
            && c.target == Target::Rotation
            && c.animation_name.as_deref() == Some(animation)
    })?;
    let doc = asset.json();
    let acc = &doc["accessors"][ch.output];
    assert_eq!(
        (acc["type"].as_str(), acc["componentType"].as_u64()),
        (Some("VEC4"), Some(5126))
    );
    let data = asset.channel_data(&ch).unwrap();
    assert_eq!(data.interpolation, arcbake::Interpolation::Linear);
    assert_eq!(data.components, 4);
    let keys: Vec<DQuat> = data
        .values
        .chunks_exact(4)
        .map(|q| DQuat::from_xyzw(q[0].into(), q[1].into(), q[2].into(), q[3].into()))
        .collect();
    assert_eq!(keys.len(), data.times.len());
    for q in &keys {
        assert!((q.length() - 1.0).abs() < 1e-6, "not unit: {q}");
    }
    for w in data.times.windows(2) {
        assert!(w[0] < w[1], "key times not increasing: {w:?}");
    }
    for w in keys.windows(2) {
        assert!(w[0].dot(w[1]) >= 0.0, "consecutive keys of opposite sign");
    }
    Some(Rotation {
        times: data.times,
        keys,
    })
}

/// The mover's translation track in `animation`.
fn translation(asset: &arcbake::Asset, mover: usize, animation: &str) -> Track {
    let ch = asset
        .channels()
        .unwrap()
        .into_iter()
        .find(|c| {
            c.node == Some(mover)
                && c.target == Target::Translation
                && c.animation_name.as_deref() == Some(animation)
        })
        .unwrap();
    asset.track(&ch).unwrap()
}

/// The motion as the speed curve asks for it: the unit tangent of `path` at the arc length
/// `S(τ)·L` at time `t` of a motion over `[t0, t1]`.
struct Expected {
    path: arcbake::Path,
    /// From the path's space to the world (for a baked channel, its parent's world matrix).
    to_world: DMat4,
    table: ArclenTable,
    speed: SpeedCurve,
    t0: f64,
    t1: f64,
}

impl Expected {
    fn new(path: arcbake::Path, speed: &str, t0: f64, t1: f64) -> Expected {
        let table = ArclenTable::new(&path, Method::Gauss, 1e-10);
        Expected {
            path,
            to_world: DMat4::IDENTITY,
            table,
            speed: speed.parse().unwrap(),
            t0,
            t1,
        }
    }

    fn u(&self, t: f64) -> f64 {
        let tau = ((t - self.t0) / (self.t1 - self.t0)).clamp(0.0, 1.0);
        self.table
            .inv_arclen(self.speed.eval(tau) * self.table.length())
    }

    fn tangent(&self, t: f64) -> DVec3 {
        self.to_world
            .transform_vector3(self.path.deriv(self.u(t)))
            .normalize()
    }
}

/// The largest angles between the played forward axis and the expected tangent, at the keys
/// and between them (8 points per interval), and of the right axis off the horizontal (at keys,
/// between); `world_of` maps the played rotation to world space.
fn forward_errors(
    r: &Rotation,
    e: &Expected,
    to_world: DQuat,
    forward: DVec3,
    up: DVec3,
) -> [f64; 4] {
    let mut worst = [0.0f64; 4];
    let right = forward.cross(up);
    for (i, &t) in r.times.iter().enumerate() {
        for k in 0..8 {
            if k > 0 && i + 1 == r.times.len() {
                break;
            }
            let t = if k == 0 {
                f64::from(t)
            } else {
                let b = f64::from(r.times[i + 1]);
                f64::from(t) + k as f64 / 8.0 * (b - f64::from(t))
            };
            let q = to_world * r.at(t);
            let angle = (q * forward).angle_between(e.tangent(t));
            let level = (q * right).y.abs();
            let slot = usize::from(k > 0);
            worst[slot] = worst[slot].max(angle);
            worst[2 + slot] = worst[2 + slot].max(level);
        }
    }
    worst
}

fn rail_points() -> Vec<DVec3> {
    [
        [0.0, 0.0, 0.0],
        [3.0, 1.0, 1.5],
        [6.0, 0.4, -1.0],
        [8.0, 2.0, -4.0],
        [11.0, 1.2, -3.0],
        [13.0, 2.5, 0.5],
    ]
    .iter()
    .map(|p| DVec3::from_array(*p))
    .collect()
}

fn points_json(points: &[DVec3]) -> Value {
    Value::Array(
        points
            .iter()
            .map(|p| json!([p.x as f32, p.y as f32, p.z as f32]))
            .collect(),
    )
}

/// The rail under a turned, scaled holder; a cart bound in its extras (`orient: up`); a camera
/// under a tilted rig, unbound (the command line binds it).
fn rail_scene(cart_speed: &str) -> Builder {
    let mut b = Builder::new("arcbake tests");
    let rail = b.node(json!({ "name": "Rail",
        "extras": { "path": { "type": "catmull-rom", "points": points_json(&rail_points()) } } }));
    let holder = b.node(
        json!({ "name": "Holder", "children": [rail], "translation": [1.0, 0.5, -2.0],
        "rotation": [0.0, 0.38268343, 0.0, 0.92387953], "scale": [1.5, 1.5, 1.5] }),
    );
    let cart = b.node(json!({ "name": "Cart", "extras": { "follow_path": {
        "path": "Rail", "duration": 6.0, "speed": cart_speed, "orient": "up" } } }));
    let camera = b.push(
        "cameras",
        json!({ "type": "perspective",
        "perspective": { "yfov": 0.8, "znear": 0.1 } }),
    );
    let cam = b.node(json!({ "name": "Cam", "camera": camera }));
    let rig = b.node(
        json!({ "name": "Rig", "children": [cam], "translation": [0.0, 1.0, 0.0],
        "rotation": [0.1305262, 0.2588190, 0.0, 0.9569403] }),
    );
    b.scene(&[holder, cart, rig]);
    b
}

#[test]
fn a_cart_and_a_camera_face_along_a_3d_rail_as_played() {
    let dir = scratch("orient_rail");
    let input = dir.join("rail.gltf");
    rail_scene("ease-in-out").write_embedded(&input);
    for (name, extra) in [
        ("eased", vec!["--speed", "ease-in-out"]),
        (
            "cubic",
            vec!["--speed", "ease-in-out", "--interpolation", "cubic"],
        ),
    ] {
        let out = out_dir(&format!("orient_rail_{name}")).join("out.glb");
        let mut args = vec![
            "bake",
            input.to_str().unwrap(),
            "-o",
            out.to_str().unwrap(),
            "--follow",
            "Rail=Cam",
            "--duration",
            "6",
            "--orient",
            "up",
            "-q",
        ];
        args.extend(extra);
        run_ok(&args);
        let asset = arcbake::load(&out).unwrap();
        let doc = asset.json();
        let rail = node_named(&doc, "Rail");
        let path = world_path(&doc, rail, &rail_points(), false);
        for (mover, animation, forward) in [
            ("Cart", "follow_path", DVec3::Z),
            ("Cam", "follow_path", DVec3::NEG_Z),
        ] {
            let n = node_named(&doc, mover);
            let r = rotation(&asset, n, animation)
                .unwrap_or_else(|| panic!("{mover} has a rotation channel"));
            let t = translation(&asset, n, animation);
            // Every translation key has a rotation key.
            for k in t.times() {
                assert!(r.times.contains(k), "{mover}: no rotation key at {k}");
            }
            let e = Expected::new(path.clone(), "ease-in-out", 0.0, 6.0);
            let [at_keys, between, level_keys, level_between] =
                forward_errors(&r, &e, parent_rotation(&doc, n), forward, DVec3::Y);
            eprintln!(
                "{name} {mover}: {} keys, forward off the tangent {at_keys:.2e} at keys, \
                 {between:.2e} between; right axis off level {level_keys:.2e}, {level_between:.2e}",
                r.times.len()
            );
            assert!(at_keys < 1e-4, "{name} {mover}: {at_keys} at keys");
            assert!(between < 2e-3, "{name} {mover}: {between} between keys");
            assert!(level_keys < 1e-4, "{name} {mover}: right axis {level_keys}");
            assert!(
                level_between < 2e-3,
                "{name} {mover}: right axis {level_between}"
            );
            // Upright: the up axis is on the side of the world up.
            let q = parent_rotation(&doc, n) * r.at(3.0);
            assert!((q * DVec3::Y).y > 0.5);
        }
    }
    // Without --orient the camera, bound on the command line, keeps its rotation; the cart's
    // extras still orient it.
    let out = out_dir("orient_rail_extras").join("out.gltf");
    run_ok([
        "bake",
        input.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "--follow",
        "Rail=Cam",
        "-q",
    ]);
    let asset = arcbake::load(&out).unwrap();
    let doc = asset.json();
    assert!(rotation(&asset, node_named(&doc, "Cam"), "follow_path").is_none());
    assert!(rotation(&asset, node_named(&doc, "Cart"), "follow_path").is_some());
}

/// A scene with one path node (`points`, Catmull–Rom) and a mover bound to it in its extras.
fn one_mover(points: &[DVec3], closed: bool, follow: Value) -> Builder {
    let mut b = Builder::new("arcbake tests");
    let path = b.node(json!({ "name": "Path", "extras": { "path": {
        "type": "catmull-rom", "closed": closed, "points": points_json(points) } } }));
    let mover = b.node(json!({ "name": "Mover", "extras": { "follow_path": follow } }));
    b.scene(&[path, mover]);
    b
}

/// Bakes `b` with `args`, returning the asset, the mover's rotation and translation.
fn bake_one(test: &str, b: &Builder, args: &[&str]) -> (arcbake::Asset, Rotation, Track) {
    let input = scratch(test).join("in.gltf");
    b.write_embedded(&input);
    let out = out_dir(test).join("out.glb");
    let mut all = vec![
        "bake",
        input.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "-q",
    ];
    all.extend(args);
    run_ok(&all);
    let asset = arcbake::load(&out).unwrap();
    let mover = node_named(&asset.json(), "Mover");
    let r = rotation(&asset, mover, "follow_path").expect("a rotation channel");
    let t = translation(&asset, mover, "follow_path");
    (asset, r, t)
}

/// Rotation-minimizing normals along `path` by many small projection steps (the defining ODE
/// `dr/ds = −(r · dT/ds) T`, first order), from `start`, at `steps + 1` even parameters.
fn projected_rmf(path: &arcbake::Path, start: DVec3, steps: usize) -> Vec<DVec3> {
    let t0 = path.deriv(0.0).normalize();
    let mut r = (start - start.dot(t0) * t0).normalize();
    let mut out = vec![r];
    for i in 1..=steps {
        let t = path.deriv(i as f64 / steps as f64 * path.end()).normalize();
        r = (r - r.dot(t) * t).normalize();
        out.push(r);
    }
    out
}

/// The angle of the rotation from `a` to `b` (stable for small angles, unlike `acos`).
fn turned(a: DQuat, b: DQuat) -> f64 {
    let r = a.inverse() * b;
    2.0 * r.xyz().length().atan2(r.w.abs())
}

fn no_roll_up(t: DVec3) -> DVec3 {
    (DVec3::Y - DVec3::Y.dot(t) * t).normalize()
}

#[test]
fn a_vertical_loop_in_rmf_turns_over_without_a_flip() {
    // A loop in a vertical plane, drifting sideways, between two straight-ish runs.
    let mut points = vec![DVec3::new(-4.0, 0.0, -0.6), DVec3::new(-2.0, 0.0, -0.3)];
    for i in 0..=16 {
        let a = i as f64 / 16.0 * std::f64::consts::TAU;
        points.push(DVec3::new(2.0 * a.sin(), 2.0 * (1.0 - a.cos()), 0.1 * a));
    }
    points.extend([DVec3::new(2.0, 0.0, 0.9), DVec3::new(4.0, 0.0, 1.2)]);
    let b = one_mover(
        &points,
        false,
        json!({ "path": "Path", "duration": 5.0, "orient": "rmf", "speed": "smoothstep" }),
    );
    let (asset, r, _) = bake_one("orient_vertical_loop", &b, &[]);
    let doc = asset.json();
    let path = world_path(&doc, node_named(&doc, "Path"), &points, false);
    let e = Expected::new(path.clone(), "smoothstep", 0.0, 5.0);
    let [at_keys, between, _, _] = forward_errors(&r, &e, DQuat::IDENTITY, DVec3::Z, DVec3::Y);
    assert!(at_keys < 1e-4 && between < 2e-3, "{at_keys} {between}");
    // The up axis against rotation-minimizing frames computed by dense projection.
    let steps = 400_000;
    let start = no_roll_up(path.deriv(0.0).normalize());
    let reference = projected_rmf(&path, start, steps);
    let mut worst: f64 = 0.0;
    let mut upside_down = false;
    for (i, &t) in r.times.iter().enumerate() {
        let u = e.u(f64::from(t));
        let want = reference[(u / path.end() * steps as f64).round() as usize];
        let up = r.keys[i] * DVec3::Y;
        worst = worst.max(up.angle_between(want));
        upside_down |= up.y < -0.9;
        if i > 0 {
            // No flip: the frame turns no faster than the path does.
            let turn = turned(r.keys[i - 1], r.keys[i]);
            let path_turn = e
                .tangent(f64::from(r.times[i - 1]))
                .angle_between(e.tangent(f64::from(t)));
            assert!(
                turn <= 1.02 * path_turn + 2e-4,
                "key {i}: the frame turned {turn} rad where the path turned {path_turn}"
            );
        }
    }
    eprintln!("vertical loop: up axis off the projected RMF by {worst:.2e} rad at most");
    assert!(worst < 2e-3, "{worst}");
    assert!(upside_down, "the loop turns the mover over at the top");

    // In `up` mode the loop passes the vertical: the up axis is blended there, without a flip,
    // and the report says so.
    let report = out_dir("orient_vertical_loop_up").join("report.json");
    let (_, r, _) = bake_one(
        "orient_vertical_loop_up",
        &b,
        &["--orient", "up", "--report", report.to_str().unwrap()],
    );
    for w in r.keys.windows(2) {
        let (a, b) = (w[0] * DVec3::Y, w[1] * DVec3::Y);
        assert!(a.angle_between(b) < 0.2, "the up axis flipped: {a} → {b}");
    }
    let v = crate::util::file_report(&report);
    let near = v["follow"][0]["orientation"]["near_vertical_keys"]
        .as_u64()
        .unwrap();
    assert!(near > 0, "{}", v["follow"][0]);
    let at_keys = forward_errors(&r, &e, DQuat::IDENTITY, DVec3::Z, DVec3::Y)[0];
    assert!(at_keys < 1e-4, "{at_keys}");
}

#[test]
fn axes_are_chosen_on_the_command_line_and_checked() {
    let points = rail_points();
    let b = one_mover(&points, false, json!({ "path": "Path", "duration": 4.0 }));
    let (asset, r, _) = bake_one(
        "orient_axes",
        &b,
        &[
            "--orient",
            "up",
            "--forward",
            "-X",
            "--up-axis",
            "-Z",
            "--up-vector",
            "0,-1,0",
        ],
    );
    let doc = asset.json();
    let path = world_path(&doc, node_named(&doc, "Path"), &points, false);
    let e = Expected::new(path, "constant", 0.0, 4.0);
    let [at_keys, between, level, _] =
        forward_errors(&r, &e, DQuat::IDENTITY, DVec3::NEG_X, DVec3::NEG_Z);
    assert!(
        at_keys < 1e-4 && between < 2e-3 && level < 1e-4,
        "{at_keys} {between} {level}"
    );
    // With the world up -Y, the node's up axis (-Z) points down.
    assert!((r.at(2.0) * DVec3::NEG_Z).y < -0.5);
    // Axes on one line are refused, naming the setting.
    let input = scratch("orient_axes_refused").join("in.gltf");
    b.write_embedded(&input);
    let out = out_dir("orient_axes_refused").join("out.glb");
    let bad = crate::util::run([
        "bake",
        input.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "--orient",
        "up",
        "--up-axis",
        "+Z",
    ]);
    // A usage error: the options contradict each other whatever the file.
    assert_eq!(bad.code, 2, "{}", bad.stderr);
    assert!(
        bad.stderr
            .contains("up-axis +Z is on one line with the forward axis +Z"),
        "{}",
        bad.stderr
    );
    assert!(!out.exists());
    // Both axes on the command line: refused for the run, before any file is read.
    let bad = crate::util::run([
        "bake",
        input.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "--forward",
        "-Y",
        "--up-axis",
        "+Y",
    ]);
    assert_eq!(bad.code, 2, "{}", bad.stderr);
    assert!(!bad.stderr.contains("in.gltf"), "{}", bad.stderr);
    assert!(
        bad.stderr
            .contains("up-axis +Y is on one line with the forward axis -Y"),
        "{}",
        bad.stderr
    );
    assert!(!out.exists());
    let bad = crate::util::run([
        "bake",
        input.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "--bank-limit",
        "100",
    ]);
    assert_eq!(bad.code, 2, "{}", bad.stderr);
    assert!(
        bad.stderr
            .contains("bank-limit must be between 0 and 90 degrees"),
        "{}",
        bad.stderr
    );
}

#[test]
fn a_closed_tilted_ring_in_rmf_closes_at_the_seam() {
    // A (2, 3) torus knot, tilted: a closed ring whose carried frame comes back twisted.
    let tilt = DQuat::from_axis_angle(DVec3::new(1.0, 0.0, 1.0).normalize(), 0.6);
    let points: Vec<DVec3> = (0..48)
        .map(|i| {
            let a = i as f64 / 48.0 * std::f64::consts::TAU;
            let r = 2.0 + (3.0 * a).cos();
            tilt * DVec3::new(r * (2.0 * a).cos(), (3.0 * a).sin(), r * (2.0 * a).sin())
        })
        .collect();
    let b = one_mover(
        &points,
        true,
        json!({ "path": "Path", "duration": 6.0, "orient": "rmf" }),
    );
    let (asset, r, t) = bake_one("orient_closed_ring", &b, &[]);
    let doc = asset.json();
    let path = world_path(&doc, node_named(&doc, "Path"), &points, true);
    // The ring twists a carried frame: open, the frame would not close.
    let steps = 400_000;
    let start = no_roll_up(path.deriv(0.0).normalize());
    let reference = projected_rmf(&path, start, steps);
    let twist = reference[0].angle_between(reference[steps]);
    assert!(twist > 0.05, "the test ring must twist: {twist}");
    // Closed: the last key is the first rotation, so a looping clip has no jump.
    let (first, last) = (r.keys[0], *r.keys.last().unwrap());
    let seam = turned(first, last);
    eprintln!("closed ring: twist {twist:.3} rad spread; seam {seam:.2e} rad");
    assert!(seam < 1e-4, "the frame does not close: {seam} rad");
    let e = Expected::new(path, "constant", 0.0, 6.0);
    let [at_keys, between, _, _] = forward_errors(&r, &e, DQuat::IDENTITY, DVec3::Z, DVec3::Y);
    assert!(at_keys < 1e-4 && between < 2e-3, "{at_keys} {between}");
    // The twist is spread evenly: no key turns about the tangent by much more than its share.
    for w in r.keys.windows(2) {
        assert!(turned(w[0], w[1]) < 0.2);
    }
    assert_eq!(t.start(), 0.0);
}

#[test]
fn a_flat_circle_banks_by_the_formula() {
    let radius = 20.0;
    let points: Vec<DVec3> = (0..64)
        .map(|i| {
            let a = i as f64 / 64.0 * std::f64::consts::TAU;
            DVec3::new(radius * a.cos(), 0.0, radius * a.sin())
        })
        .collect();
    let follow = json!({ "path": "Path", "orient": "up" });
    let b = one_mover(&points, true, follow);
    let (factor, v) = (0.8, 15.0);
    for (limit, name) in [("45", "orient_bank"), ("30", "orient_bank_limit")] {
        let (asset, r, t) = bake_one(
            name,
            &b,
            &["--bank", "0.8", "--velocity", "15", "--bank-limit", limit],
        );
        let doc = asset.json();
        let path = world_path(&doc, node_named(&doc, "Path"), &points, true);
        let formula = (factor * v * v / radius / 9.81f64).atan();
        let expected = formula.min(limit.parse::<f64>().unwrap().to_radians());
        let mut previous: Option<f64> = None;
        for (i, &time) in r.times.iter().enumerate() {
            let q = r.keys[i];
            let p = t.sample(time).as_dvec3();
            let up = q * DVec3::Y;
            let roll = up.angle_between(DVec3::Y);
            assert!(
                (roll - expected).abs() < 2e-3,
                "{limit}: roll {roll} at {time} s, expected {expected}"
            );
            // Into the turn: the up axis leans towards the centre.
            assert!(up.dot(-p) > 0.0);
            // The forward axis still along the tangent.
            let u = path.nearest(p, 0.0, path.end());
            let tangent = path.deriv(u).normalize();
            assert!((q * DVec3::Z).angle_between(tangent) < 1e-3);
            if let Some(prev) = previous {
                assert!((roll - prev).abs() < 1e-3, "a step in the roll");
            }
            previous = Some(roll);
        }
        eprintln!("bank: formula {formula:.4} rad, limit {limit}°, measured within 2e-3");
    }
}

/// A node moved by its own CUBICSPLINE translation (a rising arc) under a turned parent, with a
/// rotation channel that shares the translation's times.
fn driven_scene() -> Builder {
    let mut b = Builder::new("arcbake tests");
    let times: Vec<f32> = (0..=16).map(|i| i as f32 * 0.5).collect();
    let p = |t: f32| {
        let a = 0.45 * t;
        [3.0 * a.cos(), 0.3 * t, 3.0 * a.sin() + 0.05 * t * t]
    };
    let input = b.times(&times);
    let output = b.vec3s(&crate::builder::cubic_outputs(&times, p));
    let still = b.quats(&vec![[0.0, 0.0, 0.0, 1.0]; times.len()]);
    let car = b.node(json!({ "name": "Car" }));
    let base = b.node(
        json!({ "name": "Base", "children": [car], "translation": [2.0, 0.0, 1.0],
        "rotation": [0.0, 0.25881905, 0.0, 0.96592583] }),
    );
    b.push(
        "animations",
        json!({ "name": "Drive",
            "samplers": [Builder::sampler(input, output, "CUBICSPLINE"),
                         Builder::sampler(input, still, "LINEAR")],
            "channels": [{ "sampler": 0, "target": { "node": car, "path": "translation" } },
                         { "sampler": 1, "target": { "node": car, "path": "rotation" } }] }),
    );
    b.scene(&[base]);
    b
}

#[test]
fn a_baked_translation_channel_faces_along_its_new_motion() {
    let b = driven_scene();
    let input = scratch("orient_bake").join("in.gltf");
    b.write_embedded(&input);
    let source = arcbake::load(&input).unwrap();
    let car = node_named(&source.json(), "Car");
    let track = translation(&source, car, "Drive");
    for (name, extra) in [
        ("linear", vec![]),
        ("cubic", vec!["--interpolation", "cubic"]),
    ] {
        let dir = out_dir(&format!("orient_bake_{name}"));
        let out = dir.join("out.gltf");
        let report = dir.join("report.json");
        let mut args = vec![
            "bake",
            input.to_str().unwrap(),
            "-o",
            out.to_str().unwrap(),
            "--orient",
            "up",
            "--speed",
            "ease-in-out",
            "--report",
            report.to_str().unwrap(),
            "-v",
        ];
        args.extend(extra);
        let run = run_ok(&args);
        assert!(
            run.stderr
                .contains("    rotation (up, +Z forward, +Y up): "),
            "{}",
            run.stderr
        );
        let asset = arcbake::load(&out).unwrap();
        let doc = asset.json();
        // One rotation channel for the car in Drive: the old one, pointed at the new keys.
        let rotations = asset
            .channels()
            .unwrap()
            .into_iter()
            .filter(|c| c.node == Some(car) && c.target == Target::Rotation)
            .count();
        assert_eq!(rotations, 1);
        let r = rotation(&asset, car, "Drive").unwrap();
        let mut e = Expected::new(track.path(), "ease-in-out", 0.0, 8.0);
        e.to_world = world(&doc, node_named(&doc, "Base"));
        let [at_keys, between, level_keys, level_between] =
            forward_errors(&r, &e, parent_rotation(&doc, car), DVec3::Z, DVec3::Y);
        eprintln!(
            "baked {name}: {} rotation keys; forward off {at_keys:.2e} at keys, {between:.2e} \
             between; right axis off level {level_keys:.2e}, {level_between:.2e}",
            r.times.len()
        );
        assert!(at_keys < 1e-4 && between < 2e-3, "{at_keys} {between}");
        assert!(level_keys < 1e-4 && level_between < 2e-3);
        let report: Value =
            serde_json::from_str(&std::fs::read_to_string(&report).unwrap()).unwrap();
        let text = report.to_string();
        assert!(
            text.contains("was replaced by its orientation along the path"),
            "{text}"
        );
        assert!(text.contains("\"orientation\":{\"mode\":\"up\""), "{text}");
    }
}

#[test]
fn at_a_polyline_corner_the_mover_turns_within_one_frame() {
    let mut b = Builder::new("arcbake tests");
    let input = b.times(&[0.0, 1.0, 2.0, 3.0]);
    let output = b.vec3s(&[
        [0.0, 0.0, 0.0],
        [4.0, 0.0, 0.0],
        [4.0, 0.0, 4.0],
        [0.0, 1.0, 4.0],
    ]);
    let node = b.node(json!({ "name": "Mover" }));
    b.push(
        "animations",
        json!({ "name": "Square", "samplers": [Builder::sampler(input, output, "LINEAR")],
            "channels": [{ "sampler": 0, "target": { "node": node, "path": "translation" } }] }),
    );
    b.scene(&[node]);
    let path = scratch("orient_corner").join("in.gltf");
    b.write_embedded(&path);
    let out = out_dir("orient_corner").join("out.glb");
    run_ok([
        "bake",
        path.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "--orient",
        "rmf",
        "-q",
    ]);
    let asset = arcbake::load(&out).unwrap();
    let r = rotation(&asset, node, "Square").unwrap();
    let t = translation(&asset, node, "Square");
    let legs = [DVec3::X, DVec3::Z, DVec3::new(-4.0, 1.0, 0.0).normalize()];
    // Constant speed: the corners are reached at these times.
    let total = 4.0 + 4.0 + 17f64.sqrt();
    let corners = [4.0 / total * 3.0, 8.0 / total * 3.0];
    let frame = 1.0 / 30.0;
    for i in 0..=3000 {
        let time = i as f64 / 1000.0;
        let leg = corners.iter().filter(|&&c| time > c).count();
        let settled = corners.iter().all(|&c| time <= c || time >= c + frame);
        if !settled {
            continue;
        }
        let forward = r.at(time) * DVec3::Z;
        let angle = forward.angle_between(legs[leg]);
        assert!(
            angle < 1e-4,
            "at {time} s facing {forward}, {angle} rad off leg {leg}"
        );
    }
    assert!(t.times().len() > 2);
}

#[test]
fn the_rail_sample_turns_its_camera_and_drone_along_their_paths() {
    let out = out_dir("orient_rail_sample").join("rail.glb");
    let r = run_ok([
        "bake",
        crate::util::samples().join("rail.gltf").to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "-v",
    ]);
    assert!(
        r.stderr.contains("rotation (up, -Z forward, +Y up)"),
        "{}",
        r.stderr
    );
    let listed = run_ok([
        "inspect",
        crate::util::samples().join("rail.gltf").to_str().unwrap(),
    ]);
    assert!(
        listed.stdout.contains("into 'RailMove', orient up"),
        "{}",
        listed.stdout
    );
    let asset = arcbake::load(&out).unwrap();
    let doc = asset.json();
    for (mover, forward) in [("Camera", DVec3::NEG_Z), ("Drone", DVec3::Z)] {
        let n = node_named(&doc, mover);
        let rot = rotation(&asset, n, "RailMove").expect("a rotation channel");
        let t = translation(&asset, n, "RailMove");
        let to_world = parent_rotation(&doc, n);
        // Facing the way the baked translation moves (its chords, so within their turn).
        for w in t.times().windows(2) {
            let mid = (f64::from(w[0]) + f64::from(w[1])) / 2.0;
            let (a, b) = (t.sample(w[0]).as_dvec3(), t.sample(w[1]).as_dvec3());
            let Some(chord) = (to_world * (b - a)).try_normalize() else {
                continue;
            };
            let facing = to_world * rot.at(mid) * forward;
            assert!(
                facing.angle_between(chord) < 2e-2,
                "{mover} at {mid} s faces {facing}, moves {chord}"
            );
        }
    }
}

#[test]
fn plot_draws_heading_arrows_on_the_path_of_an_oriented_node() {
    let dir = out_dir("orient_plot");
    let svg = dir.join("rail.svg");
    run_ok([
        "plot",
        crate::util::samples().join("rail.gltf").to_str().unwrap(),
        "-o",
        svg.to_str().unwrap(),
    ]);
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(text.contains("\nheading\n"), "no heading legend");
    // Seven arrows a path, two paths: the arrow colour's strokes.
    let strokes = text.to_uppercase().matches("#149646").count();
    assert!(strokes >= 14, "{strokes} heading strokes");
    // Without --orient nothing is oriented: no arrows.
    let plain = dir.join("plain.svg");
    run_ok([
        "plot",
        crate::util::samples()
            .join("cubic_orbit.glb")
            .to_str()
            .unwrap(),
        "-o",
        plain.to_str().unwrap(),
    ]);
    assert!(
        !std::fs::read_to_string(&plain)
            .unwrap()
            .contains("\nheading\n")
    );
}

#[test]
fn with_keep_original_the_rotation_goes_into_the_baked_copy() {
    let b = driven_scene();
    let input = scratch("orient_keep").join("in.gltf");
    b.write_embedded(&input);
    let out = out_dir("orient_keep").join("out.glb");
    run_ok([
        "bake",
        input.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "--orient",
        "up",
        "--keep-original",
        "-q",
    ]);
    let asset = arcbake::load(&out).unwrap();
    let car = node_named(&asset.json(), "Car");
    let original = rotation(&asset, car, "Drive").unwrap();
    assert!(
        original
            .keys
            .iter()
            .all(|q| (*q - DQuat::IDENTITY).length() < 1e-7),
        "the original rotation is untouched"
    );
    assert_eq!(original.times.len(), 17);
    let baked = rotation(&asset, car, "Drive.baked").expect("the copy is oriented");
    assert!(baked.times.len() > 17);
    assert!(
        baked
            .keys
            .iter()
            .any(|q| (*q - DQuat::IDENTITY).length() > 0.1)
    );
}

#[test]
fn arcbake_toml_orients_a_folder() {
    let root = scratch("orient_toml");
    driven_scene().write_embedded(&root.join("drive.gltf"));
    std::fs::write(
        root.join("arcbake.toml"),
        "orient = \"rmf\"\nforward = \"+X\"\nbank = 0.3\n",
    )
    .unwrap();
    let out = out_dir("orient_toml");
    run_ok([
        "bake",
        root.to_str().unwrap(),
        "--out-dir",
        out.to_str().unwrap(),
        "-q",
    ]);
    let asset = arcbake::load(out.join("drive.gltf")).unwrap();
    let doc = asset.json();
    let car = node_named(&doc, "Car");
    let r = rotation(&asset, car, "Drive").unwrap();
    let track = translation(
        &arcbake::load(root.join("drive.gltf")).unwrap(),
        car,
        "Drive",
    );
    let mut e = Expected::new(track.path(), "constant", 0.0, 8.0);
    e.to_world = world(&doc, node_named(&doc, "Base"));
    let [at_keys, between, _, _] =
        forward_errors(&r, &e, parent_rotation(&doc, car), DVec3::X, DVec3::Y);
    assert!(at_keys < 1e-4 && between < 2e-3, "{at_keys} {between}");
}

#[test]
fn a_motion_of_too_many_keys_keeps_its_rotation_and_says_why() {
    let points = [DVec3::ZERO, DVec3::new(10.0, 0.0, 0.0)];
    let mut b = Builder::new("arcbake tests");
    let path = b.node(json!({ "name": "Path", "extras": { "path": {
        "type": "linear", "points": points_json(&points) } } }));
    let mover = b.node(json!({ "name": "Mover", "extras": { "follow_path": {
        "path": "Path", "duration": 10.0, "orient": "up" } } }));
    b.scene(&[path, mover]);
    let input = scratch("orient_many").join("in.gltf");
    b.write_embedded(&input);
    let out = out_dir("orient_many").join("out.glb");
    let r = run_ok([
        "bake",
        input.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "--fps",
        "100005",
        "-v",
    ]);
    assert!(
        r.stderr
            .contains("rotation (up): not written: the motion has 1000051 keys"),
        "{}",
        r.stderr
    );
    let asset = arcbake::load(&out).unwrap();
    assert!(rotation(&asset, node_named(&asset.json(), "Mover"), "follow_path").is_none());
}
