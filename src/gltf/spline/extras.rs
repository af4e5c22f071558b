//! `extras.path` of a node: a spline's kind, points, handles and whether it closes.
//!
//! ```json
//! "extras": { "path": { "type": "catmull-rom", "points": [[0,0,0],[2,0,1],[4,1,0]],
//!                       "closed": false, "alpha": 0.5, "tension": 0.5 } }
//! ```
//!
//! The points are inline, the index of a `VEC3` accessor, the node's children (`"source":
//! "children"`), or, with a `type` alone, the vertices of the line mesh the node draws.

use glam::DVec3;
use serde_json::Value;

use super::{SplineDef, children, spline_err};
use crate::error::ErrorKind;
use crate::gltf::accessor::ReadError;
use crate::gltf::cache::AccessorCache;
use crate::gltf::document::Document;
use crate::gltf::json;
use crate::math::spline::SplineKind;

/// The keys `extras.path` may have.
const PATH_KEYS: &[&str] = &[
    "type", "points", "closed", "alpha", "tension", "handles", "source", "order",
];

/// The spline `spec` (node `node`'s `extras.path`) describes; `line` is the polyline the node's
/// mesh draws, if any (`(vertices, closed)`), which a `spec` without points takes.
///
/// # Errors
///
/// [`ErrorKind::Spline`] naming the node, for the first key at fault.
pub(super) fn read(
    doc: &Document,
    cache: &AccessorCache<'_>,
    node: usize,
    spec: &Value,
    line: Option<(Vec<DVec3>, bool)>,
) -> Result<SplineDef, ErrorKind> {
    let fail = |p: String| spline_err(doc, node, p);
    json::check_keys(spec, PATH_KEYS, "extras.path").map_err(&fail)?;
    let closed_given = spec
        .get("closed")
        .map(|c| c.as_bool().ok_or("extras.path.closed is not a boolean"));
    let closed_given = closed_given.transpose().map_err(|e| fail(e.into()))?;
    let (points, closed, source) = match (spec.get("points"), spec.get("source")) {
        (Some(_), Some(_)) => return Err(fail("extras.path has both points and source".into())),
        (Some(p), None) => (
            points_of(cache, p).map_err(&fail)?,
            closed_given.unwrap_or(false),
            "extras",
        ),
        (None, Some(src)) => {
            if src.as_str() != Some("children") {
                return Err(fail(format!(
                    "extras.path.source must be \"children\", found {src}"
                )));
            }
            let order = spec
                .get("order")
                .map(|o| o.as_str().unwrap_or("?"))
                .unwrap_or("children");
            (
                children::points(doc, node, order).map_err(&fail)?,
                closed_given.unwrap_or(false),
                "children",
            )
        }
        (None, None) => match line {
            Some((points, closed)) => (points, closed_given.unwrap_or(closed), "line-mesh"),
            None => {
                return Err(fail(
                    "extras.path has no points, no source, and the node draws no lines".into(),
                ));
            }
        },
    };
    Ok(SplineDef {
        kind: kind(spec, source).map_err(fail)?,
        points,
        closed,
        source,
    })
}

/// The spline kind `spec.type` names, with its parameters (a line mesh's is linear unless it
/// says otherwise).
fn kind(spec: &Value, source: &str) -> Result<SplineKind, String> {
    match spec.get("type").and_then(Value::as_str) {
        None if source == "line-mesh" => Ok(SplineKind::Linear),
        None => Err("extras.path.type is missing (linear, catmull-rom, bezier or bspline)".into()),
        Some("linear") => Ok(SplineKind::Linear),
        Some("bspline") => Ok(SplineKind::BSpline),
        Some("catmull-rom") => {
            let num = |key: &str, default: f64| -> Result<f64, String> {
                match spec.get(key) {
                    None => Ok(default),
                    Some(v) => v
                        .as_f64()
                        .filter(|x| x.is_finite())
                        .ok_or_else(|| format!("extras.path.{key} is not a number")),
                }
            };
            Ok(SplineKind::CatmullRom {
                alpha: num("alpha", 0.5)?,
                tension: num("tension", 0.5)?,
            })
        }
        Some("bezier") => Ok(SplineKind::Bezier {
            handles: handles(spec)?,
        }),
        Some(other) => Err(format!(
            "unknown extras.path.type {other:?} (expected linear, catmull-rom, bezier or bspline)"
        )),
    }
}

/// A Bézier path's `handles`: one `[in, out]` pair of absolute positions per anchor.
fn handles(spec: &Value) -> Result<Vec<(DVec3, DVec3)>, String> {
    let handles = spec
        .get("handles")
        .and_then(Value::as_array)
        .ok_or("a bezier path needs handles: one [in, out] pair per anchor")?;
    handles
        .iter()
        .enumerate()
        .map(|(i, h)| {
            let pair = h.as_array().filter(|a| a.len() == 2);
            pair.and_then(|p| Some((json::vec3(&p[0])?, json::vec3(&p[1])?)))
                .ok_or_else(|| format!("handle {i} is not a pair of [x, y, z] points"))
        })
        .collect()
}

/// Inline `[[x, y, z], …]` points, or the index of a `VEC3` accessor.
fn points_of(cache: &AccessorCache<'_>, v: &Value) -> Result<Vec<DVec3>, String> {
    if let Some(i) = v.as_u64() {
        let data = cache.read(i as usize, &["VEC3"]).map_err(|e| match e {
            ReadError::Accessor(i, m) | ReadError::BufferView(i, m) | ReadError::Buffer(i, m) => {
                format!("points accessor ({i}): {m}")
            }
        })?;
        return Ok(data
            .data
            .chunks_exact(3)
            .map(|c| DVec3::new(c[0].into(), c[1].into(), c[2].into()))
            .collect());
    }
    let arr = v
        .as_array()
        .ok_or("extras.path.points is neither an array nor an accessor index")?;
    arr.iter()
        .enumerate()
        .map(|(i, p)| {
            json::vec3(p).ok_or_else(|| format!("point {i} is not an [x, y, z] of finite numbers"))
        })
        .collect()
}
