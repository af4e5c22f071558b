//! The document layer: glTF files in and out, and what a document says about motion.
//!
//! The document is a [`document::Document`]: the file's JSON text with edits on top, so that
//! everything a command does not change is written back token for token (unknown extensions,
//! extras, key order and the text of every number) and costs about its own size in memory.
//! Only animations, accessors, buffer views, buffers and images (their URIs, or a buffer view
//! when embedded) are ever edited. Buffers are shared bytes, read once under the file-system
//! policy ([`access`]).
//!
//! Besides loading and saving, this layer reads what the operations act on: animation channels
//! and their tracks, the scene hierarchy, spline nodes and the movers bound to them, elements
//! by name; and it writes what they produce: accessors placed in the buffers and samplers
//! pointed at them. It names only the math below it.

pub(crate) mod access;
pub(crate) mod accessor;
pub(crate) mod animation;
pub(crate) mod atomic;
pub(crate) mod buffer;
pub(crate) mod cache;
mod cut;
pub(crate) mod document;
pub(crate) mod edit;
mod external;
pub(crate) mod follow_path;
mod glb;
pub(crate) mod json;
mod load;
pub(crate) mod names;
pub(crate) mod overwrite;
pub(crate) mod refs;
pub(crate) mod resources;
pub(crate) mod sampler;
pub(crate) mod save;
pub(crate) mod scene;
mod shed;
pub(crate) mod speed_table;
pub(crate) mod spline;
pub(crate) mod tracks;
pub(crate) mod uri;
mod validate;

use std::path::{Path, PathBuf};

use serde_json::Value;

use crate::error::{Error, Result};
use crate::math::track::{Interpolation, Track};
use animation::ChannelInfo;

pub use access::Access;
pub use atomic::{write_bytes, write_streamed};
use document::{Document, Layout};
pub use load::{load, load_bytes, load_bytes_with, load_with};
pub use resources::Resources;
pub use save::SaveOptions;

use buffer::{Buffer, Bytes};

/// A channel's sampler keys, decoded (see [`Asset::channel_data`]).
#[derive(Clone, Debug, PartialEq)]
pub struct ChannelData {
    /// Sampler interpolation.
    pub interpolation: Interpolation,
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
    pub(crate) doc: Document,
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
    /// The folders its URIs (and the speed tables it names) may reach.
    pub(crate) access: access::Access,
    /// What loading noticed but did not refuse.
    pub(crate) notes: Vec<String>,
}

impl Asset {
    /// The glTF JSON document as one value (built on each call: it costs many times the size
    /// of the JSON text).
    pub fn json(&self) -> Value {
        self.doc.to_value()
    }

    /// Whether the asset was read from a `.gltf` whose buffers are all `data:` URIs (so that a
    /// `.gltf` written from it keeps them embedded unless told otherwise).
    pub fn is_embedded(&self) -> bool {
        self.doc.len("buffers") > 0
            && self.doc.items("buffers").all(|b| {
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

    /// What loading noticed but did not refuse, e.g. a buffer file longer than its
    /// `byteLength` (of which only that much was read).
    pub fn notes(&self) -> &[String] {
        &self.notes
    }

    /// Size of the file the asset was loaded from, in bytes.
    pub fn source_size(&self) -> u64 {
        self.source_size
    }

    /// Every animation channel, with its references checked.
    ///
    /// # Errors
    ///
    /// An [`Error`] naming the file when an animation is malformed.
    pub fn channels(&self) -> Result<Vec<ChannelInfo>> {
        animation::channels(&self.doc).map_err(|k| Error::new(&self.path, k))
    }

    /// The keys of a translation channel (from [`Asset::channels`]) as a [`Track`].
    ///
    /// # Errors
    ///
    /// An [`Error`] naming the file when the channel's data cannot be read or is
    /// not a valid track (or is not `VEC3`).
    pub fn track(&self, channel: &ChannelInfo) -> Result<Track> {
        tracks::read_track(self, channel).map_err(|k| Error::new(&self.path, k))
    }

    /// The raw keys of any channel's sampler: interpolation, input times and output
    /// components, decoded to `f32` (normalized integers converted).
    ///
    /// # Errors
    ///
    /// An [`Error`] naming the file when an accessor cannot be read.
    pub fn channel_data(&self, channel: &ChannelInfo) -> Result<ChannelData> {
        let fail = |e: accessor::ReadError| Error::new(&self.path, e.into());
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
        self.doc
            .write(hasher, Layout::Compact)
            .expect("hashing does not fail");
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
