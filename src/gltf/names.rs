//! Elements by name: finding the nodes or animations a user names, and naming an element in a
//! message.
//!
//! Every lookup goes through [`Names`]: a name names the elements that carry it, and only when
//! none does, a number names the element with that index. What to do with a name several
//! elements share is the caller's choice, and each says it: a filter (`--node Wheel`) takes them
//! all, a binding (`--follow Rail=Camera`) needs exactly one and refuses the name otherwise.

use std::collections::BTreeMap;

use super::document::Document;

/// Most names a message lists when a name matches nothing.
const LISTED: usize = 20;

/// The names of the elements of one top-level array, read once (so that finding many names does
/// not scan the elements each time).
#[derive(Debug)]
pub(crate) struct Names {
    /// The array, e.g. `nodes`.
    key: &'static str,
    /// How messages call one element, e.g. `node`.
    what: &'static str,
    count: usize,
    by_name: BTreeMap<String, Vec<usize>>,
    /// Every name, in element order, for messages.
    in_order: Vec<String>,
}

impl Names {
    /// The names of `doc[key]` (each element's `name` read alone), whose elements messages call
    /// `what`.
    pub(crate) fn new(doc: &Document, key: &'static str, what: &'static str) -> Self {
        let count = doc.len(key);
        let mut by_name: BTreeMap<String, Vec<usize>> = BTreeMap::new();
        let mut in_order = Vec::new();
        for i in 0..count {
            if let Some(name) = doc.name(key, i) {
                by_name.entry(name.clone()).or_default().push(i);
                in_order.push(name);
            }
        }
        Names {
            key,
            what,
            count,
            by_name,
            in_order,
        }
    }

    /// The nodes of `doc`.
    pub(crate) fn nodes(doc: &Document) -> Self {
        Names::new(doc, "nodes", "node")
    }

    /// The animations of `doc`.
    pub(crate) fn animations(doc: &Document) -> Self {
        Names::new(doc, "animations", "animation")
    }

    /// Every element named `name`, in order; when none is, the element whose index `name` is;
    /// else nothing.
    pub(crate) fn all(&self, name: &str) -> Vec<usize> {
        match self.by_name.get(name) {
            Some(many) => many.clone(),
            None => name
                .parse::<usize>()
                .ok()
                .filter(|&i| i < self.count)
                .into_iter()
                .collect(),
        }
    }

    /// The first element named exactly `name` (a number is a name here, not an index).
    pub(crate) fn first_named(&self, name: &str) -> Option<usize> {
        self.by_name.get(name).map(|many| many[0])
    }

    /// The one element `name` names, as [`Names::all`] finds it.
    ///
    /// # Errors
    ///
    /// [`Names::unknown`] when it names none; `3 nodes are named "Wheel"` when it names several.
    pub(crate) fn one(&self, name: &str) -> Result<usize, String> {
        match self.all(name).as_slice() {
            [one] => Ok(*one),
            [] => Err(self.unknown(name)),
            many => Err(format!("{} {}s are named {name:?}", many.len(), self.what)),
        }
    }

    /// `no node named "Rail" (the file has 2 nodes: Camera, Track)`: what a name that matches
    /// nothing is told, with the first names of the file.
    pub(crate) fn unknown(&self, name: &str) -> String {
        let known = if self.in_order.is_empty() {
            format!(" unnamed {}", self.key)
        } else {
            let mut list = self.in_order[..self.in_order.len().min(LISTED)].join(", ");
            if self.in_order.len() > LISTED {
                list.push_str(&format!(", … ({} names in all)", self.in_order.len()));
            }
            format!(" {}: {list}", self.key)
        };
        format!(
            "no {} named {name:?} (the file has {}{known})",
            self.what, self.count
        )
    }
}

/// `node 3 ("Rail")`, or `node 3` without a name, for messages.
pub(crate) fn node_place(doc: &Document, node: usize) -> String {
    match doc.name("nodes", node) {
        Some(n) => format!("node {node} ({n:?})"),
        None => format!("node {node}"),
    }
}

/// The `name` of every animation of `doc`, in order.
pub(crate) fn animation_names(doc: &Document) -> Vec<Option<String>> {
    (0..doc.len("animations"))
        .map(|a| doc.name("animations", a))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    fn doc() -> Document {
        Document::from_value(json!({ "nodes": [
            { "name": "Wheel" }, { "name": "Body" }, { "name": "Wheel" }, {}, { "name": "2" }
        ]}))
    }

    #[test]
    fn a_name_first_then_an_index() {
        let names = Names::nodes(&doc());
        assert_eq!(names.all("Body"), vec![1]);
        assert_eq!(names.all("3"), vec![3], "no node is named 3: index 3");
        assert_eq!(names.all("2"), vec![4], "a node named 2 wins over index 2");
        assert_eq!(names.all("9"), Vec::<usize>::new());
        assert_eq!(names.first_named("Wheel"), Some(0));
        assert_eq!(names.first_named("3"), None, "a name, not an index");
        assert_eq!(names.one("Body"), Ok(1));
        assert_eq!(names.one("0"), Ok(0));
    }

    #[test]
    fn a_filter_takes_every_namesake_and_a_binding_refuses_them() {
        let names = Names::nodes(&doc());
        assert_eq!(names.all("Wheel"), vec![0, 2]);
        assert_eq!(
            names.one("Wheel"),
            Err("2 nodes are named \"Wheel\"".into())
        );
    }

    #[test]
    fn an_unknown_name_lists_the_first_names() {
        let names = Names::nodes(&doc());
        assert_eq!(
            names.one("Rail"),
            Err("no node named \"Rail\" (the file has 5 nodes: Wheel, Body, Wheel, 2)".into())
        );
        let empty = Names::animations(&Document::from_value(json!({ "animations": [{}] })));
        assert_eq!(
            empty.unknown("Walk"),
            "no animation named \"Walk\" (the file has 1 unnamed animations)"
        );
        let many: Vec<_> = (0..25)
            .map(|i| json!({ "name": format!("n{i}") }))
            .collect();
        let names = Names::nodes(&Document::from_value(json!({ "nodes": many })));
        let m = names.unknown("x");
        assert!(m.ends_with("n18, n19, … (25 names in all))"), "{m}");
    }
}
