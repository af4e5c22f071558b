//! The record of a bake on each sampler it wrote: `extras.arcbake`, a small object saying what
//! made the keys (arcbake's version, the speed curve as its `--speed` text, the key rate, the
//! interpolation, how keys and holds were placed, the time span and the path length), so that
//! `check`, `plot` and `inspect` know the target of a baked file without being told again.

use std::collections::HashMap;

use serde::{Deserialize, Serialize};
use serde_json::Value;

use crate::gltf::Asset;
use crate::gltf::animation::ChannelInfo;
use crate::gltf::sampler;
use crate::math::reparam::{
    DEFAULT_FIT_TOLERANCE, KeyMode, OutputInterpolation, ReparamOptions, Reparameterized,
};
use crate::math::speed::{SpeedCurve, SpeedTable};
use crate::ops::report::VERSION;

/// What `extras.arcbake` of a baked sampler says.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Record {
    /// The arcbake version that baked it.
    pub version: String,
    /// The speed curve as `--speed` takes it (`ease-in-out`, `cubic-bezier:…`); `table` for a
    /// table, whose keys are in [`Record::table`].
    pub speed: String,
    /// The `[τ, S]` keys of a `table` curve.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub table: Option<Vec<[f64; 2]>>,
    /// Keys per second of the grid.
    pub fps: f64,
    /// `linear` or `cubic`, as `--interpolation` takes it.
    pub interpolation: String,
    /// How keys were placed: `grid` (t0, t0 + 1/fps, …, t1, plus corners and refinement) or
    /// `fit` (the fewest within [`Record::tolerance`]).
    pub keys: String,
    /// With `fit`: the tolerance the keys were fitted to, scene units.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tolerance: Option<f64>,
    /// What happened to stationary stretches of the source, as `--holds` takes it: `pin` (each
    /// kept at its times), `keep` (each kept for its duration) or `drop` (passed without
    /// stopping).
    pub holds: String,
    /// How the time span was changed beyond `--duration`/`--velocity`: `none`.
    pub retime: String,
    /// First key time of the baked keys, seconds.
    pub t0: f64,
    /// Last key time of the baked keys, seconds.
    pub t1: f64,
    /// Path length the keys were placed along, scene units (world units for a mover).
    pub length: f64,
}

impl Record {
    /// The record of keys `result` baked with `options`.
    pub(crate) fn of_bake(options: &ReparamOptions, result: &Reparameterized) -> Record {
        let (speed, table) = match &options.speed {
            SpeedCurve::Table(t) => (
                "table".to_string(),
                Some(t.keys().map(|(a, b)| [a, b]).collect()),
            ),
            other => (other.to_string(), None),
        };
        Record {
            version: VERSION.to_string(),
            speed,
            table,
            fps: options.fps,
            interpolation: match options.interpolation {
                OutputInterpolation::Linear => "linear",
                OutputInterpolation::Cubic => "cubic",
            }
            .to_string(),
            keys: match options.keys {
                KeyMode::Grid => "grid",
                KeyMode::Fit => "fit",
            }
            .to_string(),
            tolerance: match options.keys {
                KeyMode::Grid => None,
                KeyMode::Fit => Some(
                    options
                        .tolerance
                        .unwrap_or(DEFAULT_FIT_TOLERANCE * result.length),
                ),
            },
            holds: options.holds.name().to_string(),
            retime: "none".to_string(),
            t0: f64::from(result.track.start()),
            t1: f64::from(result.track.end()),
            length: result.length,
        }
    }

    /// The record as the JSON written into `extras.arcbake`.
    pub(crate) fn to_value(&self) -> Value {
        serde_json::to_value(self).expect("a record serializes")
    }

    /// The record as the compact JSON text written into `extras.arcbake`.
    pub(crate) fn to_text(&self) -> Box<serde_json::value::RawValue> {
        serde_json::value::to_raw_value(self).expect("a record serializes")
    }

    /// The record of the sampler of `channel`, when it has one that reads. For many channels,
    /// [`Records::of`] reads every record in one pass.
    pub fn of(asset: &Asset, channel: &ChannelInfo) -> Option<Record> {
        let v = sampler::record(&asset.doc, channel.animation, channel.sampler)?;
        serde_json::from_value(v).ok()
    }

    /// The speed curve the keys were baked on.
    ///
    /// # Errors
    ///
    /// A message when the text (or the table) does not make a curve.
    pub fn curve(&self) -> Result<SpeedCurve, String> {
        if self.speed == "table" {
            let keys: Vec<(f64, f64)> =
                self.table.iter().flatten().map(|[a, b]| (*a, *b)).collect();
            return SpeedTable::new(&keys)
                .map(SpeedCurve::Table)
                .map_err(|e| e.to_string());
        }
        self.speed
            .parse()
            .map_err(|e: crate::math::speed::SpeedError| e.to_string())
    }
}

/// The records of every baked sampler of an asset (those that read), read in one pass over its
/// animations: what [`Record::of`] gives for each channel, without reading an animation again
/// for each of its channels.
#[derive(Clone, Debug, Default)]
pub struct Records(HashMap<(usize, usize), Record>);

impl Records {
    /// Every record of `asset`'s samplers.
    pub fn of(asset: &Asset) -> Records {
        Records(
            sampler::records(&asset.doc)
                .into_iter()
                .filter_map(|(k, v)| Some((k, serde_json::from_value(v).ok()?)))
                .collect(),
        )
    }

    /// The record of the sampler of `channel`, if it has one that reads.
    pub fn get(&self, channel: &ChannelInfo) -> Option<&Record> {
        self.0.get(&(channel.animation, channel.sampler))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::reparam::reparameterize;
    use crate::math::track::Track;
    use glam::Vec3;

    #[test]
    fn a_record_names_its_curve_and_reads_back() {
        let track = Track::linear(
            vec![0.0, 1.0, 3.0],
            vec![Vec3::ZERO, Vec3::X, Vec3::X * 2.0],
        )
        .unwrap();
        let table = SpeedTable::new(&[(0.0, 0.0), (0.5, 0.2), (1.0, 1.0)]).unwrap();
        for speed in [SpeedCurve::EaseInOut, SpeedCurve::Table(table)] {
            let options = ReparamOptions {
                speed: speed.clone(),
                ..ReparamOptions::default()
            };
            let r = reparameterize(&track, &options).unwrap();
            let record = Record::of_bake(&options, &r);
            assert_eq!((record.t0, record.t1), (0.0, 3.0));
            assert!((record.length - 2.0).abs() < 1e-9);
            let back: Record = serde_json::from_value(record.to_value()).unwrap();
            assert_eq!(back, record);
            assert_eq!(back.curve().unwrap(), speed);
        }
    }
}
