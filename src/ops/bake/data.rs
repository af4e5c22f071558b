//! The animation data a bake reads but may not resample: refused when this tool cannot read it
//! faithfully (compressed, or carrying an extension that may change how it is read), and the
//! keys of the samplers it leaves alone checked (the ones it bakes are checked as they are
//! read), so that a bake never writes a file whose animations are broken.

use std::collections::BTreeSet;

use serde_json::Value;

use super::select::used_samplers;
use crate::error::ErrorKind;
use crate::gltf::animation::{self, ChannelInfo};
use crate::gltf::cache::AccessorCache;
use crate::gltf::document::Document;
use crate::gltf::{json, refs};
use crate::math::track::TrackError;

/// The accessors [`check`] reads: those of samplers no selected channel uses, each once.
pub(super) fn unselected_reads(channels: &[ChannelInfo], selected: &[bool]) -> Vec<usize> {
    let used = used_samplers(channels, selected);
    let mut inputs = BTreeSet::new();
    let mut outputs = BTreeSet::new();
    for c in channels {
        if !used.contains(&(c.animation, c.sampler)) {
            inputs.insert(c.input);
            outputs.insert(c.output);
        }
    }
    inputs.into_iter().chain(outputs).collect()
}

/// Refuses animation data this tool cannot read faithfully, and checks the keys of the samplers
/// it will not bake: times finite and never decreasing, values finite. Each accessor is checked
/// once, for the first sampler that reads it.
///
/// # Errors
///
/// [`ErrorKind::Unsupported`] naming the sampler, accessor and extension; [`ErrorKind::Track`]
/// naming the sampler, accessor and key; the error of an accessor that cannot be read.
pub(super) fn check(
    cache: &AccessorCache<'_>,
    channels: &[ChannelInfo],
    selected: &[bool],
) -> Result<(), ErrorKind> {
    let used = used_samplers(channels, selected);
    let mut seen = BTreeSet::new();
    let mut checked = BTreeSet::new();
    for ch in channels {
        if !seen.insert((ch.animation, ch.sampler)) {
            continue;
        }
        let place = format!(
            "{} sampler {}",
            animation::animation_place(ch.animation, ch.animation_name.as_deref()),
            ch.sampler
        );
        refuse_unreadable(cache.doc(), ch, &place)?;
        if used.contains(&(ch.animation, ch.sampler)) {
            continue;
        }
        if checked.insert(("input", ch.input)) {
            check_times(cache, ch.input, &place)?;
        }
        if checked.insert(("output", ch.output)) {
            check_values(cache, ch.output, &place)?;
        }
    }
    Ok(())
}

/// Refuses the sampler of `ch` when an accessor or buffer view it reads is compressed or
/// carries an extension this tool does not know.
fn refuse_unreadable(doc: &Document, ch: &ChannelInfo, place: &str) -> Result<(), ErrorKind> {
    for (what, index) in [("input", ch.input), ("output", ch.output)] {
        let acc = doc
            .item_pick("accessors", index, &["bufferView", "extensions"])
            .expect("checked by animation::channels");
        let view = json::index_field(&acc, "bufferView")
            .and_then(|v| doc.item_pick("bufferViews", v, &["extensions"]));
        for (holder, obj) in [("accessor", Some(&acc)), ("bufferView", view.as_ref())] {
            let Some(exts) = obj
                .and_then(|o| o.get("extensions"))
                .and_then(Value::as_object)
            else {
                continue;
            };
            for name in exts.keys() {
                let problem = if name.ends_with("_meshopt_compression") {
                    format!("is compressed with {name}, which arcbake cannot decode")
                } else if !refs::KNOWN.contains(&name.as_str()) {
                    format!("carries the extension {name}, which may change how its data is read")
                } else {
                    continue;
                };
                return Err(ErrorKind::Unsupported(format!(
                    "{place}: the {what} {holder} of accessor {index} {problem}"
                )));
            }
        }
    }
    Ok(())
}

/// Key times of the input accessor `input`: finite and never decreasing.
fn check_times(cache: &AccessorCache<'_>, input: usize, place: &str) -> Result<(), ErrorKind> {
    let times = cache.read(input, &["SCALAR"]).map_err(ErrorKind::from)?;
    let times = &times.data;
    let at = || format!("{place} (input accessor {input})");
    if let Some(i) = times.iter().position(|t| !t.is_finite()) {
        return Err(ErrorKind::Track {
            place: at(),
            source: TrackError::NonFiniteTime {
                index: i,
                value: times[i],
            },
        });
    }
    if let Some(i) = (1..times.len()).find(|&i| times[i] < times[i - 1]) {
        return Err(ErrorKind::Track {
            place: at(),
            source: TrackError::DecreasingTime {
                index: i,
                before: times[i - 1],
                after: times[i],
            },
        });
    }
    Ok(())
}

/// Values of the output accessor `output`: finite.
fn check_values(cache: &AccessorCache<'_>, output: usize, place: &str) -> Result<(), ErrorKind> {
    let values = cache
        .read(output, &["SCALAR", "VEC2", "VEC3", "VEC4"])
        .map_err(ErrorKind::from)?;
    if let Some(i) = values.data.iter().position(|v| !v.is_finite()) {
        return Err(ErrorKind::Track {
            place: format!("{place} (output accessor {output})"),
            source: TrackError::NonFiniteValue {
                index: i / values.components.max(1),
            },
        });
    }
    Ok(())
}
