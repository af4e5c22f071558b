//! Small files that ask for a lot: many samplers over one large accessor, long motions along
//! splines, deep node chains, accessors without buffer views, times too small to tell apart.
//! Used by the `trust_limits` tests and the `large` benchmark.

#![allow(
    dead_code,
    unreachable_pub,
    reason = "each user of the generators needs a different part of them"
)]

use serde_json::{Value, json};

use crate::builder::Builder;

/// A wandering path of `keys` points, so that every key is a corner.
fn wander(keys: usize) -> Vec<[f32; 3]> {
    (0..keys)
        .map(|i| {
            let t = i as f32 * 0.01;
            [t.sin() * 10.0, (i % 7) as f32 * 0.1, t.cos() * 10.0]
        })
        .collect()
}

/// `samplers` translation channels (one node each), every sampler reading the same `keys`-key
/// time accessor (one key every 1/30 s) and the same output accessor.
pub fn shared_accessors(keys: usize, samplers: usize) -> Builder {
    let mut b = Builder::new("arcbake tests");
    let times: Vec<f32> = (0..keys).map(|i| i as f32 / 30.0).collect();
    let input = b.times(&times);
    let output = b.vec3s(&wander(keys));
    let mut channels = Vec::new();
    let mut list = Vec::new();
    let mut roots = Vec::new();
    for s in 0..samplers {
        let node = b.node(json!({ "name": format!("n{s}") }));
        roots.push(node);
        list.push(Builder::sampler(input, output, "LINEAR"));
        channels.push(json!({ "sampler": s, "target": { "node": node, "path": "translation" } }));
    }
    b.push(
        "animations",
        json!({ "name": "Shared", "channels": channels, "samplers": list }),
    );
    b.scene(&roots);
    b
}

/// A Catmull–Rom spline node and `movers` nodes bound to it, each for `duration` seconds.
pub fn long_movers(movers: usize, duration: f64) -> Builder {
    let mut b = Builder::new("arcbake tests");
    let rail = b.node(json!({ "name": "Rail", "extras": { "path": {
        "type": "catmull-rom",
        "points": [[0, 0, 0], [4, 0, 2], [8, 1, 0], [12, 0, -2]]
    } } }));
    let mut roots = vec![rail];
    for m in 0..movers {
        roots.push(b.node(json!({ "name": format!("m{m}"), "extras": {
            "follow_path": { "path": "Rail", "duration": duration }
        } })));
    }
    b.scene(&roots);
    b
}

/// A chain of `depth` nodes, each the only child of the one before and 0.001 along x from it,
/// with a rail at the bottom and a mover, a child of the first node, bound to it: the bake
/// walks the whole hierarchy, and the mover's keys start at `(depth − 1) × 0.001` along x.
pub fn node_chain(depth: usize) -> Builder {
    let mut b = Builder::new("arcbake tests");
    let mut list: Vec<Value> = (0..depth)
        .map(|i| json!({ "children": [i + 1], "translation": [0.001, 0, 0] }))
        .collect();
    // The node after the chain is the rail; the mover, after it, hangs from the first node.
    list[0]["children"] = json!([1, depth + 1]);
    list.push(json!({ "name": "Rail", "extras": { "path": {
        "type": "linear", "points": [[0, 0, 0], [1, 0, 0], [1, 1, 0]]
    } } }));
    list.push(json!({ "name": "Mover", "extras": {
        "follow_path": { "path": "Rail", "duration": 2 }
    } }));
    b.doc["nodes"] = Value::Array(list);
    b.scene(&[0]);
    b
}

/// `channels` translation channels, each over its own pair of accessors without buffer views
/// (all zeros) of `count` elements, and one real channel so the file has a buffer.
pub fn viewless_channels(channels: usize, count: usize) -> Builder {
    let mut b = Builder::new("arcbake tests");
    let t = b.times(&[0.0, 1.0]);
    let p = b.vec3s(&[[0.0, 0.0, 0.0], [1.0, 0.0, 0.0]]);
    let mut list = vec![json!({ "sampler": 0, "target": { "node": 0, "path": "translation" } })];
    let mut samplers = vec![Builder::sampler(t, p, "LINEAR")];
    let real = b.node(json!({ "name": "Real" }));
    let mut roots = vec![real];
    for c in 0..channels {
        let node = b.node(json!({ "name": format!("z{c}") }));
        roots.push(node);
        let input = b.push(
            "accessors",
            json!({ "componentType": 5126, "count": count, "type": "SCALAR",
                    "min": [0], "max": [0] }),
        );
        let output = b.push(
            "accessors",
            json!({ "componentType": 5126, "count": count, "type": "VEC3" }),
        );
        samplers.push(Builder::sampler(input, output, "LINEAR"));
        list.push(json!({ "sampler": c + 1, "target": { "node": node, "path": "translation" } }));
    }
    b.push(
        "animations",
        json!({ "name": "Zeros", "channels": list, "samplers": samplers }),
    );
    b.scene(&roots);
    b
}

/// `nodes` spline nodes, each drawing a `LINE_STRIP` over its own accessor without a buffer view
/// (all zeros) of `count` vertices.
pub fn viewless_line_meshes(nodes: usize, count: usize) -> Builder {
    let mut b = Builder::new("arcbake tests");
    let mut roots = Vec::new();
    for n in 0..nodes {
        let position = b.push(
            "accessors",
            json!({ "componentType": 5126, "count": count, "type": "VEC3",
                    "min": [0, 0, 0], "max": [0, 0, 0] }),
        );
        let mesh = b.push(
            "meshes",
            json!({ "primitives": [{ "attributes": { "POSITION": position }, "mode": 3 }] }),
        );
        roots.push(b.node(json!({ "name": format!("line{n}"), "mesh": mesh })));
    }
    b.scene(&roots);
    b
}

/// One LINEAR translation channel over `times` and `points`.
pub fn one_channel(times: &[f32], points: &[[f32; 3]]) -> Builder {
    let mut b = Builder::new("arcbake tests");
    let n = b.node(json!({ "name": "Mover" }));
    let t = b.times(times);
    let p = b.vec3s(points);
    b.push(
        "animations",
        json!({ "name": "Move", "channels": [{ "sampler": 0, "target": { "node": n, "path": "translation" } }],
        "samplers": [Builder::sampler(t, p, "LINEAR")] }),
    );
    b.scene(&[n]);
    b
}

/// A node moving straight along `keys` LINEAR keys (30 a second, each step a different length,
/// so that every key is a bend of its warp), with one child turning along 2 rotation keys over
/// the same time in the same animation.
pub fn follower_of_many_keys(keys: usize) -> Builder {
    let mut b = Builder::new("arcbake tests");
    let kid = b.node(json!({ "name": "Kid" }));
    let n = b.node(json!({ "name": "Mover", "children": [kid] }));
    let times: Vec<f32> = (0..keys).map(|i| i as f32 / 30.0).collect();
    let points: Vec<[f32; 3]> = (0..keys)
        .map(|i| [i as f32 + 0.3 * ((i * 7919) % 13) as f32, 0.0, 0.0])
        .collect();
    let t = b.times(&times);
    let p = b.vec3s(&points);
    let t2 = b.times(&[0.0, times[keys - 1]]);
    let q = b.quats(&[[0.0, 0.0, 0.0, 1.0], [0.0, 0.38268343, 0.0, 0.9238795]]);
    b.push(
        "animations",
        json!({ "name": "Move", "channels": [
            { "sampler": 0, "target": { "node": n, "path": "translation" } },
            { "sampler": 1, "target": { "node": kid, "path": "rotation" } }],
        "samplers": [Builder::sampler(t, p, "LINEAR"), Builder::sampler(t2, q, "LINEAR")] }),
    );
    b.scene(&[n]);
    b
}

/// A node moving along two keys over 10 s, with `children` child nodes each turning along two
/// rotation keys of its own in the same animation: with `--retime subtree` every child's rotation follows
/// the parent's warp.
pub fn many_followers(children: usize) -> Builder {
    let mut b = Builder::new("arcbake tests");
    let kids: Vec<usize> = (0..children)
        .map(|i| b.node(json!({ "name": format!("kid{i}") })))
        .collect();
    let n = b.node(json!({ "name": "Mover", "children": kids }));
    let t = b.times(&[0.0, 10.0]);
    let p = b.vec3s(&[[0.0, 0.0, 0.0], [1.0, 0.0, 0.0]]);
    let mut channels =
        vec![json!({ "sampler": 0, "target": { "node": n, "path": "translation" } })];
    let mut samplers = vec![Builder::sampler(t, p, "LINEAR")];
    for (i, &k) in kids.iter().enumerate() {
        let turn = (i + 1) as f32 * 0.01;
        let q = b.quats(&[[0.0, 0.0, 0.0, 1.0], [0.0, turn.sin(), 0.0, turn.cos()]]);
        channels.push(json!({ "sampler": i + 1, "target": { "node": k, "path": "rotation" } }));
        samplers.push(Builder::sampler(t, q, "LINEAR"));
    }
    b.push(
        "animations",
        json!({ "name": "Move", "channels": channels, "samplers": samplers }),
    );
    b.scene(&[n]);
    b
}
