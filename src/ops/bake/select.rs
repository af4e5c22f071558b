//! Which channels a bake resamples: the translation channels that pass the `--animation` and
//! `--node` filters.

use std::collections::{BTreeSet, HashSet};

use super::BakeOptions;
use crate::error::ErrorKind;
use crate::gltf::animation::{ChannelInfo, Target};
use crate::gltf::document::Document;
use crate::gltf::names::Names;
use crate::gltf::scene;

/// Which of `channels` pass the filters and are translation channels. Unless `strict`, a filter
/// that matches nothing is not an error.
///
/// # Errors
///
/// [`ErrorKind::Filter`] for a filter that matches nothing, when `strict`.
pub(super) fn select(
    doc: &Document,
    channels: &[ChannelInfo],
    options: &BakeOptions,
    strict: bool,
) -> Result<Vec<bool>, ErrorKind> {
    let animations = resolve(&Names::animations(doc), &options.animations, strict)?;
    let nodes = resolve(&Names::nodes(doc), &options.nodes, strict)?;
    Ok(channels
        .iter()
        .map(|ch| {
            ch.target == Target::Translation
                && animations
                    .as_ref()
                    .is_none_or(|a| a.contains(&ch.animation))
                && nodes
                    .as_ref()
                    .is_none_or(|n| ch.node.is_some_and(|node| n.contains(&node)))
        })
        .collect())
}

/// [`select`] once the movers along splines are written: strict, and without the channels
/// they wrote (`generated`, `(animation, channel)`), which are new motion, not to be re-timed.
///
/// # Errors
///
/// As [`select`].
pub(super) fn after_bindings(
    doc: &Document,
    channels: &[ChannelInfo],
    options: &BakeOptions,
    generated: &BTreeSet<(usize, usize)>,
) -> Result<Vec<bool>, ErrorKind> {
    let mut selected = select(doc, channels, options, true)?;
    for (ch, sel) in channels.iter().zip(selected.iter_mut()) {
        if generated.contains(&(ch.animation, ch.channel)) {
            *sel = false;
        }
    }
    Ok(selected)
}

/// The nodes `--node` names (none without the filter).
pub(super) fn named_nodes(doc: &Document, options: &BakeOptions) -> BTreeSet<usize> {
    resolve(&Names::nodes(doc), &options.nodes, false)
        .ok()
        .flatten()
        .unwrap_or_default()
}

/// Takes the translation channels of skin joints out of `selected`, unless `--node` names the
/// joint (`named`): a joint's translation is part of a skeleton's pose, not a path to move along
/// at its own speed. Returns which channels were taken out.
pub(super) fn skin_joints(
    doc: &Document,
    channels: &[ChannelInfo],
    selected: &mut [bool],
    named: &BTreeSet<usize>,
) -> Vec<bool> {
    let joints = scene::skin_joints(doc);
    channels
        .iter()
        .zip(selected.iter_mut())
        .map(|(ch, sel)| {
            let joint = ch
                .node
                .is_some_and(|n| joints.get(n).copied().unwrap_or(false) && !named.contains(&n));
            let out = *sel && joint;
            if out {
                *sel = false;
            }
            out
        })
        .collect()
}

/// The `(animation, sampler)` of every selected channel.
pub(super) fn used_samplers(
    channels: &[ChannelInfo],
    selected: &[bool],
) -> HashSet<(usize, usize)> {
    channels
        .iter()
        .zip(selected)
        .filter(|(_, s)| **s)
        .map(|(c, _)| (c.animation, c.sampler))
        .collect()
}

/// The indices named by `filters` (every element of that name, or the one of that index when
/// none has it, see [`Names::all`]); `None` when there are no filters. Unless `strict`, a filter
/// that matches nothing is left out.
fn resolve(
    names: &Names,
    filters: &[String],
    strict: bool,
) -> Result<Option<BTreeSet<usize>>, ErrorKind> {
    if filters.is_empty() {
        return Ok(None);
    }
    let mut out = BTreeSet::new();
    for f in filters {
        let found = names.all(f);
        if found.is_empty() && strict {
            return Err(ErrorKind::Filter(names.unknown(f)));
        }
        out.extend(found);
    }
    Ok(Some(out))
}
