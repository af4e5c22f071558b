//! Paths authored as curves, and the movers bound to follow them.
//!
//! A node is a **spline node** when its `extras.path` describes a curve (inline points, an
//! accessor, or its children's translations) or when its mesh draws lines (`LINE_STRIP`,
//! `LINE_LOOP`, or `LINES` that chain into one path). A **mover** bound to it (by its
//! `extras.follow_path`, or by `--follow PATH=MOVER`) gets a translation channel that moves it
//! along the curve by arc length, measured in world space, with keys in the mover's parent space.
//! Spline nodes and their extras are left as they are, so a file can be baked again.

use std::collections::{BTreeMap, BTreeSet};
use std::str::FromStr;

use glam::{DMat4, DVec3, Vec3};
use rayon::prelude::*;
use serde::Serialize;
use serde_json::Value;

use crate::error::ErrorKind;
use crate::gltf::animation::{self, ChannelInfo, Target};
use crate::gltf::cache::AccessorCache;
use crate::gltf::document::Document;
use crate::gltf::edit::{self, NewAccessor};
use crate::gltf::scene::Hierarchy;
use crate::gltf::{Asset, json};
use crate::math::curve::cubic::Cubic;
use crate::math::curve::path::Path;
use crate::math::reparam::{
    OutputInterpolation, ReparamOptions, Skip, Timing, key_bound, reparameterize_path,
};
use crate::math::speed::SpeedCurve;
use crate::math::spline::{SplineKind, spline_path};
use crate::math::track::{Interpolation, Track};
use crate::ops::report::{Reason, Status};
use crate::text;

/// Name of the animation bindings write to when they name none.
pub const DEFAULT_FOLLOW_ANIMATION: &str = "follow_path";
/// Duration of a binding that gives neither a duration nor a velocity, seconds.
pub const DEFAULT_FOLLOW_DURATION: f64 = 10.0;

/// A binding given on the command line (or by a library caller): `PATH=MOVER`, node names or
/// indices, with settings that win over the mover's `extras.follow_path`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct FollowSpec {
    /// The spline node (name or index).
    pub path: String,
    /// The node that moves (name or index).
    pub mover: String,
}

impl FromStr for FollowSpec {
    type Err = String;

    /// Parses `PATH_NODE=MOVER_NODE`.
    fn from_str(s: &str) -> Result<Self, String> {
        match s.split_once('=') {
            Some((p, m)) if !p.is_empty() && !m.is_empty() => Ok(FollowSpec {
                path: p.to_string(),
                mover: m.to_string(),
            }),
            _ => Err(format!("expected PATH_NODE=MOVER_NODE, got {s:?}")),
        }
    }
}

/// Settings that override every binding's own (the command line's `--duration`, `--start`,
/// `--speed`, `--animation`, `--velocity`).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct FollowOverrides {
    /// Duration in seconds.
    pub duration: Option<f64>,
    /// Mean speed in units per second (the duration becomes length / velocity).
    pub velocity: Option<f64>,
    /// Start time in seconds.
    pub start: Option<f64>,
    /// Speed curve.
    pub speed: Option<SpeedCurve>,
    /// Animation to write into.
    pub animation: Option<String>,
}

/// A spline node, as `arcbake inspect` lists it.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SplineInfo {
    /// Node index.
    pub node: usize,
    /// Node name, if any.
    pub node_name: Option<String>,
    /// Where the points come from: `extras`, `children` or `line-mesh`.
    pub source: &'static str,
    /// `linear`, `catmull-rom`, `bezier` or `bspline`.
    pub kind: &'static str,
    /// Number of points (anchors, control points).
    pub points: usize,
    /// Whether the path closes on itself.
    pub closed: bool,
    /// Arc length in the node's own space (scene units).
    pub length: f64,
}

/// A binding, as `arcbake inspect` lists it.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct BindingInfo {
    /// Mover node index.
    pub mover: usize,
    /// Mover name, if any.
    pub mover_name: Option<String>,
    /// Spline node index.
    pub path: usize,
    /// Spline node name, if any.
    pub path_name: Option<String>,
    /// Duration in seconds, if given.
    pub duration: Option<f64>,
    /// Mean speed, if given instead.
    pub velocity: Option<f64>,
    /// Start time in seconds.
    pub start: f64,
    /// Speed curve.
    pub speed: String,
    /// Animation written to.
    pub animation: String,
    /// `extras` or `command-line`.
    pub from: &'static str,
}

/// What happened to one binding in a bake.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FollowReport {
    /// The binding.
    #[serde(flatten)]
    pub binding: BindingInfo,
    /// Spline kind.
    pub kind: &'static str,
    /// Baked, or skipped with the message.
    pub status: Status,
    /// Why it was skipped.
    pub message: Option<String>,
    /// Why it was skipped, as a code (those of the channels).
    pub reason: Option<Reason>,
    /// Keys written.
    pub keys_out: Option<usize>,
    /// Start and end time written.
    pub t0_out: Option<f32>,
    /// End time written.
    pub t1_out: Option<f32>,
    /// Arc length in world space.
    pub path_length: Option<f64>,
    /// Speed coefficient of variation of the written channel.
    pub speed_cv_after: Option<f64>,
    /// Achieved arc-length error relative to the length.
    pub arclen_error: Option<f64>,
    /// Corner keys added.
    pub corner_keys: Option<usize>,
    /// Things worth knowing (animated nodes whose rest pose was used).
    pub notes: Vec<String>,
}

/// A spline read from a node.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct SplineDef {
    pub kind: SplineKind,
    pub points: Vec<DVec3>,
    pub closed: bool,
    pub source: &'static str,
}

impl SplineDef {
    pub(crate) fn path(&self) -> Result<Path, String> {
        spline_path(&self.kind, &self.points, self.closed).map_err(|e| e.to_string())
    }
}

fn spline_err(doc: &Document, node: usize, problem: impl Into<String>) -> ErrorKind {
    ErrorKind::Spline {
        place: node_place(doc, node),
        problem: problem.into(),
    }
}

fn node_place(doc: &Document, node: usize) -> String {
    match doc.name("nodes", node) {
        Some(n) => format!("node {node} ({n:?})"),
        None => format!("node {node}"),
    }
}

fn vec3(v: &Value) -> Option<DVec3> {
    let a = v.as_array().filter(|a| a.len() == 3)?;
    let f = |i: usize| a[i].as_f64().filter(|x| x.is_finite());
    Some(DVec3::new(f(0)?, f(1)?, f(2)?))
}

const PATH_KEYS: &[&str] = &[
    "type", "points", "closed", "alpha", "tension", "handles", "source", "order",
];
const FOLLOW_KEYS: &[&str] = &[
    "path",
    "duration",
    "velocity",
    "start",
    "speed",
    "animation",
];

fn check_keys(obj: &Value, allowed: &[&str], what: &str) -> Result<(), String> {
    if let Some(map) = obj.as_object() {
        for k in map.keys() {
            if !allowed.contains(&k.as_str()) {
                return Err(format!(
                    "unknown key {k:?} in {what} (expected one of {})",
                    allowed.join(", ")
                ));
            }
        }
        Ok(())
    } else {
        Err(format!("{what} is not an object"))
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
    let doc = &asset.doc;
    let fail = |p: String| spline_err(doc, node, p);
    let Some(n) = doc.item("nodes", node) else {
        return Ok(None);
    };
    let spec = n.get("extras").and_then(|e| e.get("path"));
    let line = line_mesh(asset, cache, node)?;
    let Some(spec) = spec else {
        return Ok(line.map(|(points, closed)| SplineDef {
            kind: SplineKind::Linear,
            points,
            closed,
            source: "line-mesh",
        }));
    };
    check_keys(spec, PATH_KEYS, "extras.path").map_err(&fail)?;
    let kind_name = spec.get("type").and_then(Value::as_str);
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
                children_points(doc, node, order).map_err(&fail)?,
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
    let kind = match kind_name {
        None if source == "line-mesh" => SplineKind::Linear,
        None => {
            return Err(fail(
                "extras.path.type is missing (linear, catmull-rom, bezier or bspline)".into(),
            ));
        }
        Some("linear") => SplineKind::Linear,
        Some("bspline") => SplineKind::BSpline,
        Some("catmull-rom") => {
            let num = |key: &str, default: f64| -> Result<f64, ErrorKind> {
                match spec.get(key) {
                    None => Ok(default),
                    Some(v) => v
                        .as_f64()
                        .filter(|x| x.is_finite())
                        .ok_or_else(|| fail(format!("extras.path.{key} is not a number"))),
                }
            };
            SplineKind::CatmullRom {
                alpha: num("alpha", 0.5)?,
                tension: num("tension", 0.5)?,
            }
        }
        Some("bezier") => {
            let handles = spec
                .get("handles")
                .and_then(Value::as_array)
                .ok_or_else(|| {
                    fail("a bezier path needs handles: one [in, out] pair per anchor".into())
                })?;
            let pairs = handles
                .iter()
                .enumerate()
                .map(|(i, h)| {
                    let pair = h.as_array().filter(|a| a.len() == 2);
                    pair.and_then(|p| Some((vec3(&p[0])?, vec3(&p[1])?)))
                        .ok_or_else(|| {
                            fail(format!("handle {i} is not a pair of [x, y, z] points"))
                        })
                })
                .collect::<Result<Vec<_>, _>>()?;
            SplineKind::Bezier { handles: pairs }
        }
        Some(other) => {
            return Err(fail(format!(
                "unknown extras.path.type {other:?} (expected linear, catmull-rom, bezier or bspline)"
            )));
        }
    };
    Ok(Some(SplineDef {
        kind,
        points,
        closed,
        source,
    }))
}

/// Inline `[[x, y, z], …]` points, or the index of a `VEC3` accessor.
fn points_of(cache: &AccessorCache<'_>, v: &Value) -> Result<Vec<DVec3>, String> {
    if let Some(i) = v.as_u64() {
        let data = cache.read(i as usize, &["VEC3"]).map_err(|e| match e {
            crate::gltf::accessor::ReadError::Accessor(i, m)
            | crate::gltf::accessor::ReadError::BufferView(i, m)
            | crate::gltf::accessor::ReadError::Buffer(i, m) => {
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
            vec3(p).ok_or_else(|| format!("point {i} is not an [x, y, z] of finite numbers"))
        })
        .collect()
}

/// The trailing number of a name (`"curve point 12"` → 12).
fn trailing_number(name: &str) -> Option<u64> {
    let digits: String = name
        .chars()
        .rev()
        .take_while(char::is_ascii_digit)
        .collect();
    digits.chars().rev().collect::<String>().parse().ok()
}

/// Translations of the node's children, in `children` order or by the number their names end in.
fn children_points(doc: &Document, node: usize, order: &str) -> Result<Vec<DVec3>, String> {
    let n = doc.item("nodes", node).ok_or("no such node")?;
    let mut kids: Vec<usize> = json::array(&n, "children")
        .iter()
        .filter_map(|c| c.as_u64().map(|c| c as usize))
        .collect();
    match order {
        "children" => {}
        "name" => {
            let mut keyed = Vec::with_capacity(kids.len());
            for &k in &kids {
                let name = doc.name("nodes", k).unwrap_or_default();
                let num = trailing_number(&name).ok_or_else(|| {
                    format!(
                        "child node {k} ({name:?}) has no number at the end of its name to order by"
                    )
                })?;
                keyed.push((num, k));
            }
            keyed.sort();
            kids = keyed.into_iter().map(|(_, k)| k).collect();
        }
        other => {
            return Err(format!(
                "extras.path.order must be \"children\" or \"name\", found {other:?}"
            ));
        }
    }
    kids.iter()
        .map(|&k| {
            let child = doc
                .item("nodes", k)
                .ok_or_else(|| format!("child {k} does not exist"))?;
            if let Some(m) = child.get("matrix") {
                let a = m
                    .as_array()
                    .filter(|a| a.len() == 16)
                    .ok_or("a child matrix is malformed")?;
                let f = |i: usize| a[i].as_f64().unwrap_or(f64::NAN);
                return Ok(DVec3::new(f(12), f(13), f(14)));
            }
            match child.get("translation") {
                None => Ok(DVec3::ZERO),
                Some(t) => vec3(t).ok_or_else(|| format!("child {k} has a malformed translation")),
            }
        })
        .collect()
}

/// The polyline a node's mesh draws, if its first line primitive makes one path:
/// `(vertices, closed)`.
fn line_mesh(
    asset: &Asset,
    cache: &AccessorCache<'_>,
    node: usize,
) -> Result<Option<(Vec<DVec3>, bool)>, ErrorKind> {
    let doc = &asset.doc;
    let fail = |p: String| spline_err(doc, node, p);
    let Some(mesh) = doc
        .item("nodes", node)
        .and_then(|n| json::index_field(&n, "mesh"))
    else {
        return Ok(None);
    };
    let Some(mesh) = doc.item("meshes", mesh) else {
        return Err(fail(format!("mesh {mesh} does not exist")));
    };
    let Some(prim) = json::array(&mesh, "primitives")
        .iter()
        .find(|p| matches!(json::u64_field(p, "mode"), Some(1..=3)))
    else {
        return Ok(None);
    };
    let mode = json::u64_field(prim, "mode").expect("found by mode");
    let read = |i: usize, types: &[&str]| {
        cache.read(i, types).map_err(|e| match e {
            crate::gltf::accessor::ReadError::Accessor(i, m)
            | crate::gltf::accessor::ReadError::BufferView(i, m)
            | crate::gltf::accessor::ReadError::Buffer(i, m) => {
                fail(format!("line mesh data ({i}): {m}"))
            }
        })
    };
    let position = prim
        .get("attributes")
        .and_then(|a| json::index_field(a, "POSITION"))
        .ok_or_else(|| fail("the line primitive has no POSITION".into()))?;
    let pos = read(position, &["VEC3"])?;
    let verts: Vec<DVec3> = pos
        .data
        .chunks_exact(3)
        .map(|c| DVec3::new(c[0].into(), c[1].into(), c[2].into()))
        .collect();
    let order: Vec<usize> = match json::index_field(prim, "indices") {
        None => (0..verts.len()).collect(),
        Some(i) => read(i, &["SCALAR"])?
            .data
            .iter()
            .map(|&f| {
                let i = f as usize;
                if f >= 0.0 && f.fract() == 0.0 && i < verts.len() {
                    Ok(i)
                } else {
                    Err(fail(format!(
                        "line index {} is not a vertex",
                        text::short_number32(f)
                    )))
                }
            })
            .collect::<Result<_, _>>()?,
    };
    let (walk, closed) = match mode {
        3 => (order, false),
        2 => (order, true),
        _ => chain_lines(&order).map_err(fail)?,
    };
    Ok(Some((walk.into_iter().map(|i| verts[i]).collect(), closed)))
}

/// Vertex order of `LINES` segments that chain into one path (or loop).
fn chain_lines(indices: &[usize]) -> Result<(Vec<usize>, bool), String> {
    if indices.len() < 2 || indices.len() % 2 != 0 {
        return Err("LINES need an even number of indices, at least two".into());
    }
    let mut adjacent: BTreeMap<usize, Vec<usize>> = BTreeMap::new();
    for pair in indices.chunks_exact(2) {
        adjacent.entry(pair[0]).or_default().push(pair[1]);
        adjacent.entry(pair[1]).or_default().push(pair[0]);
    }
    if adjacent.values().any(|a| a.len() > 2) {
        return Err("the LINES branch: a vertex joins more than two segments".into());
    }
    let ends: Vec<usize> = adjacent
        .iter()
        .filter(|(_, a)| a.len() == 1)
        .map(|(&v, _)| v)
        .collect();
    let closed = ends.is_empty();
    let start = if closed { indices[0] } else { ends[0] };
    let segments = indices.len() / 2;
    let mut walk = vec![start];
    let (mut prev, mut at) = (None, start);
    while walk.len() <= segments + 1 {
        let Some(&next) = adjacent[&at].iter().find(|&&v| Some(v) != prev) else {
            break;
        };
        if closed && next == start {
            break;
        }
        walk.push(next);
        prev = Some(at);
        at = next;
    }
    let used = if closed { walk.len() } else { walk.len() - 1 };
    if used != segments {
        return Err("the LINES do not chain into one path".into());
    }
    Ok((walk, closed))
}

/// Every spline node of the document.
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

/// The nodes of a document by name, read once (so that finding a node does not scan them all).
struct NodeNames {
    count: usize,
    by_name: BTreeMap<String, Vec<usize>>,
}

impl NodeNames {
    fn new(doc: &Document) -> Self {
        let mut by_name: BTreeMap<String, Vec<usize>> = BTreeMap::new();
        for (i, n) in doc.items("nodes").enumerate() {
            if let Some(name) = n.get("name").and_then(Value::as_str) {
                by_name.entry(name.to_string()).or_default().push(i);
            }
        }
        NodeNames {
            count: doc.len("nodes"),
            by_name,
        }
    }

    /// A node named `name`, or with that index when no node has the name.
    fn find(&self, name: &str) -> Result<usize, String> {
        match self.by_name.get(name).map(Vec::as_slice).unwrap_or(&[]) {
            [one] => Ok(*one),
            [] => name
                .parse::<usize>()
                .ok()
                .filter(|&i| i < self.count)
                .ok_or_else(|| format!("no node named {name:?}")),
            many => Err(format!("{} nodes are named {name:?}", many.len())),
        }
    }
}

/// A binding with everything resolved.
#[derive(Clone, Debug)]
pub(crate) struct Binding {
    pub info: BindingInfo,
    pub speed: SpeedCurve,
    /// Whether the duration or velocity is an override's, not the binding's own.
    pub timing_asked: bool,
}

/// The bindings of the document (`extras.follow_path` on movers) merged with `cli` (which wins,
/// mover by mover) and `overrides` (which win over every binding's own settings).
pub(crate) fn bindings(
    asset: &Asset,
    cli: &[FollowSpec],
    overrides: &FollowOverrides,
) -> Result<Vec<Binding>, ErrorKind> {
    let doc = &asset.doc;
    let names = NodeNames::new(doc);
    let mut out: BTreeMap<usize, Binding> = BTreeMap::new();
    for (mover, node) in doc.items("nodes").enumerate() {
        let Some(spec) = node.get("extras").and_then(|e| e.get("follow_path")) else {
            continue;
        };
        let fail = |p: String| ErrorKind::Spline {
            place: format!("{} extras.follow_path", node_place(doc, mover)),
            problem: p,
        };
        check_keys(spec, FOLLOW_KEYS, "follow_path").map_err(&fail)?;
        let path = match spec.get("path") {
            Some(Value::String(s)) => names.find(s).map_err(&fail)?,
            Some(v) => v
                .as_u64()
                .map(|i| i as usize)
                .filter(|&i| i < doc.len("nodes"))
                .ok_or_else(|| fail(format!("path {v} is not a node name or index")))?,
            None => return Err(fail("has no path".into())),
        };
        let num = |key: &str| -> Result<Option<f64>, ErrorKind> {
            match spec.get(key) {
                None => Ok(None),
                Some(v) => v
                    .as_f64()
                    .filter(|x| x.is_finite())
                    .map(Some)
                    .ok_or_else(|| fail(format!("{key} is not a number"))),
            }
        };
        let speed_text = match spec.get("speed") {
            None => "constant".to_string(),
            Some(Value::String(s)) => s.clone(),
            Some(v) => return Err(fail(format!("speed {v} is not a speed curve"))),
        };
        let speed =
            crate::gltf::speed_table::read_speed(&speed_text, &asset.base, Some(&asset.access))
                .map_err(&fail)?;
        let animation = match spec.get("animation") {
            None => DEFAULT_FOLLOW_ANIMATION.to_string(),
            Some(Value::String(s)) => s.clone(),
            Some(v) => return Err(fail(format!("animation {v} is not a name"))),
        };
        out.insert(
            mover,
            Binding {
                info: BindingInfo {
                    mover,
                    mover_name: doc.name("nodes", mover),
                    path,
                    path_name: doc.name("nodes", path),
                    duration: num("duration")?,
                    velocity: num("velocity")?,
                    start: num("start")?.unwrap_or(0.0),
                    speed: speed_text,
                    animation,
                    from: "extras",
                },
                speed,
                timing_asked: false,
            },
        );
    }
    for spec in cli {
        let fail =
            |p: String| ErrorKind::Filter(format!("--follow {}={}: {p}", spec.path, spec.mover));
        let path = names.find(&spec.path).map_err(&fail)?;
        let mover = names.find(&spec.mover).map_err(&fail)?;
        let previous = out.remove(&mover);
        let (duration, velocity, start, speed, speed_text, animation) = match previous {
            Some(b) => (
                b.info.duration,
                b.info.velocity,
                b.info.start,
                b.speed,
                b.info.speed,
                b.info.animation,
            ),
            None => (
                None,
                None,
                0.0,
                SpeedCurve::Constant,
                "constant".into(),
                DEFAULT_FOLLOW_ANIMATION.into(),
            ),
        };
        out.insert(
            mover,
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
                },
                speed,
                timing_asked: false,
            },
        );
    }
    Ok(out
        .into_values()
        .map(|mut b| {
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
            b
        })
        .collect())
}

/// `path` mapped by the affine `m` (exact: the cubic's control points map linearly).
fn transform_path(path: &Path, m: &DMat4) -> Path {
    Path::new(
        path.segments()
            .iter()
            .map(|c| Cubic {
                c: [
                    m.transform_point3(c.c[0]),
                    m.transform_vector3(c.c[1]),
                    m.transform_vector3(c.c[2]),
                    m.transform_vector3(c.c[3]),
                ],
            })
            .collect(),
    )
}

/// `track` mapped by the affine `m`: values as points, tangents as vectors.
fn transform_track(t: &Track, m: &DMat4) -> Option<Track> {
    let p = |v: Vec3| m.transform_point3(v.as_dvec3()).as_vec3();
    let d = |v: Vec3| m.transform_vector3(v.as_dvec3()).as_vec3();
    let values = t.values().iter().map(|&v| p(v)).collect();
    let out = if t.interpolation() == Interpolation::CubicSpline {
        Track::cubic(
            t.times().to_vec(),
            values,
            t.in_tangents().iter().map(|&v| d(v)).collect(),
            t.out_tangents().iter().map(|&v| d(v)).collect(),
        )
    } else {
        Track::linear(t.times().to_vec(), values)
    };
    out.ok()
}

/// Most animated nodes named in the notes of one binding; more are counted.
const MAX_NOTED: usize = 8;

/// Notes on the animated nodes among `starts` and their ancestors (whose rest pose placed the
/// path), nearest first, without repeats; at most [`MAX_NOTED`] by name, the rest counted. The
/// walk jumps from animated node to animated node, so its cost is that of the notes.
fn rest_pose_notes(
    doc: &Document,
    hierarchy: &Hierarchy,
    animated_above: &[Option<usize>],
    starts: [Option<usize>; 2],
) -> Vec<String> {
    let mut seen = BTreeSet::new();
    let mut named = Vec::new();
    let mut more = false;
    for start in starts {
        let mut at = start.and_then(|n| animated_above[n]);
        while let Some(n) = at {
            if !seen.insert(n) {
                break; // the rest of this chain was walked from the other start
            }
            if named.len() == MAX_NOTED {
                more = true;
                break;
            }
            named.push(n);
            at = hierarchy.parent(n).and_then(|p| animated_above[p]);
        }
    }
    let mut notes: Vec<String> = named
        .iter()
        .map(|&n| {
            format!(
                "{} is animated; its rest pose was used to place the path",
                node_place(doc, n)
            )
        })
        .collect();
    if more {
        notes.push(format!(
            "more animated nodes above these (only the first {MAX_NOTED} are named); their rest \
             poses were used too"
        ));
    }
    notes
}

/// What [`apply`] did.
#[derive(Debug, Default)]
pub(crate) struct Outcome {
    pub reports: Vec<FollowReport>,
    /// `(animation, channel)` of every channel written, which the regular bake leaves alone.
    pub generated: BTreeSet<(usize, usize)>,
    pub notes: Vec<String>,
}

/// A binding ready to be baked: its path in world space and how to resample it, with nothing
/// resampled yet (so that the bake can bound its output first).
pub(crate) struct Planned {
    info: BindingInfo,
    kind: &'static str,
    world: Path,
    corners: Vec<usize>,
    /// The inverse of the mover's parent's world matrix.
    to_parent: DMat4,
    reparam: ReparamOptions,
    notes: Vec<String>,
    /// Whether the duration or velocity is the caller's (an override), not the file's.
    timing_asked: bool,
}

impl Planned {
    /// The mover.
    pub(crate) fn mover(&self) -> usize {
        self.info.mover
    }

    /// The name of the animation the binding writes to.
    pub(crate) fn animation(&self) -> &str {
        &self.info.animation
    }

    /// `node 3 ("Cam") following node 0 ("Rail")`, for messages.
    pub(crate) fn place(&self, doc: &Document) -> String {
        format!(
            "{} following {}",
            node_place(doc, self.info.mover),
            node_place(doc, self.info.path)
        )
    }

    /// Segments of the path in world space.
    pub(crate) fn segments(&self) -> usize {
        self.world.segment_count()
    }

    /// The most keys the bake of this binding writes, and the bytes each takes (see
    /// [`crate::math::reparam::key_bound`]; with a velocity, the duration from an upper bound of the
    /// length).
    pub(crate) fn key_bound(&self) -> (usize, usize) {
        let o = &self.reparam;
        let duration = match o.timing {
            Timing::Duration(d) => d,
            Timing::Velocity(v) => self.world.length_bound() / v,
            Timing::Keep => self.world.end(),
        };
        let cubic = o.interpolation == OutputInterpolation::Cubic;
        let refines = cubic
            || o.speed != SpeedCurve::Constant
            || !self.world.segments().iter().all(Cubic::is_line);
        let keys = key_bound(duration, o.fps, self.world.segment_count() + 1, refines);
        (keys, if cubic { 40 } else { 16 })
    }
}

/// Resolves every binding: spline, world-space path, parent transform, settings.
///
/// # Errors
///
/// [`ErrorKind::Spline`] when a binding or its spline is malformed, the mover is the path node
/// or one of its ancestors, or the mover's parent transform cannot be inverted.
pub(crate) fn plan(
    asset: &Asset,
    cli: &[FollowSpec],
    overrides: &FollowOverrides,
    reparam: &ReparamOptions,
) -> Result<Vec<Planned>, ErrorKind> {
    let bindings = bindings(asset, cli, overrides)?;
    if bindings.is_empty() {
        return Ok(Vec::new());
    }
    let hierarchy = Hierarchy::new(&asset.doc)?;
    let mut animated = vec![false; asset.doc.len("nodes")];
    for c in animation::channels(&asset.doc)? {
        if matches!(
            c.target,
            Target::Translation | Target::Rotation | Target::Scale
        ) {
            if let Some(n) = c.node {
                animated[n] = true;
            }
        }
    }
    let animated_above = hierarchy.nearest_marked(&animated);
    let cache = AccessorCache::new(asset.reader(), []);
    let mut out = Vec::with_capacity(bindings.len());
    for b in bindings {
        let info = b.info.clone();
        let place = format!(
            "{} following {}",
            node_place(&asset.doc, info.mover),
            node_place(&asset.doc, info.path)
        );
        let fail = |p: String| ErrorKind::Spline {
            place: place.clone(),
            problem: p,
        };
        if hierarchy.is_ancestor_or_self(info.mover, info.path) {
            return Err(fail(
                "the mover is the path node or one of its ancestors, so it would move its own path"
                    .into(),
            ));
        }
        let def = spline_of(asset, &cache, info.path)?
            .ok_or_else(|| fail("the path node has no extras.path and draws no lines".into()))?;
        let local = def.path().map_err(&fail)?;
        let to_world = hierarchy.world(info.path);
        let parent = hierarchy.parent_world(info.mover);
        if !(parent.determinant().abs() > 0.0) || !parent.is_finite() {
            return Err(fail(
                "the mover's parent transform cannot be inverted (a zero scale?)".into(),
            ));
        }
        let world = transform_path(&local, &to_world);
        let corners = world.corners();
        let notes = rest_pose_notes(
            &asset.doc,
            &hierarchy,
            &animated_above,
            [Some(info.path), hierarchy.parent(info.mover)],
        );
        let reparam = ReparamOptions {
            speed: b.speed.clone(),
            timing: match (info.duration, info.velocity) {
                (Some(d), _) => Timing::Duration(d),
                (None, Some(v)) => Timing::Velocity(v),
                (None, None) => Timing::Duration(DEFAULT_FOLLOW_DURATION),
            },
            ..reparam.clone()
        };
        out.push(Planned {
            info,
            kind: def.kind.name(),
            world,
            corners,
            to_parent: parent.inverse(),
            reparam,
            notes,
            timing_asked: b.timing_asked,
        });
    }
    Ok(out)
}

/// A binding's new keys, encoded, and what the report says of them.
struct Baked {
    info: BindingInfo,
    interpolation: Interpolation,
    encoded: [NewAccessor; 2],
}

/// Bakes every planned binding into its animation (on all cores; each result is encoded at once
/// and its track dropped, so that many movers hold their keys once).
///
/// # Errors
///
/// [`ErrorKind::Output`] when the duration or velocity the caller asked for would collapse a
/// motion to one key; otherwise as [`edit::place`].
pub(crate) fn apply(asset: &mut Asset, planned: Vec<Planned>) -> Result<Outcome, ErrorKind> {
    let mut outcome = Outcome::default();
    if planned.is_empty() {
        return Ok(outcome);
    }
    let results: Vec<Result<(FollowReport, Option<Baked>), ErrorKind>> = planned
        .into_par_iter()
        .map(|p| {
            let mut report = FollowReport {
                binding: p.info.clone(),
                kind: p.kind,
                status: Status::Skipped,
                message: None,
                reason: None,
                keys_out: None,
                t0_out: None,
                t1_out: None,
                path_length: None,
                speed_cv_after: None,
                arclen_error: None,
                corner_keys: None,
                notes: p.notes,
            };
            let start = p.info.start as f32;
            let result =
                reparameterize_path(&p.world, &p.corners, start, &p.reparam).and_then(|mut r| {
                    r.track = transform_track(&r.track, &p.to_parent).ok_or(Skip::OutOfRange)?;
                    Ok(r)
                });
            match result {
                Err(Skip::Collapsed) if p.timing_asked => Err(ErrorKind::Output(format!(
                    "{}: {}",
                    node_place(&asset.doc, p.info.mover),
                    p.reparam.collapse_message()
                ))),
                Err(skip) => {
                    report.reason = Some(Reason::from(skip));
                    report.message = Some(skip.to_string());
                    Ok((report, None))
                }
                Ok(r) => {
                    let t = &r.track;
                    report.status = Status::Baked;
                    report.keys_out = Some(t.len());
                    report.t0_out = Some(t.start());
                    report.t1_out = Some(t.end());
                    report.path_length = Some(r.length);
                    report.speed_cv_after = Some(r.speed_after.cv);
                    report.arclen_error = Some(r.arclen_error);
                    report.corner_keys = Some(r.corners);
                    let outputs = if t.interpolation() == Interpolation::CubicSpline {
                        let (a, v, b) = (t.in_tangents(), t.values(), t.out_tangents());
                        NewAccessor::vec3s((0..3 * t.len()).map(|i| [a, v, b][i % 3][i / 3]))
                    } else {
                        NewAccessor::vec3s(t.values().iter().copied())
                    };
                    let baked = Baked {
                        info: p.info,
                        interpolation: t.interpolation(),
                        encoded: [NewAccessor::times(t.times()), outputs],
                    };
                    Ok((report, Some(baked)))
                }
            }
        })
        .collect();
    let mut baked = Vec::new();
    for r in results {
        let (report, b) = r?;
        outcome.reports.push(report);
        baked.extend(b);
    }
    write(asset, baked, &mut outcome)?;
    Ok(outcome)
}

/// Writes the baked bindings' channels: into the named animation (created if missing), replacing
/// a channel that already moves the mover there.
fn write(asset: &mut Asset, baked: Vec<Baked>, outcome: &mut Outcome) -> Result<(), ErrorKind> {
    let mut requests = Vec::new();
    let mut candidates = BTreeSet::new();
    let mut rewritten = BTreeSet::new();
    let mut plan = Vec::new();
    let channels = animation::channels(&asset.doc)?;
    // Read once: the first translation channel of each (animation, node), the users of each
    // sampler, and the first animation of each name.
    let mut translation_of: BTreeMap<(usize, usize), &ChannelInfo> = BTreeMap::new();
    let mut users: BTreeMap<(usize, usize), usize> = BTreeMap::new();
    for c in &channels {
        *users.entry((c.animation, c.sampler)).or_default() += 1;
        if let (Some(n), Target::Translation) = (c.node, &c.target) {
            translation_of.entry((c.animation, n)).or_insert(c);
        }
    }
    let mut animation_named: BTreeMap<String, usize> = BTreeMap::new();
    for a in (0..asset.doc.len("animations")).rev() {
        if let Some(name) = asset.doc.name("animations", a) {
            animation_named.insert(name, a);
        }
    }
    for b in baked {
        let info = &b.info;
        let anim = match animation_named.get(&info.animation) {
            Some(&a) => a,
            None => {
                let a = asset.doc.push(
                    "animations",
                    json::object([
                        ("name", Value::from(info.animation.clone())),
                        ("channels", Value::Array(Vec::new())),
                        ("samplers", Value::Array(Vec::new())),
                    ]),
                );
                animation_named.insert(info.animation.clone(), a);
                a
            }
        };
        let existing = translation_of.get(&(anim, info.mover)).copied();
        // The old sampler is rewritten in place when nothing else uses it.
        let in_place = existing.filter(|c| users[&(anim, c.sampler)] == 1);
        if let Some(c) = in_place {
            candidates.insert(c.input);
            candidates.insert(c.output);
            rewritten.insert((anim, c.sampler));
        }
        plan.push((
            anim,
            existing.map(|c| (c.channel, c.sampler)),
            in_place.is_some(),
            info.mover,
            b.interpolation,
        ));
        requests.extend(b.encoded);
    }
    let placed = edit::place(asset, requests, &candidates, |a, s| {
        rewritten.contains(&(a, s))
    })?;
    outcome.notes.extend(placed.notes);
    for (n, (anim, existing, in_place, mover, interpolation)) in plan.into_iter().enumerate() {
        let (input, output) = (placed.indices[2 * n], placed.indices[2 * n + 1]);
        let interp = interpolation.as_gltf();
        let animation = asset.doc.item_mut("animations", anim).expect("exists");
        let sampler = json::object([
            ("input", Value::from(input as u64)),
            ("interpolation", Value::from(interp)),
            ("output", Value::from(output as u64)),
        ]);
        let channel = match existing {
            Some((c, s)) if in_place => {
                let old = json::item_mut(animation, "samplers", s).expect("exists");
                json::set(old, "input", Value::from(input as u64));
                json::set(old, "output", Value::from(output as u64));
                json::set(old, "interpolation", Value::from(interp));
                c
            }
            Some((c, _)) => {
                let samplers = json::array_mut(animation, "samplers");
                samplers.push(sampler);
                let s = samplers.len() - 1;
                let channels = json::array_mut(animation, "channels");
                json::set(&mut channels[c], "sampler", Value::from(s as u64));
                c
            }
            None => {
                let samplers = json::array_mut(animation, "samplers");
                samplers.push(sampler);
                let s = samplers.len() - 1;
                let channels = json::array_mut(animation, "channels");
                channels.push(json::object([
                    ("sampler", Value::from(s as u64)),
                    (
                        "target",
                        json::object([
                            ("node", Value::from(mover as u64)),
                            ("path", Value::from("translation")),
                        ]),
                    ),
                ]));
                channels.len() - 1
            }
        };
        outcome.generated.insert((anim, channel));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lines_chain_in_any_order() {
        // Segments 2-3, 0-1, 1-2 given out of order chain into 0-1-2-3.
        let (walk, closed) = chain_lines(&[2, 3, 0, 1, 1, 2]).unwrap();
        assert!(!closed);
        assert!(
            walk == vec![0, 1, 2, 3] || walk == vec![3, 2, 1, 0],
            "{walk:?}"
        );
        let (walk, closed) = chain_lines(&[0, 1, 1, 2, 2, 0]).unwrap();
        assert!(closed);
        assert_eq!(walk.len(), 3);
        assert!(chain_lines(&[0, 1, 2, 3]).is_err(), "two pieces");
        assert!(chain_lines(&[0, 1, 0, 2, 0, 3]).is_err(), "a branch");
    }

    #[test]
    fn names_order_by_their_trailing_number() {
        assert_eq!(trailing_number("curve point 12"), Some(12));
        assert_eq!(trailing_number("p7"), Some(7));
        assert_eq!(trailing_number("start"), None);
        assert_eq!("Rail=Camera".parse::<FollowSpec>().unwrap().mover, "Camera");
        assert!("Rail".parse::<FollowSpec>().is_err());
    }
}
