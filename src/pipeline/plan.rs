//! Planning a batch: the files found, their outputs (one file, a mirrored tree, or in place),
//! the shard, and the checks that no two inputs are written to one file and nothing is written
//! over a file the run reads, all before anything is written.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use crate::error::{Error, ErrorKind};
use crate::gltf::overwrite;
use crate::pipeline::cache::MANIFEST;
use crate::pipeline::discover::{Found, discover_with};
use crate::pipeline::settings::Settings;
use crate::pipeline::shard::Shard;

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

/// Options of [`bake_files`](crate::bake_files).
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
    /// The JSON report the caller will write after the run (`--report`): planned with the
    /// run's other writes, so it is refused when it would replace a file the run reads or
    /// writes.
    pub report: Option<PathBuf>,
    /// Measure every baked channel's speed before and after (the file reports'
    /// `speed_cv_before` and `speed_cv_after`, else `None`), as `-v` asks; always with
    /// `report`. The written files are the same either way.
    pub speed_stats: bool,
}

/// One file to bake.
#[derive(Clone, Debug)]
pub struct Job {
    /// The input file, its relative path and config.
    pub found: Found,
    /// Where it is written.
    pub output: PathBuf,
}

/// The files a batch will bake, with their outputs and configs: [`discover_with`], then the
/// shard.
///
/// # Errors
///
/// [`ErrorKind::Setting`] of the run when a setting of `options.settings` is invalid (its
/// `table:` file cannot be read or is not a table); [`discover_with`]'s (a config file's
/// problems among them); [`ErrorKind::Unsupported`] for pictures in a build without the `plot`
/// feature; [`ErrorKind::Usage`] when the settings give a forward and an up axis on one line,
/// `-o` is given more than one file, two
/// inputs would be written to the same output, or `--out-dir` is an input folder or inside one;
/// [`ErrorKind::Overwrite`] when a file would be written over a file the run reads (an input,
/// or a buffer or image file of one; `-o` naming the input and `--in-place` replace the input,
/// and its sidecar its own buffer). Paths are compared as the files they resolve to, through
/// symlinks.
pub fn plan_files(options: &BatchOptions) -> Result<Vec<Job>, Error> {
    if cfg!(not(feature = "plot")) && options.plot.is_some() {
        return Err(Error::of_run(ErrorKind::Unsupported(
            "pictures (--plot) need arcbake's plot feature, which this build leaves out".into(),
        )));
    }
    // The command line's own settings (a `table:` curve read), checked once for the run.
    options.settings.options().map_err(Error::of_run)?;
    refuse_output_inside_inputs(options)?;
    if let Some(problem) = options.settings.axes_conflict() {
        return Err(Error::of_run(ErrorKind::Usage(problem)));
    }
    let found = discover_with(
        &options.inputs,
        options.config.as_deref(),
        &own_folders(options),
        &options.settings.allowed_folders(),
    )?;
    if let Output::File(_) = options.output {
        if found.len() > 1 {
            return Err(Error::of_run(ErrorKind::Usage(format!(
                "-o writes one file, but the inputs hold {}: use --out-dir or --in-place",
                found.len()
            ))));
        }
    }
    let jobs = jobs(options, found)?;
    refuse_overwrites(options, &jobs)?;
    Ok(jobs)
}

/// Refuses an `--out-dir` that is an input folder or inside one.
fn refuse_output_inside_inputs(options: &BatchOptions) -> Result<(), Error> {
    if let Output::Dir(d) = &options.output {
        for input in options.inputs.iter().filter(|i| i.is_dir()) {
            if overwrite::folder_inside(d, input) {
                return Err(Error::new(
                    d,
                    ErrorKind::Usage(format!(
                        "the output folder is the input folder '{}' or inside it; write the \
                         baked tree elsewhere",
                        input.display()
                    )),
                ));
            }
        }
    }
    Ok(())
}

/// The folders the run writes into, which are never read as inputs: the output, cache and
/// picture folders.
fn own_folders(options: &BatchOptions) -> Vec<PathBuf> {
    let mut skip = Vec::new();
    if let Output::Dir(d) = &options.output {
        skip.push(d.clone());
    }
    skip.extend(options.cache.iter().cloned());
    skip.extend(options.plot.iter().cloned());
    skip
}

/// The files of this shard, each with its output; refuses two inputs written to one file.
fn jobs(options: &BatchOptions, found: Vec<Found>) -> Result<Vec<Job>, Error> {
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
            return Err(Error::new(
                &output,
                ErrorKind::Usage(format!(
                    "'{}' and '{}' would both be written here",
                    other.display(),
                    f.input.display()
                )),
            ));
        }
        jobs.push(Job { found: f, output });
    }
    Ok(jobs)
}

/// Refuses a run that would write over a file it reads (see [`overwrite::check_run`]).
fn refuse_overwrites(options: &BatchOptions, jobs: &[Job]) -> Result<(), Error> {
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
    let mut extra: Vec<overwrite::Write> = options
        .cache
        .iter()
        .map(|d| overwrite::Write {
            path: d.join(MANIFEST),
            label: "cache manifest",
        })
        .collect();
    if let Some(report) = &options.report {
        refuse_report_folder(report)?;
        refuse_report_over_writes(report, &files, &extra)?;
        extra.push(overwrite::Write {
            path: report.clone(),
            label: "report",
        });
    }
    overwrite::check_run(&files, &extra)
        .map_err(|(path, message)| Error::new(path, ErrorKind::Overwrite(message)))
}

/// Refuses a report whose folder can never be made: its nearest existing ancestor is not a
/// folder (a missing folder is created when the report is written, as an output's is).
fn refuse_report_folder(report: &Path) -> Result<(), Error> {
    let folder = report.parent().filter(|p| !p.as_os_str().is_empty());
    let existing = folder
        .into_iter()
        .flat_map(Path::ancestors)
        .find(|a| !a.as_os_str().is_empty() && std::fs::symlink_metadata(a).is_ok());
    match existing {
        Some(a) if !a.is_dir() => Err(Error::new(
            report,
            ErrorKind::Usage(format!(
                "the report's folder cannot be made: '{}' is not a folder",
                a.display()
            )),
        )),
        _ => Ok(()),
    }
}

/// Refuses a report that would be written over a file the run writes (an output, its
/// sidecar, a picture, the cache manifest): the report would replace it after the run.
fn refuse_report_over_writes(
    report: &Path,
    files: &[overwrite::JobFiles],
    extra: &[overwrite::Write],
) -> Result<(), Error> {
    let id = overwrite::entry(report);
    let outputs = files.iter().flat_map(overwrite::JobFiles::writes);
    let others = extra.iter().map(|w| (w.path.clone(), w.label));
    for (path, label) in outputs.chain(others) {
        if overwrite::entry(&path) == id {
            return Err(Error::new(
                report,
                ErrorKind::Usage(format!(
                    "the report would be written over the run's {label} '{}'; name another file \
                     for --report",
                    path.display()
                )),
            ));
        }
    }
    Ok(())
}

/// The picture file for a job: `<plot dir>/<relative path>.png`.
pub(crate) fn plot_file(dir: &Path, job: &Job) -> PathBuf {
    let mut name = job.found.relative.as_os_str().to_os_string();
    name.push(".png");
    dir.join(name)
}
