//! `arcbake plot`: before/after pictures of a file baked now, in memory, or of two files.

use std::io::Write;
use std::path::Path;
use std::process::ExitCode;

use arcbake::{Access, Asset, BakeOptions, Settings};

use crate::Failure;
use crate::cli::PlotArgs;

pub(crate) fn run(args: &PlotArgs) -> Result<ExitCode, Failure> {
    let (before, after, options) = before_after(
        &args.input,
        args.baked.as_deref(),
        args.config.as_deref(),
        &args.settings.settings,
    )?;
    // Two files: a --speed given names the target; else each channel's record does.
    let speed = &options.reparam.speed;
    let target = if args.baked.is_some() && args.settings.settings.speed.is_some() {
        arcbake::TargetCurve::Given(speed)
    } else {
        arcbake::TargetCurve::Recorded(speed)
    };
    let pages = arcbake::plot(&before, &after, target, &args.output)?;
    let mut err = std::io::stderr().lock();
    for p in pages {
        writeln!(err, "picture → {}", p.display())?;
    }
    Ok(ExitCode::SUCCESS)
}

/// `input`, and `baked` or `input` baked now in memory with `cli` over its folder's
/// arcbake.toml (or `config`), with the bake options in effect: what `plot` and `compare` show.
pub(crate) fn before_after(
    input: &Path,
    baked: Option<&Path>,
    config: Option<&Path>,
    cli: &Settings,
) -> Result<(Asset, Asset, BakeOptions), Failure> {
    // The command line's own settings (a `table:` curve read), once, as a usage error.
    cli.options().map_err(arcbake::Error::of_run)?;
    let allowed = cli.allowed_folders();
    let found = arcbake::discover_with(
        std::slice::from_ref(&input.to_path_buf()),
        config,
        &[],
        &allowed,
    )?;
    let settings = found
        .first()
        .map_or_else(|| cli.clone(), |f| f.settings(cli));
    let (options, _) = settings
        .options()
        .map_err(|kind| arcbake::Error::new(input, kind))?;
    let access = found
        .first()
        .map_or_else(|| Access::for_file(input), |f| f.access(&settings));
    let before = arcbake::load_with(input, &access)?;
    warn_notes(input, &before)?;
    let after = match baked {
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
    Ok((before, after, options))
}

/// Prints what loading `path` noticed, as `warning:` lines.
pub(crate) fn warn_notes(path: &Path, asset: &Asset) -> std::io::Result<()> {
    let mut err = std::io::stderr().lock();
    for note in asset.notes() {
        writeln!(err, "warning: {}: {note}", path.display())?;
    }
    Ok(())
}
