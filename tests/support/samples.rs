//! The project's sample scenes, generated (run `cargo run --example make_samples` to rewrite
//! `samples/`; a test checks that the committed files are what this code writes).

#![allow(
    dead_code,
    unreachable_pub,
    reason = "each user of the samples needs a different part of them"
)]

use std::f32::consts::{PI, TAU};
use std::path::Path;

use serde_json::json;

use serde_json::{Number, Value};

use super::builder::{Builder, vec3};

const GENERATOR: &str = "arcbake samples";

/// File names of the samples, as written into `samples/`.
pub const FILES: &[&str] = &[
    "rail.gltf",
    "uneven_linear.gltf",
    "uneven_linear.bin",
    "cubic_orbit.glb",
    "extras_extensions.gltf",
];

/// Writes every sample into `dir`.
pub fn write_all(dir: &Path) {
    rail().write_embedded(&dir.join("rail.gltf"));
    uneven_linear().write_gltf(dir, "uneven_linear");
    cubic_orbit().write_glb(&dir.join("cubic_orbit.glb"));
    extras_extensions().write_embedded(&dir.join("extras_extensions.gltf"));
}

/// A camera on a rail through a small set, and a drone circling a tower: the rail is a
/// centripetal Catmull–Rom spline in the extras of a node inside a moved and turned "Set", shown
/// by a line mesh beside it; the drone's loop is a closed B-spline through waypoint children.
/// Both movers are bound in their extras (constant speed for the camera, ease-in-out for the
/// drone), and turn to face along their paths (`orient: up`; the camera looks down its -Z), so
/// `arcbake bake samples/rail.gltf -o rail.glb` writes the "RailMove" animation.
pub fn rail() -> Builder {
    let mut b = Builder::new(GENERATOR);
    let g = ground(&mut b);
    let wall = b.material("Wall", [0.75, 0.72, 0.65, 1.0]);
    let roof = b.material("Tower", [0.55, 0.25, 0.2, 1.0]);
    let block = b.box_mesh("Block", [0.6, 0.8, 0.6], wall);
    let tower = b.box_mesh("Tower", [0.4, 1.6, 0.4], roof);
    let mut set_children = Vec::new();
    for (i, (x, z)) in [(-3.0f32, -2.0f32), (1.5, -3.5), (3.5, 1.0), (-1.0, 2.5)]
        .iter()
        .enumerate()
    {
        set_children.push(
            b.node(json!({ "name": format!("Block {}", i + 1), "mesh": block,
            "translation": [x, 0.2, z] })),
        );
    }
    let rail_points = [
        [-5.0f32, 1.6, 4.0],
        [-4.0, 1.6, 0.5],
        [-1.5, 1.8, -0.5],
        [0.0, 2.2, -2.0],
        [2.5, 1.8, -1.0],
        [3.0, 1.6, 3.0],
        [0.5, 1.5, 4.5],
    ];
    let rail = b.node(json!({
        "name": "Rail",
        "extras": { "path": {
            "type": "catmull-rom",
            "alpha": 0.5,
            "closed": false,
            "points": rail_points.iter().map(|p| vec3(*p)).collect::<Vec<_>>()
        } }
    }));
    set_children.push(rail);
    // A line mesh that draws the rail (sampled from the same spline) so viewers show it.
    let spline = arcbake::catmull_rom(
        &rail_points.map(|p| glam::DVec3::new(p[0].into(), p[1].into(), p[2].into())),
        false,
        0.5,
        0.5,
    );
    let samples: Vec<f32> = (0..=120)
        .flat_map(|i| {
            let p = spline.eval(spline.end() * f64::from(i) / 120.0);
            [p.x as f32, p.y as f32, p.z as f32]
        })
        .collect();
    let line = b.floats(&samples, "VEC3", true, Some(34962));
    let guide_mat = b.material("Guide", [1.0, 0.85, 0.1, 1.0]);
    let guide_mesh = b.push(
        "meshes",
        json!({ "name": "RailGuide",
        "primitives": [{ "attributes": { "POSITION": line }, "mode": 3, "material": guide_mat }] }),
    );
    set_children.push(b.node(json!({ "name": "RailGuide", "mesh": guide_mesh })));
    // The drone's loop: waypoints as children of a node at the top of the tower.
    let tower_node =
        b.node(json!({ "name": "Tower", "mesh": tower, "translation": [1.5, 1.0, 1.0] }));
    set_children.push(tower_node);
    let mut waypoints = Vec::new();
    for i in 0..6 {
        let a = std::f32::consts::TAU * i as f32 / 6.0;
        let r = if i % 2 == 0 { 1.6 } else { 1.1 };
        waypoints.push(b.node(json!({ "name": format!("waypoint {}", i + 1),
            "translation": [r * a.cos(), 1.2 + 0.3 * (2.0 * a).sin(), r * a.sin()] })));
    }
    // Listed out of order on purpose: the path is ordered by the names' numbers.
    waypoints.reverse();
    let orbit = b.node(json!({
        "name": "DroneLoop",
        "translation": [1.5, 1.0, 1.0],
        "children": waypoints,
        "extras": { "path": { "type": "bspline", "source": "children", "order": "name", "closed": true } }
    }));
    set_children.push(orbit);
    let set = b.node(json!({
        "name": "Set",
        "translation": [0.5, 0.0, -0.5],
        "rotation": [0.0, 0.13052619, 0.0, 0.99144486],
        "children": set_children
    }));
    let cam = b.push(
        "cameras",
        json!({ "type": "perspective",
        "perspective": { "yfov": 0.9, "znear": 0.05, "zfar": 100.0, "aspectRatio": 1.5 } }),
    );
    let camera = b.node(json!({
        "name": "Camera",
        "camera": cam,
        "translation": [-5.0, 1.6, 4.0],
        "rotation": [-0.0499792, -0.3246995, -0.0172363, 0.9444],
        "extras": { "follow_path": { "path": "Rail", "duration": 8.0, "animation": "RailMove",
            "orient": "up" } }
    }));
    let drone_mat = b.material("Drone", [0.1, 0.6, 0.9, 1.0]);
    let drone_mesh = b.box_mesh("Drone", [0.15, 0.06, 0.15], drone_mat);
    let drone = b.node(json!({
        "name": "Drone",
        "mesh": drone_mesh,
        "extras": { "follow_path": { "path": "DroneLoop", "duration": 8.0, "speed": "ease-in-out",
            "animation": "RailMove", "orient": "up" } }
    }));
    b.scene(&[g, set, camera, drone]);
    b
}

fn ground(b: &mut Builder) -> usize {
    let m = b.material("Ground", [0.35, 0.4, 0.35, 1.0]);
    let mesh = b.box_mesh("Ground", [6.0, 0.05, 6.0], m);
    b.node(json!({ "name": "Ground", "mesh": mesh, "translation": [0, -0.6, 0] }))
}

/// A box moving along a polyline with very uneven key timing, a hold, and a spin that shares
/// the translation's time accessor. LINEAR, external `.bin`.
pub fn uneven_linear() -> Builder {
    let mut b = Builder::new(GENERATOR);
    let g = ground(&mut b);
    let m = b.material("Mover", [0.9, 0.45, 0.1, 1.0]);
    let mesh = b.box_mesh("Mover", [0.3, 0.3, 0.3], m);
    let mover = b.node(json!({ "name": "Mover", "mesh": mesh }));
    // 4 units in 0.4 s, 2 units in 1.6 s, a 0.4 s hold, 4.1 units in 1.6 s, 2.2 units in 2 s.
    let times = [0.0, 0.4, 2.0, 2.4, 4.0, 6.0];
    let points = [
        [-2.0, 0.0, -2.0],
        [2.0, 0.0, -2.0],
        [2.0, 0.0, 0.0],
        [2.0, 0.0, 0.0],
        [-2.0, 0.9, 0.0],
        [-2.0, 0.0, 2.2],
    ];
    let input = b.times(&times);
    let output = b.vec3s(&points);
    let spin: Vec<[f32; 4]> = times
        .iter()
        .map(|&t| {
            let a = t / 6.0 * PI;
            [0.0, a.sin(), 0.0, a.cos()]
        })
        .collect();
    let rot = b.quats(&spin);
    b.push(
        "animations",
        json!({
            "name": "Patrol",
            "channels": [
                { "sampler": 0, "target": { "node": mover, "path": "translation" } },
                { "sampler": 1, "target": { "node": mover, "path": "rotation" } }
            ],
            "samplers": [
                Builder::sampler(input, output, "LINEAR"),
                Builder::sampler(input, rot, "LINEAR")
            ]
        }),
    );
    b.scene(&[g, mover]);
    b
}

/// A box orbiting a pillar on a tilted ellipse, CUBICSPLINE with uneven key times, plus a
/// LINEAR scale channel. GLB.
pub fn cubic_orbit() -> Builder {
    let mut b = Builder::new(GENERATOR);
    let g = ground(&mut b);
    let pm = b.material("Pillar", [0.3, 0.3, 0.7, 1.0]);
    let pillar_mesh = b.box_mesh("Pillar", [0.25, 1.0, 0.25], pm);
    let pillar =
        b.node(json!({ "name": "Pillar", "mesh": pillar_mesh, "translation": [0, 0.4, 0] }));
    let sm = b.material("Satellite", [0.85, 0.2, 0.3, 1.0]);
    let sat_mesh = b.box_mesh("Satellite", [0.2, 0.2, 0.2], sm);
    let sat = b.node(json!({ "name": "Satellite", "mesh": sat_mesh }));
    let times = [0.0f32, 0.5, 2.5, 3.0, 5.0, 5.4, 8.0];
    let n = times.len() - 1;
    let (a, c) = (3.0f32, 1.8f32);
    let p = |th: f32| [a * th.cos(), 0.6 * (2.0 * th).sin() + 0.5, c * th.sin()];
    let dp = |th: f32| [-a * th.sin(), 1.2 * (2.0 * th).cos(), c * th.cos()];
    let mut out = Vec::new();
    for i in 0..=n {
        let th = TAU * i as f32 / n as f32;
        // Tangents in units per second: dθ per interval is constant, the interval is not.
        let dth = TAU / n as f32;
        let before = if i > 0 {
            times[i] - times[i - 1]
        } else {
            times[1] - times[0]
        };
        let after = if i < n {
            times[i + 1] - times[i]
        } else {
            times[n] - times[n - 1]
        };
        let d = dp(th);
        out.push(d.map(|x| x * dth / before));
        out.push(p(th));
        out.push(d.map(|x| x * dth / after));
    }
    let input = b.times(&times);
    let output = b.vec3s(&out);
    let scale_t = b.times(&[0.0, 4.0, 8.0]);
    let scale_v = b.vec3s(&[[1.0, 1.0, 1.0], [1.6, 1.6, 1.6], [1.0, 1.0, 1.0]]);
    b.push(
        "animations",
        json!({
            "name": "Orbit",
            "channels": [
                { "sampler": 0, "target": { "node": sat, "path": "translation" } },
                { "sampler": 1, "target": { "node": sat, "path": "scale" } }
            ],
            "samplers": [
                Builder::sampler(input, output, "CUBICSPLINE"),
                Builder::sampler(scale_t, scale_v, "LINEAR")
            ]
        }),
    );
    b.scene(&[g, pillar, sat]);
    b
}

/// A file full of things a careless writer loses: an unknown extension (top level, on a node
/// and declared in `extensionsUsed`), extras on every level, numbers with many digits, and key
/// orders that are not alphabetical. Buffer in a `data:` URI.
pub fn extras_extensions() -> Builder {
    let mut b = Builder::new(GENERATOR);
    let m = b.material("Crate", [0.6, 0.5, 0.3, 1.0]);
    let mesh = b.box_mesh("Crate", [0.4, 0.4, 0.4], m);
    let node = b.node(json!({
        "name": "Crate",
        "mesh": mesh,
        "rotation": [0.0, 0.123456789, 0.0, 0.99235045],
        "extras": { "zeta": 1, "alpha": [1, 2, 3], "note": "keep me" },
        "extensions": { "VENDOR_tool_metadata": { "tag": "crate-01", "weight": 12.000000001 } }
    }));
    let input = b.times(&[0.0, 0.25, 1.75, 2.0]);
    let output = b.vec3s(&[
        [0.0, 0.0, 0.0],
        [1.0, 0.0, 0.0],
        [1.0, 0.0, 3.0],
        [0.0, 0.0, 3.0],
    ]);
    b.push(
        "animations",
        json!({
            "name": "Slide",
            "extras": { "take": 3 },
            "channels": [{
                "sampler": 0,
                "target": { "node": node, "path": "translation", "extras": { "t": true } },
                "extras": { "channel_note": "translation" }
            }],
            "samplers": [{ "output": output, "input": input, "extras": { "baked": false } }]
        }),
    );
    b.scene(&[node]);
    b.doc["extensionsUsed"] = json!(["VENDOR_tool_metadata"]);
    b.doc["extensions"] =
        json!({ "VENDOR_tool_metadata": { "pipeline": "samples", "revision": 7 } });
    // Number text that an f64 round trip would shorten: it must come out as it went in.
    let pi: Number = "3.14159265358979323846264338"
        .parse()
        .expect("a JSON number");
    b.doc["extras"] = json!({ "author": "arcbake samples", "pi": Value::Number(pi) });
    b.doc["asset"]["extras"] = json!({ "units": "meters" });
    b
}
