//! What the writer does with shared data, filters, copies, folders and buffers.

use std::path::Path;

use serde_json::{Value, json};

use crate::builder::Builder;
use crate::util::{Expect, check_bake, out_dir, run, run_ok, scratch};

fn json_of(path: &Path) -> Value {
    let a = arcbake::load(path).unwrap();
    a.json().clone()
}

/// Two nodes whose translations share one sampler, a rotation sharing the time accessor, and a
/// STEP channel and a still channel that must be skipped.
fn shared_fixture(dir: &Path) -> std::path::PathBuf {
    let mut b = Builder::new("arcbake tests");
    let n0 = b.node(json!({ "name": "A" }));
    let n1 = b.node(json!({ "name": "B" }));
    let n2 = b.node(json!({ "name": "Stepper" }));
    let n3 = b.node(json!({ "name": "Still" }));
    let t = b.times(&[0.0, 0.2, 1.0, 3.0]);
    let p = b.vec3s(&[
        [0.0, 0.0, 0.0],
        [1.0, 0.0, 0.0],
        [1.0, 2.0, 0.0],
        [3.0, 2.0, 1.0],
    ]);
    let r = b.quats(&[[0.0, 0.0, 0.0, 1.0]; 4]);
    let still = b.vec3s(&[[1.0, 1.0, 1.0]; 4]);
    b.push(
        "animations",
        json!({
            "name": "Shared",
            "channels": [
                { "sampler": 0, "target": { "node": n0, "path": "translation" } },
                { "sampler": 0, "target": { "node": n1, "path": "translation" } },
                { "sampler": 1, "target": { "node": n0, "path": "rotation" } },
                { "sampler": 2, "target": { "node": n2, "path": "translation" } },
                { "sampler": 3, "target": { "node": n3, "path": "translation" } }
            ],
            "samplers": [
                Builder::sampler(t, p, "LINEAR"),
                Builder::sampler(t, r, "LINEAR"),
                Builder::sampler(t, p, "STEP"),
                Builder::sampler(t, still, "LINEAR")
            ]
        }),
    );
    b.scene(&[n0, n1, n2, n3]);
    let path = dir.join("shared.gltf");
    b.write_gltf(dir, "shared");
    path
}

#[test]
fn shared_samplers_and_accessors_are_never_modified_for_others() {
    let src = shared_fixture(&scratch("writing_shared"));
    let out = out_dir("writing_shared").join("only_a.gltf");
    let report = out.with_extension("json");
    run_ok([
        "bake",
        src.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "--node",
        "A",
        "--report",
        report.to_str().unwrap(),
        // What is tested is the sharing of translation samplers: A's rotation stays as it is.
        "--retime",
        "none",
    ]);
    let (a, b) = (json_of(&src), json_of(&out));
    // The sampler shared with B stays as it was; A gets a new one.
    assert_eq!(
        a["animations"][0]["samplers"][0],
        b["animations"][0]["samplers"][0]
    );
    assert_eq!(b["animations"][0]["channels"][1]["sampler"], 0);
    assert_eq!(b["animations"][0]["channels"][0]["sampler"], 4);
    assert_eq!(b["animations"][0]["samplers"].as_array().unwrap().len(), 5);
    check_bake(&src, &out, &Expect::default());
    let v: Value = crate::util::file_report(&report);
    let reasons: Vec<&str> = v["channels"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c["reason"].as_str().unwrap_or("baked"))
        .collect();
    assert_eq!(
        reasons,
        [
            "baked",
            "filtered",
            "not-translation",
            "filtered",
            "filtered"
        ]
    );

    // Everything baked: the shared sampler is rewritten in place, STEP and still skipped.
    let all = out_dir("writing_shared").join("all.gltf");
    let report = all.with_extension("json");
    run_ok([
        "bake",
        src.to_str().unwrap(),
        "-o",
        all.to_str().unwrap(),
        "--report",
        report.to_str().unwrap(),
        "--retime",
        "none",
    ]);
    let b = json_of(&all);
    assert_eq!(
        b["animations"][0]["samplers"].as_array().unwrap().len(),
        4,
        "no new sampler"
    );
    // The rotation still reads the original time accessor.
    assert_eq!(
        b["animations"][0]["samplers"][1],
        a["animations"][0]["samplers"][1]
    );
    let v: Value = crate::util::file_report(&report);
    let reasons: Vec<&str> = v["channels"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c["reason"].as_str().unwrap_or("baked"))
        .collect();
    assert_eq!(
        reasons,
        ["baked", "baked", "not-translation", "step", "zero-length"]
    );
    check_bake(&src, &all, &Expect::default());
}

#[test]
fn replaced_data_is_dropped_and_slots_reused() {
    let dir = scratch("writing_gc");
    let src = crate::sample_scenes::cubic_orbit();
    let input = dir.join("orbit.glb");
    src.write_glb(&input);
    let out = out_dir("writing_gc").join("orbit.glb");
    let report = out.with_extension("json");
    // Only the translation's data is replaced (its rotation is not re-timed with it here).
    run_ok([
        "bake",
        input.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "--report",
        report.to_str().unwrap(),
        "--retime",
        "none",
    ]);
    let (a, b) = (json_of(&input), json_of(&out));
    // Input and output accessors of the orbit were used by nothing else: both slots reused.
    assert_eq!(
        a["accessors"].as_array().unwrap().len(),
        b["accessors"].as_array().unwrap().len()
    );
    assert_eq!(
        a["meshes"], b["meshes"],
        "mesh JSON untouched, indices included"
    );
    let v: Value = crate::util::file_report(&report);
    assert_eq!(v["totals"]["accessors_reused"], 2);
    assert!(
        v["totals"]["bytes_removed"].as_u64().unwrap() >= 240,
        "{}",
        v["totals"]
    );
    // The buffer holds the new data and not the old: old length − removed + new.
    let old_len = a["buffers"][0]["byteLength"].as_u64().unwrap();
    let new_len = b["buffers"][0]["byteLength"].as_u64().unwrap();
    let keys = v["channels"][0]["keys_out"].as_u64().unwrap();
    let removed = v["totals"]["bytes_removed"].as_u64().unwrap();
    assert!(
        new_len <= old_len - removed + keys * 16 + 16,
        "{new_len} vs {old_len}"
    );
    check_bake(&input, &out, &Expect::default());
}

#[test]
fn unknown_extensions_keep_old_data_and_say_so() {
    let input = crate::util::samples().join("extras_extensions.gltf");
    let out = out_dir("writing_unknown").join("crate.gltf");
    let r = run_ok(["bake", input.to_str().unwrap(), "-o", out.to_str().unwrap()]);
    let warning = format!(
        "warning: {}: kept the replaced animation data",
        input.display()
    );
    assert!(r.stderr.contains(&warning), "{}", r.stderr);
    assert!(r.stderr.contains("VENDOR_tool_metadata"));
    let (a, b) = (json_of(&input), json_of(&out));
    assert_eq!(
        b["accessors"].as_array().unwrap().len(),
        a["accessors"].as_array().unwrap().len() + 2
    );
    // Unknown extensions, extras and number text come out as they went in.
    let text = std::fs::read_to_string(&out).unwrap();
    assert!(text.contains("3.14159265358979323846264338"));
    assert!(text.contains("12.000000001"));
    assert_eq!(a["extensions"], b["extensions"]);
    assert_eq!(a["nodes"], b["nodes"]);
    assert_eq!(a["animations"][0]["extras"], b["animations"][0]["extras"]);
    assert_eq!(
        a["animations"][0]["channels"],
        b["animations"][0]["channels"]
    );
    // The sampler's extras are kept, with the record of the bake added.
    let mut extras = b["animations"][0]["samplers"][0]["extras"].clone();
    assert_eq!(extras["arcbake"]["speed"], "constant");
    extras.as_object_mut().unwrap().shift_remove("arcbake");
    assert_eq!(a["animations"][0]["samplers"][0]["extras"], extras);
    // Key order of a rewritten sampler is kept (output, input, extras) and no
    // interpolation is added where LINEAR was the default.
    let keys: Vec<&String> = b["animations"][0]["samplers"][0]
        .as_object()
        .unwrap()
        .keys()
        .collect();
    assert_eq!(keys, ["output", "input", "extras"]);
    check_bake(&input, &out, &Expect::default());
}

#[test]
fn keep_original_adds_a_baked_copy() {
    let input = crate::util::samples().join("uneven_linear.gltf");
    let out = out_dir("writing_keep").join("both.glb");
    run_ok([
        "bake",
        input.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "--keep-original",
        "-q",
    ]);
    let (a, b) = (json_of(&input), json_of(&out));
    let anims = b["animations"].as_array().unwrap();
    assert_eq!(anims.len(), 2);
    assert_eq!(anims[0], a["animations"][0], "the original is untouched");
    assert_eq!(anims[1]["name"], "Patrol.baked");
    // The copy plays the rotation too, re-timed with the mover (new data; the original's
    // sampler is untouched above).
    assert_eq!(anims[1]["channels"].as_array().unwrap().len(), 2);
    let rot_sampler = anims[1]["channels"][1]["sampler"].as_u64().unwrap() as usize;
    assert_ne!(
        anims[1]["samplers"][rot_sampler]["input"],
        a["animations"][0]["samplers"][1]["input"]
    );
    check_bake(
        &input,
        &out,
        &Expect {
            keep_original: true,
            ..Expect::default()
        },
    );
}

#[test]
fn outputs_in_every_layout() {
    let input = crate::util::samples().join("uneven_linear.gltf");
    let dir = out_dir("writing_layouts");
    // .gltf + sidecar named after the output.
    let g = dir.join("my scene.gltf");
    run_ok([
        "bake",
        input.to_str().unwrap(),
        "-o",
        g.to_str().unwrap(),
        "-q",
    ]);
    assert_eq!(json_of(&g)["buffers"][0]["uri"], "my%20scene.bin");
    assert!(dir.join("my scene.bin").exists());
    // Embedded.
    let e = dir.join("embedded.gltf");
    run_ok([
        "bake",
        input.to_str().unwrap(),
        "-o",
        e.to_str().unwrap(),
        "--embed",
        "-q",
    ]);
    let uri = json_of(&e)["buffers"][0]["uri"]
        .as_str()
        .unwrap()
        .to_string();
    assert!(uri.starts_with("data:application/octet-stream;base64,"));
    assert!(!dir.join("embedded.bin").exists());
    // GLB.
    let b = dir.join("binary.glb");
    run_ok([
        "bake",
        input.to_str().unwrap(),
        "-o",
        b.to_str().unwrap(),
        "-q",
    ]);
    assert_eq!(&std::fs::read(&b).unwrap()[..4], b"glTF");
    assert!(json_of(&b)["buffers"][0].get("uri").is_none());
    for out in [&g, &e, &b] {
        check_bake(&input, out, &Expect::default());
    }
}

#[test]
fn in_place_and_deterministic() {
    let dir = scratch("writing_in_place");
    crate::sample_scenes::uneven_linear().write_gltf(&dir, "scene");
    let input = dir.join("scene.gltf");
    let original = std::fs::read(&input).unwrap();
    let copy = dir.join("copy.gltf");
    std::fs::write(&copy, &original).unwrap();
    let bin = dir.join("scene.bin");
    let out = out_dir("writing_in_place");
    // Same input and options: byte-identical output, every run.
    let runs: Vec<Vec<u8>> = (0..3)
        .map(|i| {
            let o = out.join(format!("run{i}.glb"));
            run_ok([
                "bake",
                input.to_str().unwrap(),
                "-o",
                o.to_str().unwrap(),
                "-q",
                "--speed",
                "ease-in",
            ]);
            std::fs::read(o).unwrap()
        })
        .collect();
    assert!(
        runs.windows(2).all(|w| w[0] == w[1]),
        "outputs differ between runs"
    );
    assert_eq!(
        std::fs::read(&input).unwrap(),
        original,
        "the input was modified"
    );
    // In place: the file (and its sidecar) are replaced atomically.
    run_ok([
        "bake",
        input.to_str().unwrap(),
        "-o",
        input.to_str().unwrap(),
        "-q",
    ]);
    assert_ne!(std::fs::read(&input).unwrap(), original);
    assert!(bin.exists());
    let leftovers = std::fs::read_dir(&dir)
        .unwrap()
        .flatten()
        .filter(|e| e.file_name().to_string_lossy().starts_with(".arcbake-"))
        .count();
    assert_eq!(leftovers, 0);
    let baked = arcbake::load(&input).unwrap();
    let ch = &baked.channels().unwrap()[0];
    assert!(crate::util::moving_cv(&baked.track(ch).unwrap()) < 1e-3);
}

#[test]
fn sidecar_never_overwrites_a_referenced_file() {
    let dir = scratch("writing_sidecar");
    let mut b = Builder::new("arcbake tests");
    let n = b.node(json!({ "name": "N" }));
    let t = b.times(&[0.0, 1.0, 2.0]);
    let p = b.vec3s(&[[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 5.0, 0.0]]);
    b.push(
        "animations",
        json!({ "channels": [{ "sampler": 0, "target": { "node": n, "path": "translation" } }],
        "samplers": [Builder::sampler(t, p, "LINEAR")] }),
    );
    b.push("images", json!({ "uri": "out.bin" }));
    b.write_gltf(&dir, "scene");
    let out = dir.join("out.gltf");
    let r = run([
        "bake",
        dir.join("scene.gltf").to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
    ]);
    assert_eq!(r.code, 1);
    assert!(
        r.stderr.contains("would overwrite the file of images[0]"),
        "{}",
        r.stderr
    );
    assert!(!out.exists());
}

#[test]
fn holds_and_repeated_times_bake_to_a_valid_file() {
    let dir = scratch("writing_holds");
    let mut b = Builder::new("arcbake tests");
    let n = b.node(json!({ "name": "Jumper" }));
    // A hold from 1 to 2 s, and a jump at 3 s (two keys at the same time).
    let t = b.times(&[0.0, 1.0, 2.0, 3.0, 3.0, 4.0]);
    let p = b.vec3s(&[
        [0.0, 0.0, 0.0],
        [2.0, 0.0, 0.0],
        [2.0, 0.0, 0.0],
        [2.0, 2.0, 0.0],
        [3.0, 2.0, 0.0],
        [3.0, 2.0, 2.0],
    ]);
    b.push(
        "animations",
        json!({ "name": "Jump",
        "channels": [{ "sampler": 0, "target": { "node": n, "path": "translation" } }],
        "samplers": [Builder::sampler(t, p, "LINEAR")] }),
    );
    b.scene(&[n]);
    let input = dir.join("holds.glb");
    b.write_glb(&input);
    let out = out_dir("writing_holds");
    for (name, flags) in [
        ("linear.glb", vec!["--holds", "drop"]),
        (
            "cubic.glb",
            vec!["--holds", "drop", "--interpolation", "cubic"],
        ),
    ] {
        let o = out.join(name);
        let mut args = vec![
            "bake",
            input.to_str().unwrap(),
            "-o",
            o.to_str().unwrap(),
            "-q",
        ];
        args.extend(flags);
        run_ok(&args);
        check_bake(
            &input,
            &o,
            &Expect {
                cubic: name.starts_with("cubic"),
                ..Expect::default()
            },
        );
        let baked = arcbake::load(&o).unwrap();
        let track = baked.track(&baked.channels().unwrap()[0]).unwrap();
        assert!(
            track.times().windows(2).all(|w| w[1] > w[0]),
            "strictly increasing times"
        );
        assert!(
            track.speed_stats().cv < 2e-3,
            "the hold is gone: {:?}",
            track.speed_stats()
        );
    }
    // Pinned (the default), the hold stays from 1 to 2 s, and the jump after it stays a jump.
    for (name, flags) in [
        ("pinned.glb", vec![]),
        ("pinned_cubic.glb", vec!["--interpolation", "cubic"]),
    ] {
        let o = out.join(name);
        let mut args = vec![
            "bake",
            input.to_str().unwrap(),
            "-o",
            o.to_str().unwrap(),
            "-q",
        ];
        args.extend(flags);
        run_ok(&args);
        let baked = arcbake::load(&o).unwrap();
        let track = baked.track(&baked.channels().unwrap()[0]).unwrap();
        assert!(track.times().windows(2).all(|w| w[1] > w[0]));
        for t in [1.0, 1.25, 1.5, 2.0] {
            assert!(
                (track.sample(t) - glam::Vec3::new(2.0, 0.0, 0.0)).length() < 1e-6,
                "{name}: at {t} s the hold is left: {}",
                track.sample(t)
            );
        }
        assert!(track.sample(0.5).x > 0.5 && track.sample(2.5).y > 0.5);
    }
}
