//! A channel's sampler keys read as a [`Track`]: the source of every operation that measures or
//! resamples motion.

use std::collections::HashMap;

use glam::Vec3;

use super::Asset;
use super::accessor::FLOAT;
use super::animation::{self, ChannelInfo};
use super::cache::AccessorCache;
use super::json;
use crate::error::ErrorKind;
use crate::math::retime::Keys;
use crate::math::track::{Interpolation, Track};

/// Reads a translation sampler's keys as a [`Track`].
pub(crate) fn read_track(asset: &Asset, ch: &ChannelInfo) -> Result<Track, ErrorKind> {
    read_track_from(&AccessorCache::new(asset.reader(), []), ch)
}

/// [`read_track`] through `cache`, so that accessors shared by several samplers are decoded once.
pub(crate) fn read_track_from(
    cache: &AccessorCache<'_>,
    ch: &ChannelInfo,
) -> Result<Track, ErrorKind> {
    let input = cache
        .doc()
        .item("accessors", ch.input)
        .expect("checked by animation::channels");
    if json::u64_field(&input, "componentType") != Some(FLOAT) {
        return Err(ErrorKind::Accessor {
            index: ch.input,
            problem: "animation input (time) accessors must have FLOAT components".into(),
        });
    }
    let times = cache.read(ch.input, &["SCALAR"]).map_err(ErrorKind::from)?;
    let values = cache.read(ch.output, &["VEC3"]).map_err(ErrorKind::from)?;
    let values: Vec<Vec3> = values
        .data
        .chunks_exact(3)
        .map(|c| Vec3::new(c[0], c[1], c[2]))
        .collect();
    Track::new(ch.interpolation, times.data.clone(), values).map_err(|source| ErrorKind::Track {
        place: format!(
            "{} sampler {} (input accessor {}, output accessor {})",
            animation::animation_place(ch.animation, ch.animation_name.as_deref()),
            ch.sampler,
            ch.input,
            ch.output
        ),
        source,
    })
}

/// Reads any sampler's keys (rotation, scale, weights, pointers, translation) as [`Keys`],
/// with the type of its output accessor (`SCALAR`, `VEC2`, `VEC3` or `VEC4`).
///
/// # Errors
///
/// The input accessor is not `FLOAT`, an accessor cannot be read, or the output count is not
/// a whole number of elements per key.
pub(crate) fn read_keys_from(
    cache: &AccessorCache<'_>,
    ch: &ChannelInfo,
) -> Result<(Keys, String), ErrorKind> {
    let input = cache
        .doc()
        .item("accessors", ch.input)
        .expect("checked by animation::channels");
    if json::u64_field(&input, "componentType") != Some(FLOAT) {
        return Err(ErrorKind::Accessor {
            index: ch.input,
            problem: "animation input (time) accessors must have FLOAT components".into(),
        });
    }
    let kind = cache
        .doc()
        .item("accessors", ch.output)
        .and_then(|a| a.get("type").and_then(|t| t.as_str()).map(str::to_string))
        .unwrap_or_default();
    let times = cache.read(ch.input, &["SCALAR"]).map_err(ErrorKind::from)?;
    let values = cache
        .read(ch.output, &["SCALAR", "VEC2", "VEC3", "VEC4"])
        .map_err(ErrorKind::from)?;
    let per = if ch.interpolation == Interpolation::CubicSpline {
        3
    } else {
        1
    };
    let n = times.data.len();
    let floats = values.data.len();
    if n == 0 || floats == 0 || floats % (n * per) != 0 {
        return Err(ErrorKind::Animation {
            place: format!(
                "{} sampler {}",
                animation::animation_place(ch.animation, ch.animation_name.as_deref()),
                ch.sampler
            ),
            problem: format!(
                "output accessor {} has {floats} numbers for {n} keys, not a whole number per key",
                ch.output
            ),
        });
    }
    let keys = Keys {
        interpolation: ch.interpolation,
        times: times.data.clone(),
        width: floats / (n * per),
        outputs: values.data.clone(),
    };
    Ok((keys, kind))
}

/// Reads the track of every distinct source among `channels` once (the samplers that read the
/// same accessors with the same interpolation share one), in file order, and calls `f` with it
/// and the indices (into `channels`) of the channels that read it. One track is held at a time.
///
/// # Errors
///
/// The first source's read error, named after its first channel; or `f`'s.
pub(crate) fn tracks_by_source(
    asset: &Asset,
    channels: &[&ChannelInfo],
    mut f: impl FnMut(&Track, &[usize]) -> Result<(), ErrorKind>,
) -> Result<(), ErrorKind> {
    let mut groups: Vec<Vec<usize>> = Vec::new();
    let mut by_source: HashMap<(usize, usize, Interpolation), usize> = HashMap::new();
    for (i, ch) in channels.iter().enumerate() {
        let g = *by_source
            .entry((ch.input, ch.output, ch.interpolation))
            .or_insert_with(|| {
                groups.push(Vec::new());
                groups.len() - 1
            });
        groups[g].push(i);
    }
    let plan = groups
        .iter()
        .flat_map(|g| [channels[g[0]].input, channels[g[0]].output]);
    let cache = AccessorCache::new(asset.reader(), plan);
    for g in &groups {
        let track = read_track_from(&cache, channels[g[0]])?;
        f(&track, g)?;
    }
    Ok(())
}
