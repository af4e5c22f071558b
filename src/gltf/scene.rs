//! The node hierarchy of a document: parents, local and world transforms (rest pose).

use glam::{DMat4, DQuat, DVec3};
use serde_json::Value;

use crate::error::ErrorKind;
use crate::gltf::document::Document;
use crate::gltf::json;

/// Parents and local and world matrices of every node.
/// The parent of every node and an order from the roots down, checked: no node is a child
/// twice, no child index dangles, no node is its own ancestor. Transforms are not read.
#[derive(Debug, Clone)]
pub(crate) struct Links {
    parent: Vec<Option<usize>>,
    /// Every node, each after its parent.
    order: Vec<usize>,
}

/// The node hierarchy with every node's world matrix in the rest pose.
#[derive(Debug, Clone)]
pub(crate) struct Hierarchy {
    links: Links,
    world: Vec<DMat4>,
}

impl std::ops::Deref for Hierarchy {
    type Target = Links;
    fn deref(&self) -> &Links {
        &self.links
    }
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

impl Links {
    /// Reads every node's `children` (only those), in time linear in the number of nodes and
    /// children (a chain of 300,000 nodes takes milliseconds).
    ///
    /// # Errors
    ///
    /// [`ErrorKind::NotGltf`] when a node is listed as a child twice, a child index is dangling
    /// or a node is its own ancestor.
    pub(crate) fn new(doc: &Document) -> Result<Self, ErrorKind> {
        let count = doc.len("nodes");
        let mut parent = vec![None; count];
        for i in 0..count {
            let Some(node) = doc.item_pick("nodes", i, &["children"]) else {
                continue;
            };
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
        // From the roots down, each node once: a node never reached is on a cycle (each node
        // has at most one parent, so a cycle has no root above it).
        let mut children: Vec<Vec<usize>> = vec![Vec::new(); count];
        for (c, p) in parent.iter().enumerate() {
            if let Some(p) = *p {
                children[p].push(c);
            }
        }
        let mut reached = vec![false; count];
        let mut order = Vec::with_capacity(count);
        let mut stack: Vec<usize> = (0..count).filter(|&i| parent[i].is_none()).collect();
        while let Some(n) = stack.pop() {
            reached[n] = true;
            order.push(n);
            stack.extend(children[n].iter().copied());
        }
        if let Some(i) = reached.iter().position(|r| !r) {
            return Err(ErrorKind::NotGltf(format!("node {i} is its own ancestor")));
        }
        Ok(Links { parent, order })
    }

    /// The node's parent.
    pub(crate) fn parent(&self, node: usize) -> Option<usize> {
        self.parent[node]
    }

    /// Whether `ancestor` is `node` or one of its ancestors.
    pub(crate) fn is_ancestor_or_self(&self, ancestor: usize, node: usize) -> bool {
        let mut at = Some(node);
        while let Some(n) = at {
            if n == ancestor {
                return true;
            }
            at = self.parent[n];
        }
        false
    }

    /// For every node, the nearest of itself and its ancestors for which `marked` is true, found
    /// in one pass from the roots down.
    pub(crate) fn nearest_marked(&self, marked: &[bool]) -> Vec<Option<usize>> {
        let mut out = vec![None; self.parent.len()];
        for &n in &self.order {
            out[n] = if marked.get(n).copied().unwrap_or(false) {
                Some(n)
            } else {
                self.parent[n].and_then(|p| out[p])
            };
        }
        out
    }
}

impl Hierarchy {
    /// Reads the nodes' `children` (see [`Links::new`]) and transforms, and composes every
    /// world matrix, in time linear in the number of nodes and children.
    ///
    /// # Errors
    ///
    /// As [`Links::new`], and [`ErrorKind::NotGltf`] when a transform is malformed.
    pub(crate) fn new(doc: &Document) -> Result<Self, ErrorKind> {
        let links = Links::new(doc)?;
        let mut local = Vec::with_capacity(links.parent.len());
        for (i, node) in doc.items("nodes").enumerate() {
            local.push(local_matrix(&node).ok_or_else(|| {
                ErrorKind::NotGltf(format!(
                    "node {i} has a malformed matrix, translation, rotation or scale"
                ))
            })?);
        }
        let mut world = vec![DMat4::IDENTITY; local.len()];
        for &n in &links.order {
            world[n] = links.parent[n].map_or(DMat4::IDENTITY, |p| world[p]) * local[n];
        }
        Ok(Hierarchy { links, world })
    }

    /// The node's world matrix in the rest pose.
    pub(crate) fn world(&self, node: usize) -> DMat4 {
        self.world[node]
    }

    /// The world matrix of the node's parent (identity for a root).
    pub(crate) fn parent_world(&self, node: usize) -> DMat4 {
        self.parent(node).map_or(DMat4::IDENTITY, |p| self.world(p))
    }
}

/// Whether each node is a joint of any skin (`skins[*].joints`; indices out of range ignored).
pub(crate) fn skin_joints(doc: &Document) -> Vec<bool> {
    let mut out = vec![false; doc.len("nodes")];
    for skin in doc.items("skins") {
        for j in json::array(&skin, "joints") {
            if let Some(slot) = j.as_u64().and_then(|j| out.get_mut(j as usize)) {
                *slot = true;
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
        assert!(h.is_ancestor_or_self(0, 2) && h.is_ancestor_or_self(2, 2));
        assert!(!h.is_ancestor_or_self(2, 0));
        let marked = h.nearest_marked(&[false, true, false]);
        assert_eq!(marked, vec![None, Some(1), Some(1)]);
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
