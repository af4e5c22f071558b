//! Spline paths authored as data: polylines, Catmull–Rom, Bézier and B-spline curves, turned into
//! [`Path`]s. Pure math; reading them from a glTF file is `follow`'s business.

mod bspline;
mod catmull_rom;

use glam::DVec3;

use crate::math::curve::cubic::Cubic;
use crate::math::curve::path::Path;

pub use bspline::bspline;
pub use catmull_rom::catmull_rom;

/// A kind of spline and its parameters.
#[derive(Clone, Debug, PartialEq)]
pub enum SplineKind {
    /// Straight segments between the points.
    Linear,
    /// Catmull–Rom through the points, as three.js `CatmullRomCurve3` (see [`catmull_rom`]).
    CatmullRom {
        /// 0 uniform, 0.5 centripetal, 1 chordal.
        alpha: f64,
        /// Tangent scale for uniform splines.
        tension: f64,
    },
    /// Cubic Béziers between anchors, with one `[in, out]` handle pair (absolute positions) per
    /// anchor, as Blender's `handle_left` / `handle_right`.
    Bezier {
        /// `(in, out)` handle of each anchor.
        handles: Vec<(DVec3, DVec3)>,
    },
    /// Uniform cubic B-spline (see [`bspline`]).
    BSpline,
}

impl SplineKind {
    /// The name used in `extras.path.type` and in reports.
    pub fn name(&self) -> &'static str {
        match self {
            SplineKind::Linear => "linear",
            SplineKind::CatmullRom { .. } => "catmull-rom",
            SplineKind::Bezier { .. } => "bezier",
            SplineKind::BSpline => "bspline",
        }
    }
}

/// Why points and a kind do not make a spline.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum SplineError {
    /// Fewer than two points.
    #[error("a path needs at least two points, found {0}")]
    TooFewPoints(usize),
    /// A point or handle is NaN or infinite.
    #[error("point {0} is not finite")]
    NonFinite(usize),
    /// Bézier handles do not pair up with the anchors.
    #[error(
        "a bezier path needs one [in, out] handle pair per anchor: {anchors} anchors, {handles} pairs"
    )]
    Handles {
        /// Number of anchors.
        anchors: usize,
        /// Number of handle pairs.
        handles: usize,
    },
    /// A Catmull–Rom alpha outside `[0, 1]`.
    #[error("catmull-rom alpha must be in [0, 1], found {}", crate::text::short_number(*.0))]
    Alpha(f64),
}

/// The path of a spline of `kind` through (or controlled by) `points`; `closed` joins the end
/// back to the start.
///
/// # Errors
///
/// [`SplineError`] for fewer than two points, non-finite numbers, mismatched Bézier handles or
/// an alpha outside `[0, 1]`.
pub fn spline_path(kind: &SplineKind, points: &[DVec3], closed: bool) -> Result<Path, SplineError> {
    if points.len() < 2 {
        return Err(SplineError::TooFewPoints(points.len()));
    }
    if let Some(i) = points.iter().position(|p| !p.is_finite()) {
        return Err(SplineError::NonFinite(i));
    }
    Ok(match kind {
        SplineKind::Linear => {
            let mut pts = points.to_vec();
            if closed {
                pts.push(points[0]);
            }
            Path::polyline(&pts)
        }
        SplineKind::CatmullRom { alpha, tension } => {
            if !(0.0..=1.0).contains(alpha) {
                return Err(SplineError::Alpha(*alpha));
            }
            catmull_rom(points, closed, *alpha, *tension)
        }
        SplineKind::BSpline => bspline(points, closed),
        SplineKind::Bezier { handles } => {
            if handles.len() != points.len() {
                return Err(SplineError::Handles {
                    anchors: points.len(),
                    handles: handles.len(),
                });
            }
            if let Some(i) = handles
                .iter()
                .position(|(a, b)| !a.is_finite() || !b.is_finite())
            {
                return Err(SplineError::NonFinite(i));
            }
            let n = points.len();
            let segments = if closed { n } else { n - 1 };
            Path::new(
                (0..segments)
                    .map(|i| {
                        let j = (i + 1) % n;
                        Cubic::bezier(points[i], handles[i].1, handles[j].0, points[j])
                    })
                    .collect(),
            )
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn kinds_build_paths_through_their_ends() {
        let pts = [
            DVec3::ZERO,
            DVec3::new(1.0, 1.0, 0.0),
            DVec3::new(2.0, 0.0, 1.0),
        ];
        let handles = vec![
            (DVec3::new(-0.5, 0.0, 0.0), DVec3::new(0.5, 0.0, 0.0)),
            (DVec3::new(0.5, 1.0, 0.0), DVec3::new(1.5, 1.0, 0.0)),
            (DVec3::new(1.5, 0.0, 1.0), DVec3::new(2.5, 0.0, 1.0)),
        ];
        for kind in [
            SplineKind::Linear,
            SplineKind::CatmullRom {
                alpha: 0.5,
                tension: 0.5,
            },
            SplineKind::Bezier {
                handles: handles.clone(),
            },
            SplineKind::BSpline,
        ] {
            let p = spline_path(&kind, &pts, false).unwrap();
            assert!((p.eval(0.0) - pts[0]).length() < 1e-12, "{kind:?}");
            assert!((p.eval(p.end()) - pts[2]).length() < 1e-12, "{kind:?}");
            let c = spline_path(&kind, &pts, true).unwrap();
            assert!(
                (c.eval(c.end()) - c.eval(0.0)).length() < 1e-12,
                "{kind:?} closes"
            );
        }
        let b = spline_path(&SplineKind::Bezier { handles }, &pts, false).unwrap();
        // The Bézier leaves its first anchor towards the first out-handle.
        assert!((b.segments()[0].deriv(0.0).normalize() - DVec3::X).length() < 1e-12);
        assert_eq!(
            spline_path(&SplineKind::Linear, &pts[..1], false),
            Err(SplineError::TooFewPoints(1))
        );
        assert!(matches!(
            spline_path(&SplineKind::Bezier { handles: vec![] }, &pts, false),
            Err(SplineError::Handles { .. })
        ));
        assert_eq!(
            spline_path(
                &SplineKind::CatmullRom {
                    alpha: 2.0,
                    tension: 0.5
                },
                &pts,
                false
            ),
            Err(SplineError::Alpha(2.0))
        );
    }
}
