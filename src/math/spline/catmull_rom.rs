//! Catmull–Rom splines, exactly as three.js `CatmullRomCurve3` builds them.
//!
//! Each segment between points `p1` and `p2` is the cubic with those ends whose end tangents come
//! from the neighbours `p0` and `p3`. Uniform splines (`alpha = 0`) take the tangents
//! `tension·(p2 − p0)` and `tension·(p3 − p1)`; centripetal (`alpha = ½`) and chordal
//! (`alpha = 1`) splines use the non-uniform formula with knot spacings
//! `dtᵢ = |pᵢ₊₁ − pᵢ|^alpha` (spacings under 1e-4 replaced as three.js does), rescaled to the
//! segment (P. J. Barry and R. N. Goldman, *A recursive evaluation algorithm for a class of
//! Catmull-Rom splines*, SIGGRAPH 1988; C. Yuksel et al., *Parameterization and applications of
//! Catmull-Rom curves*, 2011). An open spline extrapolates its missing end neighbours as
//! `2·p₀ − p₁` and `2·pₙ − pₙ₋₁`; a closed one wraps around.

use glam::DVec3;

use crate::math::curve::cubic::Cubic;
use crate::math::curve::path::Path;

/// The Catmull–Rom spline through `points` (at least two).
///
/// `alpha` is 0 for uniform (then `tension` scales the tangents; three.js uses 0.5), 0.5 for
/// centripetal, 1 for chordal; values in between use the same non-uniform formula. The result has
/// one segment per consecutive pair, plus one from the last point back to the first when
/// `closed`.
///
/// # Panics
///
/// If fewer than two points are given (callers check).
pub fn catmull_rom(points: &[DVec3], closed: bool, alpha: f64, tension: f64) -> Path {
    let l = points.len();
    assert!(l >= 2, "a spline needs at least two points");
    let segments = if closed { l } else { l - 1 };
    let at = |i: isize| -> DVec3 {
        if closed {
            points[i.rem_euclid(l as isize) as usize]
        } else if i < 0 {
            2.0 * points[0] - points[1]
        } else if i as usize >= l {
            2.0 * points[l - 1] - points[l - 2]
        } else {
            points[i as usize]
        }
    };
    let mut out = Vec::with_capacity(segments);
    for k in 0..segments as isize {
        let (p0, p1, p2, p3) = (at(k - 1), at(k), at(k + 1), at(k + 2));
        let (m1, m2) = if alpha == 0.0 {
            (tension * (p2 - p0), tension * (p3 - p1))
        } else {
            let pow = 0.5 * alpha;
            let mut dt0 = p0.distance_squared(p1).powf(pow);
            let mut dt1 = p1.distance_squared(p2).powf(pow);
            let mut dt2 = p2.distance_squared(p3).powf(pow);
            if dt1 < 1e-4 {
                dt1 = 1.0;
            }
            if dt0 < 1e-4 {
                dt0 = dt1;
            }
            if dt2 < 1e-4 {
                dt2 = dt1;
            }
            let t1 = (p1 - p0) / dt0 - (p2 - p0) / (dt0 + dt1) + (p2 - p1) / dt1;
            let t2 = (p2 - p1) / dt1 - (p3 - p1) / (dt1 + dt2) + (p3 - p2) / dt2;
            (t1 * dt1, t2 * dt1)
        };
        out.push(Cubic::hermite(p1, m1, p2, m2));
    }
    Path::new(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn passes_through_its_points() {
        let pts = [
            DVec3::ZERO,
            DVec3::new(1.0, 2.0, 0.0),
            DVec3::new(3.0, 2.0, 1.0),
            DVec3::new(4.0, 0.0, 0.0),
        ];
        for closed in [false, true] {
            for alpha in [0.0, 0.5, 1.0] {
                let p = catmull_rom(&pts, closed, alpha, 0.5);
                for (i, &q) in pts.iter().enumerate() {
                    assert!(
                        (p.eval(i as f64) - q).length() < 1e-12,
                        "{alpha} {closed} point {i}"
                    );
                }
                if closed {
                    assert!((p.eval(p.end()) - pts[0]).length() < 1e-12);
                    // Smooth across the seam: the same direction (non-uniform splines rescale
                    // the tangent to each segment, so only uniform ones are C1 there).
                    let a = p.segments()[p.segment_count() - 1].deriv(1.0);
                    let b = p.segments()[0].deriv(0.0);
                    assert!((a.normalize() - b.normalize()).length() < 1e-9, "{a} {b}");
                    if alpha == 0.0 {
                        assert!((a - b).length() < 1e-9, "{a} {b}");
                    }
                }
            }
        }
    }

    #[test]
    fn uniform_tangents_are_half_the_neighbour_chord() {
        let pts = [DVec3::ZERO, DVec3::X, DVec3::new(2.0, 1.0, 0.0)];
        let p = catmull_rom(&pts, false, 0.0, 0.5);
        assert!((p.segments()[1].deriv(0.0) - DVec3::new(1.0, 0.5, 0.0)).length() < 1e-15);
        // The open start extrapolates p₋₁ = 2·p₀ − p₁, so the first tangent is p₁ − p₀.
        assert!((p.segments()[0].deriv(0.0) - DVec3::X).length() < 1e-15);
    }
}
