//! `bake` over folders as a CI job runs it: mirrored output trees, in-place replacement, broken
//! files among good ones, `arcbake.toml`, the cache, shards, jobs, the aggregated report.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde_json::Value;

use crate::fleet;
use crate::sample_scenes;
use crate::util::{out_dir, run, run_ok, scratch};

/// Every file below `dir` (relative, with `/`) and its bytes.
fn tree(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    fn walk(root: &Path, dir: &Path, out: &mut BTreeMap<String, Vec<u8>>) {
        for e in std::fs::read_dir(dir).unwrap().flatten() {
            let p = e.path();
            if p.is_dir() {
                walk(root, &p, out);
            } else {
                let rel = p
                    .strip_prefix(root)
                    .unwrap()
                    .to_string_lossy()
                    .replace('\\', "/");
                out.insert(rel, std::fs::read(&p).unwrap());
            }
        }
    }
    let mut out = BTreeMap::new();
    if dir.is_dir() {
        walk(dir, dir, &mut out);
    }
    out
}

/// A folder of assets as a project has them: good files in subfolders in all three forms, two
/// broken files, a file that is not glTF, and a hidden folder.
fn assets(dir: &Path) -> PathBuf {
    let root = dir.join("assets");
    for sub in ["vehicles/cars", "props", ".git"] {
        std::fs::create_dir_all(root.join(sub)).unwrap();
    }
    sample_scenes::uneven_linear().write_gltf(&root.join("vehicles/cars"), "patrol");
    sample_scenes::cubic_orbit().write_glb(&root.join("props/orbit.glb"));
    sample_scenes::rail().write_embedded(&root.join("rail.gltf"));
    std::fs::write(
        root.join("props/broken.gltf"),
        "{ \"asset\": { \"version\": \"2.0\" }, ",
    )
    .unwrap();
    std::fs::write(
        root.join("vehicles/truncated.glb"),
        b"glTF\x02\x00\x00\x00\xff\x00\x00\x00",
    )
    .unwrap();
    std::fs::write(root.join("props/README.txt"), "not a model").unwrap();
    sample_scenes::uneven_linear().write_embedded(&root.join(".git/ignored.gltf"));
    root
}

fn report(path: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

fn by_input(report: &Value) -> BTreeMap<String, Value> {
    report["files"]
        .as_array()
        .unwrap()
        .iter()
        .map(|f| {
            let input = f["input"].as_str().unwrap().replace('\\', "/");
            let name = input.rsplit("assets/").next().unwrap().to_string();
            (name, f.clone())
        })
        .collect()
}

#[test]
fn a_folder_with_broken_files_bakes_the_rest_and_exits_1() {
    let dir = scratch("batch_folder");
    let input = assets(&dir);
    let before = tree(&input);
    let out = out_dir("batch_folder");
    let report_file = dir.join("report.json");
    let r = run([
        "bake",
        input.to_str().unwrap(),
        "--out-dir",
        out.to_str().unwrap(),
        "--report",
        report_file.to_str().unwrap(),
        "-j",
        "2",
    ]);
    assert_eq!(r.code, 1, "a failed file makes the run fail:\n{}", r.stderr);
    // Each failure is named with its reason; the summary line ends the run.
    assert!(
        r.stderr.contains("broken.gltf: invalid JSON"),
        "{}",
        r.stderr
    );
    assert!(r.stderr.contains("truncated.glb: "), "{}", r.stderr);
    assert_eq!(r.stderr.matches("error: ").count(), 2, "{}", r.stderr);
    let last = r.stderr.lines().last().unwrap();
    assert!(
        last.starts_with("5 files: 3 baked, 0 skipped (unchanged), 2 failed; 2 channels baked, 2 movers followed;")
            && last.ends_with(" s"),
        "{last}"
    );
    // The good files are written where the tree says, the broken ones nowhere, and the inputs
    // are as they were.
    let written: Vec<String> = tree(&out).into_keys().collect();
    assert_eq!(
        written,
        [
            "props/orbit.glb",
            "rail.gltf",
            "vehicles/cars/patrol.bin",
            "vehicles/cars/patrol.gltf"
        ]
    );
    assert_eq!(tree(&input), before, "inputs untouched");
    let patrol = arcbake::load(out.join("vehicles/cars/patrol.gltf")).unwrap();
    let ch = patrol.channels().unwrap();
    assert!(
        crate::util::moving_cv(&patrol.track(&ch[0]).unwrap()) < 1e-3,
        "baked to constant speed"
    );

    // The report has every file, in order, with its status, error or channels.
    let v = report(&report_file);
    assert_eq!(v["tool"], "arcbake");
    let t = &v["totals"];
    assert_eq!(
        (
            &t["files"],
            &t["baked"],
            &t["skipped"],
            &t["failed"],
            &t["channels_baked"],
            &t["movers_followed"]
        ),
        (
            &5.into(),
            &3.into(),
            &0.into(),
            &2.into(),
            &2.into(),
            &2.into()
        )
    );
    let files = by_input(&v);
    assert_eq!(files.len(), 5);
    assert_eq!(files["props/broken.gltf"]["status"], "failed");
    assert!(
        files["props/broken.gltf"]["error"]
            .as_str()
            .unwrap()
            .contains("invalid JSON")
    );
    assert!(files["props/broken.gltf"]["channels"].is_null());
    let patrol = &files["vehicles/cars/patrol.gltf"];
    assert_eq!(patrol["status"], "baked");
    assert_eq!(patrol["options"]["speed"], "constant");
    assert_eq!(patrol["totals"]["baked"], 1);
    assert_eq!(patrol["channels"][0]["node_name"], "Mover");
    assert!(patrol["output"].as_str().unwrap().ends_with("patrol.gltf"));
    assert_eq!(files["rail.gltf"]["follow"].as_array().unwrap().len(), 2);

    // The gate: the baked tree passes, the source tree does not.
    let ok = run(["check", out.to_str().unwrap()]);
    assert_eq!(ok.code, 0, "{}{}", ok.stdout, ok.stderr);
    let bad = run(["check", input.to_str().unwrap()]);
    assert_eq!(bad.code, 1);
    assert!(
        bad.stdout.contains("FAIL") && bad.stdout.contains("patrol.gltf: Patrol / Mover"),
        "{}",
        bad.stdout
    );
    assert!(
        bad.stderr.contains("broken.gltf: invalid JSON"),
        "{}",
        bad.stderr
    );
}

#[test]
fn the_destination_is_one_of_o_out_dir_or_in_place() {
    let dir = scratch("batch_destination");
    let input = assets(&dir);
    let x = dir.join("x.glb");
    let x = x.to_str().unwrap();
    let folder = input.to_str().unwrap();
    // -o takes one file only: a usage error.
    let r = run(["bake", folder, "-o", x]);
    assert_eq!(r.code, 2);
    assert!(
        r.stderr
            .contains("-o writes one file, but the inputs hold 5: use --out-dir or --in-place"),
        "{}",
        r.stderr
    );
    for args in [
        vec!["bake", folder],
        vec!["bake", folder, "-o", x, "--in-place"],
        vec!["bake", folder, "--out-dir", x, "--in-place"],
        vec!["bake", "-o", x],
        vec!["bake", folder, "--in-place", "-j", "0"],
        vec!["bake", folder, "--in-place", "--shard", "3/2"],
    ] {
        let r = run(&args);
        assert_eq!(r.code, 2, "{args:?} is a usage error: {}", r.stderr);
    }
    assert!(!Path::new(x).exists());
    let r = run(["bake", dir.join("nothing").to_str().unwrap(), "--in-place"]);
    assert_eq!(r.code, 1);
    assert!(
        r.stderr
            .contains("nothing: cannot read: no such file or folder"),
        "{}",
        r.stderr
    );
    let empty = dir.join("empty");
    std::fs::create_dir_all(&empty).unwrap();
    let r = run(["bake", empty.to_str().unwrap(), "--in-place"]);
    assert_eq!(r.code, 1);
    assert!(r.stderr.contains("no .gltf or .glb files"), "{}", r.stderr);
}

#[test]
fn in_place_replaces_each_input_and_leaves_broken_ones() {
    let dir = out_dir("batch_in_place");
    let input = assets(&dir);
    // The validator checks the baked files in place; the broken ones are not its concern.
    std::fs::remove_file(input.join("props/broken.gltf")).unwrap();
    std::fs::remove_file(input.join("vehicles/truncated.glb")).unwrap();
    std::fs::remove_dir_all(input.join(".git")).unwrap();
    let broken = scratch("batch_in_place_broken");
    std::fs::create_dir_all(&broken).unwrap();
    std::fs::write(broken.join("bad.gltf"), "{}").unwrap();
    let before = tree(&input);
    let r = run([
        "bake",
        input.to_str().unwrap(),
        broken.join("bad.gltf").to_str().unwrap(),
        "--in-place",
        "-q",
    ]);
    assert_eq!(r.code, 1);
    assert!(r.stderr.contains("bad.gltf: "), "{}", r.stderr);
    assert_eq!(
        r.stderr.lines().count(),
        1,
        "quiet: the error only: {}",
        r.stderr
    );
    assert_eq!(
        std::fs::read_to_string(broken.join("bad.gltf")).unwrap(),
        "{}"
    );
    let after = tree(&input);
    assert_eq!(
        before.keys().collect::<Vec<_>>(),
        after.keys().collect::<Vec<_>>(),
        "the same files, no temporary files left"
    );
    for (name, bytes) in &after {
        if name.ends_with(".txt") {
            assert_eq!(bytes, &before[name], "{name} is not a model: left alone");
        } else {
            assert_ne!(bytes, &before[name], "{name} was rewritten");
        }
    }
    let rail = std::fs::read_to_string(input.join("rail.gltf")).unwrap();
    assert!(
        rail.contains("\"uri\": \"data:application/octet-stream;base64,"),
        "an embedded .gltf stays embedded"
    );
    let ok = run(["check", input.to_str().unwrap()]);
    assert_eq!(ok.code, 0, "{}", ok.stdout);
}

#[test]
fn arcbake_toml_sets_defaults_and_rules_and_flags_win() {
    let dir = scratch("batch_config");
    let input = assets(&dir);
    std::fs::remove_file(input.join("props/broken.gltf")).unwrap();
    std::fs::remove_file(input.join("vehicles/truncated.glb")).unwrap();
    std::fs::write(
        input.join("arcbake.toml"),
        "# defaults for every file\nspeed = \"ease-in-out\"\ninterpolation = \"cubic\"\n\n\
         [[rule]]\nglob = \"vehicles/**\"\nspeed = \"constant\"\nfps = 60\n\n\
         [[rule]]\nglob = \"**/*.glb\"\nduration = 4\n",
    )
    .unwrap();
    let out = out_dir("batch_config");
    let report_file = dir.join("report.json");
    let bake = |extra: &[&str]| {
        let mut args = vec![
            "bake",
            input.to_str().unwrap(),
            "--out-dir",
            out.to_str().unwrap(),
            "--report",
            report_file.to_str().unwrap(),
        ];
        args.extend(extra);
        run_ok(&args);
        by_input(&report(&report_file))
    };
    let files = bake(&[]);
    let patrol = &files["vehicles/cars/patrol.gltf"];
    assert_eq!(patrol["options"]["speed"], "constant");
    assert_eq!(patrol["options"]["fps"], 60.0);
    assert_eq!(patrol["options"]["interpolation"], "cubic");
    assert_eq!(patrol["channels"][0]["interpolation_out"], "CUBICSPLINE");
    let orbit = &files["props/orbit.glb"];
    assert_eq!(orbit["options"]["speed"], "ease-in-out");
    assert_eq!(orbit["options"]["fps"], 30.0);
    assert_eq!(orbit["options"]["duration"], 4.0);
    assert_eq!(orbit["channels"][0]["t1_out"], 4.0);
    // The baked files pass the gate with no flags: each sampler records its curve.
    let recorded = run(["check", out.to_str().unwrap()]);
    assert_eq!(recorded.code, 0, "{}", recorded.stdout);
    // The eased files pass against their own config, not against constant speed.
    let eased = run(["check", out.to_str().unwrap(), "--speed", "constant"]);
    assert_eq!(eased.code, 1, "{}", eased.stdout);
    assert!(
        eased.stdout.contains("FAIL") && eased.stdout.contains("orbit.glb"),
        "{}",
        eased.stdout
    );
    assert!(eased.stderr.contains("hint: "), "{}", eased.stderr);
    let config = input.join("arcbake.toml");
    let gated = run([
        "check",
        out.to_str().unwrap(),
        "--config",
        config.to_str().unwrap(),
    ]);
    assert_eq!(gated.code, 0, "{}", gated.stdout);

    // Command-line flags win over the file, field by field.
    let files = bake(&["--fps", "24", "--speed", "smoothstep"]);
    for name in ["vehicles/cars/patrol.gltf", "props/orbit.glb", "rail.gltf"] {
        assert_eq!(files[name]["options"]["fps"], 24.0, "{name}");
        assert_eq!(files[name]["options"]["speed"], "smoothstep", "{name}");
        assert_eq!(files[name]["options"]["interpolation"], "cubic", "{name}");
    }
    // --velocity on the command line replaces the rule's duration.
    let files = bake(&["--velocity", "2"]);
    assert!(files["props/orbit.glb"]["options"]["duration"].is_null());
    assert_eq!(files["props/orbit.glb"]["options"]["velocity"], 2.0);

    // --config names a file somewhere else; its globs match paths below the input.
    let elsewhere = dir.join("ci.toml");
    std::fs::write(&elsewhere, "[[rule]]\nglob = \"props/*.glb\"\nfps = 12\n").unwrap();
    let files = bake(&["--config", elsewhere.to_str().unwrap()]);
    assert_eq!(files["props/orbit.glb"]["options"]["fps"], 12.0);
    assert_eq!(
        files["props/orbit.glb"]["options"]["speed"], "constant",
        "the folder's file is not read"
    );
    assert_eq!(files["rail.gltf"]["options"]["fps"], 30.0);

    // Unknown keys and bad values are errors that name the file and the line; nothing written.
    let fresh = out.join("not-written");
    for (text, expected) in [
        (
            "speed = \"constant\"\n\n[[rule]]\nglob = \"a/**\"\ndurration = 3\n",
            "line 5",
        ),
        ("fps = \"fast\"\n", "line 1"),
        ("[[rule]]\nglob = \"a/[\"\n", "glob"),
    ] {
        std::fs::write(&config, text).unwrap();
        let r = run([
            "bake",
            input.to_str().unwrap(),
            "--out-dir",
            fresh.to_str().unwrap(),
        ]);
        assert_eq!(r.code, 2, "{text}: a usage error");
        assert!(
            r.stderr.contains("arcbake.toml") && r.stderr.contains(expected),
            "{text}: {}",
            r.stderr
        );
        assert!(!fresh.exists());
    }
    std::fs::write(&config, "speed = \"zoom\"\n").unwrap();
    let r = run([
        "bake",
        input.to_str().unwrap(),
        "--out-dir",
        fresh.to_str().unwrap(),
    ]);
    assert_eq!(r.code, 2);
    assert!(
        r.stderr.contains("unknown speed curve 'zoom'"),
        "{}",
        r.stderr
    );
    assert!(
        tree(&fresh).is_empty(),
        "no file written with a bad setting"
    );
}

#[test]
fn the_cache_skips_unchanged_files_and_rebakes_what_changed() {
    let dir = scratch("batch_cache");
    let input = dir.join("assets");
    let files = fleet::write_fleet(&input, 6, 7);
    let out = out_dir("batch_cache");
    let cache = dir.join("cache");
    let report_file = dir.join("report.json");
    let bake = |extra: &[&str]| {
        let mut args = vec![
            "bake",
            input.to_str().unwrap(),
            "--out-dir",
            out.to_str().unwrap(),
            "--cache",
            cache.to_str().unwrap(),
            "--report",
            report_file.to_str().unwrap(),
        ];
        args.extend(extra);
        let r = run_ok(&args);
        let v = report(&report_file);
        let statuses: Vec<String> = v["files"]
            .as_array()
            .unwrap()
            .iter()
            .map(|f| f["status"].as_str().unwrap().to_string())
            .collect();
        (r.stderr, statuses)
    };
    let (_, first) = bake(&[]);
    assert_eq!(first, vec!["baked"; 6]);
    let outputs = tree(&out);
    let (stderr, second) = bake(&[]);
    assert_eq!(second, vec!["skipped"; 6]);
    assert!(
        stderr.contains("6 files: 0 baked, 6 skipped (unchanged), 0 failed"),
        "{stderr}"
    );
    assert_eq!(tree(&out), outputs, "skipped outputs are left as they were");

    // A changed file is baked again, the others are not.
    let changed = &files[2];
    let mut text = std::fs::read_to_string(changed).unwrap();
    assert!(text.contains("\"Take 2\""));
    text = text.replace("\"Take 2\"", "\"Take two\"");
    std::fs::write(changed, text).unwrap();
    let (_, third) = bake(&[]);
    assert_eq!(third.iter().filter(|s| *s == "baked").count(), 1);
    let v = report(&report_file);
    let baked: Vec<&str> = v["files"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|f| f["status"] == "baked")
        .map(|f| f["input"].as_str().unwrap())
        .collect();
    assert_eq!(baked, [changed.to_str().unwrap()]);

    // So is a file whose sidecar changed, one whose output was deleted, and everything when
    // an option changes.
    let sidecar = files[1].with_extension("bin");
    let mut bin = std::fs::read(&sidecar).unwrap();
    let n = bin.len();
    // Negated: other bytes, still a unit quaternion or a valid scale.
    let last = f32::from_le_bytes(bin[n - 4..].try_into().unwrap());
    bin[n - 4..].copy_from_slice(&(-last).to_le_bytes());
    std::fs::write(&sidecar, bin).unwrap();
    let rel = files[0].strip_prefix(&input).unwrap();
    std::fs::remove_file(out.join(rel)).unwrap();
    let (_, fourth) = bake(&[]);
    assert_eq!(
        fourth.iter().filter(|s| *s == "baked").count(),
        2,
        "{fourth:?}"
    );
    assert!(out.join(rel).exists());
    let (_, fifth) = bake(&["--fps", "24"]);
    assert_eq!(fifth, vec!["baked"; 6]);
    let (_, sixth) = bake(&["--fps", "24"]);
    assert_eq!(sixth, vec!["skipped"; 6]);
}

#[test]
fn the_cache_works_in_place() {
    let dir = out_dir("batch_cache_in_place");
    let input = dir.join("assets");
    fleet::write_fleet(&input, 3, 11);
    let cache = scratch("batch_cache_in_place");
    let args = [
        "bake",
        input.to_str().unwrap(),
        "--in-place",
        "--cache",
        cache.to_str().unwrap(),
    ];
    let first = run_ok(args);
    assert!(
        first.stderr.contains("3 baked, 0 skipped"),
        "{}",
        first.stderr
    );
    let baked = tree(&input);
    let second = run_ok(args);
    assert!(
        second.stderr.contains("0 baked, 3 skipped"),
        "{}",
        second.stderr
    );
    assert_eq!(tree(&input), baked);
}

#[test]
fn shards_split_the_inputs_without_overlap() {
    let dir = scratch("batch_shards");
    let input = dir.join("assets");
    fleet::write_fleet(&input, 24, 3);
    let mut seen: BTreeMap<String, usize> = BTreeMap::new();
    for i in 1..=3 {
        let out = dir.join(format!("out{i}"));
        let shard = format!("{i}/3");
        let r = run_ok([
            "bake",
            input.to_str().unwrap(),
            "--out-dir",
            out.to_str().unwrap(),
            "--shard",
            &shard,
        ]);
        let files = tree(&out);
        let models: Vec<&String> = files.keys().filter(|k| !k.ends_with(".bin")).collect();
        assert!(
            (3..=15).contains(&models.len()),
            "a fair share: {}",
            models.len()
        );
        assert!(
            r.stderr
                .contains(&format!("{} files: {} baked", models.len(), models.len())),
            "{}",
            r.stderr
        );
        for k in models {
            *seen.entry(k.clone()).or_default() += 1;
        }
        // The same share every time.
        let again = dir.join(format!("again{i}"));
        run_ok([
            "bake",
            input.to_str().unwrap(),
            "--out-dir",
            again.to_str().unwrap(),
            "--shard",
            &shard,
        ]);
        assert_eq!(
            tree(&again).into_keys().collect::<Vec<_>>(),
            files.into_keys().collect::<Vec<_>>()
        );
    }
    assert_eq!(seen.len(), 24, "every file in some shard");
    assert!(seen.values().all(|&n| n == 1), "no file in two shards");
}

#[test]
fn jobs_change_the_speed_not_the_outputs() {
    let dir = scratch("batch_jobs");
    let input = dir.join("assets");
    fleet::write_fleet(&input, 8, 5);
    let one = out_dir("batch_jobs_1");
    let two = dir.join("two");
    run_ok([
        "bake",
        input.to_str().unwrap(),
        "--out-dir",
        one.to_str().unwrap(),
        "-j",
        "1",
    ]);
    let r = run_ok([
        "bake",
        input.to_str().unwrap(),
        "--out-dir",
        two.to_str().unwrap(),
        "-j",
        "2",
    ]);
    assert_eq!(tree(&one), tree(&two), "byte-identical outputs");
    // Not a terminal: no progress bar, just the summary line.
    assert!(
        !r.stderr.contains('\r') && !r.stderr.contains("left"),
        "{:?}",
        r.stderr
    );
    assert_eq!(r.stderr.lines().count(), 1, "{}", r.stderr);
}

#[test]
fn a_terminal_gets_a_progress_bar_unless_quiet() {
    // `script` gives the command a pseudo-terminal.
    if std::process::Command::new("script")
        .arg("--version")
        .output()
        .is_err()
    {
        crate::util::missing(
            "ARCBAKE_REQUIRE_SCRIPT",
            "`script` (util-linux), which gives the bake a terminal,",
        );
        return;
    }
    let dir = scratch("batch_terminal");
    let input = dir.join("assets");
    fleet::write_fleet(&input, 6, 13);
    let bin = env!("CARGO_BIN_EXE_arcbake");
    let on_terminal = |extra: &str| {
        let out = dir.join("out");
        let _ = std::fs::remove_dir_all(&out);
        let command = format!(
            "{bin} bake {} --out-dir {} -j 1 {extra}",
            input.display(),
            out.display()
        );
        let r = std::process::Command::new("script")
            .args(["-qec", &command, "/dev/null"])
            .output()
            .unwrap();
        assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
        String::from_utf8_lossy(&r.stdout).into_owned()
    };
    let shown = on_terminal("");
    assert!(
        shown.contains("/6 files, ") && shown.contains(" left"),
        "{shown:?}"
    );
    assert!(
        shown.contains("6 files: 6 baked"),
        "the summary after the bar: {shown:?}"
    );
    let quiet = on_terminal("-q");
    assert!(quiet.trim().is_empty(), "{quiet:?}");
}
