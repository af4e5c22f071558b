//! New accessors for the comparison: appended to buffer 0, one buffer view each, nothing
//! replaced or freed (a comparison only adds).

use serde_json::Value;

use crate::error::ErrorKind;
use crate::gltf::buffer::Buffer;
use crate::gltf::{Asset, json};

/// `componentType` codes (glTF 2.0 §3.6.2.2).
const FLOAT: u64 = 5126;
const UNSIGNED_SHORT: u64 = 5123;
const UNSIGNED_INT: u64 = 5125;
/// Buffer view targets.
const ARRAY_BUFFER: u64 = 34962;
const ELEMENT_ARRAY_BUFFER: u64 = 34963;

/// One accessor to append.
struct NewData {
    component_type: u64,
    kind: &'static str,
    count: usize,
    bytes: Vec<u8>,
    bounds: Option<(Vec<f32>, Vec<f32>)>,
    target: Option<u64>,
}

/// The accessor `type` of elements of `components` floats.
pub(crate) fn kind_of(components: usize) -> Option<&'static str> {
    match components {
        1 => Some("SCALAR"),
        2 => Some("VEC2"),
        3 => Some("VEC3"),
        4 => Some("VEC4"),
        16 => Some("MAT4"),
        _ => None,
    }
}

fn floats_bytes(values: &[f32]) -> Vec<u8> {
    values.iter().flat_map(|v| v.to_le_bytes()).collect()
}

/// Per-component `min` and `max` of `values`, `components` at a time.
fn bounds(values: &[f32], components: usize) -> (Vec<f32>, Vec<f32>) {
    let mut min = vec![f32::INFINITY; components];
    let mut max = vec![f32::NEG_INFINITY; components];
    for chunk in values.chunks_exact(components) {
        for (i, &v) in chunk.iter().enumerate() {
            min[i] = min[i].min(v);
            max[i] = max[i].max(v);
        }
    }
    (min, max)
}

/// Appends an animation input: `SCALAR` floats with their `min` and `max`.
pub(crate) fn times(asset: &mut Asset, values: &[f32]) -> Result<usize, ErrorKind> {
    append(
        asset,
        NewData {
            component_type: FLOAT,
            kind: "SCALAR",
            count: values.len(),
            bytes: floats_bytes(values),
            bounds: Some(bounds(values, 1)),
            target: None,
        },
    )
}

/// Appends an animation output: elements of `components` floats.
pub(crate) fn floats(
    asset: &mut Asset,
    values: &[f32],
    components: usize,
) -> Result<usize, ErrorKind> {
    let kind = kind_of(components).ok_or_else(|| {
        ErrorKind::Unsupported(format!("animation output of {components} components"))
    })?;
    append(
        asset,
        NewData {
            component_type: FLOAT,
            kind,
            count: values.len() / components.max(1),
            bytes: floats_bytes(values),
            bounds: None,
            target: None,
        },
    )
}

/// Appends a vertex attribute of `VEC3` floats, with `min` and `max` when `with_bounds` (glTF
/// requires them for `POSITION`).
pub(crate) fn vertices(
    asset: &mut Asset,
    values: &[[f32; 3]],
    with_bounds: bool,
) -> Result<usize, ErrorKind> {
    let flat: Vec<f32> = values.iter().flatten().copied().collect();
    append(
        asset,
        NewData {
            component_type: FLOAT,
            kind: "VEC3",
            count: values.len(),
            bounds: with_bounds.then(|| bounds(&flat, 3)),
            bytes: floats_bytes(&flat),
            target: Some(ARRAY_BUFFER),
        },
    )
}

/// Appends triangle indices, as `UNSIGNED_SHORT` when they fit, else `UNSIGNED_INT`.
pub(crate) fn indices(asset: &mut Asset, values: &[u32]) -> Result<usize, ErrorKind> {
    let small = values.iter().all(|&i| i < u32::from(u16::MAX));
    let (component_type, bytes) = if small {
        (
            UNSIGNED_SHORT,
            values
                .iter()
                .flat_map(|&i| (i as u16).to_le_bytes())
                .collect(),
        )
    } else {
        (
            UNSIGNED_INT,
            values.iter().flat_map(|&i| i.to_le_bytes()).collect(),
        )
    };
    append(
        asset,
        NewData {
            component_type,
            kind: "SCALAR",
            count: values.len(),
            bytes,
            bounds: None,
            target: Some(ELEMENT_ARRAY_BUFFER),
        },
    )
}

/// Appends `data` to buffer 0 (created when the asset has no buffer) after padding to 4 bytes,
/// with a buffer view and an accessor; returns the accessor's index.
fn append(asset: &mut Asset, data: NewData) -> Result<usize, ErrorKind> {
    if asset.doc.len("buffers") == 0 {
        asset
            .doc
            .push("buffers", json::object([("byteLength", Value::from(0))]));
        asset.buffers.push(Some(Buffer::default()));
        asset.dirty.push(true);
    }
    let Some(main) = asset.buffers.get_mut(0).and_then(Option::as_mut) else {
        return Err(ErrorKind::Unsupported(
            "buffer 0 has no data (no uri and no GLB BIN chunk), so the comparison's data has \
             nowhere to go"
                .into(),
        ));
    };
    let padding = main.len().next_multiple_of(4) - main.len();
    let length = data.bytes.len();
    let start = main.append(padding, data.bytes);
    let total = main.len();
    asset.dirty[0] = true;
    json::set(
        asset.doc.item_mut("buffers", 0).expect("buffer 0 exists"),
        "byteLength",
        Value::from(total as u64),
    );
    let mut view = json::object([
        ("buffer", Value::from(0)),
        ("byteOffset", Value::from(start as u64)),
        ("byteLength", Value::from(length as u64)),
    ]);
    if let Some(t) = data.target {
        json::set(&mut view, "target", Value::from(t));
    }
    let view = asset.doc.push("bufferViews", view);
    let mut acc = json::object([
        ("bufferView", Value::from(view as u64)),
        ("componentType", Value::from(data.component_type)),
        ("count", Value::from(data.count as u64)),
        ("type", Value::from(data.kind)),
    ]);
    if let Some((min, max)) = data.bounds {
        let numbers = |v: Vec<f32>| Value::Array(v.into_iter().map(json::f32_number).collect());
        json::set(&mut acc, "min", numbers(min));
        json::set(&mut acc, "max", numbers(max));
    }
    Ok(asset.doc.push("accessors", acc))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bounds_per_component() {
        let (min, max) = bounds(&[1.0, -2.0, 3.0, -1.0, 5.0, 0.5], 3);
        assert_eq!((min, max), (vec![-1.0, -2.0, 0.5], vec![1.0, 5.0, 3.0]));
        assert_eq!(kind_of(4), Some("VEC4"));
        assert_eq!(kind_of(5), None);
    }
}
