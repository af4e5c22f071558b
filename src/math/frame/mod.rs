//! Frames along a path: which way a mover faces (its forward axis along the tangent) and which
//! way is up for it, as rotations a glTF rotation channel can carry.
//!
//! Everything here is in one space (the world), in `f64`: [`up::frames`](crate::up_frames) keeps the mover's up
//! axis in the vertical plane through the tangent (no roll), [`rmf::frames`](crate::rmf_frames) turns it as little
//! as possible (rotation-minimizing frames), [`bank::roll`](crate::bank_roll) adds a roll into turns. The
//! [`Frame`]s become rotations with [`rotations`], normalized and sign-continuous.

pub(crate) mod along;
pub(crate) mod bank;
pub(crate) mod rmf;
pub(crate) mod up;

use glam::{DMat3, DQuat, DVec3};

/// One of a node's own axes, as `--forward` and `--up-axis` name them (`+Z`, `-Y`, …).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Axis {
    /// `+X`.
    PosX,
    /// `-X`.
    NegX,
    /// `+Y`.
    PosY,
    /// `-Y`.
    NegY,
    /// `+Z`, glTF's front.
    PosZ,
    /// `-Z`, where glTF cameras look.
    NegZ,
}

impl Axis {
    /// The unit vector of the axis.
    pub fn vector(self) -> DVec3 {
        match self {
            Axis::PosX => DVec3::X,
            Axis::NegX => DVec3::NEG_X,
            Axis::PosY => DVec3::Y,
            Axis::NegY => DVec3::NEG_Y,
            Axis::PosZ => DVec3::Z,
            Axis::NegZ => DVec3::NEG_Z,
        }
    }

    /// Parses `+X`, `-x`, `X` (meaning `+X`) and the like.
    pub fn parse(text: &str) -> Option<Axis> {
        let t = text.trim();
        let (sign, letter) = match t.as_bytes() {
            [b'+', l] => (1, *l),
            [b'-', l] => (-1, *l),
            [l] => (1, *l),
            _ => return None,
        };
        Some(match (sign, letter.to_ascii_uppercase()) {
            (1, b'X') => Axis::PosX,
            (-1, b'X') => Axis::NegX,
            (1, b'Y') => Axis::PosY,
            (-1, b'Y') => Axis::NegY,
            (1, b'Z') => Axis::PosZ,
            (-1, b'Z') => Axis::NegZ,
            _ => return None,
        })
    }

    /// Whether `self` and `other` are the same line (equal or opposite), which cannot be a
    /// forward and an up axis together.
    pub fn parallel(self, other: Axis) -> bool {
        self.vector().cross(other.vector()) == DVec3::ZERO
    }
}

/// A mover's orientation at one instant: where it faces and which way is its up, both unit
/// length and perpendicular.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Frame {
    /// The unit tangent of the motion.
    pub forward: DVec3,
    /// The unit normal that the mover's up axis points along, perpendicular to `forward`.
    pub up: DVec3,
}

impl Frame {
    /// The rotation that takes the node's own `forward` axis to [`Frame::forward`] and its
    /// `up` axis to [`Frame::up`]. The two axes must not be parallel.
    pub fn rotation(&self, forward: Axis, up: Axis) -> DQuat {
        let (f, u) = (forward.vector(), up.vector());
        let local = DMat3::from_cols(f, u, f.cross(u));
        let world = DMat3::from_cols(self.forward, self.up, self.forward.cross(self.up));
        // `local` is a signed permutation, so its inverse is its transpose.
        DQuat::from_mat3(&(world * local.transpose())).normalize()
    }

    /// The frame rolled by `angle` radians about its forward axis (right-handed: a positive
    /// angle turns the up vector towards `forward × up`).
    pub fn rolled(&self, angle: f64) -> Frame {
        Frame {
            forward: self.forward,
            up: DQuat::from_axis_angle(self.forward, angle) * self.up,
        }
    }
}

/// The rotations of `frames` for a node whose own axes are `forward` and `up`, normalized and
/// sign-continuous: consecutive quaternions have a non-negative dot product, so a viewer's
/// LINEAR slerp between them takes the short way.
pub fn rotations(frames: &[Frame], forward: Axis, up: Axis) -> Vec<DQuat> {
    let mut out: Vec<DQuat> = Vec::with_capacity(frames.len());
    for f in frames {
        let mut q = f.rotation(forward, up);
        if out.last().is_some_and(|p| p.dot(q) < 0.0) {
            q = -q;
        }
        out.push(q);
    }
    out
}

/// The unit tangents of a polyline `points` at each point: the direction to the next point at
/// the start, from the previous at the end, and the normalized sum of both unit directions in
/// between. Repeated points take their neighbours' tangents. `None` when all points coincide.
pub fn tangents(points: &[DVec3]) -> Option<Vec<DVec3>> {
    let n = points.len();
    let dirs: Vec<Option<DVec3>> = points
        .windows(2)
        .map(|w| (w[1] - w[0]).try_normalize())
        .collect();
    if dirs.iter().all(Option::is_none) {
        return None;
    }
    // Fill repeated points' directions from their neighbours, forwards then backwards.
    let mut filled = dirs.clone();
    let mut last = None;
    for d in filled.iter_mut() {
        if d.is_none() {
            *d = last;
        }
        last = d.or(last);
    }
    let mut next = None;
    for d in filled.iter_mut().rev() {
        if d.is_none() {
            *d = next;
        }
        next = d.or(next);
    }
    let dir = |i: usize| filled[i].unwrap_or(DVec3::ZERO);
    Some(
        (0..n)
            .map(|i| {
                if i == 0 {
                    dir(0)
                } else if i == n - 1 {
                    dir(n - 2)
                } else {
                    (dir(i - 1) + dir(i)).try_normalize().unwrap_or(dir(i))
                }
            })
            .collect(),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn axes_parse_and_map() {
        assert_eq!(Axis::parse("+Z"), Some(Axis::PosZ));
        assert_eq!(Axis::parse("-z"), Some(Axis::NegZ));
        assert_eq!(Axis::parse("X"), Some(Axis::PosX));
        assert_eq!(Axis::parse("+W"), None);
        assert_eq!(Axis::parse("++X"), None);
        assert!(Axis::PosY.parallel(Axis::NegY));
        assert!(!Axis::PosY.parallel(Axis::PosZ));
    }

    #[test]
    fn a_frame_rotates_the_nodes_axes_onto_it() {
        let frame = Frame {
            forward: DVec3::new(1.0, 0.0, 1.0).normalize(),
            up: DVec3::Y,
        };
        for (f, u) in [
            (Axis::PosZ, Axis::PosY),
            (Axis::NegZ, Axis::PosY),
            (Axis::PosX, Axis::NegY),
            (Axis::PosY, Axis::PosZ),
        ] {
            let q = frame.rotation(f, u);
            assert!((q.length() - 1.0).abs() < 1e-12);
            assert!((q * f.vector() - frame.forward).length() < 1e-12, "{f:?}");
            assert!((q * u.vector() - frame.up).length() < 1e-12, "{u:?}");
        }
    }

    #[test]
    fn a_positive_roll_turns_up_towards_the_right() {
        let frame = Frame {
            forward: DVec3::Z,
            up: DVec3::Y,
        };
        let rolled = frame.rolled(std::f64::consts::FRAC_PI_2);
        // Facing +Z with up +Y, the right is -X (forward × up).
        assert!((rolled.up - DVec3::NEG_X).length() < 1e-12, "{}", rolled.up);
        assert_eq!(rolled.forward, DVec3::Z);
    }

    #[test]
    fn rotations_are_sign_continuous() {
        // A full turn about Y: the quaternion would change sign half way.
        let frames: Vec<Frame> = (0..=64)
            .map(|i| {
                let a = i as f64 / 64.0 * std::f64::consts::TAU;
                Frame {
                    forward: DVec3::new(a.sin(), 0.0, a.cos()),
                    up: DVec3::Y,
                }
            })
            .collect();
        let q = rotations(&frames, Axis::PosZ, Axis::PosY);
        for w in q.windows(2) {
            assert!(w[0].dot(w[1]) >= 0.0);
        }
        // The last one is the first one turned by 2π: the negated quaternion.
        assert!((q[64] + q[0]).length() < 1e-9);
    }

    #[test]
    fn tangents_skip_repeated_points() {
        let p = [
            DVec3::ZERO,
            DVec3::ZERO,
            DVec3::X,
            DVec3::new(1.0, 1.0, 0.0),
            DVec3::new(1.0, 1.0, 0.0),
        ];
        let t = tangents(&p).unwrap();
        assert_eq!(t[0], DVec3::X);
        assert_eq!(t[1], DVec3::X);
        assert!((t[2] - DVec3::new(1.0, 1.0, 0.0).normalize()).length() < 1e-12);
        assert_eq!(t[4], DVec3::Y);
        assert!(tangents(&[DVec3::ONE, DVec3::ONE]).is_none());
    }
}
