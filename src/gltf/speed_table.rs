//! Speed curve specs whose `table:FILE` names a file: the one place a speed curve is read from
//! disk. The curves themselves, and the parsing of a table's text, are pure
//! ([`SpeedCurve`]).

use std::path::Path;

use super::access::{self, Access};
use crate::math::speed::SpeedCurve;

/// A speed curve spec, with `table:FILE` read relative to `base` (a regular file); with
/// `access`, a table that leads outside its folders is refused (a table named in a glTF or a
/// config file).
///
/// # Errors
///
/// The spec's parse error, or the table file's problem as a message that names the file and
/// never quotes its content.
pub(crate) fn read_speed(
    spec: &str,
    base: &Path,
    access: Option<&Access>,
) -> Result<SpeedCurve, String> {
    if let Some(file) = spec.strip_prefix("table:") {
        let mut path = base.join(file);
        if let Some(a) = access {
            path = a
                .resolve(&path)
                .map_err(|e| format!("speed table '{file}' {e}"))?;
        }
        let text = access::read_regular_text(&path)
            .map_err(|e| format!("cannot read speed table '{}': {e}", path.display()))?;
        return SpeedCurve::table(&text)
            .map_err(|e| format!("speed table '{}': {e}", path.display()));
    }
    spec.parse::<SpeedCurve>().map_err(|e| e.to_string())
}
