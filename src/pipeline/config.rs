//! `arcbake.toml`: default settings for a folder of assets, and overrides for files matching
//! globs.
//!
//! ```toml
//! speed = "ease-in-out"        # defaults for every file under this folder
//! fps = 30
//!
//! [[rule]]                     # later rules win over earlier ones
//! glob = "vehicles/**"
//! speed = "constant"
//! fps = 60
//! ```
//!
//! Keys are the settings' flags ([`Settings::flags`]: `speed`, `fps`, `interpolation`, …);
//! globs match the file's path below the input folder it was found in, with `/` separators (`*`
//! within a folder, `**` across folders). `table:FILE` speed curves and `allow-outside` folders
//! are relative to the config's folder; a table must lie inside the config's input root or a
//! folder allowed. Unknown keys are an error that gives the line.

use std::ops::Range;
use std::path::{Path, PathBuf};

use globset::{Glob, GlobMatcher};
use serde::Deserialize;

use crate::error::{Error, ErrorKind};
use crate::gltf::access::{self, Access};
use crate::pipeline::settings::{Settings, config_struct, parse_speed};

/// The file name looked for at the root of the inputs.
pub const CONFIG_FILE: &str = "arcbake.toml";

config_struct!(FileSettings {
    #[serde(default)]
    rule: Vec<RuleSettings>,
});
config_struct!(RuleSettings { glob: String });

/// A loaded `arcbake.toml`.
#[derive(Debug, Clone)]
pub struct Config {
    /// The file it was read from.
    pub path: PathBuf,
    /// Its folder: `table:` paths are relative to it.
    pub root: PathBuf,
    defaults: Settings,
    rules: Vec<(String, GlobMatcher, Settings)>,
}

impl Config {
    /// Reads `path`, with the root of a file given by name ([`Access::for_file`]) for its
    /// speed tables.
    ///
    /// # Errors
    ///
    /// As [`Config::load_in`].
    pub fn load(path: &Path) -> Result<Config, Error> {
        Config::load_in(path, &Access::for_file(path))
    }

    /// Reads `path` (a regular file), whose `table:` speed curves must lead inside `access`'s
    /// folders or the config's own `allow-outside` folders.
    ///
    /// # Errors
    ///
    /// An [`Error`] naming the file: [`ErrorKind::Read`] when it cannot be read, else
    /// [`ErrorKind::Config`] with the line and column of a syntax error, an unknown key, a
    /// value out of range, an `allow-outside` entry that is not a folder, or a speed table
    /// outside the folders allowed or invalid; or the glob that does not parse.
    pub fn load_in(path: &Path, access: &Access) -> Result<Config, Error> {
        let fail = |message: String| Error::new(path, ErrorKind::Config(message));
        let text =
            access::read_regular_text(path).map_err(|e| Error::new(path, ErrorKind::Read(e)))?;
        let file: FileSettings =
            toml::from_str(&text).map_err(|e| fail(e.to_string().trim_end().to_string()))?;
        let root = path
            .parent()
            .map_or_else(|| PathBuf::from("."), Path::to_path_buf);
        let mut rules = Vec::new();
        for r in &file.rule {
            let matcher = Glob::new(&r.glob)
                .map_err(|e| fail(format!("rule glob {:?}: {e}", r.glob)))?
                .compile_matcher();
            rules.push((r.glob.clone(), matcher, r.settings().resolve_paths(&root)));
        }
        let defaults = file.settings().resolve_paths(&root);
        let layers: Vec<&Settings> = std::iter::once(&defaults)
            .chain(rules.iter().map(|r| &r.2))
            .collect();
        // Each value checked here, once, with its place in the file (not once per input).
        // Layer 0 is the file's defaults, layer i its rule i - 1.
        let at = |layer: usize, name: &str, problem: String| {
            let span = match layer {
                0 => file.span_of(name),
                i => file.rule[i - 1].span_of(name),
            };
            fail(format!("{}{problem}", place(&text, span)))
        };
        for (i, s) in layers.iter().enumerate() {
            if let Err(ErrorKind::Setting { name, problem }) = s.check() {
                return Err(at(i, &name, problem));
            }
        }
        let allowed = access.clone().allow(
            std::iter::once(&defaults)
                .chain(rules.iter().map(|r| &r.2))
                .flat_map(Settings::allowed_folders)
                .filter(|f| f.is_dir()),
        );
        for (i, s) in layers.iter().enumerate() {
            s.check_paths(&allowed).map_err(|problem| {
                let key = if problem.starts_with("speed table") {
                    "speed"
                } else {
                    "allow-outside"
                };
                at(i, key, problem)
            })?;
            if let Some(spec) = s.speed.as_deref().filter(|s| s.starts_with("table:")) {
                parse_speed(spec).map_err(|problem| at(i, "speed", problem))?;
            }
        }
        Ok(Config {
            path: path.to_path_buf(),
            defaults,
            rules,
            root,
        })
    }

    /// The settings for the file at `relative` (its path below the input folder it was found
    /// in): the defaults, then every rule whose glob matches that path, in order.
    pub fn settings_for(&self, relative: &Path) -> Settings {
        let text = crate::gltf::uri::slash_path(relative);
        self.rules
            .iter()
            .filter(|(_, m, _)| m.is_match(&text))
            .fold(self.defaults.clone(), |acc, (_, _, s)| acc.then(s))
    }
}

/// `line L, column C: ` of the byte `span.start` of `text` (both from 1), or nothing.
fn place(text: &str, span: Option<Range<usize>>) -> String {
    let Some(start) = span.map(|s| s.start).filter(|s| *s <= text.len()) else {
        return String::new();
    };
    let before = text.get(..start).unwrap_or(text);
    let line = before.matches('\n').count() + 1;
    let column = before.rsplit('\n').next().unwrap_or("").chars().count() + 1;
    format!("line {line}, column {column}: ")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rules_apply_in_order_and_unknown_keys_give_the_line() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join(CONFIG_FILE);
        std::fs::write(
            &path,
            "speed = \"ease-in\"\nfps = 24\n\n[[rule]]\nglob = \"vehicles/**\"\nfps = 60\n\n[[rule]]\nglob = \"**/*.glb\"\nspeed = \"constant\"\n",
        )
        .unwrap();
        let c = Config::load(&path).unwrap();
        let car = c.settings_for(Path::new("vehicles/cars/car.glb"));
        assert_eq!(
            (car.speed.as_deref(), car.fps),
            (Some("constant"), Some(60.0))
        );
        let tree = c.settings_for(Path::new("props/tree.gltf"));
        assert_eq!(
            (tree.speed.as_deref(), tree.fps),
            (Some("ease-in"), Some(24.0))
        );

        std::fs::write(
            &path,
            "fps = 30\n\n[[rule]]\nglob = \"a/**\"\ndurration = 3\n",
        )
        .unwrap();
        let err = Config::load(&path).unwrap_err().to_string();
        assert!(err.contains("line 5"), "{err}");
        assert!(err.contains("durration"), "{err}");
    }
}
