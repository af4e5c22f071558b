//! A motion path: a chain of cubic segments with a global parameter.

use glam::DVec3;

use super::cubic::{Cubic, Side};

/// A continuous-or-not chain of cubic segments, parameterized by `u ∈ [0, n]` where `n` is the
/// number of segments: segment `k` covers `u ∈ [k, k + 1]` with local parameter `x = u − k`.
///
/// The parameter is the key index of the source, not time: a glTF sampler with repeated key
/// times still gives a segment per key interval (a straight one, see
/// [`Track::path`](crate::Track::path)), so the path never has a gap in `u`.
///
/// # Invariants
///
/// At least one segment; all coefficients finite (checked where paths are built from data).
#[derive(Clone, Debug, PartialEq)]
pub struct Path {
    segments: Vec<Cubic>,
}

impl Path {
    /// A path from its segments.
    ///
    /// # Panics
    ///
    /// If `segments` is empty.
    pub fn new(segments: Vec<Cubic>) -> Self {
        assert!(!segments.is_empty(), "a path needs at least one segment");
        Path { segments }
    }

    /// The polyline through `points`, one straight segment per consecutive pair.
    ///
    /// # Panics
    ///
    /// If fewer than two points are given.
    pub fn polyline(points: &[DVec3]) -> Self {
        assert!(points.len() >= 2, "a polyline needs at least two points");
        Path::new(points.windows(2).map(|w| Cubic::line(w[0], w[1])).collect())
    }

    /// The segments, in order.
    pub fn segments(&self) -> &[Cubic] {
        &self.segments
    }

    /// An upper bound of the path's arc length (the sum of [`Cubic::length_bound`]), computed
    /// without integrating: for bounding the work of a resampling before it starts.
    pub fn length_bound(&self) -> f64 {
        self.segments.iter().map(Cubic::length_bound).sum()
    }

    /// Number of segments `n`; the domain is `u ∈ [0, n]`.
    pub fn segment_count(&self) -> usize {
        self.segments.len()
    }

    /// The parameter domain's end `n` as `f64`.
    pub fn end(&self) -> f64 {
        self.segments.len() as f64
    }

    /// Splits a global parameter into `(segment, local x)`, clamping `u` to the domain.
    ///
    /// Integer `u` maps to the start of segment `u` (the end of the last segment for `u = n`).
    #[inline]
    pub fn locate(&self, u: f64) -> (usize, f64) {
        locate(self.segments.len(), u)
    }

    /// Position at `u` (clamped to the domain).
    #[inline]
    pub fn eval(&self, u: f64) -> DVec3 {
        let (k, x) = self.locate(u);
        self.segments[k].eval(x)
    }

    /// Derivative `dP/du` at `u`, from the segment `u` starts (see [`Path::locate`]).
    #[inline]
    pub fn deriv(&self, u: f64) -> DVec3 {
        let (k, x) = self.locate(u);
        self.segments[k].deriv(x)
    }

    /// Unit direction of motion at `u`, taken on the given side.
    ///
    /// At a segment boundary `Side::Before` looks at the end of the previous segment and
    /// `Side::After` at the start of the next one, so corners get two directions. Segments that
    /// are a single point (holds) are skipped over. Returns `None` when the whole path is a point.
    pub fn unit_tangent(&self, u: f64, side: Side) -> Option<DVec3> {
        let n = self.segments.len();
        let (mut k, mut x) = self.locate(u);
        if side == Side::Before && x == 0.0 && k > 0 {
            k -= 1;
            x = 1.0;
        }
        if let Some(t) = self.segments[k].unit_tangent(x, side) {
            return Some(t);
        }
        // A stationary segment: use the motion on the nearest moving segment in the direction
        // asked for, then the other direction.
        let next = (k + 1..n).find_map(|j| self.segments[j].unit_tangent(0.0, Side::After));
        let prev = (0..k)
            .rev()
            .find_map(|j| self.segments[j].unit_tangent(1.0, Side::Before));
        match side {
            Side::After => next.or(prev),
            Side::Before => prev.or(next),
        }
    }

    /// The interior integer parameters (segment joints) where the path turns: where the direction
    /// of motion arriving differs from the one leaving by more than about 1e-6 rad (stationary
    /// stretches are looked across). A resampled motion must put a key at each to stay on the
    /// path.
    pub fn corners(&self) -> Vec<usize> {
        let segs = &self.segments;
        (1..segs.len())
            .filter(|&k| {
                let (a, b) = (segs[k - 1].deriv(1.0), segs[k].deriv(0.0));
                if a != DVec3::ZERO && b != DVec3::ZERO {
                    return turned(a, b);
                }
                // A stop at the joint: the directions come from higher derivatives.
                let u = k as f64;
                match (
                    self.unit_tangent(u, Side::Before),
                    self.unit_tangent(u, Side::After),
                ) {
                    (Some(a), Some(b)) => a.dot(b) < 1.0 - CORNER_COS,
                    _ => false,
                }
            })
            .collect()
    }

    /// The parameter in `[lo, hi]` whose point is closest to `p`.
    ///
    /// Every segment in the range is searched: a straight segment by projection, a curved one
    /// by 16 samples and a golden-section search around the best. Cost is linear in the number
    /// of segments in the range.
    pub fn nearest(&self, p: DVec3, lo: f64, hi: f64) -> f64 {
        self.closest_per_segment(p, lo, hi)
            .into_iter()
            .min_by(|a, b| a.0.total_cmp(&b.0))
            .map_or(lo.clamp(0.0, self.end()), |c| c.1)
    }

    /// For every segment overlapping `[lo, hi]`, its point closest to `p` within the range, as
    /// `(squared distance, u)`: the candidates [`Path::nearest`] chooses from. A path that
    /// passes the same place twice has two candidates at the same distance.
    pub fn closest_per_segment(&self, p: DVec3, lo: f64, hi: f64) -> Vec<(f64, f64)> {
        let (lo, hi) = (lo.max(0.0), hi.min(self.end()));
        let mut out = Vec::new();
        if !(hi >= lo) {
            return out;
        }
        let first = (lo.floor() as usize).min(self.segments.len() - 1);
        let last = (hi.ceil() as usize).clamp(first + 1, self.segments.len());
        for k in first..last {
            let seg = &self.segments[k];
            let (xa, xb) = ((lo - k as f64).max(0.0), (hi - k as f64).min(1.0));
            if xb < xa {
                continue;
            }
            let dist = |x: f64| (seg.eval(x) - p).length_squared();
            let x = if seg.is_line() {
                let d = seg.c[1];
                let dd = d.length_squared();
                if dd > 0.0 {
                    ((p - seg.c[0]).dot(d) / dd).clamp(xa, xb)
                } else {
                    xa
                }
            } else {
                let step = (xb - xa) / 16.0;
                let mut x = xa;
                for i in 0..=16 {
                    let xi = xa + step * i as f64;
                    if dist(xi) < dist(x) {
                        x = xi;
                    }
                }
                // Golden-section search in the bracket around the best sample: robust where
                // Newton stalls (at stationary points of the curve, |P − p|² is flat).
                let (mut a, mut b) = ((x - step).max(xa), (x + step).min(xb));
                let g = 0.5 * (5f64.sqrt() - 1.0);
                let (mut c, mut d) = (b - g * (b - a), a + g * (b - a));
                let (mut fc, mut fd) = (dist(c), dist(d));
                for _ in 0..80 {
                    if fc < fd {
                        b = d;
                        d = c;
                        fd = fc;
                        c = b - g * (b - a);
                        fc = dist(c);
                    } else {
                        a = c;
                        c = d;
                        fc = fd;
                        d = a + g * (b - a);
                        fd = dist(d);
                    }
                }
                let mid = 0.5 * (a + b);
                if dist(mid) < dist(x) { mid } else { x }
            };
            out.push((dist(x), k as f64 + x));
        }
        out
    }
}

/// A turn sharper than about 1e-6 rad is a corner: `1 − cos θ` and `sin² θ` at that angle.
const CORNER_COS: f64 = 5e-13;
const CORNER_SIN2: f64 = 1e-12;

/// Whether the non-zero directions `a` then `b` turn by more than about 1e-6 rad.
pub(crate) fn turned(a: DVec3, b: DVec3) -> bool {
    a.dot(b) <= 0.0
        || a.cross(b).length_squared() > CORNER_SIN2 * a.length_squared() * b.length_squared()
}

/// [`Path::locate`] on a path of `segments` segments (at least one): `(segment, local x)` of
/// the global parameter `u`, clamped to `[0, segments]`.
#[inline]
pub(crate) fn locate(segments: usize, u: f64) -> (usize, f64) {
    if u.is_nan() || u <= 0.0 {
        return (0, 0.0);
    }
    // `u` is positive here, so truncation is its floor (and a library call less per key).
    let k = u as usize;
    if k >= segments {
        return (segments - 1, 1.0);
    }
    (k, u - k as f64)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn locate_clamps_and_splits() {
        let p = Path::polyline(&[DVec3::ZERO, DVec3::X, DVec3::X + DVec3::Y]);
        assert_eq!(p.locate(-1.0), (0, 0.0));
        assert_eq!(p.locate(0.25), (0, 0.25));
        assert_eq!(p.locate(1.0), (1, 0.0));
        assert_eq!(p.locate(2.0), (1, 1.0));
        assert_eq!(p.locate(7.0), (1, 1.0));
        assert_eq!(p.eval(1.5), DVec3::new(1.0, 0.5, 0.0));
    }

    #[test]
    fn corners_have_two_tangents_and_holds_are_skipped() {
        let p = Path::polyline(&[DVec3::ZERO, DVec3::X, DVec3::X, DVec3::X + DVec3::Y]);
        assert_eq!(p.unit_tangent(1.0, Side::Before), Some(DVec3::X));
        assert_eq!(p.unit_tangent(1.0, Side::After), Some(DVec3::Y));
        assert_eq!(p.unit_tangent(1.5, Side::After), Some(DVec3::Y));
        assert_eq!(p.unit_tangent(1.5, Side::Before), Some(DVec3::X));
        assert_eq!(p.unit_tangent(2.0, Side::Before), Some(DVec3::X));
        let point = Path::polyline(&[DVec3::ONE, DVec3::ONE]);
        assert_eq!(point.unit_tangent(0.5, Side::After), None);
    }
}
