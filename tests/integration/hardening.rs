//! Every input a pipeline meets: valid files from many exporters bake, broken ones are refused
//! cleanly (exit 1, an `error:` naming the file and the fault, nothing written, no temporary
//! file, the input byte-identical).

use std::path::{Path, PathBuf};

use serde_json::{Value, json};

use crate::builder::{Builder, glb};
use crate::util::{Expect, check_bake, out_dir, run, run_ok, scratch};

/// A mover with an uneven LINEAR translation, and the builder to add more to.
fn mover(b: &mut Builder) -> (usize, usize, usize) {
    let n = b.node(json!({ "name": "Mover" }));
    let t = b.times(&[0.0, 0.3, 1.7, 2.0]);
    let p = b.vec3s(&[
        [0.0, 0.0, 0.0],
        [2.0, 0.0, 0.0],
        [2.0, 1.0, 0.0],
        [0.0, 1.0, 1.0],
    ]);
    (n, t, p)
}

fn simple_animation(b: &mut Builder, n: usize, t: usize, p: usize) {
    b.push(
        "animations",
        json!({ "name": "Move",
            "channels": [{ "sampler": 0, "target": { "node": n, "path": "translation" } }],
            "samplers": [Builder::sampler(t, p, "LINEAR")] }),
    );
}

/// Bakes `input` into the validated outputs folder and checks it like any other bake.
fn bakes(test: &str, input: &Path, ext: &str) -> PathBuf {
    let out = out_dir(test).join(format!("out.{ext}"));
    run_ok([
        "bake",
        input.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "-q",
    ]);
    out
}

// ----- valid files that must bake -------------------------------------------------------------

#[test]
fn animation_pointer_to_translation_bakes_and_others_pass_through() {
    let dir = scratch("hard_pointer");
    let mut b = Builder::new("arcbake tests");
    let (n, t, p) = mover(&mut b);
    let m = b.material("Paint", [1.0, 0.0, 0.0, 1.0]);
    let mesh = b.box_mesh("Box", [0.2, 0.2, 0.2], m);
    b.doc["nodes"][n]["mesh"] = json!(mesh);
    let colors = b.floats(
        &[
            1.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 1.0, 0.0, 1.0, 0.0, 1.0, 1.0, 1.0, 1.0, 1.0,
        ],
        "VEC4",
        false,
        None,
    );
    let pointer = |ptr: String| json!({ "path": "pointer", "extensions": { "KHR_animation_pointer": { "pointer": ptr } } });
    b.push("animations", json!({ "name": "Pointers",
        "channels": [
            { "sampler": 0, "target": pointer(format!("/nodes/{n}/translation")) },
            { "sampler": 1, "target": pointer("/materials/0/pbrMetallicRoughness/baseColorFactor".into()) }
        ],
        "samplers": [Builder::sampler(t, p, "LINEAR"), Builder::sampler(t, colors, "LINEAR")] }));
    b.scene(&[n]);
    b.doc["extensionsUsed"] = json!(["KHR_animation_pointer"]);
    let input = dir.join("pointer.glb");
    b.write_glb(&input);
    let out = bakes("hard_pointer", &input, "glb");
    let (a, o) = (arcbake::load(&input).unwrap(), arcbake::load(&out).unwrap());
    let ca = a.channels().unwrap();
    let co = o.channels().unwrap();
    assert_eq!(ca[0].target, arcbake::Target::Translation);
    assert_eq!(ca[0].node, Some(n));
    assert_ne!(
        a.channel_data(&ca[0]).unwrap(),
        o.channel_data(&co[0]).unwrap(),
        "baked"
    );
    assert_eq!(
        a.channel_data(&ca[1]).unwrap(),
        o.channel_data(&co[1]).unwrap(),
        "passed through"
    );
    assert_eq!(
        a.json()["animations"][0]["channels"],
        o.json()["animations"][0]["channels"]
    );
    let source = a.track(&ca[0]).unwrap();
    let baked = o.track(&co[0]).unwrap();
    let d = arcbake::deviation(&source, &baked, &arcbake::SpeedCurve::Constant, 8).unwrap();
    assert!(d.profile < 1e-3 && d.path < 1e-6, "{d:?}");
}

#[test]
fn required_extensions_on_other_data_bake() {
    let dir = scratch("hard_required");
    let mut b = Builder::new("arcbake tests");
    let (n, t, p) = mover(&mut b);
    simple_animation(&mut b, n, t, p);
    // A quantized mesh (KHR_mesh_quantization: unsigned-short positions, padded to 8-byte
    // vertices) on another node.
    let pos: Vec<u8> = [[0u16, 0, 0, 0], [1000, 0, 0, 0], [0, 1000, 0, 0]]
        .iter()
        .flatten()
        .flat_map(|v| v.to_le_bytes())
        .collect();
    let view = b.view(&pos, Some(34962));
    b.doc["bufferViews"][view]["byteStride"] = json!(8);
    let acc = b.push(
        "accessors",
        json!({ "bufferView": view, "componentType": 5123, "count": 3,
        "type": "VEC3", "min": [0, 0, 0], "max": [1000, 1000, 0] }),
    );
    let uv = b.floats(&[0.0, 0.0, 1.0, 0.0, 0.0, 1.0], "VEC2", false, Some(34962));
    let mesh = b.push(
        "meshes",
        json!({ "primitives": [{ "attributes": { "POSITION": acc, "TEXCOORD_0": uv } }] }),
    );
    let quantized =
        b.node(json!({ "name": "Quantized", "mesh": mesh, "scale": [0.001, 0.001, 0.001] }));
    // A KTX2 texture (KHR_texture_basisu), referenced by a material on the quantized mesh.
    let ktx = b.view(b"\xABKTX 20\xBB\r\n\x1A\n placeholder", None);
    b.push(
        "images",
        json!({ "bufferView": ktx, "mimeType": "image/ktx2" }),
    );
    b.push(
        "textures",
        json!({ "extensions": { "KHR_texture_basisu": { "source": 0 } } }),
    );
    b.push(
        "materials",
        json!({ "pbrMetallicRoughness": { "baseColorTexture": { "index": 0 } } }),
    );
    b.doc["meshes"][mesh]["primitives"][0]["material"] = json!(0);
    b.scene(&[n, quantized]);
    b.doc["extensionsUsed"] = json!(["KHR_mesh_quantization", "KHR_texture_basisu"]);
    b.doc["extensionsRequired"] = json!(["KHR_mesh_quantization", "KHR_texture_basisu"]);
    let input = dir.join("required.glb");
    b.write_glb(&input);
    let out = bakes("hard_required", &input, "glb");
    let c = check_bake(&input, &out, &Expect::default());
    assert_eq!(c.baked, 1);
    assert_eq!(
        json_of(&out)["extensionsRequired"],
        json_of(&input)["extensionsRequired"]
    );
}

#[test]
fn meshopt_on_mesh_data_bakes_but_on_animation_data_is_refused() {
    let dir = scratch("hard_meshopt");
    let make = |animation_compressed: bool| {
        let mut b = Builder::new("arcbake tests");
        let (n, t, p) = mover(&mut b);
        simple_animation(&mut b, n, t, p);
        // The "compressed" bytes live in buffer 1 (a data buffer written separately), the view
        // itself in a fallback buffer without data.
        let compressed = vec![0xA0u8; 40];
        let target_view = if animation_compressed {
            json!(b.doc["accessors"][p]["bufferView"])
        } else {
            json!(null)
        };
        let view = b.push("bufferViews", json!({ "buffer": 2, "byteLength": 36, "byteStride": 12,
            "extensions": { "EXT_meshopt_compression": { "buffer": 1, "byteLength": 40, "byteStride": 12,
                "count": 3, "mode": "ATTRIBUTES" } } }));
        let acc = b.push(
            "accessors",
            json!({ "bufferView": view, "componentType": 5126, "count": 3,
            "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0] }),
        );
        b.push(
            "meshes",
            json!({ "primitives": [{ "attributes": { "POSITION": acc } }] }),
        );
        let other = b.node(json!({ "name": "Compressed", "mesh": 0 }));
        b.scene(&[n, other]);
        b.doc["extensionsUsed"] = json!(["EXT_meshopt_compression"]);
        b.doc["extensionsRequired"] = json!(["EXT_meshopt_compression"]);
        let mut doc = b.embedded();
        let data = base64_data(&compressed);
        doc["buffers"]
            .as_array_mut()
            .unwrap()
            .push(json!({ "byteLength": 40, "uri": data }));
        doc["buffers"]
            .as_array_mut()
            .unwrap()
            .push(json!({ "byteLength": 36,
            "extensions": { "EXT_meshopt_compression": { "fallback": true } } }));
        if let Some(v) = target_view.as_u64() {
            // Compress the animation output's view instead.
            let ext = doc["bufferViews"][view]["extensions"].clone();
            doc["bufferViews"][v as usize]["extensions"] = ext;
        }
        doc
    };
    let ok = dir.join("mesh_only.gltf");
    std::fs::write(&ok, serde_json::to_string_pretty(&make(false)).unwrap()).unwrap();
    let out = bakes("hard_meshopt", &ok, "gltf");
    check_bake(&ok, &out, &Expect::default());
    let bad = dir.join("animation.gltf");
    std::fs::write(&bad, serde_json::to_string_pretty(&make(true)).unwrap()).unwrap();
    refused(
        &bad,
        "is compressed with EXT_meshopt_compression, which arcbake cannot decode",
    );
}

fn base64_data(bytes: &[u8]) -> String {
    use base64::Engine;
    format!(
        "data:application/octet-stream;base64,{}",
        base64::engine::general_purpose::STANDARD.encode(bytes)
    )
}

fn json_of(path: &Path) -> Value {
    arcbake::load(path).unwrap().json().clone()
}

#[test]
fn sparse_normalized_strided_and_several_buffers_bake() {
    let dir = scratch("hard_layouts");
    std::fs::create_dir_all(dir.join("sub dir")).unwrap();
    let mut b = Builder::new("arcbake tests");
    let n = b.node(json!({ "name": "Mover" }));
    // Interleaved mesh data (byteStride 24: position + normal).
    let mut inter = Vec::new();
    for (p, nm) in [
        ([0.0f32, 0.0, 0.0], [0.0f32, 0.0, 1.0]),
        ([1.0, 0.0, 0.0], [0.0, 0.0, 1.0]),
        ([0.0, 1.0, 0.0], [0.0, 0.0, 1.0]),
    ] {
        for c in p.iter().chain(&nm) {
            inter.extend(c.to_le_bytes());
        }
    }
    let iv = b.view(&inter, Some(34962));
    b.doc["bufferViews"][iv]["byteStride"] = json!(24);
    let pa = b.push(
        "accessors",
        json!({ "bufferView": iv, "componentType": 5126, "count": 3, "type": "VEC3",
        "min": [0, 0, 0], "max": [1, 1, 0] }),
    );
    let na = b.push("accessors", json!({ "bufferView": iv, "byteOffset": 12, "componentType": 5126, "count": 3, "type": "VEC3" }));
    let mesh = b.push(
        "meshes",
        json!({ "primitives": [{ "attributes": { "POSITION": pa, "NORMAL": na } }] }),
    );
    b.doc["nodes"][n]["mesh"] = json!(mesh);
    // Translation: a sparse accessor over zeros (no bufferView) moving keys 1 and 3.
    let t = b.times(&[0.0, 0.5, 1.0, 2.5]);
    let idx = b.view(&[1u8, 3, 0, 0], None);
    let vals: Vec<u8> = [[3.0f32, 0.0, 0.0], [3.0, 2.0, 1.0]]
        .iter()
        .flatten()
        .flat_map(|v| v.to_le_bytes())
        .collect();
    let vv = b.view(&vals, None);
    let p = b.push("accessors", json!({ "componentType": 5126, "count": 4, "type": "VEC3",
        "sparse": { "count": 2, "indices": { "bufferView": idx, "componentType": 5121 }, "values": { "bufferView": vv } } }));
    // Rotation as normalized shorts.
    let q: Vec<u8> = [
        [0i16, 0, 0, 32767],
        [0, 23170, 0, 23170],
        [0, 32767, 0, 0],
        [0, 23170, 0, -23170],
    ]
    .iter()
    .flatten()
    .flat_map(|v| v.to_le_bytes())
    .collect();
    let qv = b.view(&q, None);
    let r = b.push("accessors", json!({ "bufferView": qv, "componentType": 5122, "normalized": true, "count": 4, "type": "VEC4" }));
    b.push(
        "animations",
        json!({ "name": "Layouts",
        "channels": [{ "sampler": 0, "target": { "node": n, "path": "translation" } },
                     { "sampler": 1, "target": { "node": n, "path": "rotation" } }],
        "samplers": [Builder::sampler(t, p, "LINEAR"), Builder::sampler(t, r, "LINEAR")] }),
    );
    b.scene(&[n]);
    // Move the animation data into a second, external buffer with a percent-encoded URI in a
    // sub folder; keep the mesh in buffer 0.
    let mut doc = b.embedded();
    let anim_views = [
        doc["accessors"][t]["bufferView"].as_u64().unwrap() as usize,
        idx,
        vv,
        qv,
    ];
    let bin0 = b.bin.clone();
    let mut bin1 = Vec::new();
    for &v in &anim_views {
        let view = &mut doc["bufferViews"][v];
        let (off, len) = (
            view["byteOffset"].as_u64().unwrap() as usize,
            view["byteLength"].as_u64().unwrap() as usize,
        );
        while bin1.len() % 4 != 0 {
            bin1.push(0);
        }
        view["buffer"] = json!(1);
        view["byteOffset"] = json!(bin1.len());
        bin1.extend_from_slice(&bin0[off..off + len]);
    }
    std::fs::write(dir.join("sub dir/anim data.bin"), &bin1).unwrap();
    doc["buffers"]
        .as_array_mut()
        .unwrap()
        .push(json!({ "byteLength": bin1.len(), "uri": "sub%20dir/anim%20data.bin" }));
    let input = dir.join("layouts.gltf");
    std::fs::write(&input, serde_json::to_string_pretty(&doc).unwrap()).unwrap();
    for ext in ["glb", "gltf"] {
        let out = out_dir(&format!("hard_layouts_{ext}")).join(format!("layouts.{ext}"));
        run_ok([
            "bake",
            input.to_str().unwrap(),
            "-o",
            out.to_str().unwrap(),
            "-q",
        ]);
        let c = check_bake(&input, &out, &Expect::default());
        assert_eq!(c.baked, 1);
        if ext == "gltf" {
            // The external buffer keeps its file, found from the output's folder.
            let uri = json_of(&out)["buffers"][1]["uri"]
                .as_str()
                .unwrap()
                .to_string();
            assert!(uri.ends_with("sub%20dir/anim%20data.bin"), "{uri}");
        }
    }
}

#[test]
fn glb_without_bin_chunk_bakes() {
    let dir = scratch("hard_nobin");
    let mut b = Builder::new("arcbake tests");
    let (n, t, p) = mover(&mut b);
    simple_animation(&mut b, n, t, p);
    b.scene(&[n]);
    // All data in an external buffer: the GLB has a JSON chunk only.
    std::fs::write(dir.join("data.bin"), &b.bin).unwrap();
    let mut doc = b.doc.clone();
    doc["buffers"] = json!([{ "byteLength": b.bin.len(), "uri": "data.bin" }]);
    let input = dir.join("nobin.glb");
    std::fs::write(&input, glb(&doc, &[])).unwrap();
    let out = bakes("hard_nobin", &input, "glb");
    check_bake(&input, &out, &Expect::default());
    assert!(
        json_of(&out)["buffers"][0].get("uri").is_none(),
        "the output embeds buffer 0"
    );
}

// ----- broken files that must be refused ------------------------------------------------------

/// Runs a bake that must fail: exit 1, `error:` naming the file with `message`, no output, no
/// temporary file, input unchanged.
fn refused(input: &Path, message: &str) {
    let before = std::fs::read(input).ok();
    let dir = scratch(&format!(
        "refused_{}",
        input.file_stem().unwrap().to_string_lossy()
    ));
    let out = dir.join("out.glb");
    let r = run(["bake", input.to_str().unwrap(), "-o", out.to_str().unwrap()]);
    assert_eq!(
        r.code,
        1,
        "{}: exit {} — {}",
        input.display(),
        r.code,
        r.stderr
    );
    assert!(r.stderr.starts_with("error: "), "{}", r.stderr);
    let name = input.file_name().unwrap().to_string_lossy();
    assert!(
        r.stderr.contains(name.as_ref()),
        "the error names the file: {}",
        r.stderr
    );
    assert!(
        r.stderr.contains(message),
        "expected {message:?} in: {}",
        r.stderr
    );
    assert!(!r.stderr.contains("panicked"), "{}", r.stderr);
    assert!(!out.exists(), "an output was written");
    let leftovers: Vec<_> = std::fs::read_dir(&dir).unwrap().flatten().collect();
    assert!(leftovers.is_empty(), "files left behind: {leftovers:?}");
    assert_eq!(std::fs::read(input).ok(), before, "the input changed");
}

fn write(dir: &Path, name: &str, bytes: &[u8]) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, bytes).unwrap();
    p
}

fn good_glb() -> Vec<u8> {
    let mut b = Builder::new("arcbake tests");
    let (n, t, p) = mover(&mut b);
    simple_animation(&mut b, n, t, p);
    b.scene(&[n]);
    b.glb_bytes()
}

/// A valid document to break: buffer embedded, one animation.
fn good_doc() -> (Value, Builder) {
    let mut b = Builder::new("arcbake tests");
    let (n, t, p) = mover(&mut b);
    simple_animation(&mut b, n, t, p);
    b.scene(&[n]);
    (b.embedded(), b)
}

fn doc_file(dir: &Path, name: &str, doc: &Value) -> PathBuf {
    write(
        dir,
        name,
        serde_json::to_string_pretty(doc).unwrap().as_bytes(),
    )
}

#[test]
fn empty_file() {
    let d = scratch("broken_empty");
    refused(&write(&d, "empty.glb", b""), "the file is empty");
}

#[test]
fn glb_shorter_than_its_header() {
    let d = scratch("broken_short");
    refused(
        &write(&d, "short.glb", b"glTF\x02\0\0"),
        "shorter than its 12-byte header",
    );
}

#[test]
fn glb_with_bad_magic() {
    let d = scratch("broken_magic");
    let mut g = good_glb();
    g[..4].copy_from_slice(b"gLTf");
    refused(&write(&d, "magic.glb", &g), "bad magic");
}

#[test]
fn glb_version_1() {
    let d = scratch("broken_v1");
    let mut g = good_glb();
    g[4] = 1;
    refused(&write(&d, "v1.glb", &g), "GLB version 1 is not supported");
}

#[test]
fn glb_truncated_inside_a_chunk() {
    let d = scratch("broken_trunc");
    let mut g = good_glb();
    let n = g.len() - 20;
    g.truncate(n);
    // Keep the header's length honest, so the chunk itself is what is cut.
    g[8..12].copy_from_slice(&(n as u32).to_le_bytes());
    refused(&write(&d, "truncated.glb", &g), "truncated inside chunk 1");
}

#[test]
fn glb_json_chunk_length_past_the_end() {
    let d = scratch("broken_jsonlen");
    let mut g = good_glb();
    g[12..16].copy_from_slice(&100_000u32.to_le_bytes());
    refused(&write(&d, "jsonlen.glb", &g), "truncated inside chunk 0");
}

#[test]
fn png_renamed_glb() {
    let d = scratch("broken_png");
    let png = b"\x89PNG\r\n\x1a\n\0\0\0\rIHDR\0\0\0\x01\0\0\0\x01\x08\x06\0\0\0\x1f\x15\xc4\x89";
    refused(&write(&d, "picture.glb", png), "not a GLB file: bad magic");
}

#[test]
fn json_syntax_error() {
    let d = scratch("broken_json");
    refused(
        &write(&d, "syntax.gltf", b"{\"asset\": {\"version\": \"2.0\"},, }"),
        "invalid JSON",
    );
}

#[test]
fn missing_external_bin() {
    let d = scratch("broken_missing_bin");
    let (mut doc, b) = good_doc();
    doc["buffers"][0] = json!({ "byteLength": b.bin.len(), "uri": "gone.bin" });
    refused(&doc_file(&d, "missing.gltf", &doc), "buffer 0: cannot read");
}

#[test]
fn bin_shorter_than_its_byte_length() {
    let d = scratch("broken_short_bin");
    let (mut doc, b) = good_doc();
    write(&d, "short.bin", &b.bin[..b.bin.len() / 2]);
    doc["buffers"][0] = json!({ "byteLength": b.bin.len(), "uri": "short.bin" });
    refused(&doc_file(&d, "shortbin.gltf", &doc), "but byteLength says");
}

#[test]
fn buffer_view_past_its_buffer() {
    let d = scratch("broken_view");
    let (mut doc, _) = good_doc();
    doc["bufferViews"][1]["byteOffset"] = json!(100_000);
    refused(
        &doc_file(&d, "view.gltf", &doc),
        "bufferView 1: bytes 100000..",
    );
}

#[test]
fn accessor_past_its_buffer_view() {
    let d = scratch("broken_accessor");
    let (mut doc, _) = good_doc();
    doc["accessors"][1]["count"] = json!(40);
    refused(
        &doc_file(&d, "accessor.gltf", &doc),
        "accessor 1: 40 elements",
    );
}

#[test]
fn accessor_count_of_four_billion_on_a_small_buffer() {
    let d = scratch("broken_count");
    let (mut doc, _) = good_doc();
    doc["accessors"][0]["count"] = json!(4_000_000_000u64);
    refused(
        &doc_file(&d, "count.gltf", &doc),
        "accessor 0: 4000000000 elements",
    );
    // Without a buffer view, the zeros it would need are not justified by the file either.
    let (mut doc, _) = good_doc();
    doc["accessors"][0] =
        json!({ "componentType": 5126, "count": 4_000_000_000u64, "type": "SCALAR" });
    doc["accessors"][1] =
        json!({ "componentType": 5126, "count": 4_000_000_000u64, "type": "VEC3" });
    refused(
        &doc_file(&d, "zeros.gltf", &doc),
        "more than the file can justify",
    );
}

#[test]
fn dangling_sampler_accessor_and_node_indices() {
    let d = scratch("broken_dangling");
    let (mut doc, _) = good_doc();
    doc["animations"][0]["channels"][0]["sampler"] = json!(5);
    refused(
        &doc_file(&d, "sampler.gltf", &doc),
        "animation 0 (\"Move\") channel 0: sampler 5 does not exist",
    );
    let (mut doc, _) = good_doc();
    doc["animations"][0]["samplers"][0]["output"] = json!(99);
    refused(
        &doc_file(&d, "accessor_index.gltf", &doc),
        "output accessor 99 does not exist",
    );
    let (mut doc, _) = good_doc();
    doc["animations"][0]["channels"][0]["target"]["node"] = json!(7);
    refused(
        &doc_file(&d, "node.gltf", &doc),
        "target node 7 does not exist",
    );
}

#[test]
fn unknown_interpolation() {
    let d = scratch("broken_interp");
    let (mut doc, _) = good_doc();
    doc["animations"][0]["samplers"][0]["interpolation"] = json!("BOUNCY");
    refused(
        &doc_file(&d, "interp.gltf", &doc),
        "sampler 0: unknown interpolation \"BOUNCY\"",
    );
}

#[test]
fn cubicspline_output_count_not_three_times_input() {
    let d = scratch("broken_cubic_count");
    let (mut doc, _) = good_doc();
    doc["animations"][0]["samplers"][0]["interpolation"] = json!("CUBICSPLINE");
    refused(
        &doc_file(&d, "cubic.gltf", &doc),
        "CUBICSPLINE output accessor 1 has 4 elements for 4 keys (expected three per key)",
    );
}

#[test]
fn nan_or_infinite_times_or_values() {
    let d = scratch("broken_nan");
    for (name, accessor, index, value, message) in [
        ("nan_time.gltf", 0, 2, f32::NAN, "key time 2 is not finite"),
        (
            "inf_time.gltf",
            0,
            1,
            f32::INFINITY,
            "key time 1 is not finite",
        ),
        (
            "nan_value.gltf",
            1,
            4,
            f32::NAN,
            "output element 1 is not finite",
        ),
    ] {
        let (_, mut b) = good_doc();
        let off = b.doc["bufferViews"][accessor]["byteOffset"]
            .as_u64()
            .unwrap() as usize
            + 4 * index;
        b.bin[off..off + 4].copy_from_slice(&value.to_le_bytes());
        refused(&doc_file(&d, name, &b.embedded()), message);
    }
    // In a channel that is not baked (rotation) too.
    let (_, mut b) = good_doc();
    let q = b.quats(&[
        [0.0, 0.0, 0.0, 1.0],
        [0.0, f32::NAN, 0.0, 1.0],
        [0.0, 0.0, 0.0, 1.0],
        [0.0, 0.0, 0.0, 1.0],
    ]);
    b.doc["animations"][0]["samplers"]
        .as_array_mut()
        .unwrap()
        .push(Builder::sampler(0, q, "LINEAR"));
    b.doc["animations"][0]["channels"]
        .as_array_mut()
        .unwrap()
        .push(json!({ "sampler": 1, "target": { "node": 0, "path": "rotation" } }));
    refused(
        &doc_file(&d, "nan_rotation.gltf", &b.embedded()),
        "sampler 1 (output accessor",
    );
}

/// Times that go back are refused; two equal times (a jump) are accepted, see `writing`.
#[test]
fn non_increasing_key_times() {
    let d = scratch("broken_times");
    let (_, mut b) = good_doc();
    let off = b.doc["bufferViews"][0]["byteOffset"].as_u64().unwrap() as usize;
    b.bin[off + 8..off + 12].copy_from_slice(&0.1f32.to_le_bytes());
    refused(
        &doc_file(&d, "times.gltf", &b.embedded()),
        "key times decrease at key 2 (0.3 then 0.1)",
    );
}

#[test]
fn output_in_a_folder_that_cannot_be_made_or_that_is_a_folder() {
    let d = scratch("broken_outputs");
    let input = write(&d, "good.glb", &good_glb());
    let before = std::fs::read(&input).unwrap();
    // A missing folder is created; one under a regular file cannot be.
    std::fs::write(d.join("plain"), "a file").unwrap();
    for (out, message, named) in [
        (
            d.join("plain/deeper/out.glb"),
            "cannot create folder",
            "plain/deeper",
        ),
        (
            d.join("a_folder.glb"),
            "the output is a folder",
            "a_folder.glb",
        ),
    ] {
        if out.file_name().unwrap() == "a_folder.glb" {
            std::fs::create_dir_all(&out).unwrap();
        }
        let r = run(["bake", input.to_str().unwrap(), "-o", out.to_str().unwrap()]);
        assert_eq!(r.code, 1);
        assert!(
            r.stderr.contains(message) && r.stderr.contains(named),
            "{}",
            r.stderr
        );
    }
    assert_eq!(std::fs::read(&input).unwrap(), before);
}

// ----- faults ---------------------------------------------------------------------------------

/// A write that fails half-way (the file-size limit of the process is one block, and the
/// signal that would kill it is ignored, so `write` returns an error) leaves neither a partial
/// output nor a temporary file.
#[test]
fn failing_write_leaves_nothing_behind() {
    let d = scratch("fault_write");
    let input = write(&d, "good.glb", &good_glb());
    let out_folder = d.join("out");
    std::fs::create_dir_all(&out_folder).unwrap();
    for name in ["out.glb", "out.gltf"] {
        let out = out_folder.join(name);
        let script = format!(
            "ulimit -f 1; trap '' XFSZ; exec '{}' bake '{}' -o '{}' --duration 60",
            env!("CARGO_BIN_EXE_arcbake"),
            input.display(),
            out.display()
        );
        let r = std::process::Command::new("sh")
            .arg("-c")
            .arg(&script)
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&r.stderr);
        assert_eq!(r.status.code(), Some(1), "{stderr}");
        assert!(stderr.contains("cannot write"), "{stderr}");
        let left: Vec<_> = std::fs::read_dir(&out_folder)
            .unwrap()
            .flatten()
            .map(|e| e.file_name())
            .collect();
        assert!(left.is_empty(), "left behind: {left:?}");
    }
}
