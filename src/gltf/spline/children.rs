//! Waypoint children: a spline node whose `extras.path` says `"source": "children"` goes through
//! its children's translations, in `children` order or, with `"order": "name"`, sorted by the
//! number their names end with (`curve point 1`, `curve point 2`, …).

use glam::DVec3;

use crate::gltf::document::Document;
use crate::gltf::json;

/// The trailing number of a name (`"curve point 12"` → 12).
fn trailing_number(name: &str) -> Option<u64> {
    let digits: String = name
        .chars()
        .rev()
        .take_while(char::is_ascii_digit)
        .collect();
    digits.chars().rev().collect::<String>().parse().ok()
}

/// Translations of the node's children, in `children` order or by the number their names end in.
pub(super) fn points(doc: &Document, node: usize, order: &str) -> Result<Vec<DVec3>, String> {
    let n = doc.item("nodes", node).ok_or("no such node")?;
    let mut kids: Vec<usize> = json::array(&n, "children")
        .iter()
        .filter_map(|c| c.as_u64().map(|c| c as usize))
        .collect();
    match order {
        "children" => {}
        "name" => {
            let mut keyed = Vec::with_capacity(kids.len());
            for &k in &kids {
                let name = doc.name("nodes", k).unwrap_or_default();
                let num = trailing_number(&name).ok_or_else(|| {
                    format!(
                        "child node {k} ({name:?}) has no number at the end of its name to order by"
                    )
                })?;
                keyed.push((num, k));
            }
            keyed.sort();
            kids = keyed.into_iter().map(|(_, k)| k).collect();
        }
        other => {
            return Err(format!(
                "extras.path.order must be \"children\" or \"name\", found {other:?}"
            ));
        }
    }
    kids.iter()
        .map(|&k| {
            let child = doc
                .item("nodes", k)
                .ok_or_else(|| format!("child {k} does not exist"))?;
            if let Some(m) = child.get("matrix") {
                let a = m
                    .as_array()
                    .filter(|a| a.len() == 16)
                    .ok_or("a child matrix is malformed")?;
                let f = |i: usize| a[i].as_f64().unwrap_or(f64::NAN);
                return Ok(DVec3::new(f(12), f(13), f(14)));
            }
            match child.get("translation") {
                None => Ok(DVec3::ZERO),
                Some(t) => {
                    json::vec3(t).ok_or_else(|| format!("child {k} has a malformed translation"))
                }
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_order_by_their_trailing_number() {
        assert_eq!(trailing_number("curve point 12"), Some(12));
        assert_eq!(trailing_number("p7"), Some(7));
        assert_eq!(trailing_number("start"), None);
    }
}
