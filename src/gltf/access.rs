//! What a file may make arcbake read, and how it is read: the file-system policy in one place.
//!
//! - **Roots.** A glTF's buffer and image URIs, and the speed tables a glTF or an `arcbake.toml`
//!   names, must lead inside the file's *input root* or a folder allowed on purpose
//!   (`--allow-outside`). Both sides are compared as canonical paths: `..` (also
//!   percent-encoded, which [`uri::parse`](super::uri::parse) has already decoded), absolute
//!   paths and symbolic links are resolved first, so none of them leaves the root. A path that
//!   does not exist is resolved as far as it exists and lexically from there.
//! - **Regular files only.** FIFOs, sockets, character and block devices and folders are refused
//!   with what they are (`is a FIFO`): their type is checked before opening, the file is opened
//!   with `O_NONBLOCK`, and the open handle is checked again, so that a file swapped in between
//!   cannot block the read.
//! - **Bounded reads.** A buffer's file is read up to what the document declares, however
//!   large the file is.

use std::fs::{File, FileType, OpenOptions};
use std::io::{self, Read};
use std::path::{Component, Path, PathBuf};

use super::uri;

/// The folders that a file's references may lead to: its input root and the folders allowed
/// besides it, all canonical.
///
/// The input root is the folder given on the command line for the files found in it; for a
/// file given by name it is the current folder when the file's folder lies under it, else the
/// file's own folder ([`Access::for_file`]).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Access {
    root: PathBuf,
    allowed: Vec<PathBuf>,
}

impl Access {
    /// The folder `root` (resolved to its canonical path) and nothing else.
    pub fn new(root: impl AsRef<Path>) -> Access {
        Access {
            root: locate(root.as_ref()),
            allowed: Vec::new(),
        }
    }

    /// The root of a file given by name: the current folder when the file's folder lies under
    /// it (so that `models/car.gltf` may use `../textures/car.png`), else the file's folder.
    pub fn for_file(path: impl AsRef<Path>) -> Access {
        let dir = match path.as_ref().parent() {
            Some(p) if !p.as_os_str().is_empty() => locate(p),
            _ => locate(Path::new(".")),
        };
        let cwd = locate(Path::new("."));
        Access::new(if dir.starts_with(&cwd) { cwd } else { dir })
    }

    /// These folders allowed too (resolved to their canonical paths).
    pub fn allow<P: AsRef<Path>>(mut self, folders: impl IntoIterator<Item = P>) -> Access {
        for f in folders {
            let f = locate(f.as_ref());
            if !self.allowed.contains(&f) {
                self.allowed.push(f);
            }
        }
        self
    }

    /// The canonical input root.
    pub fn root(&self) -> &Path {
        &self.root
    }

    /// The canonical folders allowed besides the root.
    pub fn allowed(&self) -> &[PathBuf] {
        &self.allowed
    }

    /// Whether `path` leads inside the root or an allowed folder.
    pub fn permits(&self, path: impl AsRef<Path>) -> bool {
        self.inside(&locate(path.as_ref()))
    }

    fn inside(&self, resolved: &Path) -> bool {
        resolved.starts_with(&self.root) || self.allowed.iter().any(|a| resolved.starts_with(a))
    }

    /// Where `path` leads (canonical, see [`locate`]), if that is inside.
    ///
    /// # Errors
    ///
    /// A message saying where it leads and that this is outside the root (and the allowed
    /// folders), for the caller to put after the name of what was refused.
    pub(crate) fn resolve(&self, path: &Path) -> Result<PathBuf, String> {
        let resolved = locate(path);
        if self.inside(&resolved) {
            return Ok(resolved);
        }
        let besides = if self.allowed.is_empty() {
            ""
        } else {
            " and the folders allowed"
        };
        Err(format!(
            "leads to '{}', outside the input root '{}'{besides} (--allow-outside DIR allows a folder)",
            resolved.display(),
            self.root.display()
        ))
    }
}

/// `path` made absolute and canonical: symbolic links and `..` resolved as the operating system
/// would. When it does not exist, its deepest existing ancestor is resolved and the rest is
/// applied lexically, so that a missing file is placed where it would be created.
pub(crate) fn locate(path: &Path) -> PathBuf {
    let absolute = std::path::absolute(path).unwrap_or_else(|_| path.to_path_buf());
    let parts: Vec<Component> = absolute.components().collect();
    for k in (1..=parts.len()).rev() {
        let prefix: PathBuf = parts[..k].iter().collect();
        let Ok(mut out) = std::fs::canonicalize(&prefix) else {
            continue;
        };
        for c in &parts[k..] {
            match c {
                Component::ParentDir => {
                    out.pop();
                }
                Component::Normal(n) => out.push(n),
                Component::CurDir | Component::RootDir | Component::Prefix(_) => {}
            }
        }
        return out;
    }
    uri::normalize(&absolute)
}

/// What a file that is not a regular file is, as a message (`is a FIFO`); `None` for a regular
/// file.
pub(crate) fn not_regular(kind: &FileType) -> Option<&'static str> {
    if kind.is_file() {
        return None;
    }
    if kind.is_dir() {
        return Some("is a folder");
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if kind.is_fifo() {
            return Some("is a FIFO");
        }
        if kind.is_socket() {
            return Some("is a socket");
        }
        if kind.is_char_device() {
            return Some("is a character device");
        }
        if kind.is_block_device() {
            return Some("is a block device");
        }
    }
    Some("is not a regular file")
}

fn refuse(what: &'static str) -> io::Error {
    io::Error::new(io::ErrorKind::InvalidInput, what)
}

/// Checks that `path`, if it exists, is a regular file (following symbolic links), without
/// opening it.
///
/// # Errors
///
/// `is a FIFO` and the like for anything else; the metadata's error, but not for a file that
/// does not exist.
pub(crate) fn check_regular(path: &Path) -> io::Result<()> {
    match std::fs::metadata(path) {
        Ok(m) => not_regular(&m.file_type()).map_or(Ok(()), |what| Err(refuse(what))),
        Err(e) if e.kind() == io::ErrorKind::NotFound => Ok(()),
        Err(e) => Err(e),
    }
}

/// Opens a regular file for reading, with its size.
///
/// The type is checked before opening; the file is opened without blocking (`O_NONBLOCK`) and
/// checked again on the open handle, so a FIFO or device swapped in between is refused too.
///
/// # Errors
///
/// `is a FIFO`, `is a character device`, … for anything but a regular file, or the
/// operating system's error.
pub(crate) fn open_regular(path: &Path) -> io::Result<(File, u64)> {
    let kind = std::fs::metadata(path)?.file_type();
    if let Some(what) = not_regular(&kind) {
        return Err(refuse(what));
    }
    let mut options = OpenOptions::new();
    options.read(true);
    #[cfg(unix)]
    {
        use std::os::unix::fs::OpenOptionsExt;
        options.custom_flags(libc::O_NONBLOCK);
    }
    let file = options.open(path)?;
    let meta = file.metadata()?;
    if let Some(what) = not_regular(&meta.file_type()) {
        return Err(refuse(what));
    }
    Ok((file, meta.len()))
}

/// The whole of a regular file (an input, a config, a speed table).
///
/// # Errors
///
/// As [`open_regular`], or the read's error.
pub(crate) fn read_regular(path: &Path) -> io::Result<Vec<u8>> {
    let (mut file, size) = open_regular(path)?;
    let mut bytes = buffer_for(usize::try_from(size).unwrap_or(0));
    file.read_to_end(&mut bytes)?;
    Ok(bytes)
}

/// Files at least this large are read into memory backed by huge pages where the system
/// offers them.
const HUGE_READ: usize = 4 << 20;

/// An empty buffer with room for `size` bytes. From [`HUGE_READ`] up, on Linux, the kernel is
/// asked to back it with transparent huge pages (in `madvise` mode it does only when asked),
/// so that reading a large file faults in one page per 2 MiB instead of one per 4 KiB: about
/// 4 % of the processor time of a bake of a 16 MB file. Where it is refused nothing changes.
fn buffer_for(size: usize) -> Vec<u8> {
    let bytes: Vec<u8> = Vec::with_capacity(size);
    #[cfg(target_os = "linux")]
    if size >= HUGE_READ {
        const HUGE: usize = 2 << 20;
        let start = bytes.as_ptr() as usize;
        let (first, end) = (start.next_multiple_of(HUGE), (start + size) / HUGE * HUGE);
        if end > first {
            // SAFETY: `madvise` only advises the kernel about pages of this allocation (the
            // whole 2 MiB blocks inside it); it changes no memory, and a refusal is ignored.
            unsafe {
                libc::madvise(first as *mut libc::c_void, end - first, libc::MADV_HUGEPAGE);
            }
        }
    }
    bytes
}

/// [`read_regular`] as UTF-8 text.
///
/// # Errors
///
/// As [`read_regular`], or `InvalidData` when the text is not UTF-8.
pub(crate) fn read_regular_text(path: &Path) -> io::Result<String> {
    String::from_utf8(read_regular(path)?).map_err(|_| {
        io::Error::new(
            io::ErrorKind::InvalidData,
            "stream did not contain valid UTF-8",
        )
    })
}

/// At most the first `limit` bytes of a regular file, and the file's size: a file longer than
/// its declared length costs no more than that length.
///
/// # Errors
///
/// As [`open_regular`], or the read's error.
pub(crate) fn read_prefix(path: &Path, limit: u64) -> io::Result<(Vec<u8>, u64)> {
    let (file, size) = open_regular(path)?;
    let mut bytes = Vec::with_capacity(usize::try_from(size.min(limit)).unwrap_or(0));
    file.take(limit).read_to_end(&mut bytes)?;
    Ok((bytes, size))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_root_holds_what_resolves_inside_it() {
        let dir = tempfile::tempdir().unwrap();
        let root = dir.path().join("root");
        std::fs::create_dir_all(root.join("sub")).unwrap();
        std::fs::write(root.join("sub/a.bin"), b"a").unwrap();
        std::fs::write(dir.path().join("secret"), b"s").unwrap();
        let access = Access::new(&root);
        assert!(access.permits(root.join("sub/a.bin")));
        assert!(access.permits(root.join("sub/../sub/a.bin")));
        assert!(
            access.permits(root.join("missing/x.png")),
            "missing, inside"
        );
        assert!(!access.permits(root.join("../secret")));
        assert!(!access.permits(root.join("missing/../../secret")));
        assert!(!access.permits("/etc/passwd"));
        // A sibling whose name starts like the root is not inside it.
        std::fs::create_dir_all(dir.path().join("rootx")).unwrap();
        assert!(!access.permits(dir.path().join("rootx")));
        let err = access.resolve(&root.join("../secret")).unwrap_err();
        assert!(err.contains("outside the input root"), "{err}");
        assert!(
            access
                .clone()
                .allow([dir.path()])
                .permits(root.join("../secret"))
        );
    }

    #[cfg(unix)]
    #[test]
    fn symlinks_are_resolved_on_both_sides() {
        let dir = tempfile::tempdir().unwrap();
        let real = dir.path().join("real");
        let outside = dir.path().join("outside");
        std::fs::create_dir_all(&real).unwrap();
        std::fs::create_dir_all(&outside).unwrap();
        std::fs::write(outside.join("s.bin"), b"s").unwrap();
        std::os::unix::fs::symlink(&outside, real.join("link")).unwrap();
        std::os::unix::fs::symlink(&real, dir.path().join("alias")).unwrap();
        // The root named through a symlink is the same root.
        let access = Access::new(dir.path().join("alias"));
        assert_eq!(access.root(), std::fs::canonicalize(&real).unwrap());
        assert!(!access.permits(real.join("link/s.bin")));
        assert!(!access.permits(real.join("link/missing.png")));
        assert!(access.permits(dir.path().join("alias/x.bin")));
    }

    #[cfg(unix)]
    #[test]
    fn only_regular_files_are_read_and_reads_stop_at_the_limit() {
        let dir = tempfile::tempdir().unwrap();
        let file = dir.path().join("f.bin");
        std::fs::write(&file, b"0123456789").unwrap();
        assert_eq!(read_prefix(&file, 4).unwrap(), (b"0123".to_vec(), 10));
        assert_eq!(read_prefix(&file, 1 << 60).unwrap().0.len(), 10);
        assert_eq!(read_regular(&file).unwrap().len(), 10);
        let dev = read_regular(Path::new("/dev/null")).unwrap_err();
        assert_eq!(dev.to_string(), "is a character device");
        assert_eq!(
            read_regular(dir.path()).unwrap_err().to_string(),
            "is a folder"
        );
        let fifo = dir.path().join("pipe");
        let made = std::process::Command::new("mkfifo")
            .arg(&fifo)
            .status()
            .unwrap();
        assert!(made.success());
        assert_eq!(read_prefix(&fifo, 16).unwrap_err().to_string(), "is a FIFO");
        assert_eq!(check_regular(&fifo).unwrap_err().to_string(), "is a FIFO");
        assert!(check_regular(&dir.path().join("missing")).is_ok());
        assert!(check_regular(&file).is_ok());
    }
}
