//! Writing the baked bindings: each mover's channels go into the animation its binding names
//! (created if missing), replacing a translation channel that already moves the mover there (and,
//! when the mover is oriented, a rotation channel that turns it), so that a baked file bakes
//! again to the same result.

use std::collections::{BTreeMap, BTreeSet};

use serde_json::Value;

use super::BindingInfo;
use crate::error::ErrorKind;
use crate::gltf::animation::{self, ChannelInfo, Target};
use crate::gltf::names::Names;
use crate::gltf::{Asset, edit, json, sampler};
use crate::math::track::Interpolation;

/// A binding's new keys, encoded.
pub(super) struct Baked {
    pub info: BindingInfo,
    pub interpolation: Interpolation,
    pub encoded: [edit::NewAccessor; 2],
    /// The record of the bake for its sampler (`None`: none, and an old one removed).
    pub record: Option<Value>,
    /// The LINEAR rotation keys, when the mover is oriented along the path.
    pub rotation: Option<[edit::NewAccessor; 2]>,
}

/// What writing did.
pub(super) struct Written {
    /// `(animation, channel)` of every channel written.
    pub generated: BTreeSet<(usize, usize)>,
    /// What placing the data noticed.
    pub notes: Vec<String>,
}

/// Where one baked binding goes.
struct Slot {
    animation: usize,
    /// `(channel, sampler)` of the translation channel of the mover already in that animation.
    existing: Option<(usize, usize)>,
    /// Whether that channel's sampler is rewritten in place (nothing else uses it).
    in_place: bool,
    mover: usize,
    interpolation: Interpolation,
    /// The record of the bake for the sampler (none for a rotation channel).
    record: Option<Value>,
    /// A rotation channel (else a translation channel).
    rotation: bool,
}

/// Writes the baked bindings' channels: into the named animation (created if missing), replacing
/// a channel that already moves the mover there.
///
/// # Errors
///
/// As [`edit::place`].
pub(super) fn write(asset: &mut Asset, baked: Vec<Baked>) -> Result<Written, ErrorKind> {
    let channels = animation::channels(&asset.doc)?;
    let Prepared {
        slots,
        requests,
        candidates,
        rewritten,
    } = prepare(asset, &channels, baked);
    let placed = edit::place(asset, requests, &candidates, |a, s| {
        rewritten.contains(&(a, s))
    })?;
    let mut generated = BTreeSet::new();
    for (n, slot) in slots.into_iter().enumerate() {
        let (input, output) = (placed.indices[2 * n], placed.indices[2 * n + 1]);
        let channel = point_channel(asset, &slot, input, output);
        generated.insert((slot.animation, channel));
    }
    Ok(Written {
        generated,
        notes: placed.notes,
    })
}

/// The baked bindings, ready to be placed.
struct Prepared {
    /// Where each goes.
    slots: Vec<Slot>,
    /// Their accessors, two each, in order.
    requests: Vec<edit::NewAccessor>,
    /// The accessors of the samplers rewritten in place, which may be freed.
    candidates: BTreeSet<usize>,
    /// `(animation, sampler)` of the samplers rewritten in place.
    rewritten: BTreeSet<(usize, usize)>,
}

/// The slot of every baked binding (the animations they name created if missing).
fn prepare(asset: &mut Asset, channels: &[ChannelInfo], baked: Vec<Baked>) -> Prepared {
    // Read once: the first translation channel of each (animation, node), the users of each
    // sampler, and the first animation of each name.
    // The key's last field: a rotation channel (else translation).
    let mut channel_of: BTreeMap<(usize, usize, bool), &ChannelInfo> = BTreeMap::new();
    let mut users: BTreeMap<(usize, usize), usize> = BTreeMap::new();
    for c in channels {
        *users.entry((c.animation, c.sampler)).or_default() += 1;
        match (c.node, &c.target) {
            (Some(n), Target::Translation) => {
                channel_of.entry((c.animation, n, false)).or_insert(c);
            }
            (Some(n), Target::Rotation) => {
                channel_of.entry((c.animation, n, true)).or_insert(c);
            }
            _ => {}
        }
    }
    let names = Names::animations(&asset.doc);
    let mut created: BTreeMap<String, usize> = BTreeMap::new();
    let mut slots = Vec::with_capacity(baked.len());
    let mut requests = Vec::with_capacity(2 * baked.len());
    let mut candidates = BTreeSet::new();
    let mut rewritten = BTreeSet::new();
    for b in baked {
        let info = &b.info;
        let anim = match names
            .first_named(&info.animation)
            .or_else(|| created.get(&info.animation).copied())
        {
            Some(a) => a,
            None => {
                let a = asset.doc.push(
                    "animations",
                    json::object([
                        ("name", Value::from(info.animation.clone())),
                        ("channels", Value::Array(Vec::new())),
                        ("samplers", Value::Array(Vec::new())),
                    ]),
                );
                created.insert(info.animation.clone(), a);
                a
            }
        };
        let pieces = [
            (false, b.interpolation, Some(b.encoded), b.record),
            (true, Interpolation::Linear, b.rotation, None),
        ];
        for (rotation, interpolation, encoded, record) in pieces {
            let Some(encoded) = encoded else { continue };
            let existing = channel_of.get(&(anim, info.mover, rotation)).copied();
            // The old sampler is rewritten in place when nothing else uses it.
            let in_place = existing.filter(|c| users[&(anim, c.sampler)] == 1);
            if let Some(c) = in_place {
                candidates.insert(c.input);
                candidates.insert(c.output);
                rewritten.insert((anim, c.sampler));
            }
            slots.push(Slot {
                animation: anim,
                existing: existing.map(|c| (c.channel, c.sampler)),
                in_place: in_place.is_some(),
                mover: info.mover,
                interpolation,
                record,
                rotation,
            });
            requests.extend(encoded);
        }
    }
    Prepared {
        slots,
        requests,
        candidates,
        rewritten,
    }
}

/// Points the mover's channel of `slot` at the accessors `input` and `output`: its sampler
/// rewritten in place, a new sampler for its channel, or a new channel; returns the channel.
fn point_channel(asset: &mut Asset, slot: &Slot, input: usize, output: usize) -> usize {
    let animation = asset
        .doc
        .item_mut("animations", slot.animation)
        .expect("exists");
    match slot.existing {
        Some((c, s)) if slot.in_place => {
            let old = json::item_mut(animation, "samplers", s).expect("exists");
            sampler::point(old, input, output, slot.interpolation);
            sampler::set_record(old, slot.record.clone());
            c
        }
        Some((c, _)) => {
            let samplers = json::array_mut(animation, "samplers");
            let mut new = sampler::new(input, output, slot.interpolation);
            sampler::set_record(&mut new, slot.record.clone());
            samplers.push(new);
            let s = samplers.len() - 1;
            let channels = json::array_mut(animation, "channels");
            json::set(&mut channels[c], "sampler", Value::from(s as u64));
            c
        }
        None => {
            let samplers = json::array_mut(animation, "samplers");
            let mut new = sampler::new(input, output, slot.interpolation);
            sampler::set_record(&mut new, slot.record.clone());
            samplers.push(new);
            let s = samplers.len() - 1;
            let channels = json::array_mut(animation, "channels");
            channels.push(if slot.rotation {
                sampler::rotation_channel(s, slot.mover)
            } else {
                sampler::translation_channel(s, slot.mover)
            });
            channels.len() - 1
        }
    }
}
