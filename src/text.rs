//! How values appear in messages: file names with their control characters escaped, so that no
//! name can start a line of its own, and numbers in a few characters.

use std::path::Path;

/// `name` with every control character escaped as Rust writes it (`\n`, `\t`, `\u{1b}`, …),
/// without quotes; everything else as it is. A newline in a file name then cannot forge an
/// `error:` line.
pub fn escape_name(name: &str) -> String {
    if !name.chars().any(char::is_control) {
        return name.to_string();
    }
    name.chars()
        .map(|c| {
            if c.is_control() {
                c.escape_debug().to_string()
            } else {
                c.to_string()
            }
        })
        .collect()
}

/// A path as messages show it: [`escape_name`] of its lossy display.
pub fn escape_path(path: &Path) -> String {
    escape_name(&path.display().to_string())
}

/// A number in at most a dozen characters or so: as Rust writes it when that is short, else in
/// exponent form with the shortest digits that read back the same (`1e300`, not 301 digits).
pub fn short_number(x: f64) -> String {
    let plain = format!("{x}");
    if plain.len() <= 12 {
        plain
    } else {
        format!("{x:e}")
    }
}

/// An `f32` as [`short_number`] writes it, with the shortest digits of the `f32` itself.
pub(crate) fn short_number32(x: f32) -> String {
    let plain = format!("{x}");
    if plain.len() <= 12 {
        plain
    } else {
        format!("{x:e}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_and_numbers_stay_on_one_short_line() {
        assert_eq!(escape_name("a\nerror: b.glb"), "a\\nerror: b.glb");
        assert_eq!(escape_name("tab\there\u{1b}"), "tab\\there\\u{1b}");
        assert_eq!(escape_name("plain \"name\".glb"), "plain \"name\".glb");
        assert_eq!(short_number(1e300), "1e300");
        assert_eq!(short_number(2.5), "2.5");
        assert_eq!(short_number(-1.5e-30), "-1.5e-30");
        assert_eq!(short_number32(f32::MAX), "3.4028235e38");
        assert_eq!(short_number32(1e-45), "1e-45");
        assert_eq!(short_number(f64::NAN), "NaN");
    }
}
