//! Frames with no roll: the forward axis along the tangent, the up axis in the vertical plane
//! through it (so the mover's right axis stays horizontal), as Blender's Follow Path and
//! Unity's SplineAnimate do with a world up.

use glam::DVec3;

use super::Frame;

/// Within this angle (5°) of the world up the tangent no longer defines a vertical plane well:
/// the up axis is blended towards the previous frame's, carried along the path.
pub const BLEND_ANGLE: f64 = 5.0 * std::f64::consts::PI / 180.0;

/// No-roll frames along unit `tangents` with the world up `world_up` (any length but zero).
///
/// At each tangent `t` the up axis is `±(world_up − (world_up·t) t)`, normalized, the sign
/// chosen to stay within 90° of the previous frame's up (positive towards `world_up` at the
/// start), so a path through the vertical (a loop) turns the mover over instead of flipping it.
/// Where `t` is within [`BLEND_ANGLE`] of `±world_up`, the up axis is blended smoothly with the
/// previous up carried onto the new tangent's plane (the whole weight at exactly vertical), so
/// it is continuous; there the right axis is not exactly horizontal. A path that starts
/// vertical takes the up of its first tangent outside the blend zone (or the projection of the
/// world axis most perpendicular to `world_up` when there is none).
///
/// Returns the frames and how many of them were blended (0: every right axis is horizontal,
/// to rounding). `tangents` must be unit length; an empty slice gives no frames.
pub fn frames(tangents: &[DVec3], world_up: DVec3) -> (Vec<Frame>, usize) {
    let up = world_up.normalize();
    let limit = BLEND_ANGLE.sin();
    let mut out: Vec<Frame> = Vec::with_capacity(tangents.len());
    let mut blended = 0;
    for &t in tangents {
        let plane = up - up.dot(t) * t;
        let sin = plane.length();
        let previous = match out.last() {
            Some(f) => carried(f.up, t),
            None => carried(first_up(tangents, up), t),
        };
        let mut vertical = if sin > 0.0 { plane / sin } else { previous };
        if out.is_empty() {
            if vertical.dot(up) < 0.0 {
                vertical = -vertical;
            }
        } else if vertical.dot(previous) < 0.0 {
            vertical = -vertical;
        }
        let n = if sin >= limit {
            vertical
        } else {
            blended += 1;
            let w = smoothstep(sin / limit);
            (w * vertical + (1.0 - w) * previous)
                .try_normalize()
                .unwrap_or(previous)
        };
        out.push(Frame {
            forward: t,
            up: carried(n, t),
        });
    }
    (out, blended)
}

/// `v` made perpendicular to the unit `t` and normalized; any perpendicular when `v` is
/// parallel to `t`.
fn carried(v: DVec3, t: DVec3) -> DVec3 {
    (v - v.dot(t) * t)
        .try_normalize()
        .unwrap_or_else(|| t.any_orthonormal_vector())
}

/// The up a path starting in the blend zone begins from: that of its first tangent outside
/// it, else the world axis most perpendicular to `up`, projected.
fn first_up(tangents: &[DVec3], up: DVec3) -> DVec3 {
    let limit = BLEND_ANGLE.sin();
    tangents
        .iter()
        .find_map(|&t| {
            let plane = up - up.dot(t) * t;
            (plane.length() >= limit).then(|| plane.normalize())
        })
        .unwrap_or_else(|| {
            [DVec3::X, DVec3::Z, DVec3::Y]
                .into_iter()
                .min_by(|a, b| a.dot(up).abs().total_cmp(&b.dot(up).abs()))
                .unwrap_or(DVec3::X)
        })
}

/// `3x² − 2x³` on `[0, 1]`: a blend weight with zero slope at both ends.
fn smoothstep(x: f64) -> f64 {
    let x = x.clamp(0.0, 1.0);
    x * x * (3.0 - 2.0 * x)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::frame::tangents;
    use std::f64::consts::TAU;

    fn helix(n: usize, rise: f64) -> Vec<DVec3> {
        (0..=n)
            .map(|i| {
                let a = i as f64 / n as f64 * TAU;
                DVec3::new(a.cos(), rise * a, a.sin())
            })
            .collect()
    }

    #[test]
    fn on_a_helix_the_right_axis_stays_horizontal() {
        let t = tangents(&helix(400, 0.3)).unwrap();
        let (frames, blended) = frames(&t, DVec3::Y);
        assert_eq!(blended, 0);
        for f in &frames {
            let right = f.forward.cross(f.up);
            assert!(right.y.abs() < 1e-12, "{right}");
            assert!(f.up.y > 0.0);
            assert!(f.forward.dot(f.up).abs() < 1e-12);
        }
    }

    #[test]
    fn a_vertical_loop_turns_over_without_a_flip() {
        // A loop in the XY plane: the tangent passes straight up and straight down.
        let points: Vec<DVec3> = (0..=720)
            .map(|i| {
                let a = i as f64 / 720.0 * TAU;
                DVec3::new(a.sin(), 1.0 - a.cos(), 0.0)
            })
            .collect();
        let t = tangents(&points).unwrap();
        let (frames, blended) = frames(&t, DVec3::Y);
        assert!(blended > 0);
        for w in frames.windows(2) {
            let turn = w[0].up.angle_between(w[1].up);
            assert!(turn < 0.1, "the up axis jumped by {turn} rad");
        }
        // Upside down at the top of the loop, upright again at the end.
        assert!(frames[360].up.y < -0.99, "{}", frames[360].up);
        assert!(frames[720].up.y > 0.99, "{}", frames[720].up);
    }

    #[test]
    fn a_path_starting_vertical_takes_the_up_of_its_first_slanted_tangent() {
        let t = [DVec3::Y, DVec3::new(0.0, 1.0, 1.0).normalize(), DVec3::Z];
        let (frames, blended) = frames(&t, DVec3::Y);
        assert_eq!(blended, 1);
        // The first slanted tangent's up is (0, 1, -1)/√2; carried onto +Y it is -Z.
        assert!(
            (frames[0].up - DVec3::NEG_Z).length() < 1e-12,
            "{}",
            frames[0].up
        );
        assert!((frames[2].up - DVec3::Y).length() < 1e-12);
    }
}
