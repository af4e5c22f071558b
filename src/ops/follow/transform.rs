//! Moving paths and tracks between spaces: a spline from its node's space to world space, and
//! baked keys from world space to the mover's parent space. Both maps are affine, so they are
//! exact on the cubics' control points and on the keys.

use glam::{DMat4, Vec3};

use crate::math::curve::cubic::Cubic;
use crate::math::curve::path::Path;
use crate::math::track::{Interpolation, Track};

/// `path` mapped by the affine `m` (exact: the cubic's control points map linearly).
pub(super) fn transform_path(path: &Path, m: &DMat4) -> Path {
    Path::new(
        path.segments()
            .iter()
            .map(|c| Cubic {
                c: [
                    m.transform_point3(c.c[0]),
                    m.transform_vector3(c.c[1]),
                    m.transform_vector3(c.c[2]),
                    m.transform_vector3(c.c[3]),
                ],
            })
            .collect(),
    )
}

/// `track` mapped by the affine `m`: values as points, tangents as vectors; `None` when a key
/// leaves the range of `f32`.
pub(super) fn transform_track(t: &Track, m: &DMat4) -> Option<Track> {
    let p = |v: Vec3| m.transform_point3(v.as_dvec3()).as_vec3();
    let d = |v: Vec3| m.transform_vector3(v.as_dvec3()).as_vec3();
    let values = t.values().iter().map(|&v| p(v)).collect();
    let out = if t.interpolation() == Interpolation::CubicSpline {
        Track::cubic(
            t.times().to_vec(),
            values,
            t.in_tangents().iter().map(|&v| d(v)).collect(),
            t.out_tangents().iter().map(|&v| d(v)).collect(),
        )
    } else {
        Track::linear(t.times().to_vec(), values)
    };
    out.ok()
}
