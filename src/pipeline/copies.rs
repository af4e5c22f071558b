//! The files a run copies next to its outputs ([`Resources::Copy`](crate::gltf::Resources)):
//! each destination is put in place once per run, however many files of the batch share it.

use std::collections::BTreeMap;
use std::path::PathBuf;
use std::sync::Mutex;

use crate::error::{Error, ErrorKind};
use crate::gltf::overwrite;
use crate::gltf::resources::Copied;

/// The copies a run has put in place: destination (its directory entry) → the file copied.
#[derive(Debug, Default)]
pub(crate) struct Copies {
    placed: Mutex<BTreeMap<PathBuf, PathBuf>>,
}

impl Copies {
    /// Puts in place every copy of `copies` that the run has not put there yet (those it has
    /// are dropped, which removes their temporary files), and returns the destinations of all
    /// of them.
    ///
    /// # Errors
    ///
    /// An [`Error`] naming the destination when another file was copied there in this run, or
    /// when a copy cannot be put in place.
    pub(crate) fn place(&self, copies: Vec<Copied>) -> Result<Vec<PathBuf>, Error> {
        let mut placed = self
            .placed
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner);
        let mut dests = Vec::with_capacity(copies.len());
        // Every copy is checked before any is put in place.
        for c in &copies {
            if let Some(other) = placed.get(&overwrite::entry(&c.dest)) {
                if other != &c.source {
                    return Err(Error::new(
                        &c.dest,
                        ErrorKind::Output(format!(
                            "'{}' and '{}' would both be copied here",
                            other.display(),
                            c.source.display()
                        )),
                    ));
                }
            }
        }
        for c in copies {
            let key = overwrite::entry(&c.dest);
            dests.push(c.dest.clone());
            if placed.contains_key(&key) {
                continue;
            }
            c.pending
                .commit()
                .map_err(|e| Error::new(&c.dest, ErrorKind::Write(e)))?;
            placed.insert(key, c.source);
        }
        Ok(dests)
    }
}
