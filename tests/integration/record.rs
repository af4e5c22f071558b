//! The record of a bake (`extras.arcbake` on each baked sampler): what it says, that it
//! survives a re-bake and `--keep-original`, and that `check`, `plot` and `inspect` use it.

use std::path::Path;

use serde_json::Value;

use crate::util::{out_dir, run, run_ok, samples, scratch};

/// The sampler JSON of every translation channel of the animation named `anim` in a `.gltf`.
fn samplers_of(doc: &Value, anim: &str) -> Vec<Value> {
    let a = doc["animations"]
        .as_array()
        .unwrap()
        .iter()
        .find(|a| a["name"] == anim)
        .unwrap_or_else(|| panic!("no animation {anim}"));
    a["channels"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|c| c["target"]["path"] == "translation")
        .map(|c| a["samplers"][c["sampler"].as_u64().unwrap() as usize].clone())
        .collect()
}

fn json_of(path: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

fn bake(input: &Path, output: &Path, flags: &[&str]) {
    let mut args = vec![
        "bake",
        input.to_str().unwrap(),
        "-o",
        output.to_str().unwrap(),
        "-q",
    ];
    args.extend(flags);
    run_ok(&args);
}

#[test]
fn each_baked_sampler_records_how_it_was_baked() {
    let dir = out_dir("record_written");
    let input = samples().join("uneven_linear.gltf");
    let output = dir.join("eased.gltf");
    bake(
        &input,
        &output,
        &[
            "--speed",
            "ease-in-out",
            "--fps",
            "24",
            "--interpolation",
            "cubic",
        ],
    );
    let doc = json_of(&output);
    let anim = doc["animations"][0]["name"].as_str().unwrap().to_string();
    let samplers = samplers_of(&doc, &anim);
    assert!(!samplers.is_empty());
    for s in &samplers {
        let r = &s["extras"]["arcbake"];
        assert_eq!(r["version"], arcbake::VERSION);
        assert_eq!(r["speed"], "ease-in-out");
        assert_eq!(r["fps"], 24.0);
        assert_eq!(r["interpolation"], "cubic");
        assert_eq!(r["keys"], "grid");
        assert_eq!(r["holds"], "pin");
        assert_eq!(r["retime"], "none");
        assert!(r["t1"].as_f64().unwrap() > r["t0"].as_f64().unwrap());
        assert!(r["length"].as_f64().unwrap() > 0.0);
    }
    // The same numbers as the report's.
    let report = dir.join("report.json");
    bake(
        &input,
        &dir.join("again.gltf"),
        &[
            "--speed",
            "ease-in-out",
            "--report",
            report.to_str().unwrap(),
        ],
    );
    let rep: Value = json_of(&report);
    let ch = &rep["files"][0]["channels"][0];
    let r = &samplers_of(&json_of(&dir.join("again.gltf")), &anim)[0]["extras"]["arcbake"];
    assert_eq!(r["length"], ch["path_length"]);
    assert_eq!(r["t1"], ch["t1_out"]);

    // A table curve records its keys, so the record needs no file.
    let table = scratch("record_table").join("t.json");
    std::fs::write(&table, "[[0,0],[0.5,0.1],[1,1]]").unwrap();
    let spec = format!("table:{}", table.display());
    bake(&input, &dir.join("table.gltf"), &["--speed", &spec]);
    std::fs::remove_file(&table).unwrap();
    let r = &samplers_of(&json_of(&dir.join("table.gltf")), &anim)[0]["extras"]["arcbake"];
    assert_eq!(r["speed"], "table");
    assert_eq!(
        r["table"],
        serde_json::json!([[0.0, 0.0], [0.5, 0.1], [1.0, 1.0]])
    );
    let out = dir.join("table.gltf");
    let gate = run_ok(["check", out.to_str().unwrap()]);
    assert!(gate.stdout.contains("0 above it"), "{}", gate.stdout);
}

#[test]
fn check_with_no_flags_uses_the_record_and_a_flag_wins() {
    let dir = out_dir("record_check");
    let output = dir.join("eased.glb");
    bake(
        &samples().join("cubic_orbit.glb"),
        &output,
        &["--speed", "ease-in-out"],
    );
    let o = output.to_str().unwrap();
    let passed = run_ok(["check", o]);
    assert!(passed.stdout.contains("0 above it"), "{}", passed.stdout);
    let failed = run(["check", o, "--speed", "constant"]);
    assert_eq!(failed.code, 1, "{}", failed.stdout);
    assert!(failed.stdout.contains("FAIL "), "{}", failed.stdout);
    // Without a record, the same file is compared with constant speed and fails.
    let bare = dir.join("bare.glb");
    bake(
        &samples().join("cubic_orbit.glb"),
        &bare,
        &["--speed", "ease-in-out", "--no-record"],
    );
    assert_eq!(run(["check", bare.to_str().unwrap()]).code, 1);
}

#[test]
fn the_record_survives_a_re_bake_and_keep_original() {
    let dir = out_dir("record_rebake");
    let input = samples().join("extras_extensions.gltf");
    let once = dir.join("once.gltf");
    bake(&input, &once, &["--speed", "smoothstep"]);
    let doc = json_of(&once);
    let name = doc["animations"][0]["name"].as_str().unwrap().to_string();
    let source = json_of(&input);
    let before = samplers_of(&source, &name);
    let first = samplers_of(&doc, &name);
    assert_eq!(first[0]["extras"]["arcbake"]["speed"], "smoothstep");
    // Extras the sampler had are kept beside the record.
    for (s, b) in first.iter().zip(&before) {
        if let Some(m) = b["extras"].as_object() {
            for (k, v) in m {
                assert_eq!(&s["extras"][k], v, "extras.{k} kept");
            }
        }
    }
    // Baked again: one record, the new one; the other extras still there.
    let twice = dir.join("twice.gltf");
    bake(&once, &twice, &["--speed", "ease-in"]);
    let again = samplers_of(&json_of(&twice), &name);
    for (s, f) in again.iter().zip(&first) {
        assert_eq!(s["extras"]["arcbake"]["speed"], "ease-in");
        let strip = |v: &Value| {
            let mut v = v["extras"].clone();
            v.as_object_mut().map(|m| m.shift_remove("arcbake"));
            v
        };
        assert_eq!(strip(s), strip(f));
    }
    // --keep-original: the copy records the bake, the original keeps its own record.
    let both = dir.join("both.gltf");
    bake(&twice, &both, &["--keep-original", "--speed", "ease-out"]);
    let doc = json_of(&both);
    let original = samplers_of(&doc, &name);
    let copy = samplers_of(&doc, &format!("{name}.baked"));
    assert_eq!(original[0]["extras"]["arcbake"]["speed"], "ease-in");
    assert_eq!(copy[0]["extras"]["arcbake"]["speed"], "ease-out");
    let gate = run_ok(["check", both.to_str().unwrap()]);
    assert!(gate.stdout.contains("0 above it"), "{}", gate.stdout);
    // --no-record removes a record that no longer says how the keys were made.
    let bare = dir.join("bare.gltf");
    bake(&twice, &bare, &["--no-record"]);
    for s in samplers_of(&json_of(&bare), &name) {
        assert!(s["extras"].get("arcbake").is_none(), "{s}");
    }
}

#[test]
fn inspect_shows_the_record() {
    let dir = out_dir("record_inspect");
    let output = dir.join("eased.glb");
    bake(
        &samples().join("cubic_orbit.glb"),
        &output,
        &["--speed", "trapezoid:0.2,0.8", "--fps", "60"],
    );
    let o = output.to_str().unwrap();
    let text = run_ok(["inspect", o]).stdout;
    assert!(text.contains("baked with:"), "{text}");
    assert!(
        text.contains("speed trapezoid:0.2,0.8, 60 fps, linear, keys grid, holds pin, retime none"),
        "{text}"
    );
    let v: Value = serde_json::from_str(&run_ok(["inspect", o, "--json"]).stdout).unwrap();
    assert_eq!(v["paths"][0]["record"]["speed"], "trapezoid:0.2,0.8");
    let source = run_ok([
        "inspect",
        samples().join("cubic_orbit.glb").to_str().unwrap(),
    ])
    .stdout;
    assert!(!source.contains("baked with:"), "{source}");
}

/// The rail sample's Drone is baked ease-in-out from its `extras.follow_path`: its picture is
/// drawn against ease-in-out (the camera's against constant), not against the run's curve.
#[cfg(feature = "plot")]
#[test]
fn plots_draw_the_curve_each_channel_was_baked_with() {
    let dir = out_dir("record_plot");
    let input = samples().join("rail.gltf");
    let baked = dir.join("rail.glb");
    bake(&input, &baked, &[]);
    let svg = dir.join("rail.svg");
    run_ok([
        "plot",
        input.to_str().unwrap(),
        baked.to_str().unwrap(),
        "-o",
        svg.to_str().unwrap(),
    ]);
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(text.contains("target speed curve per channel"), "heading");
    assert!(text.contains("Drone (ease-in-out)"), "the Drone's target");
    assert!(text.contains("Camera (constant)"), "the camera's target");
    // A --speed given names the target of every channel.
    run_ok([
        "plot",
        input.to_str().unwrap(),
        baked.to_str().unwrap(),
        "-o",
        svg.to_str().unwrap(),
        "--speed",
        "smoothstep",
    ]);
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(text.contains("target speed curve smoothstep"));
}

/// `inspect` of 2,000 channels read the record of each one's sampler by parsing its whole
/// animation again (6.7 s for a 0.5 MB file); `Records` reads them all in one pass. What it
/// finds is what `Record::of` finds for every channel, with or without a record, also when the
/// record's key is written with an escape.
#[test]
fn all_records_at_once_are_each_channels_record() {
    let dir = out_dir("record_all");
    let output = dir.join("both.gltf");
    bake(
        &samples().join("extras_extensions.gltf"),
        &output,
        &["--keep-original", "--speed", "ease-in-out"],
    );
    let escaped = dir.join("escaped.gltf");
    let text = std::fs::read_to_string(&output).unwrap();
    assert!(text.contains("\"arcbake\":"), "a record is written");
    // The sample's buffers are data: URIs, and so are the output's: one file each.
    std::fs::write(
        &escaped,
        text.replacen("\"arcbake\":", "\"\\u0061rcbake\":", 1),
    )
    .unwrap();
    let mut counts = Vec::new();
    for file in [&output, &escaped] {
        let asset = arcbake::load(file).unwrap();
        let records = arcbake::Records::of(&asset);
        let channels = asset.channels().unwrap();
        let (mut with, mut without) = (0, 0);
        for ch in &channels {
            let one = arcbake::Record::of(&asset, ch);
            assert_eq!(records.get(ch), one.as_ref(), "{}", ch.place());
            match one {
                Some(r) => {
                    assert_eq!(r.speed, "ease-in-out");
                    with += 1;
                }
                None => without += 1,
            }
        }
        assert!(
            with > 0 && without > 0,
            "{with} with a record, {without} without"
        );
        counts.push(with);
    }
    assert_eq!(counts[0], counts[1], "the escaped key is a record too");
}
