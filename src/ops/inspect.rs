//! Listing the motion paths of an asset with their length and speed.

use serde::Serialize;

use crate::error::{Error, Result};
use crate::gltf::Asset;
use crate::gltf::animation::{self, Target};
use crate::gltf::scene;
use crate::gltf::spline;
use crate::gltf::tracks::tracks_by_source;
use crate::math::arclen::{ArclenTable, DEFAULT_ACCURACY, Method};
use crate::math::reparam::below_precision;
use crate::math::track::SpeedStats;
use crate::ops::follow::{self, BindingInfo};
use crate::ops::record::{Record, Records};
use crate::ops::series;

/// One motion path (a translation channel) as `arcbake inspect` shows it.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PathInfo {
    /// Animation index.
    pub animation: usize,
    /// Animation name, if any.
    pub animation_name: Option<String>,
    /// Channel index within the animation.
    pub channel: usize,
    /// Target node index.
    pub node: Option<usize>,
    /// Target node name, if any.
    pub node_name: Option<String>,
    /// Sampler interpolation (`STEP`, `LINEAR`, `CUBICSPLINE`).
    pub interpolation: String,
    /// Number of keys.
    pub keys: usize,
    /// First key time, seconds.
    pub t0: f32,
    /// Last key time, seconds.
    pub t1: f32,
    /// Arc length of the path in scene units (for STEP, of the polyline through the keys).
    pub length: f64,
    /// Speed over time, scene units per second (all zero for STEP, which never moves smoothly).
    pub speed: SpeedStats,
    /// The record of the bake that wrote its sampler (`extras.arcbake`), if it has one.
    pub record: Option<Record>,
    /// Whether the keys span less than 1024 `f32` steps of their coordinates: rounding noise
    /// (a bone that does not really move), whose length and speed mean nothing; `bake` skips
    /// such a channel as `below-precision`.
    pub noise: bool,
    /// Whether its node is a joint of a skin: `bake` leaves such a translation as it is
    /// (`skin-joint`) unless `--node` names the joint.
    pub skin_joint: bool,
    /// The holds of the path: `(start, end)` times, seconds, of every stretch where it stands
    /// still for a positive time (what `--holds` pins, keeps or drops).
    pub holds: Vec<(f32, f32)>,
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

/// What `arcbake inspect` shows: the motion paths, the spline nodes and the bindings.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Inspection {
    /// Every translation channel.
    pub paths: Vec<PathInfo>,
    /// Every spline node.
    pub splines: Vec<SplineInfo>,
    /// Every mover bound to a spline node by its `extras.follow_path`.
    pub bindings: Vec<BindingInfo>,
}

/// Every translation channel of `asset` with its path length and speed statistics, every
/// spline node with its kind, points and length, and every binding.
///
/// # Errors
///
/// An [`Error`] naming the asset's file when an animation, a spline node or a binding is
/// malformed, or a translation channel's data cannot be read.
pub fn inspect(asset: &Asset) -> Result<Inspection> {
    let fail = |kind| Error::new(asset.path(), kind);
    let mut splines = Vec::new();
    for (node, def) in spline::splines(asset).map_err(fail)? {
        let length = def
            .path()
            .map(|p| ArclenTable::new(&p, Method::Gauss, DEFAULT_ACCURACY).length())
            .map_err(|problem| {
                fail(crate::error::ErrorKind::Spline {
                    place: format!("node {node}"),
                    problem,
                })
            })?;
        splines.push(SplineInfo {
            node,
            node_name: asset.doc.name("nodes", node),
            source: def.source,
            kind: def.kind.name(),
            points: def.points.len(),
            closed: def.closed,
            length,
        });
    }
    let bindings = follow::bindings(asset, &[], &Default::default())
        .map_err(fail)?
        .into_iter()
        .map(|b| b.info)
        .collect();
    Ok(Inspection {
        paths: motion_paths(asset)?,
        splines,
        bindings,
    })
}

fn motion_paths(asset: &Asset) -> Result<Vec<PathInfo>> {
    let fail = |kind| Error::new(asset.path(), kind);
    let channels = animation::channels(&asset.doc).map_err(fail)?;
    let translation: Vec<_> = channels
        .iter()
        .filter(|c| c.target == Target::Translation)
        .collect();
    let joints = scene::skin_joints(&asset.doc);
    let records = Records::of(asset);
    let mut out: Vec<Option<PathInfo>> = vec![None; translation.len()];
    // Samplers that read the same data are measured once.
    tracks_by_source(asset, &translation, |track, users| {
        // Key times are f32, so the round trip through f64 is exact.
        let holds: Vec<(f32, f32)> = series::holds(track)
            .into_iter()
            .map(|(a, b)| (a as f32, b as f32))
            .collect();
        let length = if track.is_still() {
            0.0
        } else {
            ArclenTable::new(&track.path(), Method::Gauss, DEFAULT_ACCURACY).length()
        };
        let speed = track.speed_stats();
        for &i in users {
            let ch = translation[i];
            out[i] = Some(PathInfo {
                animation: ch.animation,
                animation_name: ch.animation_name.clone(),
                channel: ch.channel,
                node: ch.node,
                node_name: ch.node_name.clone(),
                interpolation: ch.interpolation.as_gltf().to_string(),
                keys: track.len(),
                t0: track.start(),
                t1: track.end(),
                length,
                speed,
                record: records.get(ch).cloned(),
                noise: !track.is_still() && below_precision(track.values()),
                skin_joint: ch
                    .node
                    .is_some_and(|n| joints.get(n).copied().unwrap_or(false)),
                holds: holds.clone(),
            });
        }
        Ok(())
    })
    .map_err(fail)?;
    Ok(out.into_iter().flatten().collect())
}
