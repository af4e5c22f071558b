//! glTF files in and out: the document kept as JSON, buffers as shared bytes.
//!
//! The document is a `serde_json::Value` with `preserve_order` and `arbitrary_precision`, so
//! that everything a command does not change is written back value-equal: unknown extensions,
//! extras, key order and the text of every number. Only animations, accessors, buffer views and
//! buffers are ever edited.

pub(crate) mod accessor;
pub(crate) mod buffer;
pub(crate) mod cache;
pub(crate) mod edit;
mod glb;
pub(crate) mod json;
mod load;
pub(crate) mod refs;
pub(crate) mod save;
pub(crate) mod uri;
mod validate;

use std::path::{Path, PathBuf};

use serde_json::Value;

pub use load::{load, load_bytes};
pub use save::{SaveOptions, write_bytes};

use buffer::{Buffer, Bytes};

/// A channel's sampler keys, decoded (see [`Asset::channel_data`]).
#[derive(Clone, Debug, PartialEq)]
pub struct ChannelData {
    /// Sampler interpolation.
    pub interpolation: crate::Interpolation,
    /// Key times, seconds.
    pub times: Vec<f32>,
    /// Components per output element.
    pub components: usize,
    /// Output elements, flat (for CUBICSPLINE: in-tangent, value, out-tangent per key).
    pub values: Vec<f32>,
}

/// A loaded glTF asset: its JSON document and binary buffers.
#[derive(Clone, Debug)]
pub struct Asset {
    pub(crate) doc: Value,
    /// One entry per `buffers[i]`; `None` for a buffer without data (no `uri`, no BIN chunk).
    pub(crate) buffers: Vec<Option<Buffer>>,
    /// Buffers whose bytes changed since loading (they must be re-encoded when written).
    pub(crate) dirty: Vec<bool>,
    pub(crate) path: PathBuf,
    /// Normalized folder that relative URIs resolve against.
    pub(crate) base: PathBuf,
    /// GLB chunks of unknown type, kept for GLB output.
    pub(crate) extra_chunks: Vec<(u32, Bytes)>,
    pub(crate) source_size: u64,
}

impl Asset {
    /// The glTF JSON document.
    pub fn json(&self) -> &Value {
        &self.doc
    }

    /// Whether the asset was read from a `.gltf` whose buffers are all `data:` URIs (so that a
    /// `.gltf` written from it keeps them embedded unless told otherwise).
    pub fn is_embedded(&self) -> bool {
        let buffers = json::array(&self.doc, "buffers");
        !buffers.is_empty()
            && buffers.iter().all(|b| {
                b.get("uri")
                    .and_then(Value::as_str)
                    .is_some_and(|u| u.starts_with("data:"))
            })
    }

    /// The file the asset was loaded from.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The bytes of buffer `index`, if it has data.
    pub fn buffer_bytes(&self, index: usize) -> Option<Vec<u8>> {
        self.buffers.get(index)?.as_ref().map(Buffer::to_vec)
    }

    /// Size of the file the asset was loaded from, in bytes.
    pub fn source_size(&self) -> u64 {
        self.source_size
    }

    /// Every animation channel, with its references checked.
    ///
    /// # Errors
    ///
    /// An [`Error`](crate::Error) naming the file when an animation is malformed.
    pub fn channels(&self) -> crate::Result<Vec<crate::ChannelInfo>> {
        crate::anim::channels(&self.doc).map_err(|k| crate::Error::new(&self.path, k))
    }

    /// The keys of a translation channel (from [`Asset::channels`]) as a [`Track`](crate::Track).
    ///
    /// # Errors
    ///
    /// An [`Error`](crate::Error) naming the file when the channel's data cannot be read or is
    /// not a valid track (or is not `VEC3`).
    pub fn track(&self, channel: &crate::ChannelInfo) -> crate::Result<crate::Track> {
        crate::bake::read_track(self, channel).map_err(|k| crate::Error::new(&self.path, k))
    }

    /// The raw keys of any channel's sampler: interpolation, input times and output
    /// components, decoded to `f32` (normalized integers converted).
    ///
    /// # Errors
    ///
    /// An [`Error`](crate::Error) naming the file when an accessor cannot be read.
    pub fn channel_data(&self, channel: &crate::ChannelInfo) -> crate::Result<ChannelData> {
        let fail = |e| crate::Error::new(&self.path, crate::bake::read_error(e));
        let r = self.reader();
        let input = r.read(channel.input, &["SCALAR"]).map_err(fail)?;
        let output = r
            .read(channel.output, &["SCALAR", "VEC2", "VEC3", "VEC4"])
            .map_err(fail)?;
        Ok(ChannelData {
            interpolation: channel.interpolation,
            times: input.data,
            components: output.components,
            values: output.data,
        })
    }

    /// Feeds the document (as written) and every buffer's bytes to `hasher`: two assets that
    /// hash alike bake alike.
    pub(crate) fn hash_into(&self, hasher: &mut blake3::Hasher) {
        hasher.update(&serde_json::to_vec(&self.doc).expect("a JSON value serializes"));
        for b in self.buffers.iter().flatten() {
            hasher.update(&(b.len() as u64).to_le_bytes());
            b.write_to(hasher).expect("hashing does not fail");
        }
    }

    /// An accessor reader over this asset's data.
    pub(crate) fn reader(&self) -> accessor::Reader<'_> {
        // An accessor without a buffer view may not expand beyond what the file could hold
        // sixteen times over (plus a little): zeros cost memory the file does not justify.
        let max_floats = (self.source_size as usize)
            .saturating_mul(4)
            .saturating_add(1 << 16);
        accessor::Reader {
            doc: &self.doc,
            buffers: &self.buffers,
            max_floats,
        }
    }
}
