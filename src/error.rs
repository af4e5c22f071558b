//! The crate's error type: every error names the file it is about, then what is wrong and where.

use std::fmt;
use std::path::{Path, PathBuf};

use crate::math::speed::TableError;
use crate::math::track::TrackError;

/// An error about a file: reading it, understanding it, or writing the result.
#[derive(Debug)]
pub struct Error {
    path: PathBuf,
    kind: ErrorKind,
}

/// `Result` with the crate's [`Error`].
pub type Result<T, E = Error> = std::result::Result<T, E>;

impl Error {
    /// An error about `path`.
    pub fn new(path: impl Into<PathBuf>, kind: ErrorKind) -> Self {
        Error {
            path: path.into(),
            kind,
        }
    }

    /// The file the error is about.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// What is wrong.
    pub fn kind(&self) -> &ErrorKind {
        &self.kind
    }

    /// What is wrong, by value.
    pub fn into_kind(self) -> ErrorKind {
        self.kind
    }
}

impl fmt::Display for Error {
    /// `FILE: problem`, the file name with its control characters escaped
    /// ([`escape_path`](crate::escape_path)).
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", crate::text::escape_path(&self.path), self.kind)
    }
}

/// Why one file of a batch failed: the file the message is about (the input itself, or its
/// output, a sidecar, a config) and the message, kept apart so that a line about the input can
/// always start with the input's name.
///
/// It is written (and serialized in reports) as `FILE: message`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct FileError {
    /// The file the message is about.
    pub file: PathBuf,
    /// What is wrong (without the file's name).
    pub message: String,
}

impl FileError {
    /// A message about `file`.
    pub fn new(file: impl Into<PathBuf>, message: impl Into<String>) -> Self {
        FileError {
            file: file.into(),
            message: message.into(),
        }
    }

    /// The message after the name of `input`, for a line that starts with it: the message
    /// alone when it is about `input`, else `OTHER_FILE: message`.
    pub fn after(&self, input: &Path) -> String {
        if self.file == input {
            self.message.clone()
        } else {
            format!("{}: {}", crate::text::escape_path(&self.file), self.message)
        }
    }
}

impl From<Error> for FileError {
    fn from(e: Error) -> Self {
        FileError {
            message: e.kind.to_string(),
            file: e.path,
        }
    }
}

impl fmt::Display for FileError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{}: {}",
            crate::text::escape_path(&self.file),
            self.message
        )
    }
}

impl serde::Serialize for FileError {
    /// `FILE: message`, the name as it is (JSON escapes what needs it).
    fn serialize<S: serde::Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        s.collect_str(&format_args!("{}: {}", self.file.display(), self.message))
    }
}

impl std::error::Error for Error {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match &self.kind {
            ErrorKind::Read(e) | ErrorKind::Write(e) => Some(e),
            _ => None,
        }
    }
}

/// What is wrong with a file.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ErrorKind {
    /// The file cannot be read.
    #[error("cannot read: {0}")]
    Read(#[source] std::io::Error),
    /// The output cannot be written.
    #[error("cannot write: {0}")]
    Write(#[source] std::io::Error),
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
    /// A `--animation` or `--node` filter matches nothing.
    #[error("{0}")]
    Filter(String),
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
