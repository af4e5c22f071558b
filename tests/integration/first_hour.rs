//! What a new user meets in the first hour, as the README tells it: the quick start and the
//! examples run as written, numbers and usage errors get the real message and exit 2, settings
//! files are blamed once with their line, shell completions and examples in `--help`.

use std::path::Path;

use serde_json::{Value, json};

use crate::builder::Builder;
use crate::util::{out_dir, run, run_ok, samples, scratch};

fn sample(name: &str) -> String {
    samples().join(name).display().to_string()
}

fn readme() -> String {
    std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("README.md"))
        .expect("the README is there")
}

/// The fenced blocks of `text` whose info string is `lang`, each as its lines.
fn blocks<'a>(text: &'a str, lang: &str) -> Vec<Vec<&'a str>> {
    let mut out = Vec::new();
    let mut current: Option<Vec<&str>> = None;
    for line in text.lines() {
        let fence = line.trim_start().strip_prefix("```");
        match (&mut current, fence) {
            (None, Some(info)) if info.trim() == lang => current = Some(Vec::new()),
            (Some(_), Some(_)) => out.extend(current.take()),
            (Some(lines), None) => lines.push(line),
            _ => {}
        }
    }
    out
}

#[test]
fn the_quick_start_puts_arcbake_on_the_path_before_the_examples_use_it() {
    let text = readme();
    let quick = &text[text.find("## Quick start").expect("a Quick start")..];
    let quick = &quick[..quick.find("\nMore examples").expect("then more examples")];
    let block = &blocks(quick, "sh")[0];
    assert!(
        block
            .iter()
            .any(|l| l.starts_with("cargo install --path .")),
        "the Quick start does not install arcbake: {block:?}"
    );
    // Every command line of the README after the install line.
    let commands: Vec<&str> = blocks(&text, "sh").into_iter().flatten().collect();
    let first_use = commands
        .iter()
        .position(|l| l.starts_with("arcbake "))
        .expect("examples");
    let install = commands
        .iter()
        .position(|l| l.starts_with("cargo install --path ."))
        .expect("the install line");
    assert!(
        install < first_use,
        "arcbake is used before it is installed"
    );
}

#[test]
fn the_library_examples_are_complete_with_no_hidden_lines() {
    let text = readme();
    let rust = blocks(&text, "rust");
    assert!(rust.len() >= 2, "the README's Library examples are gone");
    for block in rust {
        for line in &block {
            let t = line.trim_start();
            assert!(
                !(t == "#" || t.starts_with("# ")),
                "a hidden doctest line a reader cannot copy: {line:?}"
            );
            assert!(!t.contains("tempfile"), "needs a dev-dependency: {line:?}");
        }
        assert!(
            block.iter().any(|l| l.starts_with("fn main()")),
            "not a whole program: {block:?}"
        );
    }
}

#[test]
fn dash_o_creates_the_missing_output_folder() {
    let dir = out_dir("first_hour_dash_o");
    let out = dir.join("out/deeper/in.gltf");
    let r = run_ok([
        "bake",
        &sample("uneven_linear.gltf"),
        "-o",
        out.to_str().unwrap(),
    ]);
    assert!(out.is_file(), "{}", r.stderr);
    assert!(dir.join("out/deeper/in.bin").is_file(), "the sidecar");
    assert!(r.stderr.contains("in.gltf"), "{}", r.stderr);
}

#[test]
fn a_failed_bake_creates_no_output_folder() {
    let dir = scratch("first_hour_no_folder");
    let broken = dir.join("broken.gltf");
    std::fs::write(&broken, "{ \"asset\": ").unwrap();
    let r = run([
        "bake",
        broken.to_str().unwrap(),
        "-o",
        dir.join("out/x.glb").to_str().unwrap(),
    ]);
    assert_eq!(r.code, 1, "{}", r.stderr);
    assert!(!dir.join("out").exists(), "a folder was left for nothing");
}

#[test]
fn negative_numbers_get_the_settings_message_not_a_hint_about_dashes() {
    let input = sample("uneven_linear.gltf");
    let dir = scratch("first_hour_negative");
    let out = dir.join("x.glb");
    let out = out.to_str().unwrap();
    for (args, message) in [
        (
            vec!["bake", &input, "-o", out, "--fps", "-3"],
            "fps must be positive, found -3",
        ),
        (
            vec!["bake", &input, "-o", out, "--duration", "-1"],
            "duration must be positive, found -1",
        ),
        (
            vec!["bake", &input, "-o", out, "--velocity", "-2.5"],
            "velocity must be positive, found -2.5",
        ),
        (vec!["bake", &input, "-o", out, "--jobs", "-2"], "--jobs"),
        (
            vec!["check", &input, "--max-cv", "-1"],
            "expected a number ≥ 0",
        ),
        (
            vec!["plot", &input, "-o", "x.png", "--fps", "-30"],
            "fps must be positive",
        ),
    ] {
        let r = run(&args);
        assert_eq!(r.code, 2, "{args:?}: {}", r.stderr);
        assert!(r.stderr.contains(message), "{args:?}: {}", r.stderr);
        assert!(!r.stderr.contains("'-- -"), "{args:?}: {}", r.stderr);
        assert!(!Path::new(out).exists());
    }
    // A negative start time is a time like any other.
    let r = run(["bake", &input, "-o", out, "--start", "-1"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
}

#[test]
fn usage_like_errors_exit_2() {
    let dir = scratch("first_hour_usage");
    let out = dir.join("x.glb");
    let r = run([
        "bake",
        &sample("uneven_linear.gltf"),
        &sample("cubic_orbit.glb"),
        "-o",
        out.to_str().unwrap(),
    ]);
    assert_eq!(r.code, 2, "{}", r.stderr);
    assert!(
        r.stderr
            .contains("-o writes one file, but the inputs hold 2"),
        "{}",
        r.stderr
    );
    assert!(!out.exists());
    let jpg = dir.join("x.jpg");
    let r = run([
        "plot",
        &sample("cubic_orbit.glb"),
        "-o",
        jpg.to_str().unwrap(),
    ]);
    assert_eq!(r.code, 2, "{}", r.stderr);
    assert!(
        r.stderr.contains("a picture must end in .png or .svg"),
        "{}",
        r.stderr
    );
    assert!(!jpg.exists());
}

/// A folder of two inputs with `toml` as its `arcbake.toml`, and a bad speed table next to it.
fn config_tree(test: &str, toml: &str) -> std::path::PathBuf {
    let dir = scratch(test);
    let tree = dir.join("assets");
    std::fs::create_dir_all(&tree).unwrap();
    for f in ["uneven_linear.gltf", "uneven_linear.bin", "cubic_orbit.glb"] {
        std::fs::copy(samples().join(f), tree.join(f)).unwrap();
    }
    std::fs::write(tree.join("bad.json"), "[[0,0],[0.5,0.7],[0.6,0.4],[1,1]]").unwrap();
    std::fs::write(tree.join("arcbake.toml"), toml).unwrap();
    dir
}

#[test]
fn a_bad_config_value_is_one_usage_error_with_its_line_and_column() {
    for (toml, message) in [
        (
            "speed = \"constant\"\n\n[[rule]]\nglob = \"*.glb\"\nfps = -1\n",
            "arcbake.toml: line 5, column 7: fps must be positive, found -1",
        ),
        (
            "interpolation = \"quadratic\"\n",
            "arcbake.toml: line 1, column 17: interpolation must be linear or cubic",
        ),
        (
            "fps = 30\nspeed = \"table:bad.json\"\n",
            "arcbake.toml: line 2, column 9: speed table",
        ),
        (
            "fps = \"x\"\n",
            "arcbake.toml: TOML parse error at line 1, column 7",
        ),
    ] {
        let dir = config_tree("first_hour_config", toml);
        let baked = dir.join("baked");
        let r = run([
            "bake",
            dir.join("assets").to_str().unwrap(),
            "--out-dir",
            baked.to_str().unwrap(),
        ]);
        assert_eq!(r.code, 2, "{toml}: {}", r.stderr);
        assert!(r.stderr.contains(message), "{toml}: {}", r.stderr);
        assert_eq!(
            r.stderr.matches("error:").count(),
            1,
            "reported once: {}",
            r.stderr
        );
        assert!(
            !r.stderr.contains(".glb") && !r.stderr.contains(".gltf"),
            "blamed on an input: {}",
            r.stderr
        );
        assert!(!baked.exists(), "{toml}: something was written");
    }
}

#[test]
fn a_bad_speed_table_on_the_command_line_is_one_usage_error() {
    let dir = config_tree("first_hour_table", "");
    let table = dir.join("assets/bad.json");
    let speed = format!("table:{}", table.display());
    let assets = dir.join("assets");
    let baked = dir.join("baked");
    for args in [
        vec![
            "bake",
            assets.to_str().unwrap(),
            "--out-dir",
            baked.to_str().unwrap(),
            "--speed",
            &speed,
        ],
        vec!["check", assets.to_str().unwrap(), "--speed", &speed],
    ] {
        let r = run(&args);
        assert_eq!(r.code, 2, "{}: {}", args[0], r.stderr);
        assert_eq!(
            r.stderr.matches("error:").count(),
            1,
            "{}: {}",
            args[0],
            r.stderr
        );
        assert!(
            r.stderr.contains("bad.json") && r.stderr.contains("key 2 is below key 1"),
            "{}: {}",
            args[0],
            r.stderr
        );
    }
    assert!(!baked.exists());
}

#[test]
fn completions_for_every_shell() {
    for shell in ["bash", "zsh", "fish", "powershell"] {
        let r = run_ok(["completions", shell]);
        assert!(
            r.stdout.contains("arcbake") && r.stdout.contains("inspect"),
            "{shell}: {}",
            r.stdout
        );
        assert!(r.stdout.contains("duration"), "{shell}: no flags");
    }
    let r = run(["completions", "tcsh"]);
    assert_eq!(r.code, 2, "{}", r.stderr);
}

#[test]
fn help_ends_with_examples_of_the_common_commands() {
    let r = run_ok(["--help"]);
    let examples = &r.stdout[r.stdout.find("Examples:").expect("an Examples section")..];
    let commands: Vec<&str> = examples
        .lines()
        .filter(|l| l.starts_with("  arcbake "))
        .collect();
    assert_eq!(commands.len(), 5, "{examples}");
    for sub in ["inspect", "bake", "check"] {
        assert!(
            commands
                .iter()
                .any(|c| c.contains(&format!("arcbake {sub} "))),
            "no {sub} example: {examples}"
        );
    }
    assert!(r.stdout.contains("completions"), "{}", r.stdout);
}

#[test]
fn the_release_binary_carries_no_debug_info_and_profiling_does() {
    let text =
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("Cargo.toml")).unwrap();
    let manifest: toml::Table = text.parse().unwrap();
    let profile = &manifest["profile"];
    let release = &profile["release"];
    assert!(
        matches!(
            release.get("debug"),
            None | Some(toml::Value::Boolean(false))
        ) || release.get("debug") == Some(&toml::Value::Integer(0)),
        "the release profile carries debug info: {release:?}"
    );
    let profiling = &profile["profiling"];
    assert_eq!(profiling["inherits"].as_str(), Some("release"));
    assert!(
        profiling["debug"] == toml::Value::Boolean(true)
            || profiling["debug"].as_integer().is_some_and(|d| d > 0),
        "{profiling:?}"
    );
}

/// A file with a channel of each kind a user meets: a real motion (`Walker`), one of f32
/// rounding noise (`Bone`, a bone that does not really move), a STEP one (`Door`), and a
/// rotation of the walker.
fn mixed_scene(path: &Path) {
    let mut b = Builder::new("arcbake tests");
    let walker = b.node(json!({ "name": "Walker" }));
    let bone = b.node(json!({ "name": "Bone" }));
    let door = b.node(json!({ "name": "Door" }));
    let t = b.times(&[0.0, 1.0, 3.0]);
    let walk = b.vec3s(&[[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 4.0, 0.0]]);
    let step = f32::EPSILON * 100.0;
    let noise = b.vec3s(&[
        [100.0, 50.0, 0.0],
        [100.0 + step, 50.0, 0.0],
        [100.0, 50.0 + step, 0.0],
    ]);
    let open = b.vec3s(&[[0.0, 0.0, 0.0], [0.0, 2.0, 0.0], [0.0, 0.0, 0.0]]);
    let turn = b.quats(&[
        [0.0, 0.0, 0.0, 1.0],
        [0.0, 0.0, 0.38268343, 0.9238795],
        [0.0, 0.0, 0.70710677, 0.70710677],
    ]);
    b.push(
        "animations",
        json!({ "name": "Day",
        "channels": [
            { "sampler": 0, "target": { "node": walker, "path": "translation" } },
            { "sampler": 1, "target": { "node": bone, "path": "translation" } },
            { "sampler": 2, "target": { "node": door, "path": "translation" } },
            { "sampler": 3, "target": { "node": walker, "path": "rotation" } },
        ],
        "samplers": [
            Builder::sampler(t, walk, "LINEAR"),
            Builder::sampler(t, noise, "LINEAR"),
            Builder::sampler(t, open, "STEP"),
            Builder::sampler(t, turn, "LINEAR"),
        ] }),
    );
    b.scene(&[walker, bone, door]);
    b.write_embedded(path);
}

#[test]
fn inspect_takes_files_and_folders_with_a_header_each() {
    let dir = out_dir("first_hour_inspect");
    std::fs::copy(samples().join("cubic_orbit.glb"), dir.join("orbit.glb")).unwrap();
    mixed_scene(&dir.join("sub_mixed.gltf"));
    let missing = dir.join("missing.glb");
    let r = run([
        "inspect",
        dir.to_str().unwrap(),
        &sample("uneven_linear.gltf"),
        missing.to_str().unwrap(),
    ]);
    assert_eq!(r.code, 1, "a missing file fails the run: {}", r.stderr);
    let headers: Vec<&str> = r.stdout.lines().filter(|l| l.starts_with("== ")).collect();
    assert_eq!(headers.len(), 3, "{}", r.stdout);
    assert!(headers[0].contains("orbit.glb") && headers[1].contains("sub_mixed.gltf"));
    assert!(headers[2].contains("uneven_linear.gltf"));
    assert_eq!(r.stdout.matches("animation  ").count(), 3, "{}", r.stdout);
    // The OS error once, after the file's name, without its number.
    let errors: Vec<&str> = r
        .stderr
        .lines()
        .filter(|l| l.starts_with("error:"))
        .collect();
    assert_eq!(errors.len(), 1, "{}", r.stderr);
    assert!(
        errors[0].ends_with("missing.glb: cannot read: No such file or directory"),
        "{}",
        errors[0]
    );
    // JSON: an array of one object per file.
    let r = run_ok([
        "inspect",
        "--json",
        dir.to_str().unwrap(),
        &sample("uneven_linear.gltf"),
    ]);
    let v: Value = serde_json::from_str(&r.stdout).unwrap();
    assert_eq!(v.as_array().map(Vec::len), Some(3), "{v}");
    assert!(
        v[2]["input"]
            .as_str()
            .unwrap()
            .ends_with("uneven_linear.gltf")
    );
    // One file: as before, no header, one object.
    let r = run_ok(["inspect", &sample("uneven_linear.gltf")]);
    assert!(r.stdout.starts_with("animation"), "{}", r.stdout);
    let r = run_ok(["inspect", "--json", &sample("uneven_linear.gltf")]);
    let v: Value = serde_json::from_str(&r.stdout).unwrap();
    assert!(v.is_object());
}

#[test]
fn inspect_says_noise_for_a_channel_of_rounding_noise() {
    let dir = scratch("first_hour_noise");
    let file = dir.join("mixed.gltf");
    mixed_scene(&file);
    let r = run_ok(["inspect", file.to_str().unwrap()]);
    let bone = r
        .stdout
        .lines()
        .find(|l| l.contains("Bone (1)"))
        .unwrap_or_else(|| panic!("{}", r.stdout));
    assert!(bone.contains("noise"), "{bone}");
    assert!(
        !bone.contains("0.0000"),
        "a length or cv shown for noise: {bone}"
    );
    let walker = r.stdout.lines().find(|l| l.contains("Walker (0)")).unwrap();
    assert!(
        !walker.contains("noise") && walker.contains("5.0000"),
        "{walker}"
    );
    let r = run_ok(["inspect", "--json", file.to_str().unwrap()]);
    let v: Value = serde_json::from_str(&r.stdout).unwrap();
    assert_eq!(v["paths"][1]["noise"], true);
    assert_eq!(v["paths"][0]["noise"], false);
}

#[test]
fn skipped_channels_are_counted_by_reason_and_rotations_are_not_skipped() {
    let dir = scratch("first_hour_skips");
    let input = dir.join("mixed.gltf");
    mixed_scene(&input);
    let out = out_dir("first_hour_skips").join("mixed.glb");
    let r = run_ok(["bake", input.to_str().unwrap(), "-o", out.to_str().unwrap()]);
    assert!(
        r.stderr
            .contains("baked 1 translation channel (2 skipped: 1 below-precision, 1 step) →"),
        "{}",
        r.stderr
    );
    let summary = r.stderr.lines().last().unwrap();
    assert!(
        summary.contains("1 channel baked, 2 skipped: 1 below-precision, 1 step;"),
        "{summary}"
    );
    assert!(!r.stderr.contains("rotation"), "{}", r.stderr);
    assert_eq!(
        r.stderr.lines().count(),
        2,
        "one line per channel without -v: {}",
        r.stderr
    );
    let r = run_ok([
        "bake",
        input.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "-v",
    ]);
    let skipped: Vec<&str> = r
        .stderr
        .lines()
        .filter(|l| l.trim_start().starts_with("skipped"))
        .collect();
    assert_eq!(skipped.len(), 2, "{}", r.stderr);
    assert!(skipped[0].contains("Bone") && skipped[1].contains("Door"));
    // The walker's rotation is no motion path: never skipped (it is re-timed with the walker).
    assert!(
        skipped.iter().all(|l| !l.contains("rotation")),
        "{}",
        r.stderr
    );
    // A batch counts over its files.
    let tree = dir.join("tree");
    std::fs::create_dir_all(&tree).unwrap();
    mixed_scene(&tree.join("a.gltf"));
    mixed_scene(&tree.join("b.gltf"));
    let r = run_ok([
        "bake",
        tree.to_str().unwrap(),
        "--out-dir",
        out_dir("first_hour_skips_tree").to_str().unwrap(),
    ]);
    assert!(
        r.stderr
            .contains("2 files: 2 baked, 0 skipped (unchanged), 0 failed; 2 channels baked, 4 skipped: 2 below-precision, 2 step;"),
        "{}",
        r.stderr
    );
}

#[test]
fn a_file_with_nothing_to_bake_says_unchanged_and_gets_no_picture() {
    let dir = scratch("first_hour_unchanged");
    let input = dir.join("mixed.gltf");
    mixed_scene(&input);
    let out = out_dir("first_hour_unchanged").join("door.glb");
    let pictures = dir.join("pictures");
    let report = dir.join("report.json");
    let r = run_ok([
        "bake",
        input.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "--node",
        "Door",
        "--plot",
        pictures.to_str().unwrap(),
        "--report",
        report.to_str().unwrap(),
    ]);
    assert!(
        r.stderr
            .contains("unchanged: no translation channel to bake (1 skipped: 1 step) →"),
        "{}",
        r.stderr
    );
    assert!(!r.stderr.contains("baked 0"), "{}", r.stderr);
    assert!(!r.stderr.contains("picture"), "{}", r.stderr);
    assert!(
        r.stderr
            .contains("1 file: 0 baked, 1 with nothing to bake,"),
        "{}",
        r.stderr
    );
    assert!(out.is_file(), "the output is still written");
    assert!(
        !pictures.exists() || std::fs::read_dir(&pictures).unwrap().next().is_none(),
        "a picture of nothing"
    );
    let v: Value = serde_json::from_str(&std::fs::read_to_string(&report).unwrap()).unwrap();
    assert_eq!(v["totals"]["unchanged"], 1);
    assert_eq!(v["files"][0]["plots"].as_array().map(Vec::len), Some(0));
    // A file that changes still gets its picture.
    let r = run_ok([
        "bake",
        input.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "--plot",
        pictures.to_str().unwrap(),
    ]);
    assert!(r.stderr.contains("picture →"), "{}", r.stderr);
}

/// `--duration 1e-4` on a path with corners wrote 1–3 keys: the corners closer than 1e-3 of a
/// frame were merged away, the mover cut across the path, exit 0, and `check` passed it. Now
/// every corner keeps its key, and the motion between keys stays on the path.
#[test]
fn a_tiny_duration_keeps_every_corner() {
    let input = samples().join("uneven_linear.gltf");
    let source = arcbake::load(&input).unwrap();
    let channel = source
        .channels()
        .unwrap()
        .into_iter()
        .find(|c| c.target == arcbake::Target::Translation)
        .unwrap();
    let track = source.track(&channel).unwrap();
    let corners: Vec<[f32; 3]> = track
        .corner_keys(&track.path())
        .iter()
        .map(|&k| track.values()[k].to_array())
        .collect();
    assert!(corners.len() >= 3, "the sample turns: {corners:?}");
    for (cubic, name) in [(false, "linear.glb"), (true, "cubic.glb")] {
        let out = out_dir("first_hour_tiny_duration").join(name);
        let mut args = vec![
            "bake",
            input.to_str().unwrap(),
            "-o",
            out.to_str().unwrap(),
            "--duration",
            "1e-4",
        ];
        if cubic {
            args.extend(["--interpolation", "cubic"]);
        }
        run_ok(&args);
        let expect = crate::util::Expect {
            cubic,
            duration: Some(1e-4),
            ..Default::default()
        };
        let checked = crate::util::check_bake(&input, &out, &expect);
        assert_eq!(checked.baked, 1);
        let baked = arcbake::load(&out).unwrap();
        let c = baked.channels().unwrap().into_iter().next().unwrap();
        let values: Vec<[f32; 3]> = baked
            .track(&c)
            .unwrap()
            .values()
            .iter()
            .map(|v| v.to_array())
            .collect();
        for corner in &corners {
            assert!(
                values.contains(corner),
                "{name}: corner {corner:?} cut: {values:?}"
            );
        }
        let r = run_ok(["check", out.to_str().unwrap()]);
        assert!(r.stdout.contains("0 above it"), "{}", r.stdout);
    }
}

/// A path whose keys are far from time 0 (1e6 s, where `f32` time steps are 1/16 s), with a
/// corner after the first key.
fn late_corner(path: &Path) {
    let mut b = Builder::new("arcbake tests");
    let n = b.node(json!({ "name": "Late" }));
    let t = b.times(&[1.0e6, 1.0e6 + 1.0, 1.0e6 + 3.0]);
    let p = b.vec3s(&[[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 4.0, 0.0]]);
    b.push(
        "animations",
        json!({ "name": "Move",
        "channels": [{ "sampler": 0, "target": { "node": n, "path": "translation" } }],
        "samplers": [Builder::sampler(t, p, "LINEAR")] }),
    );
    b.scene(&[n]);
    b.write_glb(path);
}

#[test]
fn options_that_make_a_motion_impossible_are_errors_naming_the_channel_and_option() {
    let dir = scratch("first_hour_impossible");
    let late = dir.join("late.glb");
    late_corner(&late);
    let patrol = sample("uneven_linear.gltf");
    let out = dir.join("out.glb");
    let place = "animation 0 (\"Move\") channel 0";
    for (input, options, says) in [
        // The corner would fall on the start's f32 time: cut.
        (
            late.to_str().unwrap(),
            vec!["--duration", "0.05"],
            vec![place, "--duration 0.05 s", "corners", "one would be cut"],
        ),
        (
            &patrol,
            vec!["--duration", "1e39"],
            vec![
                "animation 0 (\"Patrol\") channel 0",
                "--duration 1e39 s",
                "32-bit float time",
            ],
        ),
        (
            &patrol,
            vec!["--duration", "1e6", "--fps", "100"],
            vec![
                "channel 0",
                "--duration 1000000 s",
                "--fps",
                "10,000,000 keys",
            ],
        ),
        (
            &patrol,
            vec!["--velocity", "1e-9"],
            vec!["channel 0", "--velocity", "10,000,000 keys"],
        ),
        (
            &patrol,
            vec!["--fps", "1e7"],
            vec!["channel 0", "--fps 10000000", "10,000,000 keys"],
        ),
    ] {
        let mut args = vec!["bake", input, "-o", out.to_str().unwrap()];
        args.extend(options.iter().copied());
        let r = run(&args);
        assert_eq!(r.code, 1, "{options:?}: {}", r.stderr);
        let line = r
            .stderr
            .lines()
            .find(|l| l.starts_with("error:"))
            .unwrap_or("");
        for s in &says {
            assert!(line.contains(s), "{options:?}: no {s:?} in {line}");
        }
        assert!(!out.exists(), "{options:?} wrote output");
    }
    // The file's own data is not refused: its times far from 0 bake as they are.
    let ok = out_dir("first_hour_impossible").join("late.glb");
    run_ok(["bake", late.to_str().unwrap(), "-o", ok.to_str().unwrap()]);
}
