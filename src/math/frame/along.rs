//! Orientation along a motion: the rotation keys that make a mover face where it is going, at
//! the keys of its translation plus wherever a viewer's slerp between them would stray from the
//! frames of the motion.
//!
//! The frames come from [`up::frames`](super::up::frames) or [`rmf::frames`](super::rmf::frames)
//! (with [`bank::roll`](super::bank::roll) when asked), computed on the keys and on three points
//! inside each key interval; an interval whose slerp strays from those frames by more than
//! [`BETWEEN_TOLERANCE`] is halved, and the frames computed again, until none does.

use glam::{DQuat, DVec3};

use super::{Axis, Frame, bank, rmf, rotations, up};

/// Between keys, a LINEAR slerp of the rotation keeps the forward and up axes within this
/// angle (radians) of the frames of the motion, at the quarter points of every key interval
/// that is not a corner's turn (half the 2e-3 rad promised, for what lies between them).
pub const BETWEEN_TOLERANCE: f64 = 1e-3;

/// Most halvings of the key intervals.
const MAX_ROUNDS: usize = 16;

/// Most keys the halvings may add beyond the translation's (then the keys are written as they
/// are, and [`Oriented::between`] says how far they stray).
pub const MAX_ADDED: usize = 8192;

/// The width, seconds, of the moving average that smooths the bank angle (so that the corners of
/// a polyline give no steps).
pub const BANK_SMOOTHING: f64 = 0.25;

/// How a mover is turned along its motion.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Orient {
    /// Not at all: its rotation is left as it is.
    #[default]
    None,
    /// Forward along the tangent, up in the vertical plane through it (no roll).
    Up,
    /// Forward along the tangent, up turned as little as possible (rotation-minimizing frames).
    Rmf,
}

impl Orient {
    /// The names `--orient` takes.
    pub const NAMES: [(&'static str, Orient); 3] = [
        ("none", Orient::None),
        ("up", Orient::Up),
        ("rmf", Orient::Rmf),
    ];

    /// The mode a name means.
    pub fn parse(name: &str) -> Option<Orient> {
        Orient::NAMES.iter().find(|n| n.0 == name).map(|n| n.1)
    }

    /// The name of the mode.
    pub fn name(self) -> &'static str {
        Orient::NAMES
            .iter()
            .find(|n| n.1 == self)
            .map_or("none", |n| n.0)
    }
}

/// How to orient movers (the `--orient`, `--up-vector`, `--forward`, `--up-axis`, `--bank` and
/// `--bank-limit` settings).
#[derive(Clone, Debug, PartialEq)]
pub struct OrientOptions {
    /// The mode.
    pub mode: Orient,
    /// The world's up (any length but zero).
    pub world_up: DVec3,
    /// The node's own forward axis; `None`: `+Z`, or `-Z` for a node that carries a camera.
    pub forward: Option<Axis>,
    /// The node's own up axis (not parallel to the forward axis).
    pub up_axis: Axis,
    /// The bank factor of `atan(factor · v² · κ / 9.81)` (0: no banking).
    pub bank: f64,
    /// The largest bank angle, radians.
    pub bank_limit: f64,
}

impl Default for OrientOptions {
    fn default() -> Self {
        OrientOptions {
            mode: Orient::None,
            world_up: DVec3::Y,
            forward: None,
            up_axis: Axis::PosY,
            bank: 0.0,
            bank_limit: 45f64.to_radians(),
        }
    }
}

impl OrientOptions {
    /// The forward axis of a node (`carries_camera`: it has a camera, which looks down `-Z`).
    pub fn forward_of(&self, carries_camera: bool) -> Axis {
        self.forward.unwrap_or(if carries_camera {
            Axis::NegZ
        } else {
            Axis::PosZ
        })
    }
}

/// Where a mover is at one instant and which way it moves (unit length).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MotionPoint {
    /// Position.
    pub position: DVec3,
    /// Unit direction of motion.
    pub tangent: DVec3,
}

/// A key of the translation the rotation follows.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MotionKey {
    /// Its time, as stored.
    pub time: f32,
    /// The motion there; at a corner, with the direction arriving.
    pub point: MotionPoint,
    /// Whether the path turns at this key: the interval after it is where the mover turns to
    /// the new direction, in one key interval, so it is not refined.
    pub corner: bool,
}

/// The rotation keys of [`orient`].
#[derive(Clone, Debug, PartialEq)]
pub struct Oriented {
    /// Key times, strictly increasing: the translation's, and the added ones.
    pub times: Vec<f32>,
    /// World-space rotations, normalized and sign-continuous.
    pub rotations: Vec<DQuat>,
    /// Keys added between the translation's.
    pub added: usize,
    /// Keys whose direction of motion is within [`up::BLEND_ANGLE`] of the world up (in `up`
    /// mode their up axis is blended there, so their right axis is not exactly horizontal).
    pub blended: usize,
    /// The largest angle, radians, by which the slerp between keys strays from the frames of the
    /// motion at the points checked (corner turns excluded).
    pub between: f64,
}

/// Rotation keys that turn a node with its own axes `forward` and `options.up_axis` along the
/// motion with the translation `keys` (at least two, strictly increasing times), `at` giving the
/// motion at any time between them.
///
/// `closed`: the motion ends where it starts, with the same direction (for `rmf`, the twist
/// left at the seam is spread over the loop). Keys are added (by halving intervals) until slerp
/// stays within [`BETWEEN_TOLERANCE`] of the frames, at most [`MAX_ADDED`]. The frames are
/// exact at every key (the forward axis is the key's tangent, to rounding); after a corner key
/// the mover turns to the new direction by the next key. Returns `None` when `options.mode` is
/// [`Orient::None`] or fewer than two keys are given.
pub fn orient(
    keys: &[MotionKey],
    closed: bool,
    at: &dyn Fn(f64) -> MotionPoint,
    forward: Axis,
    options: &OrientOptions,
) -> Option<Oriented> {
    if options.mode == Orient::None || keys.len() < 2 {
        return None;
    }
    let original = keys.len();
    let mut keys = keys.to_vec();
    let mut round = 0;
    loop {
        let dense = Dense::new(&keys, at);
        let q = dense.rotations(closed, forward, options);
        let (between, split) = dense.check(&keys, &q, forward, options);
        let added = keys.len() - original;
        if split.is_empty() || round == MAX_ROUNDS || added >= MAX_ADDED {
            let mut rotations: Vec<DQuat> = dense.key_at.iter().map(|&j| q[j]).collect();
            for i in 1..rotations.len() {
                if rotations[i - 1].dot(rotations[i]) < 0.0 {
                    rotations[i] = -rotations[i];
                }
            }
            let limit = up::BLEND_ANGLE.sin();
            let world_up = options.world_up.normalize();
            return Some(Oriented {
                times: keys.iter().map(|k| k.time).collect(),
                rotations,
                added,
                blended: keys
                    .iter()
                    .filter(|k| k.point.tangent.cross(world_up).length() < limit)
                    .count(),
                between,
            });
        }
        keys = halved(&keys, &split, at, MAX_ADDED - added);
        round += 1;
    }
}

/// The keys and three points inside each interval that is not a corner's turn.
struct Dense {
    times: Vec<f32>,
    points: Vec<MotionPoint>,
    /// The index of each key among them.
    key_at: Vec<usize>,
}

impl Dense {
    fn new(keys: &[MotionKey], at: &dyn Fn(f64) -> MotionPoint) -> Dense {
        let mut d = Dense {
            times: Vec::with_capacity(4 * keys.len()),
            points: Vec::with_capacity(4 * keys.len()),
            key_at: Vec::with_capacity(keys.len()),
        };
        for (i, k) in keys.iter().enumerate() {
            d.key_at.push(d.times.len());
            d.times.push(k.time);
            d.points.push(k.point);
            let Some(next) = keys.get(i + 1) else { break };
            if k.corner {
                continue;
            }
            for f in [0.25, 0.5, 0.75] {
                let (a, b) = (f64::from(k.time), f64::from(next.time));
                let t = (a + f * (b - a)) as f32;
                if t > *d.times.last().expect("a key") && t < next.time {
                    d.times.push(t);
                    d.points.push(at(f64::from(t)));
                }
            }
        }
        d
    }

    /// The frames at every point, as the options ask.
    fn frames(&self, closed: bool, options: &OrientOptions) -> Vec<Frame> {
        let tangents: Vec<DVec3> = self.points.iter().map(|p| p.tangent).collect();
        let (no_roll, _) = up::frames(&tangents, options.world_up);
        let mut frames = match options.mode {
            Orient::Rmf => {
                let positions: Vec<DVec3> = self.points.iter().map(|p| p.position).collect();
                rmf::frames(&positions, &tangents, no_roll[0].up, closed)
            }
            _ => no_roll,
        };
        if options.bank != 0.0 {
            let positions: Vec<DVec3> = self.points.iter().map(|p| p.position).collect();
            let times: Vec<f64> = self.times.iter().map(|&t| f64::from(t)).collect();
            let ups: Vec<DVec3> = frames.iter().map(|f| f.up).collect();
            let roll = bank::roll(
                &positions,
                &times,
                &ups,
                options.bank,
                options.bank_limit,
                BANK_SMOOTHING,
            );
            frames = frames.iter().zip(roll).map(|(f, r)| f.rolled(r)).collect();
        }
        frames
    }

    fn rotations(&self, closed: bool, forward: Axis, options: &OrientOptions) -> Vec<DQuat> {
        rotations(&self.frames(closed, options), forward, options.up_axis)
    }

    /// The largest angle by which slerp between keys strays from the rotations `q` of the points
    /// inside their intervals, and the intervals where it is over the tolerance.
    fn check(
        &self,
        keys: &[MotionKey],
        q: &[DQuat],
        forward: Axis,
        options: &OrientOptions,
    ) -> (f64, Vec<usize>) {
        let (f, u) = (forward.vector(), options.up_axis.vector());
        let mut worst: f64 = 0.0;
        let mut split = Vec::new();
        for (i, key) in keys[..keys.len() - 1].iter().enumerate() {
            let (a, b) = (self.key_at[i], self.key_at[i + 1]);
            if key.corner || b == a + 1 {
                continue;
            }
            let (ta, tb) = (f64::from(self.times[a]), f64::from(self.times[b]));
            let mut over = false;
            for j in a + 1..b {
                let s = (f64::from(self.times[j]) - ta) / (tb - ta);
                let played = q[a].slerp(q[b], s);
                let err = (played * f)
                    .angle_between(q[j] * f)
                    .max((played * u).angle_between(q[j] * u));
                worst = worst.max(err);
                over |= err > BETWEEN_TOLERANCE;
            }
            if over {
                split.push(i);
            }
        }
        (worst, split)
    }
}

/// `keys` with a key at the middle of each interval of `split` (at most `budget` of them).
fn halved(
    keys: &[MotionKey],
    split: &[usize],
    at: &dyn Fn(f64) -> MotionPoint,
    budget: usize,
) -> Vec<MotionKey> {
    let mut out = Vec::with_capacity(keys.len() + split.len());
    let mut next = split.iter().peekable();
    let mut left = budget;
    for (i, k) in keys.iter().enumerate() {
        out.push(*k);
        if next.peek() == Some(&&i) {
            next.next();
            let b = keys[i + 1].time;
            let t = ((f64::from(k.time) + f64::from(b)) / 2.0) as f32;
            if left > 0 && t > k.time && t < b {
                left -= 1;
                out.push(MotionKey {
                    time: t,
                    point: at(f64::from(t)),
                    corner: false,
                });
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::TAU;

    /// A helix travelled in 4 s, speeding up, keys at 2 per second: too sparse for slerp
    /// alone (at an even pace the turn would be uniform about one axis, which slerp is).
    fn helix(t: f64) -> MotionPoint {
        let a = (t / 4.0).powi(2) * TAU;
        MotionPoint {
            position: DVec3::new(a.cos(), 0.3 * a, a.sin()),
            tangent: DVec3::new(-a.sin(), 0.3, a.cos()).normalize(),
        }
    }

    fn keys(n: usize, end: f64, at: &dyn Fn(f64) -> MotionPoint) -> Vec<MotionKey> {
        (0..=n)
            .map(|i| {
                let t = (i as f64 / n as f64 * end) as f32;
                MotionKey {
                    time: t,
                    point: at(f64::from(t)),
                    corner: false,
                }
            })
            .collect()
    }

    #[test]
    fn keys_are_added_until_slerp_stays_on_the_tangent() {
        let options = OrientOptions {
            mode: Orient::Up,
            ..OrientOptions::default()
        };
        let k = keys(8, 4.0, &helix);
        let o = orient(&k, false, &helix, Axis::PosZ, &options).unwrap();
        assert!(o.added > 0);
        assert!(o.between <= BETWEEN_TOLERANCE, "{}", o.between);
        assert_eq!(o.blended, 0);
        // Independently: the forward axis as played, against the helix's tangent, densely.
        for w in 0..o.times.len() - 1 {
            let (ta, tb) = (f64::from(o.times[w]), f64::from(o.times[w + 1]));
            for s in 0..=10 {
                let s = s as f64 / 10.0;
                let q = o.rotations[w].slerp(o.rotations[w + 1], s);
                let fwd = q * DVec3::Z;
                let want = helix(ta + s * (tb - ta)).tangent;
                assert!(
                    fwd.angle_between(want) < 2e-3,
                    "{}",
                    fwd.angle_between(want)
                );
                // The right axis stays near horizontal.
                assert!((q * DVec3::NEG_X).y.abs() < 2e-3);
            }
        }
        for w in o.rotations.windows(2) {
            assert!(w[0].dot(w[1]) >= 0.0);
        }
    }

    #[test]
    fn no_mode_no_keys() {
        let k = keys(8, 4.0, &helix);
        assert!(orient(&k, false, &helix, Axis::PosZ, &OrientOptions::default()).is_none());
        assert_eq!(Orient::parse("rmf"), Some(Orient::Rmf));
        assert_eq!(Orient::Up.name(), "up");
    }
}
