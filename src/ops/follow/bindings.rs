//! Which mover follows which path, and how: the document's bindings, then the caller's
//! (`--follow`, which win mover by mover), then the caller's settings (which win over every
//! binding's own).

use std::collections::BTreeMap;

use super::{
    BindingInfo, DEFAULT_FOLLOW_ANIMATION, DEFAULT_FOLLOW_START, FollowOverrides, FollowSpec,
};
use crate::error::ErrorKind;
use crate::gltf::Asset;
use crate::gltf::document::Document;
use crate::gltf::follow_path::{FollowPath, follow_paths};
use crate::gltf::names::Names;
use crate::math::frame::along::Orient;
use crate::math::speed::SpeedCurve;

/// A binding with everything resolved.
#[derive(Clone, Debug)]
pub(crate) struct Binding {
    pub info: BindingInfo,
    pub speed: SpeedCurve,
    /// Whether the duration or velocity is an override's, not the binding's own.
    pub timing_asked: bool,
}

/// The bindings of the document (`extras.follow_path` on movers) merged with `cli` (which wins,
/// mover by mover) and `overrides` (which win over every binding's own settings), in mover
/// order.
///
/// # Errors
///
/// [`ErrorKind::Spline`] for a malformed `extras.follow_path`; [`ErrorKind::Filter`] for a
/// `--follow` whose path or mover names no single node.
pub(crate) fn bindings(
    asset: &Asset,
    cli: &[FollowSpec],
    overrides: &FollowOverrides,
) -> Result<Vec<Binding>, ErrorKind> {
    let doc = &asset.doc;
    let names = Names::nodes(doc);
    let mut out: BTreeMap<usize, Binding> = follow_paths(asset, &names)?
        .into_iter()
        .map(|f| (f.mover, from_document(doc, f)))
        .collect();
    for spec in cli {
        let path = resolve(&names, spec, &spec.path)?;
        let mover = resolve(&names, spec, &spec.mover)?;
        let previous = out.remove(&mover);
        out.insert(mover, from_command_line(doc, path, mover, previous));
    }
    Ok(out
        .into_values()
        .map(|b| overridden(b, overrides))
        .collect())
}

/// A document's binding, with the defaults for what it leaves out.
fn from_document(doc: &Document, f: FollowPath) -> Binding {
    let (speed_text, speed) = f
        .speed
        .unwrap_or_else(|| (SpeedCurve::default().to_string(), SpeedCurve::default()));
    Binding {
        info: BindingInfo {
            mover: f.mover,
            mover_name: doc.name("nodes", f.mover),
            path: f.path,
            path_name: doc.name("nodes", f.path),
            duration: f.duration,
            velocity: f.velocity,
            start: f.start.unwrap_or(DEFAULT_FOLLOW_START),
            speed: speed_text,
            animation: f
                .animation
                .unwrap_or_else(|| DEFAULT_FOLLOW_ANIMATION.to_string()),
            from: "extras",
            orient: f.orient.unwrap_or_default().name(),
        },
        speed,
        timing_asked: false,
    }
}

/// The one node `name` names, for the `--follow` `spec`.
fn resolve(names: &Names, spec: &FollowSpec, name: &str) -> Result<usize, ErrorKind> {
    names
        .one(name)
        .map_err(|p| ErrorKind::Filter(format!("--follow {}={}: {p}", spec.path, spec.mover)))
}

/// The binding of a `--follow` of `mover` along `path`, with the timing, speed and animation
/// of the mover's own binding (`previous`) if it has one.
fn from_command_line(
    doc: &Document,
    path: usize,
    mover: usize,
    previous: Option<Binding>,
) -> Binding {
    let (duration, velocity, start, speed, speed_text, animation, orient) = match previous {
        Some(b) => (
            b.info.duration,
            b.info.velocity,
            b.info.start,
            b.speed,
            b.info.speed,
            b.info.animation,
            b.info.orient,
        ),
        None => (
            None,
            None,
            DEFAULT_FOLLOW_START,
            SpeedCurve::default(),
            SpeedCurve::default().to_string(),
            DEFAULT_FOLLOW_ANIMATION.into(),
            Orient::None.name(),
        ),
    };
    Binding {
        info: BindingInfo {
            mover,
            mover_name: doc.name("nodes", mover),
            path,
            path_name: doc.name("nodes", path),
            duration,
            velocity,
            start,
            speed: speed_text,
            animation,
            from: "command-line",
            orient,
        },
        speed,
        timing_asked: false,
    }
}

/// `b` with the settings `overrides` gives (a duration or velocity replaces both).
fn overridden(mut b: Binding, overrides: &FollowOverrides) -> Binding {
    if overrides.duration.is_some() || overrides.velocity.is_some() {
        b.info.duration = overrides.duration;
        b.info.velocity = overrides.velocity;
        b.timing_asked = true;
    }
    if let Some(s) = overrides.start {
        b.info.start = s;
    }
    if let Some(s) = &overrides.speed {
        b.speed = s.clone();
        b.info.speed = s.to_string();
    }
    if let Some(a) = &overrides.animation {
        b.info.animation = a.clone();
    }
    if let Some(o) = overrides.orient {
        b.info.orient = o.name();
    }
    b
}
