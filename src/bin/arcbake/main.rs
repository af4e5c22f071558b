//! The `arcbake` command: parses arguments, calls the library, reports.
//!
//! Exit codes: 0 success, 1 error, 2 usage error (clap's, and the library's errors of the
//! arguments or of a settings file: [`ErrorKind::Usage`], [`ErrorKind::Config`],
//! [`ErrorKind::Setting`] of the run); `bake` stopped by a signal exits 128 + its number.

mod alloc;
mod bake;
mod check;
mod cli;
mod compare;
mod flags;
mod inspect;
mod plot;
mod show;

use std::io::Write;
use std::process::ExitCode;

use arcbake::ErrorKind;
use clap::{CommandFactory, Parser};

use cli::{Cli, Command};
use show::{lines, name};

fn main() -> ExitCode {
    alloc::tune();
    let cli = Cli::parse();
    match run(cli) {
        Ok(code) => code,
        // A closed pipe (e.g. `arcbake inspect x | head`) is not an error.
        Err(Failure::Print(e)) if e.kind() == std::io::ErrorKind::BrokenPipe => ExitCode::SUCCESS,
        Err(failure) => {
            let _ = writeln!(
                std::io::stderr(),
                "{}",
                lines("error: ", &failure.message())
            );
            ExitCode::from(failure.code())
        }
    }
}

fn run(cli: Cli) -> Result<ExitCode, Failure> {
    match cli.command {
        Command::Bake(args) => bake::run(&args),
        Command::Check(args) => check::run(&args),
        Command::Plot(args) => plot::run(&args),
        Command::Compare(args) => compare::run(&args),
        Command::Inspect(args) => inspect::run(&args),
        Command::Completions(args) => {
            // Made in memory first: the generator panics on a closed pipe.
            let mut script = Vec::new();
            clap_complete::generate(args.shell, &mut Cli::command(), "arcbake", &mut script);
            let mut out = std::io::stdout().lock();
            out.write_all(&script)?;
            out.flush()?;
            Ok(ExitCode::SUCCESS)
        }
    }
}

/// Why a command failed.
#[derive(Debug)]
enum Failure {
    /// What the library refused, about a file or about the run.
    Arcbake(arcbake::Error),
    /// Printing to stdout or stderr failed.
    Print(std::io::Error),
    /// The signal handlers could not be installed.
    Signals(std::io::Error),
}

impl Failure {
    /// The exit code: 2 when what was asked is wrong (the arguments, a settings file or a
    /// speed table they name), else 1.
    fn code(&self) -> u8 {
        match self {
            Failure::Arcbake(e) if is_usage(e) => 2,
            _ => 1,
        }
    }

    /// The `error:` line's text: `FILE: problem` from the error's parts (the file's name
    /// escaped), `problem` alone for an error of the run.
    fn message(&self) -> String {
        match self {
            Failure::Arcbake(e) if e.is_of_run() => e.kind().to_string(),
            Failure::Arcbake(e) => format!("{}: {}", name(e.path()), e.kind()),
            Failure::Print(e) => format!("cannot print: {e}"),
            Failure::Signals(e) => format!("cannot install the signal handlers: {e}"),
        }
    }
}

/// Whether `e` is about what was asked rather than about the data: the arguments, a config file,
/// or a setting of the run (a speed table given on the command line).
pub(crate) fn is_usage(e: &arcbake::Error) -> bool {
    match e.kind() {
        ErrorKind::Usage(_) | ErrorKind::Config(_) => true,
        ErrorKind::Setting { .. } => e.is_of_run(),
        _ => false,
    }
}

impl From<arcbake::Error> for Failure {
    fn from(e: arcbake::Error) -> Self {
        Failure::Arcbake(e)
    }
}

impl From<std::io::Error> for Failure {
    fn from(e: std::io::Error) -> Self {
        Failure::Print(e)
    }
}
