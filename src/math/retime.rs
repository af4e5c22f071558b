//! Re-timing a sampler by a [`TimeWarp`]: new keys whose values at every time `t` are the
//! source's at `w(t)`, so that a channel keeps moving with the baked node it belongs to.
//!
//! STEP keys move to `w⁻¹(t_k)`. LINEAR and CUBICSPLINE keys move there too, with keys added at
//! the new times where the warp bends (the new times of the driver's source keys) and then
//! wherever the output would stray from `source(w(t))` between keys (intervals halved). For a
//! LINEAR source under a constant-speed warp of a LINEAR driver, both are linear between these
//! keys, so the moved keys are exact. CUBICSPLINE tangents are the source's, scaled by `dw/dt`.

use std::cell::Cell;

use glam::DVec4;
use smallvec::{SmallVec, smallvec};

use crate::math::curve::cubic::Side;
use crate::math::track::Interpolation;
use crate::math::warp::TimeWarp;

/// The components of one value (a key's, or an interpolated one): on the stack for up to four
/// (a translation, rotation or scale), as re-timing measures millions of them.
type Value = SmallVec<[f64; 4]>;

/// Largest angle a re-timed rotation may be from the source at the warped time, radians.
pub const ROTATION_TOLERANCE: f64 = 1e-3;

/// Largest difference of any other re-timed value from the source at the warped time, as a
/// fraction of the channel's range (the largest extent of any component over its keys).
pub const VALUE_TOLERANCE: f64 = 1e-4;

/// Keys are added until the output is within this fraction of the tolerance where it is
/// checked, so that it is within the tolerance everywhere it is measured.
const REFINE_FRACTION: f64 = 0.25;

/// Most halvings of one key interval.
const MAX_DEPTH: u32 = 24;

/// Where inside an interval the refinement compares the output with the truth (denser near
/// the ends, where a warp that stands still, at a cusp of the driver's path, bends most).
const CHECK_POINTS: [f64; 7] = [1.0 / 16.0, 0.125, 0.25, 0.5, 0.75, 0.875, 15.0 / 16.0];

/// Points measured inside each output interval for the deviation the result reports.
const MEASURE_POINTS: usize = 16;

/// What a channel's values are, which decides how they are interpolated and compared.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ValueKind {
    /// Unit quaternions `[x, y, z, w]`: LINEAR is spherical (shortest path), values are compared
    /// by angle with either sign.
    Rotation,
    /// Anything else, component by component.
    Vector,
}

/// A sampler's keys, any width: `width` floats per element; one element per key, three
/// (`in-tangent, value, out-tangent`) for CUBICSPLINE.
#[derive(Clone, Debug, PartialEq)]
pub struct Keys {
    /// Interpolation.
    pub interpolation: Interpolation,
    /// Key times, seconds, never decreasing.
    pub times: Vec<f32>,
    /// Floats per element (4 for a rotation, 3 for a scale, the morph target count for
    /// weights).
    pub width: usize,
    /// The output elements, flat.
    pub outputs: Vec<f32>,
}

/// The result of [`retime`].
#[derive(Clone, Debug, PartialEq)]
pub struct Retimed {
    /// The new keys (same interpolation and width), times strictly increasing.
    pub keys: Keys,
    /// The largest deviation from `source(w(t))` measured: at every key, and on
    /// [`MEASURE_POINTS`] points inside every output interval but those of a LINEAR source where
    /// the warp is linear ([`TimeWarp::linear_between`]: there the output is the source's own
    /// interpolation, re-timed); radians for rotations, a fraction of the range otherwise.
    pub max_deviation: f64,
}

impl Keys {
    fn per_key(&self) -> usize {
        if self.interpolation == Interpolation::CubicSpline {
            3 * self.width
        } else {
            self.width
        }
    }

    /// Number of keys.
    pub fn len(&self) -> usize {
        self.times.len()
    }

    /// Whether there are no keys.
    pub fn is_empty(&self) -> bool {
        self.times.is_empty()
    }

    fn element(&self, k: usize, which: usize) -> &[f32] {
        let start = k * self.per_key() + which * self.width;
        &self.outputs[start..start + self.width]
    }

    /// The value of key `k`.
    fn value(&self, k: usize) -> Value {
        let which = usize::from(self.interpolation == Interpolation::CubicSpline);
        self.element(k, which)
            .iter()
            .map(|&x| f64::from(x))
            .collect()
    }

    fn tangent(&self, k: usize, which: usize) -> Value {
        self.element(k, which)
            .iter()
            .map(|&x| f64::from(x))
            .collect()
    }

    /// The key interval holding `t` (`k` with `times[k] ≤ t < times[k + 1]`; the later key of
    /// equal times), or `None` outside the keys.
    fn interval(&self, t: f64) -> Option<usize> {
        let n = self.times.len();
        if n < 2 || t < f64::from(self.times[0]) || t >= f64::from(self.times[n - 1]) {
            return None;
        }
        Some(self.times.partition_point(|&tk| f64::from(tk) <= t) - 1)
    }

    /// The value at `t` as a glTF viewer computes it (clamped outside the keys), before any
    /// normalization of rotations (CUBICSPLINE quaternions are normalized by the viewer; see
    /// [`distance`]).
    pub fn sample(&self, t: f64, kind: ValueKind) -> Vec<f64> {
        self.at(t, kind).into_vec()
    }

    /// [`Keys::sample`], on the stack for up to four components.
    fn at(&self, t: f64, kind: ValueKind) -> Value {
        match self.interval(t) {
            Some(k) => self.within(k, t, kind),
            None => self.outside(t),
        }
    }

    /// [`Keys::at`], looking for `t`'s interval from `cursor` (the interval found last, which it
    /// is left at): for many times in order, a step or two instead of a search each, and for a
    /// LINEAR rotation the interpolation of an interval set up once. The same values, to the
    /// bit.
    fn at_near(&self, t: f64, kind: ValueKind, cursor: &Cursor) -> Value {
        let n = self.times.len();
        // `times[k] ≤ t < times[k + 1]` makes `k` the interval `interval` finds.
        let inside = |k: usize| {
            k + 1 < n && f64::from(self.times[k]) <= t && t < f64::from(self.times[k + 1])
        };
        let hint = cursor.interval.get();
        let k = match [hint, hint + 1].into_iter().find(|&k| inside(k)) {
            Some(k) => k,
            None => match self.interval(t) {
                Some(k) => k,
                None => return self.outside(t),
            },
        };
        cursor.interval.set(k);
        if self.interpolation == Interpolation::Linear
            && kind == ValueKind::Rotation
            && self.width == 4
        {
            let slerp = match cursor.slerp.get() {
                Some((at, slerp)) if at == k => slerp,
                _ => {
                    let slerp = Slerp::new(&self.value(k), &self.value(k + 1));
                    cursor.slerp.set(Some((k, slerp)));
                    slerp
                }
            };
            return slerp.at(self.fraction(k, t));
        }
        self.within(k, t, kind)
    }

    /// Where `t` is in key interval `k`, from 0 at its start to 1 at its end.
    fn fraction(&self, k: usize, t: f64) -> f64 {
        let (a, b) = (f64::from(self.times[k]), f64::from(self.times[k + 1]));
        (t - a) / (b - a)
    }

    /// The value outside the keys: the first key's before them, the last key's after.
    fn outside(&self, t: f64) -> Value {
        let n = self.times.len();
        if n == 0 || t < f64::from(self.times[0]) {
            self.value(0)
        } else {
            self.value(n - 1)
        }
    }

    /// The value at `t` in key interval `k` (`times[k] ≤ t < times[k + 1]`).
    fn within(&self, k: usize, t: f64, kind: ValueKind) -> Value {
        let x = self.fraction(k, t);
        match self.interpolation {
            Interpolation::Step => self.value(k),
            Interpolation::Linear => {
                let (p, q) = (self.value(k), self.value(k + 1));
                lerp_or_slerp(&p, &q, x, kind)
            }
            Interpolation::CubicSpline => {
                let h = f64::from(self.times[k + 1]) - f64::from(self.times[k]);
                let (p0, m0) = (self.value(k), self.tangent(k, 2));
                let (p1, m1) = (self.value(k + 1), self.tangent(k + 1, 0));
                hermite(&p0, &m0, &p1, &m1, h, x)
            }
        }
    }

    /// The derivative at `t` (units per second) on `side` of a key, for CUBICSPLINE: a key's own
    /// in- or out-tangent at its time, the Hermite's derivative between keys; zero outside.
    fn derivative(&self, t: f64, side: Side) -> Value {
        let n = self.times.len();
        let zero: Value = smallvec![0.0; self.width];
        if n < 2 {
            return zero;
        }
        // A key at exactly t: its tangent on that side.
        let first = self.times.partition_point(|&tk| f64::from(tk) < t);
        let exact = (first < n && f64::from(self.times[first]) == t).then_some(first);
        if let Some(mut k) = exact {
            if side == Side::After {
                // The last of equal times starts the interval after.
                while k + 1 < n && self.times[k + 1] == self.times[k] {
                    k += 1;
                }
                return if k + 1 < n { self.tangent(k, 2) } else { zero };
            }
            return if k > 0 { self.tangent(k, 0) } else { zero };
        }
        let Some(k) = self.interval(t) else {
            return zero;
        };
        let (a, b) = (f64::from(self.times[k]), f64::from(self.times[k + 1]));
        let h = b - a;
        let x = (t - a) / h;
        let (p0, m0) = (self.value(k), self.tangent(k, 2));
        let (p1, m1) = (self.value(k + 1), self.tangent(k + 1, 0));
        (0..self.width)
            .map(|i| {
                let x2 = x * x;
                let dh00 = 6.0 * x2 - 6.0 * x;
                let dh10 = 3.0 * x2 - 4.0 * x + 1.0;
                let dh01 = -6.0 * x2 + 6.0 * x;
                let dh11 = 3.0 * x2 - 2.0 * x;
                (dh00 * p0[i] + dh10 * h * m0[i] + dh01 * p1[i] + dh11 * h * m1[i]) / h
            })
            .collect()
    }

    /// The largest extent of any component over the keys' values.
    fn range(&self) -> f64 {
        let mut range: f64 = 0.0;
        for c in 0..self.width {
            let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
            for k in 0..self.len() {
                let v = self.value(k)[c];
                lo = lo.min(v);
                hi = hi.max(v);
            }
            range = range.max(hi - lo);
        }
        range
    }
}

/// LINEAR interpolation as glTF plays it: spherical for rotations (quaternions), straight
/// otherwise.
fn lerp_or_slerp(p: &[f64], q: &[f64], x: f64, kind: ValueKind) -> Value {
    if kind == ValueKind::Rotation && p.len() == 4 {
        slerp(p, q, x)
    } else {
        p.iter().zip(q).map(|(p, q)| p + x * (q - p)).collect()
    }
}

/// The glTF spherical linear interpolation of two quaternions (shortest path, Appendix C of the
/// specification), falling back to a normalized lerp when they are nearly equal.
fn slerp(p: &[f64], q: &[f64], x: f64) -> Value {
    Slerp::new(p, q).at(x)
}

/// [`slerp`] between two quaternions, set up once for any number of fractions: the angle
/// between them and its sine (an arc cosine and a sine) do not depend on the fraction.
#[derive(Clone, Copy, Debug)]
struct Slerp {
    a: DVec4,
    /// The second quaternion, on the first one's side.
    b: DVec4,
    /// The angle between them, and its sine; `None` when they are nearly equal (a normalized
    /// lerp then).
    angle: Option<(f64, f64)>,
}

impl Slerp {
    fn new(p: &[f64], q: &[f64]) -> Self {
        let a = DVec4::from_slice(p);
        let mut b = DVec4::from_slice(q);
        let mut d = a.dot(b);
        if d < 0.0 {
            b = -b;
            d = -d;
        }
        let angle = (d <= 1.0 - 1e-12).then(|| {
            let theta = d.min(1.0).acos();
            (theta, theta.sin())
        });
        Slerp { a, b, angle }
    }

    /// The rotation at fraction `x` from the first quaternion to the second.
    fn at(&self, x: f64) -> Value {
        let (a, b) = (self.a, self.b);
        let out = match self.angle {
            None => a.lerp(b, x),
            Some((theta, s)) => a * ((1.0 - x) * theta).sin() / s + b * (x * theta).sin() / s,
        };
        Value::from_slice(&out.to_array())
    }
}

/// Where the last lookup in a sampler was ([`Keys::at_near`]): its key interval, and the
/// rotation interpolation set up in an interval (for LINEAR rotations), so that many times in
/// one interval cost a step each and set the interpolation up once.
#[derive(Debug, Default)]
pub(crate) struct Cursor {
    interval: Cell<usize>,
    slerp: Cell<Option<(usize, Slerp)>>,
}

impl Cursor {
    /// A cursor at key interval `k`.
    pub(crate) fn at(k: usize) -> Self {
        Cursor {
            interval: Cell::new(k),
            slerp: Cell::new(None),
        }
    }
}

/// The cubic Hermite segment of glTF's CUBICSPLINE at local `x`, tangents per second over an
/// interval of `h` seconds.
fn hermite(p0: &[f64], m0: &[f64], p1: &[f64], m1: &[f64], h: f64, x: f64) -> Value {
    let (x2, x3) = (x * x, x * x * x);
    let h00 = 2.0 * x3 - 3.0 * x2 + 1.0;
    let h10 = x3 - 2.0 * x2 + x;
    let h01 = -2.0 * x3 + 3.0 * x2;
    let h11 = x3 - x2;
    (0..p0.len())
        .map(|i| h00 * p0[i] + h10 * h * m0[i] + h01 * p1[i] + h11 * h * m1[i])
        .collect()
}

/// How far `a` is from `b`: for rotations the angle between them as unit quaternions (either
/// sign), radians; otherwise the largest component difference over `range` (absolute when the
/// channel never changes).
pub(crate) fn distance(a: &[f64], b: &[f64], kind: ValueKind, range: f64) -> f64 {
    match kind {
        ValueKind::Rotation if a.len() == 4 => {
            let (p, q) = (DVec4::from_slice(a), DVec4::from_slice(b));
            let (p, q) = (p.normalize_or_zero(), q.normalize_or_zero());
            let d = p.dot(q).abs().min(1.0);
            2.0 * (1.0 - d * d).max(0.0).sqrt().atan2(d)
        }
        _ => {
            let diff = a
                .iter()
                .zip(b)
                .map(|(x, y)| (x - y).abs())
                .fold(0.0, f64::max);
            if range > 0.0 { diff / range } else { diff }
        }
    }
}

/// A key of the re-timed output: its new time, and where it comes from.
#[derive(Clone, Copy, Debug)]
struct Candidate {
    time: f64,
    /// The source key it is (its value kept exactly), if any.
    key: Option<usize>,
}

/// Keys a re-timed sampler may gain beyond four times its own and its driver's together: room
/// for the halvings next to a cusp of the driver's path, where the warp stands vertical and no
/// key interval is short enough (a wheel's spin under a bob that reverses at its 7 interior
/// keys takes 800 keys for 17 of its own and 9 of its driver's).
pub(crate) const EXTRA_KEYS: usize = 1024;

/// The most keys the bake lets [`retime`] write for a source of `keys` keys re-timed by the warp
/// of a driver of `driver_keys` source keys: four times both together plus [`EXTRA_KEYS`], at
/// most [`MAX_KEYS`](crate::math::reparam::MAX_KEYS), and never fewer than
/// `keys + 2 × driver_keys`.
///
/// Re-timing writes the source keys and a key where the warp bends (the new time of each
/// interior key of the driver's source, and both ends of each hold frame: at most twice its
/// source keys), then adds keys where the output strays, up to the limit. So what it writes is
/// at most this: in proportion to the channel's own motion and its driver's path, not to how
/// finely the driver is resampled (an eased bake refines it), and however many channels follow
/// one driver.
pub(crate) fn key_limit(keys: usize, driver_keys: usize) -> usize {
    let moved = keys.saturating_add(driver_keys.saturating_mul(2));
    keys.saturating_add(driver_keys)
        .saturating_mul(4)
        .saturating_add(EXTRA_KEYS)
        .min(crate::math::reparam::MAX_KEYS)
        .max(moved)
}

/// Re-times `source` by `warp`: the result's value at every time `t` is the source's at `w(t)`,
/// within [`ROTATION_TOLERANCE`] radians for rotations and [`VALUE_TOLERANCE`] of the channel's
/// range otherwise, as measured between keys; `max_keys` bounds the keys written (at least the
/// moved source keys and a key at each bend of the warp are written). The interpolation and
/// width stay; key times come out strictly increasing as `f32` (source keys that the warp sends
/// to one stored time — inside a hold the warp passes in no time, or a jump of the source —
/// become one key, the last of them).
///
/// # Panics
///
/// If `source` has no keys.
pub fn retime(source: &Keys, kind: ValueKind, warp: &TimeWarp, max_keys: usize) -> Retimed {
    assert!(!source.is_empty(), "a sampler has at least one key");
    let range = source.range();
    let tolerance = match kind {
        ValueKind::Rotation => ROTATION_TOLERANCE,
        ValueKind::Vector => VALUE_TOLERANCE,
    };
    let mut candidates: Vec<Candidate> = (0..source.len())
        .map(|k| Candidate {
            time: stored_inverse(warp, f64::from(source.times[k])),
            key: Some(k),
        })
        .collect();
    let (first, last) = (candidates[0].time, candidates[candidates.len() - 1].time);
    if source.interpolation != Interpolation::Step {
        candidates.extend(
            warp.bends()
                .into_iter()
                .filter(|&t| t > first && t < last)
                .map(|time| Candidate { time, key: None }),
        );
    }
    candidates.sort_by(|a, b| a.time.total_cmp(&b.time));
    let candidates = strictly_increasing(candidates);
    // Times are asked for mostly in order: each lookup starts where the last one was found.
    let cursor = Cursor::default();
    let truth = |t: f64| source.at_near(warp.eval(t), kind, &cursor);
    // A LINEAR source re-timed where the warp is linear is the same interpolation between the
    // re-timed keys: only the keys are measured there.
    let linear = source.interpolation == Interpolation::Linear;
    let exact = |a: f64, b: f64| linear && warp.linear_between(a, b);
    let budget = max_keys.saturating_sub(candidates.len());
    let keys = match source.interpolation {
        Interpolation::Step => step_keys(source, &candidates),
        Interpolation::Linear => {
            let mut r = Refiner {
                truth: &truth,
                exact: &exact,
                kind,
                range,
                limit: REFINE_FRACTION * tolerance,
                budget,
            };
            r.linear(source, &candidates)
        }
        Interpolation::CubicSpline => {
            let mut r = Refiner {
                truth: &truth,
                exact: &exact,
                kind,
                range,
                limit: REFINE_FRACTION * tolerance,
                budget,
            };
            r.cubic(source, warp, &candidates)
        }
    };
    let max_deviation = measure(&keys, &truth, &exact, kind, range);
    Retimed {
        keys,
        max_deviation,
    }
}

/// The stored (`f32`) new time whose warped time is nearest `source_time`: `w⁻¹` rounded, or
/// one of its neighbours where the warp is steep (at a cusp of the driver's path it stands
/// still in source time, so one `f32` step of new time is a large step of source time).
fn stored_inverse(warp: &TimeWarp, source_time: f64) -> f64 {
    let t = warp.inverse(source_time) as f32;
    let off = |x: f32| (warp.eval(f64::from(x)) - source_time).abs();
    let best = [f32_step(t, false), t, f32_step(t, true)]
        .into_iter()
        .filter(|x| x.is_finite())
        .min_by(|a, b| off(*a).total_cmp(&off(*b)))
        .unwrap_or(t);
    f64::from(best)
}

/// The `f32` next to `x` (finite) upwards or downwards.
fn f32_step(x: f32, up: bool) -> f32 {
    if x == 0.0 {
        let tiny = f32::from_bits(1);
        return if up { tiny } else { -tiny };
    }
    let bits = x.to_bits();
    f32::from_bits(if (x > 0.0) == up { bits + 1 } else { bits - 1 })
}

/// Keeps one candidate per stored (`f32`) time, the last of each run (a moved source key wins
/// over a bend of the warp at the same time).
fn strictly_increasing(candidates: Vec<Candidate>) -> Vec<Candidate> {
    let mut out: Vec<Candidate> = Vec::with_capacity(candidates.len());
    for c in candidates {
        if let Some(last) = out.last_mut() {
            if c.time as f32 <= last.time as f32 {
                if c.key.is_some() || last.key.is_none() {
                    *last = c;
                }
                continue;
            }
        }
        out.push(c);
    }
    out
}

/// STEP: the source keys at their new times, values unchanged.
fn step_keys(source: &Keys, candidates: &[Candidate]) -> Keys {
    let mut times = Vec::with_capacity(candidates.len());
    let mut outputs = Vec::with_capacity(candidates.len() * source.width);
    for c in candidates {
        let k = c.key.expect("STEP keys are source keys only");
        times.push(c.time as f32);
        outputs.extend_from_slice(source.element(k, 0));
    }
    Keys {
        interpolation: Interpolation::Step,
        times,
        width: source.width,
        outputs,
    }
}

/// Adds keys where the output strays from the truth, and builds the output.
struct Refiner<'a> {
    truth: &'a dyn Fn(f64) -> Value,
    /// Whether the output between two key times is known to be the truth (up to rounding).
    exact: &'a dyn Fn(f64, f64) -> bool,
    kind: ValueKind,
    range: f64,
    limit: f64,
    budget: usize,
}

/// A CUBICSPLINE key of the output: time (as stored), value and tangents per second.
struct CubicKey {
    time: f32,
    value: Value,
    in_tangent: Value,
    out_tangent: Value,
}

impl Refiner<'_> {
    fn linear(&mut self, source: &Keys, candidates: &[Candidate]) -> Keys {
        let keys: Vec<(f32, Value)> = candidates
            .iter()
            .map(|c| {
                let t = c.time as f32;
                let v = match c.key {
                    Some(k) => source.value(k),
                    None => (self.truth)(f64::from(t)),
                };
                (t, v)
            })
            .collect();
        let mut out = Vec::with_capacity(keys.len());
        for pair in keys.windows(2) {
            out.push(pair[0].clone());
            self.split_linear(&pair[0], &pair[1], 0, &mut out);
        }
        out.push(keys.last().expect("at least one key").clone());
        let width = source.width;
        Keys {
            interpolation: Interpolation::Linear,
            times: out.iter().map(|k| k.0).collect(),
            width,
            outputs: out
                .iter()
                .flat_map(|k| k.1.iter().map(|&x| x as f32))
                .collect(),
        }
    }

    fn split_linear(
        &mut self,
        a: &(f32, Value),
        b: &(f32, Value),
        depth: u32,
        out: &mut Vec<(f32, Value)>,
    ) {
        let (ta, tb) = (f64::from(a.0), f64::from(b.0));
        let mid = (0.5 * (ta + tb)) as f32;
        if self.budget == 0 || depth >= MAX_DEPTH || mid <= a.0 || mid >= b.0 {
            return;
        }
        if (self.exact)(ta, tb) {
            return;
        }
        // The two keys as a sampler stores them (f32) and plays them.
        let stored = |v: &Value| v.iter().map(|&x| f64::from(x as f32)).collect::<Value>();
        let (p, q) = (stored(&a.1), stored(&b.1));
        let rotation =
            (self.kind == ValueKind::Rotation && p.len() == 4).then(|| Slerp::new(&p, &q));
        let played = |t: f64| {
            let x = (t - ta) / (tb - ta);
            match (t < tb, &rotation) {
                (false, _) => q.clone(),
                (true, Some(slerp)) => slerp.at(x),
                (true, None) => lerp_or_slerp(&p, &q, x, self.kind),
            }
        };
        let off = CHECK_POINTS.iter().any(|&f| {
            let t = ta + f * (tb - ta);
            distance(&played(t), &(self.truth)(t), self.kind, self.range) > self.limit
        });
        if !off {
            return;
        }
        let m = (mid, (self.truth)(f64::from(mid)));
        self.split_linear(a, &m, depth + 1, out);
        if self.budget == 0 {
            return;
        }
        self.budget -= 1;
        out.push(m.clone());
        self.split_linear(&m, b, depth + 1, out);
    }

    fn cubic(&mut self, source: &Keys, warp: &TimeWarp, candidates: &[Candidate]) -> Keys {
        let key_at = |t: f32, source_key: Option<usize>| {
            let t64 = f64::from(t);
            let ts = match source_key {
                Some(k) => f64::from(source.times[k]),
                None => warp.eval(t64),
            };
            let value = match source_key {
                Some(k) => source.value(k),
                None => source.at(ts, ValueKind::Vector),
            };
            let scale = |d: Value, r: f64| d.into_iter().map(|x| x * r).collect::<Value>();
            CubicKey {
                time: t,
                value,
                in_tangent: scale(
                    source.derivative(ts, Side::Before),
                    warp.rate(t64, Side::Before),
                ),
                out_tangent: scale(
                    source.derivative(ts, Side::After),
                    warp.rate(t64, Side::After),
                ),
            }
        };
        let keys: Vec<CubicKey> = candidates
            .iter()
            .map(|c| key_at(c.time as f32, c.key))
            .collect();
        let mut out: Vec<CubicKey> = Vec::with_capacity(keys.len());
        let n = keys.len();
        let mut iter = keys.into_iter();
        let mut prev = iter.next().expect("at least one key");
        for next in iter {
            let mut inner = Vec::new();
            self.split_cubic(&prev, &next, 0, &key_at, &mut inner);
            out.push(prev);
            out.extend(inner);
            prev = next;
        }
        out.push(prev);
        debug_assert!(out.len() >= n);
        let width = source.width;
        let mut outputs = Vec::with_capacity(out.len() * 3 * width);
        for k in &out {
            for part in [&k.in_tangent, &k.value, &k.out_tangent] {
                outputs.extend(part.iter().map(|&x| x as f32));
            }
        }
        Keys {
            interpolation: Interpolation::CubicSpline,
            times: out.iter().map(|k| k.time).collect(),
            width,
            outputs,
        }
    }

    fn split_cubic(
        &mut self,
        a: &CubicKey,
        b: &CubicKey,
        depth: u32,
        key_at: &dyn Fn(f32, Option<usize>) -> CubicKey,
        out: &mut Vec<CubicKey>,
    ) {
        let (ta, tb) = (f64::from(a.time), f64::from(b.time));
        let mid = (0.5 * (ta + tb)) as f32;
        if self.budget == 0 || depth >= MAX_DEPTH || mid <= a.time || mid >= b.time {
            return;
        }
        let h = tb - ta;
        let off = CHECK_POINTS.iter().any(|&f| {
            let v = hermite(&a.value, &a.out_tangent, &b.value, &b.in_tangent, h, f);
            distance(&v, &(self.truth)(ta + f * h), self.kind, self.range) > self.limit
        });
        if !off {
            return;
        }
        let m = key_at(mid, None);
        self.split_cubic(a, &m, depth + 1, key_at, out);
        if self.budget == 0 {
            return;
        }
        self.budget -= 1;
        let mut tail = Vec::new();
        self.split_cubic(&m, b, depth + 1, key_at, &mut tail);
        out.push(m);
        out.extend(tail);
    }
}

/// The largest deviation of `keys` from `truth`, at every key and at [`MEASURE_POINTS`] points
/// inside every interval that is not `exact` (where the output is known to be the truth up to
/// rounding, the keys alone are measured).
fn measure(
    keys: &Keys,
    truth: &dyn Fn(f64) -> Value,
    exact: &dyn Fn(f64, f64) -> bool,
    kind: ValueKind,
    range: f64,
) -> f64 {
    let mut worst: f64 = 0.0;
    let n = keys.len();
    // A STEP key's stored time may round to either side of the source key's warped time, where
    // the truth jumps: STEP output is measured inside its intervals only.
    let at_keys = keys.interpolation != Interpolation::Step;
    for k in 0..n {
        let t = f64::from(keys.times[k]);
        if at_keys {
            worst = worst.max(distance(&keys.at(t, kind), &truth(t), kind, range));
        }
        if k + 1 == n {
            break;
        }
        let next = f64::from(keys.times[k + 1]);
        if exact(t, next) {
            continue;
        }
        let h = next - t;
        let cursor = Cursor::at(k);
        for i in 1..=MEASURE_POINTS {
            let x = i as f64 / (MEASURE_POINTS + 1) as f64;
            let t = t + x * h;
            worst = worst.max(distance(
                &keys.at_near(t, kind, &cursor),
                &truth(t),
                kind,
                range,
            ));
        }
    }
    worst
}

#[cfg(test)]
mod tests;
