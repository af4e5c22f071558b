//! Cutting replaced data out of the buffers: the buffer views that only freed accessors read,
//! and their bytes, removed where no live view needs them, with every later offset shifted.

use std::collections::BTreeSet;
use std::ops::Range;

use serde_json::Value;

use super::buffer::Buffer;
use super::{Asset, json, refs};

/// Alignment kept for everything after a removed byte range (a multiple of every component
/// size and of the 16 bytes some extensions ask for).
pub(crate) const SHIFT_ALIGN: usize = 16;

/// The range fields of a buffer view, read without the rest of it.
#[derive(serde::Deserialize)]
struct ViewRange {
    buffer: Option<u64>,
    #[serde(rename = "byteOffset")]
    byte_offset: Option<u64>,
    #[serde(rename = "byteLength")]
    byte_length: Option<u64>,
}

/// `(buffer, bytes)` of every buffer view, `None` for one without a valid range.
type ViewRanges = Vec<Option<(usize, Range<usize>)>>;

/// A meshopt-compressed view's `(view, buffer, offset, length)` in its extension.
type Meshopt = (usize, usize, u64, u64);

/// Buffer views that only the `freed` accessors read, sorted.
pub(crate) fn free_views(asset: &Asset, freed: &[usize]) -> Vec<usize> {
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
pub(crate) fn cut_bytes(asset: &mut Asset, views: &[usize]) -> usize {
    if views.is_empty() {
        return 0;
    }
    let doc = &asset.doc;
    let all: ViewRanges = (0..doc.len("bufferViews"))
        .map(|i| {
            let v = doc.item_as::<ViewRange>("bufferViews", i)?;
            let (b, off) = (v.buffer? as usize, v.byte_offset.unwrap_or(0) as usize);
            Some((b, off..off.checked_add(v.byte_length? as usize)?))
        })
        .collect();
    let meshopt = refs::meshopt_ranges(doc);
    let buffers: BTreeSet<usize> = views
        .iter()
        .filter_map(|&v| all.get(v).cloned().flatten().map(|r| r.0))
        .collect();
    let shifts: Vec<(usize, Vec<Range<usize>>)> = buffers
        .into_iter()
        .filter(|&b| writable(asset, b))
        .map(|b| (b, cuts(asset, b, views, &all, &meshopt)))
        .filter(|(_, cut)| !cut.is_empty())
        .collect();
    let mut removed_total = 0;
    for (b, cut) in shifts {
        removed_total += cut.iter().map(|r| r.len()).sum::<usize>();
        remove(asset, b, &cut, &all, &meshopt);
    }
    removed_total
}

/// Whether buffer `b` is written anew (buffer 0, or a `data:` buffer) and has data.
fn writable(asset: &Asset, b: usize) -> bool {
    let rewritten = b == 0
        || asset
            .doc
            .item("buffers", b)
            .and_then(|x| x.get("uri").and_then(Value::as_str).map(str::to_string))
            .is_some_and(|u| u.starts_with("data:"));
    rewritten && asset.buffers.get(b).is_some_and(Option::is_some)
}

/// The byte ranges of buffer `b` to cut: those of the dead `views` that no other view (nor a
/// meshopt range) overlaps, merged, each shortened to a multiple of [`SHIFT_ALIGN`], within the
/// buffer.
fn cuts(
    asset: &Asset,
    b: usize,
    views: &[usize],
    all: &ViewRanges,
    meshopt: &[Meshopt],
) -> Vec<Range<usize>> {
    let dead: BTreeSet<usize> = views.iter().copied().collect();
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
    let cut: Vec<Range<usize>> = views
        .iter()
        .filter_map(|&v| all.get(v).cloned().flatten())
        .filter(|(vb, _)| *vb == b)
        .flat_map(|(_, r)| subtract(r, &live))
        .collect();
    let len = asset.buffers[b].as_ref().map_or(0, Buffer::len);
    merge(cut)
        .into_iter()
        .map(|r| r.start..r.start + (r.len() / SHIFT_ALIGN) * SHIFT_ALIGN)
        .filter(|r| !r.is_empty() && r.end <= len)
        .collect()
}

/// Removes the (sorted, disjoint) `cut` ranges from buffer `b` and shifts every offset into it
/// that moves (of views and of meshopt extensions), and its `byteLength`.
fn remove(
    asset: &mut Asset,
    b: usize,
    cut: &[Range<usize>],
    all: &ViewRanges,
    meshopt: &[Meshopt],
) {
    if let Some(Some(buf)) = asset.buffers.get_mut(b) {
        buf.remove(cut);
    }
    asset.dirty[b] = true;
    // Bytes removed before each cut's end, for a binary search per offset.
    let mut removed_before = Vec::with_capacity(cut.len());
    let mut total = 0;
    for r in cut {
        total += r.len();
        removed_before.push((r.end as u64, total as u64));
    }
    let shift = |off: u64| -> u64 {
        let i = removed_before.partition_point(|&(end, _)| end <= off);
        off - if i == 0 { 0 } else { removed_before[i - 1].1 }
    };
    let new_len = asset.buffers[b].as_ref().map_or(0, Buffer::len);
    // Only the views whose offsets move are parsed for editing.
    let meshopt_views: BTreeSet<usize> = meshopt.iter().filter(|m| m.1 == b).map(|m| m.0).collect();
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
