//! Bounding a bake before it starts: the most bytes of new animation data it can write, from the
//! key times and the settings alone, against a limit.
//!
//! A small file can ask for a great deal (200 movers along a spline for 33,000 s each are 200
//! million keys): the bake refuses such a file with the estimate in the message, instead of
//! running for minutes and ending in a failed allocation.

use std::collections::{BTreeSet, HashSet};

use crate::error::ErrorKind;
use crate::gltf::Asset;
use crate::gltf::animation::{ChannelInfo, Target};
use crate::gltf::cache::AccessorCache;
use crate::gltf::names::Names;
use crate::gltf::tracks::read_track_from;
use crate::math::arclen::Method;
use crate::math::reparam::{OutputInterpolation, ReparamOptions, Timing, key_bound};
use crate::math::speed::SpeedCurve;
use crate::math::track::Interpolation;
use crate::ops::follow::Planned;

/// The default limit of [`BakeOptions::max_output`](crate::BakeOptions::max_output): 4 GiB (also the largest GLB).
pub const DEFAULT_MAX_OUTPUT: u64 = 4 << 30;

/// Refuses a bake whose new animation data could exceed `limit` bytes (the bake's
/// `max_output`, [`DEFAULT_MAX_OUTPUT`] when unset) when resampled with `options`.
///
/// The bound adds, for every distinct source sampler among the `selected` translation
/// `channels` (those a binding will replace left out) and every `planned` binding,
/// [`key_bound`] keys (from its duration, key rate and source keys) of 16 bytes (LINEAR: a time
/// and a position) or 40 bytes (CUBICSPLINE: a time, a position and two tangents); with the
/// `uniform:M` method, the largest chord table (16 bytes an entry, `M` entries a segment) is
/// added. It reads only the samplers' key times (and with a velocity their values, for an
/// upper bound of the length); nothing is resampled.
///
/// # Errors
///
/// [`ErrorKind::OutputLimit`] with the bound, the limit and the largest contributor; the error
/// of a sampler whose times cannot be read.
pub(crate) fn check(
    asset: &Asset,
    channels: &[ChannelInfo],
    selected: &[bool],
    planned: &[Planned],
    options: &ReparamOptions,
    limit: u64,
) -> Result<(), ErrorKind> {
    let o = options;
    let cubic = o.interpolation == OutputInterpolation::Cubic;
    let per_key: u64 = if cubic { 40 } else { 16 };
    let mut total: u64 = 0;
    let mut largest: (u64, String) = (0, String::new());
    // The uniform chord method builds a table of `steps` entries per segment, one path at a time.
    let steps = match o.method {
        Method::Uniform { steps } => Some(u64::from(steps.clamp(1, 1 << 16))),
        _ => None,
    };
    let mut table: (u64, String) = (0, String::new());
    let mut count = |bytes: u64, place: &dyn Fn() -> String, keys: usize, segments: usize| {
        total = total.saturating_add(bytes);
        if bytes > largest.0 {
            largest = (bytes, format!("{}: up to {keys} keys", place()));
        }
        if let Some(steps) = steps {
            let entries = (segments as u64).saturating_mul(steps).saturating_add(1);
            let bytes = entries.saturating_mul(16);
            if bytes > table.0 {
                table = (
                    bytes,
                    format!("{}: a uniform:{steps} table of {entries} entries", place()),
                );
            }
        }
    };
    for p in planned {
        let (keys, bytes) = p.key_bound();
        let segments = p.segments();
        count(
            keys as u64 * bytes as u64,
            &|| p.place(&asset.doc),
            keys,
            segments,
        );
    }
    // The translation channels bindings replace are not baked on their own.
    let animations = Names::animations(&asset.doc);
    let replaced: BTreeSet<(usize, usize)> = planned
        .iter()
        .filter_map(|p| Some((animations.first_named(p.animation())?, p.mover())))
        .collect();
    let mut sources = HashSet::new();
    let mut works = Vec::new();
    for (ch, &sel) in channels.iter().zip(selected) {
        let replaced = ch.node.is_some_and(|n| {
            ch.target == Target::Translation && replaced.contains(&(ch.animation, n))
        });
        if sel
            && !replaced
            && ch.interpolation != Interpolation::Step
            && sources.insert((ch.input, ch.output, ch.interpolation))
        {
            works.push(ch);
        }
    }
    let velocity = matches!(o.timing, Timing::Velocity(_));
    let plan = works.iter().flat_map(|ch| {
        [Some(ch.input), velocity.then_some(ch.output)]
            .into_iter()
            .flatten()
    });
    let cache = AccessorCache::new(asset.reader(), plan);
    for ch in works {
        let (keys, duration) = if velocity {
            let track = read_track_from(&cache, ch)?;
            let Timing::Velocity(v) = o.timing else {
                unreachable!("velocity timing")
            };
            (track.len(), track.length_bound() / v)
        } else {
            let times = cache.read(ch.input, &["SCALAR"]).map_err(ErrorKind::from)?;
            let (first, last) = (times.data[0], times.data[times.data.len() - 1]);
            let duration = match o.timing {
                Timing::Duration(d) => d,
                _ => f64::from(last) - f64::from(first),
            };
            (times.data.len(), duration)
        };
        if keys < 2 {
            continue;
        }
        let refines = cubic
            || o.speed != SpeedCurve::Constant
            || ch.interpolation == Interpolation::CubicSpline;
        let bound = key_bound(duration, o.fps, keys, refines);
        count(bound as u64 * per_key, &|| ch.place(), bound, keys - 1);
    }
    let bytes = total.saturating_add(table.0);
    if bytes > limit {
        let (_, largest) = if table.0 > largest.0 { table } else { largest };
        return Err(ErrorKind::OutputLimit {
            bytes,
            limit,
            largest,
        });
    }
    Ok(())
}
