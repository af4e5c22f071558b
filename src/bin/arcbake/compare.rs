//! `arcbake compare`: before and after side by side in one file, and a page that plays it.

use std::io::Write;
use std::process::ExitCode;

use arcbake::CompareOptions;

use crate::Failure;
use crate::cli::CompareArgs;
use crate::plot::before_after;
use crate::show::{fixed, name, plural};

/// Loads INPUT (and BAKED, or bakes INPUT in memory with the flags and its folder's
/// arcbake.toml, as `plot` does), builds the comparison and writes it, with the page if asked.
pub(crate) fn run(args: &CompareArgs) -> Result<ExitCode, Failure> {
    let (before, after, _) = before_after(
        &args.input,
        args.baked.as_deref(),
        args.config.as_deref(),
        &args.settings.settings,
    )?;
    let compared = arcbake::compare(
        &before,
        &after,
        &CompareOptions {
            offset: args.offset,
            beads: args.beads,
        },
    )?;
    let page = args
        .html
        .as_deref()
        .map(|html| (html, args.three_url.as_str()));
    compared.save(&args.output, page)?;

    let mut err = std::io::stderr().lock();
    let report = compared.report();
    for note in &report.notes {
        writeln!(err, "warning: {}: {note}", name(&args.input))?;
    }
    let roots: Vec<&str> = report.roots.iter().map(|r| r.name.as_str()).collect();
    let [x, y, z] = report.offset.map(|v| fixed(v, 3));
    writeln!(
        err,
        "compared {} ({}): {}, {}, after offset by ({x}, {y}, {z}) → {}",
        plural(report.roots.len(), "root", "roots"),
        roots.join(", "),
        plural(report.channels.len(), "channel", "channels"),
        plural(report.beads, "bead", "beads"),
        name(&args.output)
    )?;
    if let Some(html) = &args.html {
        writeln!(err, "page → {}", name(html))?;
    }
    Ok(ExitCode::SUCCESS)
}
