//! The files an output names besides itself — images, and buffers other than buffer 0 — and
//! how a save writes them ([`Resources`]): embedded (a GLB's BIN chunk, or `data:` URIs in a
//! `.gltf`), copied next to the output under the same relative path, or referenced where they
//! are by rewritten relative URIs.
//!
//! Every file is read under the asset's [`Access`](super::access::Access): a URI that leads
//! outside the input root (and the folders allowed) is refused, as when loading, so nothing
//! outside is copied or embedded. Image bytes are copied as they are, never re-encoded.

use std::collections::BTreeMap;
use std::fmt;
use std::path::{Component, Path, PathBuf};
use std::str::FromStr;

use serde_json::Value;

use super::atomic::{Pending, prepare};
use super::buffer::Buffer;
use super::document::Document;
use super::uri::{self, Uri};
use super::{Asset, access, json};
use crate::error::{Error, ErrorKind, Result};

/// How a save writes the images and the buffers other than buffer 0 that live in files.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Resources {
    /// Into the output: a `.glb`'s BIN chunk (images as buffer views with their `mimeType`,
    /// inferred from the bytes when missing), or `data:` URIs in a `.gltf`. No external URI is
    /// left.
    Embed,
    /// Each file copied next to the output under the same relative path, never outside the
    /// output folder (a path that would leave it loses its `..` steps), so that the output
    /// folder can be moved anywhere.
    Copy,
    /// Left where they are: relative URIs rewritten so that they resolve from the output's
    /// folder to the same files.
    Reference,
}

impl Resources {
    /// Every mode, with its name and a line about it.
    pub const ALL: &'static [(&'static str, &'static str, Resources)] = &[
        (
            "embed",
            "images and buffers into the .glb's BIN chunk, or data: URIs in a .gltf",
            Resources::Embed,
        ),
        (
            "copy",
            "every referenced file copied next to the output, same relative path",
            Resources::Copy,
        ),
        (
            "reference",
            "files left where they are, URIs rewritten to reach them",
            Resources::Reference,
        ),
    ];

    /// The mode a save uses when none is given: `embed` for a `.glb`; for a `.gltf`, `copy`
    /// when it is written in another folder than its input's, else `reference` (URIs kept as
    /// they are).
    pub fn default_for(glb: bool, moved: bool) -> Resources {
        match (glb, moved) {
            (true, _) => Resources::Embed,
            (false, true) => Resources::Copy,
            (false, false) => Resources::Reference,
        }
    }

    /// The mode's name, as `--resources` takes it.
    pub fn name(self) -> &'static str {
        Resources::ALL
            .iter()
            .find(|c| c.2 == self)
            .map_or("embed", |c| c.0)
    }
}

impl fmt::Display for Resources {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Resources {
    type Err = String;

    fn from_str(s: &str) -> std::result::Result<Self, Self::Err> {
        Resources::ALL
            .iter()
            .find(|c| c.0 == s)
            .map(|c| c.2)
            .ok_or_else(|| format!("expected embed, copy or reference, got {s:?}"))
    }
}

/// The media type of image bytes, from their signature: PNG, JPEG, WebP, KTX2, AVIF or GIF.
pub(crate) fn sniff_mime(bytes: &[u8]) -> Option<&'static str> {
    if bytes.starts_with(b"\x89PNG\r\n\x1a\n") {
        Some("image/png")
    } else if bytes.starts_with(&[0xFF, 0xD8, 0xFF]) {
        Some("image/jpeg")
    } else if bytes.len() >= 12 && &bytes[..4] == b"RIFF" && &bytes[8..12] == b"WEBP" {
        Some("image/webp")
    } else if bytes.starts_with(b"\xABKTX 20\xBB\r\n\x1a\n") {
        Some("image/ktx2")
    } else if bytes.len() >= 12
        && &bytes[4..8] == b"ftyp"
        && matches!(&bytes[8..12], b"avif" | b"avis")
    {
        Some("image/avif")
    } else if bytes.starts_with(b"GIF87a") || bytes.starts_with(b"GIF89a") {
        Some("image/gif")
    } else {
        None
    }
}

/// A file copied next to an output, written in full but not yet in place.
pub(crate) struct Copied {
    /// The file copied (canonical).
    pub(crate) source: PathBuf,
    /// Where it goes.
    pub(crate) dest: PathBuf,
    /// The copy, to put in place.
    pub(crate) pending: Pending,
}

impl fmt::Debug for Copied {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Copied")
            .field("source", &self.source)
            .field("dest", &self.dest)
            .finish()
    }
}

/// A resource of the written document that lives in a file.
struct External {
    /// `images` or `buffers`.
    key: &'static str,
    index: usize,
    /// The URI as a path (percent-decoded), relative to the input's folder.
    rel: PathBuf,
    /// The file it names (canonical, inside the access's folders).
    file: PathBuf,
}

impl External {
    fn fail(&self, problem: String) -> ErrorKind {
        match self.key {
            "images" => ErrorKind::Image {
                index: self.index,
                problem,
            },
            _ => ErrorKind::Buffer {
                index: self.index,
                problem,
            },
        }
    }
}

impl Asset {
    /// The images and buffers (other than 0, unchanged since loading) of `doc` that name files
    /// by relative URIs, each resolved under the asset's access.
    fn externals(&self, doc: &Document) -> Result<Vec<External>> {
        let mut out = Vec::new();
        for (key, skip) in [("images", 0), ("buffers", 1)] {
            for (index, item) in doc.items(key).enumerate().skip(skip) {
                let Some(u) = item.get("uri").and_then(Value::as_str) else {
                    continue;
                };
                if key == "buffers" && self.dirty.get(index).copied().unwrap_or(false) {
                    continue;
                }
                let Ok(Uri::Relative(rel)) = uri::parse(u) else {
                    continue;
                };
                let e = External {
                    key,
                    index,
                    file: PathBuf::new(),
                    rel,
                };
                let file = self
                    .access
                    .resolve(&self.base.join(&e.rel))
                    .map_err(|m| self.fail(e.fail(format!("URI {u:?} {m}"))))?;
                out.push(External { file, ..e });
            }
        }
        Ok(out)
    }

    fn fail(&self, kind: ErrorKind) -> Error {
        Error::new(&self.path, kind)
    }

    /// The bytes of an external resource: a buffer's as loaded, an image's read now.
    fn resource_bytes(&self, e: &External) -> Result<Vec<u8>> {
        if e.key == "buffers" {
            if let Some(Some(b)) = self.buffers.get(e.index) {
                return Ok(b.to_vec());
            }
        }
        access::read_regular(&e.file).map_err(|err| {
            self.fail(e.fail(format!(
                "cannot read '{}' to write it with the output: {err}",
                e.file.display()
            )))
        })
    }

    /// Feeds the bytes of every image file the asset names to `hasher` (a missing or unreadable
    /// one as a marker), since an embedded or copied image is part of the output.
    pub(crate) fn hash_images_into(&self, hasher: &mut blake3::Hasher) {
        let Ok(externals) = self.externals(&self.doc) else {
            hasher.update(b"refused");
            return;
        };
        for e in externals.iter().filter(|e| e.key == "images") {
            match access::read_regular(&e.file) {
                Ok(bytes) => {
                    hasher.update(&(bytes.len() as u64).to_le_bytes());
                    hasher.update(&bytes);
                }
                Err(_) => {
                    hasher.update(b"missing");
                }
            }
        }
    }

    /// For GLB output: appends every image of `doc` that lives in a file or a `data:` URI to
    /// `main` (the BIN chunk, buffer 0) as a new buffer view, sets its `mimeType` (from the
    /// bytes when it has none) and removes its `uri`. A file named by several images is
    /// appended once.
    ///
    /// # Errors
    ///
    /// An [`Error`] naming the asset when an image cannot be read or its type cannot be told.
    pub(crate) fn embed_in_glb(&self, doc: &mut Document, main: &mut Buffer) -> Result<()> {
        self.doc.lend(doc, "bufferViews");
        let externals = self.externals(doc)?;
        let mut files: BTreeMap<usize, &External> = BTreeMap::new();
        for e in &externals {
            if e.key == "images" {
                files.insert(e.index, e);
            }
        }
        let mut placed: BTreeMap<PathBuf, (usize, usize)> = BTreeMap::new();
        for index in 0..doc.len("images") {
            let Some(image) = doc.item("images", index) else {
                continue;
            };
            let Some(u) = image.get("uri").and_then(Value::as_str).map(str::to_string) else {
                continue;
            };
            let mime = image
                .get("mimeType")
                .and_then(Value::as_str)
                .map(str::to_string);
            let fail = |problem: String| self.fail(ErrorKind::Image { index, problem });
            let (range, sniffed) = match (files.get(&index), uri::parse(&u)) {
                (Some(e), _) => {
                    let at = match placed.get(&e.file) {
                        Some(&r) => r,
                        None => {
                            let bytes = self.resource_bytes(e)?;
                            let r = append(main, bytes);
                            placed.insert(e.file.clone(), r);
                            r
                        }
                    };
                    let head = main.get(at.0..at.0 + at.1.min(16)).unwrap_or(&[]);
                    (at, sniff_mime(head))
                }
                (None, Ok(Uri::Data(bytes))) => {
                    let sniffed = sniff_mime(&bytes).or_else(|| data_mime(&u));
                    (append(main, bytes), sniffed)
                }
                // Remote images stay as they are.
                _ => continue,
            };
            let mime = mime.or(sniffed.map(str::to_string)).ok_or_else(|| {
                fail(format!(
                    "URI {u:?}: its bytes are not a PNG, JPEG, WebP, KTX2, AVIF or GIF image \
                     and it has no mimeType, so it cannot be embedded (--resources copy or \
                     reference keeps it a file)"
                ))
            })?;
            let view = doc.push(
                "bufferViews",
                json::object([
                    ("buffer", Value::from(0u64)),
                    ("byteOffset", Value::from(range.0 as u64)),
                    ("byteLength", Value::from(range.1 as u64)),
                ]),
            );
            let image = doc.item_mut("images", index).expect("listed above");
            json::remove(image, "uri");
            json::set(image, "bufferView", Value::from(view as u64));
            json::set(image, "mimeType", Value::from(mime));
        }
        Ok(())
    }

    /// For GLB output: gives every buffer other than 0 that lives in a file a `data:` URI, so
    /// that the buffers merged into the BIN chunk include it (those that cannot be merged keep
    /// the `data:` URI).
    ///
    /// # Errors
    ///
    /// An [`Error`] naming the asset when a URI is refused.
    pub(crate) fn embed_buffer_files(&self, doc: &mut Document) -> Result<()> {
        let externals = self.externals(doc)?;
        self.embed_buffers_as_data(doc, &externals)
    }

    /// For `.gltf` output: gives every image and every buffer other than 0 that lives in a file
    /// a `data:` URI of its bytes (images with their `mimeType`, or the type their bytes show).
    ///
    /// # Errors
    ///
    /// An [`Error`] naming the asset when a file cannot be read.
    pub(crate) fn embed_as_data(&self, doc: &mut Document) -> Result<()> {
        let externals = self.externals(doc)?;
        for e in externals.iter().filter(|e| e.key == "images") {
            let bytes = self.resource_bytes(e)?;
            let image = doc.item_mut("images", e.index).expect("listed");
            let mime = image
                .get("mimeType")
                .and_then(Value::as_str)
                .or(sniff_mime(&bytes))
                .unwrap_or("application/octet-stream")
                .to_string();
            json::set(image, "uri", Value::from(uri::data_uri_of(&mime, &bytes)));
        }
        self.embed_buffers_as_data(doc, &externals)
    }

    fn embed_buffers_as_data(&self, doc: &mut Document, externals: &[External]) -> Result<()> {
        for e in externals.iter().filter(|e| e.key == "buffers") {
            let bytes = self.resource_bytes(e)?;
            if let Some(b) = doc.item_mut("buffers", e.index) {
                json::set(b, "uri", Value::from(uri::data_uri(&bytes)));
            }
        }
        Ok(())
    }

    /// For output into `out_dir` (absolute, lexically normal) under the folder `root` (the
    /// output folder of a batch, or `out_dir` itself): plans a copy of every file an image or
    /// buffer (other than 0) of `doc` names, under the same relative path from `out_dir` as
    /// from the input's folder when that stays inside `root`, else under that path without its
    /// `..` steps (and with `-2`, `-3`, … before the extension when another file is there
    /// already), and points the URIs at the copies. Each file is copied once however many
    /// elements name it; a file that is already where its copy would go is not copied.
    ///
    /// # Errors
    ///
    /// An [`Error`] naming the asset when a file cannot be read, or a copy would overwrite a
    /// file the asset reads; an [`Error`] naming the copy when it cannot be written.
    pub(crate) fn stage_copies(
        &self,
        doc: &mut Document,
        out_dir: &Path,
        root: &Path,
    ) -> Result<Vec<Copied>> {
        let externals = self.externals(doc)?;
        // Source → (destination, URI relative to the output; None to keep the URI's text).
        let mut planned: BTreeMap<PathBuf, (PathBuf, Option<String>)> = BTreeMap::new();
        let mut taken: BTreeMap<PathBuf, PathBuf> = BTreeMap::new();
        let mut copies = Vec::new();
        for e in &externals {
            let (dest, new_uri) = match planned.get(&e.file) {
                Some(p) => p.clone(),
                None => {
                    let (mut dest, mut rel, mut kept) = {
                        let same = uri::normalize(&out_dir.join(&e.rel));
                        if same.starts_with(root) && same != root {
                            (same, e.rel.clone(), true)
                        } else {
                            let inside: PathBuf = e
                                .rel
                                .components()
                                .filter(|c| matches!(c, Component::Normal(_)))
                                .collect();
                            (out_dir.join(&inside), inside, false)
                        }
                    };
                    let mut n = 2;
                    while taken.get(&dest).is_some_and(|s| s != &e.file) {
                        rel = numbered(&rel, n);
                        dest = uri::normalize(&out_dir.join(&rel));
                        kept = false;
                        n += 1;
                    }
                    taken.insert(dest.clone(), e.file.clone());
                    let new_uri = (!kept).then(|| uri::encode_path(&rel));
                    if access::locate(&dest) != e.file {
                        copies.push(self.stage_copy(e, &dest)?);
                    }
                    planned.insert(e.file.clone(), (dest.clone(), new_uri.clone()));
                    (dest, new_uri)
                }
            };
            let _ = dest;
            if let Some(u) = new_uri {
                if let Some(item) = doc.item_mut(e.key, e.index) {
                    json::set(item, "uri", Value::from(u));
                }
            }
        }
        Ok(copies)
    }

    /// The copy of `e` at `dest`, written in full (its folder created), not yet in place.
    fn stage_copy(&self, e: &External, dest: &Path) -> Result<Copied> {
        super::overwrite::check_save(self, dest, None).map_err(|(at, m)| {
            let m = format!("copying '{}' here: {m}", e.file.display());
            Error::new(at, ErrorKind::Output(m))
        })?;
        let bytes = self.resource_bytes(e)?;
        if let Some(dir) = dest.parent() {
            std::fs::create_dir_all(dir)
                .map_err(|err| Error::new(dir, ErrorKind::CreateFolder(err)))?;
        }
        let pending = prepare(dest, |w| w.write_all(&bytes))
            .map_err(|err| Error::new(dest, ErrorKind::Write(err)))?;
        Ok(Copied {
            source: e.file.clone(),
            dest: dest.to_path_buf(),
            pending,
        })
    }
}

use std::io::Write as _;

/// Appends `bytes` to `main` at a 4-byte boundary: (offset, length).
fn append(main: &mut Buffer, bytes: Vec<u8>) -> (usize, usize) {
    let len = bytes.len();
    let padding = main.len().next_multiple_of(4) - main.len();
    (main.append(padding, bytes), len)
}

/// The media type a `data:` URI declares, if any.
fn data_mime(u: &str) -> Option<&'static str> {
    let meta = u.strip_prefix("data:")?.split([';', ',']).next()?;
    [
        "image/png",
        "image/jpeg",
        "image/webp",
        "image/ktx2",
        "image/avif",
        "image/gif",
    ]
    .into_iter()
    .find(|m| meta.eq_ignore_ascii_case(m))
}

/// `rel` with `-n` before its extension (`tex/a.png` → `tex/a-2.png`).
fn numbered(rel: &Path, n: usize) -> PathBuf {
    let original: PathBuf = rel
        .components()
        .filter(|c| matches!(c, Component::Normal(_)))
        .collect();
    let stem = original.file_stem().unwrap_or_default().to_string_lossy();
    let name = match original.extension() {
        Some(ext) => format!("{stem}-{n}.{}", ext.to_string_lossy()),
        None => format!("{stem}-{n}"),
    };
    original.with_file_name(name)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn image_types_are_told_by_their_bytes() {
        assert_eq!(sniff_mime(b"\x89PNG\r\n\x1a\n...."), Some("image/png"));
        assert_eq!(sniff_mime(&[0xFF, 0xD8, 0xFF, 0xE0]), Some("image/jpeg"));
        assert_eq!(sniff_mime(b"RIFF\0\0\0\0WEBPVP8 "), Some("image/webp"));
        assert_eq!(sniff_mime(b"\xABKTX 20\xBB\r\n\x1a\n"), Some("image/ktx2"));
        assert_eq!(sniff_mime(b"\0\0\0\x1cftypavif"), Some("image/avif"));
        assert_eq!(sniff_mime(b"GIF89a"), Some("image/gif"));
        assert_eq!(sniff_mime(b"hello"), None);
        assert_eq!(data_mime("data:image/png;base64,AAAA"), Some("image/png"));
        assert_eq!(data_mime("data:;base64,AAAA"), None);
    }

    #[test]
    fn modes_parse_and_default_by_output() {
        for (name, _, mode) in Resources::ALL {
            assert_eq!(name.parse::<Resources>().unwrap(), *mode);
            assert_eq!(mode.to_string(), *name);
        }
        assert!("inline".parse::<Resources>().is_err());
        assert_eq!(Resources::default_for(true, false), Resources::Embed);
        assert_eq!(Resources::default_for(false, true), Resources::Copy);
        assert_eq!(Resources::default_for(false, false), Resources::Reference);
        assert_eq!(
            numbered(Path::new("../tex/a b.png"), 2),
            PathBuf::from("tex/a b-2.png")
        );
    }
}
