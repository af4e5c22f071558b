//! Bounding a bake before it starts: the most bytes of new animation data it can write, from the
//! key times and the settings alone, against a limit.
//!
//! A small file can ask for a great deal (200 movers along a spline for 33,000 s each are 200
//! million keys): the bake refuses such a file with the estimate in the message, instead of
//! running for minutes and ending in a failed allocation.

use std::collections::{BTreeSet, HashMap, HashSet};

use crate::error::ErrorKind;
use crate::gltf::Asset;
use crate::gltf::accessor::components;
use crate::gltf::animation::{ChannelInfo, Target};
use crate::gltf::cache::AccessorCache;
use crate::gltf::document::Document;
use crate::gltf::names::Names;
use crate::gltf::tracks::read_track_from;
use crate::math::arclen::Method;
use crate::math::frame::along::{MAX_ADDED, Orient, OrientOptions};
use crate::math::reparam::{OutputInterpolation, ReparamOptions, Timing, key_bound};
use crate::math::retime::key_limit;
use crate::math::speed::SpeedCurve;
use crate::math::track::Interpolation;
use crate::ops::follow::Planned;

/// The default limit of [`BakeOptions::max_output`](crate::BakeOptions::max_output): 4 GiB
/// (also the largest GLB).
pub const DEFAULT_MAX_OUTPUT: u64 = 4 << 30;

/// Refuses a bake whose new animation data could exceed `limit` bytes (the bake's
/// `max_output`, [`DEFAULT_MAX_OUTPUT`] when unset) when resampled with `options`.
///
/// The bound adds, for every distinct source sampler among the `selected` translation
/// `channels` (those a binding will replace left out) and every `planned` binding,
/// [`key_bound`] keys (from its duration, key rate and source keys) of 16 bytes (LINEAR: a time
/// and a position) or 40 bytes (CUBICSPLINE: a time, a position and two tangents); with the
/// `uniform:M` method, the largest chord table (16 bytes an entry, `M` entries a segment) is
/// added; with `orient`, each oriented node's rotation keys (see `rotation_bytes`); and for
/// every sampler (of an animation) of the channels that may follow a baked node's warp
/// (`followers`: given each channel's source keys, the most among the drivers each channel may
/// follow, see `retime::may_follow`), the most keys re-timing may write ([`key_limit`] of its
/// keys and its driver's), each a time and its values as `f32`s. It reads only the samplers'
/// key times (and with a velocity their values, for an upper bound of the length) and the
/// followers' accessor counts and types; nothing is resampled.
///
/// # Errors
///
/// [`ErrorKind::OutputLimit`] with the bound, the limit and the largest contributor; the error
/// of a sampler whose times cannot be read.
#[allow(
    clippy::too_many_arguments,
    reason = "what the bake will do, each a different input"
)]
pub(crate) fn check(
    asset: &Asset,
    channels: &[ChannelInfo],
    selected: &[bool],
    followers: impl FnOnce(&[usize]) -> Vec<Option<usize>>,
    planned: &[Planned],
    options: &ReparamOptions,
    orient: &OrientOptions,
    limit: u64,
) -> Result<(), ErrorKind> {
    let cubic = options.interpolation == OutputInterpolation::Cubic;
    let per_key: u64 = if cubic { 40 } else { 16 };
    let mut bound = Bound::new(options.method);
    for p in planned {
        let (keys, bytes) = p.key_bound();
        let turned = if p.orients() { rotation_bytes(keys) } else { 0 };
        bound.add(
            (keys as u64 * bytes as u64).saturating_add(turned),
            &|| p.place(&asset.doc),
            keys,
            p.segments(),
        );
    }
    let sources = sources(asset, channels, selected, planned);
    let velocity = matches!(options.timing, Timing::Velocity(_));
    let plan = sources.iter().flat_map(|ch| {
        [Some(ch.input), velocity.then_some(ch.output)]
            .into_iter()
            .flatten()
    });
    let cache = AccessorCache::new(asset.reader(), plan);
    // The keys of each source, for the channels that follow it.
    let mut lead_of: HashMap<(usize, usize, Interpolation), usize> = HashMap::new();
    for ch in sources {
        let (keys, duration) = keys_and_duration(&cache, ch, options.timing)?;
        if keys < 2 {
            continue;
        }
        let refines = cubic
            || options.speed != SpeedCurve::Constant
            || ch.interpolation == Interpolation::CubicSpline;
        let most = key_bound(duration, options.fps, keys, refines);
        lead_of.insert((ch.input, ch.output, ch.interpolation), keys);
        let turned = if orient.mode == Orient::None {
            0
        } else {
            let nodes = channels
                .iter()
                .zip(selected)
                .filter(|(c, s)| {
                    **s && c.node.is_some()
                        && (c.input, c.output, c.interpolation)
                            == (ch.input, ch.output, ch.interpolation)
                })
                .count() as u64;
            rotation_bytes(most).saturating_mul(nodes)
        };
        bound.add(
            (most as u64 * per_key).saturating_add(turned),
            &|| ch.place(),
            most,
            keys - 1,
        );
    }
    let lead: Vec<usize> = channels
        .iter()
        .map(|ch| {
            let source = (ch.input, ch.output, ch.interpolation);
            lead_of.get(&source).copied().unwrap_or(0)
        })
        .collect();
    // One re-timing per sampler of an animation, as the bake does.
    let mut seen = HashSet::new();
    for (ch, driver) in channels.iter().zip(followers(&lead)) {
        let Some(driver_keys) = driver else { continue };
        if !seen.insert((ch.animation, ch.sampler)) {
            continue;
        }
        let Some((keys, per_key)) = follower_size(&asset.doc, ch) else {
            continue;
        };
        let most = key_limit(keys, driver_keys);
        bound.add(
            (most as u64).saturating_mul(per_key),
            &|| format!("{} (re-timed)", ch.place()),
            most,
            0,
        );
    }
    bound.within(limit)
}

/// The keys of `ch`'s sampler and the bytes of one re-timed key (a time and the values of a
/// key as `f32`s: for weights every target's, for CUBICSPLINE three of each), from its
/// accessors' counts and types; `None` when they do not say.
fn follower_size(doc: &Document, ch: &ChannelInfo) -> Option<(usize, u64)> {
    let field = |i: usize| {
        let a = doc.item_pick("accessors", i, &["count", "type"])?;
        let count = a.get("count")?.as_u64()?;
        let width = components(a.get("type")?.as_str()?)? as u64;
        Some((count, width))
    };
    let (keys, _) = field(ch.input)?;
    let (values, width) = field(ch.output)?;
    if keys == 0 {
        return None;
    }
    // Values of one key: a weights channel has several, a CUBICSPLINE one three times as many.
    let per_key = values
        .div_ceil(keys)
        .saturating_mul(width)
        .saturating_mul(4);
    Some((usize::try_from(keys).ok()?, per_key.saturating_add(4)))
}

/// The most bytes of the rotation keys that orient a motion of `keys` translation keys: as many
/// keys and at most [`MAX_ADDED`] more, of 20 bytes each (a time and a quaternion).
fn rotation_bytes(keys: usize) -> u64 {
    (keys as u64).saturating_add(MAX_ADDED as u64) * 20
}

/// The distinct source samplers of the `selected` channels that will be resampled: not STEP,
/// and not the translation of a mover whose binding writes into that animation.
fn sources<'a>(
    asset: &Asset,
    channels: &'a [ChannelInfo],
    selected: &[bool],
    planned: &[Planned],
) -> Vec<&'a ChannelInfo> {
    // The translation channels bindings replace are not baked on their own.
    let animations = Names::animations(&asset.doc);
    let replaced: BTreeSet<(usize, usize)> = planned
        .iter()
        .filter_map(|p| Some((animations.first_named(p.animation())?, p.mover())))
        .collect();
    let mut seen = HashSet::new();
    let mut sources = Vec::new();
    for (ch, &sel) in channels.iter().zip(selected) {
        let replaced = ch.node.is_some_and(|n| {
            ch.target == Target::Translation && replaced.contains(&(ch.animation, n))
        });
        if sel
            && !replaced
            && ch.interpolation != Interpolation::Step
            && seen.insert((ch.input, ch.output, ch.interpolation))
        {
            sources.push(ch);
        }
    }
    sources
}

/// The source keys of `ch`'s sampler and the duration of its new motion under `timing` (with a
/// velocity, from an upper bound of the path's length).
fn keys_and_duration(
    cache: &AccessorCache<'_>,
    ch: &ChannelInfo,
    timing: Timing,
) -> Result<(usize, f64), ErrorKind> {
    if let Timing::Velocity(v) = timing {
        let track = read_track_from(cache, ch)?;
        return Ok((track.len(), track.length_bound() / v));
    }
    let times = cache.read(ch.input, &["SCALAR"]).map_err(ErrorKind::from)?;
    let (first, last) = (times.data[0], times.data[times.data.len() - 1]);
    let duration = match timing {
        Timing::Duration(d) => d,
        _ => f64::from(last) - f64::from(first),
    };
    Ok((times.data.len(), duration))
}

/// The bound being added up: its total, its largest part, and with the `uniform:M` method the
/// largest chord table (which is built one path at a time).
struct Bound {
    total: u64,
    largest: (u64, String),
    /// `M`, with the `uniform:M` method.
    steps: Option<u64>,
    table: (u64, String),
}

impl Bound {
    fn new(method: Method) -> Self {
        Bound {
            total: 0,
            largest: (0, String::new()),
            steps: match method {
                Method::Uniform { steps } => Some(u64::from(steps.clamp(1, 1 << 16))),
                _ => None,
            },
            table: (0, String::new()),
        }
    }

    /// Adds `bytes` for up to `keys` keys of the motion at `place`, along `segments` segments.
    fn add(&mut self, bytes: u64, place: &dyn Fn() -> String, keys: usize, segments: usize) {
        self.total = self.total.saturating_add(bytes);
        if bytes > self.largest.0 {
            self.largest = (bytes, format!("{}: up to {keys} keys", place()));
        }
        if let Some(steps) = self.steps {
            let entries = (segments as u64).saturating_mul(steps).saturating_add(1);
            let bytes = entries.saturating_mul(16);
            if bytes > self.table.0 {
                self.table = (
                    bytes,
                    format!("{}: a uniform:{steps} table of {entries} entries", place()),
                );
            }
        }
    }

    /// Refuses a bound over `limit`, naming its largest part.
    fn within(self, limit: u64) -> Result<(), ErrorKind> {
        let bytes = self.total.saturating_add(self.table.0);
        if bytes > limit {
            let (_, largest) = if self.table.0 > self.largest.0 {
                self.table
            } else {
                self.largest
            };
            return Err(ErrorKind::OutputLimit {
                bytes,
                limit,
                largest,
            });
        }
        Ok(())
    }
}
