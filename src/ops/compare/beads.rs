//! Beads along a path: one small sphere per equal step of time, in world space, coloured by the
//! speed there from slow (blue) to fast (red), so that uneven spacing shows even when paused.
//!
//! The spheres of one path are one mesh (an icosahedron subdivided once: 42 vertices, 80
//! triangles each) with `COLOR_0` vertex colours and an unlit material
//! (`KHR_materials_unlit`), so the colours show as they are in every light.

use std::collections::HashMap;

use glam::{DMat4, DVec3};
use serde_json::{Value, json};

use super::data;
use crate::error::ErrorKind;
use crate::gltf::Asset;
use crate::gltf::json as gjson;
use crate::math::track::Track;

/// The colour of the slowest bead on a speed scale (linear RGB).
pub const SLOW_COLOR: [f32; 3] = [0.05, 0.25, 1.0];
/// The colour of the fastest bead on a speed scale (linear RGB).
pub const FAST_COLOR: [f32; 3] = [1.0, 0.1, 0.05];

/// The unlit material extension the beads use.
pub(crate) const UNLIT: &str = "KHR_materials_unlit";

/// A path's beads: world positions and speeds at equal steps of time.
#[derive(Clone, Debug, Default, PartialEq)]
pub(crate) struct Beads {
    pub positions: Vec<DVec3>,
    /// World units per second.
    pub speeds: Vec<f64>,
}

/// `n` beads along `track` from its first key to its last, the track being a node's
/// translation under a parent whose world matrix (rest pose) is `parent`, moved by `offset`.
pub(crate) fn along(track: &Track, parent: DMat4, offset: DVec3, n: usize) -> Beads {
    let (t0, t1) = (f64::from(track.start()), f64::from(track.end()));
    let mut out = Beads::default();
    for i in 0..n {
        let t = if n > 1 {
            t0 + (t1 - t0) * i as f64 / (n - 1) as f64
        } else {
            t0
        };
        let t = t as f32;
        let p = parent.transform_point3(track.sample(t).as_dvec3()) + offset;
        let v = parent.transform_vector3(track.velocity(t).as_dvec3());
        out.positions.push(p);
        out.speeds.push(v.length());
    }
    out
}

/// The colour of `speed` on the scale `lo..hi` (the middle of it when the scale is empty).
pub(crate) fn color(speed: f64, lo: f64, hi: f64) -> [f32; 3] {
    let x = if hi - lo > 1e-9 * hi.abs().max(1e-300) {
        ((speed - lo) / (hi - lo)).clamp(0.0, 1.0)
    } else {
        0.5
    } as f32;
    [0, 1, 2].map(|i| SLOW_COLOR[i] * (1.0 - x) + FAST_COLOR[i] * x)
}

/// A unit sphere: an icosahedron with every triangle split in four, vertices pushed out to the
/// sphere.
fn unit_sphere() -> (Vec<DVec3>, Vec<[u32; 3]>) {
    let g = (1.0 + 5f64.sqrt()) / 2.0;
    let mut v: Vec<DVec3> = [
        (-1.0, g, 0.0),
        (1.0, g, 0.0),
        (-1.0, -g, 0.0),
        (1.0, -g, 0.0),
        (0.0, -1.0, g),
        (0.0, 1.0, g),
        (0.0, -1.0, -g),
        (0.0, 1.0, -g),
        (g, 0.0, -1.0),
        (g, 0.0, 1.0),
        (-g, 0.0, -1.0),
        (-g, 0.0, 1.0),
    ]
    .into_iter()
    .map(|(x, y, z)| DVec3::new(x, y, z).normalize())
    .collect();
    let faces: [[u32; 3]; 20] = [
        [0, 11, 5],
        [0, 5, 1],
        [0, 1, 7],
        [0, 7, 10],
        [0, 10, 11],
        [1, 5, 9],
        [5, 11, 4],
        [11, 10, 2],
        [10, 7, 6],
        [7, 1, 8],
        [3, 9, 4],
        [3, 4, 2],
        [3, 2, 6],
        [3, 6, 8],
        [3, 8, 9],
        [4, 9, 5],
        [2, 4, 11],
        [6, 2, 10],
        [8, 6, 7],
        [9, 8, 1],
    ];
    let mut mid: HashMap<(u32, u32), u32> = HashMap::new();
    let mut midpoint = |a: u32, b: u32, v: &mut Vec<DVec3>| -> u32 {
        let key = (a.min(b), a.max(b));
        *mid.entry(key).or_insert_with(|| {
            v.push(((v[a as usize] + v[b as usize]) / 2.0).normalize());
            (v.len() - 1) as u32
        })
    };
    let mut out = Vec::with_capacity(80);
    for [a, b, c] in faces {
        let ab = midpoint(a, b, &mut v);
        let bc = midpoint(b, c, &mut v);
        let ca = midpoint(c, a, &mut v);
        out.extend([[a, ab, ca], [b, bc, ab], [c, ca, bc], [ab, bc, ca]]);
    }
    (v, out)
}

/// The unlit white material the beads use (added once), declaring its extension.
pub(crate) fn material(asset: &mut Asset) -> usize {
    let used = asset
        .doc
        .items("extensionsUsed")
        .any(|e| e.as_str() == Some(UNLIT));
    if !used {
        asset.doc.push("extensionsUsed", Value::from(UNLIT));
    }
    asset.doc.push(
        "materials",
        json!({
            "name": "arcbake beads",
            "pbrMetallicRoughness": {
                "baseColorFactor": [1.0, 1.0, 1.0, 1.0],
                "metallicFactor": 0.0,
                "roughnessFactor": 1.0
            },
            "extensions": { UNLIT: {} }
        }),
    )
}

/// Adds a mesh of spheres of `radius` at the beads, coloured on the scale `lo..hi`, and a node
/// named `name` holding it (world space: the caller lists it in scenes); returns the node.
///
/// # Errors
///
/// When buffer 0 has no data to append to.
pub(crate) fn add(
    asset: &mut Asset,
    beads: &Beads,
    (lo, hi): (f64, f64),
    radius: f64,
    material: usize,
    name: &str,
) -> Result<usize, ErrorKind> {
    let (sphere, faces) = unit_sphere();
    let mut positions = Vec::with_capacity(beads.positions.len() * sphere.len());
    let mut colors = Vec::with_capacity(positions.capacity());
    let mut indices = Vec::with_capacity(beads.positions.len() * faces.len() * 3);
    for (p, &s) in beads.positions.iter().zip(&beads.speeds) {
        let base = positions.len() as u32;
        let c = color(s, lo, hi);
        for v in &sphere {
            positions.push((*p + *v * radius).as_vec3().to_array());
            colors.push(c);
        }
        for f in &faces {
            indices.extend(f.iter().map(|i| base + i));
        }
    }
    let position = data::vertices(asset, &positions, true)?;
    let color = data::vertices(asset, &colors, false)?;
    let index = data::indices(asset, &indices)?;
    let mut attributes = serde_json::Map::new();
    attributes.insert("POSITION".into(), Value::from(position as u64));
    attributes.insert("COLOR_0".into(), Value::from(color as u64));
    let mesh = asset.doc.push(
        "meshes",
        json!({
            "name": name,
            "primitives": [{
                "attributes": Value::Object(attributes),
                "indices": index,
                "material": material,
                "mode": 4
            }]
        }),
    );
    Ok(asset.doc.push(
        "nodes",
        gjson::object([
            ("name", Value::from(name)),
            ("mesh", Value::from(mesh as u64)),
        ]),
    ))
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3;

    #[test]
    fn sphere_and_colours() {
        let (v, f) = unit_sphere();
        assert_eq!((v.len(), f.len()), (42, 80));
        assert!(v.iter().all(|p| (p.length() - 1.0).abs() < 1e-12));
        assert_eq!(color(1.0, 1.0, 3.0), SLOW_COLOR);
        assert_eq!(color(3.0, 1.0, 3.0), FAST_COLOR);
        assert!(color(2.0, 2.0, 2.0)[0] > SLOW_COLOR[0]);
    }

    #[test]
    fn beads_at_equal_times_in_world_space() {
        // 1 unit in the first second, 3 in the next; under a parent moved by (0, 10, 0) and
        // scaled by 2.
        let t = Track::linear(
            vec![0.0, 1.0, 2.0],
            vec![Vec3::ZERO, Vec3::X, Vec3::X * 4.0],
        )
        .unwrap();
        let parent = DMat4::from_scale_rotation_translation(
            DVec3::splat(2.0),
            glam::DQuat::IDENTITY,
            DVec3::new(0.0, 10.0, 0.0),
        );
        let b = along(&t, parent, DVec3::new(100.0, 0.0, 0.0), 5);
        assert_eq!(b.positions.len(), 5);
        assert!((b.positions[0] - DVec3::new(100.0, 10.0, 0.0)).length() < 1e-9);
        assert!((b.positions[4] - DVec3::new(108.0, 10.0, 0.0)).length() < 1e-9);
        assert!((b.speeds[1] - 2.0).abs() < 1e-6 && (b.speeds[3] - 6.0).abs() < 1e-6);
    }
}
