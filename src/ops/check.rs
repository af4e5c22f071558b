//! `check`: a gate for CI. Every translation channel's speed is compared with the speed curve it
//! should have, and channels further from it than `max_cv` fail, so assets that were never baked
//! (or were baked with the wrong curve) stop the build. (Over many files:
//! [`check_files`](crate::check_files).)

use serde::Serialize;

use crate::error::Result;
use crate::gltf::Asset;
use crate::gltf::animation::Target;
use crate::math::arclen::{ArclenTable, DEFAULT_ACCURACY, Method};
use crate::math::speed::SpeedCurve;
use crate::math::track::Interpolation;
use crate::ops::record::Records;

/// The default `--max-cv`.
pub const DEFAULT_MAX_CV: f64 = 0.01;

/// Whether a channel passed.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Verdict {
    /// Its speed is within `max_cv` of the target.
    Pass,
    /// Its speed is further than `max_cv` from the target.
    Fail,
    /// Not a motion to measure (see the reason).
    Ignored,
}

/// One translation channel's result.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ChannelCheck {
    /// Animation index.
    pub animation: usize,
    /// Animation name, if any.
    pub animation_name: Option<String>,
    /// Channel index within the animation.
    pub channel: usize,
    /// Target node index, if any.
    pub node: Option<usize>,
    /// Target node name, if any.
    pub node_name: Option<String>,
    /// `LINEAR`, `CUBICSPLINE` or `STEP`.
    pub interpolation: Interpolation,
    /// Path length in scene units.
    pub length: f64,
    /// The speed's deviation from the target relative to the mean speed (see
    /// [`Track::speed_deviation`](crate::Track::speed_deviation)); the coefficient of variation
    /// for the constant curve.
    pub cv: f64,
    /// The speed curve it was compared with.
    pub speed: String,
    /// Pass, fail or ignored.
    pub verdict: Verdict,
    /// Why an ignored channel was ignored.
    pub reason: Option<String>,
}

/// Checks every translation channel of `asset` against a speed curve with the threshold
/// `max_cv`: `speed` when given; else the curve its sampler's record says it was baked with
/// (`extras.arcbake`, see [`Record`](crate::Record)); else, for the channel a binding writes (a mover's
/// `extras.follow_path`), the binding's curve; else constant speed.
///
/// Ignored, not failed: STEP channels, single keys, paths that do not move (zero length or only
/// `f32` noise), motions that take no time, and the channels of an animation whose baked copy
/// `<name>.baked` is in the file (the original kept by `--keep-original`), the translations of
/// skin joints, and translations of nodes under a node whose translation the same animation
/// moves (a bake re-times them with it rather than reparameterizing them).
///
/// # Errors
///
/// An [`Error`](crate::Error) naming the asset's file when its animations or bindings are
/// malformed.
pub fn check(asset: &Asset, speed: Option<&SpeedCurve>, max_cv: f64) -> Result<Vec<ChannelCheck>> {
    let channels = asset.channels()?;
    let bindings =
        crate::ops::follow::bindings(asset, &[], &crate::ops::follow::FollowOverrides::default())
            .map_err(|kind| crate::error::Error::new(asset.path(), kind))?;
    let records = Records::of(asset);
    let curve_of = |ch: &crate::gltf::animation::ChannelInfo| -> SpeedCurve {
        if let Some(s) = speed {
            return s.clone();
        }
        if let Some(curve) = records.get(ch).and_then(|r| r.curve().ok()) {
            return curve;
        }
        bindings
            .iter()
            .find(|b| {
                Some(b.info.mover) == ch.node
                    && ch.animation_name.as_deref() == Some(b.info.animation.as_str())
            })
            .map_or(SpeedCurve::Constant, |b| b.speed.clone())
    };
    let names = crate::gltf::names::animation_names(&asset.doc);
    let kept = |a: usize| {
        let copy = crate::ops::bake::baked_name(names[a].as_deref(), a);
        names.iter().any(|n| n.as_deref() == Some(copy.as_str()))
    };
    let translation: Vec<_> = channels
        .iter()
        .filter(|c| c.target == Target::Translation)
        .collect();
    // What a bake leaves to retiming: skin joints' translations, and translations of nodes
    // under a node whose translation the same animation moves.
    let joints = crate::gltf::scene::skin_joints(&asset.doc);
    let hierarchy = crate::gltf::scene::Hierarchy::new(&asset.doc).ok();
    let under_driver = |ch: &crate::gltf::animation::ChannelInfo| {
        let (Some(h), Some(node)) = (&hierarchy, ch.node) else {
            return false;
        };
        translation.iter().any(|o| {
            o.animation == ch.animation
                && o.node
                    .is_some_and(|n| n != node && h.is_ancestor_or_self(n, node))
        })
    };
    let mut out: Vec<Option<ChannelCheck>> = vec![None; translation.len()];
    // Samplers that read the same data are measured once (per speed curve).
    crate::gltf::tracks::tracks_by_source(asset, &translation, |track, users| {
        let length = if track.is_still() {
            0.0
        } else {
            ArclenTable::new(&track.path(), Method::Gauss, DEFAULT_ACCURACY).length()
        };
        let mut cv_of: Vec<(SpeedCurve, f64)> = Vec::new();
        for &i in users {
            let ch = translation[i];
            let ignore = if track.interpolation() == Interpolation::Step {
                Some("STEP interpolation")
            } else if track.len() < 2 {
                Some("one key")
            } else if !(length > 0.0) || crate::math::reparam::below_precision(track.values()) {
                Some("the path does not move")
            } else if !(track.end() > track.start()) {
                Some("the motion takes no time")
            } else if kept(ch.animation) {
                Some("original kept next to its baked copy")
            } else if ch
                .node
                .is_some_and(|n| joints.get(n).copied().unwrap_or(false))
            {
                Some("a skin joint's translation (part of the skeleton's pose)")
            } else if under_driver(ch) {
                Some("moves with an ancestor's translation (re-timed with it)")
            } else {
                None
            };
            let curve = curve_of(ch);
            let cv = if ignore.is_some() {
                0.0
            } else if let Some((_, cv)) = cv_of.iter().find(|(c, _)| *c == curve) {
                *cv
            } else {
                let cv = moving_deviation(track, &curve);
                cv_of.push((curve.clone(), cv));
                cv
            };
            out[i] = Some(ChannelCheck {
                animation: ch.animation,
                animation_name: ch.animation_name.clone(),
                channel: ch.channel,
                node: ch.node,
                node_name: ch.node_name.clone(),
                interpolation: track.interpolation(),
                length,
                cv,
                speed: curve.to_string(),
                verdict: match ignore {
                    Some(_) => Verdict::Ignored,
                    None if cv > max_cv => Verdict::Fail,
                    None => Verdict::Pass,
                },
                reason: ignore.map(str::to_string),
            });
        }
        Ok(())
    })
    .map_err(|kind| crate::error::Error::new(asset.path(), kind))?;
    Ok(out.into_iter().flatten().collect())
}

/// The speed deviation ([`Track::speed_deviation`](crate::Track::speed_deviation)) of each
/// moving stretch of `track` between its holds, each measured over its own time and length
/// against `curve`: the largest. Holds (stretches that do not move) are not measured.
fn moving_deviation(track: &crate::math::track::Track, curve: &SpeedCurve) -> f64 {
    crate::math::reparam::moving_stretches(track)
        .into_iter()
        .map(|(a, b)| {
            let part = track.keys_between(a, b);
            let length = ArclenTable::new(&part.path(), Method::Gauss, DEFAULT_ACCURACY).length();
            part.speed_deviation(curve, length)
        })
        .fold(0.0, f64::max)
}
