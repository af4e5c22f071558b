//! The files a glTF document names by URI, read as its [`Access`] allows: buffer files once
//! each, up to the longest `byteLength` that names them, and image files checked but not read.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use serde_json::Value;

use super::document::Document;

use super::access::{self, Access};
use super::buffer::Bytes;
use super::json;
use super::uri::{self, Uri};
use crate::error::ErrorKind;

/// The external files of one document, read at most once each.
pub(crate) struct Files<'a> {
    base: &'a Path,
    access: &'a Access,
    /// The longest `byteLength` of the buffers that name each file, by the file's canonical path.
    wanted: HashMap<PathBuf, u64>,
    /// What was read, by canonical path.
    read: HashMap<PathBuf, Bytes>,
    /// What was noticed but not refused (a file longer than its buffers), in buffer order.
    pub(crate) notes: Vec<String>,
}

impl<'a> Files<'a> {
    /// The files of `doc`'s buffers, whose relative URIs resolve against `base` (an absolute,
    /// lexically normal folder).
    pub(crate) fn new(doc: &Document, base: &'a Path, access: &'a Access) -> Files<'a> {
        let mut wanted: HashMap<PathBuf, u64> = HashMap::new();
        for b in doc.items("buffers") {
            let (Some(u), Some(length)) = (
                b.get("uri").and_then(Value::as_str),
                json::u64_field(&b, "byteLength"),
            ) else {
                continue;
            };
            if u.starts_with("data:") {
                continue;
            }
            if let Ok(Uri::Relative(p)) = uri::parse(u) {
                let at = wanted.entry(access::locate(&base.join(p))).or_default();
                *at = (*at).max(length);
            }
        }
        Files {
            base,
            access,
            wanted,
            read: HashMap::new(),
            notes: Vec::new(),
        }
    }

    /// The first `length` bytes that buffer `uri` names: a `data:` URI decoded, or a regular
    /// file inside the access's folders.
    ///
    /// # Errors
    ///
    /// A message (for buffer `index`) when the URI is remote, does not decode, leads outside
    /// the folders allowed, names something that is not a regular file or cannot be read, or
    /// holds fewer than `length` bytes.
    pub(crate) fn buffer(&mut self, u: &str, length: u64) -> Result<Bytes, String> {
        let (bytes, what) = match uri::parse(u)? {
            Uri::Data(d) => (Bytes::new(d), "the data URI".to_string()),
            Uri::Absolute(a) => return Err(format!("remote URI {a:?} is not supported")),
            Uri::Relative(p) => {
                let file = self
                    .access
                    .resolve(&self.base.join(&p))
                    .map_err(|e| format!("URI {u:?} {e}"))?;
                let what = format!("'{}'", file.display());
                (self.file(&file, length)?, what)
            }
        };
        if (bytes.len() as u64) < length {
            return Err(format!(
                "{what} has {} bytes, but byteLength says {length}",
                bytes.len()
            ));
        }
        Ok(bytes.slice(0..length as usize))
    }

    /// The bytes of the regular file at the canonical path `file`, read once up to the longest
    /// length any buffer asks of it.
    fn file(&mut self, file: &Path, length: u64) -> Result<Bytes, String> {
        if let Some(b) = self.read.get(file) {
            return Ok(b.clone());
        }
        let limit = self.wanted.get(file).copied().unwrap_or(0).max(length);
        let (data, size) = access::read_prefix(file, limit)
            .map_err(|e| format!("cannot read '{}': {e}", file.display()))?;
        if size > limit {
            self.notes.push(format!(
                "'{}' has {size} bytes, more than the {limit} its buffers declare: only those were read",
                file.display()
            ));
        }
        let bytes = Bytes::new(data);
        self.read.insert(file.to_path_buf(), bytes.clone());
        Ok(bytes)
    }

    /// Checks every image URI of `doc` without reading the files: a relative reference must lead
    /// inside the access's folders, and what it names, if it exists, must be a regular file. A
    /// missing image is not an error; `data:` and remote URIs are left alone, but `file:` URIs
    /// (absolute paths) are refused.
    ///
    /// # Errors
    ///
    /// [`ErrorKind::Image`] for the first image refused.
    pub(crate) fn check_images(&self, doc: &Document) -> Result<(), ErrorKind> {
        for (index, image) in doc.items("images").enumerate() {
            let fail = |problem: String| ErrorKind::Image { index, problem };
            let Some(u) = image.get("uri").and_then(Value::as_str) else {
                continue;
            };
            if u.starts_with("data:") {
                continue;
            }
            let p = match uri::parse(u).map_err(fail)? {
                Uri::Relative(p) => p,
                Uri::Absolute(a) if a.get(..5).is_some_and(|s| s.eq_ignore_ascii_case("file:")) => {
                    return Err(fail(format!(
                        "URI {u:?} is an absolute file: URI (only relative references are read)"
                    )));
                }
                Uri::Absolute(_) | Uri::Data(_) => continue,
            };
            let file = self
                .access
                .resolve(&self.base.join(&p))
                .map_err(|e| fail(format!("URI {u:?} {e}")))?;
            access::check_regular(&file).map_err(|e| {
                fail(match e.kind() {
                    std::io::ErrorKind::InvalidInput => format!("'{}' {e}", file.display()),
                    _ => format!("cannot check '{}': {e}", file.display()),
                })
            })?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn a_file_is_read_once_up_to_the_longest_buffer() {
        let dir = tempfile::tempdir().unwrap();
        let base = access::locate(dir.path());
        std::fs::write(base.join("d.bin"), (0u8..20).collect::<Vec<_>>()).unwrap();
        let doc = Document::from_value(json!({ "buffers": [
            { "byteLength": 8, "uri": "d.bin" },
            { "byteLength": 16, "uri": "./d.bin" },
        ] }));
        let access = Access::new(&base);
        let mut files = Files::new(&doc, &base, &access);
        assert_eq!(
            &*files.buffer("d.bin", 8).unwrap(),
            &(0u8..8).collect::<Vec<_>>()[..]
        );
        // The first read took the 16 bytes the second buffer needs: the file is not read again.
        std::fs::remove_file(base.join("d.bin")).unwrap();
        assert_eq!(files.buffer("./d.bin", 16).unwrap().len(), 16);
        assert_eq!(
            files.notes.len(),
            1,
            "20 bytes, 16 declared: {:?}",
            files.notes
        );
        let err = files.buffer("../d.bin", 4).unwrap_err();
        assert!(err.starts_with("URI \"../d.bin\" leads to"), "{err}");
    }

    #[test]
    fn images_are_checked_not_read() {
        let dir = tempfile::tempdir().unwrap();
        let base = access::locate(dir.path());
        let access = Access::new(&base);
        let files = Files::new(&Document::from_value(json!({})), &base, &access);
        let ok = Document::from_value(json!({ "images": [
            { "uri": "missing.png" }, { "uri": "https://example.com/t.png" },
            { "uri": "data:image/png;base64,AAAA" }, { "bufferView": 0 },
        ] }));
        assert!(files.check_images(&ok).is_ok());
        for (uri, problem) in [
            ("../x.png", "outside the input root"),
            ("/etc/x.png", "outside the input root"),
            ("%2E%2E/x.png", "outside the input root"),
            ("file:///etc/passwd", "absolute file: URI"),
            ("", "is a folder"),
        ] {
            let doc =
                Document::from_value(json!({ "images": [{ "uri": "a.png" }, { "uri": uri }] }));
            match files.check_images(&doc) {
                Err(ErrorKind::Image {
                    index: 1,
                    problem: p,
                }) => {
                    assert!(p.contains(problem), "{uri}: {p}")
                }
                other => panic!("{uri}: {other:?}"),
            }
        }
    }
}
