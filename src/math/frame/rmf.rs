//! Rotation-minimizing frames: the up axis turns about the tangent as little as possible, by
//! the double reflection method of Wang, Jüttler, Zheng and Liu (2008, "Computation of
//! rotation minimizing frames", ACM TOG 27(1)), fourth-order accurate in the sample spacing.

use glam::{DQuat, DVec3};

use super::Frame;

/// Rotation-minimizing frames at `points` with unit `tangents` (one per point), starting from
/// the unit `up` (made perpendicular to the first tangent).
///
/// With `closed`, the path is a loop (its last point is its first): the twist left between the
/// carried frame at the end and the first frame is spread over the loop in proportion to the
/// chord length travelled, so the frames close at the seam. Repeated points keep the frame.
///
/// The frames are exact for planar paths (the up axis keeps its angle to the plane) and
/// accurate to `O(h⁴)` in the sample spacing `h` otherwise.
pub fn frames(points: &[DVec3], tangents: &[DVec3], up: DVec3, closed: bool) -> Vec<Frame> {
    let n = points.len().min(tangents.len());
    if n == 0 {
        return Vec::new();
    }
    let mut r = perpendicular(up, tangents[0]);
    let mut normals = Vec::with_capacity(n);
    normals.push(r);
    for i in 0..n - 1 {
        r = reflect_twice(points[i], points[i + 1], tangents[i], tangents[i + 1], r);
        normals.push(r);
    }
    if closed && n > 2 {
        close(points, tangents, &mut normals);
    }
    tangents[..n]
        .iter()
        .zip(normals)
        .map(|(&forward, up)| Frame { forward, up })
        .collect()
}

/// One step of the double reflection: the frame normal `r` at `x0` (tangent `t0`) carried to
/// `x1` (tangent `t1`).
fn reflect_twice(x0: DVec3, x1: DVec3, t0: DVec3, t1: DVec3, r: DVec3) -> DVec3 {
    let v1 = x1 - x0;
    let c1 = v1.dot(v1);
    if c1 == 0.0 {
        // No chord (a corner passed in place): one reflection would mirror the frame, so the
        // normal turns with the tangent by the smallest rotation instead.
        return perpendicular(DQuat::from_rotation_arc(t0, t1) * r, t1);
    }
    let (r_l, t_l) = {
        (
            r - (2.0 / c1) * v1.dot(r) * v1,
            t0 - (2.0 / c1) * v1.dot(t0) * v1,
        )
    };
    let v2 = t1 - t_l;
    let c2 = v2.dot(v2);
    let r1 = if c2 > 0.0 {
        r_l - (2.0 / c2) * v2.dot(r_l) * v2
    } else {
        r_l
    };
    perpendicular(r1, t1)
}

/// Spreads the twist between the carried last normal and the first over the loop.
fn close(points: &[DVec3], tangents: &[DVec3], normals: &mut [DVec3]) {
    let n = normals.len();
    let end = perpendicular(normals[0], tangents[n - 1]);
    let twist = signed_angle(normals[n - 1], end, tangents[n - 1]);
    let mut travelled = Vec::with_capacity(n);
    let mut s = 0.0;
    travelled.push(0.0);
    for w in points[..n].windows(2) {
        s += (w[1] - w[0]).length();
        travelled.push(s);
    }
    if s <= 0.0 {
        return;
    }
    for i in 1..n {
        let turn = DQuat::from_axis_angle(tangents[i], twist * travelled[i] / s);
        normals[i] = perpendicular(turn * normals[i], tangents[i]);
    }
}

/// The angle about the unit `axis` that turns `from` onto `to` (both perpendicular to it), in
/// `(−π, π]`.
fn signed_angle(from: DVec3, to: DVec3, axis: DVec3) -> f64 {
    from.cross(to).dot(axis).atan2(from.dot(to))
}

/// `v` made perpendicular to the unit `t` and normalized (any perpendicular when parallel).
fn perpendicular(v: DVec3, t: DVec3) -> DVec3 {
    (v - v.dot(t) * t)
        .try_normalize()
        .unwrap_or_else(|| t.any_orthonormal_vector())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::frame::tangents;
    use std::f64::consts::TAU;

    fn helix(n: usize, turns: f64) -> (Vec<DVec3>, Vec<DVec3>) {
        // Exact points and tangents of (cos a, 0.4 a, sin a).
        let len = (1.0f64 + 0.16).sqrt();
        (0..=n)
            .map(|i| {
                let a = i as f64 / n as f64 * TAU * turns;
                (
                    DVec3::new(a.cos(), 0.4 * a, a.sin()),
                    DVec3::new(-a.sin(), 0.4, a.cos()) / len,
                )
            })
            .unzip()
    }

    /// The rotation-minimizing normal by small projection steps (the defining ODE
    /// `dr/ds = −(r·dt/ds) t`, first order), as an independent reference.
    fn projected(tangents: &[DVec3], up: DVec3) -> Vec<DVec3> {
        let mut r = perpendicular(up, tangents[0]);
        let mut out = vec![r];
        for t in &tangents[1..] {
            r = perpendicular(r, *t);
            out.push(r);
        }
        out
    }

    #[test]
    fn on_a_helix_double_reflection_agrees_with_dense_projection() {
        let (p, t) = helix(400, 1.0);
        let coarse = frames(&p, &t, DVec3::Y, false);
        let (_, dense_t) = helix(400 * 1000, 1.0);
        let dense = projected(&dense_t, DVec3::Y);
        for (i, f) in coarse.iter().enumerate() {
            let reference = dense[i * 1000];
            assert!(
                f.up.angle_between(reference) < 1e-3,
                "{i}: {} vs {reference}",
                f.up
            );
            assert!(f.up.dot(f.forward).abs() < 1e-12);
        }
    }

    #[test]
    fn a_planar_curve_keeps_the_plane_normal() {
        let points: Vec<DVec3> = (0..=100)
            .map(|i| {
                let a = i as f64 / 100.0 * 3.0;
                DVec3::new(a.cos() * (1.0 + a), 0.0, a.sin() * (1.0 + a))
            })
            .collect();
        let t = tangents(&points).unwrap();
        for f in frames(&points, &t, DVec3::Y, false) {
            assert!((f.up - DVec3::Y).length() < 1e-12, "{}", f.up);
        }
    }

    #[test]
    fn a_vertical_loop_has_no_flip_and_turns_with_the_path() {
        let points: Vec<DVec3> = (0..=720)
            .map(|i| {
                let a = i as f64 / 720.0 * TAU;
                DVec3::new(a.sin(), 1.0 - a.cos(), 0.3 * a)
            })
            .collect();
        let t = tangents(&points).unwrap();
        let f = frames(&points, &t, DVec3::Y, false);
        for (w, tw) in f.windows(2).zip(t.windows(2)) {
            // The up axis turns no more than the tangent does (plus rounding).
            let up_turn = w[0].up.angle_between(w[1].up);
            let tangent_turn = tw[0].angle_between(tw[1]);
            assert!(up_turn <= tangent_turn + 1e-9, "{up_turn} > {tangent_turn}");
        }
    }

    #[test]
    fn a_closed_tilted_ring_closes_at_the_seam() {
        let tilt = DQuat::from_axis_angle(DVec3::new(1.0, 0.0, 1.0).normalize(), 0.7);
        // A (2, 3) torus knot, tilted: the carried frame comes back twisted.
        let points: Vec<DVec3> = (0..=600)
            .map(|i| {
                let a = i as f64 / 600.0 * TAU;
                let r = 2.0 + (3.0 * a).cos();
                tilt * DVec3::new(r * (2.0 * a).cos(), (3.0 * a).sin(), r * (2.0 * a).sin())
            })
            .collect();
        let mut t = tangents(&points).unwrap();
        // The seam's tangent is the same on both sides.
        let seam = (points[1] - points[599]).normalize();
        t[0] = seam;
        t[600] = seam;
        let open = frames(&points, &t, tilt * DVec3::Y, false);
        let twist = open[600].up.angle_between(open[0].up);
        assert!(twist > 0.05, "the test ring must twist: {twist}");
        let closed = frames(&points, &t, tilt * DVec3::Y, true);
        assert!(
            closed[600].up.angle_between(closed[0].up) < 1e-9,
            "{} vs {}",
            closed[600].up,
            closed[0].up
        );
        // The twist is spread evenly: the correction grows with the distance travelled.
        let mid = open[300].up.angle_between(closed[300].up);
        assert!((mid - twist / 2.0).abs() < 0.02 * twist, "{mid} vs {twist}");
    }
}
