//! Loading and saving without baking changes nothing a viewer or tool could see.

use crate::util::{corpus, gltf_files, out_dir, samples};

fn roundtrip(input: &std::path::Path, out: &std::path::Path) {
    let asset = arcbake::load(input).unwrap();
    asset.save(out, &arcbake::SaveOptions::default()).unwrap();
    // Images stay where they were: the output's URIs lead back to the input's folder.
    let back =
        arcbake::load_with(out, &arcbake::Access::for_file(out).allow(input.parent())).unwrap();
    let (a, b) = (asset.json(), back.json());
    let same_dir = input.parent().map(std::path::absolute).transpose().ok()
        == out.parent().map(std::path::absolute).transpose().ok();
    for (k, v) in a.as_object().unwrap() {
        if k == "buffers" || (k == "images" && !same_dir) {
            continue;
        }
        // GLB output moves data: buffers (beyond 0) into the BIN chunk.
        if k == "bufferViews" && a["buffers"].as_array().is_some_and(|b| b.len() > 1) {
            continue;
        }
        // GLB output embeds images that live in files as new buffer views, after the others.
        if k == "bufferViews" {
            let (va, vb) = (v.as_array().unwrap(), b[k].as_array().unwrap());
            assert_eq!(
                &vb[..va.len()],
                &va[..],
                "{}: a buffer view changed",
                input.display()
            );
            continue;
        }
        assert_eq!(
            Some(v),
            b.get(k),
            "{}: '{k}' changed in a plain load and save",
            input.display()
        );
    }
    let a0 = asset.buffer_bytes(0);
    let b0 = back.buffer_bytes(0);
    if a["buffers"].as_array().map_or(0, Vec::len) <= 1 {
        // Embedded images come after buffer 0's bytes.
        let b0 = b0.map(|b| b[..a0.as_ref().map_or(0, Vec::len).min(b.len())].to_vec());
        assert_eq!(a0, b0, "{}: buffer 0 changed", input.display());
    }
}

#[test]
fn load_save_is_identity_on_samples_and_corpus() {
    let out = out_dir("roundtrip");
    let mut inputs = gltf_files(&samples());
    if let Some(c) = corpus() {
        inputs.extend(gltf_files(&c));
    }
    for (i, input) in inputs.iter().enumerate() {
        for ext in ["glb", "gltf"] {
            roundtrip(input, &out.join(format!("{i}.{ext}")));
        }
    }
}

#[test]
fn glb_roundtrip_is_byte_identical_for_compact_json() {
    // A GLB whose JSON is already compact, with key order and number text kept, comes back
    // byte for byte.
    let input = samples().join("cubic_orbit.glb");
    let out = out_dir("roundtrip_bytes").join("same.glb");
    arcbake::load(&input)
        .unwrap()
        .save(&out, &Default::default())
        .unwrap();
    assert_eq!(std::fs::read(&input).unwrap(), std::fs::read(&out).unwrap());
}
