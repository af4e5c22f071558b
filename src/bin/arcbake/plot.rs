//! `arcbake plot`: before/after pictures of a file baked now, in memory, or of two files.

use std::io::Write;
use std::path::Path;
use std::process::ExitCode;

use arcbake::{Access, Asset};

use crate::Failure;
use crate::cli::PlotArgs;

pub(crate) fn run(args: &PlotArgs) -> Result<ExitCode, Failure> {
    let cli = &args.settings.settings;
    let allowed = cli.allowed_folders();
    let found = arcbake::discover_with(
        std::slice::from_ref(&args.input),
        args.config.as_deref(),
        &[],
        &allowed,
    )?;
    let settings = found
        .first()
        .map_or_else(|| cli.clone(), |f| f.settings(cli));
    let (options, _) = settings
        .options()
        .map_err(|kind| arcbake::Error::new(&args.input, kind))?;
    let access = found
        .first()
        .map_or_else(|| Access::for_file(&args.input), |f| f.access(&settings));
    let before = arcbake::load_with(&args.input, &access)?;
    warn_notes(&args.input, &before)?;
    let after = match &args.baked {
        Some(path) => {
            // A baked file's URIs may lead back to where INPUT's lead.
            let reach = Access::for_file(path)
                .allow(&allowed)
                .allow([access.root()]);
            let after = arcbake::load_with(path, &reach)?;
            warn_notes(path, &after)?;
            after
        }
        None => {
            let mut after = before.clone();
            arcbake::bake(&mut after, &options)?;
            after
        }
    };
    let pages = arcbake::plot(&before, &after, &options.reparam.speed, &args.output)?;
    let mut err = std::io::stderr().lock();
    for p in pages {
        writeln!(err, "picture → {}", p.display())?;
    }
    Ok(ExitCode::SUCCESS)
}

/// Prints what loading `path` noticed, as `warning:` lines.
pub(crate) fn warn_notes(path: &Path, asset: &Asset) -> std::io::Result<()> {
    let mut err = std::io::stderr().lock();
    for note in asset.notes() {
        writeln!(err, "warning: {}: {note}", path.display())?;
    }
    Ok(())
}
