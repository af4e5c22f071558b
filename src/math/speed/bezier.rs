//! The CSS `cubic-bezier(x1, y1, x2, y2)` timing function.

/// A CSS timing function: the Bézier from `(0, 0)` to `(1, 1)` with control points
/// `(x1, y1)`, `(x2, y2)`, read as progress `y` against time `x` (CSS Easing Functions
/// Level 1, §2.3). Evaluating at `τ` solves `x(p) = τ` for the curve parameter `p` and returns
/// `y(p)`.
///
/// # Invariants
///
/// `x1, x2 ∈ [0, 1]` (as CSS requires, so `x` is monotone) and `y1, y2 ∈ [0, 1]` (stricter than
/// CSS, which allows overshoot: a speed curve must stay in `[0, 1]` and never decrease, and with
/// these bounds the Bézier's progress never does).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CubicBezier {
    x1: f64,
    y1: f64,
    x2: f64,
    y2: f64,
}

impl CubicBezier {
    /// The timing function, or `None` when a coordinate is outside `[0, 1]` or not finite.
    pub fn new(x1: f64, y1: f64, x2: f64, y2: f64) -> Option<Self> {
        let ok = |v: f64| (0.0..=1.0).contains(&v);
        (ok(x1) && ok(y1) && ok(x2) && ok(y2)).then_some(CubicBezier { x1, y1, x2, y2 })
    }

    /// The control points `(x1, y1, x2, y2)`.
    pub fn control_points(&self) -> (f64, f64, f64, f64) {
        (self.x1, self.y1, self.x2, self.y2)
    }

    fn bez(a: f64, b: f64, p: f64) -> f64 {
        let q = 1.0 - p;
        3.0 * q * q * p * a + 3.0 * q * p * p * b + p * p * p
    }

    fn bez_d(a: f64, b: f64, p: f64) -> f64 {
        let q = 1.0 - p;
        3.0 * q * q * a + 6.0 * q * p * (b - a) + 3.0 * p * p * (1.0 - b)
    }

    /// The curve parameter `p` with `x(p) = τ`: Newton from a linear guess, safeguarded by
    /// bisection (x is monotone), to full `f64` precision.
    fn solve(&self, tau: f64) -> f64 {
        let (mut lo, mut hi) = (0.0, 1.0);
        let mut p = tau;
        for _ in 0..100 {
            let f = Self::bez(self.x1, self.x2, p) - tau;
            if f.abs() < 1e-15 {
                break;
            }
            if f > 0.0 {
                hi = p;
            } else {
                lo = p;
            }
            let d = Self::bez_d(self.x1, self.x2, p);
            let next = if d > 0.0 { p - f / d } else { f64::NAN };
            p = if next > lo && next < hi {
                next
            } else {
                0.5 * (lo + hi)
            };
            if hi - lo < 1e-16 {
                break;
            }
        }
        p
    }

    /// Progress at time `τ ∈ [0, 1]` (clamped).
    pub fn eval(&self, tau: f64) -> f64 {
        let tau = tau.clamp(0.0, 1.0);
        Self::bez(self.y1, self.y2, self.solve(tau)).clamp(0.0, 1.0)
    }

    /// The smallest `τ` with `S(τ) ≥ σ`: solves `y(p) = σ` (y is monotone), returns `x(p)`.
    pub fn inverse(&self, sigma: f64) -> f64 {
        if sigma.is_nan() || sigma <= 0.0 {
            return 0.0;
        }
        let p = super::solve_monotone(
            |p| Self::bez(self.y1, self.y2, p),
            |p| Self::bez_d(self.y1, self.y2, p),
            sigma.min(1.0),
            0.0,
            1.0,
        );
        Self::bez(self.x1, self.x2, p).clamp(0.0, 1.0)
    }

    /// `dS/dτ = y'(p) / x'(p)`. Infinite where `x'` vanishes but `y'` does not (the curve starts
    /// or ends vertically); where both vanish, the ratio of second derivatives.
    pub fn deriv(&self, tau: f64) -> f64 {
        let tau = tau.clamp(0.0, 1.0);
        let p = self.solve(tau);
        let dx = Self::bez_d(self.x1, self.x2, p);
        let dy = Self::bez_d(self.y1, self.y2, p);
        if dx > 1e-12 {
            return dy / dx;
        }
        if dy > 1e-12 {
            return f64::INFINITY;
        }
        // Both vanish (an end with a zero-length handle): x ≈ x''p²/2, y ≈ y''p²/2 near it.
        let d2 = |a: f64, b: f64| 6.0 * (1.0 - p) * (b - 2.0 * a) + 6.0 * p * (1.0 - 2.0 * b + a);
        let (ddx, ddy) = (d2(self.x1, self.x2), d2(self.y1, self.y2));
        if ddx.abs() > 1e-12 {
            (ddy / ddx).max(0.0)
        } else {
            1.0
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn css_keywords() {
        // `linear` is cubic-bezier(0, 0, 1, 1): S(τ) = τ.
        let linear = CubicBezier::new(0.0, 0.0, 1.0, 1.0).unwrap();
        for i in 0..=10 {
            let t = i as f64 / 10.0;
            assert!((linear.eval(t) - t).abs() < 1e-12);
        }
        // `ease-in-out` is cubic-bezier(0.42, 0, 0.58, 1): symmetric about (½, ½).
        let eio = CubicBezier::new(0.42, 0.0, 0.58, 1.0).unwrap();
        assert!((eio.eval(0.5) - 0.5).abs() < 1e-12);
        for i in 0..=10 {
            let t = i as f64 / 10.0;
            assert!((eio.eval(t) + eio.eval(1.0 - t) - 1.0).abs() < 1e-12);
        }
        // Browsers give ease (0.25, 0.1, 0.25, 1) at 50% as ≈ 0.8024.
        let ease = CubicBezier::new(0.25, 0.1, 0.25, 1.0).unwrap();
        assert!((ease.eval(0.5) - 0.802403387584857).abs() < 1e-9);
        assert!(CubicBezier::new(0.5, -0.2, 0.5, 1.2).is_none());
        assert!(CubicBezier::new(1.5, 0.0, 0.5, 1.0).is_none());
    }

    #[test]
    fn derivative_matches_finite_differences() {
        let c = CubicBezier::new(0.3, 0.1, 0.6, 0.95).unwrap();
        let h = 1e-7;
        for i in 1..100 {
            let t = i as f64 / 100.0;
            let fd = (c.eval(t + h) - c.eval(t - h)) / (2.0 * h);
            assert!(
                (fd - c.deriv(t)).abs() < 1e-5,
                "at {t}: {fd} vs {}",
                c.deriv(t)
            );
        }
        let vertical = CubicBezier::new(0.0, 0.5, 1.0, 1.0).unwrap();
        assert!(vertical.deriv(0.0).is_infinite());
    }
}
