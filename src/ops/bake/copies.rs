//! `--keep-original`: the baked channels go into copies of their animations, named
//! `<name>.baked`, and the originals are not touched, so a viewer shows before and after.

use std::collections::{BTreeMap, BTreeSet};

use serde_json::Value;

use super::resample::Groups;
use super::write::{Written, baked_interpolation, requests};
use crate::error::ErrorKind;
use crate::gltf::animation::ChannelInfo;
use crate::gltf::{Asset, edit, json, sampler};

/// The name `--keep-original` gives the baked copy of animation `index` named `name`:
/// `<name>.baked`, or `animation_<index>.baked` when it has no name.
pub(crate) fn baked_name(name: Option<&str>, index: usize) -> String {
    match name {
        Some(n) => format!("{n}.baked"),
        None => format!("animation_{index}.baked"),
    }
}

/// Adds, for every animation with a baked channel, a copy named `<name>.baked` in which the
/// baked channels use the new samplers; the originals are not touched.
///
/// # Errors
///
/// As [`edit::place`].
pub(super) fn write(
    asset: &mut Asset,
    channels: &[ChannelInfo],
    selected: &[bool],
    groups: &mut Groups,
) -> Result<Written, ErrorKind> {
    let (requests, slot) = requests(&mut groups.works);
    let placed = edit::place(asset, requests, &BTreeSet::new(), |_, _| false)?;
    let new_index: BTreeMap<(usize, usize), (usize, usize)> = groups
        .work_of
        .iter()
        .filter_map(|(&k, &w)| {
            slot[w].map(|n| (k, (placed.indices[2 * n], placed.indices[2 * n + 1])))
        })
        .collect();
    let animations: BTreeSet<usize> = new_index.keys().map(|k| k.0).collect();
    let index_of: BTreeMap<(usize, usize), usize> = channels
        .iter()
        .enumerate()
        .map(|(i, c)| ((c.animation, c.channel), i))
        .collect();
    let copy = Copier {
        channels,
        selected,
        groups,
        new_index: &new_index,
        index_of: &index_of,
    };
    let mut names = BTreeMap::new();
    for a in animations {
        let original = asset
            .doc
            .item("animations", a)
            .expect("exists")
            .into_owned();
        let name = baked_name(original.get("name").and_then(Value::as_str), a);
        asset.doc.push("animations", copy.of(a, &original, &name));
        names.insert(a, name);
    }
    Ok(Written { placed, names })
}

/// What copying an animation needs to know.
struct Copier<'a> {
    channels: &'a [ChannelInfo],
    selected: &'a [bool],
    groups: &'a Groups,
    /// `(animation, sampler)` of each baked sampler → its new input and output accessors.
    new_index: &'a BTreeMap<(usize, usize), (usize, usize)>,
    /// `(animation, channel)` → index into `channels`.
    index_of: &'a BTreeMap<(usize, usize), usize>,
}

impl Copier<'_> {
    /// The copy of animation `a` (`original`) named `name`: its channels in order, the baked
    /// ones with new samplers, the others with copies of their own (each sampler copied once).
    fn of(&self, a: usize, original: &Value, name: &str) -> Value {
        let mut copy = original.clone();
        json::set(&mut copy, "name", Value::from(name));
        let old_samplers = json::array(original, "samplers");
        let mut samplers: Vec<Value> = Vec::new();
        let mut copied: BTreeMap<usize, usize> = BTreeMap::new();
        let mut baked_sampler: BTreeMap<usize, usize> = BTreeMap::new();
        let mut new_channels = Vec::new();
        for (c, ch) in json::array(original, "channels").iter().enumerate() {
            let info = self.index_of[&(a, c)];
            let s = self.channels[info].sampler;
            let baked = self.selected[info] && self.new_index.contains_key(&(a, s));
            let index = if baked {
                *baked_sampler.entry(s).or_insert_with(|| {
                    let (input, output) = self.new_index[&(a, s)];
                    let work = &self.groups.works[self.groups.work_of[&(a, s)]];
                    let mut new = old_samplers[s].clone();
                    sampler::point(&mut new, input, output, baked_interpolation(work));
                    sampler::set_record(&mut new, work.record_value());
                    samplers.push(new);
                    samplers.len() - 1
                })
            } else {
                *copied.entry(s).or_insert_with(|| {
                    samplers.push(old_samplers[s].clone());
                    samplers.len() - 1
                })
            };
            let mut ch = ch.clone();
            json::set(&mut ch, "sampler", Value::from(index as u64));
            new_channels.push(ch);
        }
        json::set(&mut copy, "channels", Value::Array(new_channels));
        json::set(&mut copy, "samplers", Value::Array(samplers));
        copy
    }
}
