//! The files a run reads, and refusing any write over one of them.
//!
//! A write replaces a **directory entry**: its folder, canonical (symlinked folders followed;
//! a folder that does not exist yet is its nearest existing folder, canonical, with the rest),
//! joined with its name. A symlink at the end is not followed: it is replaced (see
//! [`atomic`](super::atomic)). A read goes through its path's entry and, when that is a
//! symlink, through the entries of every link it leads through down to the file. A write
//! overwrites a read when its entry is one of those.
//!
//! What a glTF reads: the file itself, and every relative `uri` of its buffers and images
//! (percent-decoded, against the file's folder). `data:` and remote URIs read no file.

use std::borrow::Cow;
use std::collections::BTreeMap;
use std::ffi::OsString;
use std::fs;
use std::io::Read;
use std::path::{Path, PathBuf};

use serde::Deserialize;

use super::uri::{self, Uri};
use super::{Asset, glb};

/// The folder `dir`, canonical; when it does not exist yet, its nearest existing folder,
/// canonical, joined with the rest.
pub(crate) fn canonical_folder(dir: &Path) -> PathBuf {
    let absolute = std::path::absolute(dir).unwrap_or_else(|_| dir.to_path_buf());
    let mut rest: Vec<OsString> = Vec::new();
    let mut at = absolute.as_path();
    loop {
        if let Ok(c) = fs::canonicalize(at) {
            let joined = rest.iter().rev().fold(c, |p, n| p.join(n));
            return uri::normalize(&joined);
        }
        match (at.parent(), at.file_name()) {
            (Some(parent), Some(name)) => {
                rest.push(name.to_os_string());
                at = parent;
            }
            _ => return uri::normalize(&absolute),
        }
    }
}

/// The directory entry that writing `path` replaces (see the module).
pub(crate) fn entry(path: &Path) -> PathBuf {
    let absolute = std::path::absolute(path).unwrap_or_else(|_| path.to_path_buf());
    match (absolute.parent(), absolute.file_name()) {
        (Some(dir), Some(name)) => canonical_folder(dir).join(name),
        _ => canonical_folder(&absolute),
    }
}

/// The entries a read of `path` goes through: its own, then those of the symlinks it leads
/// through (at most 40), down to the file.
fn read_entries(path: &Path) -> Vec<PathBuf> {
    let mut out = vec![entry(path)];
    let mut p = path.to_path_buf();
    for _ in 0..40 {
        let Ok(to) = fs::read_link(&p) else { break };
        p = if to.is_absolute() {
            to
        } else {
            p.parent().unwrap_or(Path::new(".")).join(to)
        };
        out.push(entry(&p));
    }
    out
}

/// A file a glTF reads besides itself.
#[derive(Clone, Debug, PartialEq)]
struct Reference {
    /// `buffer 0`, `image 2`.
    what: String,
    /// Buffer 0 (the one a `.gltf` output writes as its sidecar).
    main_buffer: bool,
    /// The entries reading it goes through.
    file: Vec<PathBuf>,
}

/// What one glTF file reads.
#[derive(Clone, Debug)]
struct Reads {
    /// The entries reading the input goes through.
    input: Vec<PathBuf>,
    references: Vec<Reference>,
    /// Every buffer is a `data:` URI (a `.gltf` written from it keeps them embedded).
    embedded: bool,
}

/// The references among `(kind, index, uri)`, against the folder `base`.
fn references<'a>(
    base: &Path,
    uris: impl Iterator<Item = (&'a str, usize, &'a str)>,
) -> Vec<Reference> {
    uris.filter(|(_, _, u)| !u.starts_with("data:"))
        .filter_map(|(kind, i, u)| match uri::parse(u) {
            Ok(Uri::Relative(rel)) => Some(Reference {
                what: format!("{kind} {i}"),
                main_buffer: kind == "buffer" && i == 0,
                file: read_entries(&base.join(rel)),
            }),
            _ => None,
        })
        .collect()
}

/// What a loaded asset reads, from its document.
fn reads_of_asset(asset: &Asset) -> Reads {
    let uris = |key: &'static str, kind: &'static str| -> Vec<(&'static str, usize, String)> {
        asset
            .doc
            .items(key)
            .enumerate()
            .filter_map(|(i, item)| Some((kind, i, item.get("uri")?.as_str()?.to_string())))
            .collect()
    };
    let all: Vec<(&str, usize, String)> = uris("buffers", "buffer")
        .into_iter()
        .chain(uris("images", "image"))
        .collect();
    let refs = references(
        &asset.base,
        all.iter().map(|(kind, i, u)| (*kind, *i, u.as_str())),
    );
    Reads {
        input: read_entries(&asset.path),
        references: refs,
        embedded: asset.is_embedded(),
    }
}

#[derive(Deserialize)]
struct Item<'a> {
    #[serde(borrow, default)]
    uri: Option<Cow<'a, str>>,
}

#[derive(Deserialize)]
struct Refs<'a> {
    #[serde(borrow, default)]
    buffers: Vec<Item<'a>>,
    #[serde(borrow, default)]
    images: Vec<Item<'a>>,
}

/// The JSON text of the glTF file at `path`: its JSON chunk for a GLB, else the whole file.
/// `None` for anything but a regular file, which is never opened (a FIFO would block).
fn json_text(path: &Path) -> Option<Vec<u8>> {
    let mut options = fs::OpenOptions::new();
    options.read(true);
    #[cfg(unix)]
    {
        use std::os::unix::fs::OpenOptionsExt;
        options.custom_flags(libc::O_NONBLOCK);
    }
    if !fs::metadata(path).ok()?.is_file() {
        return None;
    }
    let mut file = options.open(path).ok()?;
    let size = file.metadata().ok().filter(|m| m.is_file())?.len();
    let mut head = [0u8; 20];
    let n = file.read(&mut head).ok()?;
    if glb::is_glb(&head[..n]) {
        if n < 20 || u32::from_le_bytes(head[16..20].try_into().ok()?) != glb::JSON {
            return None;
        }
        let len = u64::from(u32::from_le_bytes(head[12..16].try_into().ok()?));
        let mut text = Vec::new();
        file.take(len.min(size)).read_to_end(&mut text).ok()?;
        return Some(text);
    }
    let mut text = head[..n].to_vec();
    file.read_to_end(&mut text).ok()?;
    Some(text)
}

/// What the glTF file at `input` reads, from its JSON on disk; only the file itself when the
/// JSON cannot be read (loading it will say why).
fn reads_of_file(input: &Path) -> Reads {
    let base = input.parent().unwrap_or(Path::new("."));
    let mut reads = Reads {
        input: read_entries(input),
        references: Vec::new(),
        embedded: false,
    };
    let Some(text) = json_text(input) else {
        return reads;
    };
    let text = text.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(&text);
    let Ok(doc) = serde_json::from_slice::<Refs<'_>>(text) else {
        return reads;
    };
    let mut all: Vec<(&str, usize, &str)> = Vec::new();
    for (kind, items) in [("buffer", &doc.buffers), ("image", &doc.images)] {
        for (i, item) in items.iter().enumerate() {
            if let Some(u) = item.uri.as_deref() {
                all.push((kind, i, u));
            }
        }
    }
    reads.references = references(base, all.into_iter());
    reads.embedded = !doc.buffers.is_empty()
        && doc
            .buffers
            .iter()
            .all(|b| b.uri.as_deref().is_some_and(|u| u.starts_with("data:")));
    reads
}

/// The sidecar a `.gltf` output at `output` writes (`<stem>.bin` next to it), `None` for a
/// `.glb`.
pub(crate) fn sidecar_of(output: &Path) -> Option<PathBuf> {
    let is_gltf = output
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("gltf"));
    if !is_gltf {
        return None;
    }
    let stem = output.file_stem()?.to_string_lossy().into_owned();
    Some(output.with_file_name(format!("{stem}.bin")))
}

/// Refuses a save of `asset` to `target` with `sidecar` that would
/// overwrite a file the asset was read from: its input (unless the output is the input itself),
/// or a buffer or image file (buffer 0's file may be the sidecar only when the output replaces
/// the input, which it then belongs to).
///
/// # Errors
///
/// The file that would be overwritten, and a message.
pub(crate) fn check_save(
    asset: &Asset,
    target: &Path,
    sidecar: Option<&Path>,
) -> Result<(), (PathBuf, String)> {
    let reads = reads_of_asset(asset);
    let replaces_input = reads.input.contains(&entry(target));
    let written = [(Some(target), "output"), (sidecar, "sidecar")];
    for (path, label) in written {
        let Some(path) = path else { continue };
        let id = entry(path);
        if reads.input.contains(&id) && label == "sidecar" {
            return Err((
                path.to_path_buf(),
                "the sidecar would overwrite the input".to_string(),
            ));
        }
        for r in &reads.references {
            let own_buffer = label == "sidecar" && r.main_buffer && replaces_input;
            if r.file.contains(&id) && !own_buffer {
                return Err((
                    path.to_path_buf(),
                    format!(
                        "the {label} would overwrite the file of {} of '{}'",
                        r.what,
                        asset.path.display()
                    ),
                ));
            }
        }
    }
    Ok(())
}

/// One file a batch writes, for [`check_run`].
#[derive(Clone, Debug)]
pub(crate) struct Write {
    /// The path as the user gave it (or as the batch derived it).
    pub path: PathBuf,
    /// `output`, `picture`, `cache manifest`.
    pub label: &'static str,
}

/// One file of a batch, for [`check_run`].
#[derive(Clone, Debug)]
pub(crate) struct JobFiles {
    /// The input file.
    pub input: PathBuf,
    /// Its output.
    pub output: PathBuf,
    /// Whether the output may be the input itself (`-o` naming it, or `--in-place`).
    pub may_replace_input: bool,
    /// The `embed` setting (`None`: as the input).
    pub embed: Option<bool>,
    /// Other files written for this input (its picture).
    pub also: Vec<Write>,
}

impl JobFiles {
    /// Every file the job may write, with what it is: its output, its sidecar (unless it is
    /// told to embed; an embedded input's may then not be written), and the others.
    pub(crate) fn writes(&self) -> impl Iterator<Item = (PathBuf, &'static str)> + '_ {
        let side = (self.embed != Some(true))
            .then(|| sidecar_of(&self.output))
            .flatten();
        std::iter::once((self.output.clone(), "output"))
            .chain(side.map(|s| (s, "sidecar")))
            .chain(self.also.iter().map(|w| (w.path.clone(), w.label)))
    }
}

/// What a written file would overwrite.
enum Overwritten<'a> {
    Input(usize),
    Reference(usize, &'a Reference),
}

/// Refuses a batch that would write over a file it reads: any input, or a buffer or image file
/// of any input. Allowed: an output that is its own input where `may_replace_input` says so,
/// with its sidecar over that input's own buffer 0 file. `extra` are files written once for the
/// run (the cache manifest).
///
/// The inputs' JSON is only read when a file to be written already exists (a file that does
/// not exist is read by no input).
///
/// # Errors
///
/// The file that would be written over, and a message naming what writes it and who reads it.
pub(crate) fn check_run(jobs: &[JobFiles], extra: &[Write]) -> Result<(), (PathBuf, String)> {
    // (identity, path, label, job)
    let mut writes: Vec<(PathBuf, PathBuf, &'static str, Option<usize>)> = Vec::new();
    for (j, job) in jobs.iter().enumerate() {
        for (path, label) in job.writes() {
            writes.push((entry(&path), path, label, Some(j)));
        }
    }
    for w in extra {
        writes.push((entry(&w.path), w.path.clone(), w.label, None));
    }
    if !writes
        .iter()
        .any(|(id, ..)| fs::symlink_metadata(id).is_ok())
    {
        return Ok(());
    }
    let reads: Vec<Reads> = jobs.iter().map(|j| reads_of_file(&j.input)).collect();
    // An embedded input gives an embedded .gltf, without a sidecar, unless told otherwise.
    writes.retain(|(_, _, label, job)| {
        !(*label == "sidecar" && job.is_some_and(|j| jobs[j].embed.is_none() && reads[j].embedded))
    });
    let mut readers: BTreeMap<&Path, Vec<Overwritten<'_>>> = BTreeMap::new();
    for (k, r) in reads.iter().enumerate() {
        for e in &r.input {
            readers.entry(e).or_default().push(Overwritten::Input(k));
        }
        for f in &r.references {
            for e in &f.file {
                readers
                    .entry(e)
                    .or_default()
                    .push(Overwritten::Reference(k, f));
            }
        }
    }
    for (id, path, label, job) in &writes {
        let Some(hits) = readers.get(id.as_path()) else {
            continue;
        };
        for hit in hits {
            let allowed = match (hit, *job) {
                (Overwritten::Input(k), Some(j)) => {
                    *k == j && *label == "output" && jobs[j].may_replace_input
                }
                (Overwritten::Reference(k, r), Some(j)) => {
                    *k == j
                        && *label == "sidecar"
                        && r.main_buffer
                        && jobs[j].may_replace_input
                        && reads[j].input.contains(&entry(&jobs[j].output))
                }
                _ => false,
            };
            if allowed {
                continue;
            }
            let writer = match job {
                Some(j) => format!("the {label} of '{}'", jobs[*j].input.display()),
                None => format!("the {label}"),
            };
            let victim = match hit {
                Overwritten::Input(k) => format!("the input '{}'", jobs[*k].input.display()),
                Overwritten::Reference(k, r) => {
                    format!("the file of {} of '{}'", r.what, jobs[*k].input.display())
                }
            };
            return Err((
                path.clone(),
                format!("{writer} would overwrite {victim}, which this run reads"),
            ));
        }
    }
    Ok(())
}

/// The canonical folder `dir` (which may not exist yet) when it is `root` or inside it.
pub(crate) fn folder_inside(dir: &Path, root: &Path) -> bool {
    match fs::canonicalize(root) {
        Ok(root) => canonical_folder(dir).starts_with(root),
        Err(_) => false,
    }
}
