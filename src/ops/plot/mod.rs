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
use crate::ops::record::Records;

/// Page size in pixels: width and height.
pub const PLOT_SIZE: (u32, u32) = (render::WIDTH, render::HEIGHT);
use crate::ops::series;

/// Which curve each channel is drawn against.
#[derive(Clone, Copy, Debug)]
pub enum TargetCurve<'a> {
    /// This curve, for every channel (a curve the user named).
    Given(&'a SpeedCurve),
    /// The curve the record of the channel's bake names (`extras.arcbake` on its sampler in the
    /// baked file), or this one for a channel without a record.
    Recorded(&'a SpeedCurve),
}

/// A changed channel: its title, its tracks before (none for a mover along a spline) and after,
/// the curve its record names, and its headings (position, direction) for the arrows.
type Changed = (
    String,
    Option<Track>,
    Track,
    Option<SpeedCurve>,
    Vec<(DVec3, DVec3)>,
);

/// The translation channels of `after` that differ from their counterpart in `before`
/// (same animation — or its `.baked` copy — and channel), or have none (movers along splines).
fn changed_channels(before: &Asset, after: &Asset) -> Result<Vec<Changed>> {
    let b_channels = before.channels()?;
    let a_channels = after.channels()?;
    let records = Records::of(after);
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
        let recorded = records.get(ch).and_then(|r| r.curve().ok());
        let arrows = heading::headings(after, &a_channels, ch, &after_track)?;
        out.push((
            format!("{anim} / {node}"),
            before_track,
            after_track,
            recorded,
            arrows,
        ));
    }
    Ok(out)
}

/// Draws every channel that `after` changed relative to `before` into `file` (`.png` or
/// `.svg`; more pages as `FILE-2.png`, …) against its `target` curve, and returns the files
/// written.
///
/// # Errors
///
/// An [`Error`] naming `file` when drawing or writing fails, or naming an asset whose channels
/// cannot be read.
pub fn plot(
    before: &Asset,
    after: &Asset,
    target: TargetCurve<'_>,
    file: &Path,
) -> Result<Vec<PathBuf>> {
    let (pages, staged) = stage(before, after, target, file)?;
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
    target: TargetCurve<'_>,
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
    let mut curves: Vec<String> = Vec::new();
    let changed = changed_channels(before, after)?;
    let many = changed.len() > 1;
    let pictures: Vec<render::ChannelPicture> = changed
        .into_iter()
        .map(|(title, b, a, recorded, headings)| {
            let after = series::track_series(&a);
            let before = b.as_ref().map(series::track_series);
            let speed = match (target, &recorded) {
                (TargetCurve::Given(s), _) | (TargetCurve::Recorded(s), None) => s,
                (TargetCurve::Recorded(_), Some(r)) => r,
            };
            let name = speed.to_string();
            if !curves.contains(&name) {
                curves.push(name.clone());
            }
            let title = if many {
                format!("{title} ({name})")
            } else {
                title
            };
            let target = series::target_of(speed, &a);
            let holds = series::holds(&a);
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
                holds,
            }
        })
        .collect();
    let speed = match (curves.as_slice(), target) {
        ([one], _) => format!("target speed curve {one}"),
        ([], TargetCurve::Given(s) | TargetCurve::Recorded(s)) => format!("target speed curve {s}"),
        _ => "target speed curve per channel".to_string(),
    };
    let heading = format!(
        "{}: {}, {speed}",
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
