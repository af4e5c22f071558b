//! The node hierarchy of a document: parents, local and world transforms (rest pose).

use glam::{DMat4, DQuat, DVec3};
use serde_json::Value;

use crate::error::ErrorKind;
use crate::io::document::Document;
use crate::io::json;

/// Parents and local matrices of every node.
#[derive(Debug, Clone)]
pub(crate) struct Hierarchy {
    parent: Vec<Option<usize>>,
    local: Vec<DMat4>,
}

fn vec_of<const N: usize>(v: Option<&Value>, default: [f64; N]) -> Option<[f64; N]> {
    let Some(v) = v else { return Some(default) };
    let a = v.as_array()?;
    if a.len() != N {
        return None;
    }
    let mut out = default;
    for (o, x) in out.iter_mut().zip(a) {
        *o = x.as_f64().filter(|f| f.is_finite())?;
    }
    Some(out)
}

/// A node's local transform: its `matrix`, or `T · R · S` from `translation`, `rotation`,
/// `scale` (glTF 2.0 §3.5.3).
fn local_matrix(node: &Value) -> Option<DMat4> {
    if let Some(m) = node.get("matrix") {
        let m = vec_of::<16>(Some(m), [0.0; 16])?;
        return Some(DMat4::from_cols_array(&m));
    }
    let t = vec_of(node.get("translation"), [0.0, 0.0, 0.0])?;
    let r = vec_of(node.get("rotation"), [0.0, 0.0, 0.0, 1.0])?;
    let s = vec_of(node.get("scale"), [1.0, 1.0, 1.0])?;
    let q = DQuat::from_xyzw(r[0], r[1], r[2], r[3]);
    let q = if q.length_squared() > 0.0 {
        q.normalize()
    } else {
        DQuat::IDENTITY
    };
    Some(DMat4::from_scale_rotation_translation(
        DVec3::from(s),
        q,
        DVec3::from(t),
    ))
}

impl Hierarchy {
    /// Reads the nodes and their `children`.
    ///
    /// # Errors
    ///
    /// [`ErrorKind::NotGltf`] when a node is listed as a child twice, a child index is dangling,
    /// or a transform is malformed.
    pub(crate) fn new(doc: &Document) -> Result<Self, ErrorKind> {
        let count = doc.len("nodes");
        let mut parent = vec![None; count];
        let mut local = Vec::with_capacity(count);
        for (i, node) in doc.items("nodes").enumerate() {
            local.push(local_matrix(&node).ok_or_else(|| {
                ErrorKind::NotGltf(format!(
                    "node {i} has a malformed matrix, translation, rotation or scale"
                ))
            })?);
            for c in json::array(&node, "children") {
                let c = c
                    .as_u64()
                    .map(|c| c as usize)
                    .filter(|&c| c < count)
                    .ok_or_else(|| {
                        ErrorKind::NotGltf(format!("node {i} has a dangling child {c}"))
                    })?;
                if parent[c].is_some() || c == i {
                    return Err(ErrorKind::NotGltf(format!(
                        "node {c} has more than one parent"
                    )));
                }
                parent[c] = Some(i);
            }
        }
        let h = Hierarchy { parent, local };
        // A cycle would make every chain endless.
        for i in 0..h.parent.len() {
            if h.chain(i).len() > h.parent.len() {
                return Err(ErrorKind::NotGltf(format!("node {i} is its own ancestor")));
            }
        }
        Ok(h)
    }

    /// The node's parent.
    pub(crate) fn parent(&self, node: usize) -> Option<usize> {
        self.parent[node]
    }

    /// `node` and its ancestors, nearest first (stops after one more than the node count, so a
    /// cycle shows as an over-long chain).
    pub(crate) fn chain(&self, node: usize) -> Vec<usize> {
        let mut out = vec![node];
        let mut at = node;
        while let Some(p) = self.parent[at] {
            out.push(p);
            at = p;
            if out.len() > self.parent.len() {
                break;
            }
        }
        out
    }

    /// The node's world matrix in the rest pose.
    pub(crate) fn world(&self, node: usize) -> DMat4 {
        self.chain(node)
            .iter()
            .rev()
            .fold(DMat4::IDENTITY, |m, &n| m * self.local[n])
    }

    /// The world matrix of the node's parent (identity for a root).
    pub(crate) fn parent_world(&self, node: usize) -> DMat4 {
        self.parent(node).map_or(DMat4::IDENTITY, |p| self.world(p))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn world_matrices_compose_down_the_chain() {
        let doc = json!({ "nodes": [
            { "children": [1], "translation": [1, 0, 0], "scale": [2, 2, 2] },
            { "children": [2], "rotation": [0, 0, std::f64::consts::FRAC_1_SQRT_2, std::f64::consts::FRAC_1_SQRT_2] },
            { "translation": [1, 0, 0] }
        ]});
        let h = Hierarchy::new(&Document::from_value(doc)).unwrap();
        let p = h.world(2).transform_point3(DVec3::ZERO);
        // (1,0,0) rotated 90° about z is (0,1,0), scaled by 2, moved by (1,0,0).
        assert!((p - DVec3::new(1.0, 2.0, 0.0)).length() < 1e-12, "{p}");
        assert_eq!(h.chain(2), vec![2, 1, 0]);
        assert!(
            Hierarchy::new(&Document::from_value(
                json!({ "nodes": [{ "children": [1] }, { "children": [0] }] })
            ))
            .is_err()
        );
        assert!(
            Hierarchy::new(&Document::from_value(
                json!({ "nodes": [{ "children": [1] }, {}, { "children": [1] }] })
            ))
            .is_err()
        );
    }
}
