//! Bake settings as layers: library defaults, then `arcbake.toml` (its defaults, then every rule
//! whose glob matches the file), then the command line. A later layer wins field by field.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::error::ErrorKind;
use crate::gltf::SaveOptions;
use crate::gltf::access::Access;
use crate::gltf::speed_table::read_speed;
use crate::math::arclen::Method;
use crate::math::reparam::{OutputInterpolation, Timing};
use crate::math::speed::SpeedCurve;
use crate::ops::bake::BakeOptions;
use crate::ops::follow::{FollowOverrides, FollowSpec};
use crate::size::ByteSize;
use crate::text::short_number as short;

/// One layer of settings; `None` leaves the field to the layers below.
///
/// The field names are the command line's flags (and `arcbake.toml`'s keys).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, rename_all = "kebab-case")]
pub struct Settings {
    /// `--speed`: a speed curve spec (`table:FILE` paths already resolved).
    pub speed: Option<String>,
    /// `--fps`.
    pub fps: Option<f64>,
    /// `--interpolation`: `linear` or `cubic`.
    pub interpolation: Option<String>,
    /// `--duration`, seconds.
    pub duration: Option<f64>,
    /// `--velocity`, units per second.
    pub velocity: Option<f64>,
    /// `--start`, seconds (motions along splines).
    pub start: Option<f64>,
    /// `--accuracy`.
    pub accuracy: Option<f64>,
    /// `--method`: `gauss`, `adaptive` or `uniform:M`.
    pub method: Option<String>,
    /// `--keep-original`.
    pub keep_original: Option<bool>,
    /// `--embed`.
    pub embed: Option<bool>,
    /// `--animation` filters.
    pub animation: Option<Vec<String>>,
    /// `--node` filters.
    pub node: Option<Vec<String>>,
    /// `--follow PATH=MOVER` bindings.
    pub follow: Option<Vec<String>>,
    /// `--allow-outside`: folders a file's URIs and speed tables may reach besides its input
    /// root (already resolved); the folders of every layer add up.
    pub allow_outside: Option<Vec<String>>,
    /// `--max-output`: most bytes of new animation data a bake may write.
    pub max_output: Option<ByteSize>,
}

impl Settings {
    /// `self` with every field `over` sets replaced by `over`'s.
    pub fn then(&self, over: &Settings) -> Settings {
        fn pick<T: Clone>(a: &Option<T>, b: &Option<T>) -> Option<T> {
            b.clone().or_else(|| a.clone())
        }
        // Duration and velocity are one choice: whichever the later layer makes wins.
        let (duration, velocity) = if over.duration.is_some() || over.velocity.is_some() {
            (over.duration, over.velocity)
        } else {
            (self.duration, self.velocity)
        };
        Settings {
            speed: pick(&self.speed, &over.speed),
            fps: pick(&self.fps, &over.fps),
            interpolation: pick(&self.interpolation, &over.interpolation),
            duration,
            velocity,
            start: pick(&self.start, &over.start),
            accuracy: pick(&self.accuracy, &over.accuracy),
            method: pick(&self.method, &over.method),
            keep_original: pick(&self.keep_original, &over.keep_original),
            embed: pick(&self.embed, &over.embed),
            animation: pick(&self.animation, &over.animation),
            node: pick(&self.node, &over.node),
            follow: pick(&self.follow, &over.follow),
            allow_outside: match (&self.allow_outside, &over.allow_outside) {
                (Some(a), Some(b)) => {
                    let mut all = a.clone();
                    all.extend(b.iter().filter(|f| !a.contains(f)).cloned());
                    Some(all)
                }
                (a, b) => pick(a, b),
            },
            max_output: pick(&self.max_output, &over.max_output),
        }
    }

    /// These settings with the library's default written into every unset field (`duration`,
    /// `velocity` and `start` stay unset: keep the source's timing), as reports show them.
    pub fn with_defaults(&self) -> Settings {
        let defaults = Settings {
            speed: Some("constant".into()),
            fps: Some(crate::math::reparam::DEFAULT_FPS),
            interpolation: Some("linear".into()),
            duration: None,
            velocity: None,
            start: None,
            accuracy: Some(crate::math::arclen::DEFAULT_ACCURACY),
            method: Some("gauss".into()),
            keep_original: Some(false),
            embed: Some(false),
            animation: Some(Vec::new()),
            node: Some(Vec::new()),
            follow: Some(Vec::new()),
            allow_outside: Some(Vec::new()),
            max_output: Some(ByteSize(crate::ops::estimate::DEFAULT_MAX_OUTPUT)),
        };
        defaults.then(self)
    }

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
        for f in self.allowed_folders() {
            if !f.is_dir() {
                return Err(format!("allow-outside '{}' is not a folder", f.display()));
            }
        }
        if let Some(file) = self.speed.as_deref().and_then(|s| s.strip_prefix("table:")) {
            let access = access.clone().allow(self.allowed_folders());
            access
                .resolve(Path::new(file))
                .map_err(|e| format!("speed table '{file}' {e}"))?;
        }
        Ok(())
    }

    /// The bake and save options these settings mean (library defaults where unset).
    ///
    /// # Errors
    ///
    /// A message naming the setting that is out of range or does not parse, or the speed table
    /// that cannot be read.
    pub fn options(&self) -> Result<(BakeOptions, SaveOptions), ErrorKind> {
        self.options_checked()
            .map_err(|problem| ErrorKind::Setting {
                name: String::new(),
                problem,
            })
    }

    fn options_checked(&self) -> Result<(BakeOptions, SaveOptions), String> {
        let mut bake = BakeOptions::default();
        let r = &mut bake.reparam;
        let speed = match &self.speed {
            None => None,
            Some(spec) => Some(parse_speed(spec)?),
        };
        if let Some(s) = &speed {
            r.speed = s.clone();
        }
        if let Some(fps) = self.fps {
            if !(fps.is_finite() && fps > 0.0) {
                return Err(format!("fps must be positive, found {}", short(fps)));
            }
            r.fps = fps;
        }
        if let Some(i) = &self.interpolation {
            r.interpolation = match i.as_str() {
                "linear" => OutputInterpolation::Linear,
                "cubic" => OutputInterpolation::Cubic,
                other => {
                    return Err(format!(
                        "interpolation must be linear or cubic, found {other:?}"
                    ));
                }
            };
        }
        for (name, v) in [("duration", self.duration), ("velocity", self.velocity)] {
            if let Some(v) = v {
                if !(v.is_finite() && v > 0.0) {
                    return Err(format!("{name} must be positive, found {}", short(v)));
                }
            }
        }
        r.timing = match (self.duration, self.velocity) {
            (Some(d), _) => Timing::Duration(d),
            (_, Some(v)) => Timing::Velocity(v),
            _ => Timing::Keep,
        };
        if let Some(a) = self.accuracy {
            if !(a.is_finite() && a > 0.0 && a < 1.0) {
                return Err(format!(
                    "accuracy must be between 0 and 1, found {}",
                    short(a)
                ));
            }
            r.accuracy = a;
        }
        if let Some(m) = &self.method {
            r.method = parse_method(m)?;
        }
        if let Some(s) = self.start {
            if !s.is_finite() {
                return Err(format!("start must be a number, found {}", short(s)));
            }
        }
        bake.keep_original = self.keep_original.unwrap_or(false);
        bake.max_output = self.max_output.map(|b| b.0);
        bake.animations = self.animation.clone().unwrap_or_default();
        bake.nodes = self.node.clone().unwrap_or_default();
        bake.follow = self
            .follow
            .iter()
            .flatten()
            .map(|f| f.parse::<FollowSpec>())
            .collect::<Result<_, _>>()?;
        bake.follow_overrides = FollowOverrides {
            duration: self.duration,
            velocity: self.velocity,
            start: self.start,
            speed,
            animation: if bake.follow.is_empty() {
                None
            } else {
                bake.animations.first().cloned()
            },
        };
        let save = SaveOptions {
            embed: self.embed.unwrap_or(false),
        };
        Ok((bake, save))
    }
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
}
