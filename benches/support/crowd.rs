//! The benchmarks' crowd: many animated nodes with few LINEAR translation keys each.

use std::path::Path;

use serde_json::json;

use super::builder::Builder;

/// Adds an animation `Move` of `nodes` new nodes, each with `keys` LINEAR translation keys at 30
/// keys per second along its own wavy path; returns the nodes.
pub(crate) fn animate(b: &mut Builder, nodes: usize, keys: usize) -> Vec<usize> {
    let mut channels = Vec::new();
    let mut samplers = Vec::new();
    let mut roots = Vec::new();
    for n in 0..nodes {
        let node = b.node(json!({ "name": format!("mover_{n}") }));
        roots.push(node);
        let times: Vec<f32> = (0..keys).map(|i| i as f32 / 30.0).collect();
        let phase = n as f32 * 0.37;
        let points: Vec<[f32; 3]> = times
            .iter()
            .map(|&t| {
                let s = t + 0.5 * (1.3 * t + phase).sin();
                [
                    (0.4 * s).sin() * 3.0,
                    0.2 * (s + phase).cos(),
                    (0.3 * s).cos() * 2.0,
                ]
            })
            .collect();
        let input = b.times(&times);
        let output = b.vec3s(&points);
        samplers.push(Builder::sampler(input, output, "LINEAR"));
        channels.push(json!({ "sampler": n, "target": { "node": node, "path": "translation" } }));
    }
    b.push(
        "animations",
        json!({ "name": "Move", "channels": channels, "samplers": samplers }),
    );
    roots
}

/// Writes the `.glb` at `path`: 10,000 movers of 300 keys each (about 48 MB).
pub(crate) fn crowd(path: &Path) {
    let mut b = Builder::new("arcbake bench");
    let roots = animate(&mut b, 10_000, 300);
    b.scene(&roots);
    b.write_glb(path);
}
