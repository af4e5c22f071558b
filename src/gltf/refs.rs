//! Who references which accessor and buffer view, and which extensions a document uses.
//!
//! Renumbering or dropping accessors and buffer views is only safe when every reference to them
//! is known. The core places are listed here; extensions that hold such references too
//! (`EXT_mesh_gpu_instancing`, `KHR_draco_mesh_compression`, `EXT_meshopt_compression`) are
//! handled by name, and any extension outside [`KNOWN`] makes the document "opaque": nothing is
//! dropped from it.

use std::collections::BTreeSet;

use serde_json::Value;

use super::document::Document;
use super::json;

/// Extensions whose references to accessors, buffer views and buffers are all known: either
/// they hold none, or this module visits them.
pub(crate) const KNOWN: &[&str] = &[
    "EXT_lights_image_based",
    "EXT_mesh_gpu_instancing",
    "EXT_meshopt_compression",
    "EXT_texture_avif",
    "EXT_texture_webp",
    "KHR_animation_pointer",
    "KHR_draco_mesh_compression",
    "KHR_lights_punctual",
    "KHR_materials_anisotropy",
    "KHR_materials_clearcoat",
    "KHR_materials_diffuse_transmission",
    "KHR_materials_dispersion",
    "KHR_materials_emissive_strength",
    "KHR_materials_ior",
    "KHR_materials_iridescence",
    "KHR_materials_pbrSpecularGlossiness",
    "KHR_materials_sheen",
    "KHR_materials_specular",
    "KHR_materials_transmission",
    "KHR_materials_unlit",
    "KHR_materials_variants",
    "KHR_materials_volume",
    "KHR_mesh_quantization",
    "KHR_node_hoverability",
    "KHR_node_selectability",
    "KHR_node_visibility",
    "KHR_texture_basisu",
    "KHR_texture_transform",
    "KHR_xmp_json_ld",
    "MSFT_lod",
    "MSFT_texture_dds",
];

/// Every extension name the document uses: `extensionsUsed` entries and the keys of every
/// `extensions` object (outside `extras`), sorted.
pub(crate) fn extensions(doc: &Document) -> BTreeSet<String> {
    let mut out = BTreeSet::new();
    for e in doc.items("extensionsUsed") {
        if let Some(s) = e.as_str() {
            out.insert(s.to_string());
        }
    }
    fn walk(v: &Value, out: &mut BTreeSet<String>) {
        match v {
            Value::Object(map) => {
                for (k, child) in map {
                    if k == "extras" {
                        continue;
                    }
                    if k == "extensions" {
                        if let Some(exts) = child.as_object() {
                            out.extend(exts.keys().cloned());
                        }
                    }
                    walk(child, out);
                }
            }
            Value::Array(items) => items.iter().for_each(|i| walk(i, out)),
            _ => {}
        }
    }
    // Only elements whose text names "extensions" can hold one.
    doc.for_each_member_containing("extensions", |key, v| {
        if key == "extensions" {
            if let Some(exts) = v.as_object() {
                out.extend(exts.keys().cloned());
            }
        }
        if key != "extras" {
            walk(v, &mut out);
        }
    });
    out
}

/// The extensions of `doc` outside [`KNOWN`].
pub(crate) fn unknown_extensions(doc: &Document) -> Vec<String> {
    extensions(doc)
        .into_iter()
        .filter(|e| !KNOWN.contains(&e.as_str()))
        .collect()
}

/// Calls `f` with every accessor index the document references, except those of animation
/// samplers for which `skip_sampler(animation, sampler)` holds.
pub(crate) fn for_each_accessor_ref(
    doc: &Document,
    skip_sampler: impl Fn(usize, usize) -> bool,
    mut f: impl FnMut(usize),
) {
    let mut visit = |v: Option<&Value>| {
        if let Some(i) = v.and_then(Value::as_u64) {
            f(i as usize);
        }
    };
    for mesh in doc.items("meshes") {
        for prim in json::array(&mesh, "primitives") {
            if let Some(attrs) = prim.get("attributes").and_then(Value::as_object) {
                attrs.values().for_each(|v| visit(Some(v)));
            }
            visit(prim.get("indices"));
            for target in json::array(prim, "targets") {
                if let Some(t) = target.as_object() {
                    t.values().for_each(|v| visit(Some(v)));
                }
            }
        }
    }
    for skin in doc.items("skins") {
        visit(skin.get("inverseBindMatrices"));
    }
    // Animations can be large: only their samplers' accessors are read.
    #[derive(serde::Deserialize)]
    struct Io {
        input: Option<u64>,
        output: Option<u64>,
    }
    #[derive(serde::Deserialize)]
    struct Samplers {
        #[serde(default)]
        samplers: Vec<Io>,
    }
    for a in 0..doc.len("animations") {
        let ios: Vec<[Option<u64>; 2]> = match doc.item_as::<Samplers>("animations", a) {
            Some(s) => s.samplers.iter().map(|io| [io.input, io.output]).collect(),
            None => doc
                .item("animations", a)
                .map(|anim| {
                    json::array(&anim, "samplers")
                        .iter()
                        .map(|s| {
                            [s.get("input"), s.get("output")].map(|v| v.and_then(Value::as_u64))
                        })
                        .collect()
                })
                .unwrap_or_default(),
        };
        for (s, io) in ios.into_iter().enumerate() {
            if !skip_sampler(a, s) {
                for i in io.into_iter().flatten() {
                    visit(Some(&Value::from(i)));
                }
            }
        }
    }
    for (_, node) in doc.items_containing("nodes", "EXT_mesh_gpu_instancing") {
        let inst = node
            .get("extensions")
            .and_then(|e| e.get("EXT_mesh_gpu_instancing"))
            .and_then(|e| e.get("attributes"))
            .and_then(Value::as_object);
        if let Some(attrs) = inst {
            attrs.values().for_each(|v| visit(Some(v)));
        }
    }
}

/// The buffer views accessor `index` of `doc` reads (its own and its sparse parts'), read
/// without the rest of the accessor.
pub(crate) fn accessor_views_of(doc: &Document, index: usize) -> Vec<usize> {
    #[derive(serde::Deserialize)]
    struct Part {
        #[serde(rename = "bufferView")]
        buffer_view: Option<u64>,
    }
    #[derive(serde::Deserialize)]
    struct Sparse {
        indices: Option<Part>,
        values: Option<Part>,
    }
    #[derive(serde::Deserialize)]
    struct Views {
        #[serde(rename = "bufferView")]
        buffer_view: Option<u64>,
        sparse: Option<Sparse>,
    }
    match doc.item_as::<Views>("accessors", index) {
        Some(v) => {
            let sparse = v.sparse.map(|s| [s.indices, s.values]).unwrap_or_default();
            std::iter::once(v.buffer_view)
                .chain(sparse.into_iter().flatten().map(|p| p.buffer_view))
                .flatten()
                .map(|v| v as usize)
                .collect()
        }
        None => doc
            .item("accessors", index)
            .map(|a| accessor_views(&a))
            .unwrap_or_default(),
    }
}

/// The buffer views accessor `acc` reads (its own and its sparse parts').
pub(crate) fn accessor_views(acc: &Value) -> Vec<usize> {
    let mut out = Vec::new();
    if let Some(v) = json::index_field(acc, "bufferView") {
        out.push(v);
    }
    if let Some(sparse) = acc.get("sparse") {
        for part in ["indices", "values"] {
            if let Some(v) = sparse
                .get(part)
                .and_then(|p| json::index_field(p, "bufferView"))
            {
                out.push(v);
            }
        }
    }
    out
}

/// Every place that holds a buffer view index, as mutable JSON values: accessors and their
/// sparse parts, images, and Draco-compressed primitives.
///
/// `f` returns the new index for an old one; only the elements holding a view index are
/// parsed for editing.
pub(crate) fn renumber_views(doc: &mut Document, f: impl Fn(usize) -> usize) {
    let holds = |v: &Value, key: &str| -> bool {
        match key {
            "accessors" => !accessor_views(v).is_empty(),
            "images" => json::index_field(v, "bufferView").is_some(),
            _ => json::array(v, "primitives").iter().any(|p| {
                p.get("extensions")
                    .and_then(|e| e.get("KHR_draco_mesh_compression"))
                    .and_then(|d| d.get("bufferView"))
                    .is_some()
            }),
        }
    };
    let set = |slot: Option<&mut Value>| {
        if let Some(v) = slot {
            if let Some(i) = json::index_field_of(v) {
                *v = Value::from(f(i) as u64);
            }
        }
    };
    for key in ["accessors", "images", "meshes"] {
        let edit: Vec<usize> = doc
            .items(key)
            .enumerate()
            .filter(|(_, v)| holds(v, key))
            .map(|(i, _)| i)
            .collect();
        for i in edit {
            let item = doc.item_mut(key, i).expect("listed above");
            match key {
                "accessors" => {
                    set(item.get_mut("bufferView"));
                    if let Some(sparse) = item.get_mut("sparse") {
                        for part in ["indices", "values"] {
                            set(sparse.get_mut(part).and_then(|p| p.get_mut("bufferView")));
                        }
                    }
                }
                "images" => set(item.get_mut("bufferView")),
                _ => {
                    if let Some(prims) = item.get_mut("primitives").and_then(Value::as_array_mut) {
                        for prim in prims {
                            set(prim
                                .get_mut("extensions")
                                .and_then(|e| e.get_mut("KHR_draco_mesh_compression"))
                                .and_then(|d| d.get_mut("bufferView")));
                        }
                    }
                }
            }
        }
    }
}

/// Calls `f` with every buffer view index held outside accessors: by images and by
/// Draco-compressed primitives.
pub(crate) fn for_each_other_view_ref(doc: &Document, mut f: impl FnMut(usize)) {
    for img in doc.items("images") {
        if let Some(v) = json::index_field(&img, "bufferView") {
            f(v);
        }
    }
    for (_, mesh) in doc.items_containing("meshes", "KHR_draco_mesh_compression") {
        for prim in json::array(&mesh, "primitives") {
            let draco = prim
                .get("extensions")
                .and_then(|e| e.get("KHR_draco_mesh_compression"));
            if let Some(v) = draco.and_then(|d| json::index_field(d, "bufferView")) {
                f(v);
            }
        }
    }
}

/// Byte ranges of a buffer that something other than a buffer view's own range keeps alive:
/// `EXT_meshopt_compression` data, as `(view index, buffer, offset, length)`.
pub(crate) fn meshopt_ranges(doc: &Document) -> Vec<(usize, usize, u64, u64)> {
    let mut out = Vec::new();
    for (i, view) in doc.items_containing("bufferViews", "EXT_meshopt_compression") {
        let ext = view
            .get("extensions")
            .and_then(|e| e.get("EXT_meshopt_compression"));
        if let Some(ext) = ext {
            if let (Some(b), Some(len)) = (
                json::index_field(ext, "buffer"),
                json::u64_field(ext, "byteLength"),
            ) {
                out.push((i, b, json::u64_field(ext, "byteOffset").unwrap_or(0), len));
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn finds_extensions_and_references() {
        let doc = Document::from_value(json!({
            "extensionsUsed": ["KHR_texture_transform"],
            "materials": [{"extensions": {"VENDOR_magic": {}}, "extras": {"extensions": {"NOT_ME": 1}}}],
            "meshes": [{"primitives": [{"attributes": {"POSITION": 1}, "indices": 0, "targets": [{"POSITION": 4}]}]}],
            "skins": [{"inverseBindMatrices": 5}],
            "nodes": [{"extensions": {"EXT_mesh_gpu_instancing": {"attributes": {"TRANSLATION": 6}}}}],
            "animations": [{"samplers": [{"input": 2, "output": 3}, {"input": 2, "output": 7}]}]
        }));
        assert_eq!(
            extensions(&doc).into_iter().collect::<Vec<_>>(),
            [
                "EXT_mesh_gpu_instancing",
                "KHR_texture_transform",
                "VENDOR_magic"
            ]
        );
        assert_eq!(unknown_extensions(&doc), ["VENDOR_magic"]);
        let mut seen = Vec::new();
        for_each_accessor_ref(&doc, |a, s| a == 0 && s == 1, |i| seen.push(i));
        seen.sort();
        assert_eq!(seen, [0, 1, 2, 3, 4, 5, 6]);
    }
}
