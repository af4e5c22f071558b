//! Writing files so that a reader sees either the old file or the new one, never a part, with
//! ordinary permissions, and without turning what the target is into something else.
//!
//! - **A regular file, or a new one,** is written to a temporary file
//!   `.arcbake-<pid>-<random>.tmp` in the target's folder, in full, then renamed over it. The
//!   temporary file is created with mode 0666, so the kernel applies the process umask; a
//!   replaced file keeps its mode, less the setuid, setgid and sticky bits.
//! - **A symlink to a regular file (or to nothing) is replaced** by the new file, which gets
//!   the mode of a new file; the file it pointed at is left as it was. So the files of one
//!   output (a `.gltf` and its sidecar) stay together where they were named and read back
//!   through that path, and a link planted there never redirects a write onto another regular
//!   file.
//! - **A target that exists and is not a regular file** (a character or block device such as
//!   `/dev/null`, a FIFO, `/dev/stdout` on a pipe or terminal) is opened and written as it is,
//!   never replaced, also through a symlink: no atomicity is possible there. The bytes are held
//!   in memory until the commit, so that nothing reaches it when an earlier step fails. A path
//!   through the process's open files (`/dev/stdout`, `/dev/fd/N`, `/proc/self/fd/N`) is always
//!   written through, appending, also when it leads to a regular file, as a shell redirect
//!   expects.
//! - **A set of files** ([`Staged`], e.g. a `.gltf` and its sidecar) is renamed into place
//!   under an advisory lock (`flock`) on every folder it renames into, when it has two or more
//!   renames, so that two processes writing the same set leave one run's files together, never
//!   one's JSON next to the other's sidecar. Where a folder cannot be locked (a file system without
//!   locks), the set is renamed without one.
//! - **Temporary files a killed process left behind** (its pid is gone) are removed by the next
//!   write of this process into the same folder, once per folder and process. Files of live
//!   processes, and names of another form, are never touched.

use std::collections::BTreeSet;
use std::fs::{self, File};
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::Mutex;

use tempfile::TempPath;

/// Writes `bytes` to `path` as the module says: atomically for a regular or new file, through
/// for anything else.
///
/// # Errors
///
/// The I/O error of creating, writing or renaming the temporary file, or of writing through.
pub fn write_bytes(path: &Path, bytes: &[u8]) -> io::Result<()> {
    prepare(path, |w| w.write_all(bytes))?.commit()
}

/// [`write_bytes`] of what `write` writes, streamed into the temporary file (buffered) rather
/// than held whole first: for a large report, the text is never in memory at once.
///
/// # Errors
///
/// As [`write_bytes`], or the error `write` returns (the file is then left as it was).
pub fn write_streamed(
    path: &Path,
    write: impl FnOnce(&mut dyn Write) -> io::Result<()>,
) -> io::Result<()> {
    prepare(path, |w| write(w))?.commit()
}

/// Whether `path` goes through the process's open files: it is, or a chain of symlinks from it
/// reaches, `/proc/<pid>/fd/N` or `/dev/fd/N` (as `/dev/stdout` does).
fn through_open_file(path: &Path) -> bool {
    let mut p = path.to_path_buf();
    for _ in 0..40 {
        if is_open_file_link(&p) {
            return true;
        }
        let Ok(to) = fs::read_link(&p) else {
            return false;
        };
        p = if to.is_absolute() {
            to
        } else {
            p.parent().unwrap_or(Path::new(".")).join(to)
        };
    }
    false
}

/// `/proc/self/fd/N`, `/proc/<pid>/fd/N`, `/dev/fd/N`: a name of an open file of a process.
fn is_open_file_link(p: &Path) -> bool {
    let s = p.to_string_lossy();
    (s.starts_with("/proc/") && s.contains("/fd/")) || s.starts_with("/dev/fd/")
}

/// A fully written file waiting to be put in place.
pub(crate) struct Pending {
    /// The target.
    path: PathBuf,
    how: How,
}

enum How {
    /// A temporary file in the target's folder (closed; removed when dropped), to be renamed.
    Rename(TempPath),
    /// Bytes to write through to a target that is not a regular file.
    Through { bytes: Vec<u8>, append: bool },
}

impl Pending {
    /// Puts the file in place: renames the temporary file over the target, or writes the bytes
    /// through.
    pub(crate) fn commit(self) -> io::Result<()> {
        match self.how {
            How::Rename(tmp) => tmp.persist(&self.path).map_err(|e| e.error),
            How::Through { bytes, append } => {
                let mut f = fs::OpenOptions::new()
                    .write(true)
                    .append(append)
                    .open(&self.path)?;
                f.write_all(&bytes)?;
                f.flush()
            }
        }
    }
}

/// Where [`prepare`]'s writer goes: the temporary file, or memory for a write-through.
pub(crate) struct Sink<'a>(SinkTo<'a>);

enum SinkTo<'a> {
    File(BufWriter<&'a File>),
    Memory(&'a mut Vec<u8>),
}

impl Write for Sink<'_> {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        match &mut self.0 {
            SinkTo::File(w) => w.write(buf),
            SinkTo::Memory(v) => v.write(buf),
        }
    }

    fn write_all(&mut self, buf: &[u8]) -> io::Result<()> {
        match &mut self.0 {
            SinkTo::File(w) => w.write_all(buf),
            SinkTo::Memory(v) => v.write_all(buf),
        }
    }

    fn flush(&mut self) -> io::Result<()> {
        match &mut self.0 {
            SinkTo::File(w) => w.flush(),
            SinkTo::Memory(_) => Ok(()),
        }
    }
}

/// Bytes buffered per file written (large pieces of a buffer bypass the buffer).
const WRITE_BUFFER: usize = 256 << 10;

/// Writes what `write` produces for `path`, as the module says, without putting it in place
/// yet. Dropping the result without committing removes the temporary file.
///
/// # Errors
///
/// `path` is a folder, or the I/O error of creating or writing the temporary file.
pub(crate) fn prepare(
    path: &Path,
    write: impl FnOnce(&mut Sink<'_>) -> io::Result<()>,
) -> io::Result<Pending> {
    let open_file = through_open_file(path);
    let existing = match fs::metadata(path) {
        Ok(m) if m.is_dir() => {
            return Err(io::Error::new(
                io::ErrorKind::IsADirectory,
                "it is a folder",
            ));
        }
        Ok(m) => Some(m),
        Err(e) if e.kind() == io::ErrorKind::NotFound => None,
        Err(e) => return Err(e),
    };
    if open_file || existing.as_ref().is_some_and(|m| !m.is_file()) {
        let mut bytes = Vec::new();
        write(&mut Sink(SinkTo::Memory(&mut bytes)))?;
        return Ok(Pending {
            path: path.to_path_buf(),
            how: How::Through {
                bytes,
                append: open_file,
            },
        });
    }
    // A symlink is replaced by a new file: the mode of the file it pointed at is not copied.
    let is_link = fs::symlink_metadata(path).is_ok_and(|m| m.file_type().is_symlink());
    let existing = existing.filter(|_| !is_link);
    let dir = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    sweep_once(&dir);
    let prefix = format!("{TEMP_PREFIX}{}-", std::process::id());
    let mut builder = tempfile::Builder::new();
    builder.prefix(&prefix).suffix(TEMP_SUFFIX);
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        // The kernel takes the umask off: a new file gets the usual mode.
        builder.permissions(fs::Permissions::from_mode(0o666));
    }
    let tmp = builder.tempfile_in(&dir)?;
    {
        let mut w = Sink(SinkTo::File(BufWriter::with_capacity(
            WRITE_BUFFER,
            tmp.as_file(),
        )));
        write(&mut w)?;
        w.flush()?;
    }
    if let Some(m) = &existing {
        keep_mode(tmp.as_file(), m)?;
    }
    Ok(Pending {
        path: path.to_path_buf(),
        how: How::Rename(tmp.into_temp_path()),
    })
}

/// Gives the replacement of a file the file's mode, less setuid, setgid and sticky.
#[cfg(unix)]
fn keep_mode(file: &File, old: &fs::Metadata) -> io::Result<()> {
    use std::os::unix::fs::PermissionsExt;
    file.set_permissions(fs::Permissions::from_mode(old.permissions().mode() & 0o777))
}

#[cfg(not(unix))]
fn keep_mode(file: &File, old: &fs::Metadata) -> io::Result<()> {
    file.set_permissions(old.permissions())
}

/// Files written in full, to be put in place together, in order.
#[derive(Default)]
pub(crate) struct Staged {
    files: Vec<Pending>,
}

impl Staged {
    /// Adds a file, put in place after those already added.
    pub(crate) fn push(&mut self, file: Pending) {
        self.files.push(file);
    }

    /// Adds every file of `other`, after those already added.
    pub(crate) fn append(&mut self, other: Staged) {
        self.files.extend(other.files);
    }

    /// Puts every file in place, in order; with two or more renames, under an advisory lock on
    /// every folder they rename into, taken in one order by every process (see the module).
    ///
    /// # Errors
    ///
    /// The first file that cannot be put in place, with its error; the files before it are in
    /// place, those after it are not (their temporary files are removed).
    pub(crate) fn commit(self) -> Result<(), (PathBuf, io::Error)> {
        let renamed: Vec<&Path> = self
            .files
            .iter()
            .filter(|f| matches!(f.how, How::Rename(_)))
            .map(|f| f.path.as_path())
            .collect();
        // Folders in one order for every process, so that two sets never wait for each other.
        let mut folders = BTreeSet::new();
        if renamed.len() > 1 {
            for p in renamed {
                let d = folder_of(p);
                folders.insert(fs::canonicalize(&d).unwrap_or(d));
            }
        }
        let _locks: Vec<FolderLock> = folders.iter().filter_map(|d| FolderLock::take(d)).collect();
        for f in self.files {
            let at = f.path.clone();
            f.commit().map_err(|e| (at, e))?;
        }
        Ok(())
    }
}

fn folder_of(path: &Path) -> PathBuf {
    match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    }
}

/// An exclusive `flock` on a folder, released when dropped (the descriptor closes).
struct FolderLock {
    _dir: File,
}

impl FolderLock {
    /// Takes the lock, waiting for other holders; `None` when the folder cannot be opened or
    /// its file system has no locks.
    #[cfg(unix)]
    fn take(dir: &Path) -> Option<FolderLock> {
        use std::os::fd::AsRawFd;
        let file = File::open(dir).ok()?;
        loop {
            // SAFETY: flock on a descriptor this function owns; no memory is passed.
            let r = unsafe { libc::flock(file.as_raw_fd(), libc::LOCK_EX) };
            if r == 0 {
                return Some(FolderLock { _dir: file });
            }
            if io::Error::last_os_error().kind() != io::ErrorKind::Interrupted {
                return None;
            }
        }
    }

    #[cfg(not(unix))]
    fn take(_dir: &Path) -> Option<FolderLock> {
        None
    }
}

/// Temporary files are `.arcbake-<pid>-<random>.tmp`.
const TEMP_PREFIX: &str = ".arcbake-";
const TEMP_SUFFIX: &str = ".tmp";

/// The pid in a temporary file's name, when it is one of ours.
fn temp_owner(name: &str) -> Option<u32> {
    let rest = name.strip_prefix(TEMP_PREFIX)?.strip_suffix(TEMP_SUFFIX)?;
    let (pid, random) = rest.split_once('-')?;
    if random.is_empty() || pid.is_empty() || !pid.bytes().all(|b| b.is_ascii_digit()) {
        return None;
    }
    pid.parse().ok()
}

/// Whether process `pid` is running (on this machine, in this pid namespace).
#[cfg(unix)]
fn alive(pid: u32) -> bool {
    let Ok(pid) = libc::pid_t::try_from(pid) else {
        return true;
    };
    if pid <= 0 {
        return true;
    }
    // SAFETY: signal 0 only checks that the process exists; nothing is sent.
    let r = unsafe { libc::kill(pid, 0) };
    r == 0 || io::Error::last_os_error().raw_os_error() != Some(libc::ESRCH)
}

#[cfg(not(unix))]
fn alive(_pid: u32) -> bool {
    true
}

/// Removes the temporary files of processes that are gone from `dir`, the first time this
/// process writes there.
fn sweep_once(dir: &Path) {
    static SWEPT: Mutex<BTreeSet<PathBuf>> = Mutex::new(BTreeSet::new());
    let key = fs::canonicalize(dir).unwrap_or_else(|_| dir.to_path_buf());
    if !SWEPT.lock().map(|mut s| s.insert(key)).unwrap_or(false) {
        return;
    }
    let Ok(entries) = fs::read_dir(dir) else {
        return;
    };
    let me = std::process::id();
    for e in entries.flatten() {
        let name = e.file_name();
        let Some(pid) = name.to_str().and_then(temp_owner) else {
            continue;
        };
        let regular = e.file_type().is_ok_and(|t| t.is_file());
        if regular && pid != me && !alive(pid) {
            let _ = fs::remove_file(e.path());
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn temporary_names_carry_the_pid() {
        assert_eq!(temp_owner(".arcbake-1234-aB3xYz.tmp"), Some(1234));
        assert_eq!(temp_owner(".arcbake-aB3xYz.tmp"), None, "the old form");
        assert_eq!(temp_owner(".arcbake-12-.tmp"), None);
        assert_eq!(temp_owner(".arcbake--x.tmp"), None);
        assert_eq!(temp_owner("arcbake-12-x.tmp"), None);
        assert_eq!(temp_owner(".arcbake-12-x.tmpx"), None);
    }

    #[test]
    fn a_streamed_write_replaces_the_file_or_leaves_it() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("report.json");
        fs::write(&path, "old").unwrap();
        let failed = write_streamed(&path, |w| {
            w.write_all(b"half of it")?;
            Err(io::Error::other("the writer failed"))
        });
        assert_eq!(failed.unwrap_err().to_string(), "the writer failed");
        assert_eq!(fs::read_to_string(&path).unwrap(), "old");
        write_streamed(&path, |w| w.write_all(b"new")).unwrap();
        assert_eq!(fs::read_to_string(&path).unwrap(), "new");
        let names: Vec<_> = fs::read_dir(dir.path())
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(names, ["report.json"], "no temporary file is left");
    }

    #[test]
    fn open_file_links_are_recognized() {
        assert!(is_open_file_link(Path::new("/proc/self/fd/1")));
        assert!(is_open_file_link(Path::new("/dev/fd/3")));
        assert!(!is_open_file_link(Path::new("/work/fd/x")));
    }
}
