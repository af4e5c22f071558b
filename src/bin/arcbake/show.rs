//! How the command writes names and numbers on its lines.

use std::path::Path;

/// `text` after `prefix`, with every further line of it indented, so that no line of a message
/// can pass for a line of its own (`error: …`).
pub(crate) fn lines(prefix: &str, text: &str) -> String {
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
pub(crate) fn name(file: impl AsRef<Path>) -> String {
    arcbake::escape_path(file.as_ref())
}

/// `x` with `decimals` decimals, or in short exponent form when that would be long (a length of
/// 1e39 is `1.000e39`, not forty digits).
pub(crate) fn fixed(x: f64, decimals: usize) -> String {
    if x.is_finite() && x.abs() < 1e9 {
        format!("{x:.decimals$}")
    } else if x.is_finite() {
        format!("{x:.3e}")
    } else {
        format!("{x}")
    }
}

/// `1 file`, `2 files`.
pub(crate) fn plural(n: usize, one: &str, many: &str) -> String {
    format!("{n} {}", if n == 1 { one } else { many })
}

/// An object's name, else `#index`, else `-` (for lines about channels and bindings).
pub(crate) fn short_label(name: Option<&str>, index: Option<usize>) -> String {
    match (name, index) {
        (Some(n), _) => n.to_string(),
        (None, Some(i)) => format!("#{i}"),
        (None, None) => "-".into(),
    }
}

/// An object's name and index, `name (index)` (for the `inspect` table).
pub(crate) fn label(name: Option<&str>, index: Option<usize>) -> String {
    match (name, index) {
        (Some(n), Some(i)) => format!("{n} ({i})"),
        (None, Some(i)) => format!("#{i}"),
        (Some(n), None) => n.to_string(),
        (None, None) => "-".into(),
    }
}

/// Files read or baked at once: the flag, or the number of cores.
pub(crate) fn jobs(flag: Option<u16>) -> usize {
    flag.map_or_else(
        || std::thread::available_parallelism().map_or(1, usize::from),
        usize::from,
    )
}
