//! The `compare` animation: the original channels on the `(before)` nodes and the baked ones
//! on the `(after)` copies, so that any viewer plays both at once.
//!
//! Each source is one animation of the baked asset that holds a baked channel, with the input
//! animation it comes from (none for an animation the bake created, such as `follow_path`).
//! The input animation's channels are added as they are (their nodes are the `(before)` ones,
//! or nodes that were not copied). The baked animation's channels on copied nodes are added on
//! the copies: with the input's sampler when the data is the same, else with new accessors
//! holding the baked asset's keys; translation channels of a copied root are moved by the
//! offset, as its rest pose is.

use std::collections::{BTreeMap, BTreeSet};

use glam::DVec3;
use serde_json::Value;

use super::data;
use super::pairs::counterpart_channel;
use super::roots::Copied;
use crate::error::{Error, ErrorKind};
use crate::gltf::animation::{ChannelInfo, Target};
use crate::gltf::{Asset, json};
use crate::math::track::Interpolation;

/// The name of the animation that plays both copies.
pub const COMPARE_ANIMATION: &str = "compare";

/// One animation of the baked asset in the comparison, with the input animation it comes from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Source {
    pub before: Option<usize>,
    pub after: usize,
}

/// What a channel animates, to keep two sources from animating one thing (glTF allows one
/// channel per node and property in an animation).
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub(crate) enum Key {
    Before(String),
    After(String),
}

/// The node a channel's target names: `target.node`, or a `KHR_animation_pointer` pointer
/// `/nodes/N/…`.
fn target_node(channel: &Value) -> Option<usize> {
    let target = channel.get("target")?;
    if let Some(n) = json::index_field(target, "node") {
        return Some(n);
    }
    let pointer = pointer_of(target)?;
    pointer
        .strip_prefix("/nodes/")?
        .split('/')
        .next()?
        .parse()
        .ok()
}

fn pointer_of(target: &Value) -> Option<&str> {
    target
        .get("extensions")?
        .get("KHR_animation_pointer")?
        .get("pointer")?
        .as_str()
}

/// `node/path` (or the pointer) that a channel animates.
fn target_key(channel: &Value) -> String {
    let target = channel.get("target");
    match (
        target.and_then(|t| json::index_field(t, "node")),
        target.and_then(|t| t.get("path")).and_then(Value::as_str),
    ) {
        (Some(n), Some(p)) if p != "pointer" => format!("/nodes/{n}/{p}"),
        _ => target
            .and_then(pointer_of)
            .map_or_else(|| "?".to_string(), str::to_string),
    }
}

/// The channels of animation `index` of `asset`, as JSON.
fn channels_of(asset: &Asset, index: usize) -> Vec<Value> {
    asset
        .doc
        .item("animations", index)
        .map(|a| json::array(&a, "channels").to_vec())
        .unwrap_or_default()
}

/// The targets `source` animates, before and after.
pub(crate) fn keys_of(before: &Asset, after: &Asset, source: Source) -> BTreeSet<Key> {
    let mut out: BTreeSet<Key> = source
        .before
        .map(|b| channels_of(before, b))
        .unwrap_or_default()
        .iter()
        .map(|c| Key::Before(target_key(c)))
        .collect();
    out.extend(
        channels_of(after, source.after)
            .iter()
            .map(|c| Key::After(target_key(c))),
    );
    out
}

/// Builds the `compare` animation into `out` (the input with the copies added) from `sources`.
/// `roots` are the copied roots, whose translation channels move by `offset`.
///
/// # Errors
///
/// When an animation's data cannot be read (the error names the file it is in), or buffer 0 of
/// the input has no data for the new accessors.
pub(crate) fn build(
    out: &mut Asset,
    before: &Asset,
    after: &Asset,
    sources: &[Source],
    copied: &Copied,
    offset: DVec3,
) -> crate::Result<usize> {
    let in_before = |k: ErrorKind| Error::new(before.path(), k);
    let b_channels = before.channels()?;
    let a_channels = after.channels()?;
    let roots: BTreeSet<usize> = copied.roots.iter().map(|r| r.before).collect();
    let mut channels: Vec<Value> = Vec::new();
    let mut samplers: Vec<Value> = Vec::new();
    // Samplers already added: by the input's (animation, sampler), or by the new accessors.
    let mut by_input: BTreeMap<(usize, usize), usize> = BTreeMap::new();
    let mut by_data: BTreeMap<(usize, usize, &str), usize> = BTreeMap::new();
    // New accessors, by the baked asset's accessor index (and whether the offset is added).
    let mut new_inputs: BTreeMap<usize, usize> = BTreeMap::new();
    let mut new_outputs: BTreeMap<(usize, bool), usize> = BTreeMap::new();

    let mut reuse = |animation: usize, sampler: usize, samplers: &mut Vec<Value>| -> usize {
        *by_input.entry((animation, sampler)).or_insert_with(|| {
            let s = before
                .doc
                .item("animations", animation)
                .and_then(|a| json::array(&a, "samplers").get(sampler).cloned())
                .unwrap_or(Value::Null);
            samplers.push(s);
            samplers.len() - 1
        })
    };

    for source in sources {
        if let Some(b) = source.before {
            for (c, mut ch) in channels_of(before, b).into_iter().enumerate() {
                let info = b_channels
                    .iter()
                    .find(|i| i.animation == b && i.channel == c)
                    .expect("every channel is listed");
                let s = reuse(b, info.sampler, &mut samplers);
                json::set(&mut ch, "sampler", Value::from(s as u64));
                channels.push(ch);
            }
        }
        for (c, mut ch) in channels_of(after, source.after).into_iter().enumerate() {
            let Some(node) = target_node(&ch) else {
                continue;
            };
            let Some(&copy) = copied.copy_of.get(&node) else {
                continue;
            };
            let info = a_channels
                .iter()
                .find(|i| i.animation == source.after && i.channel == c)
                .expect("every channel is listed");
            let moved = roots.contains(&node) && info.target == Target::Translation;
            let original = counterpart_channel(&b_channels, source.before, info);
            let same = match original {
                Some(o) if !moved => before.channel_data(o)? == after.channel_data(info)?,
                _ => false,
            };
            let s = match original {
                Some(o) if same => reuse(o.animation, o.sampler, &mut samplers),
                _ => {
                    let key = (info.input, info.output, info.interpolation.as_gltf());
                    match by_data.get(&key) {
                        Some(&s) if !moved => s,
                        _ => {
                            let data = after.channel_data(info)?;
                            let input = match new_inputs.get(&info.input) {
                                Some(&i) => i,
                                None => {
                                    let i = data::times(out, &data.times).map_err(in_before)?;
                                    new_inputs.insert(info.input, i);
                                    i
                                }
                            };
                            let output = match new_outputs.get(&(info.output, moved)) {
                                Some(&o) => o,
                                None => {
                                    let values =
                                        shifted(&data.values, info, moved.then_some(offset));
                                    let o = data::floats(out, &values, data.components)
                                        .map_err(in_before)?;
                                    new_outputs.insert((info.output, moved), o);
                                    o
                                }
                            };
                            samplers.push(json::object([
                                ("input", Value::from(input as u64)),
                                ("interpolation", Value::from(info.interpolation.as_gltf())),
                                ("output", Value::from(output as u64)),
                            ]));
                            let s = samplers.len() - 1;
                            if !moved {
                                by_data.insert(key, s);
                            }
                            s
                        }
                    }
                }
            };
            json::set(&mut ch, "sampler", Value::from(s as u64));
            retarget(&mut ch, node, copy);
            channels.push(ch);
        }
    }
    let animation = json::object([
        ("name", Value::from(COMPARE_ANIMATION)),
        ("channels", Value::Array(channels)),
        ("samplers", Value::Array(samplers)),
    ]);
    Ok(out.doc.push("animations", animation))
}

/// The output values of a translation channel moved by `shift` (for CUBICSPLINE, the values
/// between the tangents), or as they are.
fn shifted(values: &[f32], info: &ChannelInfo, shift: Option<DVec3>) -> Vec<f32> {
    let Some(d) = shift else {
        return values.to_vec();
    };
    let d = d.as_vec3().to_array();
    let cubic = info.interpolation == Interpolation::CubicSpline;
    values
        .chunks_exact(3)
        .enumerate()
        .flat_map(|(i, v)| {
            let is_value = !cubic || i % 3 == 1;
            [0, 1, 2].map(|k| if is_value { v[k] + d[k] } else { v[k] })
        })
        .collect()
}

/// Points a channel at `copy` instead of `node` (its `target.node`, or the node in its
/// `KHR_animation_pointer` pointer).
fn retarget(channel: &mut Value, node: usize, copy: usize) {
    let Some(target) = channel.get_mut("target") else {
        return;
    };
    if json::index_field(target, "node").is_some() {
        json::set(target, "node", Value::from(copy as u64));
    }
    let pointer = target
        .get_mut("extensions")
        .and_then(|e| e.get_mut("KHR_animation_pointer"));
    if let Some(p) = pointer {
        let old = p.get("pointer").and_then(Value::as_str).map(str::to_string);
        if let Some(rest) = old
            .as_deref()
            .and_then(|s| s.strip_prefix(&format!("/nodes/{node}/")))
        {
            json::set(p, "pointer", Value::from(format!("/nodes/{copy}/{rest}")));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn targets_and_pointers() {
        let mut ch = json!({ "sampler": 0, "target": { "path": "pointer", "extensions": {
            "KHR_animation_pointer": { "pointer": "/nodes/3/translation" } } } });
        assert_eq!(target_node(&ch), Some(3));
        assert_eq!(target_key(&ch), "/nodes/3/translation");
        retarget(&mut ch, 3, 9);
        assert_eq!(
            ch["target"]["extensions"]["KHR_animation_pointer"]["pointer"],
            "/nodes/9/translation"
        );
        let mut ch = json!({ "sampler": 0, "target": { "node": 3, "path": "rotation" } });
        assert_eq!(target_key(&ch), "/nodes/3/rotation");
        retarget(&mut ch, 3, 9);
        assert_eq!(ch["target"]["node"], 9);
        assert_eq!(
            target_node(&json!({ "target": { "path": "pointer" } })),
            None
        );
    }
}
