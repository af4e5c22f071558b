//! What the pictures show, as numbers: speed and normalized distance against time, and the path
//! seen from above (its best-fitting plane). Pure math.

use glam::{DVec2, DVec3};

use crate::math::arclen::{ArclenTable, Method};
use crate::math::reparam::{hold_keys, moving_stretches};
use crate::math::speed::SpeedCurve;
use crate::math::track::Track;

/// The colour of the source's curves and dots (pictures and the comparison page), RGB.
pub const BEFORE_COLOR: [u8; 3] = [230, 120, 20];
/// The colour of the baked curves and dots (pictures and the comparison page), RGB.
pub const AFTER_COLOR: [u8; 3] = [25, 90, 220];

/// Samples per curve.
const SAMPLES: usize = 600;
/// Dots at equal time steps on the path view.
pub(crate) const DOTS: usize = 31;

/// One track's curves.
#[derive(Clone, Debug, Default)]
pub(crate) struct TrackSeries {
    /// `(t, speed)`.
    pub speed: Vec<(f64, f64)>,
    /// `(t, s / L)` along the track's own path.
    pub distance: Vec<(f64, f64)>,
    /// Positions along the whole motion (dense).
    pub path: Vec<DVec3>,
    /// Positions at [`DOTS`] equal steps of time.
    pub dots: Vec<DVec3>,
}

/// The curves of `track`.
pub(crate) fn track_series(track: &Track) -> TrackSeries {
    let (t0, t1) = (f64::from(track.start()), f64::from(track.end()));
    let path = track.path();
    let table = ArclenTable::new(&path, Method::Gauss, 1e-6);
    let length = table.length().max(f64::MIN_POSITIVE);
    let at = |i: usize, n: usize| t0 + (t1 - t0) * i as f64 / (n - 1).max(1) as f64;
    let mut s = TrackSeries::default();
    for i in 0..SAMPLES {
        let t = at(i, SAMPLES);
        let tf = t as f32;
        s.speed.push((t, f64::from(track.velocity(tf).length())));
        s.distance.push((t, table.arclen(track.param(tf)) / length));
        s.path.push(track.sample(tf).as_dvec3());
    }
    // The speed just before each key too, so LINEAR steps show as steps.
    for w in track.times().windows(2) {
        let t = f64::from(w[1]) - 1e-6 * (t1 - t0);
        if t > f64::from(w[0]) {
            let v = track.velocity(t as f32).length();
            s.speed.push((t, f64::from(v)));
        }
    }
    s.speed.sort_by(|a, b| a.0.total_cmp(&b.0));
    s.dots = (0..DOTS)
        .map(|i| track.sample(at(i, DOTS) as f32).as_dvec3())
        .collect();
    s
}

/// `(τ-mapped t, S(τ))` over `[t0, t1]`.
pub(crate) fn target(speed: &SpeedCurve, t0: f64, t1: f64) -> Vec<(f64, f64)> {
    (0..SAMPLES)
        .map(|i| {
            let tau = i as f64 / (SAMPLES - 1) as f64;
            (t0 + (t1 - t0) * tau, speed.eval(tau))
        })
        .collect()
}

/// The holds of `track` (stretches where it stands still for a positive time), as `(start,
/// end)` times.
pub(crate) fn holds(track: &Track) -> Vec<(f64, f64)> {
    if track.is_still() {
        return Vec::new();
    }
    let times: Vec<f64> = track.times().iter().map(|&t| f64::from(t)).collect();
    hold_keys(&track.path(), &times)
        .into_iter()
        .map(|(a, b)| (times[a], times[b]))
        .collect()
}

/// The target `(t, s / L)` of the baked `track` under `speed`: `S(τ)` over its whole time when
/// it has no hold, else over each moving stretch between its holds (as `--holds pin` and
/// `keep` bake), from the fraction of the length reached at the stretch's start to the one at
/// its end, flat across every hold.
#[cfg_attr(
    not(feature = "plot"),
    expect(dead_code, reason = "only the pictures draw the target curve")
)]
pub(crate) fn target_of(speed: &SpeedCurve, track: &Track) -> Vec<(f64, f64)> {
    let (t0, t1) = (f64::from(track.start()), f64::from(track.end()));
    let held = holds(track);
    let (Some(first), Some(last)) = (held.first(), held.last()) else {
        return target(speed, t0, t1);
    };
    let times = track.times();
    let table = ArclenTable::new(&track.path(), Method::Gauss, 1e-6);
    let length = table.length().max(f64::MIN_POSITIVE);
    let stretches = moving_stretches(track);
    let per = (SAMPLES / stretches.len().max(1)).max(16);
    let mut out = Vec::with_capacity(per * stretches.len() + 2);
    if first.0 == t0 {
        out.push((t0, 0.0));
    }
    for (ka, kb) in stretches {
        let (ta, tb) = (f64::from(times[ka]), f64::from(times[kb]));
        let (fa, fb) = (
            table.arclen_at_key(ka) / length,
            table.arclen_at_key(kb) / length,
        );
        for i in 0..per {
            let tau = i as f64 / (per - 1) as f64;
            out.push((ta + (tb - ta) * tau, fa + (fb - fa) * speed.eval(tau)));
        }
    }
    if last.1 == t1 {
        out.push((t1, 1.0));
    }
    out
}

/// The plane that best fits `points` (least squares): its centre and two axes, the directions
/// of largest and second-largest spread (Jacobi eigenvectors of the covariance).
#[cfg_attr(
    not(feature = "plot"),
    expect(dead_code, reason = "only the pictures draw the path from above")
)]
pub(crate) fn best_plane(points: &[DVec3]) -> (DVec3, DVec3, DVec3) {
    let n = points.len().max(1) as f64;
    let c = points.iter().copied().sum::<DVec3>() / n;
    let mut a = [[0.0f64; 3]; 3];
    for p in points {
        let d = (*p - c).to_array();
        for i in 0..3 {
            for j in 0..3 {
                a[i][j] += d[i] * d[j] / n;
            }
        }
    }
    let mut v = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    for _ in 0..50 {
        let (mut p, mut q, mut off) = (0, 1, 0.0);
        for (i, j) in [(0, 1), (0, 2), (1, 2)] {
            if a[i][j].abs() > off {
                (p, q, off) = (i, j, a[i][j].abs());
            }
        }
        if off < 1e-300 {
            break;
        }
        let theta = 0.5 * (2.0 * a[p][q]).atan2(a[q][q] - a[p][p]);
        let (s, co) = theta.sin_cos();
        for row in &mut a {
            let (akp, akq) = (row[p], row[q]);
            row[p] = co * akp - s * akq;
            row[q] = s * akp + co * akq;
        }
        let (row_p, row_q) = (a[p], a[q]);
        for k in 0..3 {
            a[p][k] = co * row_p[k] - s * row_q[k];
            a[q][k] = s * row_p[k] + co * row_q[k];
        }
        for row in &mut v {
            let (vp, vq) = (row[p], row[q]);
            row[p] = co * vp - s * vq;
            row[q] = s * vp + co * vq;
        }
    }
    let mut order = [0, 1, 2];
    order.sort_by(|&i, &j| a[j][j].total_cmp(&a[i][i]));
    let axis = |k: usize| DVec3::new(v[0][k], v[1][k], v[2][k]).normalize_or(DVec3::X);
    let (e1, mut e2) = (axis(order[0]), axis(order[1]));
    if e1.cross(e2).length_squared() < 1e-12 {
        e2 = e1.any_orthonormal_vector();
    }
    (c, e1, e2)
}

/// `p` in the plane's coordinates.
#[cfg_attr(
    not(feature = "plot"),
    expect(dead_code, reason = "only the pictures draw the path from above")
)]
pub(crate) fn project(p: DVec3, plane: (DVec3, DVec3, DVec3)) -> DVec2 {
    let d = p - plane.0;
    DVec2::new(d.dot(plane.1), d.dot(plane.2))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_target_of_a_track_with_a_hold_is_flat_across_it_and_eased_on_each_side() {
        use glam::Vec3;
        // 2 units in 0–1 s, a hold 1–2 s, 2 units in 2–3 s.
        let track = Track::linear(
            vec![0.0, 1.0, 2.0, 3.0],
            vec![Vec3::ZERO, Vec3::X * 2.0, Vec3::X * 2.0, Vec3::X * 4.0],
        )
        .unwrap();
        assert_eq!(super::holds(&track), vec![(1.0, 2.0)]);
        let eased = target_of(&SpeedCurve::EaseInOut, &track);
        let at = |t: f64| {
            eased
                .iter()
                .min_by(|a, b| (a.0 - t).abs().total_cmp(&(b.0 - t).abs()))
                .unwrap()
                .1
        };
        assert!((at(0.0) - 0.0).abs() < 1e-9);
        assert!((at(0.5) - 0.25).abs() < 0.02, "{}", at(0.5));
        assert!((at(1.0) - 0.5).abs() < 1e-9);
        assert!((at(1.5) - 0.5).abs() < 1e-9, "{}", at(1.5));
        assert!((at(2.5) - 0.75).abs() < 0.02, "{}", at(2.5));
        assert!((at(3.0) - 1.0).abs() < 1e-9);
        // No hold: S(τ) over the whole time.
        let plain = Track::linear(vec![0.0, 2.0], vec![Vec3::ZERO, Vec3::X]).unwrap();
        assert!(super::holds(&plain).is_empty());
        assert_eq!(
            target_of(&SpeedCurve::Constant, &plain),
            target(&SpeedCurve::Constant, 0.0, 2.0)
        );
    }
    use glam::Vec3;

    #[test]
    fn best_plane_of_a_tilted_circle() {
        let n = DVec3::new(1.0, 2.0, 2.0).normalize();
        let (u, w) = (
            n.any_orthonormal_vector(),
            n.cross(n.any_orthonormal_vector()),
        );
        let pts: Vec<DVec3> = (0..40)
            .map(|i| {
                let a = i as f64 * 0.157;
                DVec3::new(1.0, 1.0, 1.0) + 3.0 * (a.cos() * u + a.sin() * w)
            })
            .collect();
        let (c, e1, e2) = best_plane(&pts);
        assert!(
            e1.dot(n).abs() < 1e-9 && e2.dot(n).abs() < 1e-9,
            "axes lie in the plane"
        );
        assert!((c - DVec3::ONE).length() < 0.5);
    }

    #[test]
    fn series_of_an_uneven_track() {
        let t = Track::linear(
            vec![0.0, 1.0, 2.0],
            vec![Vec3::ZERO, Vec3::X, Vec3::X * 4.0],
        )
        .unwrap();
        let s = track_series(&t);
        let early = s.speed.iter().find(|p| p.0 > 0.2).unwrap().1;
        let late = s.speed.iter().find(|p| p.0 > 1.5).unwrap().1;
        assert!((early - 1.0).abs() < 1e-6 && (late - 3.0).abs() < 1e-6);
        assert!((s.distance.last().unwrap().1 - 1.0).abs() < 1e-9);
        assert_eq!(s.dots.len(), DOTS);
    }

    #[test]
    fn the_readme_says_how_many_dots_a_path_gets() {
        let readme = include_str!("../../README.md");
        let said = format!("{DOTS} dots");
        let every = format!("one every 1/{} of the duration", DOTS - 1);
        assert!(readme.contains(&said), "the README does not say {said:?}");
        assert!(readme.contains(&every), "the README does not say {every:?}");
        assert!(
            !readme.contains("40 equal time steps"),
            "the README still says 40 dots"
        );
    }
}
