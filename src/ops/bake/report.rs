//! What a bake did, channel by channel, as data (the CLI writes it as JSON with `--report`).

use std::borrow::Cow;
use std::collections::BTreeMap;

use serde::Serialize;

use super::BakeOptions;
use super::resample::{Groups, Work};
use super::retime::Plan;
use super::write::Written;
use crate::gltf::animation::{ChannelInfo, Target};
use crate::ops::follow::{FollowReport, Outcome};
use crate::ops::orient::OrientReport;
use crate::ops::report::{Reason, Status, VERSION};

/// One channel's line of the report.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ChannelReport {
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
    /// Animated property (`translation`, `rotation`, … or a pointer).
    pub target: Cow<'static, str>,
    /// Baked or skipped.
    pub status: Status,
    /// Why it was skipped.
    pub reason: Option<Reason>,
    /// The reason in words.
    pub message: Option<String>,
    /// Interpolation of the source sampler.
    pub interpolation_in: &'static str,
    /// Interpolation written.
    pub interpolation_out: Option<&'static str>,
    /// Keys in the source sampler.
    pub keys_in: Option<usize>,
    /// Keys written.
    pub keys_out: Option<usize>,
    /// Source start time, seconds.
    pub t0_in: Option<f32>,
    /// Source end time, seconds.
    pub t1_in: Option<f32>,
    /// Written start time, seconds.
    pub t0_out: Option<f32>,
    /// Written end time, seconds.
    pub t1_out: Option<f32>,
    /// Path length in scene units.
    pub path_length: Option<f64>,
    /// Speed coefficient of variation of the source sampler.
    pub speed_cv_before: Option<f64>,
    /// Speed coefficient of variation of the written sampler.
    pub speed_cv_after: Option<f64>,
    /// Estimated arc-length error relative to the path length.
    pub arclen_error: Option<f64>,
    /// Corner keys added so the path is followed exactly.
    pub corner_keys: Option<usize>,
    /// The largest distance (scene units) between the written motion as a viewer plays it and
    /// the exact arc-length motion, with the key values rounded to `f32`: with `--keys fit`
    /// measured at 64 instants in every key interval, within `--tolerance`; with the grid at
    /// the quarters of every interval (a frame or less), from the written values, only when the
    /// report or `-v` measures speeds.
    pub max_error: Option<f64>,
    /// Name of the animation written (with `--keep-original`, the `.baked` copy).
    pub written_to: Option<String>,
    /// For a re-timed channel: the baked channel whose time warp it follows (boxed, as
    /// `orientation`: most lines have neither, and a file may have a line for each of tens of
    /// thousands of channels).
    pub retimed_by: Option<Box<RetimedBy>>,
    /// For a baked channel: the channels (indices within the animation) re-timed with it.
    pub retimed: Option<Vec<usize>>,
    /// For a re-timed channel: the largest deviation from the source at the warped time
    /// measured, between keys and at them (unit in `deviation_unit`).
    pub max_deviation: Option<f64>,
    /// `rad` (rotations, compared as quaternions of either sign) or `range` (a fraction of the
    /// channel's range).
    pub deviation_unit: Option<&'static str>,
    /// With `--orient`, the rotation channel written beside it for its node.
    pub orientation: Option<Box<OrientReport>>,
}

/// The baked channel a re-timed channel follows.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RetimedBy {
    /// Its channel index within the animation.
    pub channel: usize,
    /// Its node index.
    pub node: Option<usize>,
    /// Its node's name, if any.
    pub node_name: Option<String>,
}

/// Totals over a report's channels.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct Totals {
    /// Channels in the file.
    pub channels: usize,
    /// Channels baked.
    pub baked: usize,
    /// Channels skipped.
    pub skipped: usize,
    /// Channels re-timed with a baked node.
    pub retimed: usize,
    /// Source keys of the baked channels.
    pub keys_in: usize,
    /// Written keys of the baked channels.
    pub keys_out: usize,
    /// Largest arc-length error estimate over the baked channels.
    pub max_arclen_error: f64,
    /// The largest [`ChannelReport::max_error`] over the baked channels that have one.
    pub max_error: Option<f64>,
    /// Replaced accessors whose slots were reused.
    pub accessors_reused: usize,
    /// Bytes of replaced data removed from the buffers.
    pub bytes_removed: usize,
}

/// The report of one bake.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Report {
    /// `arcbake`.
    pub tool: &'static str,
    /// The tool's version.
    pub version: &'static str,
    /// Speed curve used.
    pub speed: String,
    /// One line per channel, in file order.
    pub channels: Vec<ChannelReport>,
    /// Totals.
    pub totals: Totals,
    /// Things worth knowing that are not errors (e.g. kept data).
    pub notes: Vec<String>,
    /// Movers baked along spline nodes.
    pub follow: Vec<FollowReport>,
}

impl Report {
    /// Whether the bake changed the motion: a channel baked or a mover followed. A file where
    /// nothing changed is written as it was read (`unchanged`).
    pub fn changed(&self) -> bool {
        self.totals.baked > 0 || self.follow.iter().any(|f| f.status == Status::Baked)
    }
}

/// What the bake decided for each channel.
pub(super) struct Decisions<'a> {
    /// Baked (resampled by arc length).
    pub selected: &'a [bool],
    /// Skin joints' translations left out.
    pub joints: &'a [bool],
    /// Who follows whom.
    pub plan: &'a Plan,
}

/// The report of a bake of `channels` (the `selected` ones resampled in `groups`, the plan's
/// followers re-timed), written as `written` says, after the movers along splines
/// (`followed`).
pub(super) fn build(
    options: &BakeOptions,
    channels: &[ChannelInfo],
    outcome: Decisions<'_>,
    groups: &Groups,
    written: Written,
    followed: Outcome,
) -> Report {
    let mut notes = followed.notes;
    for r in &followed.reports {
        notes.extend(r.notes.iter().cloned());
    }
    notes.extend(written.placed.notes.iter().cloned());
    let mut report = Report {
        tool: "arcbake",
        version: VERSION,
        speed: options.reparam.speed.to_string(),
        channels: Vec::with_capacity(channels.len()),
        totals: Totals {
            channels: channels.len(),
            accessors_reused: written.placed.freed_accessors,
            bytes_removed: written.placed.freed_bytes,
            ..Totals::default()
        },
        notes,
        follow: followed.reports,
    };
    for (i, ch) in channels.iter().enumerate() {
        if followed.generated.contains(&(ch.animation, ch.channel)) {
            continue;
        }
        let follows = outcome.plan.follower_of.get(&i);
        let work = if outcome.selected[i] || follows.is_some() {
            groups.of(ch)
        } else {
            None
        };
        let mut line = channel_report(ch, work, &written.names);
        if outcome.joints[i] && follows.is_none() {
            line.reason = Some(Reason::SkinJoint);
            line.message = Some(
                "the translation of a skin joint is part of the skeleton's pose, so it is not \
                 reparameterized; bake a driver above it to re-time it with that, or name the \
                 joint with --node to bake it as root motion"
                    .to_string(),
            );
        }
        if let Some(&d) = follows {
            let driver = &channels[d];
            line.status = Status::Retimed;
            line.retimed_by = Some(Box::new(RetimedBy {
                channel: driver.channel,
                node: driver.node,
                node_name: driver.node_name.clone(),
            }));
            let how = work.and_then(|w| w.retimed.as_ref());
            line.max_deviation = how.map(|r| r.max_deviation);
            line.deviation_unit = how.map(|r| if r.rotation { "rad" } else { "range" });
            line.path_length = None;
            line.speed_cv_before = None;
            line.speed_cv_after = None;
            line.arclen_error = None;
            line.corner_keys = None;
        }
        if let Some(f) = outcome.plan.followers.get(&i) {
            line.retimed = Some(f.iter().map(|&c| channels[c].channel).collect());
            let frames = work
                .and_then(|w| w.warp.as_ref())
                .map_or(0, |w| w.hold_frames().len());
            if frames > 0 {
                report.notes.push(format!(
                    "{} ({}): the bake passes {} in no time (holds are dropped), so {} \
                     re-timed with it {} what {} during each hold over one frame around the time \
                     it is passed",
                    ch.place(),
                    ch.node_name.as_deref().unwrap_or("translation"),
                    if frames == 1 {
                        "a hold".to_string()
                    } else {
                        format!("{frames} holds")
                    },
                    if f.len() == 1 {
                        "the channel".to_string()
                    } else {
                        format!("the {} channels", f.len())
                    },
                    if f.len() == 1 { "does" } else { "do" },
                    if f.len() == 1 { "it did" } else { "they did" },
                ));
            }
        }
        report.totals.add(&line);
        report.channels.push(line);
    }
    report
}

impl Totals {
    /// Counts one channel's line.
    fn add(&mut self, line: &ChannelReport) {
        match line.status {
            Status::Baked => {
                self.baked += 1;
                self.keys_in += line.keys_in.unwrap_or(0);
                self.keys_out += line.keys_out.unwrap_or(0);
                self.max_arclen_error = self.max_arclen_error.max(line.arclen_error.unwrap_or(0.0));
                if let Some(e) = line.max_error {
                    self.max_error = Some(self.max_error.map_or(e, |m| m.max(e)));
                }
            }
            Status::Retimed => self.retimed += 1,
            Status::Skipped => self.skipped += 1,
        }
    }
}

/// The line of channel `ch`, resampled by `group` (`None`: not selected); `written` names the
/// animation each animation's baked channels went to when it is not their own.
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
        // The names of the usual targets are not copied for every channel of a large file.
        target: ch
            .target
            .known_name()
            .map_or_else(|| Cow::Owned(ch.target.name().to_string()), Cow::Borrowed),
        status: Status::Skipped,
        reason: None,
        message: None,
        interpolation_in: ch.interpolation.as_gltf(),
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
        max_error: None,
        written_to: None,
        retimed_by: None,
        retimed: None,
        max_deviation: None,
        deviation_unit: None,
        orientation: None,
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
    line.speed_cv_before = source.cv;
    match &group.result {
        Err(skip) => {
            line.reason = Some(Reason::from(*skip));
            line.message = Some(skip.to_string());
        }
        Ok(baked) => {
            line.status = Status::Baked;
            line.interpolation_out = Some(baked.interpolation.as_gltf());
            line.keys_out = Some(baked.keys);
            line.t0_out = Some(baked.t0);
            line.t1_out = Some(baked.t1);
            line.path_length = Some(baked.length);
            line.speed_cv_after = baked.cv;
            line.arclen_error = Some(baked.arclen_error);
            line.corner_keys = Some(baked.corners);
            line.max_error = baked.max_error;
            line.orientation = group
                .turns
                .iter()
                .find(|t| t.animation == ch.animation && Some(t.node) == ch.node)
                .map(|t| Box::new(t.report.clone()));
            line.written_to = written
                .get(&ch.animation)
                .cloned()
                .or_else(|| ch.animation_name.clone());
        }
    }
    line
}
