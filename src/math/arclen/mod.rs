//! Arc-length tables over a [`Path`]: build once, invert many times. Pure math, no I/O.
//!
//! Three families are kept side by side so that they can be compared (`cargo bench --bench
//! arclen`): uniform forward differencing, adaptive forward differencing and numerical
//! integration. Only the last reaches a requested accuracy on every path, including segments
//! whose speed comes close to zero, and it is the default.
//!
//! ```
//! use arcbake::{ArclenTable, Method, Path};
//! use glam::DVec3;
//!
//! // A 3-4-5 triangle's two legs.
//! let path = Path::polyline(&[DVec3::ZERO, DVec3::new(3.0, 0.0, 0.0), DVec3::new(3.0, 4.0, 0.0)]);
//! let table = ArclenTable::new(&path, Method::default(), 1e-9);
//! assert!((table.length() - 7.0).abs() < 1e-12);
//! // Halfway along the length (3.5) is half a unit up the second leg: u = 1 + 0.5/4.
//! assert!((table.inv_arclen(3.5) - 1.125).abs() < 1e-12);
//! ```

mod chord;
mod gauss;

pub use chord::ChordTable;
pub use gauss::GaussTable;

use crate::math::curve::path::Path;

/// Default arc-length accuracy, relative to the path length.
pub const DEFAULT_ACCURACY: f64 = 1e-6;

/// How an arc-length table is built and inverted.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub enum Method {
    /// Uniform forward differencing: `steps` equal parameter steps per segment, summed chords,
    /// inverted by binary search and linear interpolation. Ignores the accuracy.
    Uniform {
        /// Parameter steps per segment.
        steps: u32,
    },
    /// Adaptive forward differencing: intervals are halved while the two half-chords exceed
    /// the chord by more than the interval's share of the accuracy; inverted like `Uniform`.
    Adaptive,
    /// Adaptive Gauss–Legendre integration with an error estimate, inverted by safeguarded
    /// Newton on the exact `s(u)`. Reaches the accuracy on every path. The default.
    #[default]
    Gauss,
}

/// An arc-length table built by one of the [`Method`]s.
#[derive(Clone, Debug)]
pub enum ArclenTable {
    /// Forward differencing (uniform or adaptive).
    Chord(ChordTable),
    /// Gauss–Legendre integration.
    Gauss(GaussTable),
}

impl ArclenTable {
    /// Builds the table for `path` with `accuracy` relative to the path length.
    ///
    /// `Gauss` gives each segment half the accuracy times its own length and the inverse the
    /// other half of `accuracy × L`, except on a path of straight segments each at constant
    /// speed (a polyline), whose arc length is its chords exactly: one chord per segment,
    /// inverted exactly; `Adaptive` spreads `accuracy × L̂` (with `L̂ ≥ L` the
    /// length of the Bézier control polygons) over the parameter range. Compute time grows as
    /// accuracy tightens, slowly for `Gauss` (error falls as the 10th power of the panel width
    /// on smooth stretches).
    pub fn new(path: &Path, method: Method, accuracy: f64) -> Self {
        match method {
            Method::Uniform { steps } => ArclenTable::Chord(ChordTable::uniform(path, steps)),
            Method::Adaptive => {
                let tolerance = accuracy.max(0.0) * rough_length(path);
                ArclenTable::Chord(ChordTable::adaptive(path, tolerance))
            }
            // A polyline at constant speed along each segment (a LINEAR track's path): the
            // chords are the arc length exactly, so one table entry per key does.
            Method::Gauss if path.segments().iter().all(|c| c.hodograph().is_constant()) => {
                ArclenTable::Chord(ChordTable::uniform(path, 1))
            }
            Method::Gauss => ArclenTable::Gauss(GaussTable::new(path, accuracy)),
        }
    }

    /// Total arc length `L`, in scene units.
    pub fn length(&self) -> f64 {
        match self {
            ArclenTable::Chord(t) => t.length(),
            ArclenTable::Gauss(t) => t.length(),
        }
    }

    /// Estimated absolute error of the table's `s(u)`, in scene units (for chord tables: of the
    /// length).
    pub fn error(&self) -> f64 {
        match self {
            ArclenTable::Chord(t) => t.error(),
            ArclenTable::Gauss(t) => t.error(),
        }
    }

    /// `s(u)`: arc length from the start to parameter `u`, clamped to `[0, L]`.
    pub fn arclen(&self, u: f64) -> f64 {
        match self {
            ArclenTable::Chord(t) => t.arclen(u),
            ArclenTable::Gauss(t) => t.arclen(u),
        }
    }

    /// `s(k)` at an integer parameter (the path's key `k`), without a search for the Gauss
    /// table.
    pub fn arclen_at_key(&self, k: usize) -> f64 {
        match self {
            ArclenTable::Chord(t) => t.arclen_at_key(k),
            ArclenTable::Gauss(t) => t.arclen_at_key(k),
        }
    }

    /// `u(s)`: the parameter at arc length `s`, clamped to the domain. Where the path holds
    /// still (a stretch of zero length), any parameter of the hold may be returned; its position
    /// is the same.
    pub fn inv_arclen(&self, s: f64) -> f64 {
        match self {
            ArclenTable::Chord(t) => t.inv_arclen(s),
            ArclenTable::Gauss(t) => t.inv_arclen(s),
        }
    }

    /// `u(s)` as [`ArclenTable::inv_arclen`], starting the search where `*hint` says and
    /// leaving the found place there: for many lengths close to each other, in any order.
    pub fn inv_arclen_near(&self, s: f64, hint: &mut usize) -> f64 {
        match self {
            ArclenTable::Chord(t) => t.inv_arclen_hinted(s, hint),
            ArclenTable::Gauss(t) => t.inv_arclen_hinted(s, hint).0,
        }
    }

    /// `u(s)` as [`ArclenTable::inv_arclen_near`], with the arc-length residual `|s(u) − s|` of
    /// the inversion (0 for chord tables): one step of [`ArclenTable::inv_arclen_all`], the
    /// same `u` and residual for the same lengths in the same order from a hint of 0.
    pub fn inv_arclen_residual(&self, s: f64, hint: &mut usize) -> (f64, f64) {
        match self {
            ArclenTable::Chord(t) => (t.inv_arclen_hinted(s, hint), 0.0),
            ArclenTable::Gauss(t) => t.inv_arclen_hinted(s, hint),
        }
    }

    /// Inverts every length of `s` into `out` (cleared first). Fastest when `s` is
    /// non-decreasing, as resampling produces, but correct in any order.
    ///
    /// Returns the largest arc-length residual `|s(u) − s|` of the inversions, in scene units
    /// (0 for chord tables, whose inverse is exact on their own polyline).
    pub fn inv_arclen_all(&self, s: &[f64], out: &mut Vec<f64>) -> f64 {
        out.clear();
        out.reserve(s.len());
        match self {
            ArclenTable::Chord(t) => {
                let mut hint = 0;
                out.extend(s.iter().map(|&s| t.inv_arclen_hinted(s, &mut hint)));
                0.0
            }
            ArclenTable::Gauss(t) => {
                let mut hint = 0;
                let mut worst: f64 = 0.0;
                out.extend(s.iter().map(|&s| {
                    let (u, r) = t.inv_arclen_hinted(s, &mut hint);
                    worst = worst.max(r);
                    u
                }));
                worst
            }
        }
    }
}

/// A quick length estimate that bounds the arc length from above: the length of each
/// segment's Bézier control polygon (exact for straight segments traversed uniformly).
pub(super) fn rough_length(path: &Path) -> f64 {
    path.segments()
        .iter()
        .map(|c| {
            let [d0, d1, d2] = [c.c[1], c.c[2], c.c[3]];
            // Bézier control points relative to b0: b1 = d0/3, b2 = (2d0 + d1)/3, b3 = sum.
            let b1 = d0 / 3.0;
            let b2 = (2.0 * d0 + d1) / 3.0;
            let b3 = d0 + d1 + d2;
            b1.length() + (b2 - b1).length() + (b3 - b2).length()
        })
        .sum()
}

#[cfg(test)]
mod tests;
