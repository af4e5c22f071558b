//! Heading arrows on the path panel: where a node faces along its motion, from the rotation
//! channel written beside its translation (`--orient`), at a few equal time steps.

use glam::{DQuat, DVec3};

use crate::error::Result;
use crate::gltf::Asset;
use crate::gltf::animation::{ChannelInfo, Target};
use crate::math::track::{Interpolation, Track};

/// Arrows drawn on one path.
pub(super) const ARROWS: usize = 7;

/// `(position, unit heading)` at [`ARROWS`] equal time steps of `track` (the translation `ch`
/// of `asset`), from the node's LINEAR rotation channel in the same animation: its forward axis
/// (`-Z` for a node with a camera, else `+Z`), in the translation's space (the parent's).
/// Empty when the node has no such channel.
///
/// # Errors
///
/// When the rotation channel's data cannot be read.
pub(super) fn headings(
    asset: &Asset,
    channels: &[ChannelInfo],
    ch: &ChannelInfo,
    track: &Track,
) -> Result<Vec<(DVec3, DVec3)>> {
    let Some(node) = ch.node else {
        return Ok(Vec::new());
    };
    let Some(rot) = channels.iter().find(|c| {
        c.animation == ch.animation
            && c.node == Some(node)
            && c.target == Target::Rotation
            && c.interpolation == Interpolation::Linear
    }) else {
        return Ok(Vec::new());
    };
    let data = asset.channel_data(rot)?;
    if data.components != 4 || data.times.is_empty() || data.values.len() != 4 * data.times.len() {
        return Ok(Vec::new());
    }
    let keys: Vec<DQuat> = data
        .values
        .chunks_exact(4)
        .map(|q| DQuat::from_xyzw(q[0].into(), q[1].into(), q[2].into(), q[3].into()).normalize())
        .collect();
    let camera = asset
        .doc
        .item("nodes", node)
        .is_some_and(|n| n.get("camera").is_some());
    let forward = if camera { DVec3::NEG_Z } else { DVec3::Z };
    let (t0, t1) = (f64::from(track.start()), f64::from(track.end()));
    Ok((0..ARROWS)
        .map(|i| {
            let t = t0 + (t1 - t0) * i as f64 / (ARROWS - 1) as f64;
            let q = played(&data.times, &keys, t);
            (track.sample(t as f32).as_dvec3(), q * forward)
        })
        .collect())
}

/// The rotation at `t` of LINEAR keys (slerp, held before the first and after the last).
fn played(times: &[f32], keys: &[DQuat], t: f64) -> DQuat {
    let i = times.partition_point(|&k| f64::from(k) <= t);
    if i == 0 || times.len() == 1 {
        return keys[0];
    }
    if i == times.len() {
        return keys[i - 1];
    }
    let (a, b) = (f64::from(times[i - 1]), f64::from(times[i]));
    keys[i - 1].slerp(keys[i], ((t - a) / (b - a)).clamp(0.0, 1.0))
}
