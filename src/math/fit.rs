//! The fewest keys for a motion at a stated error: key times chosen so that the motion a glTF
//! viewer plays between them (straight LINEAR interpolation, or CUBICSPLINE Hermite curves
//! with the motion's own velocity as tangents) stays within a distance of the exact motion at
//! every time, not only at key midpoints.
//!
//! The fitter is greedy: from each key it reaches as far as the error allows (a doubling
//! search, then bisection), which is optimal for a feasibility test that holds on every
//! sub-interval of a feasible one. Times where the motion is not smooth and must be keys (a
//! polyline's sharp corners, the instants a source key is reached) are `breaks`; times where it
//! turns a little (`kinks`: shallow corners a key need not sit on) are measured in every interval
//! that spans them, where a chord strays most. Every interval is then verified at
//! [`VERIFY_POINTS`] instants (and its kinks) and halved where it fails, so the stated bound
//! holds at those, with the key values rounded to `f32` as a sampler stores them.

use glam::DVec3;

use crate::math::curve::cubic::Side;

/// Instants inside an interval at which a candidate is tested during the search.
const SEARCH_POINTS: usize = 16;

/// Instants inside every final interval at which the error is verified.
pub const VERIFY_POINTS: usize = 64;

/// Most bisection steps of the search for the farthest reach of one key.
const BISECTIONS: usize = 24;

/// The search for the farthest reach stops once the bracket is this fraction of the reach:
/// a key at most this much closer than the farthest possible one.
const REACH_PRECISION: f64 = 1e-2;

/// How a fitted motion is played between its keys.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Played {
    /// Straight lines between key positions.
    Linear,
    /// Cubic Hermite curves with the motion's velocity at the keys as tangents.
    Cubic,
}

impl Played {
    /// The point at `s ∈ [0, 1]` of an interval from `p0` to `p1` as it is played: the straight
    /// line, or the cubic Hermite curve with end derivatives (with respect to `s`) `m0` and
    /// `m1`, which the straight line ignores.
    pub fn between(self, p0: DVec3, m0: DVec3, p1: DVec3, m1: DVec3, s: f64) -> DVec3 {
        match self {
            Played::Linear => p0.lerp(p1, s),
            Played::Cubic => hermite(p0, m0, p1, m1, s),
        }
    }
}

/// The exact motion a fit follows, as a function of time (seconds).
///
/// A closure `Fn(t, side) -> (position, velocity)` is one (its [`Exact::exact_between`] is
/// never true).
pub trait Exact {
    /// The position at `t`.
    fn position(&self, t: f64) -> DVec3;
    /// The velocity at `t`, taken on `side` (it differs only at breaks).
    fn velocity(&self, t: f64, side: Side) -> DVec3;
    /// Whether the motion is known to be linear in time over `[a, b]` (constant speed on one
    /// straight line), so that both playbacks reproduce it exactly and nothing need be measured.
    fn exact_between(&self, _a: f64, _b: f64) -> bool {
        false
    }
}

impl<F: Fn(f64, Side) -> (DVec3, DVec3)> Exact for F {
    fn position(&self, t: f64) -> DVec3 {
        self(t, Side::After).0
    }
    fn velocity(&self, t: f64, side: Side) -> DVec3 {
        self(t, side).1
    }
}

/// Why a fit failed.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
pub enum Unfit {
    /// More keys would be needed than were allowed.
    #[error("the fit needs more than {0} keys")]
    TooManyKeys(usize),
    /// Some interval stays further than the tolerance from the motion (by this much) however
    /// finely `f32` time splits it: the tolerance is below what the motion's computation or
    /// `f32` storage resolves.
    #[error("the fit stays {0:e} from the motion where f32 time cannot split it further")]
    Unreachable(f64),
}

/// The result of a fit.
#[derive(Clone, Debug, PartialEq)]
pub struct Fitted {
    /// Key times, seconds, strictly increasing, each an `f32` (as a sampler stores it), from
    /// the start to the end of the motion.
    pub times: Vec<f64>,
    /// Largest distance between the played (key values rounded to `f32`) and the exact motion,
    /// over [`VERIFY_POINTS`] instants in every key interval and its kinks; at most the
    /// tolerance.
    pub max_error: f64,
}

/// The times of a fit's search: where keys must go and where else the error peaks.
#[derive(Clone, Copy, Debug, Default)]
pub struct Marks<'a> {
    /// Times that are always keys (sharp corners, where source keys are reached).
    pub breaks: &'a [f64],
    /// Times, sorted, where the motion turns a little: measured in every interval spanning
    /// them, not forced to be keys.
    pub kinks: &'a [f64],
}

/// Fits keys to `motion` over `[t0, t1]` so that it is played within `tolerance` (scene units)
/// of it, with a key at every time of `marks.breaks` inside the range. Times are rounded to
/// `f32`; two that round to one `f32` are one key.
///
/// `tolerance` must be positive and `t0 < t1`; otherwise (or when `t0` and `t1` round to one
/// `f32`) the result has the keys at `t0` and `t1` alone.
///
/// Cost: about `SEARCH_POINTS × 8` evaluations of `motion` per key written, plus
/// [`VERIFY_POINTS`] per interval; none where [`Exact::exact_between`] says so.
///
/// # Errors
///
/// [`Unfit::TooManyKeys`] as soon as more than `max_keys` keys would be needed;
/// [`Unfit::Unreachable`] when an interval cannot be brought within the tolerance.
pub fn fit(
    motion: &impl Exact,
    marks: Marks<'_>,
    (t0, t1): (f64, f64),
    tolerance: f64,
    played: Played,
    max_keys: usize,
) -> Result<Fitted, Unfit> {
    let (t0, t1) = (f32_time(t0), f32_time(t1));
    let mut stops: Vec<f64> = marks
        .breaks
        .iter()
        .map(|&t| f32_time(t))
        .filter(|&t| t > t0 && t < t1)
        .collect();
    stops.sort_by(f64::total_cmp);
    stops.dedup();
    stops.insert(0, t0);
    stops.push(t1);
    let mut times = vec![t0];
    if !(tolerance > 0.0) || t1 <= t0 {
        if t1 > t0 {
            times.push(t1);
        }
        return Ok(Fitted {
            times,
            max_error: 0.0,
        });
    }
    let kinks: Vec<f64> = marks.kinks.iter().map(|&t| f32_time(t)).collect();
    let probe = Probe {
        motion,
        kinks: &kinks,
        played,
    };
    // Search to a little less than the tolerance, so the verification rarely has to split.
    let target = tolerance * 0.98;
    // The last reach, as the first step of the next search: the motion changes slowly.
    let mut last_step = None;
    for w in stops.windows(2) {
        let (a, b) = (w[0], w[1]);
        let mut from = a;
        while from < b {
            let to = reach(&probe, from, b, target, last_step);
            last_step = Some(to - from);
            times.push(to);
            if times.len() > max_keys {
                return Err(Unfit::TooManyKeys(max_keys));
            }
            from = to;
        }
    }
    let fitted = verify(&probe, &times, tolerance, max_keys)?;
    if fitted.max_error > tolerance {
        return Err(Unfit::Unreachable(fitted.max_error));
    }
    Ok(fitted)
}

/// What the error of an interval is measured with.
struct Probe<'a, M: Exact> {
    motion: &'a M,
    kinks: &'a [f64],
    played: Played,
}

impl<M: Exact> Probe<'_, M> {
    /// The largest distance between the played and the exact motion at `points` evenly spaced
    /// instants strictly inside `[a, b]` and at the kinks inside it, with the played key values
    /// and tangents rounded to `f32` as a sampler stores them.
    fn error(&self, a: f64, b: f64, points: usize) -> f64 {
        if self.motion.exact_between(a, b) {
            return 0.0;
        }
        let m = self.motion;
        let stored = |v: DVec3| v.as_vec3().as_dvec3();
        let (pa, pb) = (stored(m.position(a)), stored(m.position(b)));
        let h = b - a;
        let (va, vb) = match self.played {
            Played::Linear => (DVec3::ZERO, DVec3::ZERO),
            Played::Cubic => (
                stored(m.velocity(a, Side::After)) * h,
                stored(m.velocity(b, Side::Before)) * h,
            ),
        };
        let at = |s: f64| {
            let shown = self.played.between(pa, va, pb, vb, s);
            shown.distance(m.position(a + s * h))
        };
        let lo = self.kinks.partition_point(|&k| k <= a);
        let hi = self.kinks.partition_point(|&k| k < b);
        // The search tests at most `2 × points` kinks, evenly picked (what it misses the
        // verification, which tests every kink, catches).
        let every = if points < VERIFY_POINTS {
            (hi - lo).div_ceil(2 * points).max(1)
        } else {
            1
        };
        let kinks = self.kinks[lo..hi]
            .iter()
            .step_by(every)
            .map(|&k| at((k - a) / h));
        (1..=points)
            .map(|i| at(i as f64 / (points + 1) as f64))
            .chain(kinks)
            .fold(0.0, f64::max)
    }
}

/// The farthest `f32` time in `(from, end]` whose interval from `from` is within `target`
/// (within [`REACH_PRECISION`] of the farthest), searched from a first step of `hint` seconds
/// (the previous key's reach) or a 1024th of the range.
///
/// Each candidate is predicted from the last one measured, as the error of a short interval
/// grows as a power of its length (the square for chords, the fourth power for Hermite
/// curves), and kept inside the bracket of the farthest success and the nearest failure
/// (halving it where a prediction would leave it), so a few tests usually suffice.
fn reach<M: Exact>(
    probe: &Probe<'_, M>,
    from: f64,
    end: f64,
    target: f64,
    hint: Option<f64>,
) -> f64 {
    let error = |to: f64| probe.error(from, to, SEARCH_POINTS);
    // The rest of the stretch in one interval, unless it is far beyond the last reach.
    let mut near = hint.is_none_or(|h| end - from <= 16.0 * h);
    if near && error(end) <= target {
        return end;
    }
    let power = match probe.played {
        Played::Linear => 2.0,
        Played::Cubic => 4.0,
    };
    // A bracket [good, bad]: good within the target (or `from`), bad beyond it (or `end`).
    let (mut good, mut bad) = (from, end);
    let mut step = hint
        .filter(|h| *h > 0.0)
        .unwrap_or((end - from) / 1024.0)
        .min(end - from);
    for _ in 0..BISECTIONS + 16 {
        if good > from && bad - good <= REACH_PRECISION * (good - from) {
            break;
        }
        let mut t = f32_time(from + step);
        if t >= end && !near {
            // The prediction reaches the end, which was not tested: test it.
            near = true;
            if error(end) <= target {
                return end;
            }
        }
        if !(t > good && t < bad) {
            // A prediction outside the bracket: halve it (on a log scale before any success).
            t = if good > from {
                f32_time((good + bad) / 2.0)
            } else {
                f32_time(from + (bad - from) / 8.0)
            };
            if !(t > good && t < bad) {
                break;
            }
        }
        let e = error(t);
        let ratio = if e > 0.0 {
            (target / e).powf(1.0 / power)
        } else {
            4.0
        };
        if e <= target {
            good = t;
            // Aim just past the predicted reach, so the bracket closes from both sides.
            step = (t - from) * (ratio * (1.0 + REACH_PRECISION / 2.0)).min(4.0);
        } else {
            bad = t;
            step = (t - from) * (ratio * (1.0 - REACH_PRECISION / 2.0)).max(0.125);
        }
    }
    if good > from {
        good
    } else {
        // Not even the next f32 time is within the target: take it anyway (the interval
        // cannot be split further) and let the verification report the error.
        next_f32_time(from).min(end)
    }
}

/// Checks every interval at [`VERIFY_POINTS`] instants, halving those that exceed
/// `tolerance` (while they can be halved in `f32`), and returns the largest error left.
fn verify<M: Exact>(
    probe: &Probe<'_, M>,
    times: &[f64],
    tolerance: f64,
    max_keys: usize,
) -> Result<Fitted, Unfit> {
    let mut out = Vec::with_capacity(times.len());
    let mut max_error: f64 = 0.0;
    let mut stack: Vec<(f64, f64)> = Vec::new();
    out.push(times[0]);
    for w in times.windows(2) {
        stack.push((w[0], w[1]));
        while let Some((a, b)) = stack.pop() {
            let e = probe.error(a, b, VERIFY_POINTS);
            let mid = f32_time((a + b) / 2.0);
            if e > tolerance && mid > a && mid < b {
                stack.push((mid, b));
                stack.push((a, mid));
            } else {
                max_error = max_error.max(e);
                out.push(b);
                if out.len() > max_keys {
                    return Err(Unfit::TooManyKeys(max_keys));
                }
            }
        }
    }
    Ok(Fitted {
        times: out,
        max_error,
    })
}

/// The cubic Hermite curve at `s ∈ [0, 1]` with end points `p0`, `p1` and end derivatives (with
/// respect to `s`) `m0`, `m1`, as glTF's CUBICSPLINE plays it.
pub fn hermite(p0: DVec3, m0: DVec3, p1: DVec3, m1: DVec3, s: f64) -> DVec3 {
    let (s2, s3) = (s * s, s * s * s);
    p0 * (2.0 * s3 - 3.0 * s2 + 1.0)
        + m0 * (s3 - 2.0 * s2 + s)
        + p1 * (-2.0 * s3 + 3.0 * s2)
        + m1 * (s3 - s2)
}

/// `t` rounded to the nearest `f32`, as a sampler stores it.
fn f32_time(t: f64) -> f64 {
    f64::from(t as f32)
}

/// The next `f32` after `t` (a positive or negative finite `f32` value).
fn next_f32_time(t: f64) -> f64 {
    let x = t as f32;
    let next = if x == 0.0 {
        f32::from_bits(1)
    } else if x > 0.0 {
        f32::from_bits(x.to_bits() + 1)
    } else {
        f32::from_bits(x.to_bits() - 1)
    };
    f64::from(next)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::{PI, TAU};

    /// A circle of radius `r` once round in `period` seconds, at constant speed.
    fn circle(r: f64, period: f64) -> impl Fn(f64, Side) -> (DVec3, DVec3) {
        move |t, _| {
            let w = TAU / period;
            let a = w * t;
            (
                DVec3::new(r * a.cos(), 0.0, r * a.sin()),
                DVec3::new(-r * w * a.sin(), 0.0, r * w * a.cos()),
            )
        }
    }

    /// The error of a fit measured independently, 1000 instants per key interval.
    fn dense_error(
        motion: &impl Fn(f64, Side) -> (DVec3, DVec3),
        f: &Fitted,
        played: Played,
    ) -> f64 {
        f.times
            .windows(2)
            .map(|w| {
                Probe {
                    motion,
                    kinks: &[],
                    played,
                }
                .error(w[0], w[1], 1000)
            })
            .fold(0.0, f64::max)
    }

    #[test]
    fn a_constant_speed_polyline_needs_only_its_corners() {
        // (0,0,0) → (3,0,0) → (3,4,0) at 1 unit/s: corner at 3 s, end at 7 s.
        let motion = |t: f64, side: Side| {
            if t < 3.0 || (t == 3.0 && side == Side::Before) {
                (DVec3::new(t, 0.0, 0.0), DVec3::X)
            } else {
                (DVec3::new(3.0, t - 3.0, 0.0), DVec3::Y)
            }
        };
        for played in [Played::Linear, Played::Cubic] {
            let f = fit(
                &motion,
                Marks {
                    breaks: &[3.0],
                    kinks: &[],
                },
                (0.0, 7.0),
                1e-6,
                played,
                usize::MAX,
            )
            .unwrap();
            assert_eq!(f.times, [0.0, 3.0, 7.0], "{played:?}");
            assert!(f.max_error < 1e-12);
        }
    }

    #[test]
    fn a_circle_gets_near_the_fewest_chords() {
        let (r, tol) = (10.0, 1e-3);
        let motion = circle(r, 8.0);
        let f = fit(
            &motion,
            Marks {
                breaks: &[],
                kinks: &[],
            },
            (0.0, 8.0),
            tol,
            Played::Linear,
            usize::MAX,
        )
        .unwrap();
        // The sagitta of a chord over angle θ is r(1 − cos(θ/2)): at least this many chords.
        let fewest = (TAU / (2.0 * (1.0 - tol / r).acos())).ceil() as usize;
        let chords = f.times.len() - 1;
        assert!(chords >= fewest, "{chords} < {fewest}");
        assert!(
            chords as f64 <= fewest as f64 * 1.15 + 1.0,
            "{chords} chords, the fewest is {fewest}"
        );
        let dense = dense_error(&motion, &f, Played::Linear);
        assert!(dense <= tol * 1.001, "{dense}");
        assert!((f.max_error - dense).abs() < 0.01 * tol);
    }

    #[test]
    fn cubic_keys_are_far_fewer_than_linear_ones() {
        let motion = circle(10.0, 8.0);
        let linear = fit(
            &motion,
            Marks {
                breaks: &[],
                kinks: &[],
            },
            (0.0, 8.0),
            1e-4,
            Played::Linear,
            usize::MAX,
        )
        .unwrap();
        let cubic = fit(
            &motion,
            Marks {
                breaks: &[],
                kinks: &[],
            },
            (0.0, 8.0),
            1e-4,
            Played::Cubic,
            usize::MAX,
        )
        .unwrap();
        assert!(
            cubic.times.len() * 5 < linear.times.len(),
            "{} vs {}",
            cubic.times.len(),
            linear.times.len()
        );
        assert!(dense_error(&motion, &cubic, Played::Cubic) <= 1e-4 * 1.001);
    }

    #[test]
    fn an_eased_line_is_within_the_tolerance_everywhere() {
        // Ease in and out along X over 10 units in 2 s: x = 10 (1 − cos(πt/2))/2.
        let motion = |t: f64, _| {
            (
                DVec3::new(5.0 * (1.0 - (PI * t / 2.0).cos()), 0.0, 0.0),
                DVec3::new(5.0 * PI / 2.0 * (PI * t / 2.0).sin(), 0.0, 0.0),
            )
        };
        for tol in [1e-2, 1e-3, 1e-5] {
            let f = fit(
                &motion,
                Marks {
                    breaks: &[],
                    kinks: &[],
                },
                (0.0, 2.0),
                tol,
                Played::Linear,
                usize::MAX,
            )
            .unwrap();
            let dense = dense_error(&motion, &f, Played::Linear);
            assert!(dense <= tol * 1.001, "{tol}: {dense}");
            // Chords of length h stray by h²|x''|/8, so at least ∫ √(|x''| / 8 tol) dt of them.
            let fewest: f64 = (0..2000)
                .map(|i| {
                    let t = (i as f64 + 0.5) / 1000.0;
                    let x2 = 5.0 * (PI / 2.0).powi(2) * (PI * t / 2.0).cos();
                    (x2.abs() / (8.0 * tol)).sqrt() / 1000.0
                })
                .sum();
            let chords = (f.times.len() - 1) as f64;
            assert!(
                chords <= fewest * 1.15 + 2.0,
                "{tol}: {chords} chords, about {fewest} needed"
            );
            for w in f.times.windows(2) {
                assert!(w[0] < w[1]);
                assert_eq!(w[1], f64::from(w[1] as f32));
            }
        }
    }

    #[test]
    fn degenerate_ranges_give_their_ends() {
        let motion = circle(1.0, 1.0);
        assert_eq!(
            fit(
                &motion,
                Marks {
                    breaks: &[],
                    kinks: &[]
                },
                (0.0, 1.0),
                0.0,
                Played::Linear,
                8
            )
            .unwrap()
            .times,
            [0.0, 1.0]
        );
        assert_eq!(
            fit(
                &motion,
                Marks {
                    breaks: &[],
                    kinks: &[]
                },
                (1.0, 1.0),
                1e-3,
                Played::Linear,
                8
            )
            .unwrap()
            .times,
            [1.0]
        );
        assert_eq!(
            fit(
                &motion,
                Marks {
                    breaks: &[0.5, 2.0, -1.0],
                    kinks: &[]
                },
                (0.0, 1.0),
                f64::NAN,
                Played::Linear,
                8
            )
            .unwrap()
            .times,
            [0.0, 1.0]
        );
    }

    #[test]
    fn a_fit_over_its_key_limit_is_refused() {
        let motion = circle(10.0, 8.0);
        // About 700 chords are needed at 1e-4 (see the circle test): 100 are not enough.
        assert_eq!(
            fit(
                &motion,
                Marks {
                    breaks: &[],
                    kinks: &[]
                },
                (0.0, 8.0),
                1e-4,
                Played::Linear,
                100
            ),
            Err(Unfit::TooManyKeys(100))
        );
        let f = fit(
            &motion,
            Marks {
                breaks: &[],
                kinks: &[],
            },
            (0.0, 8.0),
            1e-4,
            Played::Linear,
            10_000,
        )
        .unwrap();
        assert!(f.times.len() > 100 && f.times.len() < 10_000);
    }
}
