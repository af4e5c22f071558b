//! A keyframed translation track with glTF sampler semantics, and its speed statistics.

use glam::Vec3;

use crate::math::curve::cubic::Cubic;
use crate::math::curve::path::Path;
use crate::math::curve::path::turned;
use crate::math::quadrature::GL5;

/// How a sampler interpolates between keys, as in glTF 2.0 `animation.sampler.interpolation`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize)]
pub enum Interpolation {
    /// The value of the previous key holds until the next key (not a continuous path).
    #[serde(rename = "STEP")]
    Step,
    /// Straight-line interpolation between keys.
    #[serde(rename = "LINEAR")]
    Linear,
    /// Cubic Hermite interpolation with per-key in- and out-tangents (glTF `CUBICSPLINE`).
    #[serde(rename = "CUBICSPLINE")]
    CubicSpline,
}

impl Interpolation {
    /// The glTF spelling (`STEP`, `LINEAR`, `CUBICSPLINE`).
    pub fn as_gltf(self) -> &'static str {
        match self {
            Interpolation::Step => "STEP",
            Interpolation::Linear => "LINEAR",
            Interpolation::CubicSpline => "CUBICSPLINE",
        }
    }

    /// Parses the glTF spelling; `None` for anything else.
    pub fn from_gltf(s: &str) -> Option<Self> {
        match s {
            "STEP" => Some(Interpolation::Step),
            "LINEAR" => Some(Interpolation::Linear),
            "CUBICSPLINE" => Some(Interpolation::CubicSpline),
            _ => None,
        }
    }
}

/// Why a sequence of keys is not a track.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum TrackError {
    /// No keys at all.
    #[error("the sampler has no keys")]
    Empty,
    /// Output count does not match the input count (three times it for CUBICSPLINE).
    #[error(
        "{interpolation} sampler has {times} key times but {values} output values (expected {expected})"
    )]
    CountMismatch {
        /// Interpolation, glTF spelling.
        interpolation: &'static str,
        /// Number of key times.
        times: usize,
        /// Number of output elements.
        values: usize,
        /// Number of output elements the interpolation requires.
        expected: usize,
    },
    /// A key time is NaN or infinite.
    #[error("key time {index} is not finite ({})", crate::text::short_number32(*.value))]
    NonFiniteTime {
        /// Key index.
        index: usize,
        /// The offending value.
        value: f32,
    },
    /// An output value is NaN or infinite.
    #[error("output element {index} is not finite")]
    NonFiniteValue {
        /// Output element index.
        index: usize,
    },
    /// Key times go backwards.
    #[error(
        "key times decrease at key {index} ({} then {})",
        crate::text::short_number32(*.before),
        crate::text::short_number32(*.after)
    )]
    DecreasingTime {
        /// Index of the key whose time is smaller than its predecessor's.
        index: usize,
        /// Time of key `index − 1`.
        before: f32,
        /// Time of key `index`.
        after: f32,
    },
}

/// A validated keyframed `Vec3` track: key times, values and (for CUBICSPLINE) tangents.
///
/// Evaluation follows the glTF 2.0 specification, appendix C: LINEAR interpolates straight
/// between values; CUBICSPLINE stores `[in_tangent, value, out_tangent]` per key and evaluates
/// the Hermite segment with the tangents multiplied by the key interval `Δt`; STEP holds the
/// previous value. Times outside `[t0, t1]` clamp to the end values.
///
/// # Invariants
///
/// At least one key; all times and values finite; times non-decreasing. Equal consecutive times
/// are accepted (some exporters write them for a jump): the path then has a straight segment of
/// zero duration between the two values.
#[derive(Clone, Debug, PartialEq)]
pub struct Track {
    interpolation: Interpolation,
    times: Vec<f32>,
    values: Vec<Vec3>,
    in_tangents: Vec<Vec3>,
    out_tangents: Vec<Vec3>,
}

impl Track {
    /// Builds a track from glTF sampler data: `outputs` holds one `Vec3` per key, or three per key
    /// (`in_tangent, value, out_tangent`) for CUBICSPLINE.
    ///
    /// # Errors
    ///
    /// [`TrackError`] when the counts do not fit, a number is not finite or time goes backwards.
    pub fn new(
        interpolation: Interpolation,
        times: Vec<f32>,
        outputs: Vec<Vec3>,
    ) -> Result<Self, TrackError> {
        if times.is_empty() {
            return Err(TrackError::Empty);
        }
        let per_key = if interpolation == Interpolation::CubicSpline {
            3
        } else {
            1
        };
        let expected = times.len() * per_key;
        if outputs.len() != expected {
            return Err(TrackError::CountMismatch {
                interpolation: interpolation.as_gltf(),
                times: times.len(),
                values: outputs.len(),
                expected,
            });
        }
        for (index, &value) in times.iter().enumerate() {
            if !value.is_finite() {
                return Err(TrackError::NonFiniteTime { index, value });
            }
            if index > 0 && value < times[index - 1] {
                return Err(TrackError::DecreasingTime {
                    index,
                    before: times[index - 1],
                    after: value,
                });
            }
        }
        if let Some(index) = outputs.iter().position(|v| !v.is_finite()) {
            return Err(TrackError::NonFiniteValue { index });
        }
        let (values, in_tangents, out_tangents) = if per_key == 3 {
            let mut a = Vec::with_capacity(times.len());
            let mut v = Vec::with_capacity(times.len());
            let mut b = Vec::with_capacity(times.len());
            for triple in outputs.chunks_exact(3) {
                a.push(triple[0]);
                v.push(triple[1]);
                b.push(triple[2]);
            }
            (v, a, b)
        } else {
            (outputs, Vec::new(), Vec::new())
        };
        Ok(Track {
            interpolation,
            times,
            values,
            in_tangents,
            out_tangents,
        })
    }

    /// A LINEAR track from times and values.
    ///
    /// # Errors
    ///
    /// As [`Track::new`].
    pub fn linear(times: Vec<f32>, values: Vec<Vec3>) -> Result<Self, TrackError> {
        Track::new(Interpolation::Linear, times, values)
    }

    /// A CUBICSPLINE track from times, values and separate in- and out-tangents (units per
    /// second, as glTF stores them).
    ///
    /// # Errors
    ///
    /// As [`Track::new`].
    pub fn cubic(
        times: Vec<f32>,
        values: Vec<Vec3>,
        in_tangents: Vec<Vec3>,
        out_tangents: Vec<Vec3>,
    ) -> Result<Self, TrackError> {
        let n = values.len();
        if in_tangents.len() != n || out_tangents.len() != n {
            return Err(TrackError::CountMismatch {
                interpolation: "CUBICSPLINE",
                times: times.len(),
                values: n + in_tangents.len() + out_tangents.len(),
                expected: times.len() * 3,
            });
        }
        let mut outputs = Vec::with_capacity(3 * n);
        for i in 0..n {
            outputs.extend([in_tangents[i], values[i], out_tangents[i]]);
        }
        Track::new(Interpolation::CubicSpline, times, outputs)
    }

    /// The interpolation.
    pub fn interpolation(&self) -> Interpolation {
        self.interpolation
    }

    /// Key times in seconds.
    pub fn times(&self) -> &[f32] {
        &self.times
    }

    /// Key values.
    pub fn values(&self) -> &[Vec3] {
        &self.values
    }

    /// In-tangents (units per second); empty unless CUBICSPLINE.
    pub fn in_tangents(&self) -> &[Vec3] {
        &self.in_tangents
    }

    /// Out-tangents (units per second); empty unless CUBICSPLINE.
    pub fn out_tangents(&self) -> &[Vec3] {
        &self.out_tangents
    }

    /// Number of keys.
    pub fn len(&self) -> usize {
        self.times.len()
    }

    /// Always false: a track has at least one key.
    pub fn is_empty(&self) -> bool {
        false
    }

    /// Time of the first key.
    pub fn start(&self) -> f32 {
        self.times[0]
    }

    /// Time of the last key.
    pub fn end(&self) -> f32 {
        self.times[self.times.len() - 1]
    }

    /// Whether the track never moves: every value the same and, for CUBICSPLINE, every tangent
    /// zero (its path has zero length).
    pub fn is_still(&self) -> bool {
        let first = self.values[0];
        self.values.iter().all(|&v| v == first)
            && (self.interpolation != Interpolation::CubicSpline
                || self
                    .in_tangents
                    .iter()
                    .chain(&self.out_tangents)
                    .all(|&t| t == Vec3::ZERO))
    }

    /// An upper bound of the path's arc length (see [`Cubic::length_bound`]), from the keys
    /// alone, without building the path: exact for LINEAR and STEP (the polyline).
    pub fn length_bound(&self) -> f64 {
        (0..self.times.len() - 1)
            .map(|k| self.segment(k).length_bound())
            .sum()
    }

    /// The glTF output elements: values, or `[in, value, out]` triples for CUBICSPLINE.
    pub fn outputs(&self) -> Vec<Vec3> {
        if self.interpolation != Interpolation::CubicSpline {
            return self.values.clone();
        }
        let mut out = Vec::with_capacity(3 * self.values.len());
        for i in 0..self.values.len() {
            out.extend([self.in_tangents[i], self.values[i], self.out_tangents[i]]);
        }
        out
    }

    /// The value at time `t`, as a glTF viewer computes it (clamped outside the keys).
    pub fn sample(&self, t: f32) -> Vec3 {
        let n = self.times.len();
        if n == 1 || t <= self.times[0] {
            return self.values[0];
        }
        if t >= self.times[n - 1] {
            return self.values[n - 1];
        }
        // The last key with time ≤ t; with repeated times the later key wins (the jump has
        // happened at its time).
        let k = self.times.partition_point(|&tk| tk <= t) - 1;
        let (t0, t1) = (self.times[k], self.times[k + 1]);
        let dt = t1 - t0;
        let x = (t - t0) / dt;
        match self.interpolation {
            Interpolation::Step => self.values[k],
            Interpolation::Linear => self.values[k].lerp(self.values[k + 1], x),
            Interpolation::CubicSpline => {
                let seg = self.segment(k);
                seg.eval(f64::from(x)).as_vec3()
            }
        }
    }

    /// The velocity at time `t` in units per second, as the sampler moves (zero outside the keys
    /// and for STEP; at a key, the velocity of the interval that starts there).
    pub fn velocity(&self, t: f32) -> Vec3 {
        let n = self.times.len();
        if n < 2
            || t < self.times[0]
            || t > self.times[n - 1]
            || self.interpolation == Interpolation::Step
        {
            return Vec3::ZERO;
        }
        let k = (self.times.partition_point(|&tk| tk <= t).max(1) - 1).min(n - 2);
        let dt = f64::from(self.times[k + 1]) - f64::from(self.times[k]);
        if !(dt > 0.0) {
            return Vec3::ZERO;
        }
        let x = (f64::from(t) - f64::from(self.times[k])) / dt;
        (self.segment(k).deriv(x) / dt).as_vec3()
    }

    /// The path parameter (see [`Track::path`]) the sampler is at at time `t`: key index plus
    /// the fraction of the interval (clamped to the keys).
    pub fn param(&self, t: f32) -> f64 {
        let n = self.times.len();
        if n < 2 || t <= self.times[0] {
            return 0.0;
        }
        if t >= self.times[n - 1] {
            return (n - 1) as f64;
        }
        let k = self.times.partition_point(|&tk| tk <= t) - 1;
        let dt = f64::from(self.times[k + 1]) - f64::from(self.times[k]);
        k as f64 + (f64::from(t) - f64::from(self.times[k])) / dt
    }

    /// Segment `k` (between keys `k` and `k + 1`) as a cubic in its local parameter.
    fn segment(&self, k: usize) -> Cubic {
        let p0 = self.values[k].as_dvec3();
        let p1 = self.values[k + 1].as_dvec3();
        let dt = f64::from(self.times[k + 1]) - f64::from(self.times[k]);
        match self.interpolation {
            Interpolation::CubicSpline if dt > 0.0 => Cubic::hermite(
                p0,
                self.out_tangents[k].as_dvec3() * dt,
                p1,
                self.in_tangents[k + 1].as_dvec3() * dt,
            ),
            _ => Cubic::line(p0, p1),
        }
    }

    /// The geometric path the track moves along, one segment per key interval, with the key
    /// index as parameter (key `k` is at `u = k`).
    ///
    /// A zero-duration interval (repeated key time) becomes the straight segment between its
    /// two values. A track with a single key gives one point-segment. STEP tracks are returned
    /// as their polyline, though a STEP sampler never moves along it.
    pub fn path(&self) -> Path {
        let n = self.times.len();
        if n == 1 {
            let p = self.values[0].as_dvec3();
            return Path::new(vec![Cubic::line(p, p)]);
        }
        Path::new((0..n - 1).map(|k| self.segment(k)).collect())
    }

    /// Keys where the path turns: the interior keys whose incoming and outgoing directions of
    /// motion differ by more than about 1e-6 rad (stationary stretches are looked across).
    ///
    /// For LINEAR tracks these are the polyline's corners, which a resampled motion must hit
    /// exactly to stay on the path; CUBICSPLINE tracks have them where a key's in- and
    /// out-tangents point different ways.
    pub fn corner_keys(&self, path: &Path) -> Vec<usize> {
        let n = self.times.len();
        if n < 3 || self.interpolation == Interpolation::Step {
            return Vec::new();
        }
        if self.interpolation == Interpolation::Linear {
            return self.polyline_corners();
        }
        path.corners()
    }

    /// [`Track::corner_keys`] for LINEAR tracks, without normalizing: the directions are the
    /// key differences, and a turn of angle θ shows as `a·b ≤ 0` or `|a×b|² > sin²θ·|a|²|b|²`.
    pub(crate) fn polyline_corners(&self) -> Vec<usize> {
        let values = &self.values;
        let d = |k: usize| (values[k + 1] - values[k]).as_dvec3();
        let mut out = Vec::new();
        // The last moving direction before key k, looking across holds; each difference is
        // taken once, as the next key's incoming one.
        let mut before: Option<glam::DVec3> = None;
        let mut incoming = d(0);
        for k in 1..values.len() - 1 {
            if incoming != glam::DVec3::ZERO {
                before = Some(incoming);
            }
            let outgoing = d(k);
            incoming = outgoing;
            let Some(a) = before else { continue };
            if outgoing == glam::DVec3::ZERO {
                continue;
            }
            if turned(a, outgoing) {
                out.push(k);
            }
        }
        out
    }

    /// Speed statistics over time, measured on the track as a viewer plays it.
    ///
    /// Speed is `|dP/dt|` in units per second. The mean and the coefficient of variation are
    /// time-weighted over `[t0, t1]`: the first moment of each key interval is its arc length
    /// (exact for LINEAR, 5-point Gauss–Legendre for CUBICSPLINE), the second moment `∫|P'|²`
    /// is exact in closed form. Zero-duration jumps take no time and are left out. Minimum and
    /// maximum are taken at the ends and middle of every key interval. A track that never
    /// moves, or takes no time, has all zeros.
    pub fn speed_stats(&self) -> SpeedStats {
        self.speed_stats_with(|_, seg| {
            if self.interpolation == Interpolation::CubicSpline {
                let q = seg.hodograph();
                GL5.iter().map(|&(x, w)| w * q.speed(x)).sum()
            } else {
                seg.c[1].length()
            }
        })
        .unwrap_or_default()
    }

    /// [`Track::speed_stats`] with the arc length of each key interval supplied by
    /// `length(k, segment)` (e.g. from an arc-length table already built). `None` for STEP.
    pub(crate) fn speed_stats_with(
        &self,
        length: impl Fn(usize, &Cubic) -> f64,
    ) -> Option<SpeedStats> {
        if self.interpolation == Interpolation::Step {
            return None;
        }
        let n = self.times.len();
        let mut total_time = 0.0;
        let mut first = 0.0;
        let mut second = 0.0;
        let mut min = f64::INFINITY;
        let mut max: f64 = 0.0;
        let linear = self.interpolation == Interpolation::Linear;
        for k in 0..n.saturating_sub(1) {
            let dt = f64::from(self.times[k + 1]) - f64::from(self.times[k]);
            if !(dt > 0.0) {
                continue;
            }
            total_time += dt;
            let inv = 1.0 / dt;
            if linear {
                let d = (self.values[k + 1] - self.values[k]).as_dvec3();
                let l = length(k, &Cubic::line(glam::DVec3::ZERO, d));
                first += l;
                second += l * l * inv;
                min = min.min(l * inv);
                max = max.max(l * inv);
                continue;
            }
            let seg = self.segment(k);
            // In time, speed is |P'(x)|/dt over dt: ∫ speed dt = L_k, ∫ speed² dt = ∫|P'|² dx / dt.
            first += length(k, &seg);
            let [d0, d1, d2] = seg.hodograph().d;
            let moment = d0.length_squared()
                + d0.dot(d1)
                + (d1.length_squared() + 2.0 * d0.dot(d2)) / 3.0
                + 0.5 * d1.dot(d2)
                + d2.length_squared() / 5.0;
            second += moment.max(0.0) * inv;
            for v in [d0, d0 + 0.5 * d1 + 0.25 * d2, d0 + d1 + d2] {
                let v = v.length() * inv;
                min = min.min(v);
                max = max.max(v);
            }
        }
        if total_time <= 0.0 || first <= 0.0 {
            return Some(SpeedStats::default());
        }
        let mean = first / total_time;
        let var = (second / total_time - mean * mean).max(0.0);
        Some(SpeedStats {
            min,
            mean,
            max,
            cv: var.sqrt() / mean,
        })
    }
}

impl Track {
    /// The keys `first..=last` (`first <= last < len`) as a track of their own, with the same
    /// interpolation and tangents.
    pub fn keys_between(&self, first: usize, last: usize) -> Track {
        let r = first..last + 1;
        let tangents = |t: &Vec<Vec3>| {
            if t.is_empty() {
                Vec::new()
            } else {
                t[r.clone()].to_vec()
            }
        };
        Track {
            interpolation: self.interpolation,
            times: self.times[r.clone()].to_vec(),
            values: self.values[r.clone()].to_vec(),
            in_tangents: tangents(&self.in_tangents),
            out_tangents: tangents(&self.out_tangents),
        }
    }

    /// How far the track's speed is from the speed that `speed` asks for, relative to the mean
    /// speed: `sqrt(1/T ∫ (v(t) − v*(t))² dt) / (L/T)` over `[t0, t1]`, where `T = t1 − t0`, `L`
    /// is `length` (the path's arc length) and `v*(t) = (L/T)·S'(τ)` with `τ = (t − t0)/T`.
    ///
    /// For the constant curve this is the coefficient of variation of [`Track::speed_stats`].
    /// LINEAR intervals move at one speed, so each is compared with the target's mean over it,
    /// `L·(S(τ₁) − S(τ₀))/Δt`: a piecewise-linear bake of any curve scores near zero whatever
    /// its key rate. CUBICSPLINE intervals are compared point by point (5-point Gauss–Legendre
    /// per interval). Zero-duration jumps take no time. `0` for a track that never moves, takes
    /// no time, or is STEP.
    pub fn speed_deviation(&self, speed: &crate::math::speed::SpeedCurve, length: f64) -> f64 {
        let n = self.times.len();
        if n < 2 || self.interpolation == Interpolation::Step || !(length > 0.0) {
            return 0.0;
        }
        let t0 = f64::from(self.times[0]);
        let total = f64::from(self.times[n - 1]) - t0;
        if !(total > 0.0) {
            return 0.0;
        }
        let mean = length / total;
        let tau = |t: f64| (t - t0) / total;
        let mut sum = 0.0;
        for k in 0..n - 1 {
            let (a, b) = (f64::from(self.times[k]), f64::from(self.times[k + 1]));
            let dt = b - a;
            if !(dt > 0.0) {
                continue;
            }
            if self.interpolation == Interpolation::Linear {
                let v = f64::from((self.values[k + 1] - self.values[k]).length()) / dt;
                let target = length * (speed.eval(tau(b)) - speed.eval(tau(a))) / dt;
                sum += (v - target) * (v - target) * dt;
                continue;
            }
            let seg = self.segment(k);
            let q = seg.hodograph();
            for &(x, w) in &GL5 {
                let v = q.speed(x) / dt;
                let target = mean * speed.deriv(tau(a + x * dt));
                let d = if target.is_finite() { v - target } else { 0.0 };
                sum += w * d * d * dt;
            }
        }
        (sum / total).max(0.0).sqrt() / mean
    }
}

/// Speed of a track over time, in scene units per second.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize)]
pub struct SpeedStats {
    /// Smallest speed seen.
    pub min: f64,
    /// Time-weighted mean speed.
    pub mean: f64,
    /// Largest speed seen.
    pub max: f64,
    /// Coefficient of variation: time-weighted standard deviation over mean (0 = constant speed).
    pub cv: f64,
}

#[cfg(test)]
mod tests {
    use super::*;

    fn v(x: f32, y: f32, z: f32) -> Vec3 {
        Vec3::new(x, y, z)
    }

    #[test]
    fn rejects_bad_keys() {
        assert_eq!(
            Track::linear(vec![], vec![]).unwrap_err(),
            TrackError::Empty
        );
        assert!(matches!(
            Track::linear(vec![0.0, 1.0], vec![Vec3::ZERO]),
            Err(TrackError::CountMismatch { expected: 2, .. })
        ));
        assert!(matches!(
            Track::new(
                Interpolation::CubicSpline,
                vec![0.0, 1.0],
                vec![Vec3::ZERO; 2]
            ),
            Err(TrackError::CountMismatch { expected: 6, .. })
        ));
        assert!(matches!(
            Track::linear(vec![0.0, f32::NAN], vec![Vec3::ZERO; 2]),
            Err(TrackError::NonFiniteTime { index: 1, .. })
        ));
        assert!(matches!(
            Track::linear(vec![0.0, 1.0], vec![Vec3::ZERO, v(f32::INFINITY, 0.0, 0.0)]),
            Err(TrackError::NonFiniteValue { index: 1 })
        ));
        assert!(matches!(
            Track::linear(vec![0.0, 2.0, 1.0], vec![Vec3::ZERO; 3]),
            Err(TrackError::DecreasingTime { index: 2, .. })
        ));
        // Equal times are a jump, not an error.
        assert!(Track::linear(vec![0.0, 1.0, 1.0], vec![Vec3::ZERO; 3]).is_ok());
    }

    #[test]
    fn samples_like_a_viewer() {
        let t = Track::linear(
            vec![0.0, 1.0, 1.0, 3.0],
            vec![Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::Y * 3.0],
        )
        .unwrap();
        assert_eq!(t.sample(-1.0), Vec3::ZERO);
        assert_eq!(t.sample(0.5), v(0.5, 0.0, 0.0));
        assert_eq!(t.sample(1.0), Vec3::Y, "the jump has happened at its time");
        assert_eq!(t.sample(2.0), Vec3::Y * 2.0);
        assert_eq!(t.sample(9.0), Vec3::Y * 3.0);

        // CUBICSPLINE: tangents are per second and scaled by Δt = 2.
        let c = Track::cubic(
            vec![0.0, 2.0],
            vec![Vec3::ZERO, Vec3::X],
            vec![Vec3::ZERO, Vec3::X * 0.5],
            vec![Vec3::X * 0.5, Vec3::ZERO],
        )
        .unwrap();
        // Hermite with m0 = m1 = 1 (= 0.5/s × 2 s) on a unit step is the straight line x.
        for i in 0..=8 {
            let t = i as f32 * 0.25;
            assert!((c.sample(t) - v(t / 2.0, 0.0, 0.0)).length() < 1e-6);
        }
    }

    #[test]
    fn speed_deviation_matches_the_cv_for_constant_speed_and_scores_eased_bakes() {
        use crate::math::speed::SpeedCurve;
        let uneven = Track::linear(
            vec![0.0, 1.0, 1.5, 3.0],
            vec![
                Vec3::ZERO,
                Vec3::X,
                Vec3::new(3.0, 0.0, 0.0),
                Vec3::new(4.0, 0.0, 0.0),
            ],
        )
        .unwrap();
        let cv = uneven.speed_stats().cv;
        assert!(cv > 0.1);
        assert!((uneven.speed_deviation(&SpeedCurve::Constant, 4.0) - cv).abs() < 1e-9);
        // Keys placed exactly on an ease-in-out over a straight line: no deviation from it, a
        // large one from constant speed.
        let ease = SpeedCurve::EaseInOut;
        let times: Vec<f32> = (0..=30).map(|i| i as f32 / 30.0).collect();
        let values = times
            .iter()
            .map(|&t| Vec3::X * 2.0 * ease.eval(f64::from(t)) as f32)
            .collect();
        let eased = Track::linear(times, values).unwrap();
        assert!(eased.speed_deviation(&ease, 2.0) < 1e-5);
        assert!(eased.speed_deviation(&SpeedCurve::Constant, 2.0) > 0.3);
        let still = Track::linear(vec![0.0, 1.0], vec![Vec3::ONE, Vec3::ONE]).unwrap();
        assert_eq!(still.speed_deviation(&ease, 0.0), 0.0);
    }

    #[test]
    fn speed_stats_of_uneven_keys() {
        // 1 unit in 1 s, then 3 units in 1 s: mean 2, std 1.
        let t = Track::linear(
            vec![0.0, 1.0, 2.0],
            vec![Vec3::ZERO, Vec3::X, Vec3::X * 4.0],
        )
        .unwrap();
        let s = t.speed_stats();
        assert!((s.mean - 2.0).abs() < 1e-12);
        assert!((s.cv - 0.5).abs() < 1e-12);
        assert_eq!((s.min, s.max), (1.0, 3.0));
        let still = Track::linear(vec![0.0, 1.0], vec![Vec3::ONE; 2]).unwrap();
        assert_eq!(still.speed_stats(), SpeedStats::default());
    }

    #[test]
    fn corners_of_a_polyline() {
        let t = Track::linear(
            vec![0.0, 1.0, 2.0, 3.0, 4.0, 5.0],
            vec![
                Vec3::ZERO,
                Vec3::X,       // straight on: not a corner
                Vec3::X * 2.0, // turns to +y
                v(2.0, 1.0, 0.0),
                v(2.0, 1.0, 0.0), // a hold, then straight on
                v(2.0, 2.0, 0.0),
            ],
        )
        .unwrap();
        assert_eq!(t.corner_keys(&t.path()), vec![2]);
        // Turning back on itself is a corner too.
        let back =
            Track::linear(vec![0.0, 1.0, 2.0], vec![Vec3::ZERO, Vec3::X, Vec3::ZERO]).unwrap();
        assert_eq!(back.corner_keys(&back.path()), vec![1]);
    }
}
