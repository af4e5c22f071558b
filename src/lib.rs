//! Bake glTF translation animation to arc-length parameterized motion.
//!
//! A translation channel moves a node along a path `P(u)`, but equal steps of time are rarely
//! equal steps of distance. arcbake measures the path's arc length `s(u)`, inverts it, and
//! resamples the channel so that the distance travelled follows a chosen speed curve `S(τ)`:
//! constant speed, ease-in/ease-out, or a user's table. The math lives in pure modules
//! ([`Path`], [`ArclenTable`], [`SpeedCurve`], [`reparameterize`]); the glTF document
//! ([`Asset`], [`load`]), the operations on it ([`bake`], [`inspect`], [`check`]) and the runs over
//! many files ([`bake_files`], [`check_files`], [`Settings`]) are layers above it, each naming
//! only those below (see the README's "Architecture").
//!
//! ```
//! use arcbake::{reparameterize, ReparamOptions, Track};
//! use glam::Vec3;
//!
//! // 1 unit in the first second, 3 units in the next: uneven speed.
//! let track = Track::linear(vec![0.0, 1.0, 2.0], vec![Vec3::ZERO, Vec3::X, Vec3::X * 4.0])?;
//! let baked = reparameterize(&track, &ReparamOptions::default()).expect("a path to bake");
//! assert!(baked.track.speed_stats().cv < 1e-6); // 2 units per second throughout
//! assert_eq!(baked.track.sample(1.0), Vec3::X * 2.0);
//! # Ok::<(), arcbake::TrackError>(())
//! ```

// These lints aren't in Cargo.toml because they shouldn't apply to the binary, examples and tests.
#![warn(clippy::print_stdout, clippy::print_stderr)]

mod error;
mod gltf;
mod math;
mod memory;
mod ops;
mod pipeline;
mod size;
mod text;

// Shared by every layer: the crate's errors, and how names, numbers and sizes are written.
pub use error::{Error, ErrorKind, Result};
pub use size::ByteSize;
pub use text::{escape_name, escape_path, short_number};

// The math (`math/`): curves, arc length, speed curves, tracks, reparameterization. Pure: no
// I/O, no glTF.
/// The vector and matrix types of the public API (`Vec3`, `DVec3`, …), as this crate uses them.
pub use glam;
pub use math::arclen::{ArclenTable, ChordTable, DEFAULT_ACCURACY, GaussTable, Method};
pub use math::curve::cubic::{Cubic, Hodograph, Side};
pub use math::curve::path::Path;
pub use math::fit::{Fitted, Played, VERIFY_POINTS, fit, hermite};
pub use math::frame::along::{
    BANK_SMOOTHING, BETWEEN_TOLERANCE, MAX_ADDED, MotionKey, MotionPoint, Orient, OrientOptions,
    Oriented, orient,
};
pub use math::frame::bank::{GRAVITY, roll as bank_roll};
pub use math::frame::rmf::frames as rmf_frames;
pub use math::frame::up::{BLEND_ANGLE, frames as up_frames};
pub use math::frame::{Axis, Frame, rotations, tangents};
pub use math::measure::{Deviation, deviation, deviation_along};
pub use math::reparam::{
    CUBIC_TOLERANCE, DEFAULT_FIT_TOLERANCE, DEFAULT_FPS, DEFAULT_SPACING_ACCURACY, Holds, KeyMode,
    LINEAR_TOLERANCE, MAX_KEYS, OutputInterpolation, PRECISION_ULPS, REFINE_EXTRA, ReparamOptions,
    Reparameterized, Skip, Timing, key_bound, reparameterize, reparameterize_path,
};
pub use math::retime::{Keys, ROTATION_TOLERANCE, Retimed, VALUE_TOLERANCE, ValueKind, retime};
pub use math::speed::{CubicBezier, SpeedCurve, SpeedError, SpeedTable, TableError};
pub use math::spline::{SplineError, SplineKind, bspline, catmull_rom, spline_path};
pub use math::track::{Interpolation, SpeedStats, Track, TrackError};
pub use math::warp::TimeWarp;

// The glTF document (`gltf/`): loading and saving losslessly, the file-system policy, channels.
pub use gltf::animation::{ChannelInfo, Target};
pub use gltf::{
    Access, Asset, ChannelData, Resources, SaveOptions, load, load_bytes, load_bytes_with,
    load_with, write_bytes as write_file, write_streamed as write_file_streamed,
};

// Operations on one asset (`ops/`), each with its options and report.
pub use ops::bake::{BakeOptions, ChannelReport, Report, Retime, RetimedBy, Totals, bake};
pub use ops::check::{ChannelCheck, DEFAULT_MAX_CV, Verdict, check};
pub use ops::compare::{
    COMPARE_ANIMATION, CompareOptions, CompareReport, Compared, ComparedChannel, ComparedRoot,
    DEFAULT_BEADS, DEFAULT_THREE_URL, FAST_COLOR, MAX_BEADS, SLOW_COLOR, compare,
};
pub use ops::estimate::DEFAULT_MAX_OUTPUT;
pub use ops::follow::{
    BindingInfo, DEFAULT_FOLLOW_ANIMATION, DEFAULT_FOLLOW_DURATION, DEFAULT_FOLLOW_START,
    FollowOverrides, FollowReport, FollowSpec,
};
pub use ops::inspect::{Inspection, PathInfo, SplineInfo, inspect};
pub use ops::orient::{MAX_ORIENTED_KEYS, OrientReport};
#[cfg(feature = "plot")]
pub use ops::plot::{PLOT_SIZE, TargetCurve, plot};
pub use ops::record::{Record, Records};
pub use ops::report::{Reason, Status, VERSION};
pub use ops::series::{AFTER_COLOR, BEFORE_COLOR};

// Many files (`pipeline/`): settings in layers, `arcbake.toml`, discovery, batches, checks.
pub use pipeline::batch::{BatchReport, BatchTotals, Progress, bake_files, bake_files_cancellable};
pub use pipeline::check::{CheckOptions, CheckReport, CheckTotals, FileCheck, check_files};
pub use pipeline::config::{CONFIG_FILE, Config};
pub use pipeline::discover::{Found, discover, discover_with};
pub use pipeline::one_file::{FileOutcome, FileStatus};
pub use pipeline::plan::{BatchOptions, Job, Output, plan_files};
pub use pipeline::settings::{Flag, FlagKind, Settings, parse_method, parse_speed};
pub use pipeline::shard::Shard;

/// The README's examples, compiled and run as doctests.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;
