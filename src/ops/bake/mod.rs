//! The bake operation: every selected translation channel of an asset, reparameterized by arc
//! length and written back into the document, after the movers along splines.
//!
//! The steps, one file each: [`select`] the channels; bound the output
//! ([`estimate`]) and bake the movers ([`follow`]) first; [`resample`]
//! every distinct source once (its [`data`] checked); write the result in place
//! ([`mod@write`]) or into [`copies`]; [`report`] what happened.

mod copies;
mod data;
mod report;
mod resample;
mod retime;
mod rotate;
mod select;
mod write;

use std::collections::BTreeSet;

use crate::error::{Error, ErrorKind, Result};
use crate::gltf::Asset;
use crate::gltf::animation::{self, ChannelInfo, Target};
use crate::gltf::scene::Links;
use crate::math::frame::along::OrientOptions;
use crate::math::reparam::ReparamOptions;
use crate::ops::estimate::{self, DEFAULT_MAX_OUTPUT};
use crate::ops::follow::{self, FollowOverrides, FollowSpec};

pub(crate) use copies::baked_name;
pub use report::{ChannelReport, Report, RetimedBy, Totals};
pub use retime::Retime;

/// Options of [`bake`]. Field names follow the command-line flags.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct BakeOptions {
    /// How each channel is resampled.
    pub reparam: ReparamOptions,
    /// How movers along splines (unless their binding says otherwise) and baked translation
    /// channels are turned to face along their motion.
    pub orient: OrientOptions,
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
    /// anything is resampled. `None`: [`DEFAULT_MAX_OUTPUT`].
    pub max_output: Option<u64>,
    /// Which channels move with a baked node and are re-timed by its warp (see [`Retime`]).
    pub retime: Retime,
    /// Write no record of the bake (`extras.arcbake`, see [`Record`](crate::Record)) on the
    /// samplers baked, and remove the record a baked sampler had.
    pub no_record: bool,
    /// Leave the speed of every channel before and after unmeasured: the report's
    /// `speed_cv_before` and `speed_cv_after` are `None` then, and nothing else changes (the
    /// written file is the same to the byte). Measuring costs a pass over every source and
    /// result track; the command line measures only for `--report` or `-v`.
    pub no_speed_stats: bool,
}

/// Channels from which a bake hands the memory a phase freed back to the system
/// ([`crate::memory::return_freed`]) before the next phase adds to its peak: a line of the
/// report and the work of a channel are each a few hundred bytes. Fewer, and the memory is
/// kept for reuse, as the binary's allocator settings intend (a batch of small files would
/// fault it in again for every file).
const MANY_CHANNELS: usize = 4096;

/// Bakes `asset` in place and reports what happened to every channel.
///
/// Every LINEAR or CUBICSPLINE translation channel (including `KHR_animation_pointer` channels
/// to `/nodes/N/translation`) that passes the filters is resampled with
/// [`reparameterize`](crate::reparameterize). Everything else stays exactly as it was,
/// including rotation, scale and weights channels that share a time accessor with a baked one.
/// A sampler shared with a channel that is not baked is never modified: the baked channel gets
/// a new sampler. Each accessor is decoded once, and samplers that read the same accessors with
/// the same interpolation are resampled once and share the new accessors.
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
    // Read once: which channels follow which driver depends on it throughout.
    let subtrees = retime::subtrees(&asset.doc, options.retime);
    let (followed, unchanged) = follow_first(asset, options, subtrees.as_ref()).map_err(fail)?;
    let channels = match unchanged {
        Some(channels) => channels,
        None => animation::channels(&asset.doc).map_err(fail)?,
    };
    let mut selected = select::after_bindings(&asset.doc, &channels, options, &followed.generated)
        .map_err(fail)?;
    let named = select::named_nodes(&asset.doc, options);
    let joints = select::skin_joints(&asset.doc, &channels, &mut selected, &named);
    let keep_warps = retime::may_lead(&asset.doc, &channels, options.retime, subtrees.as_ref());
    let mut groups =
        resample::resample(asset, &channels, &selected, options, &keep_warps).map_err(fail)?;
    // (animation, node) of every rotation `--orient` writes.
    let oriented: BTreeSet<(usize, usize)> = groups
        .works
        .iter()
        .flat_map(|w| w.turns.iter())
        .filter(|t| t.encoded.is_some())
        .map(|t| (t.animation, t.node))
        .collect();
    let plan = retime::plan(
        &asset.doc,
        &channels,
        &mut selected,
        &groups,
        options.retime,
        &named,
        &followed.generated,
        &oriented,
        subtrees.as_ref(),
    )
    .map_err(fail)?;
    retime::apply(asset, &channels, &plan, &mut groups).map_err(fail)?;
    // Re-timing many channels leaves their scratch lists freed in the workers' heaps, under the
    // peak that writing them out is still to reach.
    if plan.follower_of.len() >= MANY_CHANNELS {
        crate::memory::return_freed();
    }
    // Only the nodes still driving turn along their paths: a descendant's translation that
    // follows an ancestor's warp is no path of its own.
    let drivers: BTreeSet<(usize, usize)> = channels
        .iter()
        .enumerate()
        .filter(|&(i, c)| selected[i] && c.target == Target::Translation)
        .filter_map(|(_, c)| c.node.map(|n| (c.animation, n)))
        .collect();
    for w in &mut groups.works {
        w.turns.retain(|t| drivers.contains(&(t.animation, t.node)));
    }
    let writes: Vec<bool> = (0..channels.len())
        .map(|i| selected[i] || plan.follower_of.contains_key(&i))
        .collect();
    let written = if options.keep_original {
        copies::write(asset, &channels, &writes, &mut groups)
    } else {
        write::in_place(asset, &channels, &writes, &mut groups)
    }
    .map_err(fail)?;
    let turns: Vec<_> = groups
        .works
        .iter_mut()
        .flat_map(|w| w.turns.iter_mut())
        .collect();
    let turned = rotate::write(asset, turns, &written.names).map_err(fail)?;
    // The edits are done: the animations (each of many samplers and their records) are kept
    // as text until the file is written.
    asset.doc.compact("animations");
    // What the edits let go of is handed back before the report, the last thing to grow.
    if channels.len() >= MANY_CHANNELS {
        crate::memory::return_freed();
    }
    let outcome = report::Decisions {
        selected: &selected,
        joints: &joints,
        plan: &plan,
    };
    let mut report = report::build(options, &channels, outcome, &groups, written, followed);
    report.notes.extend(turned.notes);
    Ok(report)
}

/// The movers along splines, baked first (the channels they write are new motion, not
/// re-timed), once the whole bake is bounded: nothing is resampled before the output is. Also
/// returns the file's channels when no mover changed them (none was planned).
fn follow_first(
    asset: &mut Asset,
    options: &BakeOptions,
    subtrees: Option<&Links>,
) -> Result<(follow::Outcome, Option<Vec<ChannelInfo>>), ErrorKind> {
    let before = animation::channels(&asset.doc)?;
    let planned = follow::plan(
        asset,
        &options.follow,
        &options.follow_overrides,
        &options.reparam,
        &options.orient,
    )?;
    // A filter may name the animation a binding creates: before the bindings, it matches nothing.
    let selected = select::select(&asset.doc, &before, options, false)?;
    let limit = options.max_output.unwrap_or(DEFAULT_MAX_OUTPUT);
    let followers = |lead: &[usize]| {
        retime::may_follow(
            &asset.doc,
            &before,
            &selected,
            options.retime,
            subtrees,
            lead,
        )
    };
    estimate::check(
        asset,
        &before,
        &selected,
        followers,
        &planned,
        &options.reparam,
        &options.orient,
        limit,
    )?;
    let unchanged = planned.is_empty().then_some(before);
    Ok((
        follow::apply(asset, planned, !options.no_record)?,
        unchanged,
    ))
}
