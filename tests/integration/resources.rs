//! Outputs a pipeline can ship: images and buffers in other files embedded into a `.glb`,
//! copied next to a `.gltf` written elsewhere (once per run when shared), or referenced as
//! before; moved anywhere, every output still validates.

use std::path::{Path, PathBuf};
use std::process::Command;

use serde_json::{Value, json};

use crate::builder::Builder;
use crate::util::{Run, out_dir, scratch};

/// Runs `arcbake` with `args` in the folder `cwd`.
fn arcbake_in(cwd: &Path, args: &[&str]) -> Run {
    let out = Command::new(env!("CARGO_BIN_EXE_arcbake"))
        .args(args)
        .current_dir(cwd)
        .output()
        .expect("the binary runs");
    Run {
        code: out.status.code().unwrap_or(-1),
        stdout: String::from_utf8_lossy(&out.stdout).into_owned(),
        stderr: String::from_utf8_lossy(&out.stderr).into_owned(),
    }
}

fn ok(cwd: &Path, args: &[&str]) -> Run {
    let r = arcbake_in(cwd, args);
    assert_eq!(r.code, 0, "arcbake {}:\n{}", args.join(" "), r.stderr);
    r
}

/// A 2×2 PNG whose pixels depend on `seed`.
fn png(path: &Path, seed: u8) {
    image::RgbaImage::from_fn(2, 2, |x, y| {
        image::Rgba([seed, x as u8 * 200, y as u8 * 200, 255])
    })
    .save(path)
    .unwrap();
}

/// `tree/assets/`: `models/<name>.gltf` with buffer 0 in `buffers/main data.bin` and its
/// texture coordinates in a second buffer `buffers/uv set.bin`, images `textures/albedo
/// map.png` (shared by two materials) and `textures/rough.png` (no `mimeType`), all by
/// percent-encoded URIs; `models/second/other.gltf` uses the same albedo image.
fn shippable_tree(tree: &Path) -> PathBuf {
    let assets = tree.join("assets");
    for d in ["models/second", "buffers", "textures"] {
        std::fs::create_dir_all(assets.join(d)).unwrap();
    }
    png(&assets.join("textures/albedo map.png"), 10);
    png(&assets.join("textures/rough.png"), 99);
    write_scene(
        &assets,
        "models/Scene One.gltf",
        "../",
        "main data",
        "uv set",
    );
    write_scene(
        &assets,
        "models/second/other.gltf",
        "../../",
        "other",
        "other uv",
    );
    assets
}

/// One scene file at `assets/<rel>`, whose URIs climb `up` to the assets folder.
fn write_scene(assets: &Path, rel: &str, up: &str, main: &str, uv: &str) {
    let mut b = Builder::new("arcbake resources test");
    let m0 = b.material("painted", [1.0, 1.0, 1.0, 1.0]);
    let m1 = b.material("worn", [0.5, 0.5, 0.5, 1.0]);
    b.doc["materials"][m0]["pbrMetallicRoughness"]["baseColorTexture"] = json!({ "index": 0 });
    b.doc["materials"][m1]["pbrMetallicRoughness"]["baseColorTexture"] = json!({ "index": 0 });
    b.doc["materials"][m1]["pbrMetallicRoughness"]["metallicRoughnessTexture"] =
        json!({ "index": 1 });
    let mesh0 = b.box_mesh("crate", [0.5, 0.5, 0.5], m0);
    let mesh1 = b.box_mesh("barrel", [0.3, 0.6, 0.3], m1);
    // Texture coordinates, 24 per box, in the second buffer.
    let uvs: Vec<u8> = (0..24)
        .flat_map(|i| [(i % 2) as f32, ((i / 2) % 2) as f32])
        .flat_map(f32::to_le_bytes)
        .collect();
    let view = b.push(
        "bufferViews",
        json!({ "buffer": 1, "byteLength": uvs.len(), "target": 34962 }),
    );
    let acc = b.push(
        "accessors",
        json!({ "bufferView": view, "componentType": 5126, "count": 24, "type": "VEC2" }),
    );
    for mesh in [mesh0, mesh1] {
        b.doc["meshes"][mesh]["primitives"][0]["attributes"]["TEXCOORD_0"] = json!(acc);
    }
    let enc = |s: &str| s.replace(' ', "%20");
    b.push("samplers", json!({ "magFilter": 9729 }));
    b.push("textures", json!({ "source": 0, "sampler": 0 }));
    b.push("textures", json!({ "source": 1 }));
    b.push(
        "images",
        json!({ "uri": format!("{up}textures/albedo%20map.png"), "mimeType": "image/png" }),
    );
    b.push(
        "images",
        json!({ "uri": format!("{up}textures/rough.png") }),
    );
    let t = b.times(&[0.0, 0.2, 1.5, 2.0]);
    let v = b.vec3s(&[
        [0.0, 0.0, 0.0],
        [1.0, 0.0, 0.0],
        [2.0, 0.0, 1.0],
        [4.0, 0.0, 1.0],
    ]);
    let n0 = b.node(json!({ "name": "Crate", "mesh": mesh0 }));
    let n1 = b.node(json!({ "name": "Barrel", "mesh": mesh1, "translation": [2.0, 0.0, 0.0] }));
    b.scene(&[n0, n1]);
    b.push(
        "animations",
        json!({ "name": "Slide", "samplers": [Builder::sampler(t, v, "LINEAR")],
                 "channels": [{ "sampler": 0, "target": { "node": n0, "path": "translation" } }] }),
    );
    let mut doc = b.doc.clone();
    doc["buffers"] = json!([
        { "uri": format!("{up}buffers/{}.bin", enc(main)), "byteLength": b.bin.len() },
        { "uri": format!("{up}buffers/{}.bin", enc(uv)), "byteLength": uvs.len() },
    ]);
    std::fs::write(assets.join(format!("buffers/{main}.bin")), &b.bin).unwrap();
    std::fs::write(assets.join(format!("buffers/{uv}.bin")), &uvs).unwrap();
    let text = serde_json::to_string_pretty(&doc).unwrap();
    std::fs::write(assets.join(rel), text).unwrap();
}

/// The validator's errors for `file` and the codes of its messages; `None` when it is not
/// installed.
fn validate(file: &Path) -> Option<(u64, Vec<String>)> {
    let tools = Path::new(env!("CARGO_MANIFEST_DIR")).join("tools");
    if !tools.join("node_modules/gltf-validator").is_dir() {
        if std::env::var("ARCBAKE_REQUIRE_NODE_TOOLS").as_deref() == Ok("1") {
            panic!("the validator is required but not installed in tools/");
        }
        eprintln!(
            "NOTE: no gltf-validator in tools/: not validating {}",
            file.display()
        );
        return None;
    }
    let out = Command::new("node")
        .arg(tools.join("validate.mjs"))
        .arg("--json")
        .arg(file)
        .output()
        .expect("node runs");
    let v: Value = serde_json::from_slice(&out.stdout).expect("validator JSON");
    let codes = v["messages"]
        .as_array()
        .into_iter()
        .flatten()
        .map(|m| format!("{} {}", m["code"], m["message"]))
        .collect();
    Some((v["errors"].as_u64().unwrap(), codes))
}

fn assert_valid(file: &Path) {
    if let Some((errors, codes)) = validate(file) {
        assert_eq!(errors, 0, "{}: {codes:#?}", file.display());
        assert!(
            !codes.iter().any(|c| c.contains("IO_ERROR")),
            "{}: {codes:#?}",
            file.display()
        );
    }
}

fn json_of(path: &Path) -> Value {
    serde_json::from_slice(&std::fs::read(path).unwrap()).unwrap()
}

/// The JSON chunk and BIN chunk of a GLB.
fn glb_parts(bytes: &[u8]) -> (Value, Vec<u8>) {
    let json_len = u32::from_le_bytes(bytes[12..16].try_into().unwrap()) as usize;
    let doc = serde_json::from_slice(&bytes[20..20 + json_len]).unwrap();
    let at = 20 + json_len;
    let bin_len = u32::from_le_bytes(bytes[at..at + 4].try_into().unwrap()) as usize;
    (doc, bytes[at + 8..at + 8 + bin_len].to_vec())
}

fn every_uri(doc: &Value) -> Vec<String> {
    ["images", "buffers"]
        .iter()
        .flat_map(|k| doc[k].as_array().cloned().unwrap_or_default())
        .filter_map(|i| i["uri"].as_str().map(str::to_string))
        .collect()
}

/// Renames `from` to a fresh folder `to` (the output tree moved elsewhere).
fn moved(from: &Path, to: &Path) -> PathBuf {
    let _ = std::fs::remove_dir_all(to);
    std::fs::create_dir_all(to.parent().unwrap()).unwrap();
    std::fs::rename(from, to).unwrap();
    to.to_path_buf()
}

#[test]
fn a_glb_from_a_gltf_with_external_files_holds_them_all() {
    let tree = scratch("resources_glb");
    let assets = shippable_tree(&tree);
    // A third image names the albedo file again (by another spelling): stored once.
    let scene = assets.join("models/Scene One.gltf");
    let mut doc = json_of(&scene);
    doc["images"]
        .as_array_mut()
        .unwrap()
        .push(json!({ "uri": "./../textures/albedo map.png" }));
    doc["textures"]
        .as_array_mut()
        .unwrap()
        .push(json!({ "source": 2 }));
    doc["materials"][1]["emissiveTexture"] = json!({ "index": 2 });
    std::fs::write(&scene, serde_json::to_string(&doc).unwrap()).unwrap();
    let made = tree.join("made");
    std::fs::create_dir_all(&made).unwrap();
    ok(
        &tree,
        &[
            "bake",
            "assets/models/Scene One.gltf",
            "-o",
            "made/scene.glb",
            "-q",
        ],
    );
    // Moved away from the inputs, which are then removed too: the GLB needs nothing else.
    let shipped = moved(&made, &out_dir("resources_glb").join("shipped"));
    std::fs::remove_dir_all(&assets).unwrap();
    let glb = shipped.join("scene.glb");
    let bytes = std::fs::read(&glb).unwrap();
    let (doc, bin) = glb_parts(&bytes);
    assert_eq!(
        every_uri(&doc),
        Vec::<String>::new(),
        "no external URI is left"
    );
    assert_eq!(
        doc["buffers"].as_array().unwrap().len(),
        1,
        "one buffer: BIN"
    );
    let images = doc["images"].as_array().unwrap();
    assert_eq!(images.len(), 3);
    let view_of =
        |i: usize| &doc["bufferViews"][images[i]["bufferView"].as_u64().unwrap() as usize];
    assert_eq!(
        view_of(2)["byteOffset"],
        view_of(0)["byteOffset"],
        "one copy of the bytes"
    );
    assert_eq!(images[2]["mimeType"], "image/png");
    for (i, seed) in [(0, 10u8), (1, 99)] {
        let img = &images[i];
        assert_eq!(
            img["mimeType"], "image/png",
            "image {i}, inferred for image 1"
        );
        let view = &doc["bufferViews"][img["bufferView"].as_u64().unwrap() as usize];
        let at = view["byteOffset"].as_u64().unwrap_or(0) as usize;
        let len = view["byteLength"].as_u64().unwrap() as usize;
        let expect = tree.join(format!("expected{i}.png"));
        png(&expect, seed);
        assert_eq!(
            &bin[at..at + len],
            &std::fs::read(&expect).unwrap()[..],
            "image {i}'s bytes are the file's"
        );
    }
    // Both materials still share image 0 through texture 0.
    assert_eq!(doc["textures"][0]["source"], 0);
    let reread = arcbake::load(&glb).expect("the GLB reads on its own");
    assert_eq!(reread.channels().unwrap().len(), 1);
    assert_valid(&glb);
}

#[test]
fn a_batch_to_gltf_copies_what_it_references_once_and_moves_anywhere() {
    let tree = scratch("resources_batch");
    let assets = shippable_tree(&tree);
    let baked = tree.join("baked");
    ok(&tree, &["bake", "assets", "--out-dir", "baked", "-q"]);
    let scene = baked.join("models/Scene One.gltf");
    let other = baked.join("models/second/other.gltf");
    // The same relative paths as in the input tree: URIs unchanged.
    let doc = json_of(&scene);
    assert_eq!(doc["images"][0]["uri"], "../textures/albedo%20map.png");
    assert_eq!(doc["images"][1]["uri"], "../textures/rough.png");
    assert_eq!(doc["buffers"][1]["uri"], "../buffers/uv%20set.bin");
    assert_eq!(
        json_of(&other)["images"][0]["uri"],
        "../../textures/albedo%20map.png"
    );
    // The shared image is one file in the baked tree, with the input's bytes.
    let mut pngs = Vec::new();
    collect(&baked, &mut pngs, "png");
    pngs.sort();
    assert_eq!(
        pngs,
        vec![
            baked.join("textures/albedo map.png"),
            baked.join("textures/rough.png")
        ]
    );
    assert_eq!(
        std::fs::read(baked.join("textures/albedo map.png")).unwrap(),
        std::fs::read(assets.join("textures/albedo map.png")).unwrap()
    );
    let mut temps = Vec::new();
    collect(&baked, &mut temps, "tmp");
    assert!(temps.is_empty(), "no temporary file left: {temps:?}");
    // Moved anywhere, the tree is whole: it reads without --allow-outside and validates.
    let shipped = moved(&baked, &out_dir("resources_batch").join("elsewhere/baked"));
    std::fs::remove_dir_all(&assets).unwrap();
    for f in ["models/Scene One.gltf", "models/second/other.gltf"] {
        let file = shipped.join(f);
        arcbake::load_with(&file, &arcbake::Access::new(&shipped))
            .unwrap_or_else(|e| panic!("{f}: {e}"));
        assert_valid(&file);
    }
}

fn collect(dir: &Path, out: &mut Vec<PathBuf>, ext: &str) {
    for e in std::fs::read_dir(dir).unwrap().flatten() {
        let p = e.path();
        if p.is_dir() {
            collect(&p, out, ext);
        } else if p.extension().is_some_and(|x| x == ext) {
            out.push(p);
        }
    }
}

#[test]
fn a_gltf_with_a_single_output_elsewhere_copies_inside_its_folder() {
    let tree = scratch("resources_single");
    shippable_tree(&tree);
    std::fs::create_dir_all(tree.join("out")).unwrap();
    ok(
        &tree,
        &[
            "bake",
            "assets/models/Scene One.gltf",
            "-o",
            "out/scene.gltf",
            "-q",
        ],
    );
    // `../textures/…` would leave the output folder: the copy loses the `..`.
    let doc = json_of(&tree.join("out/scene.gltf"));
    assert_eq!(doc["images"][0]["uri"], "textures/albedo%20map.png");
    assert_eq!(doc["buffers"][0]["uri"], "scene.bin");
    assert_eq!(doc["buffers"][1]["uri"], "buffers/uv%20set.bin");
    assert!(tree.join("out/textures/albedo map.png").is_file());
    assert!(
        !tree.join("textures").exists(),
        "nothing outside the output folder"
    );
    let shipped = moved(&tree.join("out"), &out_dir("resources_single").join("out"));
    assert_valid(&shipped.join("scene.gltf"));
}

#[test]
fn embed_puts_images_in_data_uris_of_a_gltf() {
    let tree = scratch("resources_embed_gltf");
    shippable_tree(&tree);
    std::fs::create_dir_all(tree.join("out")).unwrap();
    ok(
        &tree,
        &[
            "bake",
            "assets/models/Scene One.gltf",
            "-o",
            "out/scene.gltf",
            "--embed",
            "-q",
        ],
    );
    let doc = json_of(&tree.join("out/scene.gltf"));
    for u in every_uri(&doc) {
        assert!(u.starts_with("data:"), "{}", &u[..u.len().min(40)]);
    }
    assert!(
        doc["images"][1]["uri"]
            .as_str()
            .unwrap()
            .starts_with("data:image/png;base64,"),
        "the type comes from the bytes"
    );
    let entries: Vec<_> = std::fs::read_dir(tree.join("out")).unwrap().collect();
    assert_eq!(entries.len(), 1, "one file, nothing beside it");
    let shipped = moved(
        &tree.join("out"),
        &out_dir("resources_embed_gltf").join("out"),
    );
    assert_valid(&shipped.join("scene.gltf"));
}

#[test]
fn reference_keeps_rewritten_uris_into_the_input_tree() {
    let tree = scratch("resources_reference");
    shippable_tree(&tree);
    let out = tree.join("out/deeper");
    std::fs::create_dir_all(&out).unwrap();
    for ext in ["gltf", "glb"] {
        let target = format!("out/deeper/scene.{ext}");
        ok(
            &tree,
            &[
                "bake",
                "assets/models/Scene One.gltf",
                "-o",
                &target,
                "--resources",
                "reference",
                "-q",
            ],
        );
        let doc = if ext == "gltf" {
            json_of(&tree.join(&target))
        } else {
            glb_parts(&std::fs::read(tree.join(&target)).unwrap()).0
        };
        assert_eq!(
            doc["images"][0]["uri"],
            "../../assets/textures/albedo%20map.png"
        );
        assert_eq!(doc["images"][1]["uri"], "../../assets/textures/rough.png");
        assert_eq!(
            doc["buffers"][1]["uri"],
            "../../assets/buffers/uv%20set.bin"
        );
        assert!(doc["images"][1].get("mimeType").is_none(), "nothing added");
    }
    let entries: Vec<_> = std::fs::read_dir(&out).unwrap().flatten().collect();
    assert_eq!(
        entries.len(),
        3,
        "scene.gltf, scene.bin, scene.glb: nothing copied"
    );
}

#[test]
fn a_gltf_in_its_own_folder_keeps_its_uris() {
    let tree = scratch("resources_same_folder");
    shippable_tree(&tree);
    ok(
        &tree,
        &[
            "bake",
            "assets/models/Scene One.gltf",
            "-o",
            "assets/models/baked.gltf",
            "-q",
        ],
    );
    let doc = json_of(&tree.join("assets/models/baked.gltf"));
    assert_eq!(doc["images"][0]["uri"], "../textures/albedo%20map.png");
    assert_eq!(doc["buffers"][1]["uri"], "../buffers/uv%20set.bin");
    assert!(!tree.join("assets/models/textures").exists());
}

/// What the trust rules refuse to read is not copied or embedded either.
#[test]
fn nothing_outside_the_input_root_is_shipped_unless_allowed() {
    let tree = scratch("resources_outside");
    let assets = shippable_tree(&tree);
    std::fs::create_dir_all(tree.join("out")).unwrap();
    // From inside `models/`, the root is `models/`: `../textures` is outside it.
    let models = assets.join("models");
    for target in ["../../out/a.glb", "../../out/a.gltf"] {
        let r = arcbake_in(&models, &["bake", "Scene One.gltf", "-o", target]);
        assert_eq!(r.code, 1, "{}", r.stderr);
        assert!(r.stderr.contains("outside the input root"), "{}", r.stderr);
    }
    assert_eq!(std::fs::read_dir(tree.join("out")).unwrap().count(), 0);
    ok(
        &models,
        &[
            "bake",
            "Scene One.gltf",
            "-o",
            "../../out/a.glb",
            "--allow-outside",
            "..",
            "-q",
        ],
    );
    let (doc, _) = glb_parts(&std::fs::read(tree.join("out/a.glb")).unwrap());
    assert!(every_uri(&doc).is_empty());
}

#[test]
fn an_image_whose_type_cannot_be_told_is_not_embedded_silently() {
    let tree = scratch("resources_unknown_type");
    let assets = shippable_tree(&tree);
    std::fs::write(assets.join("textures/rough.png"), b"not an image").unwrap();
    let r = arcbake_in(
        &tree,
        &["bake", "assets/models/Scene One.gltf", "-o", "x.glb"],
    );
    assert_eq!(r.code, 1, "{}", r.stderr);
    assert!(
        r.stderr.contains("image 1") && r.stderr.contains("mimeType"),
        "{}",
        r.stderr
    );
    assert!(!tree.join("x.glb").exists());
}

/// `--cache` skips a file only while the files copied for it are still there, and bakes it
/// again when an image it copies changed (the document and buffers being the same).
#[test]
fn the_cache_knows_the_copies() {
    let tree = scratch("resources_cache");
    let assets = shippable_tree(&tree);
    let args = [
        "bake",
        "assets",
        "--out-dir",
        "baked",
        "--cache",
        "cache",
        "-j",
        "1",
        "--report",
        "report.json",
    ];
    let summary = |r: &Run| r.stderr.lines().last().unwrap_or_default().to_string();
    // The report lists each file's copies, baked or skipped as unchanged.
    let copies_in_report = || {
        let report = json_of(&tree.join("report.json"));
        let mut listed: Vec<(String, Vec<String>)> = report["files"]
            .as_array()
            .unwrap()
            .iter()
            .map(|f| {
                let name = Path::new(f["output"].as_str().unwrap());
                let mut copies: Vec<String> = f["resources"]
                    .as_array()
                    .unwrap()
                    .iter()
                    .map(|r| {
                        let r = Path::new(r.as_str().unwrap());
                        r.strip_prefix(tree.join("baked"))
                            .or_else(|_| r.strip_prefix("baked"))
                            .unwrap_or(r)
                            .display()
                            .to_string()
                    })
                    .collect();
                copies.sort();
                let file = name.file_name().unwrap().to_string_lossy().to_string();
                (file, copies)
            })
            .collect();
        listed.sort();
        listed
    };
    let expected = vec![
        (
            "Scene One.gltf".to_string(),
            vec![
                "buffers/uv set.bin".to_string(),
                "textures/albedo map.png".to_string(),
                "textures/rough.png".to_string(),
            ],
        ),
        (
            "other.gltf".to_string(),
            vec![
                "buffers/other uv.bin".to_string(),
                "textures/albedo map.png".to_string(),
                "textures/rough.png".to_string(),
            ],
        ),
    ];
    let first = ok(&tree, &args);
    assert!(
        summary(&first).contains("2 baked, 0 skipped"),
        "{}",
        first.stderr
    );
    assert_eq!(copies_in_report(), expected);
    let again = ok(&tree, &args);
    assert!(
        summary(&again).contains("0 baked, 2 skipped"),
        "{}",
        again.stderr
    );
    assert_eq!(copies_in_report(), expected);
    std::fs::remove_file(tree.join("baked/buffers/uv set.bin")).unwrap();
    let r = ok(&tree, &args);
    assert!(summary(&r).contains("1 baked, 1 skipped"), "{}", r.stderr);
    assert!(
        tree.join("baked/buffers/uv set.bin").is_file(),
        "copied again"
    );
    // Both files use this image.
    png(&assets.join("textures/rough.png"), 7);
    let r = ok(&tree, &args);
    assert!(summary(&r).contains("2 baked, 0 skipped"), "{}", r.stderr);
    assert_eq!(
        std::fs::read(tree.join("baked/textures/rough.png")).unwrap(),
        std::fs::read(assets.join("textures/rough.png")).unwrap(),
        "the new image is shipped"
    );
}

/// Two different files of one run that would be copied to one place: the second input is
/// refused, naming both, and the first one's copy stays.
#[test]
fn two_files_copied_to_one_place_are_refused() {
    let tree = scratch("resources_collide");
    let assets = shippable_tree(&tree);
    std::fs::create_dir_all(assets.join("models/second/elsewhere")).unwrap();
    std::fs::create_dir_all(tree.join("elsewhere")).unwrap();
    png(&assets.join("models/second/elsewhere/rough.png"), 1);
    png(&tree.join("elsewhere/rough.png"), 2);
    let edit = |rel: &str, from: &str, to: &str| {
        let path = assets.join(rel);
        let text = std::fs::read_to_string(&path).unwrap().replace(from, to);
        std::fs::write(&path, text).unwrap();
    };
    // Kept where it is: baked/models/second/elsewhere/rough.png.
    edit(
        "models/Scene One.gltf",
        "../textures/rough.png",
        "second/elsewhere/rough.png",
    );
    // Outside the output folder, so without its `..` steps: the same place.
    edit(
        "models/second/other.gltf",
        "../../textures/rough.png",
        "../../../elsewhere/rough.png",
    );
    let r = arcbake_in(
        &tree,
        &[
            "bake",
            "assets",
            "--out-dir",
            "baked",
            "-j",
            "1",
            "--allow-outside",
            "elsewhere",
        ],
    );
    assert_eq!(r.code, 1, "{}", r.stderr);
    assert!(
        r.stderr.contains("other.gltf") && r.stderr.contains("would both be copied here"),
        "{}",
        r.stderr
    );
    assert!(!tree.join("baked/models/second/other.gltf").exists());
    assert!(tree.join("baked/models/Scene One.gltf").is_file());
    assert_eq!(
        std::fs::read(tree.join("baked/models/second/elsewhere/rough.png")).unwrap(),
        std::fs::read(assets.join("models/second/elsewhere/rough.png")).unwrap()
    );
}
