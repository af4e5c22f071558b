//! The new motion as a function of time: a key at any time (by inversion of the arc length),
//! its tangents for CUBICSPLINE output, and the refinement that adds keys where the output would
//! stray from the true motion between keys.

use std::cell::Cell;

use glam::{DVec3, Vec3};

use super::{CUBIC_TOLERANCE, LINEAR_TOLERANCE, MAX_REFINE};
use crate::math::arclen::ArclenTable;
use crate::math::curve::cubic::{Cubic, Side};
use crate::math::curve::path::Path;
use crate::math::speed::SpeedCurve;

/// A key of the new motion: its stored time, normalized time, arc length, path parameter and
/// position.
#[derive(Clone, Copy, Debug)]
pub(super) struct Sample {
    pub(super) time: f32,
    pub(super) tau: f64,
    pub(super) s: f64,
    pub(super) u: f64,
    pub(super) value: Vec3,
}

/// A CUBICSPLINE key: a sample with its directions of motion and speed.
#[derive(Clone, Copy, Debug)]
pub(super) struct CubicKey {
    pub(super) sample: Sample,
    /// Unit direction of motion arriving at the key.
    pub(super) before: DVec3,
    /// Unit direction of motion leaving the key (differs from `before` at corners).
    pub(super) after: DVec3,
    /// `ds/dt` in units per second; infinite where `S'` is, until fixed from the neighbours.
    pub(super) rate: f64,
}

impl CubicKey {
    pub(super) fn in_tangent(&self) -> Vec3 {
        (self.before * self.finite_rate()).as_vec3()
    }

    pub(super) fn out_tangent(&self) -> Vec3 {
        (self.after * self.finite_rate()).as_vec3()
    }

    pub(super) fn finite_rate(&self) -> f64 {
        if self.rate.is_finite() {
            self.rate
        } else {
            0.0
        }
    }
}

/// The new motion as a function of time, for computing keys one at a time.
pub(super) struct Motion<'a> {
    pub(super) path: &'a Path,
    pub(super) table: &'a ArclenTable,
    pub(super) speed: &'a SpeedCurve,
    pub(super) t0: f64,
    pub(super) duration: f64,
    pub(super) length: f64,
}

/// What placing keys reads of a motion, without its path: its table, speed curve, start,
/// duration and length.
#[derive(Clone, Copy)]
pub(super) struct Pace<'a> {
    pub(super) table: &'a ArclenTable,
    pub(super) speed: &'a SpeedCurve,
    pub(super) t0: f64,
    pub(super) duration: f64,
    pub(super) length: f64,
}

impl<'a> Motion<'a> {
    /// Its [`Pace`].
    pub(super) fn pace(&self) -> Pace<'a> {
        Pace {
            table: self.table,
            speed: self.speed,
            t0: self.t0,
            duration: self.duration,
            length: self.length,
        }
    }
}

impl Motion<'_> {
    /// The key at the stored time `time` (a grid-like key: position by inversion).
    pub(super) fn sample_at(&self, time: f32) -> (Sample, f64) {
        let tau = ((f64::from(time) - self.t0) / self.duration).clamp(0.0, 1.0);
        let s = self.speed.eval(tau) * self.length;
        let mut u = Vec::with_capacity(1);
        let residual = self.table.inv_arclen_all(&[s], &mut u);
        let u = u[0];
        let value = self.path.eval(u).as_vec3();
        (
            Sample {
                time,
                tau,
                s,
                u,
                value,
            },
            residual,
        )
    }

    /// The exact position at `t` seconds (clamped to the motion's span) and its path
    /// parameter; `hint` carries the table search from one call to the next.
    pub(super) fn position(&self, t: f64, hint: &Cell<usize>) -> (DVec3, f64) {
        let tau = ((t - self.t0) / self.duration).clamp(0.0, 1.0);
        let s = self.speed.eval(tau) * self.length;
        let mut h = hint.get();
        let u = self.table.inv_arclen_near(s, &mut h);
        hint.set(h);
        (self.path.eval(u), u)
    }

    /// The exact velocity `dP/dt` at `t` seconds at path parameter `u`, the direction taken on
    /// `side` (it differs at corners). Where `S'` is infinite (a vertical `cubic-bezier` end)
    /// the speed is the one-sided difference of `S` over 1e-6 of the duration.
    pub(super) fn velocity(&self, t: f64, u: f64, side: Side) -> DVec3 {
        let tau = ((t - self.t0) / self.duration).clamp(0.0, 1.0);
        let mut rate = self.speed.deriv(tau) * self.length / self.duration;
        if !rate.is_finite() {
            let d = 1e-6;
            let (a, b) = match side {
                Side::Before => ((tau - d).max(0.0), tau),
                Side::After => (tau, (tau + d).min(1.0)),
            };
            rate = if b > a {
                (self.speed.eval(b) - self.speed.eval(a)) / (b - a) * self.length / self.duration
            } else {
                0.0
            };
        }
        let dir = self
            .path
            .unit_tangent(u, side)
            .or_else(|| self.path.unit_tangent(u, Side::After))
            .unwrap_or(DVec3::ZERO);
        dir * rate
    }

    /// Tangents `dP/dt = T̂ · L·S'(τ)/duration`, with the direction of motion taken before and
    /// after the key (they differ at corners).
    pub(super) fn cubic_key(&self, sample: Sample) -> CubicKey {
        let rate = self.speed.deriv(sample.tau) * self.length / self.duration;
        let before = self
            .path
            .unit_tangent(sample.u, Side::Before)
            .unwrap_or(DVec3::ZERO);
        let after = self
            .path
            .unit_tangent(sample.u, Side::After)
            .unwrap_or(before);
        CubicKey {
            sample,
            before,
            after,
            rate,
        }
    }

    /// Adds keys inside intervals whose Hermite midpoint is off the true motion by more than
    /// [`CUBIC_TOLERANCE`] of the length, halving them (at most [`MAX_REFINE`] times, and at
    /// most `budget` keys in all).
    pub(super) fn refine_cubic(
        &self,
        keys: Vec<CubicKey>,
        budget: &mut usize,
    ) -> (Vec<CubicKey>, f64) {
        let mut out = Vec::with_capacity(keys.len());
        let mut residual: f64 = 0.0;
        for pair in keys.windows(2) {
            out.push(pair[0]);
            self.split_cubic(pair[0], pair[1], 0, &mut out, &mut residual, budget);
        }
        out.push(*keys.last().expect("at least start and end"));
        (out, residual)
    }

    /// Adds keys inside intervals whose chord midpoint is off the true motion by more than
    /// [`LINEAR_TOLERANCE`] of the length, halving them (at most [`MAX_REFINE`] times, and at
    /// most `budget` keys in all).
    pub(super) fn refine_linear(
        &self,
        keys: Vec<Sample>,
        budget: &mut usize,
    ) -> (Vec<Sample>, f64) {
        let mut out = Vec::with_capacity(keys.len());
        let mut residual: f64 = 0.0;
        for pair in keys.windows(2) {
            out.push(pair[0]);
            self.split_linear(pair[0], pair[1], 0, &mut out, &mut residual, budget);
        }
        out.push(*keys.last().expect("at least start and end"));
        (out, residual)
    }

    pub(super) fn split_linear(
        &self,
        a: Sample,
        b: Sample,
        depth: u32,
        out: &mut Vec<Sample>,
        residual: &mut f64,
        budget: &mut usize,
    ) {
        let mid = (0.5 * (f64::from(a.time) + f64::from(b.time))) as f32;
        if *budget == 0 || depth >= MAX_REFINE || mid <= a.time || mid >= b.time {
            return;
        }
        let (m, r) = self.sample_at(mid);
        let x = (f64::from(mid) - f64::from(a.time)) / (f64::from(b.time) - f64::from(a.time));
        let chord = a.value.as_dvec3().lerp(b.value.as_dvec3(), x);
        if (chord - m.value.as_dvec3()).length() <= LINEAR_TOLERANCE * self.length {
            return;
        }
        *residual = residual.max(r);
        self.split_linear(a, m, depth + 1, out, residual, budget);
        if *budget == 0 {
            return;
        }
        *budget -= 1;
        out.push(m);
        self.split_linear(m, b, depth + 1, out, residual, budget);
    }

    pub(super) fn split_cubic(
        &self,
        a: CubicKey,
        b: CubicKey,
        depth: u32,
        out: &mut Vec<CubicKey>,
        residual: &mut f64,
        budget: &mut usize,
    ) {
        let (ta, tb) = (f64::from(a.sample.time), f64::from(b.sample.time));
        let mid = (0.5 * (ta + tb)) as f32;
        if *budget == 0 || depth >= MAX_REFINE || mid <= a.sample.time || mid >= b.sample.time {
            return;
        }
        let h = tb - ta;
        let hermite = Cubic::hermite(
            a.sample.value.as_dvec3(),
            a.out_tangent().as_dvec3() * h,
            b.sample.value.as_dvec3(),
            b.in_tangent().as_dvec3() * h,
        );
        let x = (f64::from(mid) - ta) / h;
        let (m, r) = self.sample_at(mid);
        let err = (hermite.eval(x) - m.value.as_dvec3()).length();
        if err <= CUBIC_TOLERANCE * self.length {
            return;
        }
        *residual = residual.max(r);
        let mut key = self.cubic_key(m);
        if !key.rate.is_finite() {
            key.rate = (b.sample.s - a.sample.s) / h;
        }
        self.split_cubic(a, key, depth + 1, out, residual, budget);
        if *budget == 0 {
            return;
        }
        *budget -= 1;
        out.push(key);
        self.split_cubic(key, b, depth + 1, out, residual, budget);
    }
}

/// Where `S'` is infinite (a vertical `cubic-bezier` end), the secant over the neighbouring
/// keys stands in for the speed.
pub(super) fn fix_infinite_rates(keys: &mut [CubicKey]) {
    let n = keys.len();
    for i in 0..n {
        if keys[i].rate.is_finite() {
            continue;
        }
        let (a, b) = (i.saturating_sub(1), (i + 1).min(n - 1));
        let dt = f64::from(keys[b].sample.time) - f64::from(keys[a].sample.time);
        keys[i].rate = if dt > 0.0 {
            (keys[b].sample.s - keys[a].sample.s) / dt
        } else {
            0.0
        };
    }
}
