//! Finding the files of a batch: inputs and folders walked (hidden entries, the run's own output
//! folders and link loops left out; each file once), each file with the `arcbake.toml` that
//! applies to it and its input root.

use std::collections::{BTreeMap, BTreeSet, HashSet};
use std::path::{Path, PathBuf};
use std::sync::Arc;

use crate::error::{Error, ErrorKind};
use crate::gltf::access::{self, Access};
use crate::gltf::uri;
use crate::pipeline::config::{CONFIG_FILE, Config};
use crate::pipeline::settings::Settings;

/// A file found in the inputs, with the config that applies to it.
#[derive(Clone, Debug)]
pub struct Found {
    /// The file.
    pub input: PathBuf,
    /// Its path below the input argument it was found under (its name, for a file argument).
    pub relative: PathBuf,
    /// Its input root (canonical): the folder argument it was found under; for a file argument,
    /// the current folder when the file lies under it, else the file's folder.
    pub root: PathBuf,
    config: Option<Arc<Config>>,
}

impl Found {
    /// The file's settings: its config's (defaults, then matching rules), then `cli`'s.
    pub fn settings(&self, cli: &Settings) -> Settings {
        match &self.config {
            Some(c) => c.settings_for(&self.relative).then(cli),
            None => cli.clone(),
        }
    }

    /// The folders its URIs and speed tables may reach: its root and the `allow-outside`
    /// folders of `settings` (its [`Found::settings`]).
    pub fn access(&self, settings: &Settings) -> Access {
        Access::new(&self.root).allow(settings.allowed_folders())
    }
}

fn is_gltf(p: &Path) -> bool {
    p.extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("gltf") || e.eq_ignore_ascii_case("glb"))
}

/// Files under `dir`, sorted, skipping hidden entries and the `skip` folders. Symbolic links
/// to folders are followed, but no folder is walked twice (`visited` holds canonical paths), so
/// a link loop ends.
fn walk(
    dir: &Path,
    skip: &[PathBuf],
    visited: &mut HashSet<PathBuf>,
    out: &mut Vec<PathBuf>,
) -> Result<(), Error> {
    if !visited.insert(access::locate(dir)) {
        return Ok(());
    }
    let mut entries: Vec<PathBuf> = std::fs::read_dir(dir)
        .map_err(|e| Error::new(dir, ErrorKind::Read(e)))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .collect();
    entries.sort();
    for p in entries {
        let hidden = p
            .file_name()
            .and_then(|n| n.to_str())
            .is_some_and(|n| n.starts_with('.'));
        if hidden || skip.contains(&uri::normalize(&p)) {
            continue;
        }
        if p.is_dir() {
            walk(&p, skip, visited, out)?;
        } else if is_gltf(&p) {
            out.push(p);
        }
    }
    Ok(())
}

/// The `.gltf` and `.glb` files of `inputs` (folders searched recursively, in sorted order,
/// hidden entries and the `skip` folders left out; each file once), with the config for each:
/// `config` when given, else the `arcbake.toml` at the root of the input it was found under
/// (for a file argument, in its folder).
///
/// # Errors
///
/// [`ErrorKind::NotFound`] naming an input that does not exist, [`ErrorKind::Read`] naming a
/// folder that cannot be read, a config file's error ([`Config::load_in`]), or
/// [`ErrorKind::NoInputs`] when nothing is found.
pub fn discover(
    inputs: &[PathBuf],
    config: Option<&Path>,
    skip: &[PathBuf],
) -> Result<Vec<Found>, Error> {
    discover_with(inputs, config, skip, &[])
}

/// [`discover`], with the folders `allow_outside` (from the command line) allowed to the speed
/// tables of the configs besides their input roots.
///
/// A file is found once however many paths lead to it (they are compared canonically), and a
/// file argument that is not a folder is found whatever it is: reading it refuses what is not
/// a regular file.
///
/// # Errors
///
/// As [`discover`].
pub fn discover_with(
    inputs: &[PathBuf],
    config: Option<&Path>,
    skip: &[PathBuf],
    allow_outside: &[PathBuf],
) -> Result<Vec<Found>, Error> {
    let skip: Vec<PathBuf> = skip.iter().map(|p| uri::normalize(p)).collect();
    let mut configs = Configs::new(config, allow_outside)?;
    let mut out = Vec::new();
    let mut seen = BTreeSet::new();
    for input in inputs {
        if input.is_dir() {
            let found = in_folder(input, &skip, &mut configs)?;
            out.extend(
                found
                    .into_iter()
                    .filter(|f| seen.insert(access::locate(&f.input))),
            );
        } else if std::fs::metadata(input).is_ok() {
            if seen.insert(access::locate(input)) {
                out.push(named_file(input, &mut configs)?);
            }
        } else {
            return Err(Error::new(input, ErrorKind::NotFound));
        }
    }
    if out.is_empty() {
        return Err(Error::of_run(ErrorKind::NoInputs));
    }
    Ok(out)
}

/// The files found in the folder argument `dir`, whose root it is.
fn in_folder(dir: &Path, skip: &[PathBuf], configs: &mut Configs<'_>) -> Result<Vec<Found>, Error> {
    let mut files = Vec::new();
    walk(dir, skip, &mut HashSet::new(), &mut files)?;
    let root = access::locate(dir);
    let config = configs.at(dir, &root)?;
    Ok(files
        .into_iter()
        .map(|f| Found {
            relative: f.strip_prefix(dir).unwrap_or(&f).to_path_buf(),
            input: f,
            root: root.clone(),
            config: config.clone(),
        })
        .collect())
}

/// A file argument, with the root of a file given by name and the config in its folder.
fn named_file(input: &Path, configs: &mut Configs<'_>) -> Result<Found, Error> {
    let parent = input
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let root = Access::for_file(input).root().to_path_buf();
    Ok(Found {
        input: input.to_path_buf(),
        relative: PathBuf::from(input.file_name().unwrap_or_default()),
        config: configs.at(parent, &root)?,
        root,
    })
}

/// The configs of a run: the one given for every input, or the `arcbake.toml` of each input
/// folder, each read once.
struct Configs<'a> {
    forced: Option<Arc<Config>>,
    by_folder: BTreeMap<PathBuf, Option<Arc<Config>>>,
    allow_outside: &'a [PathBuf],
}

impl<'a> Configs<'a> {
    /// Reads `config`, if given, for every input.
    fn new(config: Option<&Path>, allow_outside: &'a [PathBuf]) -> Result<Self, Error> {
        let forced = match config {
            Some(c) => Some(Arc::new(Config::load_in(
                c,
                &Access::for_file(c).allow(allow_outside),
            )?)),
            None => None,
        };
        Ok(Configs {
            forced,
            by_folder: BTreeMap::new(),
            allow_outside,
        })
    }

    /// The config for the files of the input folder `dir`, whose input root is `root`.
    fn at(&mut self, dir: &Path, root: &Path) -> Result<Option<Arc<Config>>, Error> {
        if let Some(f) = &self.forced {
            return Ok(Some(Arc::clone(f)));
        }
        let key = uri::normalize(dir);
        if let Some(c) = self.by_folder.get(&key) {
            return Ok(c.clone());
        }
        let file = dir.join(CONFIG_FILE);
        // Anything by that name is read, so that a FIFO or a device is refused, not skipped.
        let c = if std::fs::metadata(&file).is_ok() {
            let access = Access::new(root).allow(self.allow_outside);
            Some(Arc::new(Config::load_in(&file, &access)?))
        } else {
            None
        };
        self.by_folder.insert(key, c.clone());
        Ok(c)
    }
}
