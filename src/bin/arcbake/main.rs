//! The `arcbake` command: parses arguments, calls the library, reports.
//!
//! Exit codes: 0 success, 1 error, 2 usage error (clap's).

mod cli;

use std::io::{IsTerminal, Write};
use std::path::Path;
use std::process::ExitCode;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::time::Duration;

use anyhow::Context;
use arcbake::{
    Access, BatchOptions, BatchReport, CheckOptions, FileOutcome, FileStatus, Output, Progress,
    Settings, Status, Verdict,
};
use clap::Parser;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use serde::Serialize;

use cli::{BakeArgs, CheckArgs, Cli, Command, InspectArgs, PlotArgs};

fn main() -> ExitCode {
    let cli = Cli::parse();
    match run(cli) {
        Ok(code) => code,
        Err(err) => {
            // A closed pipe (e.g. `arcbake inspect x | head`) is not an error.
            if err
                .downcast_ref::<std::io::Error>()
                .is_some_and(|e| e.kind() == std::io::ErrorKind::BrokenPipe)
            {
                return ExitCode::SUCCESS;
            }
            // The library's errors say everything in their own text (the file, then what is
            // wrong): their sources are not repeated.
            let text = match err.downcast_ref::<arcbake::Error>() {
                Some(e) => e.to_string(),
                None => format!("{err:#}"),
            };
            eprintln!("{}", lines("error: ", &text));
            ExitCode::from(1)
        }
    }
}

fn run(cli: Cli) -> anyhow::Result<ExitCode> {
    match cli.command {
        Command::Bake(args) => bake(&args),
        Command::Check(args) => check(&args),
        Command::Plot(args) => plot(&args),
        Command::Inspect(args) => inspect(&args),
    }
}

/// `text` after `prefix`, with every further line of it indented, so that no line of a message
/// can pass for a line of its own (`error: …`).
fn lines(prefix: &str, text: &str) -> String {
    let mut out = String::from(prefix);
    for (i, line) in text.lines().enumerate() {
        if i > 0 {
            out.push_str("\n  ");
        }
        out.push_str(line);
    }
    out
}

/// A file name as every line shows it: control characters escaped.
fn name(file: impl AsRef<Path>) -> String {
    arcbake::escape_path(file.as_ref())
}

/// `x` with `decimals` decimals, or in short exponent form when that would be long (a length of
/// 1e39 is `1.000e39`, not forty digits).
fn fixed(x: f64, decimals: usize) -> String {
    if x.is_finite() && x.abs() < 1e9 {
        format!("{x:.decimals$}")
    } else if x.is_finite() {
        format!("{x:.3e}")
    } else {
        format!("{x}")
    }
}

fn jobs(flag: Option<u16>) -> usize {
    flag.map_or_else(
        || std::thread::available_parallelism().map_or(1, usize::from),
        usize::from,
    )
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

fn bake(args: &BakeArgs) -> anyhow::Result<ExitCode> {
    let output = match (&args.output, &args.out_dir) {
        (Some(file), _) => Output::File(file.clone()),
        (None, Some(dir)) => Output::Dir(dir.clone()),
        (None, None) => Output::InPlace,
    };
    let mut settings = args.motion.settings();
    if args.embed {
        settings.embed = Some(true);
    }
    settings.allow_outside = args.access.setting();
    let options = BatchOptions {
        inputs: args.inputs.clone(),
        output,
        settings,
        config: args.config.clone(),
        jobs: jobs(args.jobs),
        cache: args.cache.clone(),
        shard: args.shard,
        plot: args.plot.clone(),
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
    cancel_on_signals(&cancel, &signal).context("cannot install the signal handlers")?;
    let result = arcbake::bake_files_cancellable(&options, &on_progress, &cancel);
    if let Some(bar) = &bar {
        bar.finish_and_clear();
    }
    let report = result?;
    if let Some(path) = &args.report {
        write_json(path, &report)
            .with_context(|| format!("cannot write report '{}'", path.display()))?;
    }
    print_outcomes(args, &report)?;
    if let Some(code) = signal_exit_code(signal.load(Ordering::SeqCst)) {
        eprintln!(
            "interrupted: {} not baked",
            plural(report.totals.cancelled, "file", "files")
        );
        return Ok(code);
    }
    Ok(if report.totals.failed > 0 {
        ExitCode::from(1)
    } else {
        ExitCode::SUCCESS
    })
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

/// Writes `value` as pretty JSON, replacing `path` atomically.
fn write_json(path: &Path, value: &impl Serialize) -> anyhow::Result<()> {
    let mut text = serde_json::to_string_pretty(value)?;
    text.push('\n');
    arcbake::write_file(path, text.as_bytes())?;
    Ok(())
}

fn plural(n: usize, one: &str, many: &str) -> String {
    format!("{n} {}", if n == 1 { one } else { many })
}

fn print_outcomes(args: &BakeArgs, report: &BatchReport) -> anyhow::Result<()> {
    let mut err = std::io::stderr().lock();
    let single = report.files.len() == 1;
    for f in &report.files {
        if let Some(e) = &f.error {
            let line = format!("{}: {}", name(&f.input), e.after(Path::new(&f.input)));
            writeln!(err, "{}", lines("error: ", &line))?;
            continue;
        }
        if args.quiet {
            continue;
        }
        print_file(&mut err, f, args.verbose, single)?;
    }
    if args.quiet {
        return Ok(());
    }
    let t = &report.totals;
    let movers = if t.movers_followed > 0 {
        format!(
            ", {} followed",
            plural(t.movers_followed, "mover", "movers")
        )
    } else {
        String::new()
    };
    writeln!(
        err,
        "{}: {} baked, {} skipped (unchanged), {} failed; {} baked{movers}; {:.2} s",
        plural(t.files, "file", "files"),
        t.baked,
        t.skipped,
        t.failed,
        plural(t.channels_baked, "channel", "channels"),
        t.seconds
    )?;
    Ok(())
}

fn print_file(
    err: &mut impl Write,
    file: &FileOutcome,
    verbose: bool,
    single: bool,
) -> anyhow::Result<()> {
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
        for c in &report.channels {
            let anim = short_label(c.animation_name.as_deref(), Some(c.animation));
            let node = short_label(c.node_name.as_deref(), c.node);
            match c.status {
                Status::Baked => writeln!(
                    err,
                    "  baked    {anim} / {node}: {} → {}, {} → {} keys, length {}, speed cv {} → {}, arc-length error {:.1e}",
                    c.interpolation_in,
                    c.interpolation_out.as_deref().unwrap_or("?"),
                    c.keys_in.unwrap_or(0),
                    c.keys_out.unwrap_or(0),
                    fixed(c.path_length.unwrap_or(0.0), 6),
                    fixed(c.speed_cv_before.unwrap_or(0.0), 4),
                    fixed(c.speed_cv_after.unwrap_or(0.0), 4),
                    c.arclen_error.unwrap_or(0.0),
                )?,
                Status::Skipped => writeln!(
                    err,
                    "  skipped  {anim} / {node} ({}): {}",
                    c.target,
                    c.message.as_deref().unwrap_or("")
                )?,
            }
        }
    }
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
                f.binding.animation
            )?,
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
            Status::Baked => {}
        }
    }
    if verbose || single {
        let skipped = report
            .channels
            .iter()
            .filter(|c| c.target == "translation" && c.status == Status::Skipped)
            .count();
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
            "{prefix}baked {} ({skipped} skipped){along} → {}",
            plural(
                report.totals.baked,
                "translation channel",
                "translation channels"
            ),
            file.output
        )?;
    }
    for p in &file.plots {
        if verbose || single {
            writeln!(err, "{prefix}picture → {p}")?;
        }
    }
    Ok(())
}

fn check(args: &CheckArgs) -> anyhow::Result<ExitCode> {
    let options = CheckOptions {
        inputs: args.inputs.clone(),
        settings: Settings {
            speed: args.speed.clone(),
            allow_outside: args.access.setting(),
            ..Settings::default()
        },
        config: args.config.clone(),
        max_cv: args.max_cv,
        jobs: jobs(args.jobs),
    };
    let report = arcbake::check_files(&options)?;
    let mut out = std::io::stdout().lock();
    if args.json {
        serde_json::to_writer_pretty(&mut out, &report)?;
        writeln!(out)?;
    } else {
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
    }
    Ok(if report.passed() {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    })
}

fn plot(args: &PlotArgs) -> anyhow::Result<ExitCode> {
    let allowed = &args.access.allow_outside;
    let found = arcbake::discover_with(
        std::slice::from_ref(&args.input),
        args.config.as_deref(),
        &[],
        allowed,
    )?;
    let cli = Settings {
        allow_outside: args.access.setting(),
        ..args.motion.settings()
    };
    let settings = found
        .first()
        .map_or_else(|| cli.clone(), |f| f.settings(&cli));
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
            let reach = Access::for_file(path).allow(allowed).allow([access.root()]);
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

#[derive(Serialize)]
struct InspectJson<'a> {
    input: String,
    #[serde(flatten)]
    inspection: &'a arcbake::Inspection,
}

/// Prints what loading `path` noticed, as `warning:` lines.
fn warn_notes(path: &Path, asset: &arcbake::Asset) -> anyhow::Result<()> {
    let mut err = std::io::stderr().lock();
    for note in asset.notes() {
        writeln!(err, "warning: {}: {note}", path.display())?;
    }
    Ok(())
}

fn inspect(args: &InspectArgs) -> anyhow::Result<ExitCode> {
    let access = Access::for_file(&args.input).allow(&args.access.allow_outside);
    let asset = arcbake::load_with(&args.input, &access)?;
    warn_notes(&args.input, &asset)?;
    let inspection = arcbake::inspect(&asset)?;
    let mut out = std::io::stdout().lock();
    if args.json {
        let doc = InspectJson {
            input: args.input.display().to_string(),
            inspection: &inspection,
        };
        serde_json::to_writer_pretty(&mut out, &doc)?;
        writeln!(out)?;
        return Ok(ExitCode::SUCCESS);
    }
    let paths = &inspection.paths;
    if paths.is_empty() {
        writeln!(out, "{}: no translation channels", name(&args.input))?;
    } else {
        print_table(&mut out, paths)?;
    }
    if !inspection.splines.is_empty() {
        writeln!(out, "\nspline paths:")?;
        for s in &inspection.splines {
            writeln!(
                out,
                "  {}: {} from {}, {} points, {}, length {}",
                label(s.node_name.as_deref(), Some(s.node)),
                s.kind,
                s.source,
                s.points,
                if s.closed { "closed" } else { "open" },
                fixed(s.length, 4)
            )?;
        }
    }
    if !inspection.bindings.is_empty() {
        writeln!(out, "\nbindings:")?;
        for b in &inspection.bindings {
            let time = match (b.duration, b.velocity) {
                (Some(d), _) => format!("{} s", arcbake::short_number(d)),
                (None, Some(v)) => format!("{} units/s", arcbake::short_number(v)),
                (None, None) => format!("{} s (default)", arcbake::DEFAULT_FOLLOW_DURATION),
            };
            writeln!(
                out,
                "  {} follows {}: {time} from {} s, {}, into '{}'",
                label(b.mover_name.as_deref(), Some(b.mover)),
                label(b.path_name.as_deref(), Some(b.path)),
                arcbake::short_number(b.start),
                b.speed,
                b.animation
            )?;
        }
    }
    Ok(ExitCode::SUCCESS)
}

fn print_table(out: &mut impl Write, paths: &[arcbake::PathInfo]) -> anyhow::Result<()> {
    let rows: Vec<[String; 11]> = paths
        .iter()
        .map(|p| {
            [
                label(p.animation_name.as_deref(), Some(p.animation)),
                label(p.node_name.as_deref(), p.node),
                p.interpolation.clone(),
                p.keys.to_string(),
                fixed(p.t0.into(), 3),
                fixed(p.t1.into(), 3),
                fixed(p.length, 4),
                fixed(p.speed.min, 4),
                fixed(p.speed.mean, 4),
                fixed(p.speed.max, 4),
                fixed(p.speed.cv, 4),
            ]
        })
        .collect();
    let header = [
        "animation",
        "node",
        "interp",
        "keys",
        "t0",
        "t1",
        "length",
        "speed min",
        "mean",
        "max",
        "cv",
    ];
    let mut widths: Vec<usize> = header.iter().map(|h| h.chars().count()).collect();
    for r in &rows {
        for (w, c) in widths.iter_mut().zip(r) {
            *w = (*w).max(c.chars().count());
        }
    }
    let line = |cells: Vec<&str>| -> String {
        cells
            .iter()
            .zip(&widths)
            .enumerate()
            .map(|(i, (c, w))| {
                if i < 3 {
                    format!("{c:<w$}")
                } else {
                    format!("{c:>w$}")
                }
            })
            .collect::<Vec<_>>()
            .join("  ")
    };
    writeln!(out, "{}", line(header.to_vec()).trim_end())?;
    for r in &rows {
        writeln!(
            out,
            "{}",
            line(r.iter().map(String::as_str).collect()).trim_end()
        )?;
    }
    Ok(())
}

/// An object's name, else `#index`, else `-` (for lines about channels and bindings).
fn short_label(name: Option<&str>, index: Option<usize>) -> String {
    match (name, index) {
        (Some(n), _) => n.to_string(),
        (None, Some(i)) => format!("#{i}"),
        (None, None) => "-".into(),
    }
}

/// An object's name and index, `name (index)` (for the `inspect` table).
fn label(name: Option<&str>, index: Option<usize>) -> String {
    match (name, index) {
        (Some(n), Some(i)) => format!("{n} ({i})"),
        (None, Some(i)) => format!("#{i}"),
        (Some(n), None) => n.to_string(),
        (None, None) => "-".into(),
    }
}
