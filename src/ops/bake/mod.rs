//! The bake operation: every selected translation channel of an asset, reparameterized by arc
//! length and written back into the document.

use std::collections::{BTreeMap, BTreeSet, HashMap};

use rayon::prelude::*;
use serde_json::Value;

use crate::error::{Error, ErrorKind, Result};
use crate::gltf::animation::{self, ChannelInfo, Target};
use crate::gltf::cache::AccessorCache;
use crate::gltf::document::Document;
use crate::gltf::edit::{self, NewAccessor};
use crate::gltf::names::Names;
use crate::gltf::tracks::read_track_from;
use crate::gltf::{Asset, json, sampler};
use crate::math::reparam::{ReparamOptions, Skip, Timing, reparameterize};
use crate::math::track::Interpolation;

mod report;

use crate::ops::estimate::{self, DEFAULT_MAX_OUTPUT};
use crate::ops::follow::{self, FollowOverrides, FollowSpec};
use crate::ops::report::{Reason, Status, VERSION};
pub use report::{ChannelReport, Report, Totals};

/// Options of [`bake`]. Field names follow the command-line flags.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct BakeOptions {
    /// How each channel is resampled.
    pub reparam: ReparamOptions,
    /// Bake only animations with these names (or indices); empty means all.
    pub animations: Vec<String>,
    /// Bake only channels targeting nodes with these names (or indices); empty means all.
    pub nodes: Vec<String>,
    /// Leave the original animations untouched and add the baked ones as copies named
    /// `<name>.baked`.
    pub keep_original: bool,
    /// Bindings of movers to spline nodes, besides the ones in the movers' `extras.follow_path`
    /// (these win, mover by mover).
    pub follow: Vec<FollowSpec>,
    /// Settings that win over every binding's own.
    pub follow_overrides: FollowOverrides,
    /// Most bytes of new animation data the bake may write: a file that could need more (by an
    /// upper bound from every channel's and mover's duration, key rate and source keys, see
    /// [`key_bound`](crate::key_bound)) is refused with [`ErrorKind::OutputLimit`] before
    /// anything is resampled. `None`: [`DEFAULT_MAX_OUTPUT`](crate::DEFAULT_MAX_OUTPUT).
    pub max_output: Option<u64>,
}

/// Bakes `asset` in place and reports what happened to every channel.
///
/// Every LINEAR or CUBICSPLINE translation channel (including `KHR_animation_pointer` channels
/// to `/nodes/N/translation`) that passes the filters is resampled with
/// [`reparameterize`]. Everything else stays exactly as it was, including rotation, scale and
/// weights channels that share a time accessor with a baked one. A sampler shared with a
/// channel that is not baked is never modified: the baked channel gets a new sampler. Each
/// accessor is decoded once, and samplers that read the same accessors with the same
/// interpolation are resampled once and share the new accessors.
///
/// # Errors
///
/// An [`Error`] naming the asset's file when an animation is malformed, a baked channel's data
/// cannot be read or is not a valid track, a filter matches nothing, the new animation data
/// could exceed [`BakeOptions::max_output`] ([`ErrorKind::OutputLimit`]), or the duration or
/// velocity asked for would collapse a motion into one key ([`ErrorKind::Output`]). The asset
/// is unchanged then, except that the channels of movers along splines may already be written
/// when the error is in a regular channel (the limit is checked before either).
pub fn bake(asset: &mut Asset, options: &BakeOptions) -> Result<Report> {
    let file = asset.path.clone();
    let fail = |kind: ErrorKind| Error::new(&file, kind);
    let before = animation::channels(&asset.doc).map_err(fail)?;
    // Spline bindings first: the channels they write are new motion, not re-timed. Nothing is
    // resampled before the output is bounded.
    let planned = follow::plan(
        asset,
        &options.follow,
        &options.follow_overrides,
        &options.reparam,
    )
    .map_err(fail)?;
    // A filter may name the animation a binding creates: before the bindings, it matches nothing.
    let selected = select(&asset.doc, &before, options, false).map_err(fail)?;
    let limit = options.max_output.unwrap_or(DEFAULT_MAX_OUTPUT);
    estimate::check(asset, &before, &selected, &planned, &options.reparam, limit).map_err(fail)?;
    let followed = follow::apply(asset, planned).map_err(fail)?;
    let channels = animation::channels(&asset.doc).map_err(fail)?;
    let mut selected = select(&asset.doc, &channels, options, true).map_err(fail)?;
    for (ch, sel) in channels.iter().zip(selected.iter_mut()) {
        if followed.generated.contains(&(ch.animation, ch.channel)) {
            *sel = false;
        }
    }
    let (mut works, work_of) = works(&channels, &selected);
    // Every accessor is decoded once, however many samplers read it.
    let plan = works
        .iter()
        .flat_map(|w| [w.info.input, w.info.output])
        .chain(unselected_reads(&channels, &selected));
    let cache = AccessorCache::new(asset.reader(), plan);
    check_animation_data(&cache, &channels, &selected).map_err(fail)?;

    // Sources are independent: read and resample them on all cores. The first error in file
    // order is reported, whatever the threads' timing.
    let outcomes: Vec<Result<(), ErrorKind>> = works
        .par_iter_mut()
        .map(|work| {
            // Only what the report needs is kept: with many channels, holding every source and
            // result track beside the encoded data would multiply the memory of the bake.
            let track = read_track_from(&cache, &work.info)?;
            let result = reparameterize(&track, &options.reparam);
            if result == Err(Skip::Collapsed) && options.reparam.timing != Timing::Keep {
                return Err(ErrorKind::Output(format!(
                    "{}: {}",
                    work.info.place(),
                    options.reparam.collapse_message()
                )));
            }
            work.source = Some(SourceSummary {
                keys: track.len(),
                t0: track.start(),
                t1: track.end(),
                cv: match &result {
                    Ok(r) => r.speed_before.cv,
                    Err(_) => track.speed_stats().cv,
                },
            });
            work.result = result.map(|r| {
                work.encoded = Some(sampler::accessors(&r.track));
                Summary {
                    interpolation: r.track.interpolation(),
                    keys: r.track.len(),
                    t0: r.track.start(),
                    t1: r.track.end(),
                    length: r.length,
                    cv: r.speed_after.cv,
                    arclen_error: r.arclen_error,
                    corners: r.corners,
                }
            });
            Ok(())
        })
        .collect();
    drop(cache);
    outcomes
        .into_iter()
        .collect::<Result<(), ErrorKind>>()
        .map_err(fail)?;

    let mut notes = followed.notes.clone();
    for r in &followed.reports {
        notes.extend(r.notes.iter().cloned());
    }
    let (placed, written_names) = if options.keep_original {
        write_copies(asset, &channels, &selected, &mut works, &work_of).map_err(fail)?
    } else {
        write_in_place(asset, &channels, &selected, &mut works, &work_of).map_err(fail)?
    };
    notes.extend(placed.notes.iter().cloned());

    let mut report = Report {
        tool: "arcbake",
        version: VERSION,
        speed: options.reparam.speed.to_string(),
        channels: Vec::with_capacity(channels.len()),
        totals: Totals {
            channels: channels.len(),
            accessors_reused: placed.freed_accessors,
            bytes_removed: placed.freed_bytes,
            ..Totals::default()
        },
        notes,
        follow: followed.reports,
    };
    for (ch, &sel) in channels.iter().zip(&selected) {
        if followed.generated.contains(&(ch.animation, ch.channel)) {
            continue;
        }
        let work = sel.then(|| &works[work_of[&(ch.animation, ch.sampler)]]);
        let line = channel_report(ch, work, &written_names);
        if line.status == Status::Baked {
            report.totals.baked += 1;
            report.totals.keys_in += line.keys_in.unwrap_or(0);
            report.totals.keys_out += line.keys_out.unwrap_or(0);
            report.totals.max_arclen_error = report
                .totals
                .max_arclen_error
                .max(line.arclen_error.unwrap_or(0.0));
        } else {
            report.totals.skipped += 1;
        }
        report.channels.push(line);
    }
    Ok(report)
}

/// One resampling: the samplers (in any animation) that read the same input and output
/// accessors with the same interpolation are baked once, and each is written with the result.
struct Work {
    /// The first channel (in file order) that reads it.
    info: ChannelInfo,
    source: Option<SourceSummary>,
    result: std::result::Result<Summary, Skip>,
    /// The new input and output accessors, encoded while resampling.
    encoded: Option<[NewAccessor; 2]>,
}

/// `(animation, sampler)` of each selected channel's sampler, mapped to its [`Work`].
type WorkOf = BTreeMap<(usize, usize), usize>;

/// The distinct sources of the selected channels, in file order, and the work of each sampler.
fn works(channels: &[ChannelInfo], selected: &[bool]) -> (Vec<Work>, WorkOf) {
    let mut works = Vec::new();
    let mut work_of = BTreeMap::new();
    let mut by_source: HashMap<(usize, usize, Interpolation), usize> = HashMap::new();
    for (ch, &sel) in channels.iter().zip(selected) {
        if !sel || work_of.contains_key(&(ch.animation, ch.sampler)) {
            continue;
        }
        let w = *by_source
            .entry((ch.input, ch.output, ch.interpolation))
            .or_insert_with(|| {
                works.push(Work {
                    info: ch.clone(),
                    source: None,
                    result: Err(Skip::Step),
                    encoded: None,
                });
                works.len() - 1
            });
        work_of.insert((ch.animation, ch.sampler), w);
    }
    (works, work_of)
}

/// The accessors [`check_animation_data`] reads: those of samplers no selected channel uses,
/// each once.
fn unselected_reads(channels: &[ChannelInfo], selected: &[bool]) -> Vec<usize> {
    let used: BTreeSet<(usize, usize)> = channels
        .iter()
        .zip(selected)
        .filter(|(_, s)| **s)
        .map(|(c, _)| (c.animation, c.sampler))
        .collect();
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

/// The source sampler, as the report describes it.
struct SourceSummary {
    keys: usize,
    t0: f32,
    t1: f32,
    cv: f64,
}

/// The resampled sampler, as the report describes it.
struct Summary {
    interpolation: Interpolation,
    keys: usize,
    t0: f32,
    t1: f32,
    length: f64,
    cv: f64,
    arclen_error: f64,
    corners: usize,
}

/// Refuses animation data this tool cannot read faithfully, and checks the keys of the samplers
/// it will not bake (the ones it bakes are checked as they are read): times finite and never
/// decreasing, values finite. Each accessor is checked once, for the first sampler that reads it.
fn check_animation_data(
    cache: &AccessorCache<'_>,
    channels: &[ChannelInfo],
    selected: &[bool],
) -> Result<(), ErrorKind> {
    let doc = cache.doc();
    let used: BTreeSet<(usize, usize)> = channels
        .iter()
        .zip(selected)
        .filter(|(_, s)| **s)
        .map(|(c, _)| (c.animation, c.sampler))
        .collect();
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
        for (what, index) in [("input", ch.input), ("output", ch.output)] {
            let acc = doc
                .item("accessors", index)
                .expect("checked by animation::channels");
            let view =
                json::index_field(&acc, "bufferView").and_then(|v| doc.item("bufferViews", v));
            for (holder, obj) in [("accessor", Some(&*acc)), ("bufferView", view.as_deref())] {
                let Some(exts) = obj
                    .and_then(|o| o.get("extensions"))
                    .and_then(Value::as_object)
                else {
                    continue;
                };
                for name in exts.keys() {
                    let problem = if name.ends_with("_meshopt_compression") {
                        format!("is compressed with {name}, which arcbake cannot decode")
                    } else if !crate::gltf::refs::KNOWN.contains(&name.as_str()) {
                        format!(
                            "carries the extension {name}, which may change how its data is read"
                        )
                    } else {
                        continue;
                    };
                    return Err(ErrorKind::Unsupported(format!(
                        "{place}: the {what} {holder} of accessor {index} {problem}"
                    )));
                }
            }
        }
        if used.contains(&(ch.animation, ch.sampler)) {
            continue;
        }
        if checked.insert(("input", ch.input)) {
            let times = cache.read(ch.input, &["SCALAR"]).map_err(ErrorKind::from)?;
            let times = &times.data;
            let at = format!("{place} (input accessor {})", ch.input);
            if let Some(i) = times.iter().position(|t| !t.is_finite()) {
                return Err(ErrorKind::Track {
                    place: at,
                    source: crate::TrackError::NonFiniteTime {
                        index: i,
                        value: times[i],
                    },
                });
            }
            if let Some(i) = (1..times.len()).find(|&i| times[i] < times[i - 1]) {
                return Err(ErrorKind::Track {
                    place: at,
                    source: crate::TrackError::DecreasingTime {
                        index: i,
                        before: times[i - 1],
                        after: times[i],
                    },
                });
            }
        }
        if checked.insert(("output", ch.output)) {
            let values = cache
                .read(ch.output, &["SCALAR", "VEC2", "VEC3", "VEC4"])
                .map_err(ErrorKind::from)?;
            if let Some(i) = values.data.iter().position(|v| !v.is_finite()) {
                return Err(ErrorKind::Track {
                    place: format!("{place} (output accessor {})", ch.output),
                    source: crate::TrackError::NonFiniteValue {
                        index: i / values.components.max(1),
                    },
                });
            }
        }
    }
    Ok(())
}

/// Which channels pass the filters and are translation channels. Unless `strict`, a filter that
/// matches nothing is not an error.
fn select(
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

type Written = (edit::Placed, BTreeMap<usize, String>);

/// Rewrites the baked samplers (or gives baked channels new samplers where a sampler is shared
/// with a channel that is not baked). Samplers of one work all point at its new accessors.
fn write_in_place(
    asset: &mut Asset,
    channels: &[ChannelInfo],
    selected: &[bool],
    works: &mut [Work],
    work_of: &WorkOf,
) -> Result<Written, ErrorKind> {
    // A sampler is rewritten in place only if every channel using it is baked.
    let mut users_of: BTreeMap<(usize, usize), Vec<usize>> = BTreeMap::new();
    for (i, ch) in channels.iter().enumerate() {
        users_of
            .entry((ch.animation, ch.sampler))
            .or_default()
            .push(i);
    }
    let mut in_place = BTreeSet::new();
    let mut new_for = BTreeMap::new();
    for (&key, &w) in work_of {
        if works[w].result.is_err() {
            continue;
        }
        let users = users_of.remove(&key).unwrap_or_default();
        if users.iter().all(|&i| selected[i]) {
            in_place.insert(key);
        } else {
            new_for.insert(
                key,
                users
                    .into_iter()
                    .filter(|&i| selected[i])
                    .collect::<Vec<_>>(),
            );
        }
    }
    let (requests, slot) = requests(works);
    let candidates: BTreeSet<usize> = in_place
        .iter()
        .flat_map(|k| {
            let info = &works[work_of[k]].info;
            [info.input, info.output]
        })
        .collect();
    let placed = edit::place(asset, requests, &candidates, |a, s| {
        in_place.contains(&(a, s))
    })?;
    for (key, &w) in work_of {
        let Some(n) = slot[w] else { continue };
        let (input, output) = (placed.indices[2 * n], placed.indices[2 * n + 1]);
        let interp = works[w]
            .result
            .as_ref()
            .expect("only baked works have new accessors")
            .interpolation;
        let anim = asset.doc.item_mut("animations", key.0).expect("exists");
        if in_place.contains(key) {
            let sampler = json::item_mut(anim, "samplers", key.1).expect("exists");
            sampler::point(sampler, input, output, interp);
        } else {
            let samplers = json::array_mut(anim, "samplers");
            samplers.push(sampler::new(input, output, interp));
            let new_index = samplers.len() - 1;
            let users = &new_for[key];
            let chans = json::array_mut(anim, "channels");
            for &u in users {
                json::set(
                    &mut chans[channels[u].channel],
                    "sampler",
                    Value::from(new_index as u64),
                );
            }
        }
    }
    Ok((placed, BTreeMap::new()))
}

/// The encoded accessors of every baked work, in order (two each), and for each work the
/// position of its pair.
fn requests(works: &mut [Work]) -> (Vec<NewAccessor>, Vec<Option<usize>>) {
    let mut requests = Vec::new();
    let mut slot = vec![None; works.len()];
    for (w, work) in works.iter_mut().enumerate() {
        if let Some(encoded) = work.encoded.take() {
            slot[w] = Some(requests.len() / 2);
            requests.extend(encoded);
        }
    }
    (requests, slot)
}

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
fn write_copies(
    asset: &mut Asset,
    channels: &[ChannelInfo],
    selected: &[bool],
    works: &mut [Work],
    work_of: &WorkOf,
) -> Result<Written, ErrorKind> {
    let (requests, slot) = requests(works);
    let placed = edit::place(asset, requests, &BTreeSet::new(), |_, _| false)?;
    let new_index: BTreeMap<(usize, usize), (usize, usize)> = work_of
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
    let mut names = BTreeMap::new();
    for a in animations {
        let original = asset
            .doc
            .item("animations", a)
            .expect("exists")
            .into_owned();
        let name = baked_name(original.get("name").and_then(Value::as_str), a);
        let mut copy = original.clone();
        json::set(&mut copy, "name", Value::from(name.clone()));
        let old_samplers = json::array(&original, "samplers");
        let mut samplers: Vec<Value> = Vec::new();
        let mut copied: BTreeMap<usize, usize> = BTreeMap::new();
        let mut baked_sampler: BTreeMap<usize, usize> = BTreeMap::new();
        let mut new_channels = Vec::new();
        for (c, ch) in json::array(&original, "channels").iter().enumerate() {
            let info = index_of[&(a, c)];
            let s = channels[info].sampler;
            let baked = selected[info] && new_index.contains_key(&(a, s));
            let index = if baked {
                *baked_sampler.entry(s).or_insert_with(|| {
                    let (input, output) = new_index[&(a, s)];
                    let interp = works[work_of[&(a, s)]]
                        .result
                        .as_ref()
                        .expect("baked")
                        .interpolation;
                    let mut sampler = old_samplers[s].clone();
                    sampler::point(&mut sampler, input, output, interp);
                    samplers.push(sampler);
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
        asset.doc.push("animations", copy);
        names.insert(a, name);
    }
    Ok((placed, names))
}

fn channel_report(
    ch: &ChannelInfo,
    group: Option<&Work>,
    written: &BTreeMap<usize, String>,
) -> ChannelReport {
    let mut line = ChannelReport {
        animation: ch.animation,
        animation_name: ch.animation_name.clone(),
        channel: ch.channel,
        node: ch.node,
        node_name: ch.node_name.clone(),
        target: ch.target.name().to_string(),
        status: Status::Skipped,
        reason: None,
        message: None,
        interpolation_in: ch.interpolation.as_gltf().to_string(),
        interpolation_out: None,
        keys_in: None,
        keys_out: None,
        t0_in: None,
        t1_in: None,
        t0_out: None,
        t1_out: None,
        path_length: None,
        speed_cv_before: None,
        speed_cv_after: None,
        arclen_error: None,
        corner_keys: None,
        written_to: None,
    };
    let Some(group) = group else {
        let (reason, message) = if ch.target == Target::Translation {
            (
                Reason::Filtered,
                "excluded by --animation/--node".to_string(),
            )
        } else {
            (
                Reason::NotTranslation,
                format!("{} channels are not motion paths", ch.target.name()),
            )
        };
        line.reason = Some(reason);
        line.message = Some(message);
        return line;
    };
    let source = group.source.as_ref().expect("read before reporting");
    line.keys_in = Some(source.keys);
    line.t0_in = Some(source.t0);
    line.t1_in = Some(source.t1);
    line.speed_cv_before = Some(source.cv);
    match &group.result {
        Err(skip) => {
            line.reason = Some(Reason::from(*skip));
            line.message = Some(skip.to_string());
        }
        Ok(baked) => {
            line.status = Status::Baked;
            line.interpolation_out = Some(baked.interpolation.as_gltf().to_string());
            line.keys_out = Some(baked.keys);
            line.t0_out = Some(baked.t0);
            line.t1_out = Some(baked.t1);
            line.path_length = Some(baked.length);
            line.speed_cv_after = Some(baked.cv);
            line.arclen_error = Some(baked.arclen_error);
            line.corner_keys = Some(baked.corners);
            line.written_to = written
                .get(&ch.animation)
                .cloned()
                .or_else(|| ch.animation_name.clone());
        }
    }
    line
}
