//! Baking many files: inputs and folders, mirrored output trees or in-place replacement, per-file
//! settings from `arcbake.toml`, parallel jobs, a content-hash cache, deterministic shards, and
//! one aggregated report. A broken file never stops the others.

use std::path::Path;
use std::sync::atomic::AtomicBool;
use std::time::Instant;

use rayon::prelude::*;
use serde::Serialize;

use crate::error::Error;
use crate::ops::report::{Status, VERSION};
use crate::pipeline::cache::{CacheEntry, Manifest};
use crate::pipeline::copies::Copies;
use crate::pipeline::one_file::{FileOutcome, FileStatus, bake_one};
use crate::pipeline::plan::{BatchOptions, plan_files};
use crate::pipeline::pool::pool;

/// Totals of a batch.
#[derive(Clone, Debug, Default, Serialize)]
pub struct BatchTotals {
    /// Files considered (after sharding).
    pub files: usize,
    /// Files baked.
    pub baked: usize,
    /// Of the files baked, those where nothing changed (no channel baked, no mover followed):
    /// written as they were read.
    pub unchanged: usize,
    /// Files skipped by the cache, unchanged since their last bake.
    pub skipped: usize,
    /// Files that failed.
    pub failed: usize,
    /// Files not baked because the run was cancelled.
    pub cancelled: usize,
    /// Translation channels baked, over all files.
    pub channels_baked: usize,
    /// Channels re-timed with a baked node, over all files.
    pub channels_retimed: usize,
    /// Movers baked along spline paths, over all files.
    pub movers_followed: usize,
    /// Wall time of the batch, seconds.
    pub seconds: f64,
}

/// The aggregated report of a batch.
#[derive(Debug, Serialize)]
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

/// Bakes every planned file (see [`plan_files`]) with `options.jobs` at once, calling `progress` as
/// files start and finish.
///
/// # Errors
///
/// An [`Error`] for problems of the batch itself (inputs, config, outputs that would collide or
/// overwrite what the run reads, the cache folder, threads); a file that fails is reported in
/// its [`FileOutcome`] and the others go on.
pub fn bake_files(
    options: &BatchOptions,
    progress: &(dyn Fn(Progress<'_>) + Sync),
) -> Result<BatchReport, Error> {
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
) -> Result<BatchReport, Error> {
    let started = Instant::now();
    let jobs = plan_files(options)?;
    let mut manifest = match &options.cache {
        Some(dir) => Manifest::open(dir)?,
        None => Manifest::default(),
    };
    progress(Progress::Start(jobs.len()));
    let pool = pool(options.jobs, jobs.len())?;
    let copies = Copies::default();
    let results: Vec<(FileOutcome, Option<CacheEntry>)> = pool.install(|| {
        jobs.par_iter()
            .map(|job| {
                progress(Progress::Begin(&job.found.input));
                let r = bake_one(job, options, &manifest, &copies, cancel);
                progress(Progress::Done(&job.found.input, r.0.status));
                r
            })
            .collect()
    });
    let mut files = Vec::with_capacity(results.len());
    let mut totals = BatchTotals {
        files: jobs.len(),
        ..BatchTotals::default()
    };
    for (job, (outcome, entry)) in jobs.iter().zip(results) {
        totals.add(&outcome);
        if let Some(e) = entry {
            manifest.record(&job.found.input, e);
        }
        files.push(outcome);
    }
    if let Some(dir) = &options.cache {
        manifest.save(dir)?;
    }
    totals.seconds = started.elapsed().as_secs_f64();
    Ok(BatchReport {
        tool: "arcbake",
        version: VERSION,
        files,
        totals,
    })
}

impl BatchTotals {
    /// Counts one file.
    fn add(&mut self, outcome: &FileOutcome) {
        match outcome.status {
            FileStatus::Baked => {
                self.baked += 1;
                if outcome.report.as_ref().is_some_and(|r| !r.changed()) {
                    self.unchanged += 1;
                }
            }
            FileStatus::Skipped => self.skipped += 1,
            FileStatus::Failed => self.failed += 1,
            FileStatus::Cancelled => self.cancelled += 1,
        }
        if let Some(r) = &outcome.report {
            self.channels_baked += r.totals.baked;
            self.channels_retimed += r.totals.retimed;
            self.movers_followed += r
                .follow
                .iter()
                .filter(|f| f.status == Status::Baked)
                .count();
        }
    }
}
