//! The bake benchmarks' file of many movers with many keys, unevenly spaced in distance.
//!
//! Each node wanders at 30 keys per second along a path whose speed swings by a factor of
//! about 3, with LINEAR (every key a corner) or CUBICSPLINE (smooth) translation keys, and
//! optionally a rotation that shares its time accessor. Deterministic: the same arguments give
//! the same bytes.

use std::path::Path;

use serde_json::json;

use super::builder::{self, Builder};
use super::rng::Rng;

/// Writes the `.glb` at `path`: `nodes` movers of `keys` translation keys each (CUBICSPLINE when
/// `cubic`, else LINEAR), each with a LINEAR rotation over the same times when `rotations`.
pub(crate) fn generate(path: &Path, nodes: usize, keys: usize, cubic: bool, rotations: bool) {
    let mut b = Builder::new("arcbake bench");
    let mut rng = Rng(0x9E37_79B9_7F4A_7C15);
    let mut channels = Vec::new();
    let mut samplers = Vec::new();
    let mut roots = Vec::new();
    for n in 0..nodes {
        let node = b.node(json!({ "name": format!("mover_{n}") }));
        roots.push(node);
        let times: Vec<f32> = (0..keys).map(|i| i as f32 / 30.0).collect();
        let (phase, rate) = (rng.next() * 3.0, 0.5 + 0.4 * rng.next());
        // A wandering path whose speed swings by a factor of about 3 along the way.
        let p = |t: f32| {
            let s = t * rate + 0.6 * (0.9 * t + phase).sin();
            [
                3.0 * (0.31 * s).sin(),
                0.5 * (0.17 * s + phase).cos(),
                2.0 * (0.23 * s).cos(),
            ]
        };
        let input = b.times(&times);
        let output = if cubic {
            b.vec3s(&builder::cubic_outputs(&times, p))
        } else {
            b.vec3s(&times.iter().map(|&t| p(t)).collect::<Vec<_>>())
        };
        let interp = if cubic { "CUBICSPLINE" } else { "LINEAR" };
        samplers.push(Builder::sampler(input, output, interp));
        channels.push(json!({ "sampler": samplers.len() - 1, "target": { "node": node, "path": "translation" } }));
        if rotations {
            let turns: Vec<[f32; 4]> = times
                .iter()
                .map(|&t| {
                    let a = 0.5 * (t * rate + phase);
                    [0.0, a.sin(), 0.0, a.cos()]
                })
                .collect();
            let rot = b.quats(&turns);
            samplers.push(Builder::sampler(input, rot, "LINEAR"));
            channels.push(json!({ "sampler": samplers.len() - 1, "target": { "node": node, "path": "rotation" } }));
        }
    }
    b.push(
        "animations",
        json!({ "name": "Crowd", "channels": channels, "samplers": samplers }),
    );
    b.scene(&roots);
    b.write_glb(path);
}
