//! Spline nodes and the movers bound to them, checked in world space: the mover stays on the
//! spline and follows the speed curve, for every path kind; Catmull–Rom matches three.js.

use std::path::Path;
use std::process::Command;

use arcbake::{SpeedCurve, SplineKind, Track};
use glam::{DMat4, DQuat, DVec3, Vec3};
use serde_json::{Value, json};

use crate::builder::{Builder, vec3};
use crate::util::{out_dir, run_ok, scratch};

/// The world matrix of `node`, computed here from the JSON (independently of the library).
fn world(doc: &Value, node: usize) -> DMat4 {
    let nodes = doc["nodes"].as_array().unwrap();
    let parent = |n: usize| {
        nodes.iter().position(|p| {
            p["children"]
                .as_array()
                .is_some_and(|c| c.iter().any(|c| c.as_u64() == Some(n as u64)))
        })
    };
    let local = |n: usize| {
        let v = &nodes[n];
        let f = |key: &str, d: Vec<f64>| -> Vec<f64> {
            v[key]
                .as_array()
                .map_or(d, |a| a.iter().map(|x| x.as_f64().unwrap()).collect())
        };
        let (t, r, s) = (
            f("translation", vec![0.0; 3]),
            f("rotation", vec![0.0, 0.0, 0.0, 1.0]),
            f("scale", vec![1.0; 3]),
        );
        DMat4::from_scale_rotation_translation(
            DVec3::new(s[0], s[1], s[2]),
            DQuat::from_xyzw(r[0], r[1], r[2], r[3]).normalize(),
            DVec3::new(t[0], t[1], t[2]),
        )
    };
    let mut m = local(node);
    let mut at = node;
    while let Some(p) = parent(at) {
        m = local(p) * m;
        at = p;
    }
    m
}

fn parent_world(doc: &Value, node: usize) -> DMat4 {
    let nodes = doc["nodes"].as_array().unwrap();
    nodes
        .iter()
        .position(|p| {
            p["children"]
                .as_array()
                .is_some_and(|c| c.iter().any(|c| c.as_u64() == Some(node as u64)))
        })
        .map_or(DMat4::IDENTITY, |p| world(doc, p))
}

/// A path case: how the path node is written, and the local spline it means.
struct Case {
    name: &'static str,
    /// Fills in the path node (its `extras.path`, children or mesh) and returns its index.
    build: Box<dyn Fn(&mut Builder) -> usize>,
    kind: SplineKind,
    points: Vec<DVec3>,
    closed: bool,
}

fn pts() -> Vec<[f32; 3]> {
    vec![
        [0.0, 0.0, 0.0],
        [2.0, 0.5, 0.0],
        [3.0, 2.0, 1.0],
        [1.0, 3.0, 2.0],
        [-1.0, 2.0, 0.5],
    ]
}

fn dv(p: &[[f32; 3]]) -> Vec<DVec3> {
    p.iter()
        .map(|p| DVec3::new(p[0].into(), p[1].into(), p[2].into()))
        .collect()
}

fn handles() -> Vec<([f32; 3], [f32; 3])> {
    pts()
        .iter()
        .enumerate()
        .map(|(i, p)| {
            let d = [0.6, 0.3 * (i as f32 - 2.0), 0.2];
            (
                [p[0] - d[0], p[1] - d[1], p[2] - d[2]],
                [p[0] + d[0], p[1] + d[1], p[2] + d[2]],
            )
        })
        .collect()
}

fn extras_case(name: &'static str, path: Value, kind: SplineKind, closed: bool) -> Case {
    Case {
        name,
        build: Box::new(move |b: &mut Builder| {
            b.node(json!({ "name": "PathNode", "extras": { "path": path.clone() } }))
        }),
        kind,
        points: dv(&pts()),
        closed,
    }
}

fn line_case(
    name: &'static str,
    mode: u32,
    indices: Option<Vec<u16>>,
    path: Option<Value>,
    kind: SplineKind,
    closed: bool,
) -> Case {
    Case {
        name,
        build: Box::new(move |b: &mut Builder| {
            let flat: Vec<f32> = pts().iter().flatten().copied().collect();
            let pos = b.floats(&flat, "VEC3", true, Some(34962));
            let mut prim = json!({ "attributes": { "POSITION": pos }, "mode": mode });
            if let Some(idx) = &indices {
                let bytes: Vec<u8> = idx.iter().flat_map(|i| i.to_le_bytes()).collect();
                let v = b.view(&bytes, Some(34963));
                let a = b.push("accessors", json!({ "bufferView": v, "componentType": 5123, "count": idx.len(), "type": "SCALAR" }));
                prim["indices"] = json!(a);
            }
            let mesh = b.push("meshes", json!({ "primitives": [prim] }));
            let mut node = json!({ "name": "PathNode", "mesh": mesh });
            if let Some(p) = &path {
                node["extras"] = json!({ "path": p });
            }
            b.node(node)
        }),
        kind,
        points: dv(&pts()),
        closed,
    }
}

fn cases() -> Vec<Case> {
    let inline: Vec<Value> = pts().into_iter().map(vec3).collect();
    let hp: Vec<Value> = handles()
        .into_iter()
        .map(|(a, b)| json!([vec3(a), vec3(b)]))
        .collect();
    let h64: Vec<(DVec3, DVec3)> = handles()
        .into_iter()
        .map(|(a, b)| (dv(&[a])[0], dv(&[b])[0]))
        .collect();
    let cr = |alpha: f64| SplineKind::CatmullRom {
        alpha,
        tension: 0.5,
    };
    vec![
        extras_case(
            "catmull-rom uniform",
            json!({ "type": "catmull-rom", "alpha": 0, "points": inline }),
            cr(0.0),
            false,
        ),
        extras_case(
            "catmull-rom centripetal",
            json!({ "type": "catmull-rom", "points": inline }),
            cr(0.5),
            false,
        ),
        extras_case(
            "catmull-rom chordal",
            json!({ "type": "catmull-rom", "alpha": 1, "points": inline }),
            cr(1.0),
            false,
        ),
        extras_case(
            "catmull-rom closed",
            json!({ "type": "catmull-rom", "closed": true, "points": inline }),
            cr(0.5),
            true,
        ),
        extras_case(
            "catmull-rom uniform tension 0.8",
            json!({ "type": "catmull-rom", "alpha": 0, "tension": 0.8, "points": inline }),
            SplineKind::CatmullRom {
                alpha: 0.0,
                tension: 0.8,
            },
            false,
        ),
        extras_case(
            "bezier",
            json!({ "type": "bezier", "points": inline, "handles": hp }),
            SplineKind::Bezier {
                handles: h64.clone(),
            },
            false,
        ),
        extras_case(
            "bezier closed",
            json!({ "type": "bezier", "closed": true, "points": inline, "handles": hp }),
            SplineKind::Bezier { handles: h64 },
            true,
        ),
        extras_case(
            "bspline",
            json!({ "type": "bspline", "points": inline }),
            SplineKind::BSpline,
            false,
        ),
        extras_case(
            "bspline closed",
            json!({ "type": "bspline", "closed": true, "points": inline }),
            SplineKind::BSpline,
            true,
        ),
        extras_case(
            "linear",
            json!({ "type": "linear", "points": inline }),
            SplineKind::Linear,
            false,
        ),
        extras_case(
            "linear closed",
            json!({ "type": "linear", "closed": true, "points": inline }),
            SplineKind::Linear,
            true,
        ),
        Case {
            name: "points from an accessor",
            build: Box::new(|b: &mut Builder| {
                let flat: Vec<f32> = pts().iter().flatten().copied().collect();
                let a = b.floats(&flat, "VEC3", false, None);
                b.node(json!({ "name": "PathNode", "extras": { "path": { "type": "catmull-rom", "points": a } } }))
            }),
            kind: cr(0.5),
            points: dv(&pts()),
            closed: false,
        },
        Case {
            name: "waypoint children by name",
            build: Box::new(|b: &mut Builder| {
                // Children listed backwards; their names give the order.
                let mut kids: Vec<usize> = pts()
                    .iter()
                    .enumerate()
                    .map(|(i, p)| b.node(json!({ "name": format!("curve point {}", i + 1), "translation": vec3(*p) })))
                    .collect();
                kids.reverse();
                b.node(json!({ "name": "PathNode", "children": kids,
                    "extras": { "path": { "type": "catmull-rom", "source": "children", "order": "name" } } }))
            }),
            kind: cr(0.5),
            points: dv(&pts()),
            closed: false,
        },
        Case {
            name: "waypoint children in order",
            build: Box::new(|b: &mut Builder| {
                let kids: Vec<usize> = pts()
                    .iter()
                    .map(|p| b.node(json!({ "translation": vec3(*p) })))
                    .collect();
                b.node(json!({ "name": "PathNode", "children": kids,
                    "extras": { "path": { "type": "linear", "source": "children" } } }))
            }),
            kind: SplineKind::Linear,
            points: dv(&pts()),
            closed: false,
        },
        line_case("line strip", 3, None, None, SplineKind::Linear, false),
        line_case("line loop", 2, None, None, SplineKind::Linear, true),
        line_case(
            "lines that chain",
            1,
            Some(vec![3, 4, 1, 2, 0, 1, 2, 3]),
            None,
            SplineKind::Linear,
            false,
        ),
        line_case(
            "line strip as catmull-rom",
            3,
            None,
            Some(json!({ "type": "catmull-rom" })),
            cr(0.5),
            false,
        ),
    ]
}

/// A scene with the path node under a moved, turned and scaled holder, and a mover under a
/// parent with another transform, bound in its extras.
fn scene(case: &Case, follow: Value) -> Builder {
    let mut b = Builder::new("arcbake tests");
    let path = (case.build)(&mut b);
    let holder = b.node(
        json!({ "name": "Holder", "children": [path], "translation": [4.0, 1.0, -2.0],
        "rotation": [0.0, 0.38268343, 0.0, 0.92387953], "scale": [1.5, 1.5, 1.5] }),
    );
    let mover = b.node(json!({ "name": "Mover", "extras": { "follow_path": follow } }));
    let rig = b.node(
        json!({ "name": "Rig", "children": [mover], "translation": [-1.0, 0.5, 3.0],
        "rotation": [0.2588190, 0.0, 0.0, 0.9659258] }),
    );
    b.scene(&[holder, rig]);
    b
}

/// The mover's baked track, mapped to world space.
fn world_track(doc: &Value, asset: &arcbake::Asset, mover: usize, animation: &str) -> Track {
    let ch = asset
        .channels()
        .unwrap()
        .into_iter()
        .find(|c| c.node == Some(mover) && c.animation_name.as_deref() == Some(animation))
        .expect("the mover has a channel in the animation");
    let t = asset.track(&ch).unwrap();
    let m = parent_world(doc, mover);
    let p = |v: Vec3| m.transform_point3(v.as_dvec3()).as_vec3();
    let d = |v: Vec3| m.transform_vector3(v.as_dvec3()).as_vec3();
    let values = t.values().iter().map(|&v| p(v)).collect();
    match t.interpolation() {
        arcbake::Interpolation::CubicSpline => Track::cubic(
            t.times().to_vec(),
            values,
            t.in_tangents().iter().map(|&v| d(v)).collect(),
            t.out_tangents().iter().map(|&v| d(v)).collect(),
        )
        .unwrap(),
        _ => Track::linear(t.times().to_vec(), values).unwrap(),
    }
}

#[test]
fn every_path_kind_bakes_a_mover_that_stays_on_it_at_the_speed_asked() {
    let dir = scratch("splines_inputs");
    for (i, case) in cases().iter().enumerate() {
        for (speed_name, cubic) in [
            ("constant", false),
            ("ease-in-out", true),
            ("smoothstep", false),
            ("constant", true),
        ] {
            let follow =
                json!({ "path": "PathNode", "duration": 3.0, "start": 0.5, "speed": speed_name });
            let b = scene(case, follow);
            let input = dir.join(format!("case{i}.gltf"));
            b.write_embedded(&input);
            let out = out_dir(&format!("splines_{i}_{speed_name}_{cubic}")).join("out.glb");
            let mut args = vec![
                "bake",
                input.to_str().unwrap(),
                "-o",
                out.to_str().unwrap(),
                "-q",
            ];
            if cubic {
                args.extend(["--interpolation", "cubic"]);
            }
            run_ok(&args);
            let asset = arcbake::load(&out).unwrap();
            let doc = asset.json().clone();
            let path_node = doc["nodes"]
                .as_array()
                .unwrap()
                .iter()
                .position(|n| n["name"] == "PathNode")
                .unwrap();
            let mover = doc["nodes"]
                .as_array()
                .unwrap()
                .iter()
                .position(|n| n["name"] == "Mover")
                .unwrap();
            // The spline node and its extras come out unchanged.
            assert_eq!(
                doc["nodes"][path_node], b.doc["nodes"][path_node],
                "{}",
                case.name
            );
            let local = arcbake::spline_path(&case.kind, &case.points, case.closed).unwrap();
            let m = world(&doc, path_node);
            let segments = local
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
                .collect();
            let world_path = arcbake::Path::new(segments);
            let track = world_track(&doc, &asset, mover, "follow_path");
            assert_eq!((track.start(), track.end()), (0.5, 3.5), "{}", case.name);
            let speed: SpeedCurve = speed_name.parse().unwrap();
            let pts: Vec<Vec3> = case
                .points
                .iter()
                .map(|p| m.transform_point3(*p).as_vec3())
                .collect();
            let d = arcbake::deviation_along(&world_path, &pts, &track, &speed, 8).unwrap();
            let (profile_tol, path_tol) = if cubic { (1e-4, 1e-4) } else { (1e-3, 1e-3) };
            assert!(
                d.profile < profile_tol + d.quantization,
                "{} ({speed_name}, cubic {cubic}): distance off S(τ) by {:e}",
                case.name,
                d.profile
            );
            assert!(
                d.path < path_tol,
                "{} ({speed_name}, cubic {cubic}): off the path by {:e}",
                case.name,
                d.path
            );
            if matches!(case.kind, SplineKind::Linear) {
                assert!(
                    d.path < 1e-6,
                    "{}: a polyline is followed exactly, off by {:e}",
                    case.name,
                    d.path
                );
            }
            // Start and end on the path's ends.
            let (a, z) = (
                world_path.eval(0.0).as_vec3(),
                world_path.eval(world_path.end()).as_vec3(),
            );
            assert!(
                (track.values()[0] - a).length() < 1e-4
                    && (*track.values().last().unwrap() - z).length() < 1e-4
            );
        }
    }
}

#[test]
fn closed_paths_are_smooth_across_the_seam() {
    for case in cases()
        .iter()
        .filter(|c| c.closed && !matches!(c.kind, SplineKind::Linear))
    {
        let dir = scratch("splines_seam");
        let b = scene(case, json!({ "path": "PathNode", "duration": 4.0 }));
        let input = dir.join("seam.gltf");
        b.write_embedded(&input);
        let out = out_dir("splines_seam").join(format!("{}.glb", case.name.replace(' ', "_")));
        run_ok([
            "bake",
            input.to_str().unwrap(),
            "-o",
            out.to_str().unwrap(),
            "-q",
            "--interpolation",
            "cubic",
        ]);
        let asset = arcbake::load(&out).unwrap();
        let doc = asset.json().clone();
        let mover = doc["nodes"]
            .as_array()
            .unwrap()
            .iter()
            .position(|n| n["name"] == "Mover")
            .unwrap();
        let t = world_track(&doc, &asset, mover, "follow_path");
        let (first, last) = (t.out_tangents()[0], *t.in_tangents().last().unwrap());
        assert!(
            (first - last).length() < 1e-3 * first.length(),
            "{}: {first} then {last}",
            case.name
        );
        assert!(
            (t.values()[0] - *t.values().last().unwrap()).length() < 1e-5,
            "{}: the loop closes",
            case.name
        );
    }
}

#[test]
fn command_line_bindings_win_and_rebaking_replaces_the_channel() {
    let dir = scratch("splines_cli");
    let case = &cases()[1];
    let b = scene(
        case,
        json!({ "path": "PathNode", "duration": 3.0, "animation": "FromExtras" }),
    );
    let input = dir.join("cli.gltf");
    b.write_embedded(&input);
    let outputs = out_dir("splines_cli");
    let out = outputs.join("cli.glb");
    run_ok([
        "bake",
        input.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "-q",
        "--follow",
        "PathNode=Mover",
        "--duration",
        "6",
        "--start",
        "1",
        "--speed",
        "ease-in",
        "--animation",
        "Ride",
    ]);
    let asset = arcbake::load(&out).unwrap();
    let doc = asset.json();
    let names: Vec<&str> = doc["animations"]
        .as_array()
        .unwrap()
        .iter()
        .map(|a| a["name"].as_str().unwrap())
        .collect();
    assert_eq!(names, ["Ride"]);
    let ch = &asset.channels().unwrap()[0];
    let t = asset.track(ch).unwrap();
    assert_eq!((t.start(), t.end()), (1.0, 7.0));
    // Baking the output again replaces the channel instead of adding one.
    let again = outputs.join("again.glb");
    run_ok([
        "bake",
        out.to_str().unwrap(),
        "-o",
        again.to_str().unwrap(),
        "-q",
        "--follow",
        "PathNode=Mover",
        "--duration",
        "6",
        "--start",
        "1",
        "--speed",
        "ease-in",
        "--animation",
        "Ride",
    ]);
    let a2 = arcbake::load(&again).unwrap();
    assert_eq!(a2.json()["animations"].as_array().unwrap().len(), 1);
    assert_eq!(
        a2.json()["animations"][0]["channels"]
            .as_array()
            .unwrap()
            .len(),
        1
    );
    assert_eq!(
        a2.json()["accessors"].as_array().unwrap().len(),
        asset.json()["accessors"].as_array().unwrap().len()
    );
    let t2 = a2.track(&a2.channels().unwrap()[0]).unwrap();
    assert_eq!(t.times(), t2.times());
}

#[test]
fn rail_sample_bakes_a_constant_speed_camera_move() {
    let input = crate::util::samples().join("rail.gltf");
    let out = out_dir("splines_rail").join("rail.glb");
    let report = out.with_extension("json");
    let r = run_ok([
        "bake",
        input.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "--report",
        report.to_str().unwrap(),
    ]);
    assert!(
        r.stderr.contains("2 movers along spline paths"),
        "{}",
        r.stderr
    );
    let v: Value = crate::util::file_report(&report);
    let cam = v["follow"]
        .as_array()
        .unwrap()
        .iter()
        .find(|f| f["mover_name"] == "Camera")
        .unwrap();
    assert_eq!(cam["status"], "baked");
    assert!(
        cam["speed_cv_after"].as_f64().unwrap() < 1e-3,
        "constant speed: {}",
        cam["speed_cv_after"]
    );
    assert_eq!(cam["t1_out"], 8.0);
    let inspect = run_ok(["inspect", out.to_str().unwrap()]);
    assert!(inspect.stdout.contains("RailMove"), "{}", inspect.stdout);
}

#[test]
fn broken_bindings_are_refused_with_the_node() {
    let dir = scratch("splines_broken");
    let cases: Vec<(Value, Value, &str)> = vec![
        (
            json!({ "type": "spiral", "points": [[0, 0, 0], [1, 0, 0]] }),
            json!({ "path": "PathNode" }),
            "unknown extras.path.type \"spiral\"",
        ),
        (
            json!({ "type": "linear", "points": [[0, 0, 0]] }),
            json!({ "path": "PathNode" }),
            "at least two points",
        ),
        (
            json!({ "type": "linear", "points": [[0, 0, 0], [1, 0, 0]] }),
            json!({ "path": "Nowhere" }),
            "no node named \"Nowhere\"",
        ),
        (
            json!({ "type": "linear", "points": [[0, 0, 0], [1, 0, 0]] }),
            json!({ "path": "PathNode", "durration": 3 }),
            "unknown key \"durration\"",
        ),
        (
            json!({ "type": "bezier", "points": [[0, 0, 0], [1, 0, 0]] }),
            json!({ "path": "PathNode" }),
            "needs handles",
        ),
        (
            json!({ "type": "catmull-rom", "alpha": 3, "points": [[0, 0, 0], [1, 0, 0]] }),
            json!({ "path": "PathNode" }),
            "alpha must be in [0, 1]",
        ),
    ];
    for (i, (path, follow, message)) in cases.into_iter().enumerate() {
        let mut b = Builder::new("arcbake tests");
        let p = b.node(json!({ "name": "PathNode", "extras": { "path": path } }));
        let m = b.node(json!({ "name": "Mover", "extras": { "follow_path": follow } }));
        b.scene(&[p, m]);
        let input = dir.join(format!("broken{i}.gltf"));
        b.write_embedded(&input);
        let out = dir.join(format!("out{i}.glb"));
        let r = crate::util::run(["bake", input.to_str().unwrap(), "-o", out.to_str().unwrap()]);
        assert_eq!(r.code, 1, "{message}: {}", r.stderr);
        assert!(
            r.stderr.contains(message),
            "expected {message:?}: {}",
            r.stderr
        );
        assert!(r.stderr.contains("node "), "names the node: {}", r.stderr);
        assert!(!out.exists());
    }
}

/// Catmull–Rom curves as three.js draws them (npm `three`, `tools/catmull_rom.mjs`), for open and
/// closed curves of each type, including repeated points.
#[test]
fn catmull_rom_matches_three_js() {
    let tools = Path::new(env!("CARGO_MANIFEST_DIR")).join("tools");
    if !tools.join("node_modules/three").is_dir() {
        if std::env::var("ARCBAKE_REQUIRE_NODE_TOOLS").as_deref() == Ok("1") {
            panic!(
                "three.js is required but not installed in {}",
                tools.display()
            );
        }
        eprintln!(
            "NOTE: three.js is not installed in tools/ (run scripts/test); skipping the comparison"
        );
        return;
    }
    let sets: Vec<Vec<[f64; 3]>> = vec![
        vec![
            [0.0, 0.0, 0.0],
            [1.0, 2.0, 0.0],
            [3.0, 2.0, 1.0],
            [4.0, 0.0, 0.0],
        ],
        vec![
            [0.0, 0.0, 0.0],
            [10.0, 0.0, 0.0],
            [10.2, 0.1, 0.0],
            [10.3, 5.0, 2.0],
            [-3.0, 4.0, 1.0],
        ],
        vec![
            [1.0, 1.0, 1.0],
            [1.0, 1.0, 1.0],
            [2.0, 0.0, 0.0],
            [2.0, 0.0, 0.0],
            [0.0, 3.0, 0.0],
        ],
        vec![[0.0, 0.0, 0.0], [5.0, 1.0, 0.0]],
        vec![
            [0.0, 0.0, 0.0],
            [0.001, 0.0, 0.0],
            [0.002, 0.001, 0.0],
            [3.0, 3.0, 3.0],
        ],
    ];
    let mut cases = Vec::new();
    for pts in &sets {
        for closed in [false, true] {
            for (curve, alpha, tension) in [
                ("centripetal", 0.5, 0.5),
                ("chordal", 1.0, 0.5),
                ("catmullrom", 0.0, 0.5),
                ("catmullrom", 0.0, 0.9),
            ] {
                let t: Vec<f64> = (0..=97).map(|i| i as f64 / 97.0).collect();
                cases.push((pts.clone(), closed, curve, alpha, tension, t));
            }
        }
    }
    let spec: Vec<Value> = cases
        .iter()
        .map(|(p, closed, curve, _, tension, t)| json!({ "points": p, "closed": closed, "curveType": curve, "tension": tension, "t": t }))
        .collect();
    let file = scratch("threejs").join("cases.json");
    std::fs::write(&file, serde_json::to_string(&spec).unwrap()).unwrap();
    let out = Command::new("node")
        .arg(tools.join("catmull_rom.mjs"))
        .arg(&file)
        .output()
        .expect("node runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let three: Vec<Vec<[f64; 3]>> = serde_json::from_slice(&out.stdout).unwrap();
    // Every case and every point is compared: three.js answering fewer would not pass unseen.
    assert_eq!(three.len(), cases.len(), "three.js curves");
    let mut worst: f64 = 0.0;
    let mut compared = 0;
    for (i, (pts, closed, curve, alpha, tension, t)) in cases.iter().enumerate() {
        let theirs = &three[i];
        assert_eq!(theirs.len(), t.len(), "case {i}: three.js points");
        let points: Vec<DVec3> = pts.iter().map(|p| DVec3::from(*p)).collect();
        let ours = arcbake::catmull_rom(&points, *closed, *alpha, *tension);
        let scale = points.iter().map(|p| p.length()).fold(1.0, f64::max);
        for (j, &t) in t.iter().enumerate() {
            let p = &theirs[j];
            compared += 1;
            let q = ours.eval(t * ours.end());
            let err = (q - DVec3::from(*p)).length() / scale;
            worst = worst.max(err);
            assert!(
                err < 1e-9,
                "{curve} closed={closed} tension={tension} at t={t}: arcbake {q} vs three.js {p:?}"
            );
        }
    }
    assert_eq!(
        compared,
        5 * 2 * 4 * 98,
        "every point of every curve compared"
    );
    eprintln!(
        "catmull-rom vs three.js: {} curves, {compared} points, worst relative difference {worst:e}",
        cases.len()
    );
}
