//! The scene's extent in world space (rest pose), to place the `(after)` copies beside it.

use glam::{DMat4, DVec3};
use serde_json::Value;

use crate::gltf::document::Document;
use crate::gltf::json;
use crate::gltf::scene::Hierarchy;

/// An axis-aligned box, empty until a point is added.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Bounds {
    pub min: DVec3,
    pub max: DVec3,
}

impl Default for Bounds {
    fn default() -> Self {
        Bounds {
            min: DVec3::splat(f64::INFINITY),
            max: DVec3::splat(f64::NEG_INFINITY),
        }
    }
}

impl Bounds {
    /// Grows the box to hold `p` (points that are not finite are ignored).
    pub(crate) fn add(&mut self, p: DVec3) {
        if p.is_finite() {
            self.min = self.min.min(p);
            self.max = self.max.max(p);
        }
    }

    /// Whether no point was added.
    pub(crate) fn is_empty(&self) -> bool {
        !(self.min.x <= self.max.x)
    }

    /// Edge lengths (zero when empty).
    pub(crate) fn size(&self) -> DVec3 {
        if self.is_empty() {
            DVec3::ZERO
        } else {
            self.max - self.min
        }
    }

    /// The box's diagonal length (zero when empty).
    pub(crate) fn diagonal(&self) -> f64 {
        self.size().length()
    }
}

/// The offset that puts a copy beside the scene: along +X by the box's width plus a margin of
/// a fifth of it (of its largest edge when it has no width; 1 when it has no size at all).
pub(crate) fn side_offset(b: &Bounds) -> DVec3 {
    let size = b.size();
    let width = size.x;
    let margin = if width > 0.0 {
        0.2 * width
    } else {
        0.2 * size.max_element()
    };
    let x = width + margin;
    DVec3::new(if x.is_finite() && x > 0.0 { x } else { 1.0 }, 0.0, 0.0)
}

/// The nodes the scenes show (every node reachable from a scene's roots), or every node when
/// the document has no scenes.
fn shown_nodes(doc: &Document) -> Vec<usize> {
    let count = doc.len("nodes");
    if doc.len("scenes") == 0 {
        return (0..count).collect();
    }
    let mut seen = vec![false; count];
    let mut stack: Vec<usize> = doc
        .items("scenes")
        .flat_map(|s| {
            json::array(&s, "nodes")
                .iter()
                .filter_map(Value::as_u64)
                .collect::<Vec<_>>()
        })
        .map(|n| n as usize)
        .filter(|&n| n < count)
        .collect();
    let mut out = Vec::new();
    while let Some(n) = stack.pop() {
        if std::mem::replace(&mut seen[n], true) {
            continue;
        }
        out.push(n);
        if let Some(node) = doc.item_pick("nodes", n, &["children"]) {
            stack.extend(
                json::array(&node, "children")
                    .iter()
                    .filter_map(Value::as_u64)
                    .map(|c| c as usize)
                    .filter(|&c| c < count),
            );
        }
    }
    out
}

/// The corners of accessor `index`'s `min`/`max` box, if it has a three-component one.
fn accessor_box(doc: &Document, index: usize) -> Option<[DVec3; 2]> {
    let acc = doc.item_pick("accessors", index, &["min", "max"])?;
    let read = |key: &str| -> Option<DVec3> {
        let a = json::array(&acc, key);
        if a.len() != 3 {
            return None;
        }
        Some(DVec3::new(a[0].as_f64()?, a[1].as_f64()?, a[2].as_f64()?))
    };
    Some([read("min")?, read("max")?])
}

/// Adds the eight corners of `b` through `m`.
fn add_box(out: &mut Bounds, m: DMat4, [lo, hi]: [DVec3; 2]) {
    for i in 0..8 {
        let c = DVec3::new(
            if i & 1 == 0 { lo.x } else { hi.x },
            if i & 2 == 0 { lo.y } else { hi.y },
            if i & 4 == 0 { lo.z } else { hi.z },
        );
        out.add(m.transform_point3(c));
    }
}

/// The world-space box of what the scenes show in the rest pose: every mesh's `POSITION`
/// bounds (`min`/`max`) through its node's world matrix, and for skinned meshes also the
/// joints' positions (their vertices follow the joints).
pub(crate) fn scene_bounds(doc: &Document, h: &Hierarchy) -> Bounds {
    let mut out = Bounds::default();
    for n in shown_nodes(doc) {
        let Some(node) = doc.item_pick("nodes", n, &["mesh", "skin"]) else {
            continue;
        };
        let world = h.world(n);
        if let Some(m) = json::index_field(&node, "mesh") {
            if let Some(mesh) = doc.item_pick("meshes", m, &["primitives"]) {
                for prim in json::array(&mesh, "primitives") {
                    let position = prim
                        .get("attributes")
                        .and_then(|a| json::index_field(a, "POSITION"));
                    if let Some(b) = position.and_then(|p| accessor_box(doc, p)) {
                        add_box(&mut out, world, b);
                    }
                }
            }
        }
        if let Some(s) = json::index_field(&node, "skin") {
            if let Some(skin) = doc.item_pick("skins", s, &["joints"]) {
                for j in json::array(&skin, "joints")
                    .iter()
                    .filter_map(Value::as_u64)
                {
                    if (j as usize) < doc.len("nodes") {
                        out.add(h.world(j as usize).transform_point3(DVec3::ZERO));
                    }
                }
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn bounds_of_a_moved_box_and_the_offset_beside_it() {
        let doc = Document::from_value(json!({
            "scenes": [{ "nodes": [0] }],
            "nodes": [
                { "children": [1], "translation": [10, 0, 0] },
                { "mesh": 0, "scale": [2, 1, 1] },
                { "mesh": 0, "translation": [100, 0, 0] }
            ],
            "meshes": [{ "primitives": [{ "attributes": { "POSITION": 0 } }] }],
            "accessors": [{ "count": 2, "type": "VEC3", "componentType": 5126,
                            "min": [-1, -1, -1], "max": [1, 1, 1] }]
        }));
        let h = Hierarchy::new(&doc).unwrap();
        let b = scene_bounds(&doc, &h);
        // Node 2 is in no scene: it does not count.
        assert_eq!(b.min, DVec3::new(8.0, -1.0, -1.0));
        assert_eq!(b.max, DVec3::new(12.0, 1.0, 1.0));
        assert_eq!(side_offset(&b), DVec3::new(4.8, 0.0, 0.0));
        assert_eq!(side_offset(&Bounds::default()), DVec3::X);
        let mut flat = Bounds::default();
        flat.add(DVec3::ZERO);
        flat.add(DVec3::new(0.0, 5.0, 0.0));
        assert_eq!(side_offset(&flat), DVec3::new(1.0, 0.0, 0.0));
    }
}
