//! Writing resampled motion into animations: the two accessors of a track, and the sampler and
//! channel JSON that point at them. Every operation that writes keys (the bake of channels, the
//! bake of movers along splines) writes them here, so they write alike.

use std::collections::HashMap;

use serde_json::Value;
use serde_json::value::RawValue;

use super::document::{Document, members};
use super::edit::NewAccessor;
use super::json;
use crate::math::retime::Keys;
use crate::math::track::{Interpolation, Track};

/// The input (times) and output (values; for CUBICSPLINE in-tangent, value and out-tangent per
/// key) accessors of `track`, encoded.
pub(crate) fn accessors(track: &Track) -> [NewAccessor; 2] {
    let outputs = if track.interpolation() == Interpolation::CubicSpline {
        let (a, v, b) = (track.in_tangents(), track.values(), track.out_tangents());
        NewAccessor::vec3s((0..3 * track.len()).map(|i| [a, v, b][i % 3][i / 3]))
    } else {
        NewAccessor::vec3s(track.values().iter().copied())
    };
    [NewAccessor::times(track.times()), outputs]
}

/// The input and output accessors of re-timed `keys` whose output accessor was of `kind`
/// (`SCALAR`, `VEC2`, `VEC3` or `VEC4`; weights are `SCALAR`, several per key).
pub(crate) fn keys_accessors(keys: &Keys, kind: &str) -> [NewAccessor; 2] {
    let kind: &'static str = match kind {
        "VEC2" => "VEC2",
        "VEC3" => "VEC3",
        "VEC4" => "VEC4",
        _ => "SCALAR",
    };
    let components = match kind {
        "VEC2" => 2,
        "VEC3" => 3,
        "VEC4" => 4,
        _ => 1,
    };
    [
        NewAccessor::times(&keys.times),
        NewAccessor::floats(kind, keys.outputs.len() / components, &keys.outputs),
    ]
}

/// Points `sampler` at the accessors `input` and `output`, read with `interpolation`, keeping
/// the rest of its JSON and the place of every key.
///
/// `interpolation` is written only when it is not LINEAR (glTF's default) or the sampler already
/// names one: a LINEAR sampler that did not say so stays without it, so a file baked again is
/// the same file.
pub(crate) fn point(
    sampler: &mut Value,
    input: usize,
    output: usize,
    interpolation: Interpolation,
) {
    json::set(sampler, "input", Value::from(input as u64));
    json::set(sampler, "output", Value::from(output as u64));
    if sampler.get("interpolation").is_some() || interpolation != Interpolation::Linear {
        json::set(
            sampler,
            "interpolation",
            Value::from(interpolation.as_gltf()),
        );
    }
}

/// A new sampler of the accessors `input` and `output`, as [`point`] writes it.
pub(crate) fn new(input: usize, output: usize, interpolation: Interpolation) -> Value {
    let mut sampler = json::object([]);
    point(&mut sampler, input, output, interpolation);
    sampler
}

/// The key of a sampler's `extras` that holds the record of the bake that wrote it.
pub(crate) const RECORD: &str = "arcbake";

/// Sets the record of the bake on `sampler` (`extras.arcbake`), replacing one that is there and
/// keeping the rest of its `extras`; `None` removes a record (keys baked without one are not
/// described by the old one), and `extras` with it when nothing else is in it. `extras` that
/// is not an object is left as it is, without a record.
pub(crate) fn set_record(sampler: &mut Value, record: Option<Value>) {
    match record {
        Some(r) => {
            if sampler.get("extras").is_none() {
                json::set(sampler, "extras", json::object([]));
            }
            if let Some(extras) = sampler.get_mut("extras").filter(|e| e.is_object()) {
                json::set(extras, RECORD, r);
            }
        }
        None => {
            let Some(extras) = sampler.get_mut("extras") else {
                return;
            };
            if extras.get(RECORD).is_none() {
                return;
            }
            json::remove(extras, RECORD);
            if extras.as_object().is_some_and(serde_json::Map::is_empty) {
                json::remove(sampler, "extras");
            }
        }
    }
}

/// The record of the bake on sampler `sampler` of animation `animation` (`extras.arcbake`),
/// if it has one. Only that sampler is parsed.
pub(crate) fn record(doc: &Document, animation: usize, sampler: usize) -> Option<Value> {
    let mut found = None;
    each_sampler_text(doc, animation, |s, text| {
        if s == sampler {
            found = record_in(text);
        }
    });
    found
}

/// The records of the bakes on the samplers of every animation (`extras.arcbake`), by
/// `(animation, sampler)`: each sampler parsed alone, and only one whose text may hold a
/// record, so that reading them all costs one pass over the animations' text.
pub(crate) fn records(doc: &Document) -> HashMap<(usize, usize), Value> {
    let mut out = HashMap::new();
    for a in 0..doc.len("animations") {
        each_sampler_text(doc, a, |s, text| {
            if let Some(r) = record_in(text) {
                out.insert((a, s), r);
            }
        });
    }
    out
}

/// Calls `f` with the index and JSON text of every sampler of animation `animation`.
fn each_sampler_text(doc: &Document, animation: usize, mut f: impl FnMut(usize, &str)) {
    let Some(text) = doc.element_text("animations", animation) else {
        return;
    };
    let Some(samplers) = members(&text).and_then(|m| m.into_iter().find(|(k, _)| k == "samplers"))
    else {
        return;
    };
    let list: Vec<&RawValue> = serde_json::from_str(samplers.1.get()).unwrap_or_default();
    for (s, raw) in list.iter().enumerate() {
        f(s, raw.get());
    }
}

/// The record in a sampler's JSON text, if it has one.
fn record_in(text: &str) -> Option<Value> {
    // A record's key appears in the text (perhaps escaped); most samplers have none.
    if !text.contains(RECORD) && !text.contains('\\') {
        return None;
    }
    let sampler: Value = serde_json::from_str(text).ok()?;
    sampler.get("extras")?.get(RECORD).cloned()
}

/// A new channel that turns `node` (its `rotation`) with the animation's sampler `sampler`.
pub(crate) fn rotation_channel(sampler: usize, node: usize) -> Value {
    let mut c = translation_channel(sampler, node);
    json::set(&mut c["target"], "path", Value::from("rotation"));
    c
}

/// A new channel that moves `node`'s translation with the animation's sampler `sampler`.
pub(crate) fn translation_channel(sampler: usize, node: usize) -> Value {
    json::object([
        ("sampler", Value::from(sampler as u64)),
        (
            "target",
            json::object([
                ("node", Value::from(node as u64)),
                ("path", Value::from("translation")),
            ]),
        ),
    ])
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3;
    use serde_json::json;

    #[test]
    fn interpolation_is_written_when_it_is_not_the_default_or_was_there() {
        assert_eq!(
            new(4, 5, Interpolation::Linear),
            json!({ "input": 4, "output": 5 })
        );
        assert_eq!(
            new(4, 5, Interpolation::CubicSpline).to_string(),
            r#"{"input":4,"output":5,"interpolation":"CUBICSPLINE"}"#
        );
        // A sampler that names its interpolation keeps naming it, in its place.
        let mut s = json!({ "interpolation": "CUBICSPLINE", "input": 0, "output": 1, "extras": 7 });
        point(&mut s, 2, 3, Interpolation::Linear);
        assert_eq!(
            s.to_string(),
            r#"{"interpolation":"LINEAR","input":2,"output":3,"extras":7}"#
        );
        let mut s = json!({ "input": 0, "output": 1 });
        point(&mut s, 2, 3, Interpolation::Linear);
        assert_eq!(s, json!({ "input": 2, "output": 3 }), "still the default");
    }

    #[test]
    fn cubic_outputs_are_in_tangent_value_out_tangent_per_key() {
        let track = Track::cubic(
            vec![0.0, 1.0],
            vec![Vec3::ZERO, Vec3::X],
            vec![Vec3::Y, Vec3::Z],
            vec![Vec3::NEG_Y, Vec3::NEG_Z],
        )
        .unwrap();
        let [times, values] = accessors(&track);
        assert_eq!((times.count, values.count), (2, 6));
        assert_eq!(times.bounds, Some((0.0, 1.0)));
        let floats: Vec<f32> = values
            .bytes
            .chunks_exact(4)
            .map(|b| f32::from_le_bytes([b[0], b[1], b[2], b[3]]))
            .collect();
        #[rustfmt::skip]
        let expected = [
            0.0, 1.0, 0.0,   0.0, 0.0, 0.0,   0.0, -1.0, 0.0,
            0.0, 0.0, 1.0,   1.0, 0.0, 0.0,   0.0, 0.0, -1.0,
        ];
        assert_eq!(floats, expected);
        assert_eq!(
            channel_json(),
            json!({ "sampler": 1, "target": { "node": 2, "path": "translation" } })
        );
    }

    #[test]
    fn a_record_joins_the_extras_and_replaces_an_old_one() {
        let mut s = json!({ "input": 0, "output": 1, "extras": { "author": "x", "arcbake": 1 } });
        set_record(&mut s, Some(json!({ "speed": "constant" })));
        assert_eq!(
            s["extras"],
            json!({ "author": "x", "arcbake": { "speed": "constant" } })
        );
        set_record(&mut s, None);
        assert_eq!(s["extras"], json!({ "author": "x" }));
        let mut s = json!({ "input": 0, "output": 1 });
        set_record(&mut s, Some(json!(2)));
        set_record(&mut s, None);
        assert_eq!(s, json!({ "input": 0, "output": 1 }), "nothing left behind");
        let mut s = json!({ "input": 0, "output": 1, "extras": "note" });
        set_record(&mut s, Some(json!(2)));
        assert_eq!(s["extras"], "note", "extras that is not an object is kept");
    }

    fn channel_json() -> Value {
        translation_channel(1, 2)
    }
}
