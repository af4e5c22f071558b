//! Where the new keys go: the start, a grid at the key rate, one where each corner of the path
//! is reached, the end; near-duplicates merged; and for LINEAR output, keys between grid keys
//! where the straight interpolation of the distance would stray from `S(τ)`.

use super::{LINEAR_TOLERANCE, MAX_KEYS, MAX_REFINE, MERGE_FRACTION, REFINE_EXTRA, Skip};
use crate::math::arclen::ArclenTable;
use crate::math::speed::SpeedCurve;

/// What a candidate key is, which decides which of two keys too close together stays.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub(super) enum Kind {
    Grid,
    Corner(usize),
    Start,
    End,
}

impl Kind {
    pub(super) fn priority(self) -> u8 {
        match self {
            Kind::Grid => 0,
            Kind::Corner(_) => 1,
            Kind::Start | Kind::End => 2,
        }
    }
}

/// The keys of a motion from `t0` to `t1` (`duration` apart, as stored) at `fps`, with one at
/// the time each of `corners` (keys of the path, with their arc lengths in `table`, of total
/// `length`) is reached under `speed`, and one where each of `reach` (further source keys, for
/// CUBICSPLINE output) is; near-duplicates merged ([`dedupe`]). Also returns the budget of keys
/// the refinements may still add.
///
/// Every corner is kept, however close to another corner or the ends (closer than a frame, or
/// than 1e-3 of one): only keys that would share one `f32` time are merged, and only when they
/// are within [`LINEAR_TOLERANCE`] of the path length of each other. A `reach` key may give way
/// to any key at its `f32` time.
///
/// # Errors
///
/// [`Skip::CornersCollide`] when two corners further apart than that (or a corner and an end)
/// would be reached at one `f32` time, so that the path between them would be cut.
#[allow(
    clippy::too_many_arguments,
    reason = "the motion's parameters, each one number"
)]
pub(super) fn schedule(
    t0: f64,
    t1: f64,
    duration: f64,
    fps: f64,
    corners: &[usize],
    reach: &[usize],
    table: &ArclenTable,
    length: f64,
    speed: &SpeedCurve,
) -> Result<(Vec<(f64, Kind)>, usize), Skip> {
    let frame = 1.0 / fps;
    let merge = MERGE_FRACTION * frame;
    let mut corner_times = reach_times(corners, t0, duration, table, length, speed);
    sort_by_time(&mut corner_times);
    let capacity = (duration * fps) as usize + 2 + corner_times.len() + reach.len();
    // The grid, the corners and the reached keys are merged and deduplicated in one pass,
    // without a list of each beside the result.
    let keys = if reach.is_empty() {
        grid_with(t0, t1, frame, merge, &corner_times, capacity)
    } else {
        let mut extra = corner_times.clone();
        extra.extend(reach_times(reach, t0, duration, table, length, speed));
        sort_by_time(&mut extra);
        grid_with(t0, t1, frame, merge, &extra, capacity)
    };
    check_sorted_corners(&keys, &corner_times, table, length)?;
    // The keys refinement may add: as many again as the grid and corners, plus a few.
    let budget = (keys.len() + REFINE_EXTRA).min(MAX_KEYS.saturating_sub(keys.len()));
    Ok((keys, budget))
}

/// The time (from `t0`, over `duration`) at which the motion under `speed` reaches each of the
/// source keys `keys` (arc lengths in `table`, of total `length`), as corner keys; keys at the
/// ends of the path are left out.
pub(super) fn reach_times(
    keys: &[usize],
    t0: f64,
    duration: f64,
    table: &ArclenTable,
    length: f64,
    speed: &SpeedCurve,
) -> Vec<(f64, Kind)> {
    let mut out = Vec::with_capacity(keys.len());
    out.extend(keys.iter().filter_map(|&k| {
        let sigma = table.arclen_at_key(k) / length;
        if sigma <= 0.0 || sigma >= 1.0 {
            return None;
        }
        let tau = speed.inverse(sigma);
        Some((t0 + tau * duration, Kind::Corner(k)))
    }));
    out
}

/// Checks that every one of the `corners` (timed) is among the sorted `keys`, or shares its
/// `f32` time with a key kept in its stead at its place: within [`LINEAR_TOLERANCE`] of the
/// `length`, so that what is cut is below what the output is held to.
///
/// # Errors
///
/// [`Skip::CornersCollide`] otherwise.
pub(super) fn check_corners(
    keys: &[(f64, Kind)],
    mut corners: Vec<(f64, Kind)>,
    table: &ArclenTable,
    length: f64,
) -> Result<(), Skip> {
    sort_by_time(&mut corners);
    check_sorted_corners(keys, &corners, table, length)
}

/// [`check_corners`] of `corners` already in time order ([`sort_by_time`]).
fn check_sorted_corners(
    keys: &[(f64, Kind)],
    corners: &[(f64, Kind)],
    table: &ArclenTable,
    length: f64,
) -> Result<(), Skip> {
    let place = |kind: Kind| match kind {
        Kind::Start => 0.0,
        Kind::End => length,
        Kind::Corner(k) => table.arclen_at_key(k),
        Kind::Grid => f64::NAN,
    };
    // Both lists are walked once, in time order.
    let mut j = 0;
    for &(t, kind) in corners {
        let t = t as f32;
        while j < keys.len() && (keys[j].0 as f32) < t {
            j += 1;
        }
        match keys.get(j) {
            Some(k) if k.1 == kind => {}
            Some(k)
                if k.0 as f32 == t
                    && (place(k.1) - place(kind)).abs() <= LINEAR_TOLERANCE * length => {}
            _ => return Err(Skip::CornersCollide),
        }
    }
    Ok(())
}

/// The start `t0`, a grid every `frame` from it (while more than `merge` before `t1`) and the
/// end `t1`, merged with the sorted `extra` keys (a grid key before an extra key at the same
/// time) and deduplicated ([`dedupe`]) as they come, into a list of `capacity` to start with.
fn grid_with(
    t0: f64,
    t1: f64,
    frame: f64,
    merge: f64,
    extra: &[(f64, Kind)],
    capacity: usize,
) -> Vec<(f64, Kind)> {
    let mut out: Vec<(f64, Kind)> = Vec::with_capacity(capacity);
    let mut extra = extra.iter().copied().peekable();
    let mut push_before = |out: &mut Vec<(f64, Kind)>, key: (f64, Kind)| {
        while let Some(e) = extra.next_if(|e| e.0 < key.0) {
            dedupe_push(out, e, merge);
        }
        dedupe_push(out, key, merge);
    };
    push_before(&mut out, (t0, Kind::Start));
    let last = t1 - merge;
    let mut i = 1_usize;
    loop {
        let t = t0 + i as f64 * frame;
        if !(t < last) {
            break;
        }
        push_before(&mut out, (t, Kind::Grid));
        i += 1;
    }
    push_before(&mut out, (t1, Kind::End));
    for e in extra {
        dedupe_push(&mut out, e, merge);
    }
    out
}

/// One step of [`dedupe`]: `key` (not before the last key of `out`) added to `out`, or merged
/// with its last key.
#[inline]
fn dedupe_push(out: &mut Vec<(f64, Kind)>, key: (f64, Kind), merge: f64) {
    if let Some(last) = out.last_mut() {
        let grid = key.1 == Kind::Grid || last.1 == Kind::Grid;
        let close = (grid && key.0 - last.0 < merge) || key.0 as f32 <= last.0 as f32;
        if close {
            if key.1.priority() > last.1.priority() {
                *last = key;
            }
            return;
        }
    }
    out.push(key);
}

/// Sorts `keys` by time, stably (keys at one time keep their order).
fn sort_by_time(keys: &mut [(f64, Kind)]) {
    keys.sort_by(|a, b| a.0.total_cmp(&b.0));
}

/// Merges the `extra` keys (sorted here, stably) into the sorted `keys`.
pub(super) fn merge_sorted(keys: &mut Vec<(f64, Kind)>, mut extra: Vec<(f64, Kind)>) {
    if extra.is_empty() {
        return;
    }
    sort_by_time(&mut extra);
    let mut out = Vec::with_capacity(keys.len() + extra.len());
    let (mut i, mut j) = (0, 0);
    while i < keys.len() || j < extra.len() {
        let take_extra = j < extra.len() && (i >= keys.len() || extra[j].0 < keys[i].0);
        if take_extra {
            out.push(extra[j]);
            j += 1;
        } else {
            out.push(keys[i]);
            i += 1;
        }
    }
    *keys = out;
}

/// Drops grid keys that are closer than `merge` seconds to a neighbour, and keys that would not
/// be strictly increasing once stored as `f32`, keeping the more important key of each pair
/// (start and end over corners over grid keys). Corners, the start and the end are never
/// merged with each other for being close, only for sharing one `f32` time.
///
/// One pass is enough: `keys` are sorted, so a key that replaces the last one kept is later
/// than it, and only moves further from the key kept before; the result has no close pair left
/// (dedupe of it changes nothing).
pub(super) fn dedupe(keys: Vec<(f64, Kind)>, merge: f64) -> Vec<(f64, Kind)> {
    let mut out: Vec<(f64, Kind)> = Vec::with_capacity(keys.len());
    for key in keys {
        dedupe_push(&mut out, key, merge);
    }
    out
}

/// Adds keys inside intervals of LINEAR output where the straight interpolation of the
/// distance strays from `S(τ)` by more than [`LINEAR_TOLERANCE`] (at the midpoint, where a
/// smooth `S` strays most), halving them at most [`MAX_REFINE`] times and adding at most
/// `budget` keys. With constant speed nothing is added; eased curves on short clips get a few
/// keys where `S` bends most.
pub(super) fn refine_profile(
    keys: Vec<(f64, Kind)>,
    speed: &SpeedCurve,
    t0: f64,
    duration: f64,
    budget: &mut usize,
) -> Vec<(f64, Kind)> {
    if *speed == SpeedCurve::Constant {
        return keys;
    }
    let s = |t: f64| speed.eval(((f64::from(t as f32) - t0) / duration).clamp(0.0, 1.0));
    fn split(
        a: f64,
        b: f64,
        depth: u32,
        s: &impl Fn(f64) -> f64,
        out: &mut Vec<(f64, Kind)>,
        budget: &mut usize,
    ) {
        let mid = 0.5 * (a + b);
        if *budget == 0 || depth >= MAX_REFINE || mid as f32 <= a as f32 || mid as f32 >= b as f32 {
            return;
        }
        if (s(mid) - 0.5 * (s(a) + s(b))).abs() <= LINEAR_TOLERANCE {
            return;
        }
        split(a, mid, depth + 1, s, out, budget);
        if *budget == 0 {
            return;
        }
        *budget -= 1;
        out.push((mid, Kind::Grid));
        split(mid, b, depth + 1, s, out, budget);
    }
    let mut out = Vec::with_capacity(keys.len());
    for pair in keys.windows(2) {
        out.push(pair[0]);
        split(pair[0].0, pair[1].0, 0, &s, &mut out, budget);
    }
    out.push(*keys.last().expect("at least start and end"));
    out
}

/// The most keys [`reparameterize`](super::reparameterize) (or
/// [`reparameterize_path`](super::reparameterize_path)) writes for a motion of
/// `duration` seconds at `fps` along a path of `source_keys` keys (segments + 1): the grid, a
/// key per interior source key (corners) and the start and end keys, and when the output may be
/// refined (`refines`: an eased speed curve, a curved path or CUBICSPLINE output) as many again
/// plus [`REFINE_EXTRA`], never more than [`MAX_KEYS`]. Zero when the motion would be skipped
/// (no duration, collapsed, or too many keys).
///
/// It needs nothing but these four numbers, so a bake can be bounded before any work is done.
pub fn key_bound(duration: f64, fps: f64, source_keys: usize, refines: bool) -> usize {
    let frames = duration * fps;
    if !(frames.is_finite() && frames >= MERGE_FRACTION)
        || frames + source_keys as f64 > MAX_KEYS as f64
    {
        return 0;
    }
    let base = frames.floor() as usize + source_keys + 2;
    if refines {
        (2 * base + REFINE_EXTRA).min(base.max(MAX_KEYS))
    } else {
        base
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_dedupe_leaves_no_close_pair() {
        let merge = 0.01;
        // A grid key close to the start, a corner close to a grid key and to the key after it,
        // two keys one f32 apart, and the end close to a corner.
        let keys = vec![
            (0.0, Kind::Start),
            (0.004, Kind::Grid),
            (0.5, Kind::Grid),
            (0.508, Kind::Corner(1)),
            (0.516, Kind::Grid),
            (1.0, Kind::Grid),
            (1.0 + 1e-9, Kind::Grid),
            (1.995, Kind::Corner(2)),
            (2.0, Kind::End),
        ];
        let once = dedupe(keys, merge);
        assert_eq!(
            once,
            vec![
                (0.0, Kind::Start),
                (0.508, Kind::Corner(1)),
                (1.0, Kind::Grid),
                (1.995, Kind::Corner(2)),
                (2.0, Kind::End),
            ],
            "grid keys merge into their neighbours; a corner stays however close to the end"
        );
        assert_eq!(
            dedupe(once.clone(), merge),
            once,
            "a second pass changes nothing"
        );
        for pair in once.windows(2) {
            let grid = pair[0].1 == Kind::Grid || pair[1].1 == Kind::Grid;
            assert!(!grid || pair[1].0 - pair[0].0 >= merge);
            assert!((pair[1].0 as f32) > (pair[0].0 as f32));
        }
        // Corners merge only when they share one f32 time.
        let keys = vec![
            (1.0, Kind::Start),
            (1.0 + 1e-9, Kind::Corner(1)),
            (1.5, Kind::Corner(2)),
            (1.5 + 1e-6, Kind::Corner(3)),
            (2.0, Kind::End),
        ];
        assert_eq!(
            dedupe(keys, merge),
            vec![
                (1.0, Kind::Start),
                (1.5, Kind::Corner(2)),
                (1.5 + 1e-6, Kind::Corner(3)),
                (2.0, Kind::End),
            ]
        );
    }

    /// The schedule merges and deduplicates in one pass what `merge_sorted` then `dedupe` did in
    /// two: the same keys, in the same order, whatever the corners (ties with grid keys, keys
    /// closer than the merge distance, several on one f32 time, out of order).
    #[test]
    fn one_pass_merge_keeps_the_keys_of_two() {
        let merge = 1e-3 / 30.0;
        let mut next = crate::math::test_rng::uniform(0x2545_f491_4f6c_dd1d);
        for round in 0..200 {
            let (t0, t1) = (0.25, 0.25 + 2.0 * next() + 0.01);
            let frame = 1.0 / 30.0;
            let mut base = vec![(t0, Kind::Start)];
            base.extend(
                (1..)
                    .map(|i| t0 + f64::from(i) * frame)
                    .take_while(|&t| t < t1 - merge)
                    .map(|t| (t, Kind::Grid)),
            );
            base.push((t1, Kind::End));
            let mut extra: Vec<(f64, Kind)> = (0..(round % 40))
                .map(|k| {
                    let t = match k % 4 {
                        // On a grid key, a hair from one, or anywhere.
                        0 => base[(k * 7) % base.len()].0,
                        1 => base[(k * 5) % base.len()].0 + merge * 0.5,
                        2 => t0 + (t1 - t0) * next(),
                        _ => base[(k * 3) % base.len()].0 + 1e-9,
                    };
                    (t, Kind::Corner(k + 1))
                })
                .collect();
            // Out of order: the one pass sorts first too.
            extra.reverse();
            let mut two = base.clone();
            merge_sorted(&mut two, extra.clone());
            let two = dedupe(two, merge);
            sort_by_time(&mut extra);
            let one = grid_with(t0, t1, frame, merge, &extra, 0);
            assert_eq!(one, two, "round {round}");
        }
    }

    /// The keys of a 0.2 s clip at 30 fps.
    fn grid() -> Vec<(f64, Kind)> {
        let mut keys = vec![(0.0, Kind::Start)];
        keys.extend((1..6).map(|i| (f64::from(i) / 30.0, Kind::Grid)));
        keys.push((0.2, Kind::End));
        keys
    }

    #[test]
    fn refinement_adds_keys_where_s_bends_and_spends_its_budget() {
        let speed: SpeedCurve = "ease-in".parse().unwrap();
        let mut budget = 1000;
        let refined = refine_profile(grid(), &speed, 0.0, 0.2, &mut budget);
        let added = refined.len() - grid().len();
        assert!(added > 20, "{added} keys added");
        assert_eq!(budget, 1000 - added, "each key added is counted");
        // Sorted, the old keys kept, and every interval's midpoint within the tolerance.
        assert!(refined.windows(2).all(|w| w[0].0 < w[1].0));
        assert!(grid().iter().all(|k| refined.contains(k)));
        let s = |t: f64| speed.eval(t / 0.2);
        for w in refined.windows(2) {
            let (a, b) = (w[0].0, w[1].0);
            let mid = 0.5 * (a + b);
            let off = (s(mid) - 0.5 * (s(a) + s(b))).abs();
            assert!(off <= LINEAR_TOLERANCE, "[{a}, {b}]: {off:e}");
        }
        // The first interval, where S bends most (S'' = π²/4 at τ = 0), is halved most.
        let first = refined.iter().filter(|k| k.0 < 1.0 / 30.0).count();
        let last = refined.iter().filter(|k| k.0 > 5.0 / 30.0).count();
        assert!(
            first > last,
            "{first} keys in the first frame, {last} in the last"
        );
    }

    /// The clip's start and duration place τ: the same clip from t = 5 s gets the same keys,
    /// 5 s later, and the same keys in τ over twice the time the same number.
    #[test]
    fn refinement_measures_tau_from_the_clip_start() {
        let speed: SpeedCurve = "ease-in".parse().unwrap();
        let (mut b0, mut b5) = (1000, 1000);
        let at0 = refine_profile(grid(), &speed, 0.0, 0.2, &mut b0);
        let shifted: Vec<(f64, Kind)> = grid().iter().map(|&(t, k)| (t + 5.0, k)).collect();
        let at5 = refine_profile(shifted, &speed, 5.0, 0.2, &mut b5);
        assert_eq!(at0.len(), at5.len());
        for (a, b) in at0.iter().zip(&at5) {
            assert!((b.0 - 5.0 - a.0).abs() < 1e-5, "{a:?} vs {b:?}");
        }
        // Twice as long with the keys twice as far apart: the same τ, the same keys added.
        let mut b = 1000;
        let slower: Vec<(f64, Kind)> = grid().iter().map(|&(t, k)| (2.0 * t, k)).collect();
        let longer = refine_profile(slower, &speed, 0.0, 0.4, &mut b);
        assert_eq!(longer.len(), at0.len());
    }

    #[test]
    fn refinement_stops_when_the_budget_is_spent() {
        let speed: SpeedCurve = "ease-in-out".parse().unwrap();
        for start in [0, 1, 5] {
            let mut budget = start;
            let refined = refine_profile(grid(), &speed, 0.0, 0.2, &mut budget);
            assert_eq!(refined.len(), grid().len() + start, "budget {start}");
            assert_eq!(budget, 0);
            assert!(refined.windows(2).all(|w| w[0].0 < w[1].0));
        }
    }

    #[test]
    fn constant_speed_and_straight_s_add_nothing() {
        let mut budget = 10;
        let keys = refine_profile(grid(), &SpeedCurve::Constant, 0.0, 0.2, &mut budget);
        assert_eq!((keys, budget), (grid(), 10));
        // A long clip of a gentle curve: every 30 fps interval is within the tolerance.
        let mut long: Vec<(f64, Kind)> = vec![(0.0, Kind::Start)];
        long.extend((1..300).map(|i| (f64::from(i) / 30.0, Kind::Grid)));
        long.push((10.0, Kind::End));
        let speed: SpeedCurve = "ease-in-out".parse().unwrap();
        let keys = refine_profile(long.clone(), &speed, 0.0, 10.0, &mut budget);
        assert_eq!((keys, budget), (long, 10));
    }
}
