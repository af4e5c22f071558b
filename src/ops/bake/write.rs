//! Writing the baked samplers in place: each rewritten to its new accessors, or, where a
//! sampler is shared with a channel that is not baked, a new sampler for the baked channels
//! (the shared one is never modified for the others). Samplers of one source all point at its
//! one pair of new accessors.

use std::collections::{BTreeMap, BTreeSet};

use serde_json::Value;

use super::resample::{Groups, Work, parse_record};
use crate::error::ErrorKind;
use crate::gltf::animation::{ChannelInfo, animation_place};
use crate::gltf::edit::{self, NewAccessor};
use crate::gltf::{Asset, json, sampler};
use crate::math::track::Interpolation;

/// What writing did: where the data went, and the name of the animation each animation's baked
/// channels were written to when it is not their own (the `.baked` copies).
pub(super) struct Written {
    pub placed: edit::Placed,
    pub names: BTreeMap<usize, String>,
}

/// Rewrites the baked samplers (or gives baked channels new samplers where a sampler is shared
/// with a channel that is not baked).
///
/// # Errors
///
/// As [`edit::place`].
pub(super) fn in_place(
    asset: &mut Asset,
    channels: &[ChannelInfo],
    selected: &[bool],
    groups: &mut Groups,
) -> Result<Written, ErrorKind> {
    let (in_place, new_for) = sharing(channels, selected, groups);
    let (requests, slot) = requests(&mut groups.works);
    let candidates: BTreeSet<usize> = in_place
        .iter()
        .flat_map(|k| {
            let info = &channels[groups.works[groups.work_of[k]].channel];
            [info.input, info.output]
        })
        .collect();
    let placed = edit::place(asset, requests, &candidates, |a, s| {
        in_place.contains(&(a, s))
    })?;
    // Samplers left to write per work: the last one takes the record rather than a copy (with
    // many channels, the records would otherwise be held twice).
    let mut left = vec![0usize; groups.works.len()];
    for &w in groups.work_of.values() {
        left[w] += 1;
    }
    let mut record_of = |works: &mut [Work], w: usize| {
        left[w] -= 1;
        let record = if left[w] == 0 {
            works[w].record.take()
        } else {
            works[w].record.clone()
        };
        record.as_deref().map(parse_record)
    };
    // Each baked sampler rewritten in place, one animation at a time and one sampler at a
    // time: an animation of many samplers is never one value tree.
    let mut by_animation: BTreeMap<usize, Vec<(usize, usize)>> = BTreeMap::new();
    for (key, &w) in &groups.work_of {
        if slot[w].is_some() && in_place.contains(key) {
            by_animation.entry(key.0).or_default().push((key.1, w));
        }
    }
    for (a, list) in &by_animation {
        let indices: Vec<usize> = list.iter().map(|&(s, _)| s).collect();
        let mut at = list.iter();
        let mut edited = 0;
        let found = asset
            .doc
            .edit_within("animations", *a, "samplers", &indices, |s, sampler| {
                edited += 1;
                let &(_, w) = at.find(|&&(i, _)| i == s).expect("edited in order");
                let n = slot[w].expect("baked");
                let (input, output) = (placed.indices[2 * n], placed.indices[2 * n + 1]);
                sampler::point(
                    sampler,
                    input,
                    output,
                    baked_interpolation(&groups.works[w]),
                );
                sampler::set_record(sampler, record_of(&mut groups.works, w));
            });
        // The channel list found these samplers; if the animation no longer holds them, its
        // accessors must not be left half rewritten.
        if !found || edited != indices.len() {
            return Err(ErrorKind::Animation {
                place: animation_place(*a, None),
                problem: "changed while its samplers were rewritten".into(),
            });
        }
    }
    // Baked channels of a sampler shared with a channel that is not baked: a new sampler.
    for (key, &w) in &groups.work_of {
        let Some(n) = slot[w] else { continue };
        if in_place.contains(key) {
            continue;
        }
        let (input, output) = (placed.indices[2 * n], placed.indices[2 * n + 1]);
        let interpolation = baked_interpolation(&groups.works[w]);
        let record = record_of(&mut groups.works, w);
        let anim = asset.doc.item_mut("animations", key.0).expect("exists");
        let samplers = json::array_mut(anim, "samplers");
        let mut new = sampler::new(input, output, interpolation);
        sampler::set_record(&mut new, record);
        samplers.push(new);
        let new_index = samplers.len() - 1;
        let chans = json::array_mut(anim, "channels");
        for &u in &new_for[key] {
            json::set(
                &mut chans[channels[u].channel],
                "sampler",
                Value::from(new_index as u64),
            );
        }
    }
    Ok(Written {
        placed,
        names: BTreeMap::new(),
    })
}

/// The `(animation, sampler)` of the baked samplers that every channel using them bakes (they
/// are rewritten in place), and for the others the baked channels that use them (they get a new
/// sampler).
#[allow(
    clippy::type_complexity,
    reason = "the two halves of one partition, unpacked at once"
)]
fn sharing(
    channels: &[ChannelInfo],
    selected: &[bool],
    groups: &Groups,
) -> (
    BTreeSet<(usize, usize)>,
    BTreeMap<(usize, usize), Vec<usize>>,
) {
    let mut users_of: BTreeMap<(usize, usize), Vec<usize>> = BTreeMap::new();
    for (i, ch) in channels.iter().enumerate() {
        users_of
            .entry((ch.animation, ch.sampler))
            .or_default()
            .push(i);
    }
    let mut in_place = BTreeSet::new();
    let mut new_for = BTreeMap::new();
    for (&key, &w) in &groups.work_of {
        if groups.works[w].result.is_err() {
            continue;
        }
        let users = users_of.remove(&key).unwrap_or_default();
        if users.iter().all(|&i| selected[i]) {
            in_place.insert(key);
        } else {
            new_for.insert(key, users.into_iter().filter(|&i| selected[i]).collect());
        }
    }
    (in_place, new_for)
}

/// The encoded accessors of every baked work, in order (two each), and for each work the
/// position of its pair.
pub(super) fn requests(works: &mut [Work]) -> (Vec<NewAccessor>, Vec<Option<usize>>) {
    let mut requests = Vec::new();
    let mut slot = vec![None; works.len()];
    for (w, work) in works.iter_mut().enumerate() {
        if let Some(encoded) = work.encoded.take() {
            slot[w] = Some(requests.len() / 2);
            requests.extend(*encoded);
        }
    }
    (requests, slot)
}

/// The interpolation a baked work was written with.
pub(super) fn baked_interpolation(work: &Work) -> Interpolation {
    work.result
        .as_ref()
        .expect("only baked works have new accessors")
        .interpolation
}
