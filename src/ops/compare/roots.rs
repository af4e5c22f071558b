//! Copying scene roots: the original root becomes `<name> (before)`, and a copy of its whole
//! subtree, `<name> (after)`, is added beside it in every scene that shows it.
//!
//! The copies share what nodes reference (meshes, cameras, lights, materials through the
//! meshes): nothing but nodes, and skins whose joints are copied, is duplicated. A copied skin
//! lists the copied joints (joints outside the copied subtrees stay the originals) and shares
//! the original's `inverseBindMatrices` accessor. A copied root that is a skinned mesh is not
//! moved itself: its vertices follow the copied joints.

use std::collections::{BTreeMap, BTreeSet};

use glam::DVec3;
use serde_json::Value;

use super::options::ComparedRoot;
use crate::error::ErrorKind;
use crate::gltf::document::Document;
use crate::gltf::json;
use crate::gltf::scene::Hierarchy;

/// What [`copy_roots`] added.
#[derive(Clone, Debug, Default)]
pub(crate) struct Copied {
    /// Every copied node: original index → its copy's index.
    pub copy_of: BTreeMap<usize, usize>,
    /// The roots, in the order copied.
    pub roots: Vec<ComparedRoot>,
    /// The scenes that show each root (by original root index).
    pub scenes_of: BTreeMap<usize, Vec<usize>>,
}

/// The name a root is shown with: its own, or `node N`.
pub(crate) fn root_name(doc: &Document, node: usize) -> String {
    doc.name("nodes", node)
        .unwrap_or_else(|| format!("node {node}"))
}

/// The root above `node` (itself for a root).
pub(crate) fn root_of(h: &Hierarchy, node: usize) -> usize {
    let mut at = node;
    while let Some(p) = h.parent(at) {
        at = p;
    }
    at
}

fn indices(v: &Value, key: &str) -> Vec<usize> {
    json::array(v, key)
        .iter()
        .filter_map(Value::as_u64)
        .map(|i| i as usize)
        .collect()
}

/// `roots` and every root that must move with them because of skins: a skinned node and its
/// skin's joints (and `skeleton`) are copied together, so the copied mesh follows copied
/// joints. Sorted.
pub(crate) fn with_skin_partners(doc: &Document, h: &Hierarchy, roots: &[usize]) -> Vec<usize> {
    let nodes = doc.len("nodes");
    // Each skinned node with the roots of its joints.
    let mut groups: Vec<BTreeSet<usize>> = Vec::new();
    for n in 0..nodes {
        let Some(node) = doc.item_pick("nodes", n, &["skin"]) else {
            continue;
        };
        let Some(s) = json::index_field(&node, "skin") else {
            continue;
        };
        let Some(skin) = doc.item_pick("skins", s, &["joints", "skeleton"]) else {
            continue;
        };
        let mut group = BTreeSet::from([root_of(h, n)]);
        let skeleton = json::index_field(&skin, "skeleton");
        for j in indices(&skin, "joints").into_iter().chain(skeleton) {
            if j < nodes {
                group.insert(root_of(h, j));
            }
        }
        groups.push(group);
    }
    let mut out: BTreeSet<usize> = roots.iter().copied().collect();
    loop {
        let before = out.len();
        for g in &groups {
            if g.iter().any(|r| out.contains(r)) {
                out.extend(g.iter().copied());
            }
        }
        if out.len() == before {
            return out.into_iter().collect();
        }
    }
}

/// Every node of the subtree of `root`, parents before children.
fn subtree(doc: &Document, root: usize) -> Vec<usize> {
    let mut out = Vec::new();
    let mut stack = vec![root];
    while let Some(n) = stack.pop() {
        out.push(n);
        if let Some(node) = doc.item_pick("nodes", n, &["children"]) {
            let mut kids = indices(&node, "children");
            kids.reverse();
            stack.extend(kids);
        }
    }
    out
}

/// `node`'s transform moved by `offset` in its parent's space (a root's parent space is the
/// world): its `matrix`'s translation column, or its `translation`.
fn move_by(node: &mut Value, offset: DVec3) {
    let number = |x: f64| Value::from(x);
    if let Some(m) = node.get_mut("matrix").and_then(Value::as_array_mut) {
        if m.len() == 16 {
            for (i, o) in [12, 13, 14].into_iter().zip(offset.to_array()) {
                let v = m[i].as_f64().unwrap_or(0.0);
                m[i] = number(v + o);
            }
        }
        return;
    }
    let t = node
        .get("translation")
        .and_then(Value::as_array)
        .filter(|a| a.len() == 3)
        .map(|a| [0, 1, 2].map(|i| a[i].as_f64().unwrap_or(0.0)))
        .unwrap_or([0.0; 3]);
    let moved = DVec3::from(t) + offset;
    json::set(
        node,
        "translation",
        Value::Array(moved.to_array().into_iter().map(number).collect()),
    );
}

/// Copies the subtree of every root in `roots` (sorted, each a root of `h`) as the module
/// says, renames the originals, moves each copy by `offset` and lists it in the scenes that
/// list its original.
///
/// # Errors
///
/// [`ErrorKind::NotGltf`] when a node is not an object or a skin is missing.
pub(crate) fn copy_roots(
    doc: &mut Document,
    roots: &[usize],
    offset: DVec3,
) -> Result<Copied, ErrorKind> {
    let mut copied = Copied::default();
    let mut order = Vec::new();
    for &r in roots {
        order.extend(subtree(doc, r));
    }
    let base = doc.len("nodes");
    for (k, &n) in order.iter().enumerate() {
        copied.copy_of.insert(n, base + k);
    }
    let root_set: BTreeSet<usize> = roots.iter().copied().collect();
    let mut skin_copies: BTreeMap<usize, usize> = BTreeMap::new();
    for &n in &order {
        let mut node = doc
            .item("nodes", n)
            .ok_or_else(|| ErrorKind::NotGltf(format!("node {n} is not an object")))?
            .into_owned();
        let kids: Vec<Value> = indices(&node, "children")
            .into_iter()
            .map(|c| Value::from(copied.copy_of[&c] as u64))
            .collect();
        if !kids.is_empty() {
            json::set(&mut node, "children", Value::Array(kids));
        }
        if let Some(s) = json::index_field(&node, "skin") {
            let copy = match skin_copies.get(&s) {
                Some(&c) => c,
                None => {
                    let c = copy_skin(doc, s, &copied.copy_of)?;
                    skin_copies.insert(s, c);
                    c
                }
            };
            json::set(&mut node, "skin", Value::from(copy as u64));
        }
        if root_set.contains(&n) {
            let name = root_name(doc, n);
            json::set(&mut node, "name", Value::from(format!("{name} (after)")));
            // A skinned mesh follows its joints, whatever its own transform (glTF 2.0 §3.7.3).
            if node.get("skin").is_none() {
                move_by(&mut node, offset);
            }
        }
        let at = doc.push("nodes", node);
        debug_assert_eq!(at, copied.copy_of[&n]);
    }
    for &r in roots {
        let name = root_name(doc, r);
        let node = doc
            .item_mut("nodes", r)
            .ok_or_else(|| ErrorKind::NotGltf(format!("node {r} is not an object")))?;
        json::set(node, "name", Value::from(format!("{name} (before)")));
        copied.roots.push(ComparedRoot {
            name,
            before: r,
            after: copied.copy_of[&r],
        });
    }
    for s in 0..doc.len("scenes") {
        let listed: Vec<usize> = doc
            .item_pick("scenes", s, &["nodes"])
            .map(|v| indices(&v, "nodes"))
            .unwrap_or_default();
        let shown: Vec<usize> = roots
            .iter()
            .copied()
            .filter(|r| listed.contains(r))
            .collect();
        if shown.is_empty() {
            continue;
        }
        let scene = doc.item_mut("scenes", s).expect("listed above");
        let nodes = json::array_mut(scene, "nodes");
        for r in shown {
            nodes.push(Value::from(copied.copy_of[&r] as u64));
            copied.scenes_of.entry(r).or_default().push(s);
        }
    }
    Ok(copied)
}

/// Adds a copy of skin `s` whose joints and skeleton are the copies where they were copied,
/// sharing its inverse bind matrices; returns its index (`s` itself when no joint was copied).
fn copy_skin(
    doc: &mut Document,
    s: usize,
    copy_of: &BTreeMap<usize, usize>,
) -> Result<usize, ErrorKind> {
    let mut skin = doc
        .item("skins", s)
        .ok_or_else(|| ErrorKind::NotGltf(format!("skin {s} does not exist")))?
        .into_owned();
    let joints = indices(&skin, "joints");
    let skeleton = json::index_field(&skin, "skeleton");
    if !joints
        .iter()
        .chain(skeleton.iter())
        .any(|j| copy_of.contains_key(j))
    {
        return Ok(s);
    }
    let mapped = |j: usize| Value::from(copy_of.get(&j).copied().unwrap_or(j) as u64);
    json::set(
        &mut skin,
        "joints",
        Value::Array(joints.into_iter().map(mapped).collect()),
    );
    if let Some(k) = skeleton {
        json::set(&mut skin, "skeleton", mapped(k));
    }
    if let Some(name) = skin.get("name").and_then(Value::as_str) {
        let name = format!("{name} (after)");
        json::set(&mut skin, "name", Value::from(name));
    }
    Ok(doc.push("skins", skin))
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn copies_a_skinned_subtree_with_its_own_skin() {
        let mut doc = Document::from_value(json!({
            "scenes": [{ "nodes": [0, 3] }],
            "nodes": [
                { "name": "Rig", "children": [1, 2], "translation": [1, 0, 0] },
                { "name": "Hip", "children": [] },
                { "name": "Body", "mesh": 0, "skin": 0 },
                { "name": "Ground", "mesh": 0 }
            ],
            "skins": [{ "name": "S", "joints": [1], "skeleton": 1, "inverseBindMatrices": 0 }],
            "meshes": [{ "primitives": [] }]
        }));
        let h = Hierarchy::new(&doc).unwrap();
        assert_eq!(with_skin_partners(&doc, &h, &[0]), vec![0]);
        let c = copy_roots(&mut doc, &[0], DVec3::new(5.0, 0.0, 0.0)).unwrap();
        assert_eq!(c.copy_of, BTreeMap::from([(0, 4), (1, 5), (2, 6)]));
        let v = doc.to_value();
        assert_eq!(v["nodes"][0]["name"], "Rig (before)");
        assert_eq!(v["nodes"][4]["name"], "Rig (after)");
        assert_eq!(v["nodes"][4]["children"], json!([5, 6]));
        assert_eq!(v["nodes"][4]["translation"], json!([6.0, 0.0, 0.0]));
        assert_eq!(v["nodes"][6]["mesh"], 0, "meshes are shared");
        assert_eq!(v["nodes"][6]["skin"], 1);
        assert_eq!(
            v["skins"][1],
            json!({ "name": "S (after)", "joints": [5], "skeleton": 5, "inverseBindMatrices": 0 })
        );
        assert_eq!(v["scenes"][0]["nodes"], json!([0, 3, 4]));
        assert_eq!(v["nodes"].as_array().unwrap().len(), 7);
    }

    #[test]
    fn a_skinned_mesh_under_another_root_comes_along() {
        let doc = Document::from_value(json!({
            "nodes": [
                { "name": "Armature", "children": [1] },
                { "name": "Hip" },
                { "name": "Body", "mesh": 0, "skin": 0 }
            ],
            "skins": [{ "joints": [1] }],
        }));
        let h = Hierarchy::new(&doc).unwrap();
        assert_eq!(with_skin_partners(&doc, &h, &[0]), vec![0, 2]);
        assert_eq!(with_skin_partners(&doc, &h, &[2]), vec![0, 2]);
    }
}
