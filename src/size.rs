//! Byte sizes as people write them (`4GiB`, `512MiB`, `1.5GB`, `1000000`) and as messages show
//! them (`5.9 GiB`).

use std::fmt;
use std::str::FromStr;

use serde::{Deserialize, Deserializer, Serialize, Serializer};

/// A number of bytes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub struct ByteSize(pub u64);

const UNITS: [(&str, f64); 9] = [
    ("b", 1.0),
    ("kb", 1e3),
    ("mb", 1e6),
    ("gb", 1e9),
    ("tb", 1e12),
    ("kib", 1024.0),
    ("mib", 1_048_576.0),
    ("gib", 1_073_741_824.0),
    ("tib", 1_099_511_627_776.0),
];

impl FromStr for ByteSize {
    type Err = String;

    /// A number of bytes, optionally followed by a unit: `B`, `KB`, `MB`, `GB`, `TB` (powers of
    /// 1000) or `KiB`, `MiB`, `GiB`, `TiB` (powers of 1024), in any case, with or without a
    /// space; the number may have a fraction (`1.5GiB`).
    fn from_str(s: &str) -> Result<Self, String> {
        let bad = || {
            format!("expected a size such as 4GiB, 512MiB, 100MB or a number of bytes, got {s:?}")
        };
        let t = s.trim();
        let split = t
            .find(|c: char| !(c.is_ascii_digit() || c == '.'))
            .unwrap_or(t.len());
        let (number, unit) = t.split_at(split);
        let number: f64 = number.parse().map_err(|_| bad())?;
        let unit = unit.trim().to_ascii_lowercase();
        let scale = if unit.is_empty() {
            1.0
        } else {
            UNITS
                .iter()
                .find(|(u, _)| *u == unit)
                .map(|(_, f)| *f)
                .ok_or_else(bad)?
        };
        let bytes = number * scale;
        if !(bytes.is_finite() && bytes < 1.8e19) {
            return Err(bad());
        }
        Ok(ByteSize(bytes.round() as u64))
    }
}

impl fmt::Display for ByteSize {
    /// Exact binary units when the size is a whole number of them (`4GiB`), else the number of
    /// bytes: the form that reads back as the same size.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (unit, name) in [
            (1u64 << 40, "TiB"),
            (1 << 30, "GiB"),
            (1 << 20, "MiB"),
            (1 << 10, "KiB"),
        ] {
            if self.0 >= unit && self.0 % unit == 0 {
                return write!(f, "{}{name}", self.0 / unit);
            }
        }
        write!(f, "{}", self.0)
    }
}

/// `bytes` in the largest binary unit that keeps it at least 1, one decimal (`5.9 GiB`,
/// `812 bytes`), for messages.
pub(crate) fn human(bytes: u64) -> String {
    let b = bytes as f64;
    for (unit, name) in [
        (1u64 << 40, "TiB"),
        (1 << 30, "GiB"),
        (1 << 20, "MiB"),
        (1 << 10, "KiB"),
    ] {
        if bytes >= unit {
            return format!("{:.1} {name}", b / unit as f64);
        }
    }
    format!("{bytes} bytes")
}

impl Serialize for ByteSize {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(&self.to_string())
    }
}

impl<'de> Deserialize<'de> for ByteSize {
    /// A string as [`FromStr`] reads it, or a non-negative integer of bytes.
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        #[derive(Deserialize)]
        #[serde(untagged)]
        enum Raw {
            Bytes(u64),
            Text(String),
        }
        match Raw::deserialize(d)? {
            Raw::Bytes(b) => Ok(ByteSize(b)),
            Raw::Text(t) => t.parse().map_err(serde::de::Error::custom),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_read_and_print_back() {
        let gib = 1u64 << 30;
        assert_eq!("4GiB".parse(), Ok(ByteSize(4 * gib)));
        assert_eq!("512 MiB".parse(), Ok(ByteSize(512 << 20)));
        assert_eq!("1.5gb".parse(), Ok(ByteSize(1_500_000_000)));
        assert_eq!("1000000".parse(), Ok(ByteSize(1_000_000)));
        assert!("-1GiB".parse::<ByteSize>().is_err());
        assert!("4 parsecs".parse::<ByteSize>().is_err());
        assert!("".parse::<ByteSize>().is_err());
        assert!("1e30".parse::<ByteSize>().is_err());
        assert_eq!(ByteSize(4 * gib).to_string(), "4GiB");
        assert_eq!(ByteSize(1_000_000).to_string(), "1000000");
        assert_eq!(human(6_340_000_000), "5.9 GiB");
        assert_eq!(human(812), "812 bytes");
    }
}
