//! The threads of a run.

use crate::error::{Error, ErrorKind};

/// A thread pool for `jobs` at once over `files` files: no more threads than there are files or
/// cores, whichever is more (one file's channels are baked in parallel too), and at least one.
///
/// # Errors
///
/// [`ErrorKind::Threads`], an error of the run, when the system cannot start them.
pub(crate) fn pool(jobs: usize, files: usize) -> Result<rayon::ThreadPool, Error> {
    let cores = std::thread::available_parallelism().map_or(1, usize::from);
    rayon::ThreadPoolBuilder::new()
        .num_threads(jobs.clamp(1, files.max(cores).max(1)))
        .build()
        .map_err(|e| {
            Error::of_run(ErrorKind::Threads {
                jobs,
                problem: e.to_string(),
            })
        })
}
