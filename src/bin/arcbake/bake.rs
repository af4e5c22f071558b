//! `arcbake bake`: a batch over the inputs, with a progress bar, signals that stop it cleanly,
//! the report, and a line per file and a summary on stderr.

use std::io::{IsTerminal, Write};
use std::path::Path;
use std::process::ExitCode;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::time::Duration;

use arcbake::{
    BatchOptions, BatchReport, ChannelReport, ErrorKind, FileOutcome, FileStatus, Output, Progress,
    Report, Status,
};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use serde::Serialize;

use crate::Failure;
use crate::cli::BakeArgs;
use crate::show::{fixed, jobs, lines, name, plural, short_label};

pub(crate) fn run(args: &BakeArgs) -> Result<ExitCode, Failure> {
    let output = match (&args.output, &args.out_dir) {
        (Some(file), _) => Output::File(file.clone()),
        (None, Some(dir)) => Output::Dir(dir.clone()),
        (None, None) => Output::InPlace,
    };
    let options = BatchOptions {
        inputs: args.inputs.clone(),
        output,
        settings: args.settings.settings.clone(),
        config: args.config.clone(),
        jobs: jobs(args.jobs),
        cache: args.cache.clone(),
        shard: args.shard,
        plot: args.plot.clone(),
        report: args.report.clone(),
        // Only the report and `-v` show speeds.
        speed_stats: args.verbose,
    };
    let bar = progress_bar(args.quiet);
    let on_progress = |p: Progress<'_>| {
        if let Some(bar) = &bar {
            match p {
                Progress::Start(n) => {
                    bar.set_length(n as u64);
                    bar.enable_steady_tick(Duration::from_millis(200));
                }
                Progress::Begin(file) => bar.set_message(file.display().to_string()),
                Progress::Done(..) => bar.inc(1),
            }
        }
    };
    let (cancel, signal) = (
        Arc::new(AtomicBool::new(false)),
        Arc::new(AtomicUsize::new(0)),
    );
    cancel_on_signals(&cancel, &signal).map_err(Failure::Signals)?;
    let result = arcbake::bake_files_cancellable(&options, &on_progress, &cancel);
    if let Some(bar) = &bar {
        bar.finish_and_clear();
    }
    let report = result?;
    if let Some(path) = &args.report {
        write_json(path, &report)?;
    }
    print_outcomes(args, &report)?;
    if let Some(code) = signal_exit_code(signal.load(Ordering::SeqCst)) {
        writeln!(
            std::io::stderr(),
            "interrupted: {} not baked",
            plural(report.totals.cancelled, "file", "files")
        )?;
        return Ok(code);
    }
    Ok(if report.totals.failed > 0 {
        ExitCode::from(1)
    } else {
        ExitCode::SUCCESS
    })
}

/// A progress bar on stderr when it is a terminal: files done, the file being baked, time left.
fn progress_bar(quiet: bool) -> Option<ProgressBar> {
    if quiet || !std::io::stderr().is_terminal() {
        return None;
    }
    let bar = ProgressBar::with_draw_target(Some(0), ProgressDrawTarget::stderr());
    bar.set_style(
        ProgressStyle::with_template(
            "{bar:30.cyan/blue} {pos}/{len} files, {eta} left  {wide_msg}",
        )
        .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    Some(bar)
}

/// SIGINT and SIGTERM set `cancel` (and `signal` to their number): the batch stops starting
/// files and putting outputs in place, removes its temporary files, and the report and cache
/// manifest are written for the files that finished. A second one ends the process at once
/// with the same code (a temporary file it leaves is removed by the next run in its folder).
fn cancel_on_signals(cancel: &Arc<AtomicBool>, signal: &Arc<AtomicUsize>) -> std::io::Result<()> {
    use signal_hook::consts::{SIGINT, SIGTERM};
    for sig in [SIGINT, SIGTERM] {
        // In this order: the second signal finds `cancel` set by the first.
        signal_hook::flag::register_conditional_shutdown(sig, 128 + sig, Arc::clone(cancel))?;
        signal_hook::flag::register_usize(sig, Arc::clone(signal), sig as usize)?;
        signal_hook::flag::register(sig, Arc::clone(cancel))?;
    }
    Ok(())
}

/// The exit code after signal `signal` (0: none): 128 + its number, as shells report it
/// (130 for SIGINT, 143 for SIGTERM).
fn signal_exit_code(signal: usize) -> Option<ExitCode> {
    (signal != 0).then(|| ExitCode::from(u8::try_from(128 + signal).unwrap_or(u8::MAX)))
}

/// Writes `value` as pretty JSON, replacing `path` atomically (its folder made when missing).
/// The text is streamed into the file: the report of a file of 50,000 channels is about 50 MB
/// of it.
fn write_json(path: &Path, value: &impl Serialize) -> Result<(), arcbake::Error> {
    // A missing folder is made, as an output's is (`--report reports/run.json`).
    if let Some(folder) = path.parent().filter(|p| !p.as_os_str().is_empty()) {
        std::fs::create_dir_all(folder)
            .map_err(|e| arcbake::Error::new(folder, ErrorKind::CreateFolder(e)))?;
    }
    arcbake::write_file_streamed(path, |w| {
        serde_json::to_writer_pretty(&mut *w, value)?;
        w.write_all(b"\n")
    })
    .map_err(|e| arcbake::Error::new(path, ErrorKind::Write(e)))
}

/// An `error:` line per failed file, the lines of the others (unless `-q`), then the summary.
fn print_outcomes(args: &BakeArgs, report: &BatchReport) -> std::io::Result<()> {
    let mut err = std::io::stderr().lock();
    let single = report.files.len() == 1;
    for f in &report.files {
        if let Some(e) = &f.error {
            let line = format!("{}: {}", name(&f.input), e.after(Path::new(&f.input)));
            writeln!(err, "{}", lines("error: ", &line))?;
            continue;
        }
        if !args.quiet {
            print_file(&mut err, f, args.verbose, single)?;
        }
    }
    if !args.quiet {
        print_summary(&mut err, report)?;
    }
    Ok(())
}

/// `5 files: 3 baked, 0 skipped (unchanged), 2 failed; 2 channels baked, 2 movers followed; …`,
/// with `N with nothing to bake` after `baked` and the channels skipped by reason after the
/// channels baked when there are any.
fn print_summary(err: &mut impl Write, report: &BatchReport) -> std::io::Result<()> {
    let t = &report.totals;
    let movers = if t.movers_followed > 0 {
        format!(
            ", {} followed",
            plural(t.movers_followed, "mover", "movers")
        )
    } else {
        String::new()
    };
    let counts = skipped_by_reason(
        report
            .files
            .iter()
            .filter_map(|f| f.report.as_ref())
            .flat_map(|r| &r.channels),
    );
    let skipped = if counts.is_empty() {
        String::new()
    } else {
        format!(", {}", skipped_text(&counts))
    };
    let unchanged = if t.unchanged > 0 {
        format!(", {} with nothing to bake", t.unchanged)
    } else {
        String::new()
    };
    writeln!(
        err,
        "{}: {} baked{unchanged}, {} skipped (unchanged), {} failed; {} baked{movers}{skipped}; \
         {:.2} s",
        plural(t.files, "file", "files"),
        t.baked - t.unchanged,
        t.skipped,
        t.failed,
        plural(t.channels_baked, "channel", "channels"),
        t.seconds
    )
}

/// The channels skipped for what their data is (`step`, `below-precision`, …), counted by
/// reason in the order they first appear; channels that are no motion path (rotation, scale,
/// weights) and those the filters leave out are no candidates and not counted.
fn skipped_by_reason<'a>(
    channels: impl IntoIterator<Item = &'a ChannelReport>,
) -> Vec<(&'static str, usize)> {
    let mut counts: Vec<(&'static str, usize)> = Vec::new();
    let reasons = channels
        .into_iter()
        .filter(|c| c.status == Status::Skipped)
        .filter_map(|c| c.reason)
        .filter(|r| r.is_of_a_candidate());
    for reason in reasons {
        match counts.iter_mut().find(|(code, _)| *code == reason.code()) {
            Some((_, n)) => *n += 1,
            None => counts.push((reason.code(), 1)),
        }
    }
    counts
}

/// `2 skipped: 1 step, 1 below-precision`, or `0 skipped`.
fn skipped_text(counts: &[(&str, usize)]) -> String {
    let total: usize = counts.iter().map(|c| c.1).sum();
    if total == 0 {
        return "0 skipped".into();
    }
    let each: Vec<String> = counts
        .iter()
        .map(|(code, n)| format!("{n} {code}"))
        .collect();
    format!("{total} skipped: {}", each.join(", "))
}

/// The lines of one file that did not fail: its warnings always, its channels and movers with
/// `-v`, and what was written when it is the only file or with `-v`.
fn print_file(
    err: &mut impl Write,
    file: &FileOutcome,
    verbose: bool,
    single: bool,
) -> std::io::Result<()> {
    // Warnings always name the file; other lines do when there are several files.
    let named = format!("{}: ", name(&file.input));
    let prefix = if single { "" } else { named.as_str() };
    if file.status == FileStatus::Skipped {
        if verbose || single {
            writeln!(
                err,
                "{prefix}unchanged since the last bake, skipped → {}",
                file.output
            )?;
        }
        return Ok(());
    }
    let Some(report) = &file.report else {
        return Ok(());
    };
    for note in &report.notes {
        writeln!(err, "{}", lines("warning: ", &format!("{named}{note}")))?;
    }
    if verbose {
        if !single {
            writeln!(err, "{}:", name(&file.input))?;
        }
        print_channels(err, report)?;
    }
    print_movers(err, report, &named, verbose)?;
    if verbose || single {
        print_written(err, file, report, prefix)?;
    }
    Ok(())
}

/// A line per channel: baked (keys, length, speed before and after, error) or skipped (why);
/// channels that are no candidates (rotation, scale, weights, filtered out) are not listed.
fn print_channels(err: &mut impl Write, report: &Report) -> std::io::Result<()> {
    let candidate = |c: &&ChannelReport| c.reason.is_none_or(|r| r.is_of_a_candidate());
    for c in report.channels.iter().filter(candidate) {
        let anim = short_label(c.animation_name.as_deref(), Some(c.animation));
        let node = short_label(c.node_name.as_deref(), c.node);
        match c.status {
            Status::Baked => writeln!(
                err,
                "  baked    {anim} / {node}: {} → {}, {} → {} keys, length {}, speed cv {} → {}, \
                 arc-length error {:.1e}{}",
                c.interpolation_in,
                c.interpolation_out.unwrap_or("?"),
                c.keys_in.unwrap_or(0),
                c.keys_out.unwrap_or(0),
                fixed(c.path_length.unwrap_or(0.0), 6),
                fixed(c.speed_cv_before.unwrap_or(0.0), 4),
                fixed(c.speed_cv_after.unwrap_or(0.0), 4),
                c.arclen_error.unwrap_or(0.0),
                c.max_error
                    .map_or_else(String::new, |e| format!(", max error {e:.1e}")),
            )
            .and_then(|()| match &c.orientation {
                Some(o) => writeln!(err, "    {}", o.summary()),
                None => Ok(()),
            })?,
            Status::Skipped => writeln!(
                err,
                "  skipped  {anim} / {node} ({}): {}",
                c.target,
                c.message.as_deref().unwrap_or("")
            )?,
            Status::Retimed => writeln!(
                err,
                "  retimed  {anim} / {node} ({}) with {}: {} → {} keys, max deviation {:.1e} {}",
                c.target,
                c.retimed_by
                    .as_ref()
                    .map_or_else(String::new, |d| short_label(d.node_name.as_deref(), d.node)),
                c.keys_in.unwrap_or(0),
                c.keys_out.unwrap_or(0),
                c.max_deviation.unwrap_or(0.0),
                c.deviation_unit.unwrap_or(""),
            )?,
        }
    }
    Ok(())
}

/// A line per mover: followed (with `-v`), or a warning saying why it cannot follow its path.
fn print_movers(
    err: &mut impl Write,
    report: &Report,
    named: &str,
    verbose: bool,
) -> std::io::Result<()> {
    for f in &report.follow {
        let mover = short_label(f.binding.mover_name.as_deref(), Some(f.binding.mover));
        let path = short_label(f.binding.path_name.as_deref(), Some(f.binding.path));
        match f.status {
            Status::Baked if verbose => writeln!(
                err,
                "  followed {mover} along {path} ({}): {} keys, {}–{} s, length {}, into '{}'",
                f.kind,
                f.keys_out.unwrap_or(0),
                fixed(f.t0_out.unwrap_or(0.0).into(), 3),
                fixed(f.t1_out.unwrap_or(0.0).into(), 3),
                fixed(f.path_length.unwrap_or(0.0), 6),
                f.binding.animation,
            )
            .and_then(|()| match &f.orientation {
                Some(o) => writeln!(err, "    {}", o.summary()),
                None => Ok(()),
            })?,
            Status::Skipped => writeln!(
                err,
                "{}",
                lines(
                    "warning: ",
                    &format!(
                        "{named}{mover} cannot follow {path}: {}",
                        f.message.as_deref().unwrap_or("skipped")
                    )
                )
            )?,
            Status::Baked | Status::Retimed => {}
        }
    }
    Ok(())
}

/// `baked 2 translation channels (1 skipped: 1 step) → out.glb`, or `unchanged (…) → out.glb`
/// when nothing was baked, and the pictures written.
fn print_written(
    err: &mut impl Write,
    file: &FileOutcome,
    report: &Report,
    prefix: &str,
) -> std::io::Result<()> {
    let skipped = skipped_text(&skipped_by_reason(&report.channels));
    if !report.changed() {
        return writeln!(
            err,
            "{prefix}unchanged: no translation channel to bake ({skipped}) → {}",
            file.output
        );
    }
    let followed = report
        .follow
        .iter()
        .filter(|f| f.status == Status::Baked)
        .count();
    let along = if report.follow.is_empty() {
        String::new()
    } else {
        format!(
            ", {} along spline paths",
            plural(followed, "mover", "movers")
        )
    };
    writeln!(
        err,
        "{prefix}baked {} ({skipped}){along} → {}",
        plural(
            report.totals.baked,
            "translation channel",
            "translation channels"
        ),
        file.output
    )?;
    for p in &file.plots {
        writeln!(err, "{prefix}picture → {p}")?;
    }
    Ok(())
}
