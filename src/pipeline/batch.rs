//! Baking many files: inputs and folders, mirrored output trees or in-place replacement, per-file
//! settings from `arcbake.toml`, parallel jobs, a content-hash cache, deterministic shards, and
//! one aggregated report. A broken file never stops the others.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::str::FromStr;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::error::FileError;
use crate::gltf::access::{self, Access};
use crate::gltf::atomic::Staged;
use crate::gltf::{Asset, overwrite, uri};
use crate::ops::bake::Report;
use crate::ops::report::{Status, VERSION};
use crate::pipeline::config::{CONFIG_FILE, Config};
use crate::pipeline::settings::Settings;

/// Where outputs go.
#[derive(Clone, Debug, PartialEq)]
pub enum Output {
    /// One input, written to this file.
    File(PathBuf),
    /// Every input written under this folder, mirroring its path below the input it came from.
    Dir(PathBuf),
    /// Every input replaced (atomically).
    InPlace,
}

/// `I/N`: the `I`-th of `N` deterministic shares of the inputs (`1 ≤ I ≤ N`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shard {
    /// Which share, from 1.
    pub index: usize,
    /// How many shares.
    pub count: usize,
}

impl FromStr for Shard {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, String> {
        let bad = || format!("expected I/N with 1 ≤ I ≤ N, got {s:?}");
        let (i, n) = s.split_once('/').ok_or_else(bad)?;
        let (index, count) = (
            i.trim().parse().map_err(|_| bad())?,
            n.trim().parse().map_err(|_| bad())?,
        );
        if count == 0 || index == 0 || index > count {
            return Err(bad());
        }
        Ok(Shard { index, count })
    }
}

impl Shard {
    /// Whether the file at `relative` (to its input root) is in this share: decided by a hash of
    /// the path, so adding or removing other files never moves a file between shares.
    pub fn takes(&self, relative: &Path) -> bool {
        let key = uri::slash_path(relative);
        let h = blake3::hash(key.as_bytes());
        let n = u64::from_le_bytes(h.as_bytes()[..8].try_into().expect("8 bytes"));
        (n % self.count as u64) as usize == self.index - 1
    }
}

/// Options of [`bake_files`].
#[derive(Clone, Debug)]
pub struct BatchOptions {
    /// Files and folders (folders are searched recursively for `*.gltf` and `*.glb`).
    pub inputs: Vec<PathBuf>,
    /// Where outputs go.
    pub output: Output,
    /// Settings from the command line, which win over `arcbake.toml`.
    pub settings: Settings,
    /// A config file for every input, instead of the `arcbake.toml` at each input's root.
    pub config: Option<PathBuf>,
    /// Files baked at once.
    pub jobs: usize,
    /// Folder of the content-hash cache.
    pub cache: Option<PathBuf>,
    /// Only this share of the inputs.
    pub shard: Option<Shard>,
    /// Folder for before/after pictures, one per file.
    pub plot: Option<PathBuf>,
}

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

/// One file to bake.
#[derive(Clone, Debug)]
pub struct Job {
    /// The input file, its relative path and config.
    pub found: Found,
    /// Where it is written.
    pub output: PathBuf,
}

/// What happened to a file.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum FileStatus {
    /// Baked and written.
    Baked,
    /// Unchanged since the last successful bake (`--cache`): its output was left as it was.
    Skipped,
    /// Not written; see the error.
    Failed,
    /// Not baked: the run was cancelled (SIGINT, SIGTERM) before it was done.
    Cancelled,
}

/// One file's line of the batch report.
#[derive(Clone, Debug, Serialize)]
pub struct FileOutcome {
    /// Input file.
    pub input: String,
    /// Output file.
    pub output: String,
    /// Baked, skipped or failed.
    pub status: FileStatus,
    /// The error, for a failed file.
    pub error: Option<FileError>,
    /// Seconds spent on it.
    pub seconds: f64,
    /// Pictures written for it.
    pub plots: Vec<String>,
    /// Its effective settings (config and command line over the defaults), once they are known.
    pub options: Option<Settings>,
    /// The bake's report (channels, bindings, notes, channel totals), for a baked file.
    #[serde(flatten)]
    pub report: Option<Report>,
}

/// Totals of a batch.
#[derive(Clone, Debug, Default, Serialize)]
pub struct BatchTotals {
    /// Files considered (after sharding).
    pub files: usize,
    /// Files baked.
    pub baked: usize,
    /// Files skipped by the cache, unchanged since their last bake.
    pub skipped: usize,
    /// Files that failed.
    pub failed: usize,
    /// Files not baked because the run was cancelled.
    pub cancelled: usize,
    /// Translation channels baked, over all files.
    pub channels_baked: usize,
    /// Movers baked along spline paths, over all files.
    pub movers_followed: usize,
    /// Wall time of the batch, seconds.
    pub seconds: f64,
}

/// The aggregated report of a batch.
#[derive(Clone, Debug, Serialize)]
pub struct BatchReport {
    /// `arcbake`.
    pub tool: &'static str,
    /// The tool's version.
    pub version: &'static str,
    /// Every file, in input order.
    pub files: Vec<FileOutcome>,
    /// Totals.
    pub totals: BatchTotals,
}

/// Progress of a batch, for a progress bar.
#[derive(Clone, Copy, Debug)]
pub enum Progress<'a> {
    /// The batch has this many files.
    Start(usize),
    /// A file is being baked.
    Begin(&'a Path),
    /// A file is done.
    Done(&'a Path, FileStatus),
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
    visited: &mut std::collections::HashSet<PathBuf>,
    out: &mut Vec<PathBuf>,
) -> Result<(), String> {
    if !visited.insert(access::locate(dir)) {
        return Ok(());
    }
    let mut entries: Vec<PathBuf> = std::fs::read_dir(dir)
        .map_err(|e| format!("cannot read folder '{}': {e}", dir.display()))?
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
/// A message when an input does not exist, a folder cannot be read, a config file is malformed,
/// or nothing is found.
pub fn discover(
    inputs: &[PathBuf],
    config: Option<&Path>,
    skip: &[PathBuf],
) -> Result<Vec<Found>, String> {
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
) -> Result<Vec<Found>, String> {
    let skip: Vec<PathBuf> = skip.iter().map(|p| uri::normalize(p)).collect();
    let forced = match config {
        Some(c) => Some(Arc::new(Config::load_in(
            c,
            &Access::for_file(c).allow(allow_outside),
        )?)),
        None => None,
    };
    let mut configs: BTreeMap<PathBuf, Option<Arc<Config>>> = BTreeMap::new();
    let mut config_at = |dir: &Path, root: &Path| -> Result<Option<Arc<Config>>, String> {
        if let Some(f) = &forced {
            return Ok(Some(Arc::clone(f)));
        }
        let key = uri::normalize(dir);
        if let Some(c) = configs.get(&key) {
            return Ok(c.clone());
        }
        let file = dir.join(CONFIG_FILE);
        // Anything by that name is read, so that a FIFO or a device is refused, not skipped.
        let c = if std::fs::metadata(&file).is_ok() {
            let access = Access::new(root).allow(allow_outside);
            Some(Arc::new(Config::load_in(&file, &access)?))
        } else {
            None
        };
        configs.insert(key, c.clone());
        Ok(c)
    };
    let mut out = Vec::new();
    let mut seen = std::collections::BTreeSet::new();
    for input in inputs {
        if input.is_dir() {
            let mut files = Vec::new();
            walk(input, &skip, &mut Default::default(), &mut files)?;
            let root = access::locate(input);
            let config = config_at(input, &root)?;
            for f in files {
                let relative = f.strip_prefix(input).unwrap_or(&f).to_path_buf();
                if seen.insert(access::locate(&f)) {
                    out.push(Found {
                        input: f,
                        relative,
                        root: root.clone(),
                        config: config.clone(),
                    });
                }
            }
        } else if std::fs::metadata(input).is_ok() {
            let parent = input
                .parent()
                .filter(|p| !p.as_os_str().is_empty())
                .unwrap_or(Path::new("."));
            let relative = PathBuf::from(input.file_name().unwrap_or_default());
            let root = Access::for_file(input).root().to_path_buf();
            if seen.insert(access::locate(input)) {
                out.push(Found {
                    input: input.clone(),
                    relative,
                    config: config_at(parent, &root)?,
                    root,
                });
            }
        } else {
            return Err(format!(
                "{}: cannot read: no such file or folder",
                input.display()
            ));
        }
    }
    if out.is_empty() {
        return Err("no .gltf or .glb files in the inputs".into());
    }
    Ok(out)
}

/// The files a batch will bake, with their outputs and configs: [`discover`], then the shard.
///
/// # Errors
///
/// [`discover`]'s, and a message when `-o` is given more than one file, two inputs would be
/// written to the same output, `--out-dir` is an input folder or inside one, or a file would be
/// written over a file the run reads (an input, or a buffer or image file of one; `-o` naming
/// the input and `--in-place` replace the input, and its sidecar its own buffer). Paths are
/// compared as the files they resolve to, through symlinks.
pub fn plan_files(options: &BatchOptions) -> Result<Vec<Job>, String> {
    if let Output::Dir(d) = &options.output {
        for input in options.inputs.iter().filter(|i| i.is_dir()) {
            if overwrite::folder_inside(d, input) {
                return Err(format!(
                    "{}: the output folder is the input folder '{}' or inside it; \
                     write the baked tree elsewhere",
                    d.display(),
                    input.display()
                ));
            }
        }
    }
    let mut skip = Vec::new();
    if let Output::Dir(d) = &options.output {
        skip.push(d.clone());
    }
    if let Some(c) = &options.cache {
        skip.push(c.clone());
    }
    if let Some(p) = &options.plot {
        skip.push(p.clone());
    }
    let found = discover_with(
        &options.inputs,
        options.config.as_deref(),
        &skip,
        &options.settings.allowed_folders(),
    )?;
    if let Output::File(_) = options.output {
        if found.len() > 1 {
            return Err(format!(
                "-o writes one file, but the inputs hold {}: use --out-dir or --in-place",
                found.len()
            ));
        }
    }
    let mut outputs = BTreeMap::new();
    let mut jobs = Vec::new();
    for f in found {
        if options.shard.is_some_and(|s| !s.takes(&f.relative)) {
            continue;
        }
        let output = match &options.output {
            Output::File(o) => o.clone(),
            Output::Dir(d) => d.join(&f.relative),
            Output::InPlace => f.input.clone(),
        };
        if let Some(other) = outputs.insert(overwrite::entry(&output), f.input.clone()) {
            return Err(format!(
                "'{}' and '{}' would both be written to '{}'",
                other.display(),
                f.input.display(),
                output.display()
            ));
        }
        jobs.push(Job { found: f, output });
    }
    let files: Vec<overwrite::JobFiles> = jobs
        .iter()
        .map(|job| overwrite::JobFiles {
            input: job.found.input.clone(),
            output: job.output.clone(),
            may_replace_input: !matches!(options.output, Output::Dir(_)),
            embed: job.found.settings(&options.settings).embed,
            also: options
                .plot
                .iter()
                .map(|d| overwrite::Write {
                    path: plot_file(d, job),
                    label: "picture",
                })
                .collect(),
        })
        .collect();
    let manifest: Vec<overwrite::Write> = options
        .cache
        .iter()
        .map(|d| overwrite::Write {
            path: d.join(MANIFEST),
            label: "cache manifest",
        })
        .collect();
    overwrite::check_run(&files, &manifest)?;
    Ok(jobs)
}

/// A thread pool for `jobs` at once over `files` files: no more threads than there are files or
/// cores, whichever is more (one file's channels are baked in parallel too), and at least one.
pub(crate) fn pool(jobs: usize, files: usize) -> Result<rayon::ThreadPool, String> {
    let cores = std::thread::available_parallelism().map_or(1, usize::from);
    rayon::ThreadPoolBuilder::new()
        .num_threads(jobs.clamp(1, files.max(cores).max(1)))
        .build()
        .map_err(|e| format!("cannot start {jobs} threads: {e}"))
}

/// The cache's record of successful bakes: input → key of what produced its output.
#[derive(Debug, Default, Serialize, Deserialize)]
struct Manifest {
    version: u32,
    entries: BTreeMap<String, CacheEntry>,
}

#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
struct CacheEntry {
    key: String,
    output: String,
}

const MANIFEST: &str = "arcbake-cache.json";

/// The manifest's key for an input: its normalized path.
fn manifest_key(input: &Path) -> String {
    uri::normalize(input).display().to_string()
}

/// A hash of everything a bake depends on: the tool's version, the effective settings (and a
/// speed table's content), the output and picture paths, and the asset's document and buffers.
fn cache_key(asset: &Asset, settings: &Settings, output: &Path, plot: Option<&Path>) -> String {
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
    h.finalize().to_hex().to_string()
}

/// Bakes every planned file (see [`plan_files`]) with `options.jobs` at once, calling `progress` as
/// files start and finish.
///
/// # Errors
///
/// A message for problems of the batch itself (inputs, config, cache folder); a file that fails
/// is reported in its [`FileOutcome`] and the others go on.
pub fn bake_files(
    options: &BatchOptions,
    progress: &(dyn Fn(Progress<'_>) + Sync),
) -> Result<BatchReport, String> {
    bake_files_cancellable(options, progress, &AtomicBool::new(false))
}

/// [`bake_files`], stopping early once `cancel` is set (e.g. by a signal handler): files not
/// started, and files whose output is not yet in place, are not written (their temporary files
/// are removed) and are reported [`FileStatus::Cancelled`]; files already written stay, and the
/// cache manifest records them.
///
/// # Errors
///
/// As [`bake_files`].
pub fn bake_files_cancellable(
    options: &BatchOptions,
    progress: &(dyn Fn(Progress<'_>) + Sync),
    cancel: &AtomicBool,
) -> Result<BatchReport, String> {
    let started = Instant::now();
    let jobs = plan_files(options)?;
    let manifest_path = options.cache.as_ref().map(|d| d.join(MANIFEST));
    if let Some(d) = &options.cache {
        std::fs::create_dir_all(d)
            .map_err(|e| format!("cannot create cache folder '{}': {e}", d.display()))?;
    }
    let manifest: Manifest = match &manifest_path {
        Some(p) if p.is_file() => access::read_regular_text(p)
            .ok()
            .and_then(|t| serde_json::from_str(&t).ok())
            .unwrap_or_default(),
        _ => Manifest::default(),
    };
    progress(Progress::Start(jobs.len()));
    let pool = pool(options.jobs, jobs.len())?;
    let results: Vec<(FileOutcome, Option<CacheEntry>)> = pool.install(|| {
        jobs.par_iter()
            .map(|job| {
                progress(Progress::Begin(&job.found.input));
                let r = bake_one(job, options, &manifest, cancel);
                progress(Progress::Done(&job.found.input, r.0.status));
                r
            })
            .collect()
    });
    let mut manifest = manifest;
    let mut files = Vec::with_capacity(results.len());
    let mut totals = BatchTotals {
        files: jobs.len(),
        ..BatchTotals::default()
    };
    for (job, (outcome, entry)) in jobs.iter().zip(results) {
        match outcome.status {
            FileStatus::Baked => totals.baked += 1,
            FileStatus::Skipped => totals.skipped += 1,
            FileStatus::Failed => totals.failed += 1,
            FileStatus::Cancelled => totals.cancelled += 1,
        }
        if let Some(r) = &outcome.report {
            totals.channels_baked += r.totals.baked;
            totals.movers_followed += r
                .follow
                .iter()
                .filter(|f| f.status == Status::Baked)
                .count();
        }
        if let Some(e) = entry {
            manifest.entries.insert(manifest_key(&job.found.input), e);
        }
        files.push(outcome);
    }
    if let Some(p) = &manifest_path {
        manifest.version = 1;
        let text = serde_json::to_string_pretty(&manifest).expect("manifest serializes");
        crate::gltf::atomic::write_bytes(p, text.as_bytes())
            .map_err(|e| format!("cannot write the cache manifest '{}': {e}", p.display()))?;
    }
    totals.seconds = started.elapsed().as_secs_f64();
    Ok(BatchReport {
        tool: "arcbake",
        version: VERSION,
        files,
        totals,
    })
}

/// The picture file for a job: `<plot dir>/<relative path>.png`.
fn plot_file(dir: &Path, job: &Job) -> PathBuf {
    let mut name = job.found.relative.as_os_str().to_os_string();
    name.push(".png");
    dir.join(name)
}

fn bake_one(
    job: &Job,
    options: &BatchOptions,
    manifest: &Manifest,
    cancel: &AtomicBool,
) -> (FileOutcome, Option<CacheEntry>) {
    let started = Instant::now();
    let input = &job.found.input;
    let mut outcome = FileOutcome {
        input: input.display().to_string(),
        output: job.output.display().to_string(),
        status: FileStatus::Failed,
        error: None,
        seconds: 0.0,
        plots: Vec::new(),
        options: None,
        report: None,
    };
    let entry_key = manifest_key(input);
    let cancelled = || cancel.load(Ordering::SeqCst);
    if cancelled() {
        outcome.status = FileStatus::Cancelled;
        return (outcome, None);
    }
    let result = (|| -> Result<Option<CacheEntry>, Failure> {
        let settings = job.found.settings(&options.settings);
        outcome.options = Some(settings.with_defaults());
        let (bake, mut save) = settings.options().map_err(|e| FileError::new(input, e))?;
        let access = job.found.access(&settings);
        let mut asset = crate::load_with(input, &access)?;
        // A .gltf written from an embedded .gltf stays embedded.
        save.embed = settings.embed.unwrap_or_else(|| asset.is_embedded());
        let plot = options.plot.as_ref().map(|d| plot_file(d, job));
        let key_of = |a: &Asset| cache_key(a, &settings, &job.output, plot.as_deref());
        let key = options.cache.as_ref().map(|_| key_of(&asset));
        if let Some(k) = &key {
            let entry = manifest.entries.get(&entry_key);
            if entry.is_some_and(|e| &e.key == k) && job.output.exists() {
                outcome.status = FileStatus::Skipped;
                return Ok(entry.cloned());
            }
        }
        let before = plot.as_ref().map(|_| asset.clone());
        let mut report = crate::bake(&mut asset, &bake)?;
        // What loading noticed comes first among the notes.
        report.notes.splice(0..0, asset.notes().iter().cloned());
        if matches!(options.output, Output::Dir(_)) {
            if let Some(parent) = job.output.parent().filter(|p| !p.as_os_str().is_empty()) {
                std::fs::create_dir_all(parent)
                    .map_err(|e| FileError::new(parent, format!("cannot create folder: {e}")))?;
            }
        }
        // Every file is written in full (the picture drawn) before any is put in place, so a
        // failure leaves nothing and the outcome says what is on disk.
        let mut staged = asset.stage(&job.output, &save)?;
        if let (Some(file), Some(before)) = (&plot, &before) {
            if let Some(p) = file.parent() {
                std::fs::create_dir_all(p)
                    .map_err(|e| FileError::new(p, format!("cannot create folder: {e}")))?;
            }
            let (pages, pictures) =
                crate::ops::plot::stage(before, &asset, &bake.reparam.speed, file)?;
            staged.append(pictures);
            outcome.plots = pages.iter().map(|p| p.display().to_string()).collect();
        }
        if cancelled() {
            return Err(Failure::Cancelled);
        }
        commit(staged)?;
        outcome.status = FileStatus::Baked;
        outcome.report = Some(report);
        // In place, the next run reads what was just written: remember that.
        let key = match (&key, &options.output) {
            (Some(_), Output::InPlace) => Some(key_of(&crate::load_with(input, &access)?)),
            _ => key,
        };
        Ok(key.map(|key| CacheEntry {
            key,
            output: job.output.display().to_string(),
        }))
    })();
    outcome.seconds = started.elapsed().as_secs_f64();
    match result {
        Ok(entry) => (outcome, entry),
        Err(Failure::Cancelled) => {
            outcome.status = FileStatus::Cancelled;
            outcome.plots.clear();
            (outcome, None)
        }
        Err(Failure::Error(e)) => {
            outcome.status = FileStatus::Failed;
            outcome.error = Some(e);
            outcome.report = None;
            outcome.plots.clear();
            (outcome, None)
        }
    }
}

/// Why a file was not baked: the run was cancelled before its output was put in place, or an
/// error.
enum Failure {
    Cancelled,
    Error(FileError),
}

impl From<FileError> for Failure {
    fn from(e: FileError) -> Self {
        Failure::Error(e)
    }
}

impl From<crate::Error> for Failure {
    fn from(e: crate::Error) -> Self {
        Failure::Error(e.into())
    }
}

/// Puts a file's written files in place.
fn commit(staged: Staged) -> Result<(), FileError> {
    staged
        .commit()
        .map_err(|(at, e)| FileError::new(at, format!("cannot write: {e}")))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_split_the_inputs_between_them() {
        let files: Vec<PathBuf> = (0..200)
            .map(|i| PathBuf::from(format!("dir/file{i}.glb")))
            .collect();
        let shards: Vec<Shard> = (1..=3).map(|i| Shard { index: i, count: 3 }).collect();
        let mut total = 0;
        for s in &shards {
            let n = files.iter().filter(|f| s.takes(f)).count();
            assert!(n > 40, "a fair share: {n}");
            total += n;
        }
        assert_eq!(total, 200, "every file in exactly one shard");
        for f in &files {
            assert_eq!(shards.iter().filter(|s| s.takes(f)).count(), 1);
        }
        assert!("0/3".parse::<Shard>().is_err() && "4/3".parse::<Shard>().is_err());
        assert_eq!(
            "2/5".parse::<Shard>().unwrap(),
            Shard { index: 2, count: 5 }
        );
    }
}
