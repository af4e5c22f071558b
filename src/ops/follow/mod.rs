//! Movers along paths authored as curves: a mover bound to a spline node (by its
//! `extras.follow_path`, or by `--follow PATH=MOVER`) gets a translation channel that moves it
//! along the curve by arc length, measured in world space, with keys in the mover's parent space.
//!
//! The steps: [`bindings()`] merges the document's bindings with the caller's; [`plan()`] places
//! each path in world space (nothing resampled yet, so that the bake can bound its output);
//! [`apply()`] resamples every binding and writes its channel. The spline nodes themselves are
//! read by the document layer and written back as they were, so a file can be baked again.

mod apply;
mod bindings;
mod plan;
mod transform;
mod write;

use std::str::FromStr;

use serde::Serialize;

use crate::math::frame::along::Orient;
use crate::math::speed::SpeedCurve;
use crate::ops::orient::OrientReport;
use crate::ops::report::{Reason, Status};

pub(crate) use apply::{Outcome, apply};
pub(crate) use bindings::{Binding, bindings};
pub(crate) use plan::{Planned, plan};

/// Name of the animation bindings write to when they name none.
pub const DEFAULT_FOLLOW_ANIMATION: &str = "follow_path";
/// Duration of a binding that gives neither a duration nor a velocity, seconds.
pub const DEFAULT_FOLLOW_DURATION: f64 = 10.0;
/// Start time of a binding that gives none, seconds.
pub const DEFAULT_FOLLOW_START: f64 = 0.0;

/// A binding given on the command line (or by a library caller): `PATH=MOVER`, node names or
/// indices, with settings that win over the mover's `extras.follow_path`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct FollowSpec {
    /// The spline node (name or index).
    pub path: String,
    /// The node that moves (name or index).
    pub mover: String,
}

impl FromStr for FollowSpec {
    type Err = String;

    /// Parses `PATH_NODE=MOVER_NODE`.
    fn from_str(s: &str) -> Result<Self, String> {
        match s.split_once('=') {
            Some((p, m)) if !p.is_empty() && !m.is_empty() => Ok(FollowSpec {
                path: p.to_string(),
                mover: m.to_string(),
            }),
            _ => Err(format!("expected PATH_NODE=MOVER_NODE, got {s:?}")),
        }
    }
}

/// Settings that override every binding's own (the command line's `--duration`, `--start`,
/// `--speed`, `--animation`, `--velocity`).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct FollowOverrides {
    /// Duration in seconds.
    pub duration: Option<f64>,
    /// Mean speed in units per second (the duration becomes length / velocity).
    pub velocity: Option<f64>,
    /// Start time in seconds.
    pub start: Option<f64>,
    /// Speed curve.
    pub speed: Option<SpeedCurve>,
    /// Animation to write into.
    pub animation: Option<String>,
    /// How movers turn along their paths (the rest of the orientation settings are the bake's).
    pub orient: Option<Orient>,
}

/// A binding, as `arcbake inspect` lists it.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct BindingInfo {
    /// Mover node index.
    pub mover: usize,
    /// Mover name, if any.
    pub mover_name: Option<String>,
    /// Spline node index.
    pub path: usize,
    /// Spline node name, if any.
    pub path_name: Option<String>,
    /// Duration in seconds, if given.
    pub duration: Option<f64>,
    /// Mean speed, if given instead.
    pub velocity: Option<f64>,
    /// Start time in seconds.
    pub start: f64,
    /// Speed curve.
    pub speed: String,
    /// Animation written to.
    pub animation: String,
    /// `extras` or `command-line`.
    pub from: &'static str,
    /// How the mover turns along the path: `none`, `up` or `rmf`.
    pub orient: &'static str,
}

/// What happened to one binding in a bake.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FollowReport {
    /// The binding.
    #[serde(flatten)]
    pub binding: BindingInfo,
    /// Spline kind.
    pub kind: &'static str,
    /// Baked, or skipped with the message.
    pub status: Status,
    /// Why it was skipped.
    pub message: Option<String>,
    /// Why it was skipped, as a code (those of the channels).
    pub reason: Option<Reason>,
    /// Keys written.
    pub keys_out: Option<usize>,
    /// Start and end time written.
    pub t0_out: Option<f32>,
    /// End time written.
    pub t1_out: Option<f32>,
    /// Arc length in world space.
    pub path_length: Option<f64>,
    /// Speed coefficient of variation of the written channel.
    pub speed_cv_after: Option<f64>,
    /// Achieved arc-length error relative to the length.
    pub arclen_error: Option<f64>,
    /// Corner keys added.
    pub corner_keys: Option<usize>,
    /// The rotation written beside the translation, when the binding orients the mover.
    pub orientation: Option<OrientReport>,
    /// Things worth knowing (animated nodes whose rest pose was used).
    pub notes: Vec<String>,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn specs_name_a_path_and_a_mover() {
        assert_eq!("Rail=Camera".parse::<FollowSpec>().unwrap().mover, "Camera");
        assert!("Rail".parse::<FollowSpec>().is_err());
    }
}
