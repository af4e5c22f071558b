//! Atomic file writes: each file goes to a temporary file in its target's folder, is written in
//! full, then renamed over the target, so the target is either as it was or completely written.

use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

use tempfile::NamedTempFile;

/// Writes `bytes` to `path` through a temporary file in its folder that is renamed over it:
/// `path` is either as it was or completely written, never partly.
///
/// # Errors
///
/// The I/O error of creating, writing or renaming the temporary file.
pub fn write_bytes(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let dir = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    prepare(path, &dir, |w| w.write_all(bytes))?.commit()
}

/// A fully written temporary file in the target's folder, waiting to be renamed over it.
pub(crate) struct Pending {
    tmp: NamedTempFile,
    pub(crate) path: PathBuf,
}

impl Pending {
    /// Renames the temporary file over the target.
    pub(crate) fn commit(self) -> std::io::Result<()> {
        self.tmp.persist(&self.path).map_err(|e| e.error)?;
        Ok(())
    }
}

/// Writes what `write` produces to a temporary file in `dir`, destined for `path`. Dropping
/// the result without committing removes the temporary file.
pub(crate) fn prepare(
    path: &Path,
    dir: &Path,
    write: impl FnOnce(&mut BufWriter<&mut NamedTempFile>) -> std::io::Result<()>,
) -> std::io::Result<Pending> {
    let mut tmp = tempfile::Builder::new()
        .prefix(".arcbake-")
        .suffix(".tmp")
        .tempfile_in(dir)?;
    {
        let mut w = BufWriter::with_capacity(1 << 20, &mut tmp);
        write(&mut w)?;
        w.flush()?;
    }
    // Keep the permissions a replaced file had, else the usual ones for a new file.
    match std::fs::metadata(path) {
        Ok(m) => tmp.as_file().set_permissions(m.permissions())?,
        Err(_) => set_default_permissions(tmp.as_file())?,
    }
    Ok(Pending {
        tmp,
        path: path.to_path_buf(),
    })
}

#[cfg(unix)]
fn set_default_permissions(file: &std::fs::File) -> std::io::Result<()> {
    use std::os::unix::fs::PermissionsExt;
    // tempfile creates 0600; a new output should be readable like any other file (0644 less
    // the umask, which cannot be read without changing it: 0644 is the common result).
    file.set_permissions(std::fs::Permissions::from_mode(0o644))
}

#[cfg(not(unix))]
fn set_default_permissions(_file: &std::fs::File) -> std::io::Result<()> {
    Ok(())
}
