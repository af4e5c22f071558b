//! The glTF JSON document, kept as its original text with edits on top.
//!
//! A glTF file's JSON is mostly parts arcbake never changes (meshes, materials, most accessors).
//! Holding all of it as a `serde_json::Value` tree costs about twenty times the text and
//! rewrites number text (`1E5` becomes `1e+5`). A [`Document`] instead keeps the text and, for
//! each top-level key, either its raw text or, for arrays, one raw slice per element; an element
//! becomes a `Value` only when it is edited or added. Reading an element parses a transient
//! copy. Writing copies every untouched slice token for token (only the whitespace between
//! tokens is chosen anew), so the text of every number and string arcbake did not edit comes
//! out exactly as it went in.

use std::borrow::Cow;
use std::fmt;
use std::io::{self, Write};
use std::ops::Range;
use std::sync::Arc;

use serde::de::{self, DeserializeOwned, DeserializeSeed, MapAccess, SeqAccess, Visitor};
use serde_json::Value;
use serde_json::value::RawValue;

use super::buffer::Bytes;

/// The JSON document of a glTF asset.
#[derive(Clone)]
pub(crate) struct Document {
    /// The original JSON text (valid UTF-8, checked at parse).
    text: Bytes,
    /// Top-level members, in the file's order.
    members: Vec<(String, Member)>,
}

#[derive(Clone)]
enum Member {
    /// Untouched text of a value that is not an array.
    Raw(Range<usize>),
    /// An array, element by element.
    Array(Vec<Item>),
}

#[derive(Clone)]
enum Item {
    /// Untouched text of an element.
    Raw(Range<usize>),
    /// An element edited or added (shared, so that untouched elements cost 24 bytes each and
    /// a copy of the document copies no edited element until it is edited again).
    Value(Arc<Value>),
    /// An element edited or added, kept as its compact JSON text ([`Document::compact`]): a
    /// tenth of the memory of the value, parsed again when read or edited.
    Text(Arc<str>),
}

/// An added or replaced element, kept as its compact text (see [`Document::compact`]).
fn compacted(value: &Value) -> Item {
    Item::Text(
        serde_json::to_string(value)
            .expect("a JSON value serializes")
            .into(),
    )
}

/// How [`Document::write`] lays out the text.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Layout {
    /// No whitespace between tokens (GLB JSON chunks, hashes).
    Compact,
    /// Two-space indentation, one member or element a line (`.gltf` files).
    Pretty,
}

impl fmt::Debug for Document {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Document")
            .field("bytes", &self.text.len())
            .field(
                "members",
                &self.members.iter().map(|(k, _)| k).collect::<Vec<_>>(),
            )
            .finish()
    }
}

impl Document {
    /// Parses `text`, which must be one JSON object in UTF-8 with no key twice in any object.
    ///
    /// # Errors
    ///
    /// A description with the place (a JSON pointer for a repeated key) when the text is not
    /// JSON, not UTF-8, not an object, or repeats a key.
    pub(crate) fn parse(text: Bytes) -> Result<Document, String> {
        check_unique_keys(&text)?;
        let top: Top<'_> = serde_json::from_slice(&text).map_err(|e| e.to_string())?;
        let base = text.as_ptr() as usize;
        let range = |raw: &RawValue| {
            let start = raw.get().as_ptr() as usize - base;
            start..start + raw.get().len()
        };
        let mut members = Vec::with_capacity(top.0.len());
        for (key, raw) in top.0 {
            let member = if raw.get().starts_with('[') {
                let items: Vec<&RawValue> =
                    serde_json::from_str(raw.get()).map_err(|e| e.to_string())?;
                Member::Array(items.into_iter().map(|r| Item::Raw(range(r))).collect())
            } else {
                Member::Raw(range(raw))
            };
            members.push((key, member));
        }
        Ok(Document { text, members })
    }

    /// A document from a JSON value (an object), as if parsed from its text.
    #[cfg(test)]
    pub(crate) fn from_value(value: Value) -> Document {
        let text = serde_json::to_vec(&value).expect("a value serializes");
        Document::parse(Bytes::new(text)).expect("a JSON object")
    }

    fn member(&self, key: &str) -> Option<&Member> {
        self.members.iter().find(|(k, _)| k == key).map(|(_, m)| m)
    }

    fn member_mut(&mut self, key: &str) -> Option<&mut Member> {
        self.members
            .iter_mut()
            .find(|(k, _)| k == key)
            .map(|(_, m)| m)
    }

    fn parse_raw(&self, r: &Range<usize>) -> Value {
        // The text was parsed whole before it was split, so each part parses again.
        serde_json::from_slice(&self.text[r.clone()]).unwrap_or(Value::Null)
    }

    /// The text of an element kept as text (untouched or compacted), `None` for a value.
    fn item_text<'a>(&'a self, item: &'a Item) -> Option<&'a [u8]> {
        match item {
            Item::Raw(r) => Some(&self.text[r.clone()]),
            Item::Text(t) => Some(t.as_bytes()),
            Item::Value(_) => None,
        }
    }

    /// The original text, to move into storage of its own (it must stay the same text).
    pub(crate) fn text_mut(&mut self) -> &mut Bytes {
        &mut self.text
    }

    /// Keeps every edited or added element of the top-level array `key` as its compact JSON
    /// text instead of a value, once edits to it are done: many small edited objects (the
    /// accessors and samplers of a bake) then cost their text, not a tree of maps. Reading or
    /// editing such an element again parses it; what is written is the same.
    pub(crate) fn compact(&mut self, key: &str) {
        if let Some(Member::Array(items)) = self.member_mut(key) {
            for item in items.iter_mut() {
                if let Item::Value(v) = item {
                    *item = compacted(v);
                }
            }
        }
    }

    /// Whether the document has the top-level member `key`.
    pub(crate) fn has(&self, key: &str) -> bool {
        self.member(key).is_some()
    }

    /// Whether the top-level member `key` exists and is an array.
    pub(crate) fn is_array(&self, key: &str) -> bool {
        matches!(self.member(key), Some(Member::Array(_)))
    }

    /// The top-level member `key`, parsed (borrowed when it is already a value).
    pub(crate) fn get(&self, key: &str) -> Option<Cow<'_, Value>> {
        Some(match self.member(key)? {
            Member::Raw(r) => Cow::Owned(self.parse_raw(r)),
            Member::Array(items) => Cow::Owned(Value::Array(
                items
                    .iter()
                    .map(|i| self.item_value(i).into_owned())
                    .collect(),
            )),
        })
    }

    /// Number of elements of the top-level array `key` (0 when absent or not an array).
    pub(crate) fn len(&self, key: &str) -> usize {
        match self.member(key) {
            Some(Member::Array(items)) => items.len(),
            _ => 0,
        }
    }

    fn item_value<'a>(&'a self, item: &'a Item) -> Cow<'a, Value> {
        match item {
            Item::Value(v) => Cow::Borrowed(v),
            _ => Cow::Owned(
                self.item_text(item)
                    .and_then(|t| serde_json::from_slice(t).ok())
                    .unwrap_or(Value::Null),
            ),
        }
    }

    /// The JSON text of element `index` of the top-level array `key` (an edited element's
    /// written anew), for a reader that parses only parts of it.
    pub(crate) fn element_text(&self, key: &str, index: usize) -> Option<Cow<'_, str>> {
        let Member::Array(items) = self.member(key)? else {
            return None;
        };
        let item = items.get(index)?;
        Some(match self.item_text(item) {
            // Raw slices are of text checked as UTF-8 at parse; compacted ones are strings.
            Some(t) => Cow::Borrowed(std::str::from_utf8(t).ok()?),
            None => match item {
                Item::Value(v) => Cow::Owned(serde_json::to_string(&**v).ok()?),
                _ => return None,
            },
        })
    }

    /// Element `index` of the top-level array `key`, whatever its type.
    pub(crate) fn element(&self, key: &str, index: usize) -> Option<Cow<'_, Value>> {
        match self.member(key)? {
            Member::Array(items) => items.get(index).map(|i| self.item_value(i)),
            _ => None,
        }
    }

    /// Element `index` of the top-level array `key`, if it is an object.
    pub(crate) fn item(&self, key: &str, index: usize) -> Option<Cow<'_, Value>> {
        self.element(key, index).filter(|v| v.is_object())
    }

    /// The elements of the top-level array `key`, parsed one at a time.
    pub(crate) fn items<'a>(&'a self, key: &str) -> impl Iterator<Item = Cow<'a, Value>> + 'a {
        let items: &[Item] = match self.member(key) {
            Some(Member::Array(items)) => items,
            _ => &[],
        };
        items.iter().map(|i| self.item_value(i))
    }

    /// Calls `f` with each top-level key and value, an array's elements one at a time (each
    /// parsed for the call only, so that a walk costs no more than the largest element), passing
    /// only the elements whose text may hold the JSON string `needle` (see
    /// [`Document::items_containing`]).
    pub(crate) fn for_each_member_containing(&self, needle: &str, mut f: impl FnMut(&str, &Value)) {
        for (key, member) in &self.members {
            match member {
                Member::Raw(r) => f(key, &self.parse_raw(r)),
                Member::Array(_) => {
                    for (_, item) in self.items_containing(key, needle) {
                        f(key, &item);
                    }
                }
            }
        }
    }

    /// Element `index` of the top-level array `key` read straight into `T` (fields `T` does not
    /// name are skipped, not built), or `None` when there is no such element or it does not
    /// fit `T`. Much cheaper than [`Document::item`] for a few fields of a large element.
    pub(crate) fn item_as<T: DeserializeOwned>(&self, key: &str, index: usize) -> Option<T> {
        match self.member(key)? {
            Member::Array(items) => match items.get(index)? {
                Item::Value(v) => T::deserialize(&**v).ok(),
                item => serde_json::from_slice(self.item_text(item)?).ok(),
            },
            Member::Raw(_) => None,
        }
    }

    /// The elements of the top-level array `key` whose text may hold the JSON string `needle`
    /// (an edited element, or one whose raw text contains it or any `\\` escape, which could
    /// spell it otherwise), parsed, with their indices. The others cannot contain a key or
    /// value `needle` and are skipped without parsing.
    pub(crate) fn items_containing<'a>(
        &'a self,
        key: &str,
        needle: &'a str,
    ) -> impl Iterator<Item = (usize, Cow<'a, Value>)> + 'a {
        let items: &[Item] = match self.member(key) {
            Some(Member::Array(items)) => items,
            _ => &[],
        };
        let quoted = format!("\"{needle}\"");
        let finder = memchr::memmem::Finder::new(quoted.as_bytes()).into_owned();
        items.iter().enumerate().filter_map(move |(i, item)| {
            let keep = match self.item_text(item) {
                Some(text) => memchr::memchr(b'\\', text).is_some() || finder.find(text).is_some(),
                None => true,
            };
            keep.then(|| (i, self.item_value(item)))
        })
    }

    /// Element `index` of the top-level array `key` (if it is an object) with only the members
    /// named in `keys`, which are parsed; the others are skipped without being built. Reading a
    /// few fields this way costs a fraction of [`Document::item`].
    pub(crate) fn item_pick(&self, key: &str, index: usize, keys: &[&str]) -> Option<Value> {
        let picked = match self.member(key)? {
            Member::Array(items) => match items.get(index)? {
                item @ (Item::Raw(_) | Item::Text(_)) => {
                    let mut de = serde_json::Deserializer::from_slice(self.item_text(item)?);
                    Pick(keys).deserialize(&mut de).ok()?
                }
                Item::Value(v) => {
                    let map = v.as_object()?;
                    Some(
                        keys.iter()
                            .filter_map(|k| Some((k.to_string(), map.get(*k)?.clone())))
                            .collect(),
                    )
                }
            },
            Member::Raw(_) => None,
        };
        picked.map(Value::Object)
    }

    /// The `name` of element `index` of `key`, if it has one.
    pub(crate) fn name(&self, key: &str, index: usize) -> Option<String> {
        #[derive(serde::Deserialize)]
        struct Named {
            name: Option<Value>,
        }
        match self.item_as::<Named>(key, index)?.name? {
            Value::String(s) => Some(s),
            _ => None,
        }
    }

    /// The original text, and the elements of the top-level array `key` to edit.
    fn text_and_array_mut(&mut self, key: &str) -> Option<(&Bytes, &mut Vec<Item>)> {
        let text = &self.text;
        match self.members.iter_mut().find(|(k, _)| k == key) {
            Some((_, Member::Array(items))) => Some((text, items)),
            _ => None,
        }
    }

    /// Element `index` of the top-level array `key`, to edit (parsed once, then kept).
    pub(crate) fn item_mut(&mut self, key: &str, index: usize) -> Option<&mut Value> {
        let (text, items) = self.text_and_array_mut(key)?;
        let item = items.get_mut(index)?;
        let parsed = match item {
            Item::Raw(r) => Some(serde_json::from_slice(&text[r.clone()]).unwrap_or(Value::Null)),
            Item::Text(t) => Some(serde_json::from_str(t).unwrap_or(Value::Null)),
            Item::Value(_) => None,
        };
        if let Some(v) = parsed {
            *item = Item::Value(Arc::new(v));
        }
        match item {
            Item::Value(v) => Some(Arc::make_mut(v)),
            _ => None,
        }
    }

    /// Edits some elements of the array `member` inside element `index` of the top-level array
    /// `key` (some samplers of one animation, say): `edit` is called once for each element
    /// whose index is in `indices` (increasing; indices past the end are skipped), with that
    /// index and the element as a value.
    ///
    /// An element held as text is never one value tree: each edited sub-element is parsed
    /// alone and written back as compact text, the others keep their text (escapes and
    /// number spellings included), and the element is kept as text. An element already
    /// edited as a value is edited in place. Nothing happens (and `false` is returned) when
    /// there is no such element, it is not an object, or its `member` is not an array.
    pub(crate) fn edit_within(
        &mut self,
        key: &str,
        index: usize,
        member: &str,
        indices: &[usize],
        mut edit: impl FnMut(usize, &mut Value),
    ) -> bool {
        let Some((text, item)) = self
            .text_and_array_mut(key)
            .and_then(|(text, items)| Some((text, items.get_mut(index)?)))
        else {
            return false;
        };
        let source: &[u8] = match item {
            Item::Raw(r) => &text[r.clone()],
            Item::Text(t) => t.as_bytes(),
            Item::Value(v) => {
                let Some(array) = Arc::make_mut(v)
                    .get_mut(member)
                    .and_then(Value::as_array_mut)
                else {
                    return false;
                };
                for &i in indices {
                    if let Some(element) = array.get_mut(i) {
                        edit(i, element);
                    }
                }
                return true;
            }
        };
        let Some(rebuilt) = edit_text_within(source, member, indices, &mut edit) else {
            return false;
        };
        *item = Item::Text(rebuilt.into());
        true
    }

    /// The top-level array `key`, created empty at the end when absent (a non-array member is
    /// replaced by an empty array).
    fn array_mut(&mut self, key: &str) -> &mut Vec<Item> {
        let at = match self.members.iter().position(|(k, _)| k == key) {
            Some(i) => i,
            None => {
                self.members
                    .push((key.to_string(), Member::Array(Vec::new())));
                self.members.len() - 1
            }
        };
        let slot = &mut self.members[at].1;
        if !matches!(slot, Member::Array(_)) {
            *slot = Member::Array(Vec::new());
        }
        match slot {
            Member::Array(items) => items,
            _ => unreachable!("just made an array"),
        }
    }

    /// Appends `value` to the top-level array `key` (created if absent); returns its index.
    pub(crate) fn push(&mut self, key: &str, value: Value) -> usize {
        let item = compacted(&value);
        let items = self.array_mut(key);
        items.push(item);
        items.len() - 1
    }

    /// Replaces element `index` of the top-level array `key`.
    ///
    /// # Panics
    ///
    /// When there is no such element (callers replace elements they found).
    pub(crate) fn replace(&mut self, key: &str, index: usize, value: Value) {
        self.array_mut(key)[index] = compacted(&value);
    }

    /// Keeps the elements of the top-level array `key` whose index `keep` accepts.
    pub(crate) fn retain(&mut self, key: &str, mut keep: impl FnMut(usize) -> bool) {
        if let Some(Member::Array(items)) = self.member_mut(key) {
            let mut i = 0;
            items.retain(|_| {
                let k = keep(i);
                i += 1;
                k
            });
        }
    }

    /// The whole document as one JSON value (for callers that want to look at everything; it
    /// costs many times the text).
    pub(crate) fn to_value(&self) -> Value {
        let mut map = serde_json::Map::new();
        for (k, _) in &self.members {
            map.insert(
                k.clone(),
                self.get(k).map(Cow::into_owned).unwrap_or(Value::Null),
            );
        }
        Value::Object(map)
    }

    /// Writes the document as JSON text in `layout`. Untouched parts keep every token's text.
    ///
    /// # Errors
    ///
    /// The writer's errors.
    pub(crate) fn write(&self, out: &mut impl Write, layout: Layout) -> io::Result<()> {
        self.write_over(&Document::default_for(self), out, layout)
    }

    /// A document holding only the members `keys` of this one (sharing its text), to edit and
    /// then write over it with [`Document::write_over`]: a save edits the few parts it changes
    /// without copying the rest.
    pub(crate) fn part(&self, keys: &[&str]) -> Document {
        Document {
            text: self.text.clone(),
            members: self
                .members
                .iter()
                .filter(|(k, _)| keys.contains(&k.as_str()))
                .cloned()
                .collect(),
        }
    }

    /// Adds this document's member `key` to `part` (see [`Document::part`]) if it is not there.
    pub(crate) fn lend(&self, part: &mut Document, key: &str) {
        if part.member(key).is_none() {
            if let Some((k, m)) = self.members.iter().find(|(k, _)| k == key) {
                part.members.push((k.clone(), m.clone()));
            }
        }
    }

    /// An empty part of `doc`.
    fn default_for(doc: &Document) -> Document {
        Document {
            text: doc.text.clone(),
            members: Vec::new(),
        }
    }

    /// Writes this document with the members of `over` (a [`Document::part`] of it) in place of
    /// its own, in this document's order; members only `over` has come last, members `over`
    /// removed from itself are written as `over` has them.
    ///
    /// # Errors
    ///
    /// The writer's errors.
    pub(crate) fn write_over(
        &self,
        over: &Document,
        out: &mut impl Write,
        layout: Layout,
    ) -> io::Result<()> {
        let mut members: Vec<(&str, &Member)> = self
            .members
            .iter()
            .map(|(k, m)| (k.as_str(), over.member(k).unwrap_or(m)))
            .collect();
        members.extend(
            over.members
                .iter()
                .filter(|(k, _)| self.member(k).is_none())
                .map(|(k, m)| (k.as_str(), m)),
        );
        let mut w = Tokens::new(out, layout);
        w.open(b'{', members.is_empty())?;
        for (n, (key, member)) in members.iter().enumerate() {
            w.separator(n)?;
            w.key(key)?;
            match member {
                Member::Raw(r) => w.copy(&self.text[r.clone()])?,
                Member::Array(items) => {
                    w.open(b'[', items.is_empty())?;
                    for (i, item) in items.iter().enumerate() {
                        w.separator(i)?;
                        match item {
                            Item::Raw(r) => w.copy(&self.text[r.clone()])?,
                            Item::Text(t) => w.copy(t.as_bytes())?,
                            Item::Value(v) => w.value(v)?,
                        }
                    }
                    w.close(b']', items.is_empty())?;
                }
            }
        }
        w.close(b'}', members.is_empty())?;
        if layout == Layout::Pretty {
            w.out.write_all(b"\n")?;
        }
        Ok(())
    }

    /// The document as JSON text in `layout`.
    #[cfg(test)]
    pub(crate) fn to_vec(&self, layout: Layout) -> Vec<u8> {
        let mut out = Vec::with_capacity(self.text.len() + 64);
        self.write(&mut out, layout)
            .expect("writing to memory does not fail");
        out
    }
}

/// A writer of JSON tokens in a [`Layout`]: copies token text through and chooses the
/// whitespace between tokens.
struct Tokens<'w, W: Write> {
    out: &'w mut W,
    layout: Layout,
    depth: usize,
}

impl<'w, W: Write> Tokens<'w, W> {
    fn new(out: &'w mut W, layout: Layout) -> Self {
        Tokens {
            out,
            layout,
            depth: 0,
        }
    }

    fn newline(&mut self) -> io::Result<()> {
        if self.layout == Layout::Pretty {
            self.out.write_all(b"\n")?;
            for _ in 0..self.depth {
                self.out.write_all(b"  ")?;
            }
        }
        Ok(())
    }

    fn open(&mut self, bracket: u8, empty: bool) -> io::Result<()> {
        self.out.write_all(&[bracket])?;
        if !empty {
            self.depth += 1;
        }
        Ok(())
    }

    fn close(&mut self, bracket: u8, empty: bool) -> io::Result<()> {
        if !empty {
            self.depth -= 1;
            self.newline()?;
        }
        self.out.write_all(&[bracket])
    }

    /// Before the `n`-th member or element of a container.
    fn separator(&mut self, n: usize) -> io::Result<()> {
        if n > 0 {
            self.out.write_all(b",")?;
        }
        self.newline()
    }

    fn key(&mut self, key: &str) -> io::Result<()> {
        serde_json::to_writer(&mut *self.out, key)?;
        self.out.write_all(match self.layout {
            Layout::Pretty => b": ",
            Layout::Compact => b":",
        })
    }

    fn value(&mut self, v: &Value) -> io::Result<()> {
        let text = serde_json::to_vec(v)?;
        self.copy(&text)
    }

    /// Copies one JSON value's text (valid JSON), re-spacing it for the layout.
    fn copy(&mut self, text: &[u8]) -> io::Result<()> {
        let mut i = 0;
        let n = text.len();
        let mut run = 0; // start of the pending verbatim run
        while i < n {
            let c = text[i];
            match c {
                b'"' => {
                    // Strings go through untouched, escapes included.
                    i += 1;
                    while i < n && text[i] != b'"' {
                        i += if text[i] == b'\\' { 2 } else { 1 };
                    }
                    i += 1;
                }
                b' ' | b'\t' | b'\n' | b'\r' => {
                    self.out.write_all(&text[run..i])?;
                    i += 1;
                    run = i;
                }
                b'{' | b'[' => {
                    self.out.write_all(&text[run..i])?;
                    let close = if c == b'{' { b'}' } else { b']' };
                    let mut j = i + 1;
                    while j < n && text[j].is_ascii_whitespace() {
                        j += 1;
                    }
                    let empty = j < n && text[j] == close;
                    self.open(c, empty)?;
                    if empty {
                        self.out.write_all(&[close])?;
                        i = j + 1;
                    } else {
                        self.newline()?;
                        i += 1;
                    }
                    run = i;
                }
                b'}' | b']' => {
                    self.out.write_all(&text[run..i])?;
                    self.close(c, false)?;
                    i += 1;
                    run = i;
                }
                b',' => {
                    self.out.write_all(&text[run..i])?;
                    self.separator(1)?;
                    i += 1;
                    run = i;
                }
                b':' => {
                    self.out.write_all(&text[run..i])?;
                    self.out.write_all(match self.layout {
                        Layout::Pretty => b": ",
                        Layout::Compact => b":",
                    })?;
                    i += 1;
                    run = i;
                }
                _ => i += 1,
            }
        }
        self.out.write_all(&text[run..n.min(i)])
    }
}

/// The text of the JSON object `source` with the elements `indices` of its array `member`
/// edited by `edit` (see [`Document::edit_within`]): compact, each other member and element as
/// its own text. `None` when `source` is not an object or `member` is not an array in it.
fn edit_text_within(
    source: &[u8],
    member: &str,
    indices: &[usize],
    edit: &mut impl FnMut(usize, &mut Value),
) -> Option<String> {
    let object: Top<'_> = serde_json::from_slice(source).ok()?;
    let array: Vec<&RawValue> = object
        .0
        .iter()
        .find(|(k, _)| k == member)
        .and_then(|(_, raw)| serde_json::from_str(raw.get()).ok())?;
    let mut out = String::with_capacity(source.len() + 64 * indices.len());
    let key_text = |k: &str| serde_json::to_string(k).expect("a string serializes");
    out.push('{');
    for (n, (k, raw)) in object.0.iter().enumerate() {
        if n > 0 {
            out.push(',');
        }
        out.push_str(&key_text(k));
        out.push(':');
        if k != member {
            out.push_str(raw.get());
            continue;
        }
        out.push('[');
        let mut next = indices.iter().copied().peekable();
        for (i, element) in array.iter().enumerate() {
            if i > 0 {
                out.push(',');
            }
            while next.next_if(|&j| j < i).is_some() {}
            if next.next_if_eq(&i).is_some() {
                // The text was parsed whole before, so each part parses again.
                let mut value: Value = serde_json::from_str(element.get()).unwrap_or(Value::Null);
                edit(i, &mut value);
                out.push_str(&serde_json::to_string(&value).expect("a JSON value serializes"));
            } else {
                out.push_str(element.get());
            }
        }
        out.push(']');
    }
    out.push('}');
    Some(out)
}

/// The members of the JSON object `text`, in order, each value as its raw text; `None` when
/// `text` is not an object.
pub(crate) fn members(text: &str) -> Option<Vec<(String, &RawValue)>> {
    serde_json::from_str::<Top<'_>>(text).ok().map(|t| t.0)
}

/// The top level of a document: members in order, each value's raw text borrowed.
struct Top<'a>(Vec<(String, &'a RawValue)>);

impl<'de: 'a, 'a> de::Deserialize<'de> for Top<'a> {
    fn deserialize<D: de::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V<'a>(std::marker::PhantomData<&'a ()>);
        impl<'de: 'a, 'a> Visitor<'de> for V<'a> {
            type Value = Top<'a>;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("a JSON object")
            }
            fn visit_map<M: MapAccess<'de>>(self, mut map: M) -> Result<Top<'a>, M::Error> {
                let mut out = Vec::new();
                while let Some(k) = map.next_key::<String>()? {
                    let v: &'de RawValue = map.next_value()?;
                    out.push((k, v));
                }
                Ok(Top(out))
            }
        }
        d.deserialize_map(V(std::marker::PhantomData))
    }
}

/// Reads the members of a JSON object named by the keys, skipping the rest; `None` for a value
/// that is not an object.
struct Pick<'k>(&'k [&'k str]);

impl<'de> DeserializeSeed<'de> for Pick<'_> {
    type Value = Option<serde_json::Map<String, Value>>;
    fn deserialize<D: de::Deserializer<'de>>(self, d: D) -> Result<Self::Value, D::Error> {
        d.deserialize_any(self)
    }
}

impl<'de> Visitor<'de> for Pick<'_> {
    type Value = Option<serde_json::Map<String, Value>>;

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("a JSON value")
    }

    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Self::Value, A::Error> {
        let mut out = serde_json::Map::new();
        while let Some(key) = map.next_key::<Cow<'de, str>>()? {
            if key == NUMBER_TOKEN {
                map.next_value::<de::IgnoredAny>()?;
                return Ok(None);
            }
            if self.0.contains(&key.as_ref()) {
                out.insert(key.into_owned(), map.next_value::<Value>()?);
            } else {
                map.next_value::<de::IgnoredAny>()?;
            }
        }
        Ok(Some(out))
    }

    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Self::Value, A::Error> {
        while seq.next_element::<de::IgnoredAny>()?.is_some() {}
        Ok(None)
    }

    fn visit_bool<E>(self, _: bool) -> Result<Self::Value, E> {
        Ok(None)
    }
    fn visit_i64<E>(self, _: i64) -> Result<Self::Value, E> {
        Ok(None)
    }
    fn visit_u64<E>(self, _: u64) -> Result<Self::Value, E> {
        Ok(None)
    }
    fn visit_f64<E>(self, _: f64) -> Result<Self::Value, E> {
        Ok(None)
    }
    fn visit_str<E>(self, _: &str) -> Result<Self::Value, E> {
        Ok(None)
    }
    fn visit_unit<E>(self) -> Result<Self::Value, E> {
        Ok(None)
    }
}

/// One step of a JSON pointer.
enum Step {
    Key(String),
    Index(usize),
}

/// `path` as a JSON pointer (RFC 6901: `~` and `/` in keys escaped).
fn pointer(path: &[Step]) -> String {
    let mut s = String::new();
    for step in path {
        s.push('/');
        match step {
            Step::Key(k) => s.push_str(&k.replace('~', "~0").replace('/', "~1")),
            Step::Index(i) => s.push_str(&i.to_string()),
        }
    }
    if s.is_empty() { "/".into() } else { s }
}

/// Refuses JSON in which an object has a key twice (the last would silently win, so a second
/// `"animations": []` could drop every animation), naming the object by its JSON pointer.
fn check_unique_keys(text: &[u8]) -> Result<(), String> {
    let mut path = Vec::new();
    let mut de = serde_json::Deserializer::from_slice(text);
    Unique { path: &mut path }
        .deserialize(&mut de)
        .map_err(|e| e.to_string())?;
    de.end().map_err(|e| e.to_string())
}

/// Walks a value, checking that no object repeats a key.
struct Unique<'p> {
    path: &'p mut Vec<Step>,
}

/// The key `serde_json` (with `arbitrary_precision`) uses to pass a number as a map.
const NUMBER_TOKEN: &str = "$serde_json::private::Number";

impl<'de> DeserializeSeed<'de> for Unique<'_> {
    type Value = ();
    fn deserialize<D: de::Deserializer<'de>>(self, d: D) -> Result<(), D::Error> {
        d.deserialize_any(self)
    }
}

impl<'de> Visitor<'de> for Unique<'_> {
    type Value = ();

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("a JSON value")
    }

    fn visit_bool<E>(self, _: bool) -> Result<(), E> {
        Ok(())
    }
    fn visit_i64<E>(self, _: i64) -> Result<(), E> {
        Ok(())
    }
    fn visit_u64<E>(self, _: u64) -> Result<(), E> {
        Ok(())
    }
    fn visit_f64<E>(self, _: f64) -> Result<(), E> {
        Ok(())
    }
    fn visit_str<E>(self, _: &str) -> Result<(), E> {
        Ok(())
    }
    fn visit_unit<E>(self) -> Result<(), E> {
        Ok(())
    }

    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<(), A::Error> {
        let mut i = 0;
        loop {
            self.path.push(Step::Index(i));
            let more = seq.next_element_seed(Unique {
                path: &mut *self.path,
            })?;
            self.path.pop();
            if more.is_none() {
                return Ok(());
            }
            i += 1;
        }
    }

    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<(), A::Error> {
        let mut seen: Vec<Cow<'de, str>> = Vec::new();
        let mut index = std::collections::HashSet::new();
        while let Some(key) = map.next_key::<Cow<'de, str>>()? {
            if key == NUMBER_TOKEN {
                map.next_value::<de::IgnoredAny>()?;
                continue;
            }
            // Small objects are checked by a scan, large ones through a set.
            let repeated = if seen.len() < 16 {
                let r = seen.contains(&key);
                seen.push(key.clone());
                r
            } else {
                if index.is_empty() {
                    index.extend(seen.drain(..).map(Cow::into_owned));
                }
                !index.insert(key.to_string())
            };
            if repeated {
                return Err(de::Error::custom(format!(
                    "the key {key:?} appears twice in the object at {}",
                    pointer(self.path)
                )));
            }
            self.path.push(Step::Key(key.into_owned()));
            map.next_value_seed(Unique {
                path: &mut *self.path,
            })?;
            self.path.pop();
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn doc(text: &str) -> Document {
        Document::parse(Bytes::new(text.as_bytes().to_vec())).unwrap()
    }

    #[test]
    fn untouched_text_keeps_every_token() {
        let text = r#"{"asset":{"version":"2.0","x":1E5},"accessors":[{"count":1,"min":[0e0,1.50,-0.0]},
            {"count":2,"big":123456789012345678901234567890}],"extras":{"s":"a\"b\\c\u00e9"}}"#;
        let d = doc(text);
        let compact = String::from_utf8(d.to_vec(Layout::Compact)).unwrap();
        assert_eq!(
            compact,
            r#"{"asset":{"version":"2.0","x":1E5},"accessors":[{"count":1,"min":[0e0,1.50,-0.0]},{"count":2,"big":123456789012345678901234567890}],"extras":{"s":"a\"b\\c\u00e9"}}"#
        );
        let pretty = String::from_utf8(d.to_vec(Layout::Pretty)).unwrap();
        // serde_json's pretty layout, with the file's own number and string text.
        let expected = [
            "{",
            "  \"asset\": {",
            "    \"version\": \"2.0\",",
            "    \"x\": 1E5",
            "  },",
            "  \"accessors\": [",
            "    {",
            "      \"count\": 1,",
            "      \"min\": [",
            "        0e0,",
            "        1.50,",
            "        -0.0",
            "      ]",
            "    },",
            "    {",
            "      \"count\": 2,",
            "      \"big\": 123456789012345678901234567890",
            "    }",
            "  ],",
            "  \"extras\": {",
            "    \"s\": \"a\\\"b\\\\c\\u00e9\"",
            "  }",
            "}",
            "",
        ]
        .join("\n");
        assert_eq!(pretty, expected);
        let v: Value = serde_json::from_str(text).unwrap();
        let mut serde_pretty = serde_json::to_string_pretty(&v).unwrap();
        serde_pretty.push('\n');
        assert_eq!(serde_pretty.lines().count(), pretty.lines().count());
        assert!(pretty.contains("1E5") && pretty.contains("123456789012345678901234567890"));
    }

    #[test]
    fn edits_within_an_element_touch_only_the_named_sub_elements() {
        let text = r#"{"animations":[{"name":"\u00e9","samplers":[{"input":0,"x":1E5},{"input":1,"z":"\u0042"},{"input":2,"y":"\u0041"}],"channels":[{"sampler":0}]}]}"#;
        let mut d = doc(text);
        let mut seen = Vec::new();
        assert!(
            d.edit_within("animations", 0, "samplers", &[0, 2, 7], |i, s| {
                seen.push(i);
                s["input"] = Value::from(10 + i as u64);
            })
        );
        assert_eq!(seen, [0, 2]);
        // The edited samplers are written anew (as a value writes them); every other token
        // keeps its text.
        assert_eq!(
            String::from_utf8(d.to_vec(Layout::Compact)).unwrap(),
            r#"{"animations":[{"name":"\u00e9","samplers":[{"input":10,"x":1e+5},{"input":1,"z":"\u0042"},{"input":12,"y":"A"}],"channels":[{"sampler":0}]}]}"#
        );
        // An element already edited as a value is edited in place.
        d.item_mut("animations", 0).unwrap()["name"] = Value::from("n");
        assert!(d.edit_within("animations", 0, "samplers", &[1], |_, s| {
            s["input"] = Value::from(5)
        }));
        assert_eq!(d.item("animations", 0).unwrap()["samplers"][1]["input"], 5);
        assert_eq!(d.item("animations", 0).unwrap()["name"], "n");
        // No such element, or no such array: nothing happens.
        assert!(!d.edit_within("animations", 1, "samplers", &[0], |_, _| panic!()));
        assert!(!d.edit_within("animations", 0, "name", &[0], |_, _| panic!()));
        let mut plain = doc(r#"{"animations":[{"samplers":3}]}"#);
        assert!(!plain.edit_within("animations", 0, "samplers", &[0], |_, _| panic!()));
        assert_eq!(
            String::from_utf8(plain.to_vec(Layout::Compact)).unwrap(),
            r#"{"animations":[{"samplers":3}]}"#
        );
    }

    #[test]
    fn edits_replace_only_their_element() {
        let mut d = doc(r#"{"accessors":[{"a":1E5},{"b":2}],"meshes":[]}"#);
        d.item_mut("accessors", 1).unwrap()["b"] = Value::from(3);
        let i = d.push("accessors", serde_json::json!({"c": 4}));
        assert_eq!(i, 2);
        d.push("animations", serde_json::json!({}));
        assert_eq!(
            String::from_utf8(d.to_vec(Layout::Compact)).unwrap(),
            r#"{"accessors":[{"a":1E5},{"b":3},{"c":4}],"meshes":[],"animations":[{}]}"#
        );
        assert_eq!(d.len("accessors"), 3);
        assert_eq!(d.item("accessors", 0).unwrap()["a"].as_f64(), Some(1e5));
        d.retain("accessors", |i| i != 0);
        assert_eq!(d.len("accessors"), 2);
        assert!(d.item("meshes", 0).is_none());
    }

    #[test]
    fn picking_members_skips_the_rest() {
        let mut d = doc(r#"{"accessors":[{"count":2,"min":[1E5],"type":"VEC3"},[1],{"count":1}]}"#);
        assert_eq!(
            d.item_pick("accessors", 0, &["count", "type", "absent"]),
            Some(serde_json::json!({"count": 2, "type": "VEC3"}))
        );
        assert_eq!(
            d.item_pick("accessors", 1, &["count"]),
            None,
            "not an object"
        );
        assert_eq!(
            d.item_pick("accessors", 3, &["count"]),
            None,
            "no such element"
        );
        d.item_mut("accessors", 2).unwrap()["count"] = Value::from(5);
        assert_eq!(
            d.item_pick("accessors", 2, &["count"]),
            Some(serde_json::json!({"count": 5}))
        );
    }

    #[test]
    fn repeated_keys_are_refused_with_their_pointer() {
        let bad = |t: &str| Document::parse(Bytes::new(t.as_bytes().to_vec())).unwrap_err();
        assert!(
            bad(r#"{"animations":[1],"asset":{},"animations":[]}"#)
                .contains(r#"the key "animations" appears twice in the object at /"#)
        );
        assert!(
            bad(r#"{"nodes":[{},{"name":"a","extras":{"k/~":{"x":1,"x":2}}}]}"#)
                .contains("at /nodes/1/extras/k~1~0")
        );
        let many: String = (0..40).map(|i| format!("\"k{i}\":{i},")).collect();
        assert!(bad(&format!("{{{many}\"k7\":0}}")).contains(r#""k7" appears twice"#));
        // The same key in two objects is fine; so is a number token.
        doc(r#"{"a":{"x":1.5e3},"b":{"x":2}}"#);
    }

    #[test]
    fn refuses_what_is_not_a_json_object() {
        for t in ["[1]", "{", "{} x", "\"s\"", "{\"a\":\u{0}}"] {
            assert!(
                Document::parse(Bytes::new(t.as_bytes().to_vec())).is_err(),
                "{t}"
            );
        }
    }
}
