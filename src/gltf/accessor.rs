//! Reading accessors as `f32` (glTF 2.0 §3.6), and encoding new ones.
//!
//! Covers every layout the specification allows for vector data: the six component types,
//! normalized integers (§3.11: `f = max(c / (2ⁿ⁻¹ − 1), −1)` for signed, `c / (2ⁿ − 1)` for
//! unsigned), interleaved buffer views (`byteStride`), accessors without a buffer view (zeros),
//! and sparse substitution. Every offset is checked against the data before it is read, in
//! 64-bit arithmetic, so a malformed count or offset is an error, never an over-read or a huge
//! allocation.

use serde_json::Value;

use super::buffer::Buffer;
use super::document::Document;
use super::json;
use crate::error::ErrorKind;

/// A decoded accessor: `count` elements of `components` floats each, flat.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Decoded {
    pub components: usize,
    pub data: Vec<f32>,
}

/// The members of an accessor that reading it looks at.
const ACCESSOR_FIELDS: &[&str] = &[
    "bufferView",
    "byteOffset",
    "componentType",
    "count",
    "normalized",
    "sparse",
    "type",
];

/// The members of a buffer view that reading an accessor looks at.
const VIEW_FIELDS: &[&str] = &["buffer", "byteOffset", "byteLength", "byteStride"];

/// Component type codes.
pub(crate) const FLOAT: u64 = 5126;

fn component_size(component_type: u64) -> Option<usize> {
    match component_type {
        5120 | 5121 => Some(1),
        5122 | 5123 => Some(2),
        5125 | 5126 => Some(4),
        _ => None,
    }
}

/// Number of components of an accessor `type` (matrices are not read by this tool).
pub(crate) fn components(kind: &str) -> Option<usize> {
    match kind {
        "SCALAR" => Some(1),
        "VEC2" => Some(2),
        "VEC3" => Some(3),
        "VEC4" => Some(4),
        _ => None,
    }
}

#[inline]
fn decode(bytes: &[u8], component_type: u64, normalized: bool) -> f32 {
    match component_type {
        5126 => f32::from_le_bytes([bytes[0], bytes[1], bytes[2], bytes[3]]),
        5120 => {
            let c = bytes[0] as i8 as f32;
            if normalized { (c / 127.0).max(-1.0) } else { c }
        }
        5121 => {
            let c = f32::from(bytes[0]);
            if normalized { c / 255.0 } else { c }
        }
        5122 => {
            let c = f32::from(i16::from_le_bytes([bytes[0], bytes[1]]));
            if normalized {
                (c / 32767.0).max(-1.0)
            } else {
                c
            }
        }
        5123 => {
            let c = f32::from(u16::from_le_bytes([bytes[0], bytes[1]]));
            if normalized { c / 65535.0 } else { c }
        }
        _ => u32::from_le_bytes([bytes[0], bytes[1], bytes[2], bytes[3]]) as f32,
    }
}

/// What an accessor read can go wrong with, with the index of the object at fault.
#[derive(Clone, Debug)]
pub(crate) enum ReadError {
    Accessor(usize, String),
    BufferView(usize, String),
    Buffer(usize, String),
}

impl From<ReadError> for ErrorKind {
    /// The error named after the accessor, buffer view or buffer at fault.
    fn from(e: ReadError) -> Self {
        match e {
            ReadError::Accessor(index, problem) => ErrorKind::Accessor { index, problem },
            ReadError::BufferView(index, problem) => ErrorKind::BufferView { index, problem },
            ReadError::Buffer(index, problem) => ErrorKind::Buffer { index, problem },
        }
    }
}

/// Reads accessors of one document.
pub(crate) struct Reader<'a> {
    pub doc: &'a Document,
    pub buffers: &'a [Option<Buffer>],
    /// Most floats an accessor without a buffer view may expand to (guards allocations).
    pub max_floats: usize,
}

struct Layout<'a> {
    bytes: &'a [u8],
    stride: usize,
}

impl Reader<'_> {
    /// Decodes accessor `index`, which must have one of the `types` (e.g. `["VEC3"]`).
    pub(crate) fn read(&self, index: usize, types: &[&str]) -> Result<Decoded, ReadError> {
        let err = |m: String| ReadError::Accessor(index, m);
        let acc = self
            .doc
            .item_pick("accessors", index, ACCESSOR_FIELDS)
            .ok_or_else(|| err("does not exist".into()))?;
        let acc = &acc;
        let component_type = json::u64_field(acc, "componentType")
            .ok_or_else(|| err("has no valid componentType".into()))?;
        let size = component_size(component_type)
            .ok_or_else(|| err(format!("has unknown componentType {component_type}")))?;
        let kind = acc.get("type").and_then(Value::as_str).unwrap_or("");
        if !types.contains(&kind) {
            return Err(err(format!(
                "has type {kind:?}, expected {}",
                types.join(" or ")
            )));
        }
        let n = components(kind).expect("types are vector types");
        let count =
            json::u64_field(acc, "count").ok_or_else(|| err("has no valid count".into()))?;
        if count == 0 {
            return Err(err("has count 0".into()));
        }
        let normalized = acc
            .get("normalized")
            .and_then(Value::as_bool)
            .unwrap_or(false);
        if normalized && matches!(component_type, 5125 | 5126) {
            return Err(err(
                "is normalized but its components are not 8- or 16-bit integers".into(),
            ));
        }
        let elem = n * size;
        let floats = count
            .checked_mul(n as u64)
            .ok_or_else(|| err(format!("count {count} overflows")))?;
        let mut data = match acc.get("bufferView").and_then(Value::as_u64) {
            Some(view) => {
                let view = view as usize;
                let offset = json::u64_field(acc, "byteOffset").unwrap_or(0);
                let layout = self.view(view, offset, count, elem, size, index)?;
                let mut data = Vec::with_capacity(floats as usize);
                if component_type == FLOAT && layout.stride == elem {
                    data.extend(
                        layout.bytes[..count as usize * elem]
                            .chunks_exact(4)
                            .map(|c| f32::from_le_bytes([c[0], c[1], c[2], c[3]])),
                    );
                } else {
                    for i in 0..count as usize {
                        let at = i * layout.stride;
                        for c in 0..n {
                            let b = &layout.bytes[at + c * size..];
                            data.push(decode(b, component_type, normalized));
                        }
                    }
                }
                data
            }
            None => {
                if acc.get("bufferView").is_some_and(|v| !v.is_null()) {
                    return Err(err("has an invalid bufferView index".into()));
                }
                if floats > self.max_floats as u64 {
                    return Err(err(format!(
                        "count {count} without a bufferView would need {floats} values, more than \
                         the file can justify"
                    )));
                }
                vec![0.0; floats as usize]
            }
        };
        if let Some(sparse) = acc.get("sparse") {
            self.substitute(
                sparse,
                index,
                count,
                n,
                size,
                component_type,
                normalized,
                &mut data,
            )?;
        }
        Ok(Decoded {
            components: n,
            data,
        })
    }

    /// Checks that `count` elements of `elem` bytes fit in buffer view `view` from `offset`,
    /// and returns the view's bytes from there with the stride.
    fn view(
        &self,
        view: usize,
        offset: u64,
        count: u64,
        elem: usize,
        align: usize,
        accessor: usize,
    ) -> Result<Layout<'_>, ReadError> {
        let verr = |m: String| ReadError::BufferView(view, m);
        let bv = self
            .doc
            .item_pick("bufferViews", view, VIEW_FIELDS)
            .ok_or_else(|| {
                ReadError::Accessor(accessor, format!("bufferView {view} does not exist"))
            })?;
        let bv = &bv;
        let buffer = json::u64_field(bv, "buffer")
            .ok_or_else(|| verr("has no valid buffer".into()))? as usize;
        let view_offset = json::u64_field(bv, "byteOffset").unwrap_or(0);
        let view_len = json::u64_field(bv, "byteLength")
            .ok_or_else(|| verr("has no valid byteLength".into()))?;
        let stride = match bv.get("byteStride") {
            None => elem as u64,
            Some(s) => {
                let s = s
                    .as_u64()
                    .ok_or_else(|| verr("has an invalid byteStride".into()))?;
                if s < elem as u64 {
                    return Err(verr(format!(
                        "byteStride {s} is smaller than the {elem}-byte elements of accessor {accessor}"
                    )));
                }
                s
            }
        };
        let data = match self.buffers.get(buffer) {
            None => return Err(verr(format!("buffer {buffer} does not exist"))),
            Some(None) => {
                return Err(ReadError::Buffer(
                    buffer,
                    "has no data (no uri and no GLB BIN chunk)".into(),
                ));
            }
            Some(Some(b)) => b,
        };
        let view_end = view_offset
            .checked_add(view_len)
            .ok_or_else(|| verr("byteOffset + byteLength overflows".into()))?;
        if view_end > data.len() as u64 {
            return Err(verr(format!(
                "bytes {view_offset}..{view_end} are past the end of buffer {buffer} ({} bytes)",
                data.len()
            )));
        }
        let need = (count - 1)
            .checked_mul(stride)
            .and_then(|v| v.checked_add(elem as u64))
            .and_then(|v| v.checked_add(offset))
            .ok_or_else(|| ReadError::Accessor(accessor, format!("count {count} overflows")))?;
        if need > view_len {
            return Err(ReadError::Accessor(
                accessor,
                format!(
                    "{count} elements from byteOffset {offset} need {need} bytes, but bufferView \
                     {view} has {view_len}"
                ),
            ));
        }
        if (view_offset + offset) % align as u64 != 0 {
            return Err(ReadError::Accessor(
                accessor,
                format!(
                    "offset {} is not a multiple of its component size {align}",
                    view_offset + offset
                ),
            ));
        }
        let start = (view_offset + offset) as usize;
        let bytes = data
            .get(start..view_end as usize)
            .ok_or_else(|| verr("spans data that is no longer contiguous".into()))?;
        Ok(Layout {
            bytes,
            stride: stride as usize,
        })
    }

    #[allow(clippy::too_many_arguments, reason = "the accessor's decoded header")]
    fn substitute(
        &self,
        sparse: &Value,
        index: usize,
        count: u64,
        n: usize,
        size: usize,
        component_type: u64,
        normalized: bool,
        data: &mut [f32],
    ) -> Result<(), ReadError> {
        let err = |m: String| ReadError::Accessor(index, format!("sparse: {m}"));
        let sparse_count =
            json::u64_field(sparse, "count").ok_or_else(|| err("no valid count".into()))?;
        if sparse_count == 0 || sparse_count > count {
            return Err(err(format!("count {sparse_count} is not in 1..={count}")));
        }
        let indices = sparse
            .get("indices")
            .ok_or_else(|| err("no indices".into()))?;
        let values = sparse
            .get("values")
            .ok_or_else(|| err("no values".into()))?;
        let index_type = json::u64_field(indices, "componentType").unwrap_or(0);
        let index_size = match index_type {
            5121 => 1,
            5123 => 2,
            5125 => 4,
            other => return Err(err(format!("indices have invalid componentType {other}"))),
        };
        let part = |v: &Value, elem: usize, align: usize| -> Result<Layout<'_>, ReadError> {
            let view = json::u64_field(v, "bufferView")
                .ok_or_else(|| err("missing bufferView".into()))? as usize;
            let offset = json::u64_field(v, "byteOffset").unwrap_or(0);
            self.view(view, offset, sparse_count, elem, align, index)
        };
        let idx = part(indices, index_size, index_size)?;
        let val = part(values, n * size, size)?;
        for i in 0..sparse_count as usize {
            let b = &idx.bytes[i * index_size..];
            let target = match index_size {
                1 => u64::from(b[0]),
                2 => u64::from(u16::from_le_bytes([b[0], b[1]])),
                _ => u64::from(u32::from_le_bytes([b[0], b[1], b[2], b[3]])),
            };
            if target >= count {
                return Err(err(format!("index {target} is not below count {count}")));
            }
            let at = i * n * size;
            for c in 0..n {
                data[target as usize * n + c] =
                    decode(&val.bytes[at + c * size..], component_type, normalized);
            }
        }
        Ok(())
    }
}

/// Little-endian bytes of `values`.
pub(crate) fn encode(values: &[f32]) -> Vec<u8> {
    // Written in place (a loop the compiler turns into a copy on little-endian machines).
    let mut out = vec![0; values.len() * 4];
    for (bytes, v) in out.chunks_exact_mut(4).zip(values) {
        bytes.copy_from_slice(&v.to_le_bytes());
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::gltf::buffer::Bytes;
    use serde_json::json;

    fn reader_test(doc: Value, data: Vec<u8>, f: impl FnOnce(&Reader)) {
        let doc = Document::from_value(doc);
        let buffers = vec![Some(Buffer::from_bytes(Bytes::new(data)))];
        let r = Reader {
            doc: &doc,
            buffers: &buffers,
            max_floats: 1000,
        };
        f(&r);
    }

    #[test]
    fn reads_strided_normalized_and_sparse() {
        // Two VEC3 i16-normalized elements interleaved at stride 8; then a sparse part that
        // replaces element 0 (sparse values share the accessor's component type).
        let mut data = Vec::new();
        for v in [[32767i16, 0, -32767], [16384, -32768, 1]] {
            for c in v {
                data.extend(c.to_le_bytes());
            }
            data.extend([0xAA, 0xAA]);
        }
        // Sparse: index 0 (u8), value (0, 32767, 0).
        data.extend([0u8, 0, 0, 0]);
        for c in [0i16, 32767, 0] {
            data.extend(c.to_le_bytes());
        }
        let doc = json!({
            "buffers": [{"byteLength": data.len()}],
            "bufferViews": [
                {"buffer": 0, "byteLength": 16, "byteStride": 8},
                {"buffer": 0, "byteOffset": 16, "byteLength": 1},
                {"buffer": 0, "byteOffset": 20, "byteLength": 6}
            ],
            "accessors": [
                {"bufferView": 0, "componentType": 5122, "normalized": true, "count": 2, "type": "VEC3"},
                {"bufferView": 0, "componentType": 5122, "normalized": true, "count": 2, "type": "VEC3",
                 "sparse": {"count": 1, "indices": {"bufferView": 1, "componentType": 5121},
                            "values": {"bufferView": 2}}},
                {"componentType": 5126, "count": 2, "type": "SCALAR"}
            ]
        });
        reader_test(doc, data, |r| {
            let a = r.read(0, &["VEC3"]).unwrap();
            assert_eq!(
                a.data,
                vec![1.0, 0.0, -1.0, 16384.0 / 32767.0, -1.0, 1.0 / 32767.0]
            );
            let b = r.read(1, &["VEC3"]).unwrap();
            assert_eq!(&b.data[..3], &[0.0, 1.0, 0.0]);
            assert_eq!(r.read(2, &["SCALAR"]).unwrap().data, vec![0.0, 0.0]);
            assert!(matches!(
                r.read(0, &["SCALAR"]),
                Err(ReadError::Accessor(0, _))
            ));
        });
    }

    #[test]
    fn refuses_what_does_not_fit() {
        let doc = json!({
            "bufferViews": [{"buffer": 0, "byteLength": 12}, {"buffer": 0, "byteOffset": 8, "byteLength": 12}],
            "accessors": [
                {"bufferView": 0, "componentType": 5126, "count": 4, "type": "SCALAR"},
                {"bufferView": 1, "componentType": 5126, "count": 1, "type": "SCALAR"},
                {"bufferView": 0, "componentType": 5126, "count": 4000000000u64, "type": "SCALAR"},
                {"componentType": 5126, "count": 4000000000u64, "type": "VEC3"},
                {"bufferView": 7, "componentType": 5126, "count": 1, "type": "SCALAR"}
            ]
        });
        reader_test(doc, vec![0; 16], |r| {
            let msg = |i| match r.read(i, &["SCALAR", "VEC3"]) {
                Err(
                    ReadError::Accessor(_, m)
                    | ReadError::BufferView(_, m)
                    | ReadError::Buffer(_, m),
                ) => m,
                Ok(_) => panic!("accessor {i} should fail"),
            };
            assert!(msg(0).contains("need 16 bytes, but bufferView 0 has 12"));
            assert!(msg(1).contains("past the end of buffer 0"));
            assert!(msg(2).contains("need"));
            assert!(msg(3).contains("more than the file can justify"));
            assert!(msg(4).contains("bufferView 7 does not exist"));
        });
    }
}
