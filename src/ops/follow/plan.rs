//! Planning the bindings: each one's path in world space, its corners, the mover's parent
//! transform and how it is resampled, with nothing resampled yet, so that the bake can bound its
//! output first.

use std::collections::BTreeSet;

use glam::DMat4;

use super::transform::transform_path;
use super::{Binding, BindingInfo, DEFAULT_FOLLOW_DURATION, FollowOverrides, FollowSpec, bindings};
use crate::error::ErrorKind;
use crate::gltf::Asset;
use crate::gltf::animation::{self, Target};
use crate::gltf::cache::AccessorCache;
use crate::gltf::document::Document;
use crate::gltf::names::node_place;
use crate::gltf::scene::Hierarchy;
use crate::gltf::spline::spline_of;
use crate::math::curve::cubic::Cubic;
use crate::math::curve::path::Path;
use crate::math::frame::Axis;
use crate::math::frame::along::{Orient, OrientOptions};
use crate::math::reparam::{OutputInterpolation, ReparamOptions, Timing, key_bound};
use crate::math::speed::SpeedCurve;

/// Most animated nodes named in the notes of one binding; more are counted.
const MAX_NOTED: usize = 8;

/// A binding ready to be baked: its path in world space and how to resample it, with nothing
/// resampled yet (so that the bake can bound its output first).
pub(crate) struct Planned {
    pub(super) info: BindingInfo,
    pub(super) kind: &'static str,
    pub(super) world: Path,
    pub(super) corners: Vec<usize>,
    /// The inverse of the mover's parent's world matrix.
    pub(super) to_parent: DMat4,
    pub(super) reparam: ReparamOptions,
    pub(super) notes: Vec<String>,
    /// Whether the duration or velocity is the caller's (an override), not the file's.
    pub(super) timing_asked: bool,
    /// The mover's parent's world matrix.
    pub(super) parent_world: DMat4,
    /// How the mover turns along the path (its binding's mode, the bake's other settings).
    pub(super) orient: OrientOptions,
    /// The mover's own forward axis.
    pub(super) forward: Axis,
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
        place(doc, &self.info)
    }

    /// Whether the mover is turned along the path (it gets a rotation channel too).
    pub(crate) fn orients(&self) -> bool {
        self.orient.mode != Orient::None
    }

    /// Segments of the path in world space.
    pub(crate) fn segments(&self) -> usize {
        self.world.segment_count()
    }

    /// The most keys the bake of this binding writes, and the bytes each takes (see
    /// [`key_bound`]; with a velocity, the duration from an upper bound of the length).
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

/// Resolves every binding (see [`bindings()`]): spline, world-space path, parent transform,
/// settings (`reparam`, with each binding's speed curve and timing).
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
    orient: &OrientOptions,
) -> Result<Vec<Planned>, ErrorKind> {
    let bindings = bindings(asset, cli, overrides)?;
    if bindings.is_empty() {
        return Ok(Vec::new());
    }
    let hierarchy = Hierarchy::new(&asset.doc)?;
    let animated_above = hierarchy.nearest_marked(&animated_nodes(asset)?);
    let cache = AccessorCache::new(asset.reader(), []);
    bindings
        .into_iter()
        .map(|b| {
            plan_one(
                asset,
                &cache,
                &hierarchy,
                &animated_above,
                b,
                reparam,
                orient,
            )
        })
        .collect()
}

/// The nodes whose translation, rotation or scale is animated.
fn animated_nodes(asset: &Asset) -> Result<Vec<bool>, ErrorKind> {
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
    Ok(animated)
}

/// One binding, planned.
fn plan_one(
    asset: &Asset,
    cache: &AccessorCache<'_>,
    hierarchy: &Hierarchy,
    animated_above: &[Option<usize>],
    b: Binding,
    reparam: &ReparamOptions,
    orient: &OrientOptions,
) -> Result<Planned, ErrorKind> {
    let info = b.info;
    let fail = |p: String| ErrorKind::Spline {
        place: place(&asset.doc, &info),
        problem: p,
    };
    if hierarchy.is_ancestor_or_self(info.mover, info.path) {
        return Err(fail(
            "the mover is the path node or one of its ancestors, so it would move its own path"
                .into(),
        ));
    }
    let def = spline_of(asset, cache, info.path)?
        .ok_or_else(|| fail("the path node has no extras.path and draws no lines".into()))?;
    let local = def.path().map_err(&fail)?;
    let parent = hierarchy.parent_world(info.mover);
    if !(parent.determinant().abs() > 0.0) || !parent.is_finite() {
        return Err(fail(
            "the mover's parent transform cannot be inverted (a zero scale?)".into(),
        ));
    }
    let world = transform_path(&local, &hierarchy.world(info.path));
    let corners = world.corners();
    let notes = rest_pose_notes(
        &asset.doc,
        hierarchy,
        animated_above,
        [Some(info.path), hierarchy.parent(info.mover)],
    );
    let reparam = ReparamOptions {
        speed: b.speed,
        timing: match (info.duration, info.velocity) {
            (Some(d), _) => Timing::Duration(d),
            (None, Some(v)) => Timing::Velocity(v),
            (None, None) => Timing::Duration(DEFAULT_FOLLOW_DURATION),
        },
        ..reparam.clone()
    };
    let camera = asset
        .doc
        .item("nodes", info.mover)
        .is_some_and(|n| n.get("camera").is_some());
    let orient = OrientOptions {
        mode: Orient::parse(info.orient).unwrap_or_default(),
        ..orient.clone()
    };
    Ok(Planned {
        forward: orient.forward_of(camera),
        orient,
        parent_world: parent,
        kind: def.kind.name(),
        world,
        corners,
        to_parent: parent.inverse(),
        reparam,
        notes,
        timing_asked: b.timing_asked,
        info,
    })
}

/// `node 3 ("Cam") following node 0 ("Rail")`.
fn place(doc: &Document, info: &BindingInfo) -> String {
    format!(
        "{} following {}",
        node_place(doc, info.mover),
        node_place(doc, info.path)
    )
}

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
