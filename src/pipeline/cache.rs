//! `--cache DIR`: a record of the last successful bake of each input, keyed by a hash of
//! everything the bake depends on, so that a file unchanged since is skipped.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::error::{Error, ErrorKind};
use crate::gltf::atomic::write_bytes;
use crate::gltf::{Asset, access, uri};
use crate::ops::report::VERSION;
use crate::pipeline::settings::Settings;

/// The record's file name in the cache folder.
pub(crate) const MANIFEST: &str = "arcbake-cache.json";

/// The cache's record of successful bakes: input → key of what produced its output.
#[derive(Debug, Default, Serialize, Deserialize)]
pub(crate) struct Manifest {
    version: u32,
    entries: BTreeMap<String, CacheEntry>,
}

/// One successful bake: the key of what produced it, and where it was written.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub(crate) struct CacheEntry {
    pub key: String,
    pub output: String,
    /// The files copied next to the output (`--resources copy`), which must still be there.
    #[serde(default)]
    pub resources: Vec<String>,
}

impl Manifest {
    /// The record in the cache folder `dir`, which is created if missing; a record that cannot
    /// be read or does not parse counts as empty (every file is baked again).
    ///
    /// # Errors
    ///
    /// [`ErrorKind::CreateFolder`] naming `dir`.
    pub(crate) fn open(dir: &Path) -> Result<Manifest, Error> {
        std::fs::create_dir_all(dir).map_err(|e| Error::new(dir, ErrorKind::CreateFolder(e)))?;
        let path = dir.join(MANIFEST);
        if !path.is_file() {
            return Ok(Manifest::default());
        }
        Ok(access::read_regular_text(&path)
            .ok()
            .and_then(|t| serde_json::from_str(&t).ok())
            .unwrap_or_default())
    }

    /// The last successful bake of `input`.
    pub(crate) fn entry(&self, input: &Path) -> Option<&CacheEntry> {
        self.entries.get(&key_of(input))
    }

    /// Records a successful bake of `input`.
    pub(crate) fn record(&mut self, input: &Path, entry: CacheEntry) {
        self.entries.insert(key_of(input), entry);
    }

    /// Writes the record into the cache folder `dir` (atomically).
    ///
    /// # Errors
    ///
    /// [`ErrorKind::Write`] naming the record's file.
    pub(crate) fn save(mut self, dir: &Path) -> Result<(), Error> {
        self.version = 1;
        let path: PathBuf = dir.join(MANIFEST);
        let text = serde_json::to_string_pretty(&self).expect("manifest serializes");
        write_bytes(&path, text.as_bytes()).map_err(|e| Error::new(&path, ErrorKind::Write(e)))
    }
}

/// The record's key for an input: its normalized path.
fn key_of(input: &Path) -> String {
    uri::normalize(input).display().to_string()
}

/// A hash of everything a bake depends on: the tool's version, the effective settings (and a
/// speed table's content), the output and picture paths, and the asset's document, buffers and
/// image files (which the output may embed or copy).
pub(crate) fn cache_key(
    asset: &Asset,
    settings: &Settings,
    output: &Path,
    plot: Option<&Path>,
) -> String {
    let mut h = blake3::Hasher::new();
    h.update(VERSION.as_bytes());
    h.update(&[0]);
    h.update(
        serde_json::to_string(settings)
            .unwrap_or_default()
            .as_bytes(),
    );
    h.update(&[0]);
    // A speed table's content, not only its name.
    if let Some(file) = settings
        .speed
        .as_deref()
        .and_then(|s| s.strip_prefix("table:"))
    {
        h.update(&access::read_regular(Path::new(file)).unwrap_or_default());
        h.update(&[0]);
    }
    h.update(uri::normalize(output).to_string_lossy().as_bytes());
    h.update(&[0]);
    if let Some(p) = plot {
        h.update(uri::normalize(p).to_string_lossy().as_bytes());
    }
    h.update(&[0]);
    asset.hash_into(&mut h);
    asset.hash_images_into(&mut h);
    h.finalize().to_hex().to_string()
}
