//! Before/after pictures of baked channels: speed against time, normalized distance against
//! time with the target `S(τ)`, and the path seen from above with dots at equal time steps, so
//! uneven spacing shows at a glance (and small arrows where the node faces, when it is oriented
//! along its path). 1200×800 pages, two channels a page; PNG or SVG.

mod heading;
mod render;

use std::path::{Path, PathBuf};

use glam::DVec3;

use crate::error::{Error, ErrorKind, Result};
use crate::gltf::Asset;
use crate::gltf::animation::Target;
use crate::gltf::atomic::Staged;
use crate::math::speed::SpeedCurve;
use crate::math::track::Track;

/// Page size in pixels: width and height.
pub const PLOT_SIZE: (u32, u32) = (render::WIDTH, render::HEIGHT);
use crate::ops::series;

/// The translation channels of `after` that differ from their counterpart in `before`
/// (same animation — or its `.baked` copy — and channel), or have none (movers along splines):
/// `(title, before track, after track, after headings)`.
#[allow(
    clippy::type_complexity,
    reason = "one row of the picture, unpacked at once"
)]
fn changed_channels(
    before: &Asset,
    after: &Asset,
) -> Result<Vec<(String, Option<Track>, Track, Vec<(DVec3, DVec3)>)>> {
    let b_channels = before.channels()?;
    let a_channels = after.channels()?;
    let b_names = crate::gltf::names::animation_names(&before.doc);
    let mut out = Vec::new();
    for ch in a_channels
        .iter()
        .filter(|c| c.target == Target::Translation)
    {
        let wanted = match ch.animation_name.as_deref() {
            Some(n) => b_names
                .iter()
                .enumerate()
                .position(|(a, b)| crate::ops::bake::baked_name(b.as_deref(), a) == n)
                .or_else(|| b_names.iter().position(|b| b.as_deref() == Some(n))),
            None => (ch.animation < b_names.len() && b_names[ch.animation].is_none())
                .then_some(ch.animation),
        };
        let counterpart = wanted.and_then(|a| {
            b_channels.iter().find(|b| {
                b.animation == a
                    && b.channel == ch.channel
                    && b.node == ch.node
                    && b.target == Target::Translation
            })
        });
        let after_track = after.track(ch)?;
        let before_track = match counterpart {
            Some(b) => {
                if before.channel_data(b)? == after.channel_data(ch)? {
                    continue;
                }
                Some(before.track(b)?)
            }
            None => None,
        };
        let anim = ch
            .animation_name
            .clone()
            .unwrap_or_else(|| format!("animation {}", ch.animation));
        let node = ch
            .node_name
            .clone()
            .or(ch.node.map(|n| format!("node {n}")))
            .unwrap_or_default();
        let arrows = heading::headings(after, &a_channels, ch, &after_track)?;
        out.push((
            format!("{anim} / {node}"),
            before_track,
            after_track,
            arrows,
        ));
    }
    Ok(out)
}

/// Draws every channel that `after` changed relative to `before` into `file` (`.png` or
/// `.svg`; more pages as `FILE-2.png`, …) against the target `speed`, and returns the files
/// written.
///
/// # Errors
///
/// An [`Error`] naming `file` when drawing or writing fails, or naming an asset whose channels
/// cannot be read.
pub fn plot(
    before: &Asset,
    after: &Asset,
    speed: &SpeedCurve,
    file: &Path,
) -> Result<Vec<PathBuf>> {
    let (pages, staged) = stage(before, after, speed, file)?;
    staged
        .commit()
        .map_err(|(at, e)| Error::new(at, ErrorKind::Write(e)))?;
    Ok(pages)
}

/// Draws as [`plot`] does, with the pages written in full but not yet in place: the caller
/// commits them (with other files) or drops them, which leaves nothing behind.
///
/// # Errors
///
/// As [`plot`], but for putting the files in place.
pub(crate) fn stage(
    before: &Asset,
    after: &Asset,
    speed: &SpeedCurve,
    file: &Path,
) -> Result<(Vec<PathBuf>, Staged)> {
    let ext = file
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    if !matches!(ext.as_deref(), Some("png" | "svg")) {
        return Err(Error::new(
            file,
            ErrorKind::Output("a picture must end in .png or .svg".into()),
        ));
    }
    let pictures: Vec<render::ChannelPicture> = changed_channels(before, after)?
        .into_iter()
        .map(|(title, b, a, headings)| {
            let after = series::track_series(&a);
            let before = b.as_ref().map(series::track_series);
            let target = series::target(speed, f64::from(a.start()), f64::from(a.end()));
            let mut points = after.path.clone();
            if let Some(b) = &before {
                points.extend(&b.path);
            }
            render::ChannelPicture {
                title,
                plane: series::best_plane(&points),
                before,
                after,
                target,
                headings,
            }
        })
        .collect();
    let heading = format!(
        "{}: {}, target speed curve {speed}",
        before.path().display(),
        match pictures.len() {
            0 => "no channel changed".to_string(),
            1 => "1 channel".to_string(),
            n => format!("{n} channels"),
        }
    );
    let mut staged = Staged::default();
    let pages = render::render(&heading, &pictures, file, &mut staged)
        .map_err(|m| Error::new(file, ErrorKind::Output(m)))?;
    Ok((pages, staged))
}
