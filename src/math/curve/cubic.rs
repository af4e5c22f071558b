//! One cubic polynomial segment of a motion path, evaluated in `f64`.

use glam::DVec3;

/// A cubic polynomial `P(x) = c0 + c1·x + c2·x² + c3·x³` on the local parameter `x ∈ [0, 1]`.
///
/// Every path kind the crate handles (glTF LINEAR and CUBICSPLINE samplers, and the spline
/// types of later stages) reduces to a chain of these. A straight segment has `c2 = c3 = 0`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cubic {
    /// Coefficients in the power basis, lowest degree first.
    pub c: [DVec3; 4],
}

impl Cubic {
    /// The straight segment from `p0` (at `x = 0`) to `p1` (at `x = 1`), at constant speed.
    pub fn line(p0: DVec3, p1: DVec3) -> Self {
        Cubic {
            c: [p0, p1 - p0, DVec3::ZERO, DVec3::ZERO],
        }
    }

    /// The cubic Hermite segment with end values `p0`, `p1` and end derivatives `m0`, `m1`
    /// (derivatives with respect to `x`, i.e. already multiplied by the key interval for glTF).
    ///
    /// `P(x) = (2x³−3x²+1)p0 + (x³−2x²+x)m0 + (−2x³+3x²)p1 + (x³−x²)m1`, as in the glTF 2.0
    /// specification, appendix C ("Spline interpolation").
    pub fn hermite(p0: DVec3, m0: DVec3, p1: DVec3, m1: DVec3) -> Self {
        let d = p1 - p0;
        Cubic {
            c: [p0, m0, 3.0 * d - 2.0 * m0 - m1, -2.0 * d + m0 + m1],
        }
    }

    /// The cubic Bézier segment with control points `b0..b3`.
    pub fn bezier(b0: DVec3, b1: DVec3, b2: DVec3, b3: DVec3) -> Self {
        Cubic {
            c: [
                b0,
                3.0 * (b1 - b0),
                3.0 * (b2 - 2.0 * b1 + b0),
                b3 - 3.0 * b2 + 3.0 * b1 - b0,
            ],
        }
    }

    /// Position at `x` (not clamped: the polynomial extends outside `[0, 1]`).
    #[inline]
    pub fn eval(&self, x: f64) -> DVec3 {
        let [c0, c1, c2, c3] = self.c;
        c0 + x * (c1 + x * (c2 + x * c3))
    }

    /// First derivative `dP/dx` at `x`.
    #[inline]
    pub fn deriv(&self, x: f64) -> DVec3 {
        let [_, c1, c2, c3] = self.c;
        c1 + x * (2.0 * c2 + x * (3.0 * c3))
    }

    /// Second derivative `d²P/dx²` at `x`.
    #[inline]
    pub fn deriv2(&self, x: f64) -> DVec3 {
        let [_, _, c2, c3] = self.c;
        2.0 * c2 + 6.0 * x * c3
    }

    /// Third derivative `d³P/dx³` (constant).
    #[inline]
    pub fn deriv3(&self) -> DVec3 {
        6.0 * self.c[3]
    }

    /// An upper bound of the arc length on `[0, 1]`: `|c1| + |c2| + |c3|`, since
    /// `|P'(x)| ≤ |c1| + 2x|c2| + 3x²|c3|` (exact for a straight segment).
    pub fn length_bound(&self) -> f64 {
        self.c[1].length() + self.c[2].length() + self.c[3].length()
    }

    /// Whether the segment is a straight line traversed at constant speed (`c2 = c3 = 0`).
    #[inline]
    pub fn is_line(&self) -> bool {
        self.c[2] == DVec3::ZERO && self.c[3] == DVec3::ZERO
    }

    /// The derivative `P'(x)` as its own quadratic, for evaluating the speed.
    pub fn hodograph(&self) -> Hodograph {
        Hodograph {
            d: [self.c[1], 2.0 * self.c[2], 3.0 * self.c[3]],
        }
    }

    /// Unit tangent at `x`, robust where the speed vanishes.
    ///
    /// Where `P'(x)` is (numerically) zero, the direction of motion is that of the first
    /// non-vanishing higher derivative, signed so that it points the way the curve moves on the
    /// `side` of `x` asked for. Returns `None` only when the segment is a single point.
    pub fn unit_tangent(&self, x: f64, side: Side) -> Option<DVec3> {
        let scale =
            self.c[1].length() + self.c[2].length() + self.c[3].length() + f64::MIN_POSITIVE;
        let tiny = scale * 1e-12;
        let d1 = self.deriv(x);
        if d1.length() > tiny {
            return Some(d1.normalize());
        }
        // Near a stationary point the velocity is P'(x+h) ≈ P''·h + P'''·h²/2: along −P''
        // before the point and +P'' after it (a cusp), or along +P''' on both sides.
        let d2 = self.deriv2(x);
        if d2.length() > tiny {
            let sign = match side {
                Side::Before => -1.0,
                Side::After => 1.0,
            };
            return Some(sign * d2.normalize());
        }
        let d3 = self.deriv3();
        if d3.length() > tiny {
            return Some(d3.normalize());
        }
        None
    }
}

/// Which side of a parameter value a one-sided quantity is taken on.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Side {
    /// The limit from smaller parameter values (the incoming direction).
    Before,
    /// The limit from larger parameter values (the outgoing direction).
    After,
}

/// The derivative of a cubic, `P'(x) = d0 + d1·x + d2·x²`, kept as a vector quadratic.
///
/// The speed is computed as the length of this vector rather than as the square root of the
/// squared-speed quartic: near a stop the quartic cancels to `ε·|P'|²` and its root carries
/// an error of `√ε`, while the vector form stays accurate to `ε` of its terms.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hodograph {
    /// Coefficients, lowest degree first.
    pub d: [DVec3; 3],
}

impl Hodograph {
    /// `|P'(x)|`.
    #[inline]
    pub fn speed(&self, x: f64) -> f64 {
        let [d0, d1, d2] = self.d;
        (d0 + x * (d1 + x * d2)).length()
    }

    /// `|d0| + |d1| + |d2|`: the size of the terms, which bounds the speed's rounding error.
    pub fn scale(&self) -> f64 {
        self.d.iter().map(|v| v.length()).sum()
    }

    /// Whether the speed is constant (a straight segment traversed uniformly).
    #[inline]
    pub fn is_constant(&self) -> bool {
        self.d[1] == DVec3::ZERO && self.d[2] == DVec3::ZERO
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: DVec3, b: DVec3, tol: f64) -> bool {
        (a - b).length() <= tol
    }

    #[test]
    fn hermite_matches_its_end_conditions() {
        let p0 = DVec3::new(1.0, 2.0, 3.0);
        let p1 = DVec3::new(-1.0, 0.5, 4.0);
        let m0 = DVec3::new(0.3, -2.0, 1.0);
        let m1 = DVec3::new(5.0, 1.0, -1.0);
        let c = Cubic::hermite(p0, m0, p1, m1);
        assert!(close(c.eval(0.0), p0, 1e-15));
        assert!(close(c.eval(1.0), p1, 1e-14));
        assert!(close(c.deriv(0.0), m0, 1e-14));
        assert!(close(c.deriv(1.0), m1, 1e-13));
    }

    #[test]
    fn bezier_matches_de_casteljau() {
        let b = [
            DVec3::new(0.0, 0.0, 0.0),
            DVec3::new(1.0, 2.0, 0.0),
            DVec3::new(3.0, 2.0, 1.0),
            DVec3::new(4.0, 0.0, 0.0),
        ];
        let c = Cubic::bezier(b[0], b[1], b[2], b[3]);
        for i in 0..=10 {
            let x = i as f64 / 10.0;
            let l = |a: DVec3, b: DVec3| a + (b - a) * x;
            let (q0, q1, q2) = (l(b[0], b[1]), l(b[1], b[2]), l(b[2], b[3]));
            let (r0, r1) = (l(q0, q1), l(q1, q2));
            assert!(close(c.eval(x), l(r0, r1), 1e-14));
        }
    }

    #[test]
    fn derivatives_match_finite_differences() {
        let c = Cubic::hermite(
            DVec3::new(0.0, 1.0, 0.0),
            DVec3::new(2.0, 0.0, -1.0),
            DVec3::new(3.0, -1.0, 2.0),
            DVec3::new(0.0, 4.0, 1.0),
        );
        let h = 1e-6;
        for i in 0..=8 {
            let x = i as f64 / 8.0;
            let fd1 = (c.eval(x + h) - c.eval(x - h)) / (2.0 * h);
            let fd2 = (c.deriv(x + h) - c.deriv(x - h)) / (2.0 * h);
            assert!(close(c.deriv(x), fd1, 1e-7), "P' at {x}");
            assert!(close(c.deriv2(x), fd2, 1e-7), "P'' at {x}");
            let v = c.hodograph().speed(x);
            assert!((v - c.deriv(x).length()).abs() < 1e-12 * (1.0 + v));
        }
    }

    #[test]
    fn unit_tangent_at_a_cusp_follows_the_motion() {
        // P(x) = ((x−½)³, (x−½)², 0) stops at x = ½ and turns back in y.
        // Expanded: (x−½)³ = x³ − 1.5x² + 0.75x − 0.125; (x−½)² = x² − x + 0.25.
        let c = Cubic {
            c: [
                DVec3::new(-0.125, 0.25, 0.0),
                DVec3::new(0.75, -1.0, 0.0),
                DVec3::new(-1.5, 1.0, 0.0),
                DVec3::new(1.0, 0.0, 0.0),
            ],
        };
        assert!(c.deriv(0.5).length() < 1e-15);
        // It arrives moving along −y and leaves along +y (P'' = (0, 2, 0)).
        let before = c.unit_tangent(0.5, Side::Before).unwrap();
        let after = c.unit_tangent(0.5, Side::After).unwrap();
        assert!(close(before, -DVec3::Y, 1e-12), "{before}");
        assert!(close(after, DVec3::Y, 1e-12), "{after}");
        let point = Cubic::line(DVec3::ONE, DVec3::ONE);
        assert!(point.unit_tangent(0.3, Side::After).is_none());
    }
}
