//! Command-line arguments. Doc comments are the `--help` text; defaults are the library's.

use std::path::PathBuf;

use arcbake::{ByteSize, DEFAULT_MAX_CV, FollowSpec, Settings, Shard, SpeedCurve, SpeedError};
use clap::{ArgGroup, Args, Parser, Subcommand, ValueEnum};

/// Bake glTF translation animation to arc-length parameterized motion.
///
/// Reads a glTF 2.0 file (.gltf with .bin or data URIs, or .glb), resamples every translation
/// channel so that it moves along the same path in the same time at constant speed (or on the
/// speed curve you choose), and writes the file back with everything else as it was.
#[derive(Debug, Parser)]
#[command(name = "arcbake", version, about, long_about, max_term_width = 100)]
pub(crate) struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Debug, Subcommand)]
pub(crate) enum Command {
    /// Resample translation channels by arc length and write new files.
    Bake(Box<BakeArgs>),
    /// Fail (exit 1) when a motion's speed is further than --max-cv from its speed curve.
    Check(CheckArgs),
    /// Draw speed, distance and path before and after baking, as PNG or SVG.
    Plot(Box<PlotArgs>),
    /// List the motion paths of a file: keys, times, length and speed.
    Inspect(InspectArgs),
}

#[derive(Debug, Args)]
#[command(group(ArgGroup::new("destination").required(true).args(["output", "out_dir", "in_place"])))]
pub(crate) struct BakeArgs {
    /// glTF files (.gltf or .glb) and folders (searched recursively for them).
    #[arg(value_name = "INPUT", required = true)]
    pub inputs: Vec<PathBuf>,

    /// Output file (.glb or .gltf), for a single input.
    ///
    /// Its extension picks the format: .glb writes one binary file, .gltf writes JSON with a
    /// <stem>.bin sidecar next to it.
    #[arg(short, long, value_name = "PATH", help_heading = "Output")]
    pub output: Option<PathBuf>,

    /// Write every input under DIR, mirroring its path below the input folder it is in.
    #[arg(long, value_name = "DIR", help_heading = "Output")]
    pub out_dir: Option<PathBuf>,

    /// Replace every input (atomically: a file is either the old or the new one).
    #[arg(long, help_heading = "Output")]
    pub in_place: bool,

    /// With .gltf: embed the buffer as a data URI, no sidecar.
    #[arg(long, help_heading = "Output")]
    pub embed: bool,

    #[command(flatten)]
    pub motion: MotionArgs,

    #[command(flatten)]
    pub access: AccessArgs,

    /// Files baked at once [default: the number of cores].
    #[arg(short, long, value_name = "N", value_parser = clap::value_parser!(u16).range(1..),
          help_heading = "Batch")]
    pub jobs: Option<u16>,

    /// Settings file for every input [default: arcbake.toml at the root of each input].
    #[arg(long, value_name = "FILE.toml", help_heading = "Batch")]
    pub config: Option<PathBuf>,

    /// Skip files whose content and settings are unchanged since their last bake recorded in
    /// DIR.
    #[arg(long, value_name = "DIR", help_heading = "Batch")]
    pub cache: Option<PathBuf>,

    /// Bake only the I-th of N deterministic shares of the inputs (for a CI matrix).
    #[arg(long, value_name = "I/N", value_parser = parse_shard, help_heading = "Batch")]
    pub shard: Option<Shard>,

    /// Draw a before/after picture of every baked file into DIR (<path>.png).
    #[arg(long, value_name = "DIR", help_heading = "Batch")]
    pub plot: Option<PathBuf>,

    /// Write a JSON report of every file and channel to this file.
    #[arg(long, value_name = "FILE.json", help_heading = "Output")]
    pub report: Option<PathBuf>,

    /// Print nothing but errors; no progress bar.
    #[arg(short, long, conflicts_with = "verbose", help_heading = "Output")]
    pub quiet: bool,

    /// Print a line for every channel.
    #[arg(short, long, help_heading = "Output")]
    pub verbose: bool,
}

/// How the motion is resampled: the flags of `bake` and `plot`, and the keys of arcbake.toml.
#[derive(Debug, Args)]
pub(crate) struct MotionArgs {
    /// Speed curve S(τ) [default: constant].
    ///
    /// One of: constant, ease-in, ease-out, ease-in-out, smoothstep, smootherstep,
    /// trapezoid:A,B (constant acceleration until A, deceleration from B), sine-ramp:A,B
    /// (sinusoidal ramps), cubic-bezier:X1,Y1,X2,Y2 (the CSS timing function), or table:FILE
    /// (a JSON array of [t, s] pairs from [0,0] to [1,1], s never decreasing).
    #[arg(long, value_name = "CURVE", value_parser = parse_speed, help_heading = "Motion")]
    pub speed: Option<String>,

    /// Output keys per second [default: 30].
    ///
    /// Keys go at t0, t0 + 1/N, …, and always one exactly at t1, plus one wherever the motion
    /// reaches a corner of the path.
    #[arg(long, value_name = "N", value_parser = positive, help_heading = "Motion")]
    pub fps: Option<f64>,

    /// Interpolation of the written samplers [default: linear].
    ///
    /// cubic writes CUBICSPLINE samplers whose tangents are the exact derivative of the new
    /// motion, with separate in- and out-tangents at corners.
    #[arg(long, value_name = "KIND", value_enum, help_heading = "Motion")]
    pub interpolation: Option<InterpolationArg>,

    /// New duration in seconds, start time kept [default: keep t0 and t1].
    #[arg(long, value_name = "SECONDS", value_parser = positive, conflicts_with = "velocity",
          help_heading = "Motion")]
    pub duration: Option<f64>,

    /// Mean speed (units/s); the duration becomes length / speed.
    #[arg(long, value_name = "UNITS_PER_SECOND", value_parser = positive, help_heading = "Motion")]
    pub velocity: Option<f64>,

    /// Bake only this animation (name or index); repeatable.
    ///
    /// With --follow, the first one also names the animation the bindings write to (default
    /// follow_path).
    #[arg(long = "animation", value_name = "NAME", help_heading = "Selection")]
    pub animations: Vec<String>,

    /// Bake only channels of this node (name or index); repeatable.
    #[arg(long = "node", value_name = "NAME", help_heading = "Selection")]
    pub nodes: Vec<String>,

    /// Keep the originals; add baked copies named '<name>.baked'.
    #[arg(long, help_heading = "Selection")]
    pub keep_original: bool,

    /// Move MOVER_NODE along the spline of PATH_NODE; repeatable.
    ///
    /// Writes a translation channel for the mover in the animation named by --animation (default
    /// follow_path). --duration, --velocity, --start and --speed, when given, win over the
    /// mover's extras.follow_path; without either, a binding lasts 10 s.
    #[arg(long, value_name = "PATH_NODE=MOVER_NODE", value_parser = parse_follow,
          help_heading = "Spline paths")]
    pub follow: Vec<String>,

    /// Start time of the motion along a spline, seconds [default: 0].
    #[arg(long, value_name = "SECONDS", value_parser = finite, help_heading = "Spline paths")]
    pub start: Option<f64>,

    /// Arc-length accuracy relative to the path length [default: 0.000001].
    #[arg(long, value_name = "A", value_parser = accuracy, help_heading = "Accuracy")]
    pub accuracy: Option<f64>,

    /// Arc-length method: gauss, adaptive or uniform:M [default: gauss].
    ///
    /// gauss: adaptive Gauss–Legendre integration inverted by safeguarded Newton, the only one
    /// that meets --accuracy on every path. adaptive: adaptive forward differencing. uniform:M:
    /// M chords per segment (forward differencing).
    #[arg(long, value_name = "METHOD", value_parser = parse_method, help_heading = "Accuracy")]
    pub method: Option<String>,

    /// Most new animation data a bake may write [default: 4GiB].
    ///
    /// A file that could need more (e.g. long motions at the key rate asked) is refused before
    /// anything is resampled, with the estimate. Sizes: 4GiB, 512MiB, 100MB, or bytes.
    #[arg(long, value_name = "SIZE", help_heading = "Limits")]
    pub max_output: Option<ByteSize>,
}

impl MotionArgs {
    /// The settings these flags set (only the flags given: the rest come from arcbake.toml or
    /// the defaults).
    pub(crate) fn settings(&self) -> Settings {
        let list = |v: &Vec<String>| (!v.is_empty()).then(|| v.clone());
        Settings {
            speed: self.speed.clone(),
            fps: self.fps,
            interpolation: self.interpolation.map(|i| match i {
                InterpolationArg::Linear => "linear".to_string(),
                InterpolationArg::Cubic => "cubic".to_string(),
            }),
            duration: self.duration,
            velocity: self.velocity,
            start: self.start,
            accuracy: self.accuracy,
            method: self.method.clone(),
            keep_original: self.keep_original.then_some(true),
            embed: None,
            animation: list(&self.animations),
            node: list(&self.nodes),
            follow: list(&self.follow),
            allow_outside: None,
            max_output: self.max_output,
        }
    }
}

/// Where a file's URIs may lead: the flag of every command, and the key of arcbake.toml.
#[derive(Debug, Args)]
pub(crate) struct AccessArgs {
    /// Let buffer and image URIs and speed tables reach into DIR too; repeatable.
    ///
    /// Otherwise they must stay inside the file's input root: the folder given for the files
    /// found in it; for a file given by name, the current folder when the file lies under it,
    /// else the file's own folder.
    #[arg(long = "allow-outside", value_name = "DIR", value_parser = folder,
          help_heading = "Input")]
    pub allow_outside: Vec<PathBuf>,
}

impl AccessArgs {
    /// The folders, as the `allow-outside` setting (unset when none is given).
    pub(crate) fn setting(&self) -> Option<Vec<String>> {
        (!self.allow_outside.is_empty()).then(|| {
            self.allow_outside
                .iter()
                .map(|p| p.display().to_string())
                .collect()
        })
    }
}

#[derive(Debug, Args)]
pub(crate) struct CheckArgs {
    /// glTF files (.gltf or .glb) and folders (searched recursively for them).
    #[arg(value_name = "INPUT", required = true)]
    pub inputs: Vec<PathBuf>,

    /// Largest speed deviation allowed, relative to the mean speed.
    ///
    /// For the constant curve this is the coefficient of variation of the speed (standard
    /// deviation over mean, time-weighted); for another curve, the RMS difference from the
    /// speed that curve asks for, over the mean speed.
    #[arg(long, value_name = "CV", default_value_t = DEFAULT_MAX_CV, value_parser = non_negative)]
    pub max_cv: f64,

    /// The speed curve the motions should follow [default: constant, or arcbake.toml's].
    #[arg(long, value_name = "CURVE", value_parser = parse_speed)]
    pub speed: Option<String>,

    /// Settings file for every input [default: arcbake.toml at the root of each input].
    #[arg(long, value_name = "FILE.toml")]
    pub config: Option<PathBuf>,

    /// Files read at once [default: the number of cores].
    #[arg(short, long, value_name = "N", value_parser = clap::value_parser!(u16).range(1..))]
    pub jobs: Option<u16>,

    #[command(flatten)]
    pub access: AccessArgs,

    /// Print JSON (every file and channel) instead of text.
    #[arg(long)]
    pub json: bool,

    /// Print only the failures.
    #[arg(short, long)]
    pub quiet: bool,
}

#[derive(Debug, Args)]
pub(crate) struct PlotArgs {
    /// The glTF file before baking.
    #[arg(value_name = "INPUT")]
    pub input: PathBuf,

    /// The same file after baking [default: INPUT baked now, in memory, with the flags below].
    #[arg(value_name = "BAKED")]
    pub baked: Option<PathBuf>,

    /// The picture: .png or .svg; more pages as FILE-2.png, FILE-3.png, …
    #[arg(short, long, value_name = "FILE")]
    pub output: PathBuf,

    /// Settings file [default: arcbake.toml in INPUT's folder].
    #[arg(long, value_name = "FILE.toml")]
    pub config: Option<PathBuf>,

    #[command(flatten)]
    pub motion: MotionArgs,

    #[command(flatten)]
    pub access: AccessArgs,
}

#[derive(Debug, Args)]
pub(crate) struct InspectArgs {
    /// The glTF file to read (.gltf or .glb).
    #[arg(value_name = "INPUT")]
    pub input: PathBuf,

    #[command(flatten)]
    pub access: AccessArgs,

    /// Print JSON instead of a table.
    #[arg(long)]
    pub json: bool,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub(crate) enum InterpolationArg {
    /// LINEAR samplers.
    Linear,
    /// CUBICSPLINE samplers with tangents from the exact derivative.
    Cubic,
}

/// Checks a `--speed` spec; a `table:FILE` is read later.
fn parse_speed(s: &str) -> Result<String, String> {
    if let Some(file) = s.strip_prefix("table:") {
        if file.is_empty() {
            return Err("table: needs a file, e.g. table:speed.json".into());
        }
        return Ok(s.to_string());
    }
    s.parse::<SpeedCurve>()
        .map(|_| s.to_string())
        .map_err(|e: SpeedError| e.to_string())
}

fn parse_follow(s: &str) -> Result<String, String> {
    s.parse::<FollowSpec>().map(|_| s.to_string())
}

fn parse_method(s: &str) -> Result<String, String> {
    arcbake::parse_method(s).map(|_| s.to_string())
}

fn parse_shard(s: &str) -> Result<Shard, String> {
    s.parse()
}

fn folder(s: &str) -> Result<PathBuf, String> {
    let p = PathBuf::from(s);
    if p.is_dir() {
        Ok(p)
    } else {
        Err(format!("'{s}' is not a folder"))
    }
}

fn finite(s: &str) -> Result<f64, String> {
    match s.parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        _ => Err(format!("expected a number, got {s:?}")),
    }
}

fn non_negative(s: &str) -> Result<f64, String> {
    match s.parse::<f64>() {
        Ok(v) if v.is_finite() && v >= 0.0 => Ok(v),
        _ => Err(format!("expected a number ≥ 0, got {s:?}")),
    }
}

fn positive(s: &str) -> Result<f64, String> {
    match s.parse::<f64>() {
        Ok(v) if v.is_finite() && v > 0.0 => Ok(v),
        _ => Err(format!("expected a positive number, got {s:?}")),
    }
}

fn accuracy(s: &str) -> Result<f64, String> {
    match s.parse::<f64>() {
        Ok(v) if v.is_finite() && v > 0.0 && v < 1.0 => Ok(v),
        _ => Err(format!("expected a number between 0 and 1, got {s:?}")),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::CommandFactory;

    #[test]
    fn verify_cli() {
        Cli::command().debug_assert();
    }

    #[test]
    fn help_lines_fit_in_100_columns() {
        for sub in ["bake", "check", "plot", "inspect"] {
            let help = Cli::command()
                .find_subcommand_mut(sub)
                .expect("the subcommand exists")
                .render_long_help()
                .to_string();
            for line in help.lines() {
                assert!(line.chars().count() <= 100, "{sub}: too long: {line}");
            }
        }
    }

    #[test]
    fn parses_values() {
        assert_eq!(parse_speed("table:x.json").as_deref(), Ok("table:x.json"));
        assert!(parse_speed("table:").is_err());
        assert!(
            parse_speed("zoom")
                .unwrap_err()
                .contains("unknown speed curve")
        );
        assert_eq!(parse_method("uniform:8").as_deref(), Ok("uniform:8"));
        assert!(parse_method("uniform:0").is_err());
        assert!(positive("0").is_err() && positive("nan").is_err() && positive("2.5").is_ok());
        assert!(accuracy("1").is_err() && accuracy("1e-9").is_ok());
    }
}
