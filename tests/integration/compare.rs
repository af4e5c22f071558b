//! `arcbake compare`: the file played by three.js (before as the input, after at constant
//! spacing), the beads' count and colours, two-file mode, skinned corpus files, refusals, and
//! the page in headless Chromium.

use std::path::{Path, PathBuf};
use std::process::Command;

use glam::{DQuat, DVec3, Vec3};
use serde_json::{Value, json};

use crate::builder::{Builder, vec3};
use crate::util::{corpus, out_dir, run, run_ok, samples, scratch};

/// Keys of the mover in [`arc_rig`]: 25 points on a half circle of radius 2, keyed at
/// `4 (k/24)²` s, so the speed grows 47-fold from the first interval to the last.
fn arc_keys() -> (Vec<f32>, Vec<[f32; 3]>) {
    let n = 24;
    let times = (0..=n)
        .map(|k| 4.0 * (k as f32 / n as f32).powi(2))
        .collect();
    let points = (0..=n)
        .map(|k| {
            let a = std::f32::consts::PI * k as f32 / n as f32;
            [2.0 * a.cos(), 0.0, 2.0 * a.sin()]
        })
        .collect();
    (times, points)
}

/// The parent of the mover: moved, turned 30° about +Y and scaled 1.5.
const RIG_TRANSLATION: [f32; 3] = [1.0, 0.5, -1.0];
const RIG_SCALE: f32 = 1.5;

fn rig_rotation() -> DQuat {
    DQuat::from_rotation_y(30f64.to_radians())
}

/// A box moving unevenly along a half circle under a moved, turned and scaled "Rig", with a
/// spin sharing its time accessor ("Patrol"), and a ground whose scale pulses in an animation
/// of its own ("Pulse"). GLB.
fn arc_rig() -> Builder {
    let mut b = Builder::new("arcbake compare test");
    let gm = b.material("Ground", [0.4, 0.45, 0.4, 1.0]);
    let ground_mesh = b.box_mesh("Ground", [4.0, 0.05, 4.0], gm);
    let ground =
        b.node(json!({ "name": "Ground", "mesh": ground_mesh, "translation": [0, -0.5, 0] }));
    let m = b.material("Mover", [0.9, 0.45, 0.1, 1.0]);
    let mesh = b.box_mesh("Mover", [0.2, 0.2, 0.2], m);
    let mover = b.node(json!({ "name": "Mover", "mesh": mesh }));
    let q = rig_rotation().as_quat();
    let rig = b.node(json!({
        "name": "Rig", "children": [mover], "translation": vec3(RIG_TRANSLATION),
        "rotation": [q.x, q.y, q.z, q.w], "scale": vec3([RIG_SCALE; 3])
    }));
    let (times, points) = arc_keys();
    let input = b.times(&times);
    let output = b.vec3s(&points);
    let spin: Vec<[f32; 4]> = times
        .iter()
        .map(|&t| {
            let a = t / 8.0 * std::f32::consts::PI;
            [0.0, a.sin(), 0.0, a.cos()]
        })
        .collect();
    let rot = b.quats(&spin);
    b.push(
        "animations",
        json!({
            "name": "Patrol",
            "channels": [
                { "sampler": 0, "target": { "node": mover, "path": "translation" } },
                { "sampler": 1, "target": { "node": mover, "path": "rotation" } }
            ],
            "samplers": [
                Builder::sampler(input, output, "LINEAR"),
                Builder::sampler(input, rot, "LINEAR")
            ]
        }),
    );
    let pt = b.times(&[0.0, 1.0, 2.0]);
    let pv = b.vec3s(&[[1.0, 1.0, 1.0], [1.1, 1.0, 1.1], [1.0, 1.0, 1.0]]);
    b.push(
        "animations",
        json!({
            "name": "Pulse",
            "channels": [{ "sampler": 0, "target": { "node": ground, "path": "scale" } }],
            "samplers": [Builder::sampler(pt, pv, "LINEAR")]
        }),
    );
    b.scene(&[ground, rig]);
    b
}

/// The mover's world position at time `t` in the input, computed here from the keys.
fn input_world(t: f32) -> DVec3 {
    let (times, points) = arc_keys();
    let track = arcbake::Track::linear(times, points.iter().map(|p| Vec3::from(*p)).collect())
        .expect("a track");
    rig_world(track.sample(t).as_dvec3())
}

fn rig_world(p: DVec3) -> DVec3 {
    DVec3::from(RIG_TRANSLATION.map(f64::from)) + rig_rotation() * (p * f64::from(RIG_SCALE))
}

/// The mover's world speed at time `t` in the input, as the beads measure it: the speed of the
/// key interval that holds `t` (the one that starts there at a key, the last one at the end).
fn input_speed(t: f32) -> f64 {
    let (times, points) = arc_keys();
    let k = times
        .iter()
        .rposition(|&k| k <= t)
        .unwrap_or(0)
        .min(times.len() - 2);
    let d = (Vec3::from(points[k + 1]) - Vec3::from(points[k])).length();
    f64::from(d / (times[k + 1] - times[k]) * RIG_SCALE)
}

fn tools() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tools")
}

/// Whether three.js is installed in `tools/` (`scripts/test` installs it; with
/// `ARCBAKE_REQUIRE_NODE_TOOLS=1` its absence fails the test).
fn have_three() -> bool {
    if tools().join("node_modules/three").is_dir() {
        return true;
    }
    if std::env::var("ARCBAKE_REQUIRE_NODE_TOOLS").as_deref() == Ok("1") {
        panic!(
            "three.js is required but not installed in {}",
            tools().display()
        );
    }
    eprintln!("NOTE: three.js is not installed in tools/ (run scripts/test); skipping");
    false
}

/// World positions of `nodes` at `times` in animation `clip` of `glb`, as three.js plays it.
fn play(glb: &Path, clip: &str, nodes: &[usize], times: &[f64]) -> (f64, Vec<Vec<DVec3>>) {
    let cases = scratch("compare_play").join(format!(
        "{}.json",
        glb.file_stem().unwrap().to_string_lossy()
    ));
    std::fs::write(
        &cases,
        json!({ "clip": clip, "nodes": nodes, "times": times }).to_string(),
    )
    .unwrap();
    let out = Command::new("node")
        .arg(tools().join("play_gltf.mjs"))
        .arg(glb)
        .arg(&cases)
        .output()
        .expect("node runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: Value = serde_json::from_slice(&out.stdout).expect("JSON");
    let positions = v["positions"]
        .as_array()
        .unwrap()
        .iter()
        .map(|per_node| {
            per_node
                .as_array()
                .unwrap()
                .iter()
                .map(|p| {
                    DVec3::new(
                        p[0].as_f64().unwrap(),
                        p[1].as_f64().unwrap(),
                        p[2].as_f64().unwrap(),
                    )
                })
                .collect()
        })
        .collect();
    (v["duration"].as_f64().unwrap(), positions)
}

/// The index of the node named `name`.
fn node_named(doc: &Value, name: &str) -> usize {
    doc["nodes"]
        .as_array()
        .unwrap()
        .iter()
        .position(|n| n["name"] == name)
        .unwrap_or_else(|| panic!("no node named {name:?}"))
}

/// The document of a written file.
fn json_of(path: &Path) -> Value {
    arcbake::load_with(path, &arcbake::Access::new("/"))
        .expect("the output loads")
        .json()
}

/// Runs `compare` on `arc_rig` written as a GLB into `dir`, returning (input, output).
fn compare_rig(dir: &Path, extra: &[&str]) -> (PathBuf, PathBuf) {
    let input = dir.join("rig.glb");
    arc_rig().write_glb(&input);
    let output = dir.join("rig_compare.glb");
    let mut args = vec![
        "compare".to_string(),
        input.display().to_string(),
        "-o".into(),
        output.display().to_string(),
    ];
    args.extend(extra.iter().map(|s| s.to_string()));
    run_ok(&args);
    (input, output)
}

#[test]
fn three_js_plays_after_at_constant_spacing_and_before_as_the_input() {
    let dir = out_dir("compare_three");
    let (input, output) = compare_rig(&dir, &[]);
    let doc = json_of(&output);
    let before = node_named(&doc, "Rig (before)");
    let after = node_named(&doc, "Rig (after)");
    assert_eq!(before, 2, "the original root, renamed");
    let mover_before = doc["nodes"][before]["children"][0].as_u64().unwrap() as usize;
    let mover_after = doc["nodes"][after]["children"][0].as_u64().unwrap() as usize;
    assert_eq!(doc["nodes"][mover_after]["name"], "Mover");
    assert_eq!(
        doc["nodes"][mover_after]["mesh"], doc["nodes"][mover_before]["mesh"],
        "shared"
    );
    let offset = DVec3::from([0, 1, 2].map(|i| {
        doc["nodes"][after]["translation"][i].as_f64().unwrap()
            - doc["nodes"][before]["translation"][i].as_f64().unwrap()
    }));
    // Sideways, clear of the scene: the ground is 8 wide, the rig's path about 6.
    assert!(
        offset.x > 8.0 && offset.y == 0.0 && offset.z == 0.0,
        "offset {offset}"
    );
    let names: Vec<&str> = doc["animations"]
        .as_array()
        .unwrap()
        .iter()
        .map(|a| a["name"].as_str().unwrap())
        .collect();
    assert_eq!(
        names,
        ["Patrol", "Pulse", "compare"],
        "the input's animations kept"
    );
    // Pulse still drives the ground, which was not copied.
    assert_eq!(doc["animations"][1]["channels"][0]["target"]["node"], 0);
    assert_eq!(doc["nodes"][0]["name"], "Ground");
    let compare = &doc["animations"][2];
    let targets: Vec<(u64, &str)> = compare["channels"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| {
            (
                c["target"]["node"].as_u64().unwrap(),
                c["target"]["path"].as_str().unwrap(),
            )
        })
        .collect();
    let (mb, ma) = (mover_before as u64, mover_after as u64);
    assert_eq!(
        targets,
        [
            (mb, "translation"),
            (mb, "rotation"),
            (ma, "translation"),
            (ma, "rotation")
        ]
    );

    if !have_three() {
        return;
    }
    let times: Vec<f64> = (0..41).map(|i| 4.0 * f64::from(i) / 40.0).collect();
    let (duration, played) = play(&output, "compare", &[mover_before, mover_after], &times);
    assert_eq!(duration, 4.0);
    let (_, original) = play(&input, "Patrol", &[1], &times);
    let (b, a) = (&played[0], &played[1]);
    let mut worst_before: f64 = 0.0;
    for (i, (p, q)) in b.iter().zip(&original[0]).enumerate() {
        let d = p.distance(*q);
        worst_before = worst_before.max(d);
        assert!(
            d < 1e-5,
            "before at t = {}: {p} vs the input's {q}",
            times[i]
        );
        // And as computed here from the keys.
        assert!(p.distance(input_world(times[i] as f32)) < 1e-5);
    }
    let steps: Vec<f64> = a.windows(2).map(|w| w[0].distance(w[1])).collect();
    let mean = steps.iter().sum::<f64>() / steps.len() as f64;
    let spread = steps
        .iter()
        .map(|s| (s / mean - 1.0).abs())
        .fold(0.0, f64::max);
    assert!(
        spread < 0.01,
        "after: steps {steps:?} vary by {spread} of their mean"
    );
    let before_steps: Vec<f64> = b.windows(2).map(|w| w[0].distance(w[1])).collect();
    let uneven = before_steps.iter().cloned().fold(0.0, f64::max)
        / before_steps.iter().cloned().fold(f64::INFINITY, f64::min);
    assert!(uneven > 10.0, "the input is uneven: {uneven}");
    for end in [0, 40] {
        assert!(
            a[end].distance(b[end] + offset) < 1e-4,
            "after starts and ends where before does, moved by the offset"
        );
    }
    eprintln!(
        "compare in three.js: after steps within {:.3} % of their mean, before within {worst_before:e} of the input (input steps vary {uneven:.0}-fold)",
        spread * 100.0
    );
}

/// The beads of mesh `name`: one colour and one centre per sphere of 42 vertices.
fn beads_of(path: &Path, name: &str) -> Vec<(DVec3, [f32; 3])> {
    let (doc, buffers, _) = gltf::import(path).expect("the gltf crate reads it");
    let mesh = doc
        .meshes()
        .find(|m| m.name() == Some(name))
        .unwrap_or_else(|| panic!("no mesh {name:?}"));
    let prim = mesh.primitives().next().expect("a primitive");
    let r = prim.reader(|b| Some(&buffers[b.index()].0[..]));
    let positions: Vec<[f32; 3]> = r.read_positions().expect("positions").collect();
    let colors: Vec<[f32; 3]> = r.read_colors(0).expect("colors").into_rgb_f32().collect();
    assert_eq!(positions.len() % 42, 0);
    positions
        .chunks(42)
        .zip(colors.chunks(42))
        .map(|(p, c)| {
            assert!(c.iter().all(|x| x == &c[0]), "one colour a bead");
            let centre = p
                .iter()
                .map(|v| DVec3::from(v.map(f64::from)))
                .sum::<DVec3>()
                / 42.0;
            (centre, c[0])
        })
        .collect()
}

#[test]
fn beads_count_and_colours() {
    let dir = out_dir("compare_beads");
    let (_, output) = compare_rig(&dir, &["--beads", "25", "--offset", "10,0,-2"]);
    let doc = json_of(&output);
    assert!(
        doc["extensionsUsed"]
            .as_array()
            .unwrap()
            .iter()
            .any(|e| e == "KHR_materials_unlit"),
        "the unlit extension is declared"
    );
    let before = beads_of(&output, "Mover beads (before)");
    let after = beads_of(&output, "Mover beads (after)");
    assert_eq!((before.len(), after.len()), (25, 25));
    // In world space: bead i is where the mover is at t = 4 i / 24.
    let offset = DVec3::new(10.0, 0.0, -2.0);
    for (i, ((b, _), (a, _))) in before.iter().zip(&after).enumerate() {
        let t = 4.0 * i as f32 / 24.0;
        assert!(b.distance(input_world(t)) < 1e-4, "before bead {i} at {b}");
        if i == 0 || i == 24 {
            assert!(
                a.distance(input_world(t) + offset) < 1e-4,
                "after bead {i} at {a}"
            );
        }
    }
    let steps: Vec<f64> = after.windows(2).map(|w| w[0].0.distance(w[1].0)).collect();
    let mean = steps.iter().sum::<f64>() / steps.len() as f64;
    assert!(
        steps.iter().all(|s| (s / mean - 1.0).abs() < 0.01),
        "after beads evenly spaced"
    );

    // Slow is blue, fast is red, on one scale for both.
    let blueness = |c: [f32; 3]| c[2] - c[0];
    let speeds: Vec<f64> = (0..25)
        .map(|i| input_speed(4.0 * i as f32 / 24.0))
        .collect();
    let slowest = (0..25)
        .min_by(|&i, &j| speeds[i].total_cmp(&speeds[j]))
        .unwrap();
    let fastest = (0..25)
        .max_by(|&i, &j| speeds[i].total_cmp(&speeds[j]))
        .unwrap();
    let colours: Vec<[f32; 3]> = before.iter().map(|b| b.1).collect();
    let bluest = (0..25)
        .max_by(|&i, &j| blueness(colours[i]).total_cmp(&blueness(colours[j])))
        .unwrap();
    let reddest = (0..25)
        .min_by(|&i, &j| blueness(colours[i]).total_cmp(&blueness(colours[j])))
        .unwrap();
    // (Beads in one key interval share its speed: compare speeds, not indices.)
    assert_eq!(
        speeds[bluest], speeds[slowest],
        "the bluest bead is a slowest one"
    );
    assert_eq!(
        speeds[reddest], speeds[fastest],
        "the reddest bead is a fastest one"
    );
    assert_eq!(colours[slowest], arcbake::SLOW_COLOR);
    assert_eq!(colours[fastest], arcbake::FAST_COLOR);
    for i in 0..25 {
        for j in 0..25 {
            if speeds[i] < speeds[j] - 1e-6 {
                assert!(
                    blueness(colours[i]) > blueness(colours[j]),
                    "beads {i}, {j}"
                );
            }
        }
    }
    let a0 = after[0].1;
    let spread = after
        .iter()
        .flat_map(|(_, c)| (0..3).map(move |k| (c[k] - a0[k]).abs()))
        .fold(0.0f32, f32::max);
    assert!(spread < 0.01, "after beads all one colour: spread {spread}");
    assert!(
        blueness(a0) < blueness(colours[slowest]) && blueness(a0) > blueness(colours[fastest]),
        "the constant speed lies between the slowest and the fastest"
    );

    // No beads: no bead meshes, no unlit material.
    let none = dir.join("no_beads.glb");
    run_ok([
        "compare",
        dir.join("rig.glb").to_str().unwrap(),
        "-o",
        none.to_str().unwrap(),
        "--beads",
        "0",
    ]);
    let doc = json_of(&none);
    assert!(doc["extensionsUsed"].is_null());
    assert_eq!(doc["meshes"].as_array().unwrap().len(), 2);
}

#[test]
fn two_files_compare_as_one_baked_in_memory() {
    let dir = out_dir("compare_two_files");
    let (input, one) = compare_rig(&dir, &[]);
    let baked = dir.join("rig_baked.glb");
    run_ok([
        "bake",
        input.to_str().unwrap(),
        "-o",
        baked.to_str().unwrap(),
    ]);
    let kept = dir.join("rig_kept.glb");
    run_ok([
        "bake",
        input.to_str().unwrap(),
        "-o",
        kept.to_str().unwrap(),
        "--keep-original",
    ]);
    let want = std::fs::read(&one).unwrap();
    for (baked, out) in [(&baked, "two.glb"), (&kept, "two_kept.glb")] {
        let out = dir.join(out);
        let r = run_ok([
            "compare",
            input.to_str().unwrap(),
            baked.to_str().unwrap(),
            "-o",
            out.to_str().unwrap(),
        ]);
        assert!(r.stderr.contains("1 channel"), "{}", r.stderr);
        assert!(
            std::fs::read(&out).unwrap() == want,
            "{} gives the file the in-memory bake gives",
            baked.display()
        );
    }
    // Another scene is refused, naming the baked file; nothing is written.
    let other = dir.join("other.glb");
    run_ok([
        "bake",
        samples().join("cubic_orbit.glb").to_str().unwrap(),
        "-o",
        other.to_str().unwrap(),
    ]);
    let out = dir.join("mismatch.glb");
    let r = run([
        "compare",
        input.to_str().unwrap(),
        other.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
    ]);
    assert_eq!(r.code, 1, "{}", r.stderr);
    assert!(
        r.stderr
            .starts_with(&format!("error: {}: ", other.display()))
            && r.stderr.contains("not the same scene"),
        "{}",
        r.stderr
    );
    assert!(!out.exists());
}

#[test]
fn skinned_corpus_files_compare_with_their_own_skins() {
    let Some(dir) = corpus() else { return };
    let out = out_dir("compare_skinned");
    let mut compared = 0;
    // Their translations are on skin joints, which are baked only when named (root motion on
    // the hips).
    for (file, joint) in [
        ("CesiumMan.glb", "Skeleton_torso_joint_1"),
        ("Fox.glb", "b_Hip_01"),
    ] {
        let input = dir.join(file);
        if !input.is_file() {
            crate::util::missing("ARCBAKE_REQUIRE_CORPUS", &format!("{file} of the corpus"));
            continue;
        }
        let output = out.join(file);
        let r = run_ok([
            "compare",
            input.to_str().unwrap(),
            "-o",
            output.to_str().unwrap(),
            "--node",
            joint,
        ]);
        let (src, doc) = (json_of(&input), json_of(&output));
        let skins = |d: &Value| d["skins"].as_array().map_or(0, Vec::len);
        assert_eq!(skins(&doc), 2 * skins(&src), "{file}: a skin for each copy");
        let n = src["nodes"].as_array().unwrap().len();
        for (i, skin) in doc["skins"]
            .as_array()
            .unwrap()
            .iter()
            .enumerate()
            .skip(skins(&src))
        {
            let original = &doc["skins"][i - skins(&src)];
            assert_eq!(
                skin["inverseBindMatrices"], original["inverseBindMatrices"],
                "shared"
            );
            for (j, o) in skin["joints"]
                .as_array()
                .unwrap()
                .iter()
                .zip(original["joints"].as_array().unwrap())
            {
                let (j, o) = (j.as_u64().unwrap() as usize, o.as_u64().unwrap() as usize);
                assert!(j >= n, "{file}: the copy's joints are copies");
                assert_eq!(
                    doc["nodes"][j]["name"]
                        .as_str()
                        .map(|s| s.trim_end_matches(" (after)")),
                    src["nodes"][o]["name"].as_str(),
                    "{file}: joint {o} copied as {j}"
                );
            }
        }
        let meshes = |d: &Value| d["meshes"].as_array().unwrap().len();
        assert!(
            meshes(&doc) > meshes(&src),
            "{file}: bead meshes added, none copied: {}",
            r.stderr
        );
        if let Some(errors) = validator_errors(&output) {
            assert_eq!(errors, 0, "{file}: the validator finds errors");
        }
        compared += 1;
    }
    eprintln!("compared {compared} skinned corpus files");
}

/// The validator's error count for `file`, `None` when it is not installed (as `have_three`).
fn validator_errors(file: &Path) -> Option<u64> {
    if !tools().join("node_modules/gltf-validator").is_dir() {
        if std::env::var("ARCBAKE_REQUIRE_NODE_TOOLS").as_deref() == Ok("1") {
            panic!("the validator is required but not installed in tools/");
        }
        return None;
    }
    let out = Command::new("node")
        .arg(tools().join("validate.mjs"))
        .arg("--json")
        .arg(file)
        .output()
        .expect("node runs");
    let v: Value = serde_json::from_slice(&out.stdout).expect("validator JSON");
    v["errors"].as_u64()
}

#[test]
fn refusals_write_nothing() {
    let dir = out_dir("compare_refusals");
    let input = dir.join("rig.glb");
    arc_rig().write_glb(&input);
    let inp = input.to_str().unwrap();
    let out = dir.join("c.glb");
    let o = out.to_str().unwrap();
    let txt = dir.join("c.txt");
    let nowhere = dir.join("missing/c.html");
    let cases: [(&[&str], i32, &str); 8] = [
        (
            &["compare", inp, "-o", txt.to_str().unwrap()],
            2,
            "must end in .gltf or .glb",
        ),
        (
            &["compare", inp, "-o", o, "--html", nowhere.to_str().unwrap()],
            1,
            "does not exist",
        ),
        (
            &["compare", inp, "-o", o, "--html", txt.to_str().unwrap()],
            2,
            "must end in .html",
        ),
        (&["compare", inp, "-o", inp], 1, "would overwrite an input"),
        (
            &["compare", inp, "-o", o, "--html", inp],
            2,
            "must end in .html",
        ),
        (
            &["compare", inp, "-o", o, "--offset", "1,2"],
            2,
            "three numbers",
        ),
        (&["compare", inp, "-o", o, "--three-url", "x"], 2, "--html"),
        (
            &["compare", inp, "-o", o, "--beads", "100000"],
            2,
            "from 0 to 10000",
        ),
    ];
    for (args, code, message) in cases {
        let r = run(args);
        assert_eq!(r.code, code, "{args:?}: {}", r.stderr);
        assert!(r.stderr.contains(message), "{args:?}: {}", r.stderr);
        assert!(!out.exists(), "{args:?} wrote the output");
        assert!(!txt.exists(), "{args:?} wrote {}", txt.display());
    }
    assert_eq!(
        std::fs::read(&input).unwrap(),
        arc_rig().glb_bytes(),
        "input untouched"
    );
    // Nothing baked, nothing to compare: the message names the input.
    let still = dir.join("still.gltf");
    let mut b = Builder::new("still");
    let n = b.node(json!({ "name": "Still" }));
    b.scene(&[n]);
    b.write_embedded(&still);
    let r = run(["compare", still.to_str().unwrap(), "-o", o]);
    assert_eq!(r.code, 1);
    assert!(
        r.stderr
            .starts_with(&format!("error: {}: ", still.display()))
            && r.stderr.contains("nothing to compare"),
        "{}",
        r.stderr
    );
    assert!(!out.exists());
    let leftovers: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .flatten()
        .filter(|e| e.file_name().to_string_lossy().ends_with(".tmp"))
        .collect();
    assert!(leftovers.is_empty(), "temporary files left: {leftovers:?}");
}

/// Chromium, if installed: `$ARCBAKE_CHROMIUM`, else `chromium` on the `PATH`. With
/// `ARCBAKE_REQUIRE_BROWSER=1` (set by `scripts/test` where it is installed) its absence fails.
fn chromium() -> Option<PathBuf> {
    let found = std::env::var_os("ARCBAKE_CHROMIUM")
        .map(PathBuf::from)
        .or_else(|| {
            std::env::var_os("PATH").and_then(|paths| {
                std::env::split_paths(&paths)
                    .map(|d| d.join("chromium"))
                    .find(|p| p.is_file())
            })
        });
    if found.is_none() {
        if std::env::var("ARCBAKE_REQUIRE_BROWSER").as_deref() == Ok("1") {
            panic!("Chromium is required (ARCBAKE_REQUIRE_BROWSER=1) but not installed");
        }
        eprintln!(
            "NOTE: Chromium is not installed (apt-get install chromium); skipping the page test"
        );
    }
    found
}

#[test]
fn the_page_plays_in_headless_chromium() {
    let Some(browser) = chromium() else { return };
    if !have_three() {
        return;
    }
    let dir = out_dir("compare_page");
    let input = samples().join("uneven_linear.gltf");
    let glb = dir.join("patrol.glb");
    let html = dir.join("patrol.html");
    run_ok([
        "compare",
        input.to_str().unwrap(),
        "-o",
        glb.to_str().unwrap(),
        "--html",
        html.to_str().unwrap(),
        "--three-url",
        "/three",
    ]);
    let page = std::fs::read_to_string(&html).unwrap();
    assert!(
        page.contains(r#""glb":"patrol.glb""#),
        "the GLB by a relative URL"
    );
    assert!(page.contains(r#""three":"/three/build/three.module.js""#));
    let shot = dir.join("patrol.png");
    let three = tools().join("node_modules/three");
    let out = Command::new("node")
        .arg(tools().join("page_shot.mjs"))
        .args(["--chromium", browser.to_str().unwrap()])
        .args(["--serve", &format!("/={}", dir.display())])
        .args(["--serve", &format!("/three={}", three.display())])
        .args(["--page", "/patrol.html", "--out", shot.to_str().unwrap()])
        .args(["--timeout", "60"])
        .output()
        .expect("node runs");
    let report = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "the page did not get ready: {report}\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: Value = serde_json::from_str(report.trim()).expect("JSON");
    assert_eq!(v["ready"], true);
    assert_eq!(v["errors"], json!([]), "console errors: {report}");
    let status: Value = serde_json::from_str(v["status"].as_str().unwrap()).expect("status JSON");
    assert_eq!(status, json!({ "clip": "compare", "duration": 6 }));

    let img = image::open(&shot).expect("a PNG").to_rgb8();
    assert_eq!((img.width(), img.height()), (1200, 900));
    let mut counts = std::collections::HashMap::new();
    for p in img.pixels() {
        *counts.entry(p.0).or_insert(0usize) += 1;
    }
    let total = (img.width() * img.height()) as usize;
    let most = counts.values().copied().max().unwrap();
    assert!(
        counts.len() > 200,
        "not blank: {} distinct colours",
        counts.len()
    );
    assert!(
        most < total * 9 / 10,
        "not one colour: {most} of {total} pixels alike"
    );
    // The graph's two curves are drawn in plot's colours.
    let near = |c: [u8; 3]| {
        img.pixels()
            .filter(|p| p.0.iter().zip(c).all(|(&a, b)| a.abs_diff(b) <= 16))
            .count()
    };
    assert!(near(arcbake::BEFORE_COLOR) > 200 && near(arcbake::AFTER_COLOR) > 200);
    eprintln!(
        "page in Chromium: {} distinct colours, the commonest on {:.0} % of the pixels",
        counts.len(),
        100.0 * most as f64 / total as f64
    );
    if std::env::var("ARCBAKE_WRITE_DOCS").as_deref() == Ok("1") {
        let docs = Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/compare.png");
        std::fs::copy(&shot, &docs).expect("write docs/compare.png");
    }
}
