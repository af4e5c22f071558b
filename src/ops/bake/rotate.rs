//! `--orient` on baked translation channels: each baked node gets a rotation channel that turns
//! it to face along its new motion, in the animation its translation was written to (replacing
//! the node's rotation channel there, or added).
//!
//! The direction of motion is the exact derivative of the channel's own path (in its parent's
//! space), taken to world space through the parent's world matrix (rest pose); the rotation is
//! written back in the parent's space (see [`turn`]).

use std::collections::{BTreeMap, BTreeSet};

use serde_json::Value;

use crate::error::ErrorKind;
use crate::gltf::animation::{self, ChannelInfo, Target};
use crate::gltf::names::{Names, node_place};
use crate::gltf::scene::Hierarchy;
use crate::gltf::{Asset, edit, json, sampler};
use crate::math::frame::Axis;
use crate::math::frame::along::{Orient, OrientOptions};
use crate::math::reparam::{ReparamOptions, Reparameterized};
use crate::math::track::{Interpolation, Track};
use crate::ops::orient::{OrientReport, Orientation, Turned, turn};

/// A node whose baked translation is to be turned along: where it is and how it faces.
#[derive(Clone, Debug)]
pub(super) struct Mover {
    /// The animation of the baked channel.
    pub animation: usize,
    pub node: usize,
    parent_world: glam::DMat4,
    forward: Axis,
}

/// The rotation of one baked node, to be written.
pub(super) struct Turn {
    pub animation: usize,
    pub node: usize,
    pub encoded: Option<[edit::NewAccessor; 2]>,
    pub report: OrientReport,
}

/// For every `(animation, sampler)` of a selected translation channel on a node, the nodes it
/// moves there (when `options` orients; else nothing).
///
/// # Errors
///
/// As [`Hierarchy::new`].
pub(super) fn targets(
    asset: &Asset,
    channels: &[ChannelInfo],
    selected: &[bool],
    options: &OrientOptions,
) -> Result<BTreeMap<(usize, usize), Vec<Mover>>, ErrorKind> {
    let mut out: BTreeMap<(usize, usize), Vec<Mover>> = BTreeMap::new();
    if options.mode == Orient::None {
        return Ok(out);
    }
    let hierarchy = Hierarchy::new(&asset.doc)?;
    for (c, &sel) in channels.iter().zip(selected) {
        let (true, Some(node), Target::Translation) = (sel, c.node, &c.target) else {
            continue;
        };
        let camera = asset
            .doc
            .item("nodes", node)
            .is_some_and(|n| n.get("camera").is_some());
        out.entry((c.animation, c.sampler))
            .or_default()
            .push(Mover {
                animation: c.animation,
                node,
                parent_world: hierarchy.parent_world(node),
                forward: options.forward_of(camera),
            });
    }
    Ok(out)
}

/// The rotations of the nodes `targets` moved by the resampled `r` of `track`.
pub(super) fn turns(
    targets: &[Mover],
    track: &Track,
    r: &Reparameterized,
    reparam: &ReparamOptions,
    options: &OrientOptions,
) -> Vec<Turn> {
    if targets.is_empty() {
        return Vec::new();
    }
    let path = track.path();
    let corners = track.corner_keys(&path);
    targets
        .iter()
        .filter_map(|t| {
            let o = Orientation {
                path: &path,
                corners: &corners,
                to_world: t.parent_world,
                parent_world: t.parent_world,
                mode: options.mode,
                forward: t.forward,
                options,
            };
            turn(&o, r, reparam).map(|Turned { encoded, report }| Turn {
                animation: t.animation,
                node: t.node,
                encoded,
                report,
            })
        })
        .collect()
}

/// Writes the rotation channels of `turns`, each into the animation its translation went to
/// (`names`: the `.baked` copy's name when it is not the original), replacing the node's
/// rotation channel there (its sampler rewritten in place when nothing else uses it) or added.
///
/// # Errors
///
/// As [`edit::place`].
pub(super) fn write(
    asset: &mut Asset,
    turns: Vec<&mut Turn>,
    names: &BTreeMap<usize, String>,
) -> Result<edit::Placed, ErrorKind> {
    if turns.is_empty() {
        return Ok(edit::Placed::default());
    }
    let channels = animation::channels(&asset.doc)?;
    let mut users: BTreeMap<(usize, usize), usize> = BTreeMap::new();
    let mut rotation_of: BTreeMap<(usize, usize), &ChannelInfo> = BTreeMap::new();
    for c in &channels {
        *users.entry((c.animation, c.sampler)).or_default() += 1;
        if let (Some(n), Target::Rotation) = (c.node, &c.target) {
            rotation_of.entry((c.animation, n)).or_insert(c);
        }
    }
    let animations = Names::animations(&asset.doc);
    let mut requests = Vec::new();
    let mut slots = Vec::new();
    let mut candidates = BTreeSet::new();
    let mut rewritten = BTreeSet::new();
    let mut notes = Vec::new();
    for t in turns {
        let Some(encoded) = t.encoded.take() else {
            continue;
        };
        let animation = names
            .get(&t.animation)
            .and_then(|n| animations.first_named(n))
            .unwrap_or(t.animation);
        let existing = rotation_of.get(&(animation, t.node)).copied();
        if let Some(c) = existing {
            notes.push(format!(
                "{}: its rotation channel {} in {} was replaced by its orientation along the path",
                node_place(&asset.doc, t.node),
                c.channel,
                c.animation_name
                    .as_deref()
                    .map_or(format!("animation {animation}"), |n| format!("'{n}'")),
            ));
        }
        let in_place = existing.filter(|c| users[&(animation, c.sampler)] == 1);
        if let Some(c) = in_place {
            candidates.insert(c.input);
            candidates.insert(c.output);
            rewritten.insert((animation, c.sampler));
        }
        slots.push((
            animation,
            t.node,
            existing.map(|c| (c.channel, c.sampler)),
            in_place.is_some(),
        ));
        requests.extend(encoded);
    }
    let mut placed = edit::place(asset, requests, &candidates, |a, s| {
        rewritten.contains(&(a, s))
    })?;
    placed.notes.splice(0..0, notes);
    for (n, (animation, node, existing, in_place)) in slots.into_iter().enumerate() {
        let (input, output) = (placed.indices[2 * n], placed.indices[2 * n + 1]);
        let anim = asset.doc.item_mut("animations", animation).expect("exists");
        match existing {
            Some((_, s)) if in_place => {
                let old = json::item_mut(anim, "samplers", s).expect("exists");
                sampler::point(old, input, output, Interpolation::Linear);
            }
            Some((c, _)) => {
                let samplers = json::array_mut(anim, "samplers");
                samplers.push(sampler::new(input, output, Interpolation::Linear));
                let s = samplers.len() - 1;
                let chans = json::array_mut(anim, "channels");
                json::set(&mut chans[c], "sampler", Value::from(s as u64));
            }
            None => {
                let samplers = json::array_mut(anim, "samplers");
                samplers.push(sampler::new(input, output, Interpolation::Linear));
                let s = samplers.len() - 1;
                json::array_mut(anim, "channels").push(sampler::rotation_channel(s, node));
            }
        }
    }
    Ok(placed)
}
