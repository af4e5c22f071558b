//! Small helpers over the glTF document kept as a `serde_json::Value`.

use glam::DVec3;
use serde_json::{Map, Number, Value};

/// Mutable `doc[key][index]`.
pub(crate) fn item_mut<'a>(doc: &'a mut Value, key: &str, index: usize) -> Option<&'a mut Value> {
    doc.get_mut(key)?.as_array_mut()?.get_mut(index)
}

/// `doc[key]` as a slice (empty when absent or not an array).
pub(crate) fn array<'a>(doc: &'a Value, key: &str) -> &'a [Value] {
    doc.get(key)
        .and_then(Value::as_array)
        .map(Vec::as_slice)
        .unwrap_or(&[])
}

/// `doc[key]` as a mutable array, created empty if absent.
pub(crate) fn array_mut<'a>(doc: &'a mut Value, key: &str) -> &'a mut Vec<Value> {
    let map = doc.as_object_mut().expect("a glTF document is an object");
    if !map.get(key).is_some_and(Value::is_array) {
        map.insert(key.to_string(), Value::Array(Vec::new()));
    }
    map.get_mut(key)
        .and_then(Value::as_array_mut)
        .expect("just ensured an array")
}

/// A non-negative integer field.
pub(crate) fn u64_field(v: &Value, key: &str) -> Option<u64> {
    v.get(key)?.as_u64()
}

/// A value that is an index (a non-negative integer that fits `usize`).
pub(crate) fn index_field_of(v: &Value) -> Option<usize> {
    v.as_u64().and_then(|i| usize::try_from(i).ok())
}

/// An index field (a non-negative integer that fits `usize`).
pub(crate) fn index_field(v: &Value, key: &str) -> Option<usize> {
    u64_field(v, key).and_then(|i| usize::try_from(i).ok())
}

/// A JSON number for an `f32`, written with the shortest text that reads back as the same
/// `f32` (so `min`/`max` match the stored values exactly).
pub(crate) fn f32_number(v: f32) -> Value {
    let text = format!("{v}");
    text.parse::<Number>()
        .map(Value::Number)
        .unwrap_or_else(|_| Value::from(f64::from(v)))
}

/// Sets `obj[key] = value`, keeping the key's position if it exists.
pub(crate) fn set(obj: &mut Value, key: &str, value: Value) {
    if let Some(map) = obj.as_object_mut() {
        if let Some(slot) = map.get_mut(key) {
            *slot = value;
        } else {
            map.insert(key.to_string(), value);
        }
    }
}

/// Removes `obj[key]`, keeping the order of the other keys.
pub(crate) fn remove(obj: &mut Value, key: &str) {
    if let Some(map) = obj.as_object_mut() {
        map.shift_remove(key);
    }
}

/// An `[x, y, z]` of finite numbers.
pub(crate) fn vec3(v: &Value) -> Option<DVec3> {
    let a = v.as_array().filter(|a| a.len() == 3)?;
    let f = |i: usize| a[i].as_f64().filter(|x| x.is_finite());
    Some(DVec3::new(f(0)?, f(1)?, f(2)?))
}

/// Refuses an object `what` (e.g. `extras.path`) with a key that is not `allowed`, so that a
/// typo does not pass silently.
///
/// # Errors
///
/// `unknown key "x" in what (expected one of …)`, or `what is not an object`.
pub(crate) fn check_keys(obj: &Value, allowed: &[&str], what: &str) -> Result<(), String> {
    if let Some(map) = obj.as_object() {
        for k in map.keys() {
            if !allowed.contains(&k.as_str()) {
                return Err(format!(
                    "unknown key {k:?} in {what} (expected one of {})",
                    allowed.join(", ")
                ));
            }
        }
        Ok(())
    } else {
        Err(format!("{what} is not an object"))
    }
}

/// A new JSON object from key/value pairs, in order.
pub(crate) fn object<const N: usize>(pairs: [(&str, Value); N]) -> Value {
    let mut m = Map::new();
    for (k, v) in pairs {
        m.insert(k.to_string(), v);
    }
    Value::Object(m)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn f32_numbers_are_shortest_round_trip() {
        for v in [0.0f32, 1.0, 0.1, 1.0 / 30.0, 1e-7, 3.4e38, -2.5] {
            let n = f32_number(v);
            let back: f32 = n.to_string().parse().unwrap();
            assert_eq!(back, v, "{n}");
        }
        assert_eq!(f32_number(0.1).to_string(), "0.1");
        assert_eq!(f32_number(2.0).to_string(), "2");
    }
}
