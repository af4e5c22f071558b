//! Placing new accessors in an asset, and reusing the slots of the data they replace.
//!
//! New animation data goes at the end of buffer 0, one buffer view per accessor. An accessor
//! that only replaced samplers referenced becomes free: its index is reused for a new accessor,
//! so no reference anywhere else in the file is renumbered (meshes and skins keep their exact
//! JSON). Buffer views that only free accessors read are reused the same way, and their bytes
//! are cut out of buffer 0 (or of a `data:` buffer) where no live view overlaps them. In a file
//! with extensions this tool does not know, nothing is freed: such an extension may point at
//! the old data, so it is kept and a note says so.

use std::collections::BTreeSet;
use std::ops::Range;

use serde_json::Value;

use super::buffer::Buffer;
use super::document::Document;
use super::{Asset, accessor, cut, json, refs, shed};
use crate::error::ErrorKind;

/// A new `FLOAT` accessor to add, already encoded.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct NewAccessor {
    /// `"SCALAR"`, `"VEC3"` or `"VEC4"`.
    pub kind: &'static str,
    /// Number of elements.
    pub count: usize,
    /// The elements as little-endian `f32`s.
    pub bytes: Vec<u8>,
    /// `min`/`max`, written for animation inputs.
    pub bounds: Option<(f32, f32)>,
}

impl NewAccessor {
    /// A `SCALAR` accessor of `values`, with their first and last as `min`/`max` (for
    /// increasing times).
    pub(crate) fn times(values: &[f32]) -> Self {
        NewAccessor {
            kind: "SCALAR",
            count: values.len(),
            bytes: accessor::encode(values),
            bounds: values.first().zip(values.last()).map(|(a, b)| (*a, *b)),
        }
    }

    /// A `FLOAT` accessor of `kind` (`SCALAR`, `VEC2`, `VEC3` or `VEC4`) holding `values` flat,
    /// `count` elements.
    pub(crate) fn floats(kind: &'static str, count: usize, values: &[f32]) -> Self {
        NewAccessor {
            kind,
            count,
            bytes: accessor::encode(values),
            bounds: None,
        }
    }

    /// A `VEC3` accessor of `values`.
    pub(crate) fn vec3s(values: impl ExactSizeIterator<Item = glam::Vec3>) -> Self {
        let count = values.len();
        // Written in place, element by element (a loop the compiler can vectorize).
        let mut bytes = vec![0; count * 12];
        for (element, v) in bytes.chunks_exact_mut(12).zip(values) {
            element[..4].copy_from_slice(&v.x.to_le_bytes());
            element[4..8].copy_from_slice(&v.y.to_le_bytes());
            element[8..].copy_from_slice(&v.z.to_le_bytes());
        }
        NewAccessor {
            kind: "VEC3",
            count,
            bytes,
            bounds: None,
        }
    }
}

impl NewAccessor {
    /// A `VEC4` accessor of `values` (rotations as `x, y, z, w`).
    pub(crate) fn vec4s(values: impl ExactSizeIterator<Item = glam::Vec4>) -> Self {
        let count = values.len();
        let mut bytes = Vec::with_capacity(count * 16);
        for v in values {
            for c in v.to_array() {
                bytes.extend_from_slice(&c.to_le_bytes());
            }
        }
        NewAccessor {
            kind: "VEC4",
            count,
            bytes,
            bounds: None,
        }
    }
}

/// Where the new accessors went, and what was noticed.
#[derive(Debug, Default)]
pub(crate) struct Placed {
    pub indices: Vec<usize>,
    pub freed_accessors: usize,
    pub freed_bytes: usize,
    pub notes: Vec<String>,
}

/// Adds `new` accessors. `candidates` are accessors that the samplers being rewritten in place
/// (those with `rewritten(animation, sampler)`) referenced; the ones nothing else references
/// are reused, with their buffer views, and their bytes cut out ([`cut::cut_bytes`]).
///
/// # Errors
///
/// [`ErrorKind::Unsupported`] when buffer 0 has no data to append to.
pub(crate) fn place(
    asset: &mut Asset,
    new: Vec<NewAccessor>,
    candidates: &BTreeSet<usize>,
    rewritten: impl Fn(usize, usize) -> bool,
) -> Result<Placed, ErrorKind> {
    let mut placed = Placed::default();
    if new.is_empty() {
        return Ok(placed);
    }
    let freed = reusable(asset, candidates, &rewritten, new.len(), &mut placed.notes);
    placed.freed_accessors = freed.len();
    let freed_views = cut::free_views(asset, &freed);
    placed.freed_bytes = cut::cut_bytes(asset, &freed_views);
    // With the replaced data cut out, the file's bytes may be mostly unused: let go of them
    // before the new data is added.
    shed::shed(asset);
    let (ranges, meta) = append_to_buffer_0(asset, new)?;
    let mut view_slots = freed_views.iter().copied();
    let mut accessor_slots = freed.iter().copied();
    for ((kind, count, bounds), range) in meta.into_iter().zip(ranges) {
        let view = json::object([
            ("buffer", Value::from(0)),
            ("byteOffset", Value::from(range.start as u64)),
            ("byteLength", Value::from(range.len() as u64)),
        ]);
        let view_index = put(&mut asset.doc, "bufferViews", view_slots.next(), view);
        let mut acc = json::object([
            ("bufferView", Value::from(view_index as u64)),
            ("componentType", Value::from(accessor::FLOAT)),
            ("count", Value::from(count as u64)),
            ("type", Value::from(kind)),
        ]);
        if let Some((min, max)) = bounds {
            json::set(&mut acc, "min", Value::Array(vec![json::f32_number(min)]));
            json::set(&mut acc, "max", Value::Array(vec![json::f32_number(max)]));
        }
        placed
            .indices
            .push(put(&mut asset.doc, "accessors", accessor_slots.next(), acc));
    }
    // Views freed beyond what the new data needs: drop them and renumber view references.
    let leftover: Vec<usize> = view_slots.collect();
    if !leftover.is_empty() {
        drop_views(&mut asset.doc, &leftover);
    }
    Ok(placed)
}

/// The `candidates` nothing references any more once the `rewritten` samplers let go of them
/// (at most `wanted` of them), to be reused; none in a file with extensions this tool does not
/// know, which might reference them (a note in `notes` says so).
fn reusable(
    asset: &Asset,
    candidates: &BTreeSet<usize>,
    rewritten: &impl Fn(usize, usize) -> bool,
    wanted: usize,
    notes: &mut Vec<String>,
) -> Vec<usize> {
    let accessor_count = asset.doc.len("accessors");
    let unknown = refs::unknown_extensions(&asset.doc);
    if !unknown.is_empty() {
        if !candidates.is_empty() {
            notes.push(format!(
                "kept the replaced animation data ({} accessors) because the file uses extensions \
                 arcbake does not know, which might reference it: {}",
                candidates.len(),
                unknown.join(", ")
            ));
        }
        return Vec::new();
    }
    let mut live = vec![0usize; accessor_count];
    refs::for_each_accessor_ref(&asset.doc, rewritten, |i| {
        if let Some(c) = live.get_mut(i) {
            *c += 1;
        }
    });
    candidates
        .iter()
        .copied()
        .filter(|&c| c < accessor_count && live[c] == 0)
        .take(wanted)
        .collect()
}

/// What an accessor's JSON says besides its view: type, count and bounds.
type Meta = (&'static str, usize, Option<(f32, f32)>);

/// Appends the bytes of every `new` accessor to buffer 0 (created if the file has no buffer),
/// the first aligned to [`cut::SHIFT_ALIGN`], and returns where each went and what its accessor
/// says.
fn append_to_buffer_0(
    asset: &mut Asset,
    new: Vec<NewAccessor>,
) -> Result<(Vec<Range<usize>>, Vec<Meta>), ErrorKind> {
    if asset.doc.len("buffers") == 0 {
        asset
            .doc
            .push("buffers", json::object([("byteLength", Value::from(0))]));
        asset.buffers.push(Some(Buffer::default()));
        asset.dirty.push(true);
    }
    let Some(main) = asset.buffers[0].as_mut() else {
        return Err(ErrorKind::Unsupported(
            "buffer 0 has no data (no uri and no GLB BIN chunk), so new animation data has \
             nowhere to go"
                .into(),
        ));
    };
    // Each accessor's bytes become a piece of buffer 0 as they are (every length is a multiple
    // of 4, so each stays aligned for its floats).
    let mut padding = main.len().next_multiple_of(cut::SHIFT_ALIGN) - main.len();
    let mut ranges = Vec::with_capacity(new.len());
    let mut meta = Vec::with_capacity(new.len());
    for n in new {
        let len = n.bytes.len();
        let start = main.append(padding, n.bytes);
        padding = 0;
        ranges.push(start..start + len);
        meta.push((n.kind, n.count, n.bounds));
    }
    asset.dirty[0] = true;
    let main_len = main.len();
    json::set(
        asset.doc.item_mut("buffers", 0).expect("buffer 0 exists"),
        "byteLength",
        Value::from(main_len as u64),
    );
    Ok((ranges, meta))
}

/// Puts `value` at `slot` of `doc[key]`, or at its end; returns the index.
fn put(doc: &mut Document, key: &str, slot: Option<usize>, value: Value) -> usize {
    match slot {
        Some(i) => {
            doc.replace(key, i, value);
            i
        }
        None => doc.push(key, value),
    }
}

/// Removes the given (unreferenced) buffer views and renumbers every view reference.
fn drop_views(doc: &mut Document, dropped: &[usize]) {
    let mut sorted: Vec<usize> = dropped.to_vec();
    sorted.sort_unstable();
    let dropped: BTreeSet<usize> = sorted.iter().copied().collect();
    refs::renumber_views(doc, |i| i - sorted.partition_point(|&d| d < i));
    doc.retain("bufferViews", |i| !dropped.contains(&i));
}
