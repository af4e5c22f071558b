//! `arcbake check`: a line per file (`ok` or `FAIL` per channel) and a summary on stdout, or
//! every file and channel as JSON.

use std::io::Write;
use std::path::Path;
use std::process::ExitCode;

use arcbake::{CheckOptions, CheckReport, Settings, Verdict};

use crate::Failure;
use crate::cli::CheckArgs;
use crate::show::{fixed, jobs, lines, name, plural, short_label};

pub(crate) fn run(args: &CheckArgs) -> Result<ExitCode, Failure> {
    let options = CheckOptions {
        inputs: args.inputs.clone(),
        settings: Settings {
            speed: args.speed.clone(),
            ..args.settings.settings.clone()
        },
        config: args.config.clone(),
        max_cv: args.max_cv,
        jobs: jobs(args.jobs),
    };
    let report = arcbake::check_files(&options)?;
    if args.json {
        let mut out = std::io::stdout().lock();
        serde_json::to_writer_pretty(&mut out, &report).map_err(std::io::Error::from)?;
        writeln!(out)?;
    } else {
        print(args, &report)?;
    }
    Ok(if report.passed() {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}

/// The text of a check: the files, the summary, and a hint when constant speed failed.
fn print(args: &CheckArgs, report: &CheckReport) -> std::io::Result<()> {
    let mut out = std::io::stdout().lock();
    let mut err = std::io::stderr().lock();
    let mut failed_files = 0;
    for f in &report.files {
        if let Some(e) = &f.error {
            let line = format!("{}: {}", name(&f.input), e.after(Path::new(&f.input)));
            writeln!(err, "{}", lines("error: ", &line))?;
            continue;
        }
        let measured: Vec<_> = f
            .channels
            .iter()
            .filter(|c| c.verdict != Verdict::Ignored)
            .collect();
        let failing: Vec<_> = measured
            .iter()
            .filter(|c| c.verdict == Verdict::Fail)
            .collect();
        failed_files += usize::from(!failing.is_empty());
        for c in &failing {
            writeln!(
                out,
                "FAIL {}: {} / {}: speed cv {} > {} ({}, {} speed)",
                name(&f.input),
                short_label(c.animation_name.as_deref(), Some(c.animation)),
                short_label(c.node_name.as_deref(), c.node),
                fixed(c.cv, 4),
                report.max_cv,
                c.interpolation.as_gltf(),
                c.speed
            )?;
        }
        if failing.is_empty() && !args.quiet {
            let worst = measured.iter().map(|c| c.cv).fold(0.0, f64::max);
            writeln!(
                out,
                "ok   {}: {}, worst speed cv {}",
                name(&f.input),
                plural(measured.len(), "channel", "channels"),
                fixed(worst, 4)
            )?;
        }
    }
    let t = &report.totals;
    let unreadable = if t.errors > 0 {
        format!("; {} could not be read", plural(t.errors, "file", "files"))
    } else {
        String::new()
    };
    writeln!(
        out,
        "checked {}, {} against --max-cv {}: {} above it in {}{unreadable}",
        plural(t.files, "file", "files"),
        plural(t.checked, "channel", "channels"),
        report.max_cv,
        t.failed,
        plural(failed_files, "file", "files"),
    )?;
    let constant = report
        .files
        .iter()
        .flat_map(|f| &f.channels)
        .any(|c| c.speed == "constant" && c.verdict == Verdict::Fail);
    if constant && args.config.is_none() {
        writeln!(
            err,
            "hint: those were compared with constant speed; for files baked on another curve, \
             pass --speed CURVE or --config the arcbake.toml of the bake"
        )?;
    }
    Ok(())
}
