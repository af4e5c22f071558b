//! Baking one file of a batch: settings, load, cache, bake, picture, and every file written in
//! full before any is put in place, so that a failure leaves nothing and the outcome says what is
//! on disk.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

use serde::Serialize;

use crate::error::{Error, ErrorKind};
use crate::gltf::atomic::Staged;
use crate::gltf::load_with;
use crate::gltf::resources::Copied;
use crate::gltf::{Asset, SaveOptions};
use crate::math::speed::SpeedCurve;
use crate::ops::bake::{Report, bake};
#[cfg(feature = "plot")]
use crate::ops::plot;
use crate::pipeline::cache::{CacheEntry, Manifest, cache_key};
use crate::pipeline::copies::Copies;
use crate::pipeline::plan::{BatchOptions, Job, Output, plot_file};
use crate::pipeline::settings::Settings;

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
#[derive(Debug, Serialize)]
pub struct FileOutcome {
    /// Input file.
    pub input: String,
    /// Output file.
    pub output: String,
    /// Baked, skipped or failed.
    pub status: FileStatus,
    /// The error, for a failed file.
    pub error: Option<Error>,
    /// Seconds spent on it.
    pub seconds: f64,
    /// Pictures written for it.
    pub plots: Vec<String>,
    /// The images and buffers its output refers to that were copied next to it
    /// (`--resources copy`, or a `.gltf` written away from its input), as their paths; for a
    /// file skipped as unchanged, the copies its earlier bake made.
    pub resources: Vec<String>,
    /// Its effective settings (config and command line over the defaults), once they are known.
    pub options: Option<Settings>,
    /// The bake's report (channels, bindings, notes, channel totals), for a baked file.
    #[serde(flatten)]
    pub report: Option<Report>,
}

/// Bakes one planned file (see [`plan_files`](crate::plan_files)) unless `cancel` is set or
/// `manifest` says it is unchanged, and returns what happened to it, with its new cache entry
/// when it was baked (or skipped) with a cache. Files copied next to the output go through
/// `copies`, once per run.
pub(crate) fn bake_one(
    job: &Job,
    options: &BatchOptions,
    manifest: &Manifest,
    copies: &Copies,
    cancel: &AtomicBool,
) -> (FileOutcome, Option<CacheEntry>) {
    let started = Instant::now();
    let mut outcome = FileOutcome {
        input: job.found.input.display().to_string(),
        output: job.output.display().to_string(),
        status: FileStatus::Failed,
        error: None,
        seconds: 0.0,
        plots: Vec::new(),
        resources: Vec::new(),
        options: None,
        report: None,
    };
    if cancel.load(Ordering::SeqCst) {
        outcome.status = FileStatus::Cancelled;
        return (outcome, None);
    }
    let result = File::new(job, options, cancel).bake(manifest, copies, &mut outcome);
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

/// One file of a batch, being baked.
struct File<'a> {
    job: &'a Job,
    options: &'a BatchOptions,
    cancel: &'a AtomicBool,
    /// Its effective settings.
    settings: Settings,
    /// Its picture, with `--plot`.
    plot: Option<PathBuf>,
}

impl<'a> File<'a> {
    fn new(job: &'a Job, options: &'a BatchOptions, cancel: &'a AtomicBool) -> Self {
        File {
            settings: job.found.settings(&options.settings),
            plot: options.plot.as_ref().map(|d| plot_file(d, job)),
            job,
            options,
            cancel,
        }
    }

    /// The steps: settings, load, the cache's verdict, bake, every file staged, then put in
    /// place unless the run was cancelled.
    fn bake(
        &self,
        manifest: &Manifest,
        copies: &Copies,
        outcome: &mut FileOutcome,
    ) -> Result<Option<CacheEntry>, Failure> {
        let input = &self.job.found.input;
        outcome.options = Some(self.settings.with_defaults());
        let (mut bake_options, mut save) = self
            .settings
            .options()
            .map_err(|kind| Error::new(input, kind))?;
        bake_options.no_speed_stats = !self.options.speed_stats && self.options.report.is_none();
        let access = self.job.found.access(&self.settings);
        let mut asset = load_with(input, &access)?;
        // A .gltf written from an embedded .gltf stays embedded.
        save.embed = self.settings.embed.unwrap_or_else(|| asset.is_embedded());
        let key = self.options.cache.as_ref().map(|_| self.key(&asset));
        if let Some(k) = &key {
            let entry = manifest.entry(input);
            let on_disk = |e: &CacheEntry| {
                self.job.output.exists() && e.resources.iter().all(|r| Path::new(r).exists())
            };
            if let Some(e) = entry.filter(|e| &e.key == k && on_disk(e)) {
                outcome.status = FileStatus::Skipped;
                outcome.resources.clone_from(&e.resources);
                return Ok(Some(e.clone()));
            }
        }
        let before = self.plot.as_ref().map(|_| asset.clone());
        let mut report = bake(&mut asset, &bake_options)?;
        // What loading noticed comes first among the notes.
        report.notes.splice(0..0, asset.notes().iter().cloned());
        let (copied, mut staged) = self.stage(&asset, &save)?;
        let speed = &bake_options.reparam.speed;
        let changed = report.changed();
        self.stage_picture(
            before.as_ref(),
            &asset,
            speed,
            changed,
            &mut staged,
            outcome,
        )?;
        if self.cancel.load(Ordering::SeqCst) {
            return Err(Failure::Cancelled);
        }
        // The copies first, so that the output never names a file not yet there.
        let resources = copies.place(copied)?;
        staged
            .commit()
            .map_err(|(at, e)| Error::new(at, ErrorKind::Write(e)))?;
        outcome.status = FileStatus::Baked;
        outcome.report = Some(report);
        outcome.resources = resources.iter().map(|r| r.display().to_string()).collect();
        // In place, the next run reads what was just written: remember that.
        let key = match (&key, &self.options.output) {
            (Some(_), Output::InPlace) => Some(self.key(&load_with(input, &access)?)),
            _ => key,
        };
        Ok(key.map(|key| CacheEntry {
            key,
            output: self.job.output.display().to_string(),
            resources: outcome.resources.clone(),
        }))
    }

    /// With `--plot`, the before/after picture of `before` and `after` against `speed`, drawn
    /// in full into `staged` (its folder created) and listed in `outcome`; none when nothing
    /// `changed`.
    fn stage_picture(
        &self,
        before: Option<&Asset>,
        after: &Asset,
        speed: &SpeedCurve,
        changed: bool,
        staged: &mut Staged,
        outcome: &mut FileOutcome,
    ) -> Result<(), Error> {
        #[cfg(feature = "plot")]
        if let (Some(file), Some(before), true) = (&self.plot, before, changed) {
            create_folder_of(file)?;
            // Each channel against the curve it was baked with (a mover's, its binding's).
            let target = plot::TargetCurve::Recorded(speed);
            let (pages, pictures) = plot::stage(before, after, target, file)?;
            staged.append(pictures);
            outcome.plots = pages.iter().map(|p| p.display().to_string()).collect();
        }
        // Without the feature, `plan_files` refuses `--plot`: there is never a picture to draw.
        #[cfg(not(feature = "plot"))]
        let _ = (before, after, speed, changed, staged, outcome);
        Ok(())
    }

    /// The cache key of `asset` with these settings, output and picture.
    fn key(&self, asset: &Asset) -> String {
        cache_key(
            asset,
            &self.settings,
            &self.job.output,
            self.plot.as_deref(),
        )
    }

    /// The baked asset written in full, not yet in place (so that a failure leaves nothing and
    /// the outcome says what is on disk), its folder created when it is missing (a mirrored
    /// tree, or `-o out/x.glb`), once the bake has succeeded; apart, the files copied next to
    /// it, which stay inside the output folder (`--out-dir`, or the output's own folder).
    fn stage(&self, asset: &Asset, save: &SaveOptions) -> Result<(Vec<Copied>, Staged), Error> {
        create_folder_of(&self.job.output)?;
        let root = match &self.options.output {
            Output::Dir(d) => Some(d.as_path()),
            Output::File(_) | Output::InPlace => None,
        };
        asset.stage_parts(&self.job.output, save, root)
    }
}

/// Creates the folder of `file` if it has one.
fn create_folder_of(file: &Path) -> Result<(), Error> {
    match file.parent().filter(|p| !p.as_os_str().is_empty()) {
        Some(dir) => {
            std::fs::create_dir_all(dir).map_err(|e| Error::new(dir, ErrorKind::CreateFolder(e)))
        }
        None => Ok(()),
    }
}

/// Why a file was not baked: the run was cancelled before its output was put in place, or an
/// error.
enum Failure {
    Cancelled,
    Error(Error),
}

impl From<Error> for Failure {
    fn from(e: Error) -> Self {
        Failure::Error(e)
    }
}
