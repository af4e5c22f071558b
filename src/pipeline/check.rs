//! `check` over files: every input's translation channels against the speed curve its settings
//! give, `jobs` files at once; a file that cannot be read is an error in its entry, and the others
//! go on.

use std::path::PathBuf;
use std::time::Instant;

use rayon::prelude::*;
use serde::Serialize;

use crate::error::{Error, ErrorKind};
use crate::gltf::load_with;
use crate::ops::check::{ChannelCheck, Verdict, check};
use crate::pipeline::discover::discover_with;
use crate::pipeline::pool::pool;
use crate::pipeline::settings::Settings;

/// Options of [`check_files`].
#[derive(Clone, Debug)]
pub struct CheckOptions {
    /// Files and folders (folders searched recursively for `*.gltf` and `*.glb`).
    pub inputs: Vec<PathBuf>,
    /// Settings from the command line (only `speed` and `allow-outside` matter), over
    /// `arcbake.toml`'s.
    pub settings: Settings,
    /// A config file for every input, instead of the `arcbake.toml` at each input's root.
    pub config: Option<PathBuf>,
    /// The threshold.
    pub max_cv: f64,
    /// Files read at once.
    pub jobs: usize,
}

/// One file's result.
#[derive(Debug, Serialize)]
pub struct FileCheck {
    /// The file.
    pub input: String,
    /// Its translation channels, or nothing when it could not be read.
    pub channels: Vec<ChannelCheck>,
    /// Why it could not be read.
    pub error: Option<Error>,
}

/// Totals of a check.
#[derive(Clone, Debug, Default, Serialize)]
pub struct CheckTotals {
    /// Files checked.
    pub files: usize,
    /// Files that could not be read.
    pub errors: usize,
    /// Channels measured.
    pub checked: usize,
    /// Channels above the threshold.
    pub failed: usize,
    /// Channels ignored.
    pub ignored: usize,
    /// Wall time, seconds.
    pub seconds: f64,
}

/// The result of [`check_files`].
#[derive(Debug, Serialize)]
pub struct CheckReport {
    /// The threshold used.
    pub max_cv: f64,
    /// Every file, in input order.
    pub files: Vec<FileCheck>,
    /// Totals.
    pub totals: CheckTotals,
}

impl CheckReport {
    /// Whether every file was read and no channel failed.
    pub fn passed(&self) -> bool {
        self.totals.errors == 0 && self.totals.failed == 0
    }
}

/// Checks every file of the inputs, `jobs` at once; each file is compared with the speed curve
/// its settings give (`arcbake.toml` then the command line; constant by default).
///
/// # Errors
///
/// A message for problems of the inputs themselves (missing input, malformed config, no files)
/// and [`ErrorKind::Setting`] of the run for an invalid setting of `options.settings` (its
/// `table:` file cannot be read or is not a table); a file that cannot be read is an error in
/// its [`FileCheck`].
pub fn check_files(options: &CheckOptions) -> Result<CheckReport, Error> {
    let started = Instant::now();
    // The command line's own settings (a `table:` curve read), checked once for the run.
    options.settings.options().map_err(Error::of_run)?;
    let found = discover_with(
        &options.inputs,
        options.config.as_deref(),
        &[],
        &options.settings.allowed_folders(),
    )?;
    let pool = pool(options.jobs, found.len())?;
    let files: Vec<FileCheck> = pool.install(|| {
        found
            .par_iter()
            .map(|f| {
                let settings = f.settings(&options.settings);
                let mut out = FileCheck {
                    input: f.input.display().to_string(),
                    channels: Vec::new(),
                    error: None,
                };
                let result = settings
                    .speed
                    .as_deref()
                    .map(crate::pipeline::settings::parse_speed)
                    .transpose()
                    .map_err(|problem| {
                        let name = "speed".to_string();
                        Error::new(&f.input, ErrorKind::Setting { name, problem })
                    })
                    .and_then(|speed| {
                        let asset = load_with(&f.input, &f.access(&settings))?;
                        check(&asset, speed.as_ref(), options.max_cv)
                    });
                match result {
                    Ok(c) => out.channels = c,
                    Err(e) => out.error = Some(e),
                }
                out
            })
            .collect()
    });
    let mut totals = CheckTotals {
        files: files.len(),
        ..CheckTotals::default()
    };
    for f in &files {
        totals.errors += usize::from(f.error.is_some());
        for c in &f.channels {
            match c.verdict {
                Verdict::Pass => totals.checked += 1,
                Verdict::Fail => {
                    totals.checked += 1;
                    totals.failed += 1;
                }
                Verdict::Ignored => totals.ignored += 1,
            }
        }
    }
    totals.seconds = started.elapsed().as_secs_f64();
    Ok(CheckReport {
        max_cv: options.max_cv,
        files,
        totals,
    })
}
