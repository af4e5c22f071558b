//! Structural checks of buffer views and accessors, done once when a file is loaded.
//!
//! Every buffer view must lie inside its buffer and every accessor inside its buffer view (as
//! glTF 2.0 §3.6.2 requires), whatever uses them: a file that breaks this is refused with the
//! object at fault, rather than passed through half-read. Buffers without data (a `uri`-less
//! buffer beyond the GLB one, as `EXT_meshopt_compression` fallbacks are) are not range-checked.

use rayon::prelude::*;
use serde_json::Value;
use serde_json::value::RawValue;

use super::buffer::Buffer;
use super::document::{Document, members};
use super::json;
use crate::error::ErrorKind;

/// Bytes per element of an accessor, with the column padding matrices of 1- and 2-byte
/// components get (§3.6.2.4).
fn element_size(kind: &str, component: u64) -> Option<u64> {
    let size = match component {
        5120 | 5121 => 1,
        5122 | 5123 => 2,
        5125 | 5126 => 4,
        _ => return None,
    };
    Some(match (kind, size) {
        ("SCALAR", s) => s,
        ("VEC2", s) => 2 * s,
        ("VEC3", s) => 3 * s,
        ("VEC4", s) => 4 * s,
        ("MAT2", 1) => 8,
        ("MAT2", s) => 4 * s,
        ("MAT3", 1) => 12,
        ("MAT3", 2) => 24,
        ("MAT3", s) => 9 * s,
        ("MAT4", s) => 16 * s,
        _ => return None,
    })
}

/// The integer fields of glTF 2.0 (and of the extensions arcbake reads), by top-level array:
/// paths below each element, `*` standing for every element of an array or value of an object.
const INTEGER_FIELDS: &[(&str, &[&str])] = &[
    (
        "accessors",
        &[
            "bufferView",
            "byteOffset",
            "componentType",
            "count",
            "sparse/count",
            "sparse/indices/bufferView",
            "sparse/indices/byteOffset",
            "sparse/indices/componentType",
            "sparse/values/bufferView",
            "sparse/values/byteOffset",
        ],
    ),
    (
        "animations",
        &[
            "channels/*/sampler",
            "channels/*/target/node",
            "samplers/*/input",
            "samplers/*/output",
        ],
    ),
    ("buffers", &["byteLength"]),
    (
        "bufferViews",
        &[
            "buffer",
            "byteOffset",
            "byteLength",
            "byteStride",
            "target",
            "extensions/EXT_meshopt_compression/buffer",
            "extensions/EXT_meshopt_compression/byteOffset",
            "extensions/EXT_meshopt_compression/byteLength",
            "extensions/EXT_meshopt_compression/byteStride",
            "extensions/EXT_meshopt_compression/count",
        ],
    ),
    ("images", &["bufferView"]),
    (
        "materials",
        &[
            "pbrMetallicRoughness/baseColorTexture/index",
            "pbrMetallicRoughness/baseColorTexture/texCoord",
            "pbrMetallicRoughness/metallicRoughnessTexture/index",
            "pbrMetallicRoughness/metallicRoughnessTexture/texCoord",
            "normalTexture/index",
            "normalTexture/texCoord",
            "occlusionTexture/index",
            "occlusionTexture/texCoord",
            "emissiveTexture/index",
            "emissiveTexture/texCoord",
        ],
    ),
    (
        "meshes",
        &[
            "primitives/*/attributes/*",
            "primitives/*/indices",
            "primitives/*/material",
            "primitives/*/mode",
            "primitives/*/targets/*/*",
            "primitives/*/extensions/KHR_draco_mesh_compression/bufferView",
            "primitives/*/extensions/KHR_draco_mesh_compression/attributes/*",
        ],
    ),
    (
        "nodes",
        &[
            "camera",
            "children/*",
            "skin",
            "mesh",
            "extensions/EXT_mesh_gpu_instancing/attributes/*",
        ],
    ),
    ("samplers", &["magFilter", "minFilter", "wrapS", "wrapT"]),
    ("scenes", &["nodes/*"]),
    ("skins", &["inverseBindMatrices", "skeleton", "joints/*"]),
    ("textures", &["sampler", "source"]),
];

/// At most this many characters of a value are quoted in a message.
const QUOTE: usize = 40;

/// `v`'s JSON text, cut short.
fn quote(v: &Value) -> String {
    let text = v.to_string();
    if text.chars().count() <= QUOTE {
        text
    } else {
        let cut: String = text.chars().take(QUOTE).collect();
        format!("{cut}…")
    }
}

/// Checks that every integer field glTF 2.0 defines (see [`INTEGER_FIELDS`]) is, where
/// present, a JSON integer from 0 to 2⁶⁴ − 1: `"4"`, `-4`, `4.5`, `1e2` and `2^64` are refused
/// with the field's JSON pointer instead of being read as absent (and defaulted to 0).
pub(crate) fn integers(doc: &Document) -> Result<(), ErrorKind> {
    if let Some(scene) = doc.get("scene") {
        if scene.as_u64().is_none() {
            return Err(ErrorKind::NotGltf(format!(
                "/scene is {}, not a non-negative integer",
                quote(&scene)
            )));
        }
    }
    for (key, paths) in INTEGER_FIELDS {
        let steps: Vec<Vec<&str>> = paths.iter().map(|p| p.split('/').collect()).collect();
        let check = |i: usize| -> Result<(), ErrorKind> {
            // Walked in its text, only the fields on the paths parsed: an item of many parts
            // (an animation of thousands of channels) is never one tree.
            let Some(text) = doc.element_text(key, i) else {
                return Ok(());
            };
            // Not an object: nothing to check here (its own reader says what it is).
            let Some(top) = members(&text) else {
                return Ok(());
            };
            for steps in &steps {
                let Some((first, rest)) = steps.split_first() else {
                    continue;
                };
                if let Some((_, x)) = top.iter().find(|(k, _)| k == first) {
                    check_raw(x, rest, &mut format!("/{key}/{i}/{first}"))?;
                }
            }
            Ok(())
        };
        // Many items (a file of thousands of accessors) are checked on all cores, in chunks;
        // the first error in item order is the one told, as in one pass.
        let n = doc.len(key);
        if n < PARALLEL_ITEMS {
            (0..n).try_for_each(check)?;
        } else {
            let chunks: Vec<Result<(), ErrorKind>> = (0..n.div_ceil(PARALLEL_ITEMS))
                .into_par_iter()
                .map(|c| (c * PARALLEL_ITEMS..n.min((c + 1) * PARALLEL_ITEMS)).try_for_each(check))
                .collect();
            chunks.into_iter().collect::<Result<(), ErrorKind>>()?;
        }
    }
    Ok(())
}

/// Items of one kind checked by [`integers`] on one thread before the rest go to others.
const PARALLEL_ITEMS: usize = 256;

/// Checks the fields `steps` reach in the value whose text is `v` (`*` is every element of an
/// array or every member of an object; a missing field is fine): each must be an integer from
/// 0 to 2⁶⁴ − 1. Only what the path reaches is parsed; `at` is the JSON pointer of `v`.
fn check_raw(v: &RawValue, steps: &[&str], at: &mut String) -> Result<(), ErrorKind> {
    let text = v.get();
    let value = || serde_json::from_str::<Value>(text).unwrap_or(Value::Null);
    let Some((step, rest)) = steps.split_first() else {
        let v = value();
        return match v.as_u64() {
            Some(_) => Ok(()),
            None => Err(ErrorKind::NotGltf(format!(
                "{at} is {}, not a non-negative integer",
                quote(&v)
            ))),
        };
    };
    let len = at.len();
    let result = if *step == "*" {
        if text.starts_with('[') {
            let items: Vec<&RawValue> = serde_json::from_str(text).unwrap_or_default();
            items.iter().enumerate().try_for_each(|(i, x)| {
                at.truncate(len);
                at.push_str(&format!("/{i}"));
                check_raw(x, rest, at)
            })
        } else if let Some(map) = members(text) {
            map.iter().try_for_each(|(k, x)| {
                at.truncate(len);
                at.push('/');
                at.push_str(&k.replace('~', "~0").replace('/', "~1"));
                check_raw(x, rest, at)
            })
        } else {
            Err(ErrorKind::NotGltf(format!(
                "{at} is {}, not an array or object",
                quote(&value())
            )))
        }
    } else {
        match members(text).and_then(|m| m.into_iter().find(|(k, _)| k == step)) {
            None => Ok(()),
            Some((_, x)) => {
                at.push('/');
                at.push_str(step);
                check_raw(x, rest, at)
            }
        }
    };
    at.truncate(len);
    result
}

/// A buffer view's `byteLength` and `byteStride`, for the accessor checks.
type ViewShape = (u64, Option<u64>);

/// Checks every buffer view and accessor against the data.
///
/// # Errors
///
/// [`ErrorKind::BufferView`] or [`ErrorKind::Accessor`] for the first one at fault.
pub(crate) fn structure(doc: &Document, buffers: &[Option<Buffer>]) -> Result<(), ErrorKind> {
    let views = (0..doc.len("bufferViews"))
        .map(|index| view(doc, buffers, index))
        .collect::<Result<Vec<ViewShape>, ErrorKind>>()?;
    for index in 0..doc.len("accessors") {
        accessor(doc, index, &views)?;
    }
    Ok(())
}

/// Buffer view `index`: a buffer that exists, a range inside its data, a valid stride.
fn view(doc: &Document, buffers: &[Option<Buffer>], index: usize) -> Result<ViewShape, ErrorKind> {
    let v = &doc
        .item_pick(
            "bufferViews",
            index,
            &["buffer", "byteOffset", "byteLength", "byteStride"],
        )
        .unwrap_or(Value::Null);
    let fail = |problem: String| ErrorKind::BufferView { index, problem };
    if !v.is_object() {
        return Err(fail("is not an object".into()));
    }
    let b =
        json::index_field(v, "buffer").ok_or_else(|| fail("has no valid buffer index".into()))?;
    if b >= buffers.len() {
        return Err(fail(format!(
            "buffer {b} does not exist ({} buffers)",
            buffers.len()
        )));
    }
    let offset = json::u64_field(v, "byteOffset").unwrap_or(0);
    let length =
        json::u64_field(v, "byteLength").ok_or_else(|| fail("has no valid byteLength".into()))?;
    let end = offset
        .checked_add(length)
        .ok_or_else(|| fail("byteOffset + byteLength overflows".into()))?;
    if let Some(data) = &buffers[b] {
        if end > data.len() as u64 {
            return Err(fail(format!(
                "bytes {offset}..{end} are past the end of buffer {b} ({} bytes)",
                data.len()
            )));
        }
    }
    let stride = match v.get("byteStride") {
        None => None,
        Some(stride) => match stride.as_u64() {
            Some(s) if (4..=252).contains(&s) && s % 4 == 0 => Some(s),
            _ => {
                return Err(fail(format!(
                    "byteStride {stride} is not a multiple of 4 in 4..=252"
                )));
            }
        },
    };
    Ok((length, stride))
}

/// Accessor `index`: a valid type and count, elements that fit its buffer view, and a sparse
/// part whose indices and values fit theirs.
fn accessor(doc: &Document, index: usize, views: &[ViewShape]) -> Result<(), ErrorKind> {
    let a = &doc
        .item_pick(
            "accessors",
            index,
            &[
                "bufferView",
                "byteOffset",
                "componentType",
                "count",
                "sparse",
                "type",
            ],
        )
        .unwrap_or(Value::Null);
    let fail = |problem: String| ErrorKind::Accessor { index, problem };
    if !a.is_object() {
        return Err(fail("is not an object".into()));
    }
    let component = json::u64_field(a, "componentType")
        .ok_or_else(|| fail("has no valid componentType".into()))?;
    let kind = a.get("type").and_then(Value::as_str).unwrap_or("");
    let elem = element_size(kind, component).ok_or_else(|| {
        fail(format!(
            "has an invalid type {kind:?} or componentType {component}"
        ))
    })?;
    let count = json::u64_field(a, "count").ok_or_else(|| fail("has no valid count".into()))?;
    if count == 0 {
        return Err(fail("has count 0".into()));
    }
    if let Some(v) = a.get("bufferView") {
        let view = v
            .as_u64()
            .ok_or_else(|| fail("bufferView is not an index".into()))? as usize;
        let place = Fit {
            view,
            offset: json::u64_field(a, "byteOffset").unwrap_or(0),
            count,
            elem,
        };
        place.check(views, "").map_err(fail)?;
    }
    if let Some(sparse) = a.get("sparse") {
        sparse_part(sparse, views, count, elem).map_err(fail)?;
    }
    Ok(())
}

/// The `sparse` part of an accessor of `count` elements of `elem` bytes.
fn sparse_part(sparse: &Value, views: &[ViewShape], count: u64, elem: u64) -> Result<(), String> {
    let n = json::u64_field(sparse, "count").ok_or("sparse has no valid count")?;
    if n == 0 || n > count {
        return Err(format!("sparse count {n} is not in 1..={count}"));
    }
    let part = |key: &str, size: u64| -> Result<(), String> {
        let p = sparse
            .get(key)
            .ok_or_else(|| format!("sparse has no {key}"))?;
        let view = json::index_field(p, "bufferView")
            .ok_or_else(|| format!("sparse {key} has no valid bufferView"))?;
        let place = Fit {
            view,
            offset: json::u64_field(p, "byteOffset").unwrap_or(0),
            count: n,
            elem: size,
        };
        place.check(views, &format!("sparse {key}: "))
    };
    let index_size = match sparse
        .get("indices")
        .and_then(|i| json::u64_field(i, "componentType"))
    {
        Some(5121) => 1,
        Some(5123) => 2,
        Some(5125) => 4,
        _ => return Err("sparse indices have no valid componentType".into()),
    };
    part("indices", index_size)?;
    part("values", elem)
}

/// `count` elements of `elem` bytes from `offset` in buffer view `view`.
struct Fit {
    view: usize,
    offset: u64,
    count: u64,
    elem: u64,
}

impl Fit {
    /// Whether the elements fit their view (at its stride); the message starts with `what`.
    fn check(&self, views: &[ViewShape], what: &str) -> Result<(), String> {
        let Fit {
            view,
            offset,
            count,
            elem,
        } = *self;
        let Some(&(view_len, stride)) = views.get(view) else {
            return Err(format!("{what}bufferView {view} does not exist"));
        };
        let stride = stride.unwrap_or(elem).max(elem);
        let need = (count - 1)
            .checked_mul(stride)
            .and_then(|n| n.checked_add(elem))
            .and_then(|n| n.checked_add(offset));
        match need {
            Some(n) if n <= view_len => Ok(()),
            _ => Err(format!(
                "{what}{count} elements of {elem} bytes from byteOffset {offset} do not fit in \
                 bufferView {view} ({view_len} bytes)"
            )),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::gltf::buffer::Bytes;

    /// A file of many accessors is checked in chunks on several threads; the error told is
    /// still the first in file order, wherever the chunks end.
    #[test]
    fn the_first_bad_integer_of_many_items_is_the_one_told() {
        let accessors: Vec<String> = (0..1000)
            .map(|i| match i {
                300 => r#"{"count": -1}"#.to_string(),
                700 | 999 => r#"{"count": 1.5}"#.to_string(),
                _ => format!(r#"{{"count": {i}, "componentType": 5126}}"#),
            })
            .collect();
        let text = format!(
            r#"{{"asset": {{"version": "2.0"}}, "accessors": [{}]}}"#,
            accessors.join(",")
        );
        let doc = Document::parse(Bytes::new(text.into_bytes())).unwrap();
        let err = integers(&doc).unwrap_err().to_string();
        assert!(err.contains("/accessors/300/count is -1"), "{err}");
        let good = r#"{"asset": {"version": "2.0"}, "accessors": [{"count": 3}]}"#;
        let doc = Document::parse(Bytes::new(good.as_bytes().to_vec())).unwrap();
        assert!(integers(&doc).is_ok());
    }

    /// Paths through arrays and objects are walked in the text: the first bad field of the
    /// first bad element is told with its pointer, whatever surrounds it.
    #[test]
    fn nested_integer_fields_are_told_by_their_pointer() {
        let bad = |text: &str| {
            let doc = Document::parse(Bytes::new(text.as_bytes().to_vec())).unwrap();
            integers(&doc).err().map(|e| e.to_string())
        };
        let anim = |channels: &str, samplers: &str| {
            format!(
                r#"{{"asset":{{"version":"2.0"}},"animations":[{{"name":"a"}},{{"channels":{channels},"samplers":{samplers},"extras":{{"x":[1.5]}}}}]}}"#
            )
        };
        let ok = r#"[{"sampler":0,"target":{"node":1,"path":"rotation"}}]"#;
        let samplers = r#"[{"input":0,"output":1}]"#;
        assert_eq!(bad(&anim(ok, samplers)), None);
        let e = bad(&anim(
            r#"[{"sampler":0,"target":{"node":1}},{"sampler":1,"target":{"node":"2"}}]"#,
            samplers,
        ))
        .unwrap();
        assert!(
            e.contains(r#"/animations/1/channels/1/target/node is "2""#),
            "{e}"
        );
        let e = bad(&anim(
            ok,
            r#"[{"input":0,"output":1},{"input":-3,"output":1.5}]"#,
        ))
        .unwrap();
        assert!(e.contains("/animations/1/samplers/1/input is -3"), "{e}");
        let e = bad(&anim("5", samplers)).unwrap();
        assert!(
            e.contains("/animations/1/channels is 5, not an array or object"),
            "{e}"
        );
        // A channel that is not an object has no fields to check (the channel list says so).
        assert_eq!(bad(&anim("[7]", samplers)), None);
    }
}
