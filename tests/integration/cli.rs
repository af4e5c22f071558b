//! The command line as scripts and CI jobs see it: exit codes, messages, reports.

use serde_json::Value;

use crate::util::{out_dir, run, run_ok, samples, scratch};

fn sample(name: &str) -> String {
    samples().join(name).display().to_string()
}

#[test]
fn help_and_version() {
    let r = run_ok(["--help"]);
    assert!(r.stdout.contains("bake") && r.stdout.contains("inspect"));
    let r = run_ok(["bake", "--help"]);
    for flag in [
        "--output",
        "--embed",
        "--speed",
        "--fps",
        "--interpolation",
        "--duration",
        "--velocity",
        "--animation",
        "--node",
        "--keep-original",
        "--accuracy",
        "--report",
        "--quiet",
        "--verbose",
    ] {
        assert!(r.stdout.contains(flag), "bake --help lacks {flag}");
    }
    assert!(r.stdout.contains("[default: 30]") && r.stdout.contains("[default: 0.000001]"));
    let r = run_ok(["--version"]);
    assert!(r.stdout.starts_with("arcbake "));
}

#[test]
fn usage_errors_exit_2() {
    let input = sample("uneven_linear.gltf");
    let out = out_dir("cli_usage").join("x.glb");
    let out = out.to_str().unwrap();
    for args in [
        vec!["bake", &input],
        vec!["bake", &input, "-o", out, "--speed", "zoom"],
        vec!["bake", &input, "-o", out, "--speed", "trapezoid:0.9,0.1"],
        vec!["bake", &input, "-o", out, "--fps", "0"],
        vec![
            "bake",
            &input,
            "-o",
            out,
            "--duration",
            "2",
            "--velocity",
            "1",
        ],
        vec!["bake", &input, "-o", out, "--interpolation", "quadratic"],
        vec!["bake", &input, "-o", out, "--accuracy", "2"],
        vec!["frobnicate"],
    ] {
        let r = run(&args);
        assert_eq!(r.code, 2, "{args:?} should be a usage error:\n{}", r.stderr);
        assert!(!std::path::Path::new(out).exists(), "{args:?} wrote output");
    }
    let r = run(["bake", &input, "-o", out, "--speed", "zoom"]);
    assert!(
        r.stderr.contains("unknown speed curve 'zoom'"),
        "{}",
        r.stderr
    );
}

#[test]
fn errors_name_the_file_and_write_nothing() {
    let dir = scratch("cli_errors");
    let out = dir.join("out.glb");
    let broken = dir.join("broken.gltf");
    std::fs::write(&broken, "{ \"asset\": { \"version\": \"2.0\" }, ").unwrap();
    let missing = dir.join("missing.gltf");
    let table = dir.join("bad_table.json");
    std::fs::write(&table, "[[0,0],[0.5,0.7],[0.6,0.4],[1,1]]").unwrap();
    let cases: Vec<(Vec<String>, &str)> = vec![
        (
            vec![broken.display().to_string()],
            "broken.gltf: invalid JSON",
        ),
        (
            vec![missing.display().to_string()],
            "missing.gltf: cannot read",
        ),
        (
            vec![
                sample("uneven_linear.gltf"),
                "--animation".into(),
                "Nope".into(),
            ],
            "no animation named \"Nope\" (the file has 1 animations: Patrol)",
        ),
        (
            vec![sample("uneven_linear.gltf"), "--node".into(), "17".into()],
            "no node named \"17\"",
        ),
    ];
    for (args, message) in cases {
        let mut full = vec!["bake".to_string()];
        full.extend(args.clone());
        full.extend(["-o".to_string(), out.display().to_string()]);
        let r = run(&full);
        assert_eq!(r.code, 1, "{args:?}: {}", r.stderr);
        assert!(r.stderr.starts_with("error: "), "{}", r.stderr);
        assert!(
            r.stderr.contains(message),
            "{args:?}: expected {message:?} in {}",
            r.stderr
        );
        assert!(!out.exists(), "{args:?} wrote an output");
    }
    // A speed table the command line names is the user's to fix: a usage error.
    let r = run([
        "bake".to_string(),
        sample("uneven_linear.gltf"),
        "--speed".into(),
        format!("table:{}", table.display()),
        "-o".into(),
        out.display().to_string(),
    ]);
    assert_eq!(r.code, 2, "{}", r.stderr);
    assert!(r.stderr.contains("bad_table.json"), "{}", r.stderr);
    assert!(!out.exists());
    // Output folders that cannot be created, or outputs that are folders.
    std::fs::write(dir.join("a_file"), "not a folder").unwrap();
    // A name that cannot be a glTF file is a usage error; the others are found writing.
    for (o, code, message) in [
        (dir.join("a_file/sub/x.glb"), 1, "cannot create folder"),
        (dir.clone(), 2, "must end in .gltf or .glb"),
        (dir.join("x.obj"), 2, "must end in .gltf or .glb"),
        (dir.join("folder.glb"), 1, "is a folder"),
    ] {
        if o.extension().is_some_and(|e| e == "glb") && message == "is a folder" {
            std::fs::create_dir_all(&o).unwrap();
        }
        let r = run([
            "bake",
            &sample("uneven_linear.gltf"),
            "-o",
            o.to_str().unwrap(),
        ]);
        assert_eq!(r.code, code, "{}", r.stderr);
        assert!(
            r.stderr.contains(message),
            "expected {message:?}: {}",
            r.stderr
        );
    }
    assert!(!dir.join("x.obj").exists());
    let leftovers: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .flatten()
        .filter(|e| e.file_name().to_string_lossy().starts_with(".arcbake-"))
        .collect();
    assert!(leftovers.is_empty(), "temporary files left: {leftovers:?}");
}

#[test]
fn report_describes_every_channel() {
    let dir = out_dir("cli_report");
    let out = dir.join("patrol.glb");
    let report = dir.join("report.json");
    let r = run_ok([
        "bake",
        &sample("uneven_linear.gltf"),
        "-o",
        out.to_str().unwrap(),
        "--report",
        report.to_str().unwrap(),
        "--speed",
        "ease-in-out",
        "--holds",
        "drop",
        "-v",
    ]);
    assert!(r.stderr.contains("baked    Patrol / Mover"), "{}", r.stderr);
    // The mover's facing moves with it: re-timed by its warp (`--retime subtree`, the default).
    assert!(
        r.stderr
            .contains("retimed  Patrol / Mover (rotation) with Mover"),
        "{}",
        r.stderr
    );
    // The patrol stops (a hold the bake, with `--holds drop`, passes in no time) and turns
    // meanwhile: the turn is made over one frame, and a warning says so.
    assert!(
        r.stderr.contains("warning: ")
            && r.stderr
                .contains("passes a hold in no time (holds are dropped)")
            && r.stderr
                .contains("the channel re-timed with it does what it did during each hold"),
        "{}",
        r.stderr
    );
    // A rotation is no motion path: never listed as skipped (the report still has it).
    assert!(
        !r.stderr.contains("skipped  Patrol / Mover (rotation)"),
        "{}",
        r.stderr
    );
    let whole: Value = serde_json::from_str(&std::fs::read_to_string(&report).unwrap()).unwrap();
    assert_eq!(whole["tool"], "arcbake");
    assert_eq!(whole["version"], env!("CARGO_PKG_VERSION"));
    assert_eq!(whole["totals"]["baked"], 1, "one file baked");
    let v: Value = crate::util::file_report(&report);
    assert_eq!(v["status"], "baked");
    assert_eq!(v["options"]["speed"], "ease-in-out");
    assert_eq!(v["totals"]["baked"], 1);
    assert_eq!(v["totals"]["skipped"], 0);
    assert_eq!(v["totals"]["retimed"], 1);
    let ch = &v["channels"][0];
    assert_eq!(ch["status"], "baked");
    assert_eq!(ch["node_name"], "Mover");
    assert_eq!(ch["interpolation_in"], "LINEAR");
    assert_eq!(ch["interpolation_out"], "LINEAR");
    assert_eq!(ch["keys_in"], 6);
    assert_eq!(ch["t0_out"], 0.0);
    assert_eq!(ch["t1_out"], 6.0);
    assert!(ch["keys_out"].as_u64().unwrap() >= 181);
    assert!((ch["path_length"].as_f64().unwrap() - 12.47697).abs() < 1e-4);
    assert!(ch["speed_cv_before"].as_f64().unwrap() > 1.0);
    assert!(ch["arclen_error"].as_f64().unwrap() < 1e-6);
    assert_eq!(ch["retimed"], serde_json::json!([1]));
    let rot = &v["channels"][1];
    assert_eq!(rot["status"], "retimed");
    assert_eq!(rot["retimed_by"]["node_name"], "Mover");
    assert_eq!(rot["deviation_unit"], "rad");
    assert!(rot["max_deviation"].as_f64().unwrap() < 1e-3, "{rot}");
    assert_eq!(rot["keys_in"], 6);
    assert_eq!(rot["t1_out"], 6.0);
    // Quiet prints nothing.
    let q = run_ok([
        "bake",
        &sample("uneven_linear.gltf"),
        "-o",
        out.to_str().unwrap(),
        "-q",
    ]);
    assert!(q.stderr.is_empty() && q.stdout.is_empty());
}

#[test]
fn constant_speed_report_shows_the_speed_evened_out() {
    let dir = out_dir("cli_constant");
    let out = dir.join("orbit.gltf");
    let report = dir.join("report.json");
    run_ok([
        "bake",
        &sample("cubic_orbit.glb"),
        "-o",
        out.to_str().unwrap(),
        "--report",
        report.to_str().unwrap(),
        "--interpolation",
        "cubic",
        "-q",
    ]);
    let v: Value = crate::util::file_report(&report);
    let ch = &v["channels"][0];
    assert!(ch["speed_cv_before"].as_f64().unwrap() > 0.5);
    assert!(
        ch["speed_cv_after"].as_f64().unwrap() < 1e-3,
        "{}",
        ch["speed_cv_after"]
    );
    assert_eq!(ch["interpolation_out"], "CUBICSPLINE");
    assert!(
        dir.join("orbit.bin").exists(),
        "the .gltf output has its sidecar"
    );
}

#[test]
fn inspect_lists_motion_paths() {
    let r = run_ok(["inspect", &sample("uneven_linear.gltf")]);
    let lines: Vec<&str> = r.stdout.lines().collect();
    assert!(
        lines[0].starts_with("animation") && lines[0].contains("length") && lines[0].contains("cv")
    );
    assert!(
        lines[1].contains("Patrol (0)")
            && lines[1].contains("Mover (1)")
            && lines[1].contains("LINEAR")
    );
    assert!(lines[1].contains("12.4770"), "{}", lines[1]);
    let r = run_ok(["inspect", &sample("cubic_orbit.glb"), "--json"]);
    let v: Value = serde_json::from_str(&r.stdout).unwrap();
    let p = &v["paths"][0];
    assert_eq!(p["interpolation"], "CUBICSPLINE");
    assert_eq!(p["keys"], 7);
    assert!(p["speed"]["cv"].as_f64().unwrap() > 0.5);
    let r = run(["inspect", "/no/such/file.glb"]);
    assert_eq!(r.code, 1);
    assert!(r.stderr.contains("/no/such/file.glb"));
}
