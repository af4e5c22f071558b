//! Resampling groups: the samplers (in any animation) that read the same input and output
//! accessors with the same interpolation are one source, read and resampled once, and each of
//! them is written with that one result.

use std::collections::{BTreeMap, HashMap};

use rayon::prelude::*;
use serde_json::value::RawValue;

use super::rotate::{self, Mover, Turn};
use super::{BakeOptions, data};
use crate::error::ErrorKind;
use crate::gltf::Asset;
use crate::gltf::animation::ChannelInfo;
use crate::gltf::cache::AccessorCache;
use crate::gltf::edit::NewAccessor;
use crate::gltf::sampler;
use crate::gltf::tracks::read_track_from;
use crate::math::reparam::{Reparameterized, Skip, reparameterize_with};
use crate::math::track::{Interpolation, Track};
use crate::math::warp::TimeWarp;
use crate::ops::record::Record;

/// One resampling of one source.
pub(super) struct Work {
    /// The first channel (in file order) that reads it, as its index among the bake's channels.
    pub channel: usize,
    pub source: Option<SourceSummary>,
    pub result: Result<Summary, Skip>,
    /// The new input and output accessors, encoded while resampling (boxed: with many
    /// channels, most of the works' memory would otherwise be this slot).
    pub encoded: Option<Box<[NewAccessor; 2]>>,
    /// The time warp of the bake, kept when channels may follow it.
    pub warp: Option<TimeWarp>,
    /// For a re-timed sampler: how.
    pub retimed: Option<Retimed>,
    /// The record of the bake to write on its samplers (`None`: none, and an old one removed),
    /// as its JSON text: with many channels, a tenth of the memory of the value.
    pub record: Option<Box<RawValue>>,
    /// With `--orient`, the rotation of each node the baked motion moves.
    pub turns: Vec<Turn>,
}

impl Work {
    /// The record of the bake as a value, to write on a sampler.
    pub(super) fn record_value(&self) -> Option<serde_json::Value> {
        self.record.as_deref().map(parse_record)
    }
}

/// A record's text as a value.
pub(super) fn parse_record(text: &RawValue) -> serde_json::Value {
    serde_json::from_str(text.get()).expect("a record is JSON")
}

/// How a re-timed channel was re-timed, for the report.
#[derive(Clone, Debug)]
pub(super) struct Retimed {
    /// Largest deviation measured from `source(w(t))`.
    pub max_deviation: f64,
    /// Radians for rotations, else a fraction of the channel's range.
    pub rotation: bool,
}

/// The source sampler, as the report describes it.
pub(super) struct SourceSummary {
    pub keys: usize,
    pub t0: f32,
    pub t1: f32,
    /// `None` when the bake does not measure speeds ([`BakeOptions::no_speed_stats`]).
    ///
    /// [`BakeOptions::no_speed_stats`]: super::BakeOptions::no_speed_stats
    pub cv: Option<f64>,
}

/// The resampled sampler, as the report describes it.
pub(super) struct Summary {
    pub interpolation: Interpolation,
    pub keys: usize,
    pub t0: f32,
    pub t1: f32,
    pub length: f64,
    /// As [`SourceSummary::cv`].
    pub cv: Option<f64>,
    pub arclen_error: f64,
    pub corners: usize,
    /// With `--keys fit`, the largest error measured, scene units.
    pub max_error: Option<f64>,
}

/// The distinct sources of the selected channels, in file order, and the work of each sampler.
pub(super) struct Groups {
    pub works: Vec<Work>,
    /// `(animation, sampler)` of each selected channel's sampler, mapped to its work.
    pub work_of: BTreeMap<(usize, usize), usize>,
}

impl Groups {
    /// The sources of the `selected` channels, none resampled yet.
    fn new(channels: &[ChannelInfo], selected: &[bool]) -> Self {
        // At most one work per selected channel: with many channels, growing by doubling
        // would hold up to twice the works' memory.
        let mut works = Vec::with_capacity(selected.iter().filter(|&&s| s).count());
        let mut work_of = BTreeMap::new();
        let mut by_source: HashMap<(usize, usize, Interpolation), usize> = HashMap::new();
        for (c, (ch, &sel)) in channels.iter().zip(selected).enumerate() {
            if !sel || work_of.contains_key(&(ch.animation, ch.sampler)) {
                continue;
            }
            let w = *by_source
                .entry((ch.input, ch.output, ch.interpolation))
                .or_insert_with(|| {
                    works.push(Work {
                        channel: c,
                        source: None,
                        result: Err(Skip::Step),
                        encoded: None,
                        warp: None,
                        retimed: None,
                        record: None,
                        turns: Vec::new(),
                    });
                    works.len() - 1
                });
            work_of.insert((ch.animation, ch.sampler), w);
        }
        Groups { works, work_of }
    }

    /// The work of `ch`'s sampler, if it is selected.
    pub(super) fn of(&self, ch: &ChannelInfo) -> Option<&Work> {
        let w = self.work_of.get(&(ch.animation, ch.sampler))?;
        Some(&self.works[*w])
    }
}

/// Checks the data of `channels` (see [`data::check`]), then reads and resamples the source of
/// every `selected` channel once as `options` say (with the record of its bake unless
/// `no_record`, its speeds measured unless `no_speed_stats`), on all cores, decoding each
/// accessor once however many samplers read it. A source keeps the time warp of its bake only
/// when one of its channels `keep_warps` (see `retime::may_lead`). The first error in file
/// order is reported, whatever the threads' timing.
///
/// # Errors
///
/// As [`data::check`]; a source that cannot be read or is not a valid track; and
/// [`ErrorKind::Output`] when the duration or velocity asked for collapses a motion to one key.
pub(super) fn resample(
    asset: &Asset,
    channels: &[ChannelInfo],
    selected: &[bool],
    options: &BakeOptions,
    keep_warps: &[bool],
) -> Result<Groups, ErrorKind> {
    let mut groups = Groups::new(channels, selected);
    let mut keep = vec![false; groups.works.len()];
    for (ch, &k) in channels.iter().zip(keep_warps) {
        if let (true, Some(&w)) = (k, groups.work_of.get(&(ch.animation, ch.sampler))) {
            keep[w] = true;
        }
    }
    let mut movers: Vec<Vec<Mover>> = vec![Vec::new(); groups.works.len()];
    for (key, list) in rotate::targets(asset, channels, selected, &options.orient)? {
        if let Some(&w) = groups.work_of.get(&key) {
            movers[w].extend(list);
        }
    }
    let plan = groups
        .works
        .iter()
        .flat_map(|w| [channels[w.channel].input, channels[w.channel].output])
        .chain(data::unselected_reads(channels, selected));
    let cache = AccessorCache::new(asset.reader(), plan);
    data::check(&cache, channels, selected)?;
    let outcomes: Vec<Result<(), ErrorKind>> = groups
        .works
        .par_iter_mut()
        .zip(&movers)
        .zip(&keep)
        .map(|((work, movers), &keep)| {
            let ch = &channels[work.channel];
            resample_one(&cache, ch, work, options, movers, keep)
        })
        .collect();
    drop(cache);
    outcomes.into_iter().collect::<Result<(), ErrorKind>>()?;
    Ok(groups)
}

/// Reads and resamples one source, keeping only what the report needs and the encoded result:
/// with many channels, holding every source and result track beside the encoded data would
/// multiply the memory of the bake.
fn resample_one(
    cache: &AccessorCache<'_>,
    info: &ChannelInfo,
    work: &mut Work,
    bake: &BakeOptions,
    movers: &[Mover],
    keep_warp: bool,
) -> Result<(), ErrorKind> {
    let (options, orient) = (&bake.reparam, &bake.orient);
    let (record, stats) = (!bake.no_record, !bake.no_speed_stats);
    let track = read_track_from(cache, info)?;
    let result = reparameterize_with(&track, options, stats, keep_warp);
    // What the caller's options make impossible is refused, not skipped.
    if let Some(why) = result
        .as_ref()
        .err()
        .and_then(|skip| options.refusal(*skip))
    {
        return Err(ErrorKind::Output(format!("{}: {why}", info.place())));
    }
    work.source = Some(source_summary(&track, &result, stats));
    work.result = result.map(|r| {
        work.turns = rotate::turns(movers, &track, &r, options, orient);
        work.encoded = Some(Box::new(sampler::accessors(&r.track)));
        if record {
            work.record = Some(Record::of_bake(options, &r).to_text());
        }
        let summary = summary(&r, stats);
        if keep_warp {
            work.warp = Some(r.warp);
        }
        summary
    });
    Ok(())
}

/// What the report says of the source `track`.
fn source_summary(
    track: &Track,
    result: &Result<Reparameterized, Skip>,
    stats: bool,
) -> SourceSummary {
    SourceSummary {
        keys: track.len(),
        t0: track.start(),
        t1: track.end(),
        cv: stats.then(|| match result {
            Ok(r) => r.speed_before.cv,
            Err(_) => track.speed_stats().cv,
        }),
    }
}

/// What the report says of the resampled `r` (its speed when `stats`).
fn summary(r: &Reparameterized, stats: bool) -> Summary {
    Summary {
        interpolation: r.track.interpolation(),
        keys: r.track.len(),
        t0: r.track.start(),
        t1: r.track.end(),
        length: r.length,
        cv: stats.then_some(r.speed_after.cv),
        arclen_error: r.arclen_error,
        corners: r.corners,
        max_error: r.max_error,
    }
}
