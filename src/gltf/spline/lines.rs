//! Line meshes as paths: a node whose mesh has a `LINE_STRIP` or `LINE_LOOP` primitive, or
//! `LINES` whose segments chain into one path (what Blender exports for curves), is a polyline
//! in the node's space.

use std::collections::BTreeMap;

use glam::DVec3;

use super::spline_err;
use crate::error::ErrorKind;
use crate::gltf::Asset;
use crate::gltf::accessor::ReadError;
use crate::gltf::cache::AccessorCache;
use crate::gltf::json;
use crate::text::short_number32;

/// The polyline a node's mesh draws, if its first line primitive makes one path:
/// `(vertices, closed)`.
pub(super) fn line_mesh(
    asset: &Asset,
    cache: &AccessorCache<'_>,
    node: usize,
) -> Result<Option<(Vec<DVec3>, bool)>, ErrorKind> {
    let doc = &asset.doc;
    let fail = |p: String| spline_err(doc, node, p);
    let Some(mesh) = doc
        .item("nodes", node)
        .and_then(|n| json::index_field(&n, "mesh"))
    else {
        return Ok(None);
    };
    let Some(mesh) = doc.item("meshes", mesh) else {
        return Err(fail(format!("mesh {mesh} does not exist")));
    };
    let Some(prim) = json::array(&mesh, "primitives")
        .iter()
        .find(|p| matches!(json::u64_field(p, "mode"), Some(1..=3)))
    else {
        return Ok(None);
    };
    let mode = json::u64_field(prim, "mode").expect("found by mode");
    let read = |i: usize, types: &[&str]| {
        cache.read(i, types).map_err(|e| match e {
            ReadError::Accessor(i, m) | ReadError::BufferView(i, m) | ReadError::Buffer(i, m) => {
                fail(format!("line mesh data ({i}): {m}"))
            }
        })
    };
    let position = prim
        .get("attributes")
        .and_then(|a| json::index_field(a, "POSITION"))
        .ok_or_else(|| fail("the line primitive has no POSITION".into()))?;
    let pos = read(position, &["VEC3"])?;
    let verts: Vec<DVec3> = pos
        .data
        .chunks_exact(3)
        .map(|c| DVec3::new(c[0].into(), c[1].into(), c[2].into()))
        .collect();
    let order: Vec<usize> = match json::index_field(prim, "indices") {
        None => (0..verts.len()).collect(),
        Some(i) => read(i, &["SCALAR"])?
            .data
            .iter()
            .map(|&f| {
                let i = f as usize;
                if f >= 0.0 && f.fract() == 0.0 && i < verts.len() {
                    Ok(i)
                } else {
                    Err(fail(format!(
                        "line index {} is not a vertex",
                        short_number32(f)
                    )))
                }
            })
            .collect::<Result<_, _>>()?,
    };
    let (walk, closed) = match mode {
        3 => (order, false),
        2 => (order, true),
        _ => chain_lines(&order).map_err(fail)?,
    };
    Ok(Some((walk.into_iter().map(|i| verts[i]).collect(), closed)))
}

/// Vertex order of `LINES` segments that chain into one path (or loop).
fn chain_lines(indices: &[usize]) -> Result<(Vec<usize>, bool), String> {
    if indices.len() < 2 || indices.len() % 2 != 0 {
        return Err("LINES need an even number of indices, at least two".into());
    }
    let mut adjacent: BTreeMap<usize, Vec<usize>> = BTreeMap::new();
    for pair in indices.chunks_exact(2) {
        adjacent.entry(pair[0]).or_default().push(pair[1]);
        adjacent.entry(pair[1]).or_default().push(pair[0]);
    }
    if adjacent.values().any(|a| a.len() > 2) {
        return Err("the LINES branch: a vertex joins more than two segments".into());
    }
    let ends: Vec<usize> = adjacent
        .iter()
        .filter(|(_, a)| a.len() == 1)
        .map(|(&v, _)| v)
        .collect();
    let closed = ends.is_empty();
    let start = if closed { indices[0] } else { ends[0] };
    let segments = indices.len() / 2;
    let mut walk = vec![start];
    let (mut prev, mut at) = (None, start);
    while walk.len() <= segments + 1 {
        let Some(&next) = adjacent[&at].iter().find(|&&v| Some(v) != prev) else {
            break;
        };
        if closed && next == start {
            break;
        }
        walk.push(next);
        prev = Some(at);
        at = next;
    }
    let used = if closed { walk.len() } else { walk.len() - 1 };
    if used != segments {
        return Err("the LINES do not chain into one path".into());
    }
    Ok((walk, closed))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lines_chain_in_any_order() {
        // Segments 2-3, 0-1, 1-2 given out of order chain into 0-1-2-3.
        let (walk, closed) = chain_lines(&[2, 3, 0, 1, 1, 2]).unwrap();
        assert!(!closed);
        assert!(
            walk == vec![0, 1, 2, 3] || walk == vec![3, 2, 1, 0],
            "{walk:?}"
        );
        let (walk, closed) = chain_lines(&[0, 1, 1, 2, 2, 0]).unwrap();
        assert!(closed);
        assert_eq!(walk.len(), 3);
        assert!(chain_lines(&[0, 1, 2, 3]).is_err(), "two pieces");
        assert!(chain_lines(&[0, 1, 0, 2, 0, 3]).is_err(), "a branch");
    }
}
