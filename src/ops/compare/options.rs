//! What [`compare`](super::compare) is asked to do, and what it reports back.

use serde::Serialize;

/// Beads along each path by default: one every 1/39 of the motion's duration.
pub const DEFAULT_BEADS: usize = 40;

/// Where the page loads three.js from by default: the release the project tests with
/// (`three@0.187.0`), on a public CDN. The folder holds `build/three.module.js` and
/// `examples/jsm/`, as the npm package does.
pub const DEFAULT_THREE_URL: &str = "https://cdn.jsdelivr.net/npm/three@0.187.0/";

/// Options of [`compare`](super::compare). Field names follow the command-line flags.
#[derive(Clone, Debug, PartialEq)]
pub struct CompareOptions {
    /// Where the `(after)` copies go relative to the `(before)` ones, in world units; `None`:
    /// sideways (+X) by the width of the scene's bounds plus a margin.
    pub offset: Option<[f64; 3]>,
    /// Beads along each path, at equal steps of time from its first key to its last (0: none).
    pub beads: usize,
}

impl Default for CompareOptions {
    fn default() -> Self {
        CompareOptions {
            offset: None,
            beads: DEFAULT_BEADS,
        }
    }
}

/// What a comparison holds.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct CompareReport {
    /// Every scene root that was copied (the `(before)` node is the original one, renamed).
    pub roots: Vec<ComparedRoot>,
    /// Every baked channel in the `compare` animation.
    pub channels: Vec<ComparedChannel>,
    /// The offset of the `(after)` copies, world units.
    pub offset: [f64; 3],
    /// Beads written, over all paths.
    pub beads: usize,
    /// Index of the `compare` animation in the output.
    pub animation: usize,
    /// What was left out of the `compare` animation, and why.
    pub notes: Vec<String>,
}

/// A scene root shown twice.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct ComparedRoot {
    /// The root's name in the input, or `node N`.
    pub name: String,
    /// The original node, now named `<name> (before)`.
    pub before: usize,
    /// Its copy, named `<name> (after)`.
    pub after: usize,
}

/// A baked channel shown before and after.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ComparedChannel {
    /// `animation / node`, as `plot` titles it.
    pub title: String,
    /// The node in the input (and its `(before)` copy).
    pub before_node: usize,
    /// Its node in the `(after)` copy.
    pub after_node: usize,
    /// Keys before (`None`: a mover along a spline, which had no motion before).
    pub keys_before: Option<usize>,
    /// Keys after.
    pub keys_after: usize,
}
