//! The crate's error type: every error names the file it is about, then what is wrong and where.

use std::fmt;
use std::path::{Path, PathBuf};

use crate::math::speed::TableError;
use crate::math::track::TrackError;

/// An error: the file it is about (when it is about one), then what is wrong and where.
///
/// Most errors name a file: the input, or a file it leads to (its output, a sidecar, a config,
/// a speed table). A few are about the run itself and name none (no input file was found, the
/// arguments ask for something impossible): [`Error::of_run`].
#[derive(Debug)]
pub struct Error {
    path: Option<PathBuf>,
    kind: ErrorKind,
}

/// `Result` with the crate's [`Error`].
pub type Result<T, E = Error> = std::result::Result<T, E>;

impl Error {
    /// An error about `path`.
    pub fn new(path: impl Into<PathBuf>, kind: ErrorKind) -> Self {
        Error {
            path: Some(path.into()),
            kind,
        }
    }

    /// An error of the run itself, about no one file.
    pub fn of_run(kind: ErrorKind) -> Self {
        Error { path: None, kind }
    }

    /// The file the error is about; empty for an error of the run ([`Error::is_of_run`]).
    pub fn path(&self) -> &Path {
        self.path.as_deref().unwrap_or(Path::new(""))
    }

    /// Whether the error is about the run itself, not about one file.
    pub fn is_of_run(&self) -> bool {
        self.path.is_none()
    }

    /// What is wrong.
    pub fn kind(&self) -> &ErrorKind {
        &self.kind
    }

    /// What is wrong, by value.
    pub fn into_kind(self) -> ErrorKind {
        self.kind
    }

    /// The message after the name of `input`, for a line that starts with it: what is wrong
    /// alone when the error is about `input` (or no file), else `OTHER_FILE: what is wrong`.
    pub fn after(&self, input: &Path) -> String {
        match &self.path {
            Some(p) if p != input => format!("{}: {}", crate::text::escape_path(p), self.kind),
            _ => self.kind.to_string(),
        }
    }
}

impl fmt::Display for Error {
    /// `FILE: problem`, the file name with its control characters escaped
    /// ([`escape_path`](crate::escape_path)); `problem` alone for an error of the run.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match &self.path {
            Some(p) => write!(f, "{}: {}", crate::text::escape_path(p), self.kind),
            None => write!(f, "{}", self.kind),
        }
    }
}

impl serde::Serialize for Error {
    /// `FILE: problem` in reports, the name as it is (JSON escapes what needs it).
    fn serialize<S: serde::Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        match &self.path {
            Some(p) => s.collect_str(&format_args!("{}: {}", p.display(), self.kind)),
            None => s.collect_str(&self.kind),
        }
    }
}

impl std::error::Error for Error {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match &self.kind {
            ErrorKind::Read(e) | ErrorKind::Write(e) | ErrorKind::CreateFolder(e) => Some(e),
            _ => None,
        }
    }
}

/// What the system said, once: `No such file or directory`, without the `(os error 2)` that
/// repeats it as a number.
fn os_text(e: &std::io::Error) -> String {
    let text = e.to_string();
    match (e.raw_os_error(), text.rfind(" (os error ")) {
        (Some(_), Some(at)) if text.ends_with(')') => text[..at].to_string(),
        _ => text,
    }
}

/// What is wrong.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ErrorKind {
    /// The file cannot be read.
    #[error("cannot read: {}", os_text(.0))]
    Read(#[source] std::io::Error),
    /// An input given by name does not exist.
    #[error("cannot read: no such file or folder")]
    NotFound,
    /// The output cannot be written.
    #[error("cannot write: {}", os_text(.0))]
    Write(#[source] std::io::Error),
    /// A folder for the outputs cannot be created.
    #[error("cannot create folder: {}", os_text(.0))]
    CreateFolder(#[source] std::io::Error),
    /// The file is empty.
    #[error("the file is empty")]
    Empty,
    /// The GLB container is malformed.
    #[error("{0}")]
    Glb(String),
    /// The JSON does not parse.
    #[error("invalid JSON: {0}")]
    Json(String),
    /// The JSON is not a glTF 2.0 document.
    #[error("not a glTF 2.0 document: {0}")]
    NotGltf(String),
    /// A buffer is missing, unreadable or too short.
    #[error("buffer {index}: {problem}")]
    Buffer {
        /// Buffer index.
        index: usize,
        /// What is wrong.
        problem: String,
    },
    /// An image URI is refused (outside the folders allowed, or not a regular file).
    #[error("image {index}: {problem}")]
    Image {
        /// Image index.
        index: usize,
        /// What is wrong.
        problem: String,
    },
    /// A buffer view is malformed.
    #[error("bufferView {index}: {problem}")]
    BufferView {
        /// Buffer view index.
        index: usize,
        /// What is wrong.
        problem: String,
    },
    /// An accessor is malformed or does not fit its data.
    #[error("accessor {index}: {problem}")]
    Accessor {
        /// Accessor index.
        index: usize,
        /// What is wrong.
        problem: String,
    },
    /// An animation, its channels or samplers are malformed.
    #[error("{place}: {problem}")]
    Animation {
        /// Where, e.g. `animation 0 ("Walk") channel 2`.
        place: String,
        /// What is wrong.
        problem: String,
    },
    /// A sampler's keys are not a valid track.
    #[error("{place}: {source}")]
    Track {
        /// Where, e.g. `animation 0 sampler 1 (input accessor 4, output accessor 5)`.
        place: String,
        /// What is wrong.
        source: TrackError,
    },
    /// A spline node or a binding is malformed.
    #[error("{place}: {problem}")]
    Spline {
        /// Where, e.g. `node 3 ("Rail")`.
        place: String,
        /// What is wrong.
        problem: String,
    },
    /// The file needs something this tool cannot do.
    #[error("unsupported: {0}")]
    Unsupported(String),
    /// A speed table file is invalid.
    #[error("speed table: {0}")]
    SpeedTable(#[source] TableError),
    /// The output cannot be produced as asked.
    #[error("{0}")]
    Output(String),
    /// A `--animation` or `--node` filter matches nothing, or a `--follow` names no single node.
    #[error("{0}")]
    Filter(String),
    /// A setting is out of range or does not parse, or its speed table cannot be read (the
    /// error names the file whose settings they are).
    #[error("{problem}")]
    Setting {
        /// The setting, as the command line and `arcbake.toml` name it (`fps`, `max-output`).
        name: String,
        /// What is wrong.
        problem: String,
    },
    /// A config file (`arcbake.toml`) is invalid: its syntax, a key, a rule's glob, a folder
    /// or speed table it names.
    #[error("{0}")]
    Config(String),
    /// The run's arguments ask for what cannot be done (an output named for several inputs,
    /// two inputs written to one file, an output folder inside an input folder).
    #[error("{0}")]
    Usage(String),
    /// A file the run would write is one it reads: an input, or a buffer or image of one.
    #[error("{0}")]
    Overwrite(String),
    /// The inputs hold no glTF file.
    #[error("no .gltf or .glb files in the inputs")]
    NoInputs,
    /// The threads of the run cannot be started.
    #[error("cannot start {jobs} threads: {problem}")]
    Threads {
        /// How many were asked for.
        jobs: usize,
        /// What the system said.
        problem: String,
    },
    /// The bake could write more new animation data than the limit (`--max-output`) allows.
    #[error(
        "the bake could need up to {} for its new animation data, more than the limit of {} \
         (--max-output); the largest part is {largest}",
        crate::size::human(*bytes),
        crate::size::human(*limit)
    )]
    OutputLimit {
        /// The bound of what the bake could write, bytes.
        bytes: u64,
        /// The limit, bytes.
        limit: u64,
        /// The channel or binding that could write the most, with its bound in keys (or the
        /// largest chord table of the `uniform` method).
        largest: String,
    },
}
