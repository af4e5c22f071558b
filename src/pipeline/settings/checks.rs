//! How each setting is checked, whatever layer it comes from (a flag, `arcbake.toml`, a library
//! caller): one function per kind of value, given the setting's name for the message.

use std::path::Path;

use glam::DVec3;

use crate::math::frame::Axis;
use crate::math::speed::SpeedCurve;
use crate::ops::follow::FollowSpec;
use crate::text::short_number as short;

/// Anything of its type.
pub(super) fn any<T>(_name: &str, _value: &T) -> Result<(), String> {
    Ok(())
}

/// A finite number above zero.
pub(super) fn positive(name: &str, v: &f64) -> Result<(), String> {
    if v.is_finite() && *v > 0.0 {
        Ok(())
    } else {
        Err(format!("{name} must be positive, found {}", short(*v)))
    }
}

/// A number strictly between 0 and 1.
pub(super) fn fraction(name: &str, v: &f64) -> Result<(), String> {
    if v.is_finite() && *v > 0.0 && *v < 1.0 {
        Ok(())
    } else {
        Err(format!(
            "{name} must be between 0 and 1, found {}",
            short(*v)
        ))
    }
}

/// A finite number.
pub(super) fn finite(name: &str, v: &f64) -> Result<(), String> {
    if v.is_finite() {
        Ok(())
    } else {
        Err(format!("{name} must be a number, found {}", short(*v)))
    }
}

/// An angle in degrees in `[0, 90]`.
pub(super) fn degrees(name: &str, v: &f64) -> Result<(), String> {
    if v.is_finite() && (0.0..=90.0).contains(v) {
        Ok(())
    } else {
        Err(format!(
            "{name} must be between 0 and 90 degrees, found {}",
            short(*v)
        ))
    }
}

/// One of a node's axes: `+X`, `-X`, `+Y`, `-Y`, `+Z`, `-Z`.
pub(super) fn axis(name: &str, v: &str) -> Result<(), String> {
    Axis::parse(v)
        .map(|_| ())
        .ok_or_else(|| format!("{name} must be +X, -X, +Y, -Y, +Z or -Z, found {v:?}"))
}

/// `X,Y,Z`: three finite numbers, not all zero.
pub(super) fn parse_vector(text: &str) -> Option<DVec3> {
    let parts: Vec<f64> = text
        .split(',')
        .map(|p| p.trim().parse::<f64>().ok().filter(|x| x.is_finite()))
        .collect::<Option<_>>()?;
    let [x, y, z] = parts[..] else { return None };
    let v = DVec3::new(x, y, z);
    (v.length() > 0.0 && v.length().is_finite()).then_some(v)
}

/// A direction `X,Y,Z` (see [`parse_vector`]).
pub(super) fn direction(name: &str, v: &str) -> Result<(), String> {
    parse_vector(v)
        .map(|_| ())
        .ok_or_else(|| format!("{name} must be three numbers X,Y,Z, not all zero, found {v:?}"))
}

/// One of the names of `choices` (`a or b`, `a, b or c`).
pub(super) fn one_of<T>(name: &str, v: &str, choices: &[(&str, &str, T)]) -> Result<(), String> {
    if choices.iter().any(|c| c.0 == v) {
        return Ok(());
    }
    let names: Vec<&str> = choices.iter().map(|c| c.0).collect();
    let listed = match names.split_last() {
        Some((last, [])) => last.to_string(),
        Some((last, rest)) => format!("{} or {last}", rest.join(", ")),
        None => String::new(),
    };
    Err(format!("{name} must be {listed}, found {v:?}"))
}

/// A speed curve spec; a `table:FILE` names a file (read when the options are made).
pub(super) fn speed(_name: &str, spec: &str) -> Result<(), String> {
    if let Some(file) = spec.strip_prefix("table:") {
        return if file.is_empty() {
            Err("table: needs a file, e.g. table:speed.json".into())
        } else {
            Ok(())
        };
    }
    spec.parse::<SpeedCurve>()
        .map(|_| ())
        .map_err(|e| e.to_string())
}

/// A method spec (see [`parse_method`](super::parse_method)).
pub(super) fn method(_name: &str, spec: &str) -> Result<(), String> {
    super::parse_method(spec).map(|_| ())
}

/// `PATH_NODE=MOVER_NODE` bindings.
pub(super) fn bindings(_name: &str, specs: &[String]) -> Result<(), String> {
    for s in specs {
        s.parse::<FollowSpec>()?;
    }
    Ok(())
}

/// Folders that exist.
pub(super) fn folders(name: &str, folders: &[String]) -> Result<(), String> {
    for f in folders {
        if !Path::new(f).is_dir() {
            return Err(format!("{name} '{f}' is not a folder"));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn messages_name_the_setting_and_the_value() {
        assert_eq!(
            positive("fps", &-1e300),
            Err("fps must be positive, found -1e300".into())
        );
        assert!(positive("fps", &f64::NAN).is_err() && positive("fps", &0.5).is_ok());
        assert_eq!(
            fraction("accuracy", &2.0),
            Err("accuracy must be between 0 and 1, found 2".into())
        );
        assert_eq!(
            finite("start", &f64::INFINITY),
            Err("start must be a number, found inf".into())
        );
        let choices = [("linear", "", ()), ("cubic", "", ())];
        assert_eq!(
            one_of("interpolation", "quadratic", &choices),
            Err("interpolation must be linear or cubic, found \"quadratic\"".into())
        );
        assert!(speed("speed", "table:").is_err());
        assert!(speed("speed", "table:x.json").is_ok());
        assert!(
            speed("speed", "zoom")
                .unwrap_err()
                .contains("unknown speed curve")
        );
        assert_eq!(
            folders("allow-outside", &["/no/such/folder".into()]),
            Err("allow-outside '/no/such/folder' is not a folder".into())
        );
    }
}
