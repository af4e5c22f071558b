//! Uniform cubic B-splines: clamped (through the first and last point) or periodic.

use glam::DVec3;

use crate::math::curve::cubic::Cubic;
use crate::math::curve::path::Path;

/// The uniform B-spline with control `points` (at least two).
///
/// Open: the clamped ("open uniform") spline of degree `min(3, n − 1)`, whose knot vector
/// repeats its end knots `degree + 1` times, so the curve starts at the first point, ends at the
/// last, and has one polynomial piece per interior knot interval (`n − degree` of them).
/// Closed: the periodic uniform cubic, one piece per point,
/// `P(x) = ⅙[(1−x)³P₀ + (3x³ − 6x² + 4)P₁ + (−3x³ + 3x² + 3x + 1)P₂ + x³P₃]` over consecutive
/// points, C² everywhere, seam included (it passes near, not through, its points).
///
/// # Panics
///
/// If fewer than two points are given (callers check).
pub fn bspline(points: &[DVec3], closed: bool) -> Path {
    let n = points.len();
    assert!(n >= 2, "a spline needs at least two points");
    if closed && n >= 3 {
        let at = |i: usize| points[i % n];
        return Path::new(
            (0..n)
                .map(|i| {
                    let (p0, p1, p2, p3) = (at(i + n - 1), at(i), at(i + 1), at(i + 2));
                    // Power-basis coefficients of the uniform B-spline matrix.
                    Cubic {
                        c: [
                            (p0 + 4.0 * p1 + p2) / 6.0,
                            (p2 - p0) / 2.0,
                            (p0 - 2.0 * p1 + p2) / 2.0,
                            (-p0 + 3.0 * p1 - 3.0 * p2 + p3) / 6.0,
                        ],
                    }
                })
                .collect(),
        );
    }
    let mut pts = points.to_vec();
    if closed {
        // Two points: a loop is the line there and back.
        pts.push(points[0]);
    }
    let n = pts.len();
    let degree = 3.min(n - 1);
    // Clamped knots: degree+1 zeros, 1 .. n−degree−1, degree+1 copies of n−degree.
    let spans = n - degree;
    let mut knots = vec![0.0; degree + 1];
    knots.extend((1..spans).map(|k| k as f64));
    knots.extend(std::iter::repeat_n(spans as f64, degree + 1));
    let segments = (0..spans)
        .map(|s| {
            let (a, b) = (s as f64, (s + 1) as f64);
            // Sample the span at four parameters (de Boor) and fit the cubic through them: exact,
            // since the span is a polynomial of degree ≤ 3.
            let xs = [0.0, 1.0 / 3.0, 2.0 / 3.0, 1.0];
            let ys = xs.map(|x| de_boor(&pts, &knots, degree, s + degree, a + (b - a) * x));
            fit_cubic(ys)
        })
        .collect();
    Path::new(segments)
}

/// de Boor's algorithm: the point at `u` of span `k` (`knots[k] ≤ u ≤ knots[k+1]`).
fn de_boor(points: &[DVec3], knots: &[f64], p: usize, k: usize, u: f64) -> DVec3 {
    let mut d: Vec<DVec3> = (0..=p).map(|j| points[j + k - p]).collect();
    for r in 1..=p {
        for j in (r..=p).rev() {
            let i = j + k - p;
            let denom = knots[i + p - r + 1] - knots[i];
            let a = if denom == 0.0 {
                0.0
            } else {
                (u - knots[i]) / denom
            };
            d[j] = (1.0 - a) * d[j - 1] + a * d[j];
        }
    }
    d[p]
}

/// The cubic through four samples at `x = 0, ⅓, ⅔, 1` (Lagrange, in power basis).
fn fit_cubic(y: [DVec3; 4]) -> Cubic {
    // With nodes 0, 1/3, 2/3, 1 the power-basis coefficients are fixed combinations of the y.
    let [y0, y1, y2, y3] = y;
    Cubic {
        c: [
            y0,
            (-11.0 * y0 + 18.0 * y1 - 9.0 * y2 + 2.0 * y3) / 2.0,
            (18.0 * y0 - 45.0 * y1 + 36.0 * y2 - 9.0 * y3) / 2.0,
            (-9.0 * y0 + 27.0 * y1 - 27.0 * y2 + 9.0 * y3) / 2.0,
        ],
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn open_spline_interpolates_its_ends_and_is_c2() {
        let pts = [
            DVec3::ZERO,
            DVec3::new(1.0, 2.0, 0.0),
            DVec3::new(3.0, 2.0, 1.0),
            DVec3::new(4.0, 0.0, 0.0),
            DVec3::new(6.0, -1.0, 2.0),
            DVec3::new(7.0, 1.0, 0.0),
        ];
        let p = bspline(&pts, false);
        assert_eq!(p.segment_count(), 3);
        assert!((p.eval(0.0) - pts[0]).length() < 1e-12);
        assert!((p.eval(p.end()) - pts[5]).length() < 1e-12);
        // The end tangent points at the second control point (clamped B-splines, like Béziers).
        let d = p.segments()[0].deriv(0.0).normalize();
        assert!((d - (pts[1] - pts[0]).normalize()).length() < 1e-12);
        for k in 1..p.segment_count() {
            let (a, b) = (&p.segments()[k - 1], &p.segments()[k]);
            assert!((a.eval(1.0) - b.eval(0.0)).length() < 1e-12);
            assert!((a.deriv(1.0) - b.deriv(0.0)).length() < 1e-10);
            assert!((a.deriv2(1.0) - b.deriv2(0.0)).length() < 1e-9);
        }
        // Two and three points: a line and a quadratic Bézier.
        let line = bspline(&pts[..2], false);
        assert!((line.eval(0.5) - pts[1] * 0.5).length() < 1e-12);
        let quad = bspline(&pts[..3], false);
        let want = 0.25 * pts[0] + 0.5 * pts[1] + 0.25 * pts[2];
        assert!((quad.eval(0.5) - want).length() < 1e-12);
    }

    #[test]
    fn closed_spline_is_c2_across_the_seam() {
        let pts = [
            DVec3::ZERO,
            DVec3::X * 2.0,
            DVec3::new(2.0, 2.0, 0.0),
            DVec3::new(0.0, 2.0, 1.0),
        ];
        let p = bspline(&pts, true);
        let (a, b) = (&p.segments()[3], &p.segments()[0]);
        assert!((a.eval(1.0) - b.eval(0.0)).length() < 1e-12);
        assert!((a.deriv(1.0) - b.deriv(0.0)).length() < 1e-12);
        assert!((a.deriv2(1.0) - b.deriv2(0.0)).length() < 1e-12);
    }
}
