//! Loading a `.gltf` (with `.bin` files or `data:` URIs) or a `.glb` into an [`Asset`].

use std::path::Path;

use serde_json::Value;

use super::access::{self, Access};
use super::buffer::{Buffer, Bytes};
use super::document::Document;
use super::external::Files;
use super::uri;
use super::{Asset, glb, json};
use crate::error::{Error, ErrorKind, Result};

/// Reads a glTF 2.0 file and the buffers it references (images are checked, not read), with
/// the root of a file given by name ([`Access::for_file`]): the current folder when the file
/// lies under it, else the file's own folder.
///
/// The container is recognised by content, not by extension: a file that starts with `glTF` is
/// read as GLB, anything else as JSON.
///
/// # Errors
///
/// An [`Error`] naming `path` when the file cannot be read or is not a regular file, the
/// container or JSON is malformed, the document is not glTF 2.0, or a buffer is missing,
/// unreadable or shorter than its `byteLength`, or a buffer or image URI is refused by the
/// access rules (see [`load_with`]).
pub fn load(path: impl AsRef<Path>) -> Result<Asset> {
    let path = path.as_ref();
    load_with(path, &Access::for_file(path))
}

/// [`load`] with the folders the file's URIs may reach: `access`'s root and allowed folders.
///
/// A buffer or image URI that is absolute, climbs out of them (`../`, also percent-encoded) or
/// resolves through a symbolic link to a place outside them is refused, and so is one that
/// names a FIFO, socket, device or folder; a missing image is not an error. A buffer file is
/// read once, however many buffers name it, and only up to the longest `byteLength` they
/// declare; a longer file adds a note ([`Asset::notes`]).
///
/// # Errors
///
/// As [`load`].
pub fn load_with(path: impl AsRef<Path>, access: &Access) -> Result<Asset> {
    let path = path.as_ref();
    let bytes = access::read_regular(path).map_err(|e| Error::new(path, ErrorKind::Read(e)))?;
    load_bytes_with(bytes, path, access)
}

/// Reads a glTF 2.0 file from its bytes, as [`load`] does: `path` names it in errors, and
/// relative URIs resolve against its folder.
///
/// # Errors
///
/// As [`load`].
pub fn load_bytes(bytes: Vec<u8>, path: impl AsRef<Path>) -> Result<Asset> {
    let path = path.as_ref();
    load_bytes_with(bytes, path, &Access::for_file(path))
}

/// [`load_bytes`] with the folders the file's URIs may reach, as [`load_with`].
///
/// # Errors
///
/// As [`load`].
pub fn load_bytes_with(bytes: Vec<u8>, path: impl AsRef<Path>, access: &Access) -> Result<Asset> {
    let path = path.as_ref();
    let fail = |kind: ErrorKind| Error::new(path, kind);
    if bytes.is_empty() {
        return Err(fail(ErrorKind::Empty));
    }
    let size = bytes.len() as u64;
    let file = Bytes::new(bytes);
    let looks_glb = glb::is_glb(&file)
        || path
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("glb"));
    let (json_bytes, bin, extra_chunks) = if looks_glb {
        let parts = glb::parse(&file).map_err(|m| fail(ErrorKind::Glb(m)))?;
        let bin = parts.bin.map(|r| file.slice(r));
        let extra = parts
            .extra
            .into_iter()
            .map(|(kind, r)| (kind, file.slice(r)))
            .collect();
        (file.slice(parts.json), bin, extra)
    } else {
        (file.clone(), None, Vec::new())
    };
    let text = if json_bytes.starts_with(b"\xEF\xBB\xBF") {
        json_bytes.slice(3..json_bytes.len())
    } else {
        json_bytes
    };
    let doc = Document::parse(text).map_err(|e| fail(ErrorKind::Json(e)))?;
    check_document(&doc).map_err(|m| fail(ErrorKind::NotGltf(m)))?;
    super::validate::integers(&doc).map_err(fail)?;
    let base = uri::normalize(path.parent().unwrap_or(Path::new(".")));
    let mut files = Files::new(&doc, &base, access);
    let buffers = load_buffers(&doc, bin, looks_glb, &mut files).map_err(fail)?;
    files.check_images(&doc).map_err(fail)?;
    let notes = std::mem::take(&mut files.notes);
    super::validate::structure(&doc, &buffers).map_err(fail)?;
    Ok(Asset {
        doc,
        dirty: vec![false; buffers.len()],
        buffers,
        path: path.to_path_buf(),
        base,
        extra_chunks,
        source_size: size,
        access: access.clone(),
        notes,
    })
}

fn check_document(doc: &Document) -> Result<(), String> {
    let asset = doc.get("asset");
    let version = asset
        .as_deref()
        .and_then(|a| a.get("version"))
        .and_then(Value::as_str)
        .ok_or("asset.version is missing")?;
    if !version.starts_with("2.") {
        return Err(format!(
            "asset.version is {version:?}; only 2.x is supported"
        ));
    }
    for key in [
        "accessors",
        "animations",
        "bufferViews",
        "buffers",
        "nodes",
        "meshes",
        "skins",
    ] {
        if doc.has(key) && !doc.is_array(key) {
            return Err(format!("'{key}' is not an array"));
        }
    }
    Ok(())
}

fn load_buffers(
    doc: &Document,
    bin: Option<Bytes>,
    glb: bool,
    files: &mut Files<'_>,
) -> Result<Vec<Option<Buffer>>, ErrorKind> {
    let mut out = Vec::new();
    for (index, b) in doc.items("buffers").enumerate() {
        let fail = |problem: String| ErrorKind::Buffer { index, problem };
        if !b.is_object() {
            return Err(fail("is not an object".into()));
        }
        let length = json::u64_field(&b, "byteLength")
            .ok_or_else(|| fail("has no valid byteLength".into()))?;
        let data = match b.get("uri") {
            None if index == 0 && glb => match &bin {
                None => None,
                Some(chunk) => {
                    if (chunk.len() as u64) < length {
                        return Err(fail(format!(
                            "the GLB BIN chunk has {} bytes, but byteLength says {length}",
                            chunk.len()
                        )));
                    }
                    Some(chunk.slice(0..length as usize))
                }
            },
            None => None,
            Some(Value::String(u)) => Some(files.buffer(u, length).map_err(fail)?),
            Some(_) => return Err(fail("uri is not a string".into())),
        };
        out.push(data.map(Buffer::from_bytes));
    }
    Ok(out)
}
