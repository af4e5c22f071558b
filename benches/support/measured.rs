//! One run of a program, measured by the bench itself: wall time from a monotonic clock around
//! the child's spawn and reaping, processor time from the kernel's accounting of the child
//! (`wait4`, in microseconds), and peak resident memory from `/usr/bin/time`, which runs it.
//!
//! `/usr/bin/time` reports times in hundredths of a second, too coarse for runs of a tenth of a
//! second. The peak cannot come from `wait4` of a child of the bench: the child is spawned
//! sharing the bench's memory until it starts the program, and the kernel counts the bench's
//! own peak (a large generated file) as the child's. `/usr/bin/time` is a small process, so
//! the peak it reports is the program's.

use std::path::Path;
use std::process::{Command, Stdio};
use std::time::Instant;

/// Wall seconds, processor seconds (user + system, all threads) and peak resident MB of one run.
#[derive(Clone, Copy)]
pub(crate) struct Run {
    pub(crate) secs: f64,
    pub(crate) cpu: f64,
    pub(crate) peak_mb: f64,
}

/// Runs `program ARGS` (its output discarded) under `/usr/bin/time` and measures it; it must
/// succeed. `/usr/bin/time` must be installed (`apt-get install time`).
#[expect(
    clippy::zombie_processes,
    reason = "the child is reaped by wait4, which also gives its usage"
)]
pub(crate) fn measured(program: &Path, args: &[&str]) -> Run {
    let report = tempfile::NamedTempFile::new().expect("a temporary file");
    let start = Instant::now();
    let child = Command::new("/usr/bin/time")
        .args(["-f", "%M", "-o"])
        .arg(report.path())
        .arg(program)
        .args(args)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .expect("/usr/bin/time runs (apt-get install time)");
    let pid = libc::pid_t::try_from(child.id()).expect("a process id");
    let mut status = 0;
    // SAFETY: `rusage` is plain integers, for which all zeros is a value.
    let mut usage: libc::rusage = unsafe { std::mem::zeroed() };
    // SAFETY: `pid` is our child and not yet reaped (the `Child` is never waited on, so std
    // does not reap it); the call writes only into `status` and `usage`. The usage of a
    // reaped process includes that of the children it reaped: the program's.
    let reaped = unsafe { libc::wait4(pid, &mut status, 0, &mut usage) };
    let secs = start.elapsed().as_secs_f64();
    assert_eq!(reaped, pid, "wait4 reaps {}", program.display());
    assert!(
        libc::WIFEXITED(status) && libc::WEXITSTATUS(status) == 0,
        "{} {} failed (status {status})",
        program.display(),
        args.join(" ")
    );
    let seconds = |t: libc::timeval| t.tv_sec as f64 + t.tv_usec as f64 * 1e-6;
    let text = std::fs::read_to_string(report.path()).unwrap_or_default();
    let kb: f64 = text
        .lines()
        .last()
        .and_then(|l| l.trim().parse().ok())
        .unwrap_or(f64::NAN);
    Run {
        secs,
        // `/usr/bin/time`'s own share, reaped with its child, is a millisecond or less.
        cpu: seconds(usage.ru_utime) + seconds(usage.ru_stime),
        peak_mb: kb / 1024.0,
    }
}
