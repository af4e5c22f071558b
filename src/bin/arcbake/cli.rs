//! Command-line arguments. Doc comments are the `--help` text; the settings' flags come from the
//! library's declaration of each setting ([`flags`]), defaults included.

use std::path::PathBuf;

use arcbake::{DEFAULT_BEADS, DEFAULT_MAX_CV, DEFAULT_THREE_URL, MAX_BEADS, Settings, Shard};
use clap::{ArgGroup, Args, Parser, Subcommand};

use crate::flags::{self, SettingFlags};

/// The five commands a user needs first, under `arcbake --help`.
pub(crate) const EXAMPLES: &str = "\
Examples:
  arcbake inspect in.glb                  motion paths: keys, times, length, speed
  arcbake bake in.glb -o out.glb          constant speed, same path, same time
  arcbake bake in.glb -o out.glb --speed ease-in-out --duration 8
  arcbake bake assets/ --out-dir baked/   a whole tree, in parallel
  arcbake check baked/                    exit 1 if any motion is not at constant speed

Shell completions: arcbake completions bash|zsh|fish|powershell";

/// Bake glTF translation animation to arc-length parameterized motion.
///
/// Reads a glTF 2.0 file (.gltf with .bin or data URIs, or .glb), resamples every translation
/// channel so that it moves along the same path in the same time at constant speed (or on the
/// speed curve you choose), and writes the file back with everything else as it was.
#[derive(Debug, Parser)]
#[command(name = "arcbake", version, about, long_about, max_term_width = 100,
          after_help = EXAMPLES)]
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
    /// Write one glTF file that plays a file before and after baking side by side, with beads
    /// along the paths, and a web page that plays it.
    Compare(Box<CompareArgs>),
    /// List the motion paths of files: keys, times, length and speed.
    Inspect(InspectArgs),
    /// Print a completion script for a shell.
    ///
    /// bash: `arcbake completions bash > ~/.local/share/bash-completion/completions/arcbake`;
    /// zsh: into a folder of your $fpath as `_arcbake`; fish: `~/.config/fish/completions/
    /// arcbake.fish`; PowerShell: `arcbake completions powershell | Out-String | Invoke-Expression`
    /// in your profile.
    Completions(CompletionsArgs),
}

#[derive(Debug, Args)]
pub(crate) struct CompletionsArgs {
    /// The shell.
    #[arg(value_name = "SHELL")]
    pub shell: clap_complete::Shell,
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
    #[arg(short, long, value_name = "PATH", value_parser = scene_file, help_heading = "Output")]
    pub output: Option<PathBuf>,

    /// Write every input under DIR, mirroring its path below the input folder it is in.
    #[arg(long, value_name = "DIR", help_heading = "Output")]
    pub out_dir: Option<PathBuf>,

    /// Replace every input (atomically: a file is either the old or the new one).
    #[arg(long, help_heading = "Output")]
    pub in_place: bool,

    #[command(flatten)]
    pub settings: SettingFlags<flags::Bake>,

    /// Files baked at once [default: the number of cores].
    #[arg(short, long, value_name = "N", value_parser = clap::value_parser!(u16).range(1..),
          allow_negative_numbers = true, help_heading = "Batch")]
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
    #[arg(long, value_name = "CV", default_value_t = DEFAULT_MAX_CV, value_parser = non_negative,
          allow_negative_numbers = true)]
    pub max_cv: f64,

    /// The speed curve the motions should follow [default: constant, or arcbake.toml's].
    #[arg(long, value_name = "CURVE", value_parser = speed)]
    pub speed: Option<String>,

    /// Settings file for every input [default: arcbake.toml at the root of each input].
    #[arg(long, value_name = "FILE.toml")]
    pub config: Option<PathBuf>,

    /// Files read at once [default: the number of cores].
    #[arg(short, long, value_name = "N", value_parser = clap::value_parser!(u16).range(1..),
          allow_negative_numbers = true)]
    pub jobs: Option<u16>,

    #[command(flatten)]
    pub settings: SettingFlags<flags::Input>,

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
    #[arg(short, long, value_name = "FILE", value_parser = picture)]
    pub output: PathBuf,

    /// Settings file [default: arcbake.toml in INPUT's folder].
    #[arg(long, value_name = "FILE.toml")]
    pub config: Option<PathBuf>,

    #[command(flatten)]
    pub settings: SettingFlags<flags::Plot>,
}

#[derive(Debug, Args)]
pub(crate) struct CompareArgs {
    /// The glTF file before baking.
    #[arg(value_name = "INPUT")]
    pub input: PathBuf,

    /// The same file after baking [default: INPUT baked now, in memory, with the flags below].
    #[arg(value_name = "BAKED")]
    pub baked: Option<PathBuf>,

    /// The comparison: .glb, or .gltf with a <stem>.bin sidecar.
    ///
    /// Each scene root with baked motion twice, '<name> (before)' and '<name> (after)', one
    /// animation 'compare' that plays both, and beads along every baked path.
    #[arg(short, long, value_name = "FILE.glb", value_parser = scene_file, help_heading = "Output")]
    pub output: PathBuf,

    /// Where the (after) copies go relative to the (before) ones, in world units [default:
    /// sideways (+X) by the scene's width plus a fifth].
    #[arg(long, value_name = "X,Y,Z", value_parser = parse_offset, allow_hyphen_values = true,
          help_heading = "Output")]
    pub offset: Option<[f64; 3]>,

    /// Beads along each path, at equal steps of time, coloured by speed; 0 for none.
    #[arg(long, value_name = "N", default_value_t = DEFAULT_BEADS, value_parser = beads,
          allow_negative_numbers = true, help_heading = "Output")]
    pub beads: usize,

    /// Also write a web page that plays the comparison with three.js, with speed graphs.
    ///
    /// It loads the comparison by a URL relative to the page, so keep the two together.
    #[arg(long, value_name = "FILE.html", value_parser = page, help_heading = "Output")]
    pub html: Option<PathBuf>,

    /// The folder the page loads three.js from (build/ and examples/jsm/ below it).
    #[arg(long, value_name = "URL", default_value = DEFAULT_THREE_URL, requires = "html",
          help_heading = "Output")]
    pub three_url: String,

    /// Settings file [default: arcbake.toml in INPUT's folder].
    #[arg(long, value_name = "FILE.toml")]
    pub config: Option<PathBuf>,

    #[command(flatten)]
    pub settings: SettingFlags<flags::Plot>,
}

#[derive(Debug, Args)]
pub(crate) struct InspectArgs {
    /// glTF files (.gltf or .glb) and folders (searched recursively for them).
    #[arg(value_name = "INPUT", required = true)]
    pub inputs: Vec<PathBuf>,

    #[command(flatten)]
    pub settings: SettingFlags<flags::Input>,

    /// Print JSON instead of a table.
    #[arg(long)]
    pub json: bool,
}

/// `X,Y,Z`: three finite numbers.
fn parse_offset(s: &str) -> Result<[f64; 3], String> {
    let parts: Vec<Option<f64>> = s
        .split(',')
        .map(|p| p.trim().parse::<f64>().ok().filter(|v| v.is_finite()))
        .collect();
    match parts.as_slice() {
        [Some(x), Some(y), Some(z)] => Ok([*x, *y, *z]),
        _ => Err(format!("expected three numbers X,Y,Z, got {s:?}")),
    }
}

/// A bead count from 0 to [`MAX_BEADS`].
fn beads(s: &str) -> Result<usize, String> {
    match s.parse::<usize>() {
        Ok(n) if n <= MAX_BEADS => Ok(n),
        _ => Err(format!(
            "expected a whole number from 0 to {MAX_BEADS}, got {s:?}"
        )),
    }
}

/// A `--speed` value, checked as the library checks the setting (a `table:FILE` is read later).
fn speed(s: &str) -> Result<String, String> {
    Settings::default()
        .set_flag("speed", s)
        .map(|()| s.to_string())
}

/// A file name ending in one of `extensions` (lower case; the name in any case), else a
/// message naming `what` it is.
fn ending_in(s: &str, what: &str, extensions: &[&str]) -> Result<PathBuf, String> {
    let path = PathBuf::from(s);
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    if ext.as_deref().is_some_and(|e| extensions.contains(&e)) {
        return Ok(path);
    }
    let names: Vec<String> = extensions.iter().map(|e| format!(".{e}")).collect();
    Err(format!(
        "{what} must end in {}, got {s:?}",
        names.join(" or ")
    ))
}

/// A picture's file name: it ends in `.png` or `.svg` (any case).
fn picture(s: &str) -> Result<PathBuf, String> {
    ending_in(s, "a picture", &["png", "svg"])
}

/// A glTF file to write: it ends in `.gltf` or `.glb` (any case), which picks the format.
fn scene_file(s: &str) -> Result<PathBuf, String> {
    ending_in(s, "the output", &["gltf", "glb"])
}

/// A web page to write: it ends in `.html` or `.htm` (any case).
fn page(s: &str) -> Result<PathBuf, String> {
    ending_in(s, "the page", &["html", "htm"])
}

fn parse_shard(s: &str) -> Result<Shard, String> {
    s.parse()
}

fn non_negative(s: &str) -> Result<f64, String> {
    match s.parse::<f64>() {
        Ok(v) if v.is_finite() && v >= 0.0 => Ok(v),
        _ => Err(format!("expected a number ≥ 0, got {s:?}")),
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
        assert_eq!(speed("table:x.json").as_deref(), Ok("table:x.json"));
        assert!(speed("table:").is_err());
        assert!(speed("zoom").unwrap_err().contains("unknown speed curve"));
        assert!(non_negative("-1").is_err() && non_negative("0").is_ok());
        assert!("2/3".parse::<Shard>().is_ok());
    }
}
