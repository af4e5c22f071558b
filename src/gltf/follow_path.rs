//! Movers as a document binds them: a node's `extras.follow_path` names the spline node it
//! follows, and for how long, from when, on which speed curve and into which animation.
//!
//! ```json
//! "extras": { "follow_path": { "path": "Rail", "duration": 8.0, "start": 0.0,
//!                               "speed": "ease-in-out", "animation": "RailMove",
//!                               "orient": "up" } }
//! ```
//!
//! Only what the file says is read here; what a binding does without it (its defaults, and the
//! settings that win over it) is the follow operation's.

use serde_json::Value;

use super::Asset;
use super::json;
use super::names::{Names, node_place};
use super::speed_table::read_speed;
use crate::error::ErrorKind;
use crate::math::frame::along::Orient;
use crate::math::speed::SpeedCurve;

/// The keys `extras.follow_path` may have.
const FOLLOW_KEYS: &[&str] = &[
    "path",
    "duration",
    "velocity",
    "start",
    "speed",
    "animation",
    "orient",
];

/// A mover's `extras.follow_path`, read: what the file says, nothing more.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct FollowPath {
    /// The node that moves.
    pub mover: usize,
    /// The spline node it follows.
    pub path: usize,
    /// `duration`, seconds.
    pub duration: Option<f64>,
    /// `velocity`, units per second.
    pub velocity: Option<f64>,
    /// `start`, seconds.
    pub start: Option<f64>,
    /// `speed`: the spec as written, and the curve (a `table:FILE` read relative to the file).
    pub speed: Option<(String, SpeedCurve)>,
    /// `animation`: the name of the animation to write into.
    pub animation: Option<String>,
    /// `orient`: `none`, `up` or `rmf`.
    pub orient: Option<Orient>,
}

/// Every mover's `extras.follow_path`, in node order, with node names resolved through `names`
/// (the document's [`Names::nodes`]) and speed tables read through the asset's file-system
/// policy. Only the nodes whose text can hold `follow_path` are parsed.
///
/// # Errors
///
/// [`ErrorKind::Spline`] at `node N ("Name") extras.follow_path` when a key is unknown or has
/// the wrong type, the path names no single node, or a speed curve or its table is invalid.
pub(crate) fn follow_paths(asset: &Asset, names: &Names) -> Result<Vec<FollowPath>, ErrorKind> {
    let doc = &asset.doc;
    let mut out = Vec::new();
    for (mover, node) in doc.items_containing("nodes", "follow_path") {
        let Some(spec) = node.get("extras").and_then(|e| e.get("follow_path")) else {
            continue;
        };
        let read = read_one(asset, names, mover, spec).map_err(|problem| ErrorKind::Spline {
            place: format!("{} extras.follow_path", node_place(doc, mover)),
            problem,
        })?;
        out.push(read);
    }
    Ok(out)
}

/// Node `mover`'s `extras.follow_path`, `spec`.
fn read_one(
    asset: &Asset,
    names: &Names,
    mover: usize,
    spec: &Value,
) -> Result<FollowPath, String> {
    json::check_keys(spec, FOLLOW_KEYS, "follow_path")?;
    let count = asset.doc.len("nodes");
    let path = match spec.get("path") {
        Some(Value::String(s)) => names.one(s)?,
        Some(v) => v
            .as_u64()
            .map(|i| i as usize)
            .filter(|&i| i < count)
            .ok_or_else(|| format!("path {v} is not a node name or index"))?,
        None => return Err("has no path".into()),
    };
    let num = |key: &str| -> Result<Option<f64>, String> {
        match spec.get(key) {
            None => Ok(None),
            Some(v) => v
                .as_f64()
                .filter(|x| x.is_finite())
                .map(Some)
                .ok_or_else(|| format!("{key} is not a number")),
        }
    };
    let speed = match spec.get("speed") {
        None => None,
        Some(Value::String(s)) => {
            Some((s.clone(), read_speed(s, &asset.base, Some(&asset.access))?))
        }
        Some(v) => return Err(format!("speed {v} is not a speed curve")),
    };
    let animation = match spec.get("animation") {
        None => None,
        Some(Value::String(s)) => Some(s.clone()),
        Some(v) => return Err(format!("animation {v} is not a name")),
    };
    let orient = match spec.get("orient") {
        None => None,
        Some(Value::String(s)) => {
            Some(Orient::parse(s).ok_or_else(|| format!("orient {s:?} is not none, up or rmf"))?)
        }
        Some(v) => return Err(format!("orient {v} is not none, up or rmf")),
    };
    Ok(FollowPath {
        orient,
        mover,
        path,
        duration: num("duration")?,
        velocity: num("velocity")?,
        start: num("start")?,
        speed,
        animation,
    })
}
