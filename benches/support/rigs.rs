//! The benchmarks' crowd of rigs: characters whose joints turn under a root that walks, so that
//! a bake of the roots re-times every joint.

use std::path::Path;

use serde_json::json;

use super::builder::Builder;

/// Writes the `.glb` at `path`: `characters` roots with `keys` LINEAR translation keys each
/// (over 2 s, along its own curve) and `joints` children each, every joint turning about y
/// along `keys` LINEAR rotation keys over the same times (one time accessor for all).
pub(crate) fn rigs(path: &Path, characters: usize, joints: usize, keys: usize) {
    let mut b = Builder::new("arcbake bench");
    let times: Vec<f32> = (0..keys)
        .map(|i| 2.0 * i as f32 / (keys - 1) as f32)
        .collect();
    let input = b.times(&times);
    let mut channels = Vec::new();
    let mut samplers = Vec::new();
    let mut roots = Vec::new();
    for c in 0..characters {
        let kids: Vec<usize> = (0..joints)
            .map(|j| b.node(json!({ "name": format!("joint_{c}_{j}") })))
            .collect();
        let root = b.node(json!({ "name": format!("root_{c}"), "children": kids }));
        roots.push(root);
        let walk: Vec<[f32; 3]> = times
            .iter()
            .map(|&t| {
                [
                    c as f32 + (1.3 * t).sin() * 2.0,
                    (0.7 * t + c as f32).cos(),
                    0.5 * t * t,
                ]
            })
            .collect();
        let output = b.vec3s(&walk);
        samplers.push(Builder::sampler(input, output, "LINEAR"));
        channels.push(json!({ "sampler": samplers.len() - 1, "target": { "node": root, "path": "translation" } }));
        for (j, &kid) in kids.iter().enumerate() {
            let turns: Vec<[f32; 4]> = times
                .iter()
                .map(|&t| {
                    let a = 0.3 * (2.0 * t + (j + c) as f32).sin();
                    [0.0, (a / 2.0).sin(), 0.0, (a / 2.0).cos()]
                })
                .collect();
            let output = b.quats(&turns);
            samplers.push(Builder::sampler(input, output, "LINEAR"));
            channels.push(json!({ "sampler": samplers.len() - 1, "target": { "node": kid, "path": "rotation" } }));
        }
    }
    b.push(
        "animations",
        json!({ "name": "Walk", "channels": channels, "samplers": samplers }),
    );
    b.scene(&roots);
    b.write_glb(path);
}
