//! Chord tables: arc length by forward differencing, uniform or adaptive.
//!
//! Both are the classic schemes of Parent, *Computer Animation*, §3.2: sample `P(u)` at
//! increasing `u`, sum the chord lengths into a table of `(u, s)` pairs, and invert by searching
//! the table and interpolating linearly. They are simple and fast to build, but the table is
//! a polyline: the length is underestimated by `O(h²)` and the inverse is only first-order
//! accurate in speed, since `s` is treated as linear in `u` between entries.

use glam::Vec3;

use crate::math::curve::cubic::Cubic;
use crate::math::curve::path::Path;

/// A table of `(u, s)` pairs with `s` the cumulative chord length, inverted by linear
/// interpolation.
#[derive(Clone, Debug)]
pub struct ChordTable {
    u: Vec<f64>,
    s: Vec<f64>,
    error: f64,
    budget: usize,
    /// For a uniform table, its entries per segment: the entry of key `k` is `k × steps`.
    steps: Option<usize>,
}

impl ChordTable {
    /// Uniform forward differencing: `steps` equal steps of `u` in every segment (clamped to
    /// 1..=65536).
    ///
    /// The error estimate is Richardson's: the chord sum converges as `h²`, so the error of the
    /// fine table is about a third of its difference from the table with every other sample.
    pub fn uniform(path: &Path, steps: u32) -> Self {
        let steps = steps.clamp(1, 1 << 16) as usize;
        let n = path.segment_count();
        if steps == 1 {
            return Self::one_chord_each(n, path.segments().iter().copied());
        }
        let mut u = Vec::with_capacity(n * steps + 1);
        let mut s = Vec::with_capacity(n * steps + 1);
        u.push(0.0);
        s.push(0.0);
        let mut total = 0.0;
        let mut coarse = 0.0;
        for (k, seg) in path.segments().iter().enumerate() {
            let mut prev = seg.eval(0.0);
            let mut prev2 = prev;
            for j in 1..=steps {
                let x = j as f64 / steps as f64;
                let p = seg.eval(x);
                total += (p - prev).length();
                if j % 2 == 0 || j == steps {
                    coarse += (p - prev2).length();
                    prev2 = p;
                }
                prev = p;
                u.push(k as f64 + x);
                s.push(total);
            }
        }
        ChordTable {
            u,
            s,
            error: ((total - coarse) / 3.0).abs(),
            budget: usize::MAX,
            steps: Some(steps),
        }
    }

    /// The table of the polyline through `vertices` (at least two), one entry per vertex:
    /// [`ChordTable::uniform`] with one step of the path of [`Cubic::line`] segments between
    /// them (a LINEAR track's path), to the bit, without that path.
    pub fn polyline(vertices: &[Vec3]) -> Self {
        let lines = vertices
            .windows(2)
            .map(|w| Cubic::line(w[0].as_dvec3(), w[1].as_dvec3()));
        Self::one_chord_each(vertices.len() - 1, lines)
    }

    /// One chord per segment of `segments` (`n` of them): the coarse table is the same one, so
    /// each chord is measured once, and the estimate `(total − coarse)/3` is 0 (NaN for a
    /// length that overflowed).
    fn one_chord_each(n: usize, segments: impl Iterator<Item = Cubic>) -> Self {
        let mut u = Vec::with_capacity(n + 1);
        let mut s = Vec::with_capacity(n + 1);
        u.push(0.0);
        s.push(0.0);
        let mut total = 0.0;
        for (k, seg) in segments.enumerate() {
            total += (seg.eval(1.0) - seg.eval(0.0)).length();
            u.push(k as f64 + 1.0);
            s.push(total);
        }
        ChordTable {
            u,
            s,
            error: if total.is_finite() { 0.0 } else { f64::NAN },
            budget: usize::MAX,
            steps: Some(1),
        }
    }

    /// Adaptive forward differencing: an interval is split in two while the two half-chords
    /// exceed the chord by more than its share of `tolerance` (absolute, scene units), so
    /// flat stretches get few entries and tight bends many.
    ///
    /// Every segment is first split into four intervals, so that an S-bend whose midpoint
    /// happens to lie on the chord is not mistaken for a straight line. The table grows to at
    /// most [`chord_budget`] entries; past it, intervals are kept with their estimate, which
    /// [`ChordTable::error`] then shows.
    pub fn adaptive(path: &Path, tolerance: f64) -> Self {
        let n = path.segment_count();
        let per_unit = tolerance.max(0.0) / n as f64;
        let mut table = ChordTable {
            u: vec![0.0],
            s: vec![0.0],
            error: 0.0,
            budget: chord_budget(n, tolerance / super::rough_length(path)),
            steps: None,
        };
        for (k, seg) in path.segments().iter().enumerate() {
            let k = k as f64;
            let eval = |x: f64| seg.eval(x);
            for q in 0..4 {
                let (a, b) = (q as f64 / 4.0, (q + 1) as f64 / 4.0);
                table.subdivide(&eval, k, a, eval(a), b, eval(b), per_unit, 0);
            }
        }
        table
    }

    #[allow(
        clippy::too_many_arguments,
        reason = "a recursive step carries its interval"
    )]
    fn subdivide(
        &mut self,
        eval: &impl Fn(f64) -> glam::DVec3,
        k: f64,
        a: f64,
        pa: glam::DVec3,
        b: f64,
        pb: glam::DVec3,
        per_unit: f64,
        depth: u32,
    ) {
        let m = 0.5 * (a + b);
        let pm = eval(m);
        let chord = (pb - pa).length();
        let halves = (pm - pa).length() + (pb - pm).length();
        let estimate = (halves - chord) / 3.0;
        let full = self.u.len() >= self.budget;
        if estimate <= per_unit * (b - a) || depth >= 30 || full {
            let base = *self.s.last().expect("table starts with an entry");
            self.u.push(k + m);
            self.s.push(base + (pm - pa).length());
            self.u.push(k + b);
            self.s.push(base + halves);
            self.error += estimate.max(0.0);
            return;
        }
        self.subdivide(eval, k, a, pa, m, pm, per_unit, depth + 1);
        self.subdivide(eval, k, m, pm, b, pb, per_unit, depth + 1);
    }

    /// Total chord length.
    pub fn length(&self) -> f64 {
        *self.s.last().expect("table is never empty")
    }

    /// Estimated absolute error of the table's length, in scene units.
    pub fn error(&self) -> f64 {
        self.error
    }

    /// Number of table entries.
    pub fn entries(&self) -> usize {
        self.u.len()
    }

    /// `s(u)` by linear interpolation in the table (clamped).
    pub fn arclen(&self, u: f64) -> f64 {
        interpolate(&self.u, &self.s, u)
    }

    /// `u(s)` by binary search and linear interpolation (clamped).
    pub fn inv_arclen(&self, s: f64) -> f64 {
        interpolate(&self.s, &self.u, s)
    }

    /// `s(k)` at the path's key `k`: the table's own entry for a uniform table, without a
    /// search.
    pub fn arclen_at_key(&self, k: usize) -> f64 {
        match self.steps.and_then(|m| self.s.get(k * m)) {
            Some(&s) => s,
            None => self.arclen(k as f64),
        }
    }

    /// `u(s)` as [`ChordTable::inv_arclen`] (the same value), searching from the entry `*hint`
    /// outwards and leaving the entry found there: for non-decreasing lengths, amortized
    /// constant time.
    pub fn inv_arclen_hinted(&self, s: f64, hint: &mut usize) -> f64 {
        let (xs, ys) = (&self.s, &self.u);
        let n = xs.len();
        if s.is_nan() || s <= xs[0] || s >= xs[n - 1] {
            return interpolate(xs, ys, s);
        }
        // The first entry above `s`, as `interpolate` finds it: galloping from the hint.
        let mut i = (*hint).clamp(1, n - 1);
        if xs[i - 1] > s {
            let mut step = 1;
            while i > step && xs[i - step - 1] > s {
                step *= 2;
            }
            let lo = i.saturating_sub(step).max(1);
            i = lo + xs[lo..i].partition_point(|&v| v <= s);
        } else if xs[i] <= s {
            let mut step = 1;
            while i + step < n && xs[i + step] <= s {
                step *= 2;
            }
            let hi = (i + step).min(n - 1);
            i = i + 1 + xs[i + 1..=hi].partition_point(|&v| v <= s);
        }
        *hint = i;
        let (x0, x1) = (xs[i - 1], xs[i]);
        let (y0, y1) = (ys[i - 1], ys[i]);
        if x1 <= x0 {
            return y0;
        }
        y0 + (y1 - y0) * (s - x0) / (x1 - x0)
    }
}

/// Chord entries a segment may have at a relative tolerance of 1e-4 and coarser.
const ENTRIES_PER_SEGMENT: usize = 64;

/// Most entries an adaptive table may have whatever the tolerance (256 MiB of `(u, s)` pairs),
/// unless the path's segments alone need more.
const MAX_ENTRIES: usize = 1 << 24;

/// The most entries an adaptive chord table over `segments` may grow to at the tolerance
/// `relative` to the path's length: chords converge as `h²`, so [`ENTRIES_PER_SEGMENT`] times
/// `√(1e-4 / relative)` a segment (and no fewer than at 1e-4), plus 4096, capped at
/// [`MAX_ENTRIES`] (but never below the 1e-4 budget).
fn chord_budget(segments: usize, relative: f64) -> usize {
    let base = segments
        .saturating_mul(ENTRIES_PER_SEGMENT)
        .saturating_add(4096);
    let scale = if relative > 0.0 {
        (1e-4 / relative).sqrt().max(1.0)
    } else {
        f64::INFINITY
    };
    let scaled = (base as f64 * scale).min(MAX_ENTRIES as f64) as usize;
    scaled.max(base)
}

/// Piecewise-linear interpolation of `ys` over the non-decreasing `xs`, clamped at the ends.
fn interpolate(xs: &[f64], ys: &[f64], x: f64) -> f64 {
    let n = xs.len();
    if x.is_nan() || x <= xs[0] {
        return ys[0];
    }
    if x >= xs[n - 1] {
        return ys[n - 1];
    }
    let i = xs.partition_point(|&v| v <= x);
    let (x0, x1) = (xs[i - 1], xs[i]);
    let (y0, y1) = (ys[i - 1], ys[i]);
    if x1 <= x0 {
        return y0;
    }
    y0 + (y1 - y0) * (x - x0) / (x1 - x0)
}
