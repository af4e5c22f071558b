//! Writing an [`Asset`] as `.glb`, `.gltf` + `.bin`, or `.gltf` with an embedded buffer,
//! atomically.
//!
//! Buffer 0 is the asset's main buffer: it becomes the GLB BIN chunk, the `<stem>.bin` sidecar,
//! or a `data:` URI. Images and other buffers that live in files are written as
//! [`Resources`] says: embedded (the default for `.glb`), copied next to the output (the
//! default for a `.gltf` in another folder), or referenced by rewritten relative URIs; a
//! `.gltf` in the input's own folder keeps its URIs as they are.
//!
//! Each file is written to a temporary file in the output's folder and renamed over the target,
//! so a failure leaves neither a partial output nor a temporary file, and the input is never
//! touched unless the output names it.

use std::io::Write;
use std::path::{Path, PathBuf};

use serde_json::Value;

use super::atomic::{Staged, prepare};
use super::buffer::Buffer;
use super::document::{Document, Layout};
use super::resources::{Copied, Resources};
use super::uri::{self, Uri};
use super::{Asset, glb, json, overwrite, refs};
use crate::error::{Error, ErrorKind, Result};

/// How an asset is written. The format comes from the output's extension.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct SaveOptions {
    /// With `.gltf`: put buffer 0 in a `data:` URI instead of a `<stem>.bin` sidecar.
    pub embed: bool,
    /// How images and buffers other than 0 that live in files are written; `None` for the
    /// output's default ([`Resources::default_for`]).
    pub resources: Option<Resources>,
}

#[derive(Clone, Copy, PartialEq, Eq)]
enum Format {
    Glb,
    Gltf,
}

impl Asset {
    /// Writes the asset to `path` (`.glb` or `.gltf`, by extension), with its images and other
    /// buffers in files embedded, copied next to it (under the output's folder) or referenced,
    /// as [`SaveOptions::resources`] says; copies are put in place first.
    ///
    /// # Errors
    ///
    /// An [`Error`] naming `path` when the extension is neither, the folder does not exist or the
    /// path is a folder, a sidecar would overwrite a file the output still references, a GLB
    /// would reach 4 GiB, or writing fails; naming the asset when an image or buffer file to
    /// embed or copy is refused by the access rules, cannot be read, or (to embed in a GLB) is
    /// of a type its bytes do not tell and it has no `mimeType`. Nothing is left behind on
    /// error, but copies already in place when a later file fails.
    ///
    /// A symlink is replaced, not the file it points at; a target that is not a regular file (a
    /// device, a FIFO) is written as it is, not atomically. A new file gets mode 0666 less the
    /// umask; a replaced one keeps its mode without setuid, setgid and sticky bits. A `.gltf`
    /// and its sidecar are renamed into place under an advisory lock on their folder.
    pub fn save(&self, path: impl AsRef<Path>, options: &SaveOptions) -> Result<()> {
        let path = path.as_ref();
        self.stage(path, options)?
            .commit()
            .map_err(|(at, e)| Error::new(at, ErrorKind::Write(e)))
    }

    /// Writes the files of [`Asset::save`] in full without putting them in place: the caller
    /// commits them (with other files) or drops them, which leaves nothing behind.
    ///
    /// # Errors
    ///
    /// As [`Asset::save`], but for putting the files in place.
    pub(crate) fn stage(&self, path: impl AsRef<Path>, options: &SaveOptions) -> Result<Staged> {
        let (copies, rest) = self.stage_parts(path.as_ref(), options, None)?;
        let mut staged = Staged::default();
        for c in copies {
            staged.push(c.pending);
        }
        staged.append(rest);
        Ok(staged)
    }

    /// [`Asset::stage`] with the copies of [`Resources::Copy`] apart (to be put in place first),
    /// made under the folder `root` (lexically normal; the output's folder when `None`), which
    /// no copy leaves.
    ///
    /// # Errors
    ///
    /// As [`Asset::save`].
    pub(crate) fn stage_parts(
        &self,
        path: &Path,
        options: &SaveOptions,
        root: Option<&Path>,
    ) -> Result<(Vec<Copied>, Staged)> {
        let fail = |kind: ErrorKind| Error::new(path, kind);
        let output = |m: String| fail(ErrorKind::Output(m));
        let format = match path
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase)
            .as_deref()
        {
            Some("glb") => Format::Glb,
            Some("gltf") => Format::Gltf,
            _ => return Err(output("the output must end in .gltf or .glb".into())),
        };
        if path.is_dir() {
            return Err(output("the output is a folder".into()));
        }
        let dir = match path.parent() {
            Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
            _ => PathBuf::from("."),
        };
        if !dir.is_dir() {
            return Err(output(format!(
                "the output folder '{}' does not exist",
                dir.display()
            )));
        }
        let out_dir = uri::normalize(&dir);
        // Only the parts writing changes are copied; the rest is written from the document.
        let mut doc = self.doc.part(EDITED);
        let moved = out_dir != self.base;
        let resources = options
            .resources
            .unwrap_or(Resources::default_for(format == Format::Glb, moved));
        let mut copies = Vec::new();
        match resources {
            Resources::Embed if format == Format::Glb => self.embed_buffer_files(&mut doc)?,
            Resources::Embed => self.embed_as_data(&mut doc)?,
            Resources::Copy if moved => {
                let root = root.map_or_else(|| out_dir.clone(), uri::normalize);
                copies = self.stage_copies(&mut doc, &out_dir, &root)?;
            }
            Resources::Copy | Resources::Reference => {}
        }
        if moved && resources == Resources::Reference {
            rewrite_uris(&mut doc, &self.base, &out_dir);
        }
        self.encode_changed_data_uris(&mut doc);

        let merged;
        let mut main = self.buffers.first().and_then(Option::as_ref);
        if format == Format::Glb {
            let mut m = merge_data_buffers(&mut doc, &self.doc, &self.buffers);
            if resources == Resources::Embed {
                if let Some(mut all) = m.take().or_else(|| self.main_for_images(&mut doc)) {
                    self.embed_in_glb(&mut doc, &mut all)?;
                    m = Some(all);
                }
            }
            if let Some(m) = m {
                merged = m;
                main = Some(&merged);
            }
        }
        let mut sidecar = None;
        if let Some(main) = main {
            let b0 = doc.item_mut("buffers", 0).expect("buffer 0 exists");
            json::set(b0, "byteLength", Value::from(main.len() as u64));
            match (format, options.embed) {
                (Format::Glb, _) => json::remove(b0, "uri"),
                (Format::Gltf, true) => {
                    json::set(b0, "uri", Value::from(uri::data_uri(&main.to_vec())))
                }
                (Format::Gltf, false) => {
                    let stem = path.file_stem().unwrap_or_default();
                    let name = PathBuf::from(format!("{}.bin", stem.to_string_lossy()));
                    json::set(b0, "uri", Value::from(uri::encode_path(&name)));
                    sidecar = Some(dir.join(name));
                }
            }
        }
        if let Some(side) = &sidecar {
            check_sidecar(&doc, side, &out_dir).map_err(output)?;
        }
        overwrite::check_save(self, path, sidecar.as_deref())
            .map_err(|(at, m)| Error::new(at, ErrorKind::Output(m)))?;

        let mut staged = Staged::default();
        match format {
            Format::Glb => {
                let glb =
                    GlbWriter::new(&self.doc, &doc, main, &self.extra_chunks).map_err(output)?;
                staged
                    .push(prepare(path, |w| glb.write(w)).map_err(|e| fail(ErrorKind::Write(e)))?);
            }
            Format::Gltf => {
                // Both files are written in full before either is put in place; the sidecar
                // goes first, so that the JSON never points at a missing buffer.
                if let (Some(side), Some(main)) = (&sidecar, main) {
                    staged.push(
                        prepare(side, |w| main.write_to(w))
                            .map_err(|e| Error::new(side, ErrorKind::Write(e)))?,
                    );
                }
                // The JSON streams into its file: no second copy of the text is held.
                staged.push(
                    prepare(path, |w| self.doc.write_over(&doc, w, Layout::Pretty))
                        .map_err(|e| fail(ErrorKind::Write(e)))?,
                );
            }
        }
        Ok((copies, staged))
    }

    /// Buffer 0 to embed images in when the asset has no main buffer to append to: a new,
    /// empty buffer 0 when the document has no buffers and some image has a URI.
    fn main_for_images(&self, doc: &mut Document) -> Option<Buffer> {
        if let Some(main) = self.buffers.first() {
            return main.clone();
        }
        let any = doc.items("images").any(|i| i.get("uri").is_some());
        if !any {
            return None;
        }
        doc.push("buffers", json::object([("byteLength", Value::from(0u64))]));
        Some(Buffer::default())
    }

    /// The asset as the bytes of a `.glb` file, as [`Asset::save`] writes it to a `.glb` in the
    /// input's own folder with [`Resources::Reference`]: image and buffer URIs kept.
    ///
    /// # Errors
    ///
    /// An [`Error`] naming the asset's file when the GLB would reach 4 GiB.
    pub fn to_glb_bytes(&self) -> Result<Vec<u8>> {
        let mut doc = self.doc.part(EDITED);
        self.encode_changed_data_uris(&mut doc);
        let merged = merge_data_buffers(&mut doc, &self.doc, &self.buffers);
        let main = merged
            .as_ref()
            .or(self.buffers.first().and_then(Option::as_ref));
        if let Some(main) = main {
            let b0 = doc.item_mut("buffers", 0).expect("buffer 0 exists");
            json::set(b0, "byteLength", Value::from(main.len() as u64));
            json::remove(b0, "uri");
        }
        let glb = GlbWriter::new(&self.doc, &doc, main, &self.extra_chunks)
            .map_err(|m| Error::new(&self.path, ErrorKind::Output(m)))?;
        let mut out = Vec::with_capacity(glb.total as usize);
        glb.write(&mut out)
            .expect("writing to memory does not fail");
        Ok(out)
    }

    /// Re-encodes `data:` URIs of buffers (other than 0) whose bytes changed.
    fn encode_changed_data_uris(&self, doc: &mut Document) {
        for (i, data) in self.buffers.iter().enumerate().skip(1) {
            if !self.dirty.get(i).copied().unwrap_or(false) {
                continue;
            }
            let Some(data) = data else { continue };
            if let Some(b) = doc.item_mut("buffers", i) {
                json::set(b, "uri", Value::from(uri::data_uri(&data.to_vec())));
                json::set(b, "byteLength", Value::from(data.len() as u64));
            }
        }
    }
}

/// A GLB ready to be written: its JSON document (streamed, its length measured first), BIN
/// buffer and extra chunks.
struct GlbWriter<'a> {
    doc: &'a Document,
    over: &'a Document,
    json_len: usize,
    main: Option<&'a Buffer>,
    extra: &'a [(u32, super::buffer::Bytes)],
    total: u32,
}

impl<'a> GlbWriter<'a> {
    fn new(
        doc: &'a Document,
        over: &'a Document,
        main: Option<&'a Buffer>,
        extra: &'a [(u32, super::buffer::Bytes)],
    ) -> Result<Self, String> {
        let mut counter = Counter(0);
        doc.write_over(over, &mut counter, Layout::Compact)
            .expect("counting does not fail");
        let json_len = counter.0;
        let mut lens = vec![json_len];
        if let Some(m) = main {
            lens.push(m.len());
        }
        lens.extend(extra.iter().map(|(_, c)| c.len()));
        let total = glb::total_len(&lens);
        let total = u32::try_from(total).map_err(|_| {
            format!("the GLB would be {total} bytes; the format cannot hold 4 GiB or more")
        })?;
        Ok(GlbWriter {
            doc,
            over,
            json_len,
            main,
            extra,
            total,
        })
    }

    fn write(&self, w: &mut impl Write) -> std::io::Result<()> {
        let pad = |n: usize| n.next_multiple_of(4) - n;
        w.write_all(&glb::header(self.total))?;
        w.write_all(&glb::chunk_header(self.json_len, glb::JSON))?;
        self.doc.write_over(self.over, w, Layout::Compact)?;
        w.write_all(&b"   "[..pad(self.json_len)])?;
        if let Some(main) = self.main {
            w.write_all(&glb::chunk_header(main.len(), glb::BIN))?;
            main.write_to(w)?;
            w.write_all(&[0; 3][..pad(main.len())])?;
        }
        for (kind, chunk) in self.extra {
            w.write_all(&glb::chunk_header(chunk.len(), *kind))?;
            w.write_all(chunk)?;
            w.write_all(&[0; 3][..pad(chunk.len())])?;
        }
        Ok(())
    }
}

/// The top-level members a save may edit (buffers and images; buffer views too when buffers or
/// images are merged into a GLB's BIN chunk).
const EDITED: &[&str] = &["buffers", "images"];

/// A writer that only counts the bytes written to it.
struct Counter(usize);

impl Write for Counter {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        self.0 += buf.len();
        Ok(buf.len())
    }

    fn flush(&mut self) -> std::io::Result<()> {
        Ok(())
    }
}

/// For GLB output: moves the bytes of `data:` buffers other than 0 into buffer 0 (the BIN
/// chunk), so the file is self-contained and free of the validator's `DATA_URI_GLB` warning.
/// Only plain buffers (nothing but `uri`, `byteLength`, `name`) are moved, and only when every
/// extension in the file is known, since buffer indices are renumbered. Returns the new buffer
/// 0, or `None` when nothing moved.
fn merge_data_buffers(
    doc: &mut Document,
    full: &Document,
    buffers: &[Option<Buffer>],
) -> Option<Buffer> {
    let main = buffers.first()?.as_ref()?;
    if !refs::unknown_extensions(full).is_empty() {
        return None;
    }
    let movable: Vec<usize> = doc
        .items("buffers")
        .enumerate()
        .skip(1)
        .filter(|(i, b)| {
            let plain = b.as_object().is_some_and(|m| {
                m.keys()
                    .all(|k| matches!(k.as_str(), "uri" | "byteLength" | "name"))
            });
            let data_uri = b
                .get("uri")
                .and_then(Value::as_str)
                .is_some_and(|u| u.starts_with("data:"));
            plain && data_uri && buffers.get(*i).is_some_and(Option::is_some)
        })
        .map(|(i, _)| i)
        .collect();
    if movable.is_empty() {
        return None;
    }
    let mut out = main.clone();
    let mut base = std::collections::BTreeMap::new();
    for &i in &movable {
        let b = buffers[i].as_ref().expect("filtered on data");
        let padding = out.len().next_multiple_of(16) - out.len();
        base.insert(i, out.append_buffer(padding, b) as u64);
    }
    // Old index → (new index, offset added).
    let remap = |i: usize| -> (usize, u64) {
        match base.get(&i) {
            Some(&off) => (0, off),
            None => (i - movable.partition_point(|&m| m < i), 0),
        }
    };
    let relocate = |t: &mut Value| {
        if let Some(old) = json::index_field(t, "buffer") {
            let (new, add) = remap(old);
            json::set(t, "buffer", Value::from(new as u64));
            if add > 0 {
                let off = json::u64_field(t, "byteOffset").unwrap_or(0);
                json::set(t, "byteOffset", Value::from(off + add));
            }
        }
    };
    // Every view on a buffer after the first moved one is renumbered or relocated.
    full.lend(doc, "bufferViews");
    let first = movable[0];
    let affected = |v: &Value| {
        let on = |t: &Value| json::index_field(t, "buffer").is_some_and(|b| b >= first);
        on(v)
            || v.get("extensions")
                .and_then(|e| e.get("EXT_meshopt_compression"))
                .is_some_and(on)
    };
    let views: Vec<usize> = doc
        .items("bufferViews")
        .enumerate()
        .filter(|(_, v)| affected(v))
        .map(|(i, _)| i)
        .collect();
    for i in views {
        let v = doc.item_mut("bufferViews", i).expect("listed above");
        relocate(v);
        let meshopt = v
            .get_mut("extensions")
            .and_then(|e| e.get_mut("EXT_meshopt_compression"));
        if let Some(ext) = meshopt {
            relocate(ext);
        }
    }
    doc.retain("buffers", |i| !base.contains_key(&i));
    Some(out)
}

/// Rewrites relative `uri`s of images and of buffers other than 0 so that they resolve from
/// `out_dir` to the same files as from `base`.
fn rewrite_uris(doc: &mut Document, base: &Path, out_dir: &Path) {
    for (key, skip) in [("images", 0), ("buffers", 1)] {
        let rewrites: Vec<(usize, String)> = doc
            .items(key)
            .enumerate()
            .skip(skip)
            .filter_map(|(i, item)| {
                let u = item.get("uri").and_then(Value::as_str)?;
                let Ok(Uri::Relative(rel)) = uri::parse(u) else {
                    return None;
                };
                let target = uri::normalize(&base.join(rel));
                Some((i, uri::encode_path(&uri::relative_to(&target, out_dir))))
            })
            .collect();
        for (i, new) in rewrites {
            if let Some(item) = doc.item_mut(key, i) {
                json::set(item, "uri", Value::from(new));
            }
        }
    }
}

/// Refuses a sidecar that would overwrite a file the written document still references.
fn check_sidecar(doc: &Document, sidecar: &Path, out_dir: &Path) -> Result<(), String> {
    let side = uri::normalize(sidecar);
    for (key, skip) in [("images", 0), ("buffers", 1)] {
        for (i, item) in doc.items(key).enumerate().skip(skip) {
            let Some(u) = item.get("uri").and_then(Value::as_str) else {
                continue;
            };
            if let Ok(Uri::Relative(rel)) = uri::parse(u) {
                if uri::normalize(&out_dir.join(rel)) == side {
                    return Err(format!(
                        "the sidecar '{}' would overwrite the file of {key}[{i}]",
                        sidecar.display()
                    ));
                }
            }
        }
    }
    Ok(())
}
