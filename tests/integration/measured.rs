//! What a bake computes only when it is shown or used: speeds for `--report` and `-v`, time
//! warps for the channels that follow a baked node. Leaving them out changes no byte written.

use std::path::Path;

use arcbake::{BakeOptions, SaveOptions, Status};
use serde_json::json;

use crate::builder::Builder;
use crate::util::{file_report, out_dir, run_ok};

fn sample(name: &str) -> String {
    crate::util::samples().join(name).display().to_string()
}

fn bytes(p: &Path) -> Vec<u8> {
    std::fs::read(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

/// `speed cv A → B` of every `baked` line of `-v`.
fn verbose_cvs(stderr: &str) -> Vec<(f64, f64)> {
    stderr
        .lines()
        .filter(|l| l.trim_start().starts_with("baked "))
        .filter_map(|l| {
            let rest = l.split("speed cv ").nth(1)?;
            let (a, rest) = rest.split_once(" → ")?;
            let b = rest.split(',').next()?;
            Some((a.parse().ok()?, b.parse().ok()?))
        })
        .collect()
}

#[test]
fn speeds_unmeasured_by_default_and_the_file_written_is_the_same() {
    let dir = out_dir("measured_speeds");
    let input = sample("uneven_linear.gltf");
    let (quiet, verbose, reported) = (
        dir.join("quiet.glb"),
        dir.join("verbose.glb"),
        dir.join("reported.glb"),
    );
    let report = dir.join("report.json");
    run_ok(["bake", &input, "-o", quiet.to_str().unwrap(), "-q"]);
    let v = run_ok(["bake", &input, "-o", verbose.to_str().unwrap(), "-v"]);
    run_ok([
        "bake",
        &input,
        "-o",
        reported.to_str().unwrap(),
        "--report",
        report.to_str().unwrap(),
        "-q",
    ]);
    assert_eq!(bytes(&quiet), bytes(&verbose), "-v changes the output");
    assert_eq!(
        bytes(&quiet),
        bytes(&reported),
        "--report changes the output"
    );
    // -v and the report still measure: an uneven source, evened out.
    let cvs = verbose_cvs(&v.stderr);
    assert_eq!(cvs.len(), 1, "{}", v.stderr);
    assert!(cvs[0].0 > 0.5 && cvs[0].1 < 1e-3, "{:?}", cvs);
    let ch = &file_report(&report)["channels"][0];
    assert_eq!(ch["status"], "baked");
    let before = ch["speed_cv_before"]
        .as_f64()
        .expect("measured for the report");
    let after = ch["speed_cv_after"]
        .as_f64()
        .expect("measured for the report");
    // The report and -v give the same numbers (-v prints 4 decimals).
    assert!((before - cvs[0].0).abs() < 1e-4 && (after - cvs[0].1).abs() < 1e-4);
}

#[test]
fn library_bake_without_speed_stats_leaves_only_the_cvs_out() {
    let dir = out_dir("measured_library");
    let input = crate::util::samples().join("uneven_linear.gltf");
    let bake = |no_speed_stats: bool, out: &Path| {
        let mut asset = arcbake::load(&input).unwrap();
        let options = BakeOptions {
            no_speed_stats,
            ..BakeOptions::default()
        };
        let report = arcbake::bake(&mut asset, &options).unwrap();
        asset.save(out, &SaveOptions::default()).unwrap();
        report
    };
    let (measured_out, lean_out) = (dir.join("measured.glb"), dir.join("lean.glb"));
    let measured = bake(false, &measured_out);
    let lean = bake(true, &lean_out);
    assert_eq!(bytes(&measured_out), bytes(&lean_out));
    let (m, l) = (&measured.channels[0], &lean.channels[0]);
    assert_eq!(m.status, Status::Baked);
    assert!(m.speed_cv_before.unwrap() > 0.5 && m.speed_cv_after.unwrap() < 1e-3);
    assert_eq!((l.speed_cv_before, l.speed_cv_after), (None, None));
    assert_eq!((m.keys_out, m.path_length), (l.keys_out, l.path_length));
}

/// A mover (root, LINEAR translation at uneven speed) over a node with no channel of its own,
/// over a spinner (rotation); and a lone mover beside them.
fn grandchild_spinner() -> Builder {
    let mut b = Builder::new("arcbake measured tests");
    let spinner = b.node(json!({ "name": "Spinner" }));
    let middle = b.node(json!({ "name": "Middle", "children": [spinner] }));
    let mover = b.node(json!({ "name": "Mover", "children": [middle] }));
    let lone = b.node(json!({ "name": "Lone" }));
    b.scene(&[mover, lone]);
    let t = b.times(&[0.0, 1.0, 3.0, 4.0]);
    let x = b.vec3s(&[
        [0.0, 0.0, 0.0],
        [1.0, 0.0, 0.0],
        [5.0, 0.0, 0.0],
        [6.0, 0.0, 0.0],
    ]);
    let z = b.vec3s(&[
        [0.0, 0.0, 0.0],
        [0.0, 0.0, 2.0],
        [0.0, 0.0, 3.0],
        [0.0, 0.0, 7.0],
    ]);
    let turns: Vec<[f32; 4]> = (0..4)
        .map(|i| {
            let a = 0.2 * i as f32;
            [0.0, a.sin(), 0.0, a.cos()]
        })
        .collect();
    let r = b.quats(&turns);
    b.push(
        "animations",
        json!({ "name": "Drive",
            "channels": [
                { "sampler": 0, "target": { "node": mover, "path": "translation" } },
                { "sampler": 1, "target": { "node": spinner, "path": "rotation" } },
                { "sampler": 2, "target": { "node": lone, "path": "translation" } } ],
            "samplers": [
                Builder::sampler(t, x, "LINEAR"),
                Builder::sampler(t, r, "LINEAR"),
                Builder::sampler(t, z, "LINEAR") ] }),
    );
    b
}

#[test]
fn a_grandchild_under_a_node_without_channels_still_follows_its_baked_ancestor() {
    let dir = out_dir("measured_grandchild");
    let input = dir.join("drive.glb");
    grandchild_spinner().write_glb(&input);
    let out = dir.join("baked.glb");
    let report = dir.join("report.json");
    for retime in ["subtree", "node"] {
        run_ok([
            "bake",
            input.to_str().unwrap(),
            "-o",
            out.to_str().unwrap(),
            "--retime",
            retime,
            "--report",
            report.to_str().unwrap(),
            "-q",
        ]);
        let v = file_report(&report);
        let spinner = &v["channels"][1];
        let lone = &v["channels"][2];
        assert_eq!(lone["status"], "baked", "{retime}: {lone}");
        if retime == "subtree" {
            assert_eq!(spinner["status"], "retimed", "{spinner}");
            assert_eq!(spinner["retimed_by"]["node_name"], "Mover");
            assert_eq!(v["channels"][0]["retimed"], json!([1]));
        } else {
            assert_ne!(spinner["status"], "retimed", "{spinner}");
        }
    }
}
