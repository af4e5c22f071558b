//! Bake settings as layers: library defaults, then `arcbake.toml` (its defaults, then every rule
//! whose glob matches the file), then the command line. A later layer wins field by field.
//!
//! Every setting is declared once, below: its documentation (the `--help` text), type, flag,
//! default, how layers combine it and how it is checked. The struct, the layering, the
//! defaults, the checks, the command line's flags and the config file's keys all come from that
//! one list ([`declare`]).

mod checks;
mod declare;

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::error::ErrorKind;
use crate::gltf::access::Access;
use crate::gltf::speed_table::read_speed;
use crate::gltf::{Resources, SaveOptions};
use crate::math::arclen::{DEFAULT_ACCURACY, Method};
use crate::math::frame::Axis;
use crate::math::frame::along::{Orient, OrientOptions};
use crate::math::reparam::{
    DEFAULT_FPS, DEFAULT_SPACING_ACCURACY, Holds, KeyMode, OutputInterpolation, ReparamOptions,
    Timing,
};
use crate::math::speed::SpeedCurve;
use crate::ops::bake::{BakeOptions, Retime};
use crate::ops::estimate::DEFAULT_MAX_OUTPUT;
use crate::ops::follow::{DEFAULT_FOLLOW_START, FollowOverrides, FollowSpec};
use crate::size::ByteSize;

pub use declare::{Flag, FlagKind};

/// The values of `retime`: the name, what it re-times (for `--help`), and what it asks for.
const RETIMES: &[(&str, &str, Retime)] = &[
    (
        "none",
        "only translations are baked; nothing else changes",
        Retime::None,
    ),
    (
        "node",
        "the baked node's rotation, scale, weights and pointer channels follow its new timing",
        Retime::Node,
    ),
    (
        "subtree",
        "so do all its descendants' channels (a descendant's translation is re-timed, not \
         reparameterized, unless --node names it)",
        Retime::Subtree,
    ),
];

/// The values of `holds`: the name, what it does with a hold (for `--help`), and the mode.
const HOLDS: &[(&str, &str, Holds)] = &[
    (
        "pin",
        "every hold keeps its start and end times; each moving stretch is baked over its own \
         time, the speed curve applied to it",
        Holds::Pin,
    ),
    (
        "keep",
        "every hold keeps its duration; the moving time is shared by length over the moving \
         stretches, so holds shift",
        Holds::Keep,
    ),
    (
        "drop",
        "holds take no time: the motion passes them without stopping",
        Holds::Drop,
    ),
];

/// The values of `orient`: the name, what it does (for `--help`), and the mode.
const ORIENTS: &[(&str, &str, Orient)] = &[
    ("none", "leave the rotation as it is", Orient::None),
    (
        "up",
        "forward along the motion, up in the vertical plane through it (no roll)",
        Orient::Up,
    ),
    (
        "rmf",
        "forward along the motion, up turned as little as possible (rotation-minimizing)",
        Orient::Rmf,
    ),
];

/// The values of `interpolation`: the name, what it writes (for `--help`), and what it asks for.
const INTERPOLATIONS: &[(&str, &str, OutputInterpolation)] = &[
    ("linear", "LINEAR samplers", OutputInterpolation::Linear),
    (
        "cubic",
        "CUBICSPLINE samplers with tangents from the exact derivative",
        OutputInterpolation::Cubic,
    ),
];

/// The values of `keys`: the name, what it writes (for `--help`), and the mode.
const KEYS: &[(&str, &str, KeyMode)] = &[
    (
        "grid",
        "a key every 1/fps seconds, plus one where each corner (and, for cubic, each source key) \
         is reached, refined where the output would stray",
        KeyMode::Grid,
    ),
    (
        "fit",
        "the fewest keys such that the motion as played is within --tolerance of the exact \
         motion at every time",
        KeyMode::Fit,
    ),
];

declare::settings! {
    $

    /// With .gltf: embed the buffer as a data URI, no sidecar, and images too.
    ///
    /// Implies --resources embed unless that is given.
    embed: bool {
        flag: switch,
        heading: "Output",
        default: Some(false),
        shown: None,
        layer: replace,
        check: checks::any,
    }

    /// How images and buffers in other files are written: embed, copy or reference.
    ///
    /// embed: into the .glb's BIN chunk (images as buffer views, mimeType from the bytes when
    /// missing) or data: URIs in a .gltf. copy: each file copied next to the output under the
    /// same relative path, never outside the output folder (once per run when files share it).
    /// reference: left where they are, URIs rewritten to reach them. A .gltf in its input's
    /// folder (and --in-place) keeps its URIs as they are. Files outside the input root are
    /// neither copied nor embedded unless --allow-outside allows them.
    resources: String {
        flag: choice("MODE", Resources::ALL),
        heading: "Output",
        default: None,
        shown: Some("embed for .glb, copy for .gltf in another folder".to_string()),
        layer: replace,
        check: |name: &str, v: &String| checks::one_of(name, v, Resources::ALL),
    }

    /// Speed curve S(τ).
    ///
    /// One of: constant, ease-in, ease-out, ease-in-out, smoothstep, smootherstep,
    /// trapezoid:A,B (constant acceleration until A, deceleration from B), sine-ramp:A,B
    /// (sinusoidal ramps), cubic-bezier:X1,Y1,X2,Y2 (the CSS timing function), or table:FILE
    /// (a JSON array of [t, s] pairs from [0,0] to [1,1], s never decreasing).
    speed: String {
        flag: value("CURVE"),
        heading: "Motion",
        default: Some(SpeedCurve::default().to_string()),
        shown: Some(SpeedCurve::default().to_string()),
        layer: replace,
        check: checks::speed,
    }

    /// Output keys per second.
    ///
    /// Keys go at t0, t0 + 1/N, …, and always one exactly at t1, plus one wherever the motion
    /// reaches a corner of the path.
    fps: f64 {
        flag: value("N"),
        heading: "Motion",
        default: Some(DEFAULT_FPS),
        shown: Some(DEFAULT_FPS.to_string()),
        layer: replace,
        check: checks::positive,
    }

    /// Interpolation of the written samplers.
    ///
    /// cubic writes CUBICSPLINE samplers whose tangents are the exact derivative of the new
    /// motion, with separate in- and out-tangents at corners.
    interpolation: String {
        flag: choice("KIND", INTERPOLATIONS),
        heading: "Motion",
        default: Some(interpolation_name(OutputInterpolation::default()).to_string()),
        shown: Some(interpolation_name(OutputInterpolation::default()).to_string()),
        layer: replace,
        check: |name: &str, v: &String| checks::one_of(name, v, INTERPOLATIONS),
    }

    /// How the new keys are chosen.
    keys: String {
        flag: choice("MODE", KEYS),
        heading: "Motion",
        default: Some("grid".to_string()),
        shown: Some("grid".to_string()),
        layer: replace,
        check: |name: &str, v: &String| checks::one_of(name, v, KEYS),
    }

    /// With --keys fit: the largest distance, in scene units, between the motion as played and
    /// the exact motion at any time.
    ///
    /// Timing and path error together, measured at 64 instants in every key interval. The
    /// default is 1e-4 of each path's length.
    tolerance: f64 {
        flag: value("D"),
        heading: "Motion",
        default: None,
        shown: Some("1e-4 of the path length".to_string()),
        layer: replace,
        check: checks::positive,
    }

    /// What moves with a baked node and follows its new timing.
    ///
    /// The bake of a translation defines a time warp w(t_new) = t_source; the channels that
    /// move with the node are re-timed by it, so that their value at every time is the source's
    /// at w(t) (within 1e-3 rad for rotations, 1e-4 of the range otherwise).
    retime: String {
        flag: choice("MODE", RETIMES),
        heading: "Motion",
        default: Some(retime_name(Retime::default()).to_string()),
        shown: Some(retime_name(Retime::default()).to_string()),
        layer: replace,
        check: |name: &str, v: &String| checks::one_of(name, v, RETIMES),
    }

    /// What happens where the source stands still (a hold: equal consecutive keys).
    ///
    /// With a new duration or velocity, pinned holds scale with the whole timeline; kept holds
    /// keep their durations and the moving stretches share what is left.
    holds: String {
        flag: choice("MODE", HOLDS),
        heading: "Motion",
        default: Some(Holds::default().name().to_string()),
        shown: Some(Holds::default().name().to_string()),
        layer: replace,
        check: |name: &str, v: &String| checks::one_of(name, v, HOLDS),
    }

    /// New duration in seconds, start time kept.
    duration: f64 {
        flag: value("SECONDS"),
        heading: "Motion",
        default: None,
        shown: Some("keep t0 and t1".to_string()),
        layer: together(duration, velocity),
        check: checks::positive,
    }

    /// Mean speed (units/s); the duration becomes length / speed.
    velocity: f64 {
        flag: value("UNITS_PER_SECOND"),
        heading: "Motion",
        default: None,
        shown: None,
        layer: together(duration, velocity),
        check: checks::positive,
    }

    /// Bake only this animation (name or index); repeatable.
    ///
    /// With --follow, the first one also names the animation the bindings write to (default
    /// follow_path).
    animation: Vec<String> {
        flag: list("NAME"),
        heading: "Selection",
        default: Some(Vec::new()),
        shown: None,
        layer: replace,
        check: checks::any,
    }

    /// Bake only channels of this node (name or index); repeatable.
    node: Vec<String> {
        flag: list("NAME"),
        heading: "Selection",
        default: Some(Vec::new()),
        shown: None,
        layer: replace,
        check: checks::any,
    }

    /// Write no record of the bake on the baked samplers.
    ///
    /// Otherwise each baked sampler gets extras.arcbake (arcbake's version, the speed curve,
    /// fps, interpolation, keys, holds and retime modes, t0, t1, path length), which check,
    /// plot and inspect read; other extras are kept, and a record there is replaced.
    no_record: bool {
        flag: switch,
        heading: "Output",
        default: Some(false),
        shown: None,
        layer: replace,
        check: checks::any,
    }

    /// Keep the originals; add baked copies named '<name>.baked'.
    keep_original: bool {
        flag: switch,
        heading: "Selection",
        default: Some(false),
        shown: None,
        layer: replace,
        check: checks::any,
    }

    /// Move MOVER_NODE along the spline of PATH_NODE; repeatable.
    ///
    /// Writes a translation channel for the mover in the animation named by --animation (default
    /// follow_path). --duration, --velocity, --start and --speed, when given, win over the
    /// mover's extras.follow_path; without either, a binding lasts 10 s.
    follow: Vec<String> {
        flag: list("PATH_NODE=MOVER_NODE"),
        heading: "Spline paths",
        default: Some(Vec::new()),
        shown: None,
        layer: replace,
        check: checks::bindings,
    }

    /// Start time of the motion along a spline, seconds.
    start: f64 {
        flag: value("SECONDS"),
        heading: "Spline paths",
        default: None,
        shown: Some(DEFAULT_FOLLOW_START.to_string()),
        layer: replace,
        check: checks::finite,
    }

    /// Turn movers to face along their motion: none, up or rmf.
    ///
    /// Applies to movers along splines and to baked translation channels: a rotation channel
    /// is written beside the translation (replacing the node's rotation channel in that
    /// animation). A mover's extras.follow_path "orient" is used when this is not given.
    orient: String {
        flag: choice("MODE", ORIENTS),
        heading: "Orientation",
        default: Some(Orient::None.name().to_string()),
        shown: Some(Orient::None.name().to_string()),
        layer: replace,
        check: |name: &str, v: &String| checks::one_of(name, v, ORIENTS),
    }

    /// The world's up for --orient, as X,Y,Z.
    up_vector: String {
        flag: value("X,Y,Z"),
        heading: "Orientation",
        default: Some("0,1,0".to_string()),
        shown: Some("0,1,0".to_string()),
        layer: replace,
        check: checks::direction,
    }

    /// The node's own axis that faces forward: +Z, -Z, +X, -X, +Y or -Y.
    forward: String {
        flag: value("AXIS"),
        heading: "Orientation",
        default: None,
        shown: Some("+Z; -Z for a node with a camera".to_string()),
        layer: replace,
        check: checks::axis,
    }

    /// The node's own axis that points up: +Z, -Z, +X, -X, +Y or -Y.
    up_axis: String {
        flag: value("AXIS"),
        heading: "Orientation",
        default: Some("+Y".to_string()),
        shown: Some("+Y".to_string()),
        layer: replace,
        check: checks::axis,
    }

    /// Roll into turns by atan(FACTOR · v² · κ / 9.81); 0 does not bank.
    bank: f64 {
        flag: value("FACTOR"),
        heading: "Orientation",
        default: Some(0.0),
        shown: Some("0".to_string()),
        layer: replace,
        check: checks::finite,
    }

    /// The largest bank angle, degrees.
    bank_limit: f64 {
        flag: value("DEGREES"),
        heading: "Orientation",
        default: Some(45.0),
        shown: Some("45".to_string()),
        layer: replace,
        check: checks::degrees,
    }

    /// Arc-length accuracy relative to the path length.
    accuracy: f64 {
        flag: value("A"),
        heading: "Accuracy",
        default: Some(DEFAULT_ACCURACY),
        shown: Some(DEFAULT_ACCURACY.to_string()),
        layer: replace,
        check: checks::fraction,
    }

    /// Arc-length method: gauss, adaptive or uniform:M.
    ///
    /// gauss: adaptive Gauss–Legendre integration inverted by safeguarded Newton, the only one
    /// that meets --accuracy on every path. adaptive: adaptive forward differencing. uniform:M:
    /// M chords per segment (forward differencing).
    method: String {
        flag: value("METHOD"),
        heading: "Accuracy",
        default: Some(method_spec(Method::default())),
        shown: Some(method_spec(Method::default())),
        layer: replace,
        check: checks::method,
    }

    /// Most new animation data a bake may write.
    ///
    /// A file that could need more (e.g. long motions at the key rate asked) is refused before
    /// anything is resampled, with the estimate. Sizes: 4GiB, 512MiB, 100MB, or bytes.
    max_output: crate::size::ByteSize {
        flag: value("SIZE"),
        heading: "Limits",
        default: Some(ByteSize(DEFAULT_MAX_OUTPUT)),
        shown: Some(ByteSize(DEFAULT_MAX_OUTPUT).to_string()),
        layer: replace,
        check: checks::any,
    }

    /// Let buffer and image URIs and speed tables reach into DIR too; repeatable.
    ///
    /// Otherwise they must stay inside the file's input root: the folder given for the files
    /// found in it; for a file given by name, the current folder when the file lies under it,
    /// else the file's own folder.
    allow_outside: Vec<String> {
        flag: list("DIR"),
        heading: "Input",
        default: Some(Vec::new()),
        shown: None,
        layer: union,
        check: checks::folders,
    }
}

impl Settings {
    /// Makes the `table:FILE` of `speed` and the `allow-outside` folders relative to `base`
    /// (for settings read from a file in that folder).
    pub fn resolve_paths(mut self, base: &Path) -> Settings {
        if let Some(file) = self.speed.as_deref().and_then(|s| s.strip_prefix("table:")) {
            let p = base.join(file);
            self.speed = Some(format!("table:{}", p.display()));
        }
        for f in self.allow_outside.iter_mut().flatten() {
            *f = base.join(&*f).display().to_string();
        }
        self
    }

    /// The `allow-outside` folders, as paths.
    pub fn allowed_folders(&self) -> Vec<PathBuf> {
        self.allow_outside
            .iter()
            .flatten()
            .map(PathBuf::from)
            .collect()
    }

    /// Checks the paths of settings read from a file: every `allow-outside` entry is a folder,
    /// and a `table:FILE` leads inside `access`'s folders (widened by those entries).
    ///
    /// # Errors
    ///
    /// A message naming the entry or the table at fault.
    pub(crate) fn check_paths(&self, access: &Access) -> Result<(), String> {
        if let Some(folders) = &self.allow_outside {
            checks::folders("allow-outside", folders)?;
        }
        if let Some(file) = self.speed.as_deref().and_then(|s| s.strip_prefix("table:")) {
            let access = access.clone().allow(self.allowed_folders());
            access
                .resolve(Path::new(file))
                .map_err(|e| format!("speed table '{file}' {e}"))?;
        }
        Ok(())
    }

    /// The bake and save options these settings mean (library defaults where unset), once
    /// every setting is checked ([`Settings::check`]) and a speed table read.
    ///
    /// # Errors
    ///
    /// [`ErrorKind::Setting`] naming the setting that is out of range or does not parse, or
    /// whose speed table cannot be read; the caller names the file the settings are for.
    pub fn options(&self) -> Result<(BakeOptions, SaveOptions), ErrorKind> {
        self.check()?;
        let setting = |name: &str| {
            let name = name.to_string();
            move |problem| ErrorKind::Setting { name, problem }
        };
        let speed = self
            .speed
            .as_deref()
            .map(parse_speed)
            .transpose()
            .map_err(setting("speed"))?;
        let defaults = ReparamOptions::default();
        let reparam = ReparamOptions {
            speed: speed.clone().unwrap_or(defaults.speed),
            fps: self.fps.unwrap_or(defaults.fps),
            interpolation: match &self.interpolation {
                Some(name) => interpolation_of(name),
                None => defaults.interpolation,
            },
            timing: match (self.duration, self.velocity) {
                (Some(d), _) => Timing::Duration(d),
                (_, Some(v)) => Timing::Velocity(v),
                _ => Timing::Keep,
            },
            accuracy: self.accuracy.unwrap_or(defaults.accuracy),
            // An accuracy asked for is held as asked, not tightened by the key spacing.
            spacing_accuracy: match self.accuracy {
                Some(_) => None,
                None => Some(DEFAULT_SPACING_ACCURACY),
            },
            keys: match &self.keys {
                Some(name) => KEYS
                    .iter()
                    .find(|c| c.0 == name)
                    .map_or(KeyMode::default(), |c| c.2),
                None => defaults.keys,
            },
            tolerance: self.tolerance,
            method: match &self.method {
                Some(m) => parse_method(m).map_err(setting("method"))?,
                None => defaults.method,
            },
            holds: match &self.holds {
                Some(name) => HOLDS
                    .iter()
                    .find(|c| c.0 == name)
                    .map_or(Holds::default(), |c| c.2),
                None => defaults.holds,
            },
        };
        if reparam.tolerance.is_some() && reparam.keys != KeyMode::Fit {
            return Err(ErrorKind::Setting {
                name: "tolerance".to_string(),
                problem: "--tolerance is the error of --keys fit; the grid's keys are set by \
                          --fps (add --keys fit)"
                    .to_string(),
            });
        }
        let follow: Vec<FollowSpec> = self
            .follow
            .iter()
            .flatten()
            .map(|f| f.parse::<FollowSpec>())
            .collect::<Result<_, _>>()
            .map_err(setting("follow"))?;
        let animations = self.animation.clone().unwrap_or_default();
        let orient = self.orient_options()?;
        let follow_overrides = FollowOverrides {
            orient: self.orient.is_some().then_some(orient.mode),
            duration: self.duration,
            velocity: self.velocity,
            start: self.start,
            speed,
            animation: if follow.is_empty() {
                None
            } else {
                animations.first().cloned()
            },
        };
        let bake = BakeOptions {
            orient,
            reparam,
            animations,
            nodes: self.node.clone().unwrap_or_default(),
            keep_original: self.keep_original.unwrap_or(false),
            follow,
            follow_overrides,
            max_output: self.max_output.map(|b| b.0),
            retime: match &self.retime {
                Some(name) => retime_of(name),
                None => Retime::default(),
            },
            no_record: self.no_record.unwrap_or(false),
            // A batch measures speeds only when it reports them (`BatchOptions::speed_stats`).
            no_speed_stats: false,
        };
        let resources = match self.resources.as_deref() {
            Some(r) => Some(r.parse::<Resources>().map_err(setting("resources"))?),
            None => self.embed.filter(|e| *e).map(|_| Resources::Embed),
        };
        let save = SaveOptions {
            embed: self.embed.unwrap_or(false),
            resources,
        };
        Ok((bake, save))
    }
}

impl Settings {
    /// When this layer gives both `forward` and `up-axis` and they are one line, the message
    /// (a usage error on the command line: no file can be baked with them).
    pub fn axes_conflict(&self) -> Option<String> {
        let forward = Axis::parse(self.forward.as_deref()?)?;
        let up = Axis::parse(self.up_axis.as_deref()?)?;
        forward.parallel(up).then(|| {
            format!(
                "up-axis {} is on one line with the forward axis {}",
                self.up_axis.as_deref().unwrap_or_default(),
                self.forward.as_deref().unwrap_or_default()
            )
        })
    }

    /// The orientation these settings ask for (checked), library defaults where unset.
    ///
    /// # Errors
    ///
    /// [`ErrorKind::Setting`] when the forward and up axes are one line.
    fn orient_options(&self) -> Result<OrientOptions, ErrorKind> {
        let defaults = OrientOptions::default();
        let axis = |v: &Option<String>| v.as_deref().and_then(Axis::parse);
        let options = OrientOptions {
            mode: self
                .orient
                .as_deref()
                .and_then(Orient::parse)
                .unwrap_or(defaults.mode),
            world_up: self
                .up_vector
                .as_deref()
                .and_then(checks::parse_vector)
                .unwrap_or(defaults.world_up),
            forward: axis(&self.forward),
            up_axis: axis(&self.up_axis).unwrap_or(defaults.up_axis),
            bank: self.bank.unwrap_or(defaults.bank),
            bank_limit: self.bank_limit.map_or(defaults.bank_limit, f64::to_radians),
        };
        let forward = [options.forward_of(false), options.forward_of(true)];
        if let Some(f) = forward.into_iter().find(|f| f.parallel(options.up_axis)) {
            return Err(ErrorKind::Setting {
                name: "up-axis".into(),
                problem: format!(
                    "up-axis {} is on one line with the forward axis {}",
                    self.up_axis.as_deref().unwrap_or("+Y"),
                    self.forward
                        .as_deref()
                        .unwrap_or(if f == Axis::PosZ { "+Z" } else { "-Z" })
                ),
            });
        }
        Ok(options)
    }
}

/// The name of an output interpolation (`linear`, `cubic`).
fn interpolation_name(i: OutputInterpolation) -> &'static str {
    INTERPOLATIONS
        .iter()
        .find(|c| c.2 == i)
        .map_or("linear", |c| c.0)
}

/// The output interpolation a (checked) name asks for.
fn interpolation_of(name: &str) -> OutputInterpolation {
    INTERPOLATIONS
        .iter()
        .find(|c| c.0 == name)
        .map_or(OutputInterpolation::default(), |c| c.2)
}

/// The name of a retime mode.
fn retime_name(r: Retime) -> &'static str {
    RETIMES.iter().find(|c| c.2 == r).map_or("subtree", |c| c.0)
}

/// The retime mode a (checked) name asks for.
fn retime_of(name: &str) -> Retime {
    RETIMES
        .iter()
        .find(|c| c.0 == name)
        .map_or(Retime::default(), |c| c.2)
}

/// A `--speed` spec, reading `table:FILE` (relative to the working folder; a regular file).
///
/// # Errors
///
/// The parse error, or the table file's problem, as a message naming it (never quoting it).
pub fn parse_speed(spec: &str) -> Result<SpeedCurve, String> {
    read_speed(spec, Path::new(""), None)
}

/// A `--method` spec: `gauss`, `adaptive` or `uniform:M`.
///
/// # Errors
///
/// A message when it is none of those.
pub fn parse_method(s: &str) -> Result<Method, String> {
    match s {
        "gauss" => Ok(Method::Gauss),
        "adaptive" => Ok(Method::Adaptive),
        _ => match s.strip_prefix("uniform:").map(str::parse::<u32>) {
            Some(Ok(steps)) if (1..=65536).contains(&steps) => Ok(Method::Uniform { steps }),
            _ => Err("expected gauss, adaptive or uniform:M with 1 ≤ M ≤ 65536".into()),
        },
    }
}

/// The spec of a method, as [`parse_method`] reads it.
fn method_spec(m: Method) -> String {
    match m {
        Method::Gauss => "gauss".into(),
        Method::Adaptive => "adaptive".into(),
        Method::Uniform { steps } => format!("uniform:{steps}"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn later_layers_win_field_by_field() {
        let base = Settings {
            speed: Some("ease-in".into()),
            fps: Some(60.0),
            duration: Some(3.0),
            ..Default::default()
        };
        let over = Settings {
            fps: Some(24.0),
            velocity: Some(2.0),
            ..Default::default()
        };
        let s = base.then(&over);
        assert_eq!(s.speed.as_deref(), Some("ease-in"));
        assert_eq!(s.fps, Some(24.0));
        assert_eq!(
            (s.duration, s.velocity),
            (None, Some(2.0)),
            "velocity replaces duration"
        );
        let (bake, _) = s.options().unwrap();
        assert_eq!(bake.reparam.fps, 24.0);
        assert_eq!(bake.reparam.timing, Timing::Velocity(2.0));
        assert!(
            Settings {
                fps: Some(-1.0),
                ..Default::default()
            }
            .options()
            .is_err()
        );
        assert!(
            Settings {
                interpolation: Some("quadratic".into()),
                ..Default::default()
            }
            .options()
            .is_err()
        );
    }

    #[test]
    fn each_setting_is_one_flag_one_key_and_one_default() {
        let flags = Settings::flags();
        let defaults = serde_json::to_value(Settings::default().with_defaults()).unwrap();
        let keys: Vec<&String> = defaults.as_object().unwrap().keys().collect();
        let names: Vec<&String> = flags.iter().map(|f| &f.name).collect();
        assert_eq!(keys, names, "the flags are the config keys, in one order");
        let shown = |name: &str| {
            let flag = flags.iter().find(|f| f.name == name).unwrap();
            flag.default.clone()
        };
        assert_eq!(shown("fps").as_deref(), Some("30"));
        assert_eq!(shown("accuracy").as_deref(), Some("0.000001"));
        assert_eq!(shown("max-output").as_deref(), Some("4GiB"));
        assert_eq!(shown("method").as_deref(), Some("gauss"));
        assert_eq!(defaults["fps"], DEFAULT_FPS);
        assert_eq!(defaults["method"], "gauss");
        let duration = flags.iter().find(|f| f.name == "duration").unwrap();
        assert_eq!(duration.conflicts, vec!["velocity".to_string()]);
    }

    #[test]
    fn flags_set_and_check_as_files_do() {
        let mut s = Settings::default();
        s.set_flag("keep-original", "true").unwrap();
        s.set_flag("node", "Wheel").unwrap();
        s.set_flag("node", "Body").unwrap();
        s.set_flag("max-output", "1MiB").unwrap();
        assert_eq!(s.keep_original, Some(true));
        assert_eq!(s.node, Some(vec!["Wheel".into(), "Body".into()]));
        assert_eq!(s.max_output, Some(ByteSize(1 << 20)));
        assert_eq!(
            s.set_flag("fps", "0"),
            Err("fps must be positive, found 0".into())
        );
        assert!(s.set_flag("frobnicate", "1").is_err());
        let from_file = Settings {
            fps: Some(0.0),
            ..Settings::default()
        };
        let Err(ErrorKind::Setting { name, problem }) = from_file.options() else {
            panic!("a file's fps = 0 is refused as the flag is");
        };
        assert_eq!(
            (name.as_str(), problem.as_str()),
            ("fps", "fps must be positive, found 0")
        );
        let outside = Settings {
            allow_outside: Some(vec!["a".into()]),
            ..Settings::default()
        };
        let more = Settings {
            allow_outside: Some(vec!["b".into(), "a".into()]),
            ..Settings::default()
        };
        assert_eq!(
            outside.then(&more).allow_outside,
            Some(vec!["a".into(), "b".into()]),
            "folders add up across layers"
        );
    }
}
