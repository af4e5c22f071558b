//! Coherent retiming: the channels that move with a baked node follow its time warp.
//!
//! A baked translation channel is a *driver*: its bake defines `w(t_new) = t_source`
//! ([`TimeWarp`]). With [`Retime::Node`] the node's own rotation, scale and weights channels
//! (and `KHR_animation_pointer` channels to `/nodes/N/…`) in the same animation are re-timed by
//! that warp; with [`Retime::Subtree`] (the default) so is every channel of its descendants in
//! that animation, their translations included: a descendant's translation is re-timed, not
//! reparameterized by its own arc length, unless `--node` names that descendant. A channel
//! follows the nearest driver among its node and the node's ancestors (a descendant named by
//! `--node` is a driver of its own subtree). A sampler shared by channels that follow two
//! drivers, or by a driver and a channel that follows another, is refused; a sampler shared
//! with a channel that is not re-timed stays as it is and the re-timed channels get a new one.

use std::collections::{BTreeMap, BTreeSet, HashMap};

use rayon::prelude::*;

use super::resample::{Groups, Retimed, SourceSummary, Summary, Work};
use crate::error::ErrorKind;
use crate::gltf::Asset;
use crate::gltf::animation::{ChannelInfo, Target};
use crate::gltf::cache::AccessorCache;
use crate::gltf::document::Document;
use crate::gltf::sampler;
use crate::gltf::scene::Links;
use crate::gltf::tracks::read_keys_from;
use crate::math::reparam::Skip;
use crate::math::retime::{ValueKind, key_limit, retime};
use crate::math::warp::TimeWarp;

/// Which channels move with a baked node (`--retime`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Retime {
    /// Only the translation is baked; nothing else changes (the behaviour before retiming).
    None,
    /// The node's own rotation, scale, weights and pointer channels follow its warp.
    Node,
    /// The node's and all its descendants' channels in the animation follow its warp.
    #[default]
    Subtree,
}

/// Who follows whom.
pub(super) struct Plan {
    /// Channel index → the driver channel it follows.
    pub follower_of: BTreeMap<usize, usize>,
    /// Driver channel → the channels that follow it, in file order.
    pub followers: BTreeMap<usize, Vec<usize>>,
}

/// The node a channel animates: its target node, or the node of a `/nodes/N/…` pointer.
fn node_of(ch: &ChannelInfo) -> Option<usize> {
    if let Some(n) = ch.node {
        return Some(n);
    }
    let Target::Pointer(p) = &ch.target else {
        return None;
    };
    let rest = p.strip_prefix("/nodes/")?;
    rest.split('/').next()?.parse().ok()
}

/// For every channel, whether [`plan`] could find it followers: another channel of its
/// animation animates its node (with [`Retime::Subtree`], its node or a descendant). Known
/// before anything is baked, so that only these channels' bakes keep their time warps (a warp
/// holds the whole path and its arc-length table). Linear in channels and nodes: a walk up the
/// hierarchy stops at the first node already counted twice.
pub(super) fn may_lead(
    doc: &Document,
    channels: &[ChannelInfo],
    mode: Retime,
    hierarchy: Option<&Links>,
) -> Vec<bool> {
    if mode == Retime::None {
        return vec![false; channels.len()];
    }
    let node_count = doc.len("nodes");
    // (animation, node) → channels of the animation on the node or below it, counted to 2.
    // A node's count is never below a descendant's, so a walk stops at a count of 2.
    let mut count: HashMap<(usize, usize), u8> = HashMap::new();
    for ch in channels {
        let mut at = node_of(ch).filter(|&n| n < node_count);
        while let Some(n) = at {
            let c = count.entry((ch.animation, n)).or_insert(0);
            if *c >= 2 {
                break;
            }
            *c += 1;
            at = hierarchy.and_then(|h| h.parent(n));
        }
    }
    channels
        .iter()
        .map(|ch| {
            ch.node
                .and_then(|n| count.get(&(ch.animation, n)))
                .is_some_and(|&c| c >= 2)
        })
        .collect()
}

/// For every channel that could follow a driver's warp once the `selected` channels are baked
/// (movers along splines lead nothing), the largest `lead` of the drivers it could follow: it
/// is not a selected translation of its own node, and a selected translation of its animation
/// moves its node (with [`Retime::Subtree`], its node or an ancestor); `lead` is given for
/// every channel (what matters is a selected translation's: its source keys). An
/// upper bound of what [`plan`] decides, known before anything is baked, for bounding the
/// output; `None` for a channel that follows nothing. Linear in channels and nodes: each
/// (animation, node) is looked up once.
pub(super) fn may_follow(
    doc: &Document,
    channels: &[ChannelInfo],
    selected: &[bool],
    mode: Retime,
    hierarchy: Option<&Links>,
    lead: &[usize],
) -> Vec<Option<usize>> {
    if mode == Retime::None {
        return vec![None; channels.len()];
    }
    let node_count = doc.len("nodes");
    // (animation, node) of every driver → the largest lead of its translations.
    let mut drivers: HashMap<(usize, usize), usize> = HashMap::new();
    for ((ch, &sel), &l) in channels.iter().zip(selected).zip(lead) {
        if let (true, Target::Translation, Some(n)) = (sel, &ch.target, ch.node) {
            let d = drivers.entry((ch.animation, n)).or_insert(0);
            *d = (*d).max(l);
        }
    }
    // (animation, node) → the largest lead of the drivers at the node and above it.
    let mut above: HashMap<(usize, usize), Option<usize>> = HashMap::new();
    let mut lead_at = |animation: usize, node: usize| -> Option<usize> {
        let mut path = Vec::new();
        let mut at = Some(node);
        let mut found = loop {
            let Some(n) = at.filter(|&n| n < node_count) else {
                break None;
            };
            if let Some(&known) = above.get(&(animation, n)) {
                break known;
            }
            path.push(n);
            at = hierarchy.and_then(|h| h.parent(n));
        };
        // From the top of the walk down: each node's drivers and everything above it.
        for &n in path.iter().rev() {
            if let Some(&d) = drivers.get(&(animation, n)) {
                found = Some(found.map_or(d, |f| f.max(d)));
            }
            above.insert((animation, n), found);
        }
        found
    };
    channels
        .iter()
        .zip(selected)
        .map(|(ch, &sel)| {
            let n = node_of(ch)?;
            let own_driver = sel && ch.target == Target::Translation;
            if own_driver {
                // Its own translation leads; it follows only a driver above it.
                let parent = hierarchy.and_then(|h| h.parent(n))?;
                lead_at(ch.animation, parent)
            } else {
                lead_at(ch.animation, n)
            }
        })
        .collect()
}

/// The hierarchy whose subtrees follow a driver with [`Retime::Subtree`], `None` otherwise: read
/// once for a bake and given to [`may_follow`], [`may_lead`] and [`plan`]. A hierarchy that
/// cannot be read (a node its own ancestor or a child of two) has no subtrees, only nodes.
pub(super) fn subtrees(doc: &Document, mode: Retime) -> Option<Links> {
    match mode {
        Retime::Subtree => Links::new(doc).ok(),
        _ => None,
    }
}

/// Whether a channel's values are rotations.
fn kind_of(ch: &ChannelInfo) -> ValueKind {
    match &ch.target {
        Target::Rotation => ValueKind::Rotation,
        Target::Pointer(p) if p.starts_with("/nodes/") && p.ends_with("/rotation") => {
            ValueKind::Rotation
        }
        _ => ValueKind::Vector,
    }
}

/// Which channels follow which driver, and the `selected` channels that stop being drivers
/// (unselected in place: a descendant's translation under a driver, unless `named`).
///
/// Drivers are the selected channels whose bake succeeded; `generated` channels (movers along
/// splines, `(animation, channel)`) never follow, nor do the rotations of drivers among the
/// `oriented` `(animation, node)` pairs, which `--orient` replaces.
///
/// # Errors
///
/// [`ErrorKind::Animation`] when a sampler is shared by channels of two drivers (or by a driver
/// and a channel of another), naming both.
#[allow(
    clippy::too_many_arguments,
    reason = "the bake's decisions so far, each a different input"
)]
pub(super) fn plan(
    doc: &Document,
    channels: &[ChannelInfo],
    selected: &mut [bool],
    groups: &Groups,
    mode: Retime,
    named: &BTreeSet<usize>,
    generated: &BTreeSet<(usize, usize)>,
    oriented: &BTreeSet<(usize, usize)>,
    hierarchy: Option<&Links>,
) -> Result<Plan, ErrorKind> {
    let mut plan = Plan {
        follower_of: BTreeMap::new(),
        followers: BTreeMap::new(),
    };
    // (animation, node) → driver channel.
    let mut drivers: BTreeMap<(usize, usize), usize> = BTreeMap::new();
    for (i, ch) in channels.iter().enumerate() {
        let baked = selected[i] && groups.of(ch).is_some_and(|w| w.result.is_ok());
        if let (true, Some(n)) = (baked, ch.node) {
            drivers.entry((ch.animation, n)).or_insert(i);
        }
    }
    if mode == Retime::None || drivers.is_empty() {
        return Ok(plan);
    }
    // Without a hierarchy (one that cannot be read has no subtrees to follow) only the baked
    // nodes' own channels are re-timed.
    let mode = match (mode, hierarchy) {
        (Retime::Subtree, None) => Retime::Node,
        _ => mode,
    };
    let node_count = doc.len("nodes");
    let animations: BTreeSet<usize> = drivers.keys().map(|k| k.0).collect();
    // Per animation: for every node, the driver it follows.
    let mut follows: BTreeMap<usize, Vec<Option<usize>>> = BTreeMap::new();
    for &a in &animations {
        let mut marked = vec![false; node_count];
        for (&(da, n), _) in drivers.range((a, 0)..(a + 1, 0)) {
            debug_assert_eq!(da, a);
            marked[n] = true;
        }
        if let (Retime::Subtree, Some(hierarchy)) = (mode, hierarchy) {
            // A driver under another stays one only when named.
            let nearest_above: Vec<Option<usize>> = hierarchy.nearest_marked(&marked);
            let mut keep = marked.clone();
            for n in 0..node_count {
                if marked[n] && !named.contains(&n) {
                    let above = hierarchy.parent(n).and_then(|p| nearest_above[p]);
                    if above.is_some() {
                        keep[n] = false;
                    }
                }
            }
            let nearest = hierarchy.nearest_marked(&keep);
            follows.insert(a, nearest);
        } else {
            follows.insert(a, (0..node_count).map(|n| marked[n].then_some(n)).collect());
        }
    }
    for (i, ch) in channels.iter().enumerate() {
        if generated.contains(&(ch.animation, ch.channel)) {
            continue;
        }
        let Some(table) = follows.get(&ch.animation) else {
            continue;
        };
        let Some(node) = node_of(ch).filter(|&n| n < node_count) else {
            continue;
        };
        let Some(driver_node) = table[node] else {
            continue;
        };
        // A driver's rotation that `--orient` replaces is not re-timed: the orientation takes
        // its place.
        if driver_node == node
            && ch.target == Target::Rotation
            && oriented.contains(&(ch.animation, node))
        {
            continue;
        }
        let driver = drivers[&(ch.animation, driver_node)];
        if driver == i {
            continue;
        }
        // The driver's own node: only its other channels follow (a second translation channel
        // of the same node stays as the bake leaves it).
        if driver_node == node && ch.target == Target::Translation && mode == Retime::Node {
            continue;
        }
        selected[i] = false;
        plan.follower_of.insert(i, driver);
        plan.followers.entry(driver).or_default().push(i);
    }
    refuse_shared(channels, selected, &plan)?;
    Ok(plan)
}

/// Refuses a sampler shared by channels that follow two drivers, or by a driver (or another
/// baked channel) and a follower.
fn refuse_shared(
    channels: &[ChannelInfo],
    selected: &[bool],
    plan: &Plan,
) -> Result<(), ErrorKind> {
    let mut users: BTreeMap<(usize, usize), Vec<usize>> = BTreeMap::new();
    for (i, ch) in channels.iter().enumerate() {
        users.entry((ch.animation, ch.sampler)).or_default().push(i);
    }
    let describe = |i: usize| {
        let ch = &channels[i];
        let node = ch
            .node_name
            .clone()
            .map(|n| format!("{n:?}"))
            .or_else(|| node_of(ch).map(|n| format!("node {n}")))
            .unwrap_or_else(|| "no node".to_string());
        format!("channel {} ({node} {})", ch.channel, ch.target.name())
    };
    for (&follower, &driver) in &plan.follower_of {
        let ch = &channels[follower];
        for &other in &users[&(ch.animation, ch.sampler)] {
            if other == follower {
                continue;
            }
            let problem = if selected[other] {
                Some(format!(
                    "is re-timed by the bake of {}, but its sampler {} is shared with {}, which \
                     is baked; give them separate samplers or pass --retime none",
                    describe(driver),
                    ch.sampler,
                    describe(other)
                ))
            } else {
                match plan.follower_of.get(&other) {
                    Some(&d) if d != driver => Some(format!(
                        "is re-timed by the bake of {}, but its sampler {} is shared with {}, \
                         which is re-timed by the bake of {}; give them separate samplers or \
                         pass --retime none",
                        describe(driver),
                        ch.sampler,
                        describe(other),
                        describe(d)
                    )),
                    _ => None,
                }
            };
            if let Some(problem) = problem {
                return Err(ErrorKind::Animation {
                    place: ch.place(),
                    problem: format!("{} {problem}", describe(follower)),
                });
            }
        }
    }
    Ok(())
}

/// Re-times every follower's sampler once by its driver's warp (`warps`, by work index) and adds
/// the results to `groups` (the driver samplers of channels that now follow are taken out), so
/// that the writers write them like baked samplers.
///
/// # Errors
///
/// A sampler that cannot be read.
pub(super) fn apply(
    asset: &Asset,
    channels: &[ChannelInfo],
    plan: &Plan,
    groups: &mut Groups,
) -> Result<(), ErrorKind> {
    // Samplers of channels that no longer drive: their resampling is not written.
    for &f in plan.follower_of.keys() {
        let ch = &channels[f];
        groups.work_of.remove(&(ch.animation, ch.sampler));
    }
    let live: BTreeSet<usize> = groups.work_of.values().copied().collect();
    for (w, work) in groups.works.iter_mut().enumerate() {
        if !live.contains(&w) {
            work.encoded = None;
        }
    }
    // One job per follower sampler, the first channel that reads it standing for it.
    let mut jobs: Vec<(usize, usize)> = Vec::new();
    let mut seen = BTreeSet::new();
    for (&f, &d) in &plan.follower_of {
        let ch = &channels[f];
        if seen.insert((ch.animation, ch.sampler)) {
            jobs.push((f, d));
        }
    }
    let plan_reads = jobs
        .iter()
        .flat_map(|&(f, _)| [channels[f].input, channels[f].output]);
    let cache = AccessorCache::new(asset.reader(), plan_reads);
    let warp_of = |d: usize| -> (&TimeWarp, usize) {
        let work = groups.of(&channels[d]).expect("drivers are baked");
        let warp = work.warp.as_ref().expect("drivers keep their warp");
        // The driver's source keys: what its warp bends at.
        (warp, work.source.as_ref().map_or(0, |s| s.keys))
    };
    let done: Vec<Result<Work, ErrorKind>> = jobs
        .par_iter()
        .map(|&(f, d)| {
            let (warp, driver_keys) = warp_of(d);
            retime_one(&cache, channels, f, warp, driver_keys)
        })
        .collect();
    drop(cache);
    // The first error in file order, whatever the threads' timing.
    if let Some(at) = done.iter().position(Result::is_err) {
        return done.into_iter().nth(at).expect("found above").map(|_| ());
    }
    // Grown once to its size: with tens of thousands of followers, growing by doubling held up
    // to twice the works' memory, and a copy of them at each step.
    groups.works.reserve_exact(done.len());
    // Every one is a work here (no error, checked above).
    for ((f, _), work) in jobs.into_iter().zip(done.into_iter().flatten()) {
        let ch = &channels[f];
        groups.works.push(work);
        groups
            .work_of
            .insert((ch.animation, ch.sampler), groups.works.len() - 1);
    }
    Ok(())
}

/// Reads and re-times the sampler of channel `c` by its driver's `warp` (of a driver of
/// `driver_keys` source keys, see [`key_limit`]).
fn retime_one(
    cache: &AccessorCache<'_>,
    channels: &[ChannelInfo],
    c: usize,
    warp: &TimeWarp,
    driver_keys: usize,
) -> Result<Work, ErrorKind> {
    let ch = &channels[c];
    let (keys, accessor_type) = read_keys_from(cache, ch)?;
    let kind = kind_of(ch);
    let out = retime(&keys, kind, warp, key_limit(keys.len(), driver_keys));
    let encoded = sampler::keys_accessors(&out.keys, &accessor_type);
    let (t0, t1) = (keys.times[0], keys.times[keys.len() - 1]);
    Ok(Work {
        channel: c,
        source: Some(SourceSummary {
            keys: keys.len(),
            t0,
            t1,
            cv: Some(0.0),
        }),
        result: Ok::<Summary, Skip>(Summary {
            interpolation: out.keys.interpolation,
            keys: out.keys.len(),
            t0: out.keys.times[0],
            t1: out.keys.times[out.keys.len() - 1],
            length: 0.0,
            cv: Some(0.0),
            arclen_error: 0.0,
            corners: 0,
            max_error: None,
        }),
        encoded: Some(Box::new(encoded)),
        record: None,
        turns: Vec::new(),
        warp: None,
        retimed: Some(Retimed {
            max_deviation: out.max_deviation,
            rotation: kind == ValueKind::Rotation,
        }),
    })
}
