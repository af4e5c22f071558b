//! Spline nodes: paths authored as curves in a document, in the node's own space.
//!
//! glTF has no curve type, so a node is a **spline node** when its `extras.path` describes a
//! curve ([`extras`]: inline points, an accessor, or its waypoint children's translations,
//! [`children`]) or when its mesh draws lines ([`lines`]: `LINE_STRIP`, `LINE_LOOP`, or `LINES`
//! that chain into one path). Reading them changes nothing: spline nodes and their extras are
//! written back as they were.

mod children;
mod extras;
mod lines;

use glam::DVec3;

use super::Asset;
use super::cache::AccessorCache;
use super::document::Document;
use super::names::node_place;
use crate::error::ErrorKind;
use crate::math::curve::path::Path;
use crate::math::spline::{SplineKind, spline_path};

/// A spline read from a node.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct SplineDef {
    pub kind: SplineKind,
    pub points: Vec<DVec3>,
    pub closed: bool,
    /// Where the points come from: `extras`, `children` or `line-mesh`.
    pub source: &'static str,
}

impl SplineDef {
    /// The curve, as cubic segments in the node's space.
    ///
    /// # Errors
    ///
    /// The spline's problem (too few points, a parameter out of range), in words.
    pub(crate) fn path(&self) -> Result<Path, String> {
        spline_path(&self.kind, &self.points, self.closed).map_err(|e| e.to_string())
    }
}

/// The spline of `node`, if it has one, with accessors read through `cache` (whose bound on
/// accessors without a buffer view then holds for all the splines of a document together).
///
/// # Errors
///
/// [`ErrorKind::Spline`] when `extras.path` or the line mesh is malformed.
pub(crate) fn spline_of(
    asset: &Asset,
    cache: &AccessorCache<'_>,
    node: usize,
) -> Result<Option<SplineDef>, ErrorKind> {
    let Some(n) = asset.doc.item("nodes", node) else {
        return Ok(None);
    };
    let spec = n.get("extras").and_then(|e| e.get("path"));
    let line = lines::line_mesh(asset, cache, node)?;
    match spec {
        Some(spec) => extras::read(&asset.doc, cache, node, spec, line).map(Some),
        None => Ok(line.map(|(points, closed)| SplineDef {
            kind: SplineKind::Linear,
            points,
            closed,
            source: "line-mesh",
        })),
    }
}

/// Every spline node of the document.
///
/// # Errors
///
/// As [`spline_of`], for the first malformed one.
pub(crate) fn splines(asset: &Asset) -> Result<Vec<(usize, SplineDef)>, ErrorKind> {
    let mut out = Vec::new();
    let cache = AccessorCache::new(asset.reader(), []);
    for n in 0..asset.doc.len("nodes") {
        if let Some(def) = spline_of(asset, &cache, n)? {
            out.push((n, def));
        }
    }
    Ok(out)
}

/// A problem of `node`'s spline.
fn spline_err(doc: &Document, node: usize, problem: impl Into<String>) -> ErrorKind {
    ErrorKind::Spline {
        place: node_place(doc, node),
        problem: problem.into(),
    }
}
