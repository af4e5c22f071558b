//! Banking: a roll into turns, as a vehicle or an aircraft leans, like Maya's motion path bank.

use glam::DVec3;

/// Standard gravity, m/s², the `g` of the bank formula.
pub const GRAVITY: f64 = 9.81;

/// The roll angles, radians, at samples of a motion: `points` at `times` (seconds, increasing),
/// with the mover's `up` at each (the world up or its frame's up).
///
/// At each sample the roll is `−atan(factor · v² · κ / g)`, with `v` the speed and `κ` the
/// curvature signed positive for a turn to the left about `up` (so the mover leans into the
/// turn: a negative roll about its forward axis tilts its up to its left), clamped to
/// `±limit` radians, then smoothed by a centred moving average over `smooth` seconds (0: not
/// smoothed) so a polyline's corners give no steps. Speed and curvature are taken from each
/// sample's neighbours (the circle through three points); the ends repeat their neighbour.
///
/// Returns one angle per sample (all zero for fewer than three samples or a zero factor).
pub fn roll(
    points: &[DVec3],
    times: &[f64],
    up: &[DVec3],
    factor: f64,
    limit: f64,
    smooth: f64,
) -> Vec<f64> {
    let n = points.len().min(times.len()).min(up.len());
    if n < 3 || factor == 0.0 {
        return vec![0.0; n];
    }
    let mut raw: Vec<f64> = (1..n - 1)
        .map(|i| {
            let (a, b, c) = (points[i - 1], points[i], points[i + 1]);
            let dt = times[i + 1] - times[i - 1];
            let v = if dt > 0.0 { (c - a).length() / dt } else { 0.0 };
            let k = signed_curvature(a, b, c, up[i]);
            (-(factor * v * v * k / GRAVITY).atan()).clamp(-limit, limit)
        })
        .collect();
    raw.insert(0, raw[0]);
    raw.push(raw[raw.len() - 1]);
    if smooth > 0.0 {
        moving_average(&raw, &times[..n], smooth)
    } else {
        raw
    }
}

/// The curvature of the circle through `a`, `b`, `c` (`0` when they are on a line or repeat),
/// positive when the path turns left about `up`.
fn signed_curvature(a: DVec3, b: DVec3, c: DVec3, up: DVec3) -> f64 {
    let (u, v) = (b - a, c - b);
    let w = c - a;
    let denom = u.length() * v.length() * w.length();
    if denom <= 0.0 {
        return 0.0;
    }
    let cross = u.cross(v);
    2.0 * cross.length() / denom * cross.dot(up).signum()
}

/// The mean of `values` over `[t − width/2, t + width/2]` at each sample time `t` (increasing),
/// weighting each value by the time it stands for (trapezoids), so uneven samples average
/// correctly. Linear in the number of samples (prefix sums over a sliding window).
fn moving_average(values: &[f64], times: &[f64], width: f64) -> Vec<f64> {
    let n = values.len();
    let weight = |j: usize| {
        let left = if j > 0 { times[j] - times[j - 1] } else { 0.0 };
        let right = if j + 1 < n {
            times[j + 1] - times[j]
        } else {
            0.0
        };
        (left + right) / 2.0
    };
    // sums[j]: the weights and weighted values of samples before j.
    let mut sums = Vec::with_capacity(n + 1);
    sums.push((0.0, 0.0));
    for j in 0..n {
        let (w, wv) = sums[j];
        sums.push((w + weight(j), wv + weight(j) * values[j]));
    }
    let (mut lo, mut hi) = (0, 0);
    (0..n)
        .map(|i| {
            while times[lo] < times[i] - width / 2.0 {
                lo += 1;
            }
            while hi < n && times[hi] <= times[i] + width / 2.0 {
                hi += 1;
            }
            let w = sums[hi].0 - sums[lo].0;
            if w > 0.0 {
                (sums[hi].1 - sums[lo].1) / w
            } else {
                values[i]
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::TAU;

    /// A flat circle of radius `r` at speed `v`, counter-clockwise about `+Y` (to the left
    /// for a mover facing along it with up `+Y`).
    fn circle(r: f64, v: f64, n: usize) -> (Vec<DVec3>, Vec<f64>) {
        let period = TAU * r / v;
        (0..=n)
            .map(|i| {
                let t = i as f64 / n as f64 * period;
                let a = t * v / r;
                (DVec3::new(r * a.sin(), 0.0, r * a.cos()), t)
            })
            .unzip()
    }

    #[test]
    fn a_flat_circle_banks_by_the_formula() {
        let (p, t) = circle(20.0, 15.0, 720);
        // Along (sin a, 0, cos a) the mover faces +X at the start and turns towards -Z, its
        // left (facing +X with up +Y, the right is +Z): a negative roll.
        let up = vec![DVec3::Y; p.len()];
        let expected = -(0.8 * 15.0f64.powi(2) / 20.0 / GRAVITY).atan();
        for smooth in [0.0, 0.5] {
            let angles = roll(&p, &t, &up, 0.8, 1.0, smooth);
            for a in &angles {
                assert!((a - expected).abs() < 1e-4, "{a} vs {expected}");
            }
        }
        // Clamped by the limit.
        let clamped = roll(&p, &t, &up, 0.8, 0.3, 0.0);
        assert!(clamped.iter().all(|a| (a + 0.3).abs() < 1e-12));
        // Mirrored, the other way.
        let mirrored: Vec<DVec3> = p.iter().map(|q| DVec3::new(-q.x, q.y, q.z)).collect();
        let other = roll(&mirrored, &t, &up, 0.8, 1.0, 0.0);
        assert!((other[100] + expected).abs() < 1e-4);
    }

    #[test]
    fn smoothing_removes_the_step_at_a_corner() {
        // Straight, a quarter circle, straight: the raw roll steps at both joins.
        let mut p = Vec::new();
        let mut t = Vec::new();
        for i in 0..100 {
            p.push(DVec3::new(0.0, 0.0, -10.0 + i as f64 * 0.1));
            t.push(i as f64 * 0.01);
        }
        for i in 0..=157 {
            let a = i as f64 * 0.01;
            p.push(DVec3::new(-(10.0 * (1.0 - a.cos())), 0.0, 10.0 * a.sin()));
            t.push(1.0 + i as f64 * 0.01);
        }
        let up = vec![DVec3::Y; p.len()];
        let raw = roll(&p, &t, &up, 1.0, 1.0, 0.0);
        let smooth = roll(&p, &t, &up, 1.0, 1.0, 0.4);
        let step = |r: &[f64]| {
            r.windows(2)
                .map(|w| (w[1] - w[0]).abs())
                .fold(0.0, f64::max)
        };
        assert!(step(&raw) > 0.3, "{}", step(&raw));
        assert!(step(&smooth) < 0.05, "{}", step(&smooth));
    }
}
