//! Which channels a bake changed, paired with their originals as `plot` pairs them: by
//! animation (or its `.baked` copy), channel and node.

use crate::error::ErrorKind;
use crate::gltf::Asset;
use crate::gltf::animation::{ChannelInfo, Target};
use crate::gltf::names::animation_names;
use crate::math::track::Track;
use crate::ops::bake::baked_name;

/// A translation channel of the baked asset that differs from its original (or has none: a
/// mover along a spline).
#[derive(Clone, Debug)]
pub(crate) struct BakedPair {
    /// The baked channel.
    pub after: ChannelInfo,
    pub before_track: Option<Track>,
    pub after_track: Track,
    /// `animation / node`.
    pub title: String,
}

/// The animation of `before` that the animation `index` (named `name`) of a baked asset comes
/// from: the one whose `.baked` copy it is, else the one of the same name; an unnamed one pairs
/// with the unnamed animation at its index.
pub(crate) fn counterpart(
    before_names: &[Option<String>],
    name: Option<&str>,
    index: usize,
) -> Option<usize> {
    match name {
        Some(n) => before_names
            .iter()
            .enumerate()
            .position(|(a, b)| baked_name(b.as_deref(), a) == n)
            .or_else(|| before_names.iter().position(|b| b.as_deref() == Some(n))),
        None => (index < before_names.len() && before_names[index].is_none()).then_some(index),
    }
}

/// The channel of `before` that `ch` (of the baked asset) is the bake of: same channel index,
/// node and target, in the counterpart animation.
pub(crate) fn counterpart_channel<'a>(
    before: &'a [ChannelInfo],
    animation: Option<usize>,
    ch: &ChannelInfo,
) -> Option<&'a ChannelInfo> {
    let a = animation?;
    before.iter().find(|b| {
        b.animation == a && b.channel == ch.channel && b.node == ch.node && b.target == ch.target
    })
}

/// Every translation channel of `after` that differs from its counterpart in `before`, in
/// file order.
///
/// # Errors
///
/// When a channel of either asset cannot be read (the error names the asset's file).
pub(crate) fn baked_pairs(before: &Asset, after: &Asset) -> crate::Result<Vec<BakedPair>> {
    let b_channels = before.channels()?;
    let a_channels = after.channels()?;
    let b_names = animation_names(&before.doc);
    let mut out = Vec::new();
    for ch in a_channels
        .iter()
        .filter(|c| c.target == Target::Translation && c.node.is_some())
    {
        let anim = counterpart(&b_names, ch.animation_name.as_deref(), ch.animation);
        let original = counterpart_channel(&b_channels, anim, ch);
        let before_track = match original {
            Some(b) => {
                if before.channel_data(b)? == after.channel_data(ch)? {
                    continue;
                }
                Some(before.track(b)?)
            }
            None => None,
        };
        let after_track = after.track(ch)?;
        let anim_title = ch
            .animation_name
            .clone()
            .unwrap_or_else(|| format!("animation {}", ch.animation));
        let node = ch
            .node_name
            .clone()
            .or(ch.node.map(|n| format!("node {n}")))
            .unwrap_or_default();
        out.push(BakedPair {
            after: ch.clone(),
            before_track,
            after_track,
            title: format!("{anim_title} / {node}"),
        });
    }
    Ok(out)
}

/// Refuses a baked asset whose nodes are not those of the input (another scene, or nodes added
/// or removed), since the comparison puts the baked motion on copies of the input's nodes.
pub(crate) fn check_same_nodes(before: &Asset, after: &Asset) -> Result<(), ErrorKind> {
    let (nb, na) = (before.doc.len("nodes"), after.doc.len("nodes"));
    if nb != na {
        return Err(ErrorKind::Output(format!(
            "has {na} nodes and '{}' has {nb}: not the same scene",
            before.path().display()
        )));
    }
    for i in 0..nb {
        let (b, a) = (before.doc.name("nodes", i), after.doc.name("nodes", i));
        if b != a {
            return Err(ErrorKind::Output(format!(
                "node {i} is named {a:?} here and {b:?} in '{}': not the same scene",
                before.path().display()
            )));
        }
    }
    Ok(())
}
