//! Orientation of a resampled motion: the rotation keys that turn a node to face along the
//! path it now moves on (for movers along splines and baked translation channels alike),
//! computed in world space and written in the node's parent space.

use glam::{DMat4, DQuat, DVec3, Vec4};
use serde::Serialize;

use crate::gltf::edit::NewAccessor;
use crate::math::arclen::ArclenTable;
use crate::math::curve::cubic::Side;
use crate::math::curve::path::Path;
use crate::math::frame::Axis;
use crate::math::frame::along::{MotionKey, MotionPoint, Orient, OrientOptions, orient};
use crate::math::reparam::{ReparamOptions, Reparameterized};

/// Most keys of a motion that is oriented: the frames of every key are held at once (about 200
/// bytes a key), so a longer motion keeps its rotation, and the report says why.
pub const MAX_ORIENTED_KEYS: usize = 1_000_000;

/// What orienting a motion did, as the report says it.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct OrientReport {
    /// `up` or `rmf`.
    pub mode: &'static str,
    /// The node's axis that faces forward (`+Z`, `-Z`, …).
    pub forward: &'static str,
    /// The node's axis that points up.
    pub up_axis: &'static str,
    /// Rotation keys written.
    pub keys: usize,
    /// Of those, keys between the translation's (where slerp would stray from the frames).
    pub added_keys: usize,
    /// Keys whose direction of motion came within 5° of the up vector, where the up axis is
    /// blended (it cannot stay in a vertical plane there).
    pub near_vertical_keys: usize,
    /// The largest angle, radians, between the slerp of the keys and the frames, at the
    /// points checked between keys (the turns at corners excepted).
    pub max_angle_between: f64,
    /// Whether the motion is a closed loop (in `rmf`, its seam's twist is spread over it).
    pub closed: bool,
    /// Why no rotation was written, when none was.
    pub skipped: Option<String>,
}

impl OrientReport {
    /// A line for the log: `rotation (up, +Z forward): 120 keys, 4 added, …`.
    pub fn summary(&self) -> String {
        if let Some(why) = &self.skipped {
            return format!("rotation ({}): not written: {why}", self.mode);
        }
        let mut s = format!(
            "rotation ({}, {} forward, {} up): {} keys, {} added between",
            self.mode, self.forward, self.up_axis, self.keys, self.added_keys
        );
        if self.near_vertical_keys > 0 {
            s.push_str(&format!(
                "; {} keys within 5° of vertical, up axis blended there",
                self.near_vertical_keys
            ));
        }
        s
    }
}

/// A motion's rotation keys, in the node's parent space, encoded, with their report.
pub(crate) struct Turned {
    /// `None` when the motion has more than [`MAX_ORIENTED_KEYS`] keys (the report says so).
    pub encoded: Option<[NewAccessor; 2]>,
    pub report: OrientReport,
}

/// How one motion is oriented: the path it was measured on and the map from that path's space
/// to the world; the node's parent's world rotation; the mode and the node's axes.
pub(crate) struct Orientation<'a> {
    pub path: &'a Path,
    /// The path's corners, increasing.
    pub corners: &'a [usize],
    pub to_world: DMat4,
    pub parent_world: DMat4,
    pub mode: Orient,
    pub forward: Axis,
    pub options: &'a OrientOptions,
}

/// The rotation keys of the motion `r` (resampled along `o.path` with `reparam`), or `None`
/// when the mode is `none`.
///
/// The forward axis is along the world-space direction of motion (the exact derivative of the
/// path at each key's arc-length position; at a corner, the direction arriving, and the turn
/// to the new one by the next key); keys are added where slerp would stray (see
/// [`orient`](crate::orient)). The world rotations are taken into the parent's space through
/// the inverse of the rotation of its world matrix (exact when the parent's chain has no
/// non-uniform scale), normalized and sign-continuous.
pub(crate) fn turn(
    o: &Orientation<'_>,
    r: &Reparameterized,
    reparam: &ReparamOptions,
) -> Option<Turned> {
    if o.mode == Orient::None {
        return None;
    }
    if r.track.len() > MAX_ORIENTED_KEYS {
        return Some(Turned {
            encoded: None,
            report: OrientReport {
                mode: o.mode.name(),
                forward: axis_name(o.forward),
                up_axis: axis_name(o.options.up_axis),
                keys: 0,
                added_keys: 0,
                near_vertical_keys: 0,
                max_angle_between: 0.0,
                closed: false,
                skipped: Some(format!(
                    "the motion has {} keys, more than the {MAX_ORIENTED_KEYS} that are oriented \
                     (lower --fps)",
                    r.track.len()
                )),
            },
        });
    }
    let table = ArclenTable::new(o.path, reparam.method, reparam.accuracy);
    let track = &r.track;
    let t0 = f64::from(track.start());
    let duration = f64::from(track.end()) - t0;
    let length = table.length();
    let world = |u: f64, side: Side| -> MotionPoint {
        let d = o.path.unit_tangent(u, side).unwrap_or(DVec3::Z);
        MotionPoint {
            position: o.to_world.transform_point3(o.path.eval(u)),
            tangent: o
                .to_world
                .transform_vector3(d)
                .try_normalize()
                .unwrap_or(DVec3::Z),
        }
    };
    let at = |t: f64| {
        let tau = ((t - t0) / duration).clamp(0.0, 1.0);
        let u = table.inv_arclen(reparam.speed.eval(tau) * length);
        world(u, Side::After)
    };
    let last = track.len() - 1;
    let keys: Vec<MotionKey> = track
        .times()
        .iter()
        .zip(&r.params)
        .enumerate()
        .map(|(i, (&time, &u))| {
            let corner =
                i < last && u.fract() == 0.0 && o.corners.binary_search(&(u as usize)).is_ok();
            let side = if corner || i == last {
                Side::Before
            } else {
                Side::After
            };
            MotionKey {
                time,
                point: world(u, side),
                corner,
            }
        })
        .collect();
    let closed = is_closed(o.path, &o.to_world);
    let options = OrientOptions {
        mode: o.mode,
        ..o.options.clone()
    };
    let oriented = orient(&keys, closed, &at, o.forward, &options)?;
    let (_, parent_rotation, _) = o.parent_world.to_scale_rotation_translation();
    let to_parent = parent_rotation.normalize().inverse();
    let mut previous: Option<DQuat> = None;
    let rotations: Vec<Vec4> = oriented
        .rotations
        .iter()
        .map(|&q| {
            let mut q = (to_parent * q).normalize();
            if previous.is_some_and(|p| p.dot(q) < 0.0) {
                q = -q;
            }
            previous = Some(q);
            Vec4::from(q.as_quat().normalize())
        })
        .collect();
    let report = OrientReport {
        mode: o.mode.name(),
        forward: axis_name(o.forward),
        up_axis: axis_name(o.options.up_axis),
        keys: oriented.times.len(),
        added_keys: oriented.added,
        near_vertical_keys: oriented.blended,
        max_angle_between: oriented.between,
        closed,
        skipped: None,
    };
    Some(Turned {
        encoded: Some([
            NewAccessor::times(&oriented.times),
            NewAccessor::vec4s(rotations.into_iter()),
        ]),
        report,
    })
}

/// Whether `path` (mapped by `m`) ends where it starts, in the same direction.
fn is_closed(path: &Path, m: &DMat4) -> bool {
    let (a, b) = (path.eval(0.0), path.eval(path.end()));
    let scale = path.length_bound().max(f64::MIN_POSITIVE);
    let same_place = m.transform_vector3(b - a).length() <= 1e-9 * scale;
    let same_way = match (
        path.unit_tangent(0.0, Side::After),
        path.unit_tangent(path.end(), Side::Before),
    ) {
        (Some(s), Some(e)) => s.dot(e) > 1.0 - 1e-9,
        _ => false,
    };
    same_place && same_way
}

/// `+Z`, `-Y`, … as the settings spell them.
fn axis_name(a: Axis) -> &'static str {
    match a {
        Axis::PosX => "+X",
        Axis::NegX => "-X",
        Axis::PosY => "+Y",
        Axis::NegY => "-Y",
        Axis::PosZ => "+Z",
        Axis::NegZ => "-Z",
    }
}
