//! Placing new accessors in an asset, and dropping the data they replace.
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
use super::{Asset, accessor, json, refs};
use crate::error::ErrorKind;

/// The range fields of a buffer view, read without the rest of it.
#[derive(serde::Deserialize)]
struct ViewRange {
    buffer: Option<u64>,
    #[serde(rename = "byteOffset")]
    byte_offset: Option<u64>,
    #[serde(rename = "byteLength")]
    byte_length: Option<u64>,
}

/// Alignment kept for everything after a removed byte range (a multiple of every component
/// size and of the 16 bytes some extensions ask for).
const SHIFT_ALIGN: usize = 16;

/// A new `FLOAT` accessor to add, already encoded.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct NewAccessor {
    /// `"SCALAR"` or `"VEC3"`.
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

    /// A `VEC3` accessor of `values`.
    pub(crate) fn vec3s(values: impl ExactSizeIterator<Item = glam::Vec3>) -> Self {
        let count = values.len();
        let mut bytes = Vec::with_capacity(count * 12);
        for v in values {
            for c in v.to_array() {
                bytes.extend_from_slice(&c.to_le_bytes());
            }
        }
        NewAccessor {
            kind: "VEC3",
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
/// are reused.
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
    let accessor_count = asset.doc.len("accessors");
    let unknown = refs::unknown_extensions(&asset.doc);
    let mut freed: Vec<usize> = Vec::new();
    if !unknown.is_empty() {
        if !candidates.is_empty() {
            placed.notes.push(format!(
                "kept the replaced animation data ({} accessors) because the file uses extensions \
                 arcbake does not know, which might reference it: {}",
                candidates.len(),
                unknown.join(", ")
            ));
        }
    } else {
        let mut live = vec![0usize; accessor_count];
        refs::for_each_accessor_ref(&asset.doc, &rewritten, |i| {
            if let Some(c) = live.get_mut(i) {
                *c += 1;
            }
        });
        freed = candidates
            .iter()
            .copied()
            .filter(|&c| c < accessor_count && live[c] == 0)
            .take(new.len())
            .collect();
    }
    placed.freed_accessors = freed.len();
    let freed_views = free_views(asset, &freed);
    placed.freed_bytes = cut_bytes(asset, &freed_views);

    // Buffer 0 receives the new data.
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
    let mut padding = main.len().next_multiple_of(SHIFT_ALIGN) - main.len();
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

/// Buffer views that only the `freed` accessors read, sorted.
fn free_views(asset: &Asset, freed: &[usize]) -> Vec<usize> {
    if freed.is_empty() {
        return Vec::new();
    }
    let doc = &asset.doc;
    let views = doc.len("bufferViews");
    let freed_set: BTreeSet<usize> = freed.iter().copied().collect();
    let mut live = vec![0usize; views];
    let mut candidates = BTreeSet::new();
    for i in 0..doc.len("accessors") {
        for v in refs::accessor_views_of(doc, i) {
            if freed_set.contains(&i) {
                candidates.insert(v);
            } else if let Some(c) = live.get_mut(v) {
                *c += 1;
            }
        }
    }
    // Images and Draco primitives also hold view indices.
    refs::for_each_other_view_ref(doc, |i| {
        if let Some(c) = live.get_mut(i) {
            *c += 1;
        }
    });
    candidates
        .into_iter()
        .filter(|&v| v < views && live[v] == 0)
        .collect()
}

/// Cuts the bytes of `views` out of their buffers where no live view (or meshopt range) needs
/// them, shifting later offsets by multiples of [`SHIFT_ALIGN`]. Only buffers that are written
/// anew (buffer 0 and `data:` buffers) are cut. Returns the bytes removed.
fn cut_bytes(asset: &mut Asset, views: &[usize]) -> usize {
    if views.is_empty() {
        return 0;
    }
    let doc = &asset.doc;
    let all: Vec<Option<(usize, Range<usize>)>> = (0..doc.len("bufferViews"))
        .map(|i| {
            let v = doc.item_as::<ViewRange>("bufferViews", i)?;
            let (b, off) = (v.buffer? as usize, v.byte_offset.unwrap_or(0) as usize);
            Some((b, off..off.checked_add(v.byte_length? as usize)?))
        })
        .collect();
    let dead: BTreeSet<usize> = views.iter().copied().collect();
    let meshopt = refs::meshopt_ranges(doc);
    let mut removed_total = 0;
    let buffers: BTreeSet<usize> = views
        .iter()
        .filter_map(|&v| all.get(v).cloned().flatten().map(|r| r.0))
        .collect();
    let mut shifts: Vec<(usize, Vec<Range<usize>>)> = Vec::new();
    for b in buffers {
        let writable = b == 0
            || doc
                .item("buffers", b)
                .and_then(|x| x.get("uri").and_then(Value::as_str).map(str::to_string))
                .is_some_and(|u| u.starts_with("data:"));
        if !writable || asset.buffers.get(b).is_none_or(Option::is_none) {
            continue;
        }
        let mut live: Vec<Range<usize>> = all
            .iter()
            .enumerate()
            .filter(|(i, _)| !dead.contains(i))
            .filter_map(|(_, v)| v.clone())
            .filter(|(vb, _)| *vb == b)
            .map(|(_, r)| r)
            .collect();
        live.extend(
            meshopt
                .iter()
                .filter(|m| m.1 == b)
                .map(|m| m.2 as usize..(m.2 + m.3) as usize),
        );
        let live = merge(live);
        let mut cut: Vec<Range<usize>> = views
            .iter()
            .filter_map(|&v| all.get(v).cloned().flatten())
            .filter(|(vb, _)| *vb == b)
            .flat_map(|(_, r)| subtract(r, &live))
            .collect();
        cut = merge(cut)
            .into_iter()
            .map(|r| r.start..r.start + (r.len() / SHIFT_ALIGN) * SHIFT_ALIGN)
            .filter(|r| !r.is_empty())
            .collect();
        let len = asset.buffers[b].as_ref().map_or(0, Buffer::len);
        cut.retain(|r| r.end <= len);
        if cut.is_empty() {
            continue;
        }
        removed_total += cut.iter().map(|r| r.len()).sum::<usize>();
        shifts.push((b, cut));
    }
    for (b, cut) in shifts {
        if let Some(Some(buf)) = asset.buffers.get_mut(b) {
            buf.remove(&cut);
        }
        asset.dirty[b] = true;
        // Bytes removed before each cut's end, for a binary search per offset.
        let mut removed_before = Vec::with_capacity(cut.len());
        let mut total = 0;
        for r in &cut {
            total += r.len();
            removed_before.push((r.end as u64, total as u64));
        }
        let shift = |off: u64| -> u64 {
            let i = removed_before.partition_point(|&(end, _)| end <= off);
            off - if i == 0 { 0 } else { removed_before[i - 1].1 }
        };
        let new_len = asset.buffers[b].as_ref().map_or(0, Buffer::len);
        // Only the views whose offsets move are parsed for editing.
        let meshopt_views: BTreeSet<usize> =
            meshopt.iter().filter(|m| m.1 == b).map(|m| m.0).collect();
        let moving: Vec<usize> = all
            .iter()
            .enumerate()
            .filter(|(i, v)| {
                let own = v
                    .as_ref()
                    .is_some_and(|(vb, r)| *vb == b && shift(r.start as u64) != r.start as u64);
                own || meshopt_views.contains(i)
            })
            .map(|(i, _)| i)
            .collect();
        for i in moving {
            let v = asset.doc.item_mut("bufferViews", i).expect("listed above");
            if json::index_field(v, "buffer") == Some(b) {
                let off = json::u64_field(v, "byteOffset").unwrap_or(0);
                if off > 0 {
                    json::set(v, "byteOffset", Value::from(shift(off)));
                }
            }
            let ext = v
                .get_mut("extensions")
                .and_then(|e| e.get_mut("EXT_meshopt_compression"));
            if let Some(ext) = ext {
                if json::index_field(ext, "buffer") == Some(b) {
                    let off = json::u64_field(ext, "byteOffset").unwrap_or(0);
                    if off > 0 {
                        json::set(ext, "byteOffset", Value::from(shift(off)));
                    }
                }
            }
        }
        if let Some(buf) = asset.doc.item_mut("buffers", b) {
            json::set(buf, "byteLength", Value::from(new_len as u64));
        }
    }
    removed_total
}

/// `r` minus the union of `live`, which is sorted and disjoint (from [`merge`]).
fn subtract(r: Range<usize>, live: &[Range<usize>]) -> Vec<Range<usize>> {
    let mut out = Vec::new();
    let mut start = r.start;
    // The first live range that ends after r starts.
    let first = live.partition_point(|l| l.end <= r.start);
    for l in &live[first..] {
        if l.start >= r.end {
            break;
        }
        if l.start > start {
            out.push(start..l.start);
        }
        start = start.max(l.end);
    }
    if start < r.end {
        out.push(start..r.end);
    }
    out
}

/// Sorts and merges overlapping or touching ranges.
fn merge(mut ranges: Vec<Range<usize>>) -> Vec<Range<usize>> {
    ranges.sort_by_key(|r| r.start);
    let mut out: Vec<Range<usize>> = Vec::new();
    for r in ranges {
        match out.last_mut() {
            Some(last) if r.start <= last.end => last.end = last.end.max(r.end),
            _ => out.push(r),
        }
    }
    out
}

/// Removes the given (unreferenced) buffer views and renumbers every view reference.
fn drop_views(doc: &mut Document, dropped: &[usize]) {
    let mut sorted: Vec<usize> = dropped.to_vec();
    sorted.sort_unstable();
    let dropped: BTreeSet<usize> = sorted.iter().copied().collect();
    refs::renumber_views(doc, |i| i - sorted.partition_point(|&d| d < i));
    doc.retain("bufferViews", |i| !dropped.contains(&i));
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn range_arithmetic() {
        assert_eq!(subtract(0..10, &[2..4, 6..12]), vec![0..2, 4..6]);
        assert_eq!(subtract(5..10, &[0..2, 3..6, 12..14]), vec![6..10]);
        assert_eq!(subtract(5..10, &[]), vec![5..10]);
        assert_eq!(merge(vec![5..8, 0..2, 1..3, 8..9]), vec![0..3, 5..9]);
    }
}
