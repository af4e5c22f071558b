//! Arc length by adaptive Gauss–Legendre integration, inverted by safeguarded Newton.
//!
//! `s(u) = ∫₀ᵘ |P'(v)| dv`. Each segment's speed `|P'(x)|` (the length of its hodograph, see
//! [`Hodograph`]) is integrated with the 5-point Gauss–Legendre rule over panels that are halved
//! until the rule on a panel and on its two halves agree within the panel's share of the error
//! budget (the adaptive scheme of kurbo's `CubicBez::arclen`, which uses Legendre–Gauss
//! quadrature in the base case and an error estimate to decide when to subdivide). Panels where
//! the speed comes close to zero, whose integrand has a near-kink, are split finely; smooth
//! stretches keep one pair of panels per segment. Straight segments are integrated exactly.
//!
//! The inverse `u(s)` finds the panel by binary search on its cumulative start length, then runs
//! Newton's method on the exact `s(u)` (quadrature from the panel start), safeguarded by
//! bisection inside the panel's bracket so that it converges where the speed vanishes.

use crate::math::curve::cubic::Hodograph;
use crate::math::curve::path::Path;
use crate::math::quadrature::GL5;

/// Deepest panel halving; `2⁻⁴⁰` of a segment is far below `f64` resolution of `u`.
const MAX_DEPTH: u32 = 40;
/// Newton iterations before giving up (bisection guarantees progress, so this is never reached
/// in practice: 60 halvings exhaust `f64`).
const MAX_ITERATIONS: u32 = 64;

#[derive(Clone, Copy, Debug)]
struct Panel {
    /// Segment index.
    seg: u32,
    /// Local start of the panel in the segment.
    x0: f64,
    /// Local end of the panel.
    x1: f64,
    /// Arc length at the panel start.
    s0: f64,
    /// `1 / length` of the panel (0 for a panel of no length).
    inv_len: f64,
    /// The inverse's first guess models `s` on the panel as `length·(b·θ + a·θ²)` with the
    /// speed running linearly between its end values (`a + b = 1`); `b` and `4a`.
    b: f64,
    a4: f64,
}

/// An arc-length table of Gauss–Legendre panels over a [`Path`].
#[derive(Clone, Debug)]
pub struct GaussTable {
    panels: Vec<Panel>,
    /// Index of each segment's first panel.
    first: Vec<u32>,
    speed: Vec<Hodograph>,
    line: Vec<bool>,
    length: f64,
    error: f64,
    tolerance: f64,
    /// Most panels the table may grow to (see [`PANELS_PER_SEGMENT`]).
    budget: usize,
}

/// Panels are budgeted at this many per segment (plus [`PANELS_EXTRA`]) for accuracies down to
/// 1e-6, and as many again for each decade finer ([`panel_budget`]): far more than hard paths
/// use (smooth segments take one or two, a near-stop a few dozen, a few more per decade), and
/// a bound on the memory a pathological path can claim. Past it, panels are accepted with
/// their estimate, which the reported error then shows.
const PANELS_PER_SEGMENT: usize = 16;
const PANELS_EXTRA: usize = 4096;

/// Decades of accuracy beyond which the budget grows no more (1e-6 · 1e-14 = 1e-20).
const MAX_BUDGET_DECADES: usize = 15;

/// The most panels a table of `segments` may grow to at `accuracy`: [`PANELS_PER_SEGMENT`]
/// per segment and decade of accuracy at or below 1e-6, plus [`PANELS_EXTRA`].
fn panel_budget(segments: usize, accuracy: f64) -> usize {
    let decades = if accuracy > 0.0 {
        ((1e-6 / accuracy).log10().ceil().max(0.0) as usize + 1).min(MAX_BUDGET_DECADES)
    } else {
        MAX_BUDGET_DECADES
    };
    segments
        .saturating_mul(PANELS_PER_SEGMENT)
        .saturating_mul(decades)
        .saturating_add(PANELS_EXTRA)
}

impl GaussTable {
    /// Builds the table for `accuracy` relative to the path length: each segment may err by
    /// half the accuracy times its own length (spread over its panels by width), and the
    /// inverse stops within the other half of `accuracy × L`.
    pub fn new(path: &Path, accuracy: f64) -> Self {
        let n = path.segment_count();
        let speed: Vec<Hodograph> = path.segments().iter().map(|c| c.hodograph()).collect();
        let line: Vec<bool> = speed.iter().map(Hodograph::is_constant).collect();
        let accuracy = accuracy.max(0.0);
        let mut table = GaussTable {
            panels: Vec::with_capacity(2 * n),
            first: Vec::with_capacity(n),
            speed,
            line,
            length: 0.0,
            error: 0.0,
            tolerance: 0.0,
            budget: panel_budget(n, accuracy),
        };
        for k in 0..n {
            table.first.push(table.panels.len() as u32);
            let q = table.speed[k];
            if table.line[k] {
                let v = q.speed(0.0);
                table.push(k as u32, (0.0, 1.0), (v, v), v);
                continue;
            }
            let whole = gl5(&q, 0.0, 1.0);
            let per_unit = 0.5 * accuracy * whole.value;
            table.panel(k as u32, &q, (0.0, 1.0), Some(whole), per_unit, 0);
        }
        table.tolerance = 0.5 * accuracy * table.length;
        table
    }

    fn push(&mut self, seg: u32, (x0, x1): (f64, f64), (v0, v1): (f64, f64), length: f64) {
        let sum = v0 + v1;
        let (b, a) = if sum > 0.0 {
            (2.0 * v0 / sum, (v1 - v0) / sum)
        } else {
            (1.0, 0.0)
        };
        self.panels.push(Panel {
            seg,
            x0,
            x1,
            s0: self.length,
            inv_len: if length > 0.0 { 1.0 / length } else { 0.0 },
            b,
            a4: 4.0 * a,
        });
        self.length += length;
    }

    /// Integrates `[a, b]` of segment `seg` into panels; `whole` is the rule on the interval
    /// when the caller has it.
    ///
    /// An interval whose a-priori error bound meets its share `per_unit·(b − a)` becomes one
    /// panel; else it is halved, and the halves are kept if both have such a bound, or if they
    /// agree with the whole within the share (the classic adaptive estimate, which also covers
    /// near-stops where no bound exists); else each half is refined in turn.
    fn panel(
        &mut self,
        seg: u32,
        q: &Hodograph,
        (a, b): (f64, f64),
        whole: Option<Rule>,
        per_unit: f64,
        depth: u32,
    ) {
        let share = per_unit * (b - a);
        if let Some(bound) = a_priori_bound(q, a, b) {
            if bound <= share {
                let w = whole.unwrap_or_else(|| gl5(q, a, b));
                self.push(seg, (a, b), (w.va, w.vb), w.value);
                self.error += bound;
                return;
            }
        }
        let m = 0.5 * (a + b);
        let left = gl5(q, a, m);
        let right = gl5(q, m, b);
        let estimate = match a_priori_bound(q, a, m).zip(a_priori_bound(q, m, b)) {
            Some((l, r)) if l + r <= share => l + r,
            _ => {
                let w = whole.unwrap_or_else(|| gl5(q, a, b));
                (left.value + right.value - w.value).abs()
            }
        };
        // Below the rounding noise of the speed itself, halving cannot improve anything.
        let noise = 64.0 * f64::EPSILON * q.scale() * (b - a);
        let full = self.panels.len() >= self.budget;
        if estimate <= share || estimate <= noise || depth >= MAX_DEPTH || full {
            self.push(seg, (a, m), (left.va, left.vb), left.value);
            self.push(seg, (m, b), (right.va, right.vb), right.value);
            self.error += estimate;
            return;
        }
        self.panel(seg, q, (a, m), Some(left), per_unit, depth + 1);
        self.panel(seg, q, (m, b), Some(right), per_unit, depth + 1);
    }

    /// Total arc length.
    pub fn length(&self) -> f64 {
        self.length
    }

    /// Estimated absolute error bound of `s(u)`, in scene units: the sum of the panels'
    /// quadrature error estimates (each the difference between a panel and its two halves,
    /// which over-estimates the error of the halves kept).
    pub fn error(&self) -> f64 {
        self.error
    }

    /// The Newton stopping tolerance of the inverse, in scene units: an inverse is accepted when
    /// its arc length is within this of the one asked for.
    pub fn inversion_tolerance(&self) -> f64 {
        self.tolerance
    }

    /// Number of panels.
    pub fn panels(&self) -> usize {
        self.panels.len()
    }

    /// `s(k)`: the arc length at the start of segment `k` (the path's key `k`), exactly as the
    /// table sums it; `k ≥ n` gives the total length.
    pub fn arclen_at_key(&self, k: usize) -> f64 {
        self.first
            .get(k)
            .map_or(self.length, |&i| self.panels[i as usize].s0)
    }

    /// `s(u)`, the arc length from the path start to `u` (clamped to the domain).
    pub fn arclen(&self, u: f64) -> f64 {
        let n = self.speed.len();
        if u.is_nan() || u <= 0.0 {
            return 0.0;
        }
        if u >= n as f64 {
            return self.length;
        }
        let seg = u.floor() as u32;
        let x = u - f64::from(seg);
        let i = self
            .panels
            .partition_point(|p| p.seg < seg || (p.seg == seg && p.x0 <= x))
            .max(1)
            - 1;
        let p = self.panels[i];
        let q = &self.speed[p.seg as usize];
        if self.line[p.seg as usize] {
            return p.s0 + q.speed(0.0) * (x - p.x0);
        }
        p.s0 + gl5_value(q, p.x0, x)
    }

    /// `u(s)`: the parameter at arc length `s` (clamped to `[0, length]`).
    pub fn inv_arclen(&self, s: f64) -> f64 {
        let mut hint = 0;
        self.inv_arclen_hinted(s, &mut hint).0
    }

    /// `u(s)` starting the panel search at `*hint` and leaving the found panel there, so that a
    /// non-decreasing sequence of lengths is inverted in amortized constant search time. Also
    /// returns the achieved residual `|s(u) − s|` of the Newton iteration (0 where the inverse
    /// is exact: straight segments, holds and the ends).
    pub fn inv_arclen_hinted(&self, s: f64, hint: &mut usize) -> (f64, f64) {
        let n = self.speed.len();
        if s.is_nan() || s <= 0.0 {
            *hint = 0;
            return (0.0, 0.0);
        }
        if s >= self.length {
            *hint = self.panels.len() - 1;
            return (n as f64, 0.0);
        }
        let i = self.find_panel(s, *hint);
        *hint = i;
        let p = self.panels[i];
        let base = f64::from(p.seg);
        if p.inv_len == 0.0 {
            return (base + p.x0, 0.0);
        }
        let frac = ((s - p.s0) * p.inv_len).clamp(0.0, 1.0);
        if self.line[p.seg as usize] {
            return (base + p.x0 + (p.x1 - p.x0) * frac, 0.0);
        }
        let (x, residual) = self.newton(&self.speed[p.seg as usize], p, s, frac);
        (base + x, residual)
    }

    /// Finds the last panel whose start length is ≤ `s`, searching near `hint` first.
    #[inline]
    fn find_panel(&self, s: f64, hint: usize) -> usize {
        let panels = &self.panels;
        let h = hint.min(panels.len() - 1);
        if panels[h].s0 <= s {
            // Walk forward a few panels, then fall back to binary search on the rest.
            let mut i = h;
            for _ in 0..8 {
                match panels.get(i + 1) {
                    Some(next) if next.s0 <= s => i += 1,
                    _ => return i,
                }
            }
            i + panels[i..].partition_point(|p| p.s0 <= s) - 1
        } else {
            panels[..h].partition_point(|p| p.s0 <= s).max(1) - 1
        }
    }

    /// Safeguarded Newton on `f(x) = s0 + ∫_{x0}^{x} |P'| − s` within the panel; returns the
    /// root and the last `|f|` evaluated.
    ///
    /// The first guess inverts the quadratic model of `s` whose speed runs linearly from the
    /// panel's start speed to its end speed, scaled to the panel's length: exact for constant
    /// acceleration, so most inversions are accepted at the first evaluation.
    fn newton(&self, q: &Hodograph, p: Panel, s: f64, frac: f64) -> (f64, f64) {
        let (mut lo, mut hi) = (p.x0, p.x1);
        // F(θ) = bθ + aθ² with a + b = 1; θ = 2f / (b + √(b² + 4af)), stable for a → 0.
        let disc = (p.b * p.b + p.a4 * frac).max(0.0);
        let theta = (2.0 * frac / (p.b + disc.sqrt())).clamp(0.0, 1.0);
        let theta = if theta.is_finite() { theta } else { frac };
        let mut x = p.x0 + (p.x1 - p.x0) * theta;
        let target = s - p.s0;
        // f and the speed at x. Once Newton's steps are short, f moves on by the 2-point
        // Gauss rule over the step (error ∝ step⁵, far below the tolerance) instead of a new
        // 5-point integral from the panel start.
        let mut f = gl5_value(q, p.x0, x) - target;
        let short = (p.x1 - p.x0) / 64.0;
        let mut residual = f.abs();
        for _ in 0..MAX_ITERATIONS {
            residual = f.abs();
            if residual <= self.tolerance {
                break;
            }
            if f > 0.0 {
                hi = x;
            } else {
                lo = x;
            }
            let v = q.speed(x);
            let newton = x - f / v;
            let next = if newton > lo && newton < hi {
                newton
            } else {
                0.5 * (lo + hi)
            };
            f = if (next - x).abs() <= short {
                let (a, b) = if next > x { (x, next) } else { (next, x) };
                let (h, c) = (b - a, 0.5 * (a + b));
                let d = 0.5 * h * 0.577_350_269_189_625_8;
                let step = 0.5 * h * (q.speed(c - d) + q.speed(c + d));
                if next > x { f + step } else { f - step }
            } else {
                gl5_value(q, p.x0, next) - target
            };
            x = next;
            if hi - lo <= 4.0 * f64::EPSILON * hi.abs().max(1.0) {
                break;
            }
        }
        (x, residual)
    }
}

/// An a-priori bound on the error of the 5-point rule over `[a, b]` of a segment, when the
/// velocity there, re-expanded as `v(a + h·t) = e0 + w(t)`, `w = e1·t + e2·t²` (`h = b − a`),
/// stays far from zero.
///
/// The speed `sqrt(v·v)` extends analytically into the Bernstein ellipse `E_r` around
/// `[0, 1]` as long as `|z| ≤ 0.9` for `v·v = |e0|²(1 + z)` (with `|w| ≤ (|e1| + |e2|)·T²`,
/// `T` the largest `|t|` on the ellipse), and there `|speed| ≤ √1.9·|e0|`. By
/// L. N. Trefethen, *Approximation Theory and Approximation Practice* (SIAM 2013), theorem
/// 19.3, the `(n + 1)`-point Gauss rule (here `n = 4`) then errs by at most
/// `(64/15)·M·r^(−2n)/(r² − 1)` times the half-width. Returns `None` when no ellipse with
/// `r ≥ 2` qualifies.
fn a_priori_bound(q: &Hodograph, a: f64, b: f64) -> Option<f64> {
    // (r, T², (64/15)·√1.9·r^(−8)/(r² − 1)·½) for the ellipses tried, tightest bound first.
    const ELLIPSES: [(f64, f64, f64); 5] = {
        const fn row(r: f64) -> (f64, f64, f64) {
            let t = 0.5 * (1.0 + 0.5 * (r + 1.0 / r));
            let r2 = r * r;
            let r8 = r2 * r2 * r2 * r2;
            // √1.9 = 1.378404875209022.
            (
                r,
                t * t,
                64.0 / 15.0 * 1.378_404_875_209_022 / r8 / (r2 - 1.0) * 0.5,
            )
        }
        [row(8.0), row(6.0), row(4.0), row(3.0), row(2.0)]
    };
    // The largest w with 2w + w² ≤ 0.9.
    const W_MAX: f64 = 0.378_404_875_209_022;
    let h = b - a;
    let [d0, d1, d2] = q.d;
    let e0 = d0 + a * (d1 + a * d2);
    let e1 = (d1 + 2.0 * a * d2) * h;
    let e2 = d2 * (h * h);
    let v0 = e0.length();
    if !(v0 > 0.0) {
        return None;
    }
    let rho = (e1.length() + e2.length()) / v0;
    ELLIPSES
        .iter()
        .find(|&&(_, t2, _)| rho * t2 <= W_MAX)
        .map(|&(_, _, c)| c * v0 * h)
}

/// The 5-point rule on an interval: the integral of the speed, and the speed at the ends
/// estimated by extending the line through the 2nd and 4th nodes (exact for linear speed; used
/// only for the inverse's first guess).
#[derive(Clone, Copy, Debug)]
struct Rule {
    value: f64,
    va: f64,
    vb: f64,
}

/// `∫_a^b |P'|` with the 5-point Gauss–Legendre rule.
#[inline]
fn gl5(q: &Hodograph, a: f64, b: f64) -> Rule {
    let h = b - a;
    let v0 = q.speed(a + h * GL5[0].0);
    let v1 = q.speed(a + h * GL5[1].0);
    let v2 = q.speed(a + h * GL5[2].0);
    let v3 = q.speed(a + h * GL5[3].0);
    let v4 = q.speed(a + h * GL5[4].0);
    let sum = GL5[0].1 * (v0 + v4) + GL5[1].1 * (v1 + v3) + GL5[2].1 * v2;
    // Nodes 1 and 3 sit at ½ ∓ 0.2692; the ends are 0.5 / 0.5385 = 0.9285 spans out.
    let slope = (v3 - v1) * (0.5 / (GL5[3].0 - GL5[1].0));
    Rule {
        value: sum * h,
        va: (v2 - slope).max(0.0),
        vb: (v2 + slope).max(0.0),
    }
}

/// `∫_a^b |P'|` alone.
#[inline]
fn gl5_value(q: &Hodograph, a: f64, b: f64) -> f64 {
    gl5(q, a, b).value
}
