//! The time warp of a bake: for every time of the new motion, the source time at which the
//! source was at the same point of its path.
//!
//! A bake moves a node along its source's path by arc length, so each new time `t` has a source
//! time `w(t)`: the time the source reached the point the new motion is at. Everything that moves
//! with the node (its rotation, its wheels, a skeleton under it) keeps moving with it when it is
//! re-timed by the same warp: `value_new(t) = value_source(w(t))`.

use crate::math::arclen::ArclenTable;
use crate::math::curve::cubic::Side;
use crate::math::curve::path::Path;
use crate::math::speed::SpeedCurve;

/// `w(t_new) = t_source` of one baked motion: from the new time to the normalized time
/// `τ = (t − t0)/T`, the arc length `S(τ)·L`, the source path's parameter there (the same table
/// the bake placed its keys with) and the source time of that parameter (key `k` at its key
/// time, linear in the parameter between keys, as glTF samplers move).
///
/// Outside the new motion's span `w` is a shift: `w(t) = t − t0 + t0_source` before it and
/// `t − t1 + t1_source` after it, so keys of other channels outside the motion keep their
/// spacing.
///
/// Holds (source stretches of zero length, [`TimeWarp::holds`]) that keep their time in the
/// bake (`--holds pin` or `keep`) lie between the warps of the moving stretches, each resampled
/// on its own: across such a hold `w` is linear from the end of one stretch to the start of the
/// next, the identity when the hold kept its times, a shift when it kept its duration. Holds
/// that take no new time (`--holds drop`) are jumped over by the exact warp; so that what other
/// channels do during such a hold (a turn while standing still) is not lost, the warp crosses
/// each over one frame centred on the time the hold is passed ([`TimeWarp::hold_frames`]):
/// linearly from its value at the frame's start to its value at the frame's end. A jump of the
/// source (two keys at one time) is a stretch of new time over which `w` stands still.
///
/// Accuracy: `w` is exact up to the arc-length inversion (half the bake's `accuracy × L`), and
/// [`TimeWarp::inverse`] up to the speed curve's inverse (a few ulps of `S`).
///
/// The default warp is empty: the warp of no motion, which a bake that keeps no warp leaves in
/// its result; it has no span, and evaluating it panics.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct TimeWarp {
    /// The warps of the moving stretches, in time order, disjoint in new and in source time.
    pieces: Vec<Piece>,
}

/// How far past the times a straight segment starts and ends (in `f32` steps of time) an
/// interval may reach for [`TimeWarp::linear_between`] to count it as on the segment: key
/// times are stored as `f32`, so the keys at two bends of the warp are a rounding off them.
const LINEAR_SLACK: f64 = 2.0;

/// The warp of one motion along one path.
#[derive(Clone, Debug)]
struct Piece {
    t0: f64,
    duration: f64,
    speed: SpeedCurve,
    length: f64,
    path: Path,
    table: ArclenTable,
    /// The source time of every key of the path (the path's integer parameters).
    times: Vec<f64>,
    /// New-time intervals over which the warp crosses a hold linearly, with the exact warp's
    /// values at their ends.
    frames: Vec<(f64, f64, f64, f64)>,
}

impl PartialEq for Piece {
    /// Warps are equal when they are made of the same motion (the table is a function of it).
    fn eq(&self, other: &Self) -> bool {
        self.t0 == other.t0
            && self.duration == other.duration
            && self.speed == other.speed
            && self.length == other.length
            && self.path == other.path
            && self.times == other.times
    }
}

impl TimeWarp {
    /// The warp of a motion along `path` (arc lengths from `table`, of total `length > 0`) from
    /// `t0` for `duration > 0` seconds under `speed`, whose source reached the path's key `k` at
    /// `times[k]` (one time per key: segments + 1, never decreasing); holds are crossed over
    /// `frame` seconds.
    #[allow(
        clippy::too_many_arguments,
        reason = "the motion's parameters, each one number or part"
    )]
    pub(crate) fn new(
        path: Path,
        table: ArclenTable,
        speed: SpeedCurve,
        t0: f64,
        duration: f64,
        length: f64,
        times: Vec<f64>,
        frame: f64,
    ) -> Self {
        TimeWarp {
            pieces: vec![Piece::new(
                path, table, speed, t0, duration, length, times, frame,
            )],
        }
    }

    /// The warp of several motions one after the other (`warps` in time order, each ending, in
    /// new and in source time, no later than the next starts). Between two of them `w` is
    /// linear from the end of one to the start of the next: the identity across a hold that
    /// kept its times, a shift across one that kept its duration.
    pub(crate) fn joined(warps: Vec<TimeWarp>) -> Self {
        TimeWarp {
            pieces: warps.into_iter().flat_map(|w| w.pieces).collect(),
        }
    }

    /// The gaps between pieces: `(a, b, w(a), w(b))` in new and source time.
    fn gaps(&self) -> impl Iterator<Item = (f64, f64, f64, f64)> + '_ {
        self.pieces.windows(2).map(|p| {
            let (a, b) = (p[0].span().1, p[1].span().0);
            (a, b, p[0].source_span().1, p[1].source_span().0)
        })
    }

    /// The piece whose span (in new time, or in source time with `source`) holds `t`, or the
    /// last one starting before it (the first one before them all).
    fn piece(&self, t: f64, source: bool) -> &Piece {
        let start = |p: &Piece| {
            if source {
                p.source_span().0
            } else {
                p.span().0
            }
        };
        let i = self.pieces.partition_point(|p| start(p) <= t);
        &self.pieces[i.saturating_sub(1)]
    }

    /// The new-time intervals `(start, end)` over which the warp crosses a hold of the source
    /// the bake passed in no time (one frame each, centred on the time the bake passes it,
    /// merged where they overlap). Holds that keep their time (between pieces) have none.
    pub fn hold_frames(&self) -> Vec<(f64, f64)> {
        self.pieces.iter().flat_map(Piece::hold_frames).collect()
    }

    /// The new motion's start and end times, seconds.
    pub fn span(&self) -> (f64, f64) {
        let n = self.pieces.len();
        (self.pieces[0].span().0, self.pieces[n - 1].span().1)
    }

    /// The source motion's start and end times, seconds.
    pub fn source_span(&self) -> (f64, f64) {
        let n = self.pieces.len();
        (
            self.pieces[0].source_span().0,
            self.pieces[n - 1].source_span().1,
        )
    }

    /// `w(t)`: the source time at which the source was where the new motion is at time `t`
    /// (across a hold passed in no time, see [`TimeWarp::hold_frames`], linear over the hold's
    /// frame; across a hold that keeps its time, linear over it).
    pub fn eval(&self, t: f64) -> f64 {
        if let Some((a, b, wa, wb)) = self.gaps().find(|g| g.0 < t && t < g.1) {
            return wa + (t - a) / (b - a) * (wb - wa);
        }
        self.piece(t, false).eval(t)
    }

    /// Whether `w` is linear in `t` over `[a, b]` (new time): before or after the whole motion,
    /// inside a gap between moving stretches (a hold that keeps its time), or inside one
    /// stretch at constant speed where the motion stays on one straight segment of its path
    /// (to within [`LINEAR_SLACK`] steps of `f32` time at either end) and crosses no hold
    /// frame. There the source's LINEAR interpolation between two keys, re-timed, is the same
    /// interpolation between the re-timed keys, up to rounding and the arc-length table's
    /// accuracy: nothing between them need be measured.
    pub(crate) fn linear_between(&self, a: f64, b: f64) -> bool {
        if !(a <= b) || self.pieces.is_empty() {
            return false;
        }
        let (start, end) = self.span();
        if b <= start || a >= end || self.gaps().any(|g| g.0 <= a && b <= g.1) {
            return true;
        }
        self.pieces
            .iter()
            .find(|p| p.span().0 <= a && b <= p.span().1)
            .is_some_and(|p| p.linear_between(a, b))
    }

    /// `w⁻¹(t_source)`: the new time at which the new motion is where the source was at
    /// `t_source` (the first such time where the source jumps; a hold passed in no time maps
    /// every time to the one new time it is passed at, but for the hold frames: see
    /// [`TimeWarp::hold_frames`]).
    pub fn inverse(&self, source_time: f64) -> f64 {
        if let Some((a, b, wa, wb)) = self.gaps().find(|g| g.2 < source_time && source_time < g.3) {
            return a + (source_time - wa) / (wb - wa) * (b - a);
        }
        self.piece(source_time, true).inverse(source_time)
    }

    /// `dw/dt` at `t`, taken on `side` where `w` bends (at the new time of a source key, or
    /// where a hold starts or ends): `1` outside the motion. Where the exact rate is infinite
    /// (the source stands still, or `S'` is) the secant over a millionth of the duration on
    /// that side stands in.
    pub fn rate(&self, t: f64, side: Side) -> f64 {
        let inside = |g: &(f64, f64, f64, f64)| match side {
            Side::Before => g.0 < t && t <= g.1,
            Side::After => g.0 <= t && t < g.1,
        };
        if let Some((a, b, wa, wb)) = self.gaps().find(inside) {
            return if b > a { (wb - wa) / (b - a) } else { 1.0 };
        }
        self.piece(t, false).rate(t, side)
    }

    /// The new times where `w` bends: the new time of every interior source key, the ends of
    /// the hold frames and of the holds that keep their time (between them `w` is smooth; for
    /// a LINEAR source at constant speed, linear).
    pub fn bends(&self) -> Vec<f64> {
        let mut out: Vec<f64> = self.pieces.iter().flat_map(Piece::bends).collect();
        out.extend(self.gaps().flat_map(|g| [g.0, g.1]));
        out.sort_by(f64::total_cmp);
        out.dedup();
        out
    }

    /// The holds of the source: `(start, end)` source times of every stretch of positive
    /// duration over which the source does not move (consecutive stretches merged), whether
    /// the warp passes them in no new time or keeps them.
    pub fn holds(&self) -> Vec<(f64, f64)> {
        let mut out: Vec<(f64, f64)> = self.pieces.iter().flat_map(Piece::holds).collect();
        out.extend(self.gaps().filter(|g| g.3 > g.2).map(|g| (g.2, g.3)));
        out.sort_by(|a, b| a.0.total_cmp(&b.0));
        let mut merged: Vec<(f64, f64)> = Vec::with_capacity(out.len());
        for h in out {
            match merged.last_mut() {
                Some(last) if last.1 >= h.0 => last.1 = last.1.max(h.1),
                _ => merged.push(h),
            }
        }
        merged
    }
}

impl Piece {
    /// The warp of a motion along `path` (arc lengths from `table`, of total `length > 0`) from
    /// `t0` for `duration > 0` seconds under `speed`, whose source reached the path's key `k` at
    /// `times[k]` (one time per key: segments + 1, never decreasing); holds are crossed over
    /// `frame` seconds.
    #[allow(
        clippy::too_many_arguments,
        reason = "the motion's parameters, each one number or part"
    )]
    fn new(
        path: Path,
        table: ArclenTable,
        speed: SpeedCurve,
        t0: f64,
        duration: f64,
        length: f64,
        times: Vec<f64>,
        frame: f64,
    ) -> Self {
        debug_assert_eq!(times.len(), path.segment_count() + 1);
        let mut warp = Piece {
            t0,
            duration,
            speed,
            length,
            path,
            table,
            times,
            frames: Vec::new(),
        };
        let t1 = t0 + duration;
        let half = 0.5 * frame.min(duration);
        let mut frames: Vec<(f64, f64)> = Vec::new();
        for (start, _) in warp.holds() {
            let at = warp.exact_inverse(start);
            let (a, b) = ((at - half).max(t0), (at + half).min(t1));
            match frames.last_mut() {
                Some(last) if a <= last.1 => last.1 = last.1.max(b),
                _ => frames.push((a, b)),
            }
        }
        warp.frames = frames
            .into_iter()
            .filter(|(a, b)| b > a)
            .map(|(a, b)| (a, b, warp.exact(a), warp.exact(b)))
            .collect();
        warp
    }

    /// The new-time intervals `(start, end)` over which the warp crosses a hold of the source
    /// (one frame each, centred on the time the bake passes it, merged where they overlap).
    fn hold_frames(&self) -> Vec<(f64, f64)> {
        self.frames.iter().map(|f| (f.0, f.1)).collect()
    }

    /// The new motion's start and end times, seconds.
    fn span(&self) -> (f64, f64) {
        (self.t0, self.t0 + self.duration)
    }

    /// The source motion's start and end times, seconds.
    fn source_span(&self) -> (f64, f64) {
        (self.times[0], self.times[self.times.len() - 1])
    }

    /// The source time at path parameter `u` (clamped to the path).
    fn time_at(&self, u: f64) -> f64 {
        let (k, x) = self.path.locate(u);
        let (a, b) = (self.times[k], self.times[k + 1]);
        a + x * (b - a)
    }

    /// `w(t)`: the source time at which the source was where the new motion is at time `t`
    /// (across a hold, see [`TimeWarp::hold_frames`], linear over the hold's frame).
    fn eval(&self, t: f64) -> f64 {
        if let Some(&(a, b, wa, wb)) = self.frames.iter().find(|f| f.0 < t && t < f.1) {
            return wa + (t - a) / (b - a) * (wb - wa);
        }
        self.exact(t)
    }

    /// `w(t)` without the hold frames.
    fn exact(&self, t: f64) -> f64 {
        let (t1, (s0, s1)) = (self.t0 + self.duration, self.source_span());
        if t <= self.t0 {
            return s0 + (t - self.t0);
        }
        if t >= t1 {
            return s1 + (t - t1);
        }
        let tau = (t - self.t0) / self.duration;
        let u = self.table.inv_arclen(self.speed.eval(tau) * self.length);
        self.time_at(u)
    }

    /// [`TimeWarp::linear_between`] for `[a, b]` inside this stretch's span.
    fn linear_between(&self, a: f64, b: f64) -> bool {
        if self.speed != SpeedCurve::Constant || self.frames.iter().any(|f| f.0 < b && a < f.1) {
            return false;
        }
        // The segment the middle of the interval is on, and when the motion starts and ends it.
        let tau = ((0.5 * (a + b) - self.t0) / self.duration).clamp(0.0, 1.0);
        let u = self.table.inv_arclen(tau * self.length);
        let segments = self.path.segments();
        let k = (u.floor().max(0.0) as usize).min(segments.len() - 1);
        let slack = LINEAR_SLACK * a.abs().max(b.abs()) * f64::from(f32::EPSILON);
        segments[k].is_line() && a >= self.reached(k) - slack && b <= self.reached(k + 1) + slack
    }

    /// The new time at which the motion reaches the path's key `key`.
    fn reached(&self, key: usize) -> f64 {
        let sigma = self.table.arclen_at_key(key) / self.length;
        self.t0 + self.speed.inverse(sigma) * self.duration
    }

    /// `w⁻¹(t_source)`: the new time at which the new motion is where the source was at
    /// `t_source` (the first such time where the source jumps; a hold's every time maps to the
    /// one new time the hold is passed at, but for the hold frames: see
    /// [`TimeWarp::hold_frames`]).
    fn inverse(&self, source_time: f64) -> f64 {
        if let Some(&(a, b, wa, wb)) = self
            .frames
            .iter()
            .find(|f| f.2 < source_time && source_time < f.3)
        {
            return a + (source_time - wa) / (wb - wa) * (b - a);
        }
        self.exact_inverse(source_time)
    }

    /// `w⁻¹` without the hold frames.
    fn exact_inverse(&self, source_time: f64) -> f64 {
        let (t1, (s0, s1)) = (self.t0 + self.duration, self.source_span());
        if source_time <= s0 {
            return self.t0 + (source_time - s0);
        }
        if source_time >= s1 {
            return t1 + (source_time - s1);
        }
        let k = self.times.partition_point(|&tk| tk <= source_time) - 1;
        let dt = self.times[k + 1] - self.times[k];
        let u = k as f64 + (source_time - self.times[k]) / dt;
        let sigma = self.table.arclen(u) / self.length;
        self.t0 + self.speed.inverse(sigma) * self.duration
    }

    /// `dw/dt` at `t`, taken on `side` where `w` bends (at the new time of a source key): `1`
    /// outside the motion. Where the exact rate is infinite (the source stands still, or
    /// `S'` is) the secant over a millionth of the duration on that side stands in.
    fn rate(&self, t: f64, side: Side) -> f64 {
        let t1 = self.t0 + self.duration;
        let outside = match side {
            Side::Before => t <= self.t0 || t > t1,
            Side::After => t < self.t0 || t >= t1,
        };
        if outside {
            return 1.0;
        }
        let inside = |f: &&(f64, f64, f64, f64)| match side {
            Side::Before => f.0 < t && t <= f.1,
            Side::After => f.0 <= t && t < f.1,
        };
        if let Some(&(a, b, wa, wb)) = self.frames.iter().find(inside) {
            return (wb - wa) / (b - a);
        }
        let tau = ((t - self.t0) / self.duration).clamp(0.0, 1.0);
        let u = self.table.inv_arclen(self.speed.eval(tau) * self.length);
        let (mut k, mut x) = self.path.locate(u);
        if side == Side::Before && x == 0.0 && k > 0 {
            k -= 1;
            x = 1.0;
        }
        let dt = self.times[k + 1] - self.times[k];
        let du_ds = 1.0 / self.path.segments()[k].deriv(x).length();
        let rate = dt * du_ds * self.length * self.speed.deriv(tau) / self.duration;
        if rate.is_finite() {
            return rate;
        }
        let h = 1e-6 * self.duration;
        match side {
            Side::Before => (self.eval(t) - self.eval(t - h)) / h,
            Side::After => (self.eval(t + h) - self.eval(t)) / h,
        }
    }

    /// The new times where `w` bends: the new time of every interior source key, and the ends of
    /// the hold frames (between them `w` is smooth; for a LINEAR source at constant speed,
    /// linear).
    fn bends(&self) -> Vec<f64> {
        let n = self.times.len();
        let mut out: Vec<f64> = (1..n.saturating_sub(1))
            .map(|k| self.reached(k))
            .filter(|&t| !self.frames.iter().any(|f| f.0 < t && t < f.1))
            .collect();
        out.extend(self.frames.iter().flat_map(|f| [f.0, f.1]));
        out.sort_by(f64::total_cmp);
        out
    }

    /// The holds of the source: `(start, end)` source times of every stretch of positive
    /// duration over which the source does not move (consecutive stretches merged). The warp
    /// passes each in no new time.
    fn holds(&self) -> Vec<(f64, f64)> {
        let mut out: Vec<(f64, f64)> = Vec::new();
        for (k, seg) in self.path.segments().iter().enumerate() {
            let (a, b) = (self.times[k], self.times[k + 1]);
            let still = seg.c[1..].iter().all(|c| *c == glam::DVec3::ZERO);
            if !(still && b > a) {
                continue;
            }
            match out.last_mut() {
                Some(last) if last.1 == a => last.1 = b,
                _ => out.push((a, b)),
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use glam::Vec3;

    use super::TimeWarp;
    use crate::math::arclen::{ArclenTable, Method};
    use crate::math::curve::cubic::Side;
    use crate::math::speed::SpeedCurve;
    use crate::math::track::Track;

    /// The warp of a bake of `track` under `speed` lasting `duration` (the source's when
    /// `None`), as the bake builds it (keys at 30 fps for the hold frames).
    fn warp_of(track: &Track, speed: SpeedCurve, duration: Option<f64>) -> TimeWarp {
        let path = track.path();
        let table = ArclenTable::new(&path, Method::Gauss, 1e-9);
        let length = table.length();
        let t0 = f64::from(track.start());
        let duration = duration.unwrap_or(f64::from(track.end()) - t0);
        let times = track.times().iter().map(|&t| f64::from(t)).collect();
        TimeWarp::new(path, table, speed, t0, duration, length, times, 1.0 / 30.0)
    }

    /// 1 unit in the first second, 3 units in the next two.
    fn uneven() -> Track {
        Track::linear(
            vec![0.0, 1.0, 3.0],
            vec![Vec3::ZERO, Vec3::X, Vec3::X * 4.0],
        )
        .unwrap()
    }

    #[test]
    fn constant_speed_warp_is_linear_between_source_keys() {
        let w = &warp_of(&uneven(), SpeedCurve::Constant, None);
        // 4 units in 3 s: the corner key (1 unit) is reached at 0.75 s.
        assert_eq!(w.span(), (0.0, 3.0));
        assert!((w.inverse(1.0) - 0.75).abs() < 1e-9);
        assert!((w.eval(0.75) - 1.0).abs() < 1e-9);
        // Linear on each source interval: slope 1/0.75 before the corner, 2/2.25 after.
        assert!((w.eval(0.375) - 0.5).abs() < 1e-9);
        assert!((w.eval(1.875) - 2.0).abs() < 1e-9);
        assert!((w.rate(0.75, Side::Before) - 4.0 / 3.0).abs() < 1e-9);
        assert!((w.rate(0.75, Side::After) - 2.0 / 2.25).abs() < 1e-9);
        let bends = w.bends();
        assert_eq!(bends.len(), 1);
        assert!((bends[0] - 0.75).abs() < 1e-9);
        // Outside the motion, a shift.
        assert_eq!(w.eval(-1.0), -1.0);
        assert_eq!(w.eval(4.0), 4.0);
        assert_eq!(w.inverse(5.0), 5.0);
        assert!(w.holds().is_empty());
    }

    /// `linear_between` says where nothing between two re-timed keys need be measured: it must
    /// hold only where `w` is affine, and hold between the new times of consecutive source keys
    /// of a straight LINEAR source at constant speed, also a rounding of `f32` time past them.
    #[test]
    fn the_warp_is_linear_between_bends_at_constant_speed_only() {
        let w = &warp_of(&uneven(), SpeedCurve::Constant, None);
        let f32_ish = |t: f64| f64::from(t as f32);
        assert!(w.linear_between(0.1, 0.7));
        assert!(w.linear_between(0.0, f32_ish(0.75)));
        assert!(w.linear_between(f32_ish(0.75), 3.0));
        assert!(!w.linear_between(0.7, 0.8), "across the bend at 0.75 s");
        assert!(
            w.linear_between(-2.0, 0.0) && w.linear_between(3.0, 5.0),
            "outside"
        );
        assert!(!w.linear_between(-1.0, 0.5), "across the start");
        assert!(!w.linear_between(0.5, 0.4), "backwards");
        // Wherever it says so, w is affine there (to the table's accuracy).
        for i in 0..300 {
            let a = -0.5 + 4.0 * f64::from(i) / 300.0;
            for h in [0.01, 0.1, 0.5, 1.5] {
                let b = a + h;
                if w.linear_between(a, b) {
                    let mid = 0.5 * (w.eval(a) + w.eval(b));
                    assert!((w.eval(0.5 * (a + b)) - mid).abs() < 1e-8, "[{a}, {b}]");
                }
            }
        }
        let eased = &warp_of(&uneven(), SpeedCurve::EaseInOut, None);
        assert!(!eased.linear_between(0.1, 0.2));
        assert!(
            eased.linear_between(3.0, 4.0),
            "outside the motion, a shift"
        );
        // A hold is crossed over a frame, where the warp is not the line of either segment.
        let held = Track::linear(
            vec![0.0, 1.0, 2.0, 3.0],
            vec![Vec3::ZERO, Vec3::X, Vec3::X, Vec3::X * 2.0],
        )
        .unwrap();
        let w = &warp_of(&held, SpeedCurve::Constant, None);
        let (a, b) = w.hold_frames()[0];
        assert!(!w.linear_between(a - 0.01, a + 0.01) && !w.linear_between(a, b));
    }

    #[test]
    fn eased_warp_inverts_and_stretches_with_the_duration() {
        let w = &warp_of(&uneven(), SpeedCurve::EaseInOut, Some(6.0));
        assert_eq!(w.span(), (0.0, 6.0));
        assert_eq!(w.source_span(), (0.0, 3.0));
        for i in 0..=60 {
            let t = f64::from(i) * 0.1;
            let back = w.inverse(w.eval(t));
            assert!((back - t).abs() < 1e-6, "w⁻¹(w({t})) = {back}");
            // Numerical derivative agrees with the rate.
            let h = 1e-6;
            if t > 0.05 && t < 5.95 && (t - w.bends()[0]).abs() > 0.01 {
                let num = (w.eval(t + h) - w.eval(t - h)) / (2.0 * h);
                let r = w.rate(t, Side::After);
                assert!(
                    (num - r).abs() < 1e-4 * r.abs().max(1.0),
                    "{t}: {num} vs {r}"
                );
            }
        }
        assert!(w.eval(6.0) == 3.0 && w.eval(0.0) == 0.0);
        // Ease-in-out: the source is reached slowly at first.
        assert!(w.eval(0.6) < 0.6 * 0.5);
    }

    #[test]
    fn holds_are_found_and_passed_in_no_time() {
        let track = Track::linear(
            vec![0.0, 1.0, 2.0, 3.0],
            vec![Vec3::ZERO, Vec3::X, Vec3::X, Vec3::X * 2.0],
        )
        .unwrap();
        let w = &warp_of(&track, SpeedCurve::Constant, None);
        assert_eq!(w.holds(), vec![(1.0, 2.0)]);
        // 2 units over 3 s: the hold is passed at 1.5 s; the warp crosses it over one frame
        // (1/30 s) around that time, linearly.
        let (a, b) = (1.5 - 1.0 / 60.0, 1.5 + 1.0 / 60.0);
        let frames = w.hold_frames();
        assert_eq!(frames.len(), 1);
        assert!((frames[0].0 - a).abs() < 1e-9 && (frames[0].1 - b).abs() < 1e-9);
        assert!((w.inverse(1.5) - 1.5).abs() < 1e-3);
        assert!(w.inverse(1.0) > a && w.inverse(2.0) < b);
        assert!(w.inverse(1.2) < w.inverse(1.8));
        assert!(w.eval(a - 1e-3) < 1.0 && w.eval(b + 1e-3) > 2.0);
        assert!((w.eval(1.5) - 1.5).abs() < 1e-3);
        let slope = w.rate(1.5, Side::After);
        assert!(slope > 29.0, "{slope}");
    }
}
