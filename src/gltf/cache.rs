//! Decoded accessors shared by the readers of one operation: each accessor is decoded once,
//! however many samplers read it, and dropped after its last planned read.
//!
//! The cache also bounds what accessors without a buffer view cost. Such an accessor is all
//! zeros (but for its sparse part), so a few bytes of JSON can ask for gigabytes: all of them
//! together may expand to no more values than [`Reader::max_floats`], what the file can justify.

use std::collections::HashMap;
use std::sync::{Arc, Mutex, OnceLock};

use serde_json::Value;

use super::accessor::{Decoded, ReadError, Reader, components};
use super::document::Document;

/// The fields of an accessor the cache looks at, read without the rest of it.
#[derive(serde::Deserialize)]
struct Header {
    #[serde(rename = "type")]
    kind: Option<String>,
    count: Option<u64>,
    #[serde(rename = "bufferView")]
    buffer_view: Option<Value>,
}

/// One accessor's decoded data, filled by the first reader.
type Slot = Arc<OnceLock<Result<Arc<Decoded>, ReadError>>>;

struct Entry {
    slot: Slot,
    /// Planned reads not yet made; the entry is dropped at zero.
    reads_left: usize,
}

/// Decoded accessors of one document, shared between threads.
pub(crate) struct AccessorCache<'a> {
    reader: Reader<'a>,
    entries: Mutex<HashMap<usize, Entry>>,
    /// Values that accessors without a buffer view may still expand to.
    zeros_left: Mutex<usize>,
}

impl<'a> AccessorCache<'a> {
    /// A cache over `reader` for the planned reads `plan` (accessor indices, one per read, in
    /// any order). An accessor read more often than planned, or not planned, is decoded again.
    pub(crate) fn new(reader: Reader<'a>, plan: impl IntoIterator<Item = usize>) -> Self {
        let mut entries: HashMap<usize, Entry> = HashMap::new();
        for index in plan {
            entries
                .entry(index)
                .or_insert_with(|| Entry {
                    slot: Arc::default(),
                    reads_left: 0,
                })
                .reads_left += 1;
        }
        AccessorCache {
            zeros_left: Mutex::new(reader.max_floats),
            reader,
            entries: Mutex::new(entries),
        }
    }

    /// The document the accessors are read from.
    pub(crate) fn doc(&self) -> &'a Document {
        self.reader.doc
    }

    /// Accessor `index`, which must have one of the `types`, decoded (once, if planned).
    ///
    /// # Errors
    ///
    /// The [`Reader::read`] error, also to every later reader of the same accessor; and an
    /// accessor error when accessors without a buffer view would together expand to more values
    /// than the file can justify.
    pub(crate) fn read(&self, index: usize, types: &[&str]) -> Result<Arc<Decoded>, ReadError> {
        // Checked before the cache: the first reader's types must not decide for the others.
        let kind = self
            .reader
            .doc
            .item_as::<Header>("accessors", index)
            .and_then(|a| a.kind);
        if let Some(kind) = kind.filter(|k| !types.contains(&k.as_str())) {
            return Err(ReadError::Accessor(
                index,
                format!("has type {kind:?}, expected {}", types.join(" or ")),
            ));
        }
        let slot = {
            let mut entries = self.entries.lock().expect("no reader panics");
            match entries.get_mut(&index) {
                Some(e) => {
                    e.reads_left -= 1;
                    let slot = Arc::clone(&e.slot);
                    if e.reads_left == 0 {
                        entries.remove(&index);
                    }
                    Some(slot)
                }
                None => None,
            }
        };
        let decode = || -> Result<Arc<Decoded>, ReadError> {
            self.charge_zeros(index)?;
            self.reader.read(index, types).map(Arc::new)
        };
        let decoded = match slot {
            Some(slot) => slot.get_or_init(decode).clone()?,
            None => decode()?,
        };
        Ok(decoded)
    }

    /// Counts what accessor `index` expands to when it has no buffer view, against what is left
    /// of the budget.
    fn charge_zeros(&self, index: usize) -> Result<(), ReadError> {
        let Some(acc) = self.reader.doc.item_as::<Header>("accessors", index) else {
            return Ok(());
        };
        if acc.buffer_view.is_some_and(|v| !v.is_null()) {
            return Ok(());
        }
        let n = acc.kind.as_deref().and_then(components).unwrap_or(1) as u64;
        let count = acc.count.unwrap_or(0);
        let values = count.saturating_mul(n);
        let mut left = self.zeros_left.lock().expect("no reader panics");
        if values > *left as u64 {
            return Err(ReadError::Accessor(
                index,
                format!(
                    "count {count} without a bufferView would need {values} values; with the \
                     other accessors without buffer views that is more than the file can justify \
                     ({} values in all)",
                    self.reader.max_floats
                ),
            ));
        }
        *left -= values as usize;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::gltf::buffer::{Buffer, Bytes};
    use serde_json::json;

    #[test]
    fn decodes_once_and_bounds_zeros_in_all() {
        let doc = Document::from_value(json!({
            "bufferViews": [{"buffer": 0, "byteLength": 8}],
            "accessors": [
                {"bufferView": 0, "componentType": 5126, "count": 2, "type": "SCALAR"},
                {"componentType": 5126, "count": 4, "type": "VEC3"},
                {"componentType": 5126, "count": 4, "type": "VEC3"}
            ]
        }));
        let data: Vec<u8> = [1.0f32, 2.0].iter().flat_map(|v| v.to_le_bytes()).collect();
        let buffers = vec![Some(Buffer::from_bytes(Bytes::new(data)))];
        let reader = || Reader {
            doc: &doc,
            buffers: &buffers,
            max_floats: 20,
        };
        let cache = AccessorCache::new(reader(), [0, 0, 1, 2]);
        let a = cache.read(0, &["SCALAR"]).unwrap();
        let b = cache.read(0, &["SCALAR"]).unwrap();
        assert!(Arc::ptr_eq(&a, &b), "one decode for two planned reads");
        assert_eq!(a.data, vec![1.0, 2.0]);
        assert!(cache.read(0, &["VEC3"]).is_err(), "the type still counts");
        // 12 zeros fit in 20; another 12 do not.
        assert_eq!(cache.read(1, &["VEC3"]).unwrap().data, vec![0.0; 12]);
        let Err(ReadError::Accessor(2, m)) = cache.read(2, &["VEC3"]) else {
            panic!("the second zero accessor goes over the budget");
        };
        assert!(m.contains("more than the file can justify"), "{m}");
    }
}
