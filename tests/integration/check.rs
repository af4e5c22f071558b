//! `check`, the CI gate: exit codes, the channels it names, the curve it compares with.

use serde_json::Value;

use crate::sample_scenes;
use crate::util::{out_dir, run, run_ok, samples, scratch};

#[test]
fn unbaked_motion_fails_and_baked_motion_passes() {
    let dir = out_dir("check_gate");
    let source = samples().join("uneven_linear.gltf");
    let r = run(["check", source.to_str().unwrap()]);
    assert_eq!(r.code, 1);
    let fail = r
        .stdout
        .lines()
        .find(|l| l.starts_with("FAIL"))
        .expect("a FAIL line");
    assert!(
        fail.contains("uneven_linear.gltf: Patrol / Mover: speed cv 1.1667"),
        "{fail}"
    );
    assert!(fail.contains("> 0.01"), "{fail}");
    assert!(
        r.stdout
            .lines()
            .last()
            .unwrap()
            .starts_with("checked 1 file, 1 channel against --max-cv 0.01: 1 above it in 1 file"),
        "{}",
        r.stdout
    );
    // A looser gate lets it through.
    run_ok(["check", source.to_str().unwrap(), "--max-cv", "2"]);

    let baked = dir.join("patrol.glb");
    run_ok([
        "bake",
        source.to_str().unwrap(),
        "-o",
        baked.to_str().unwrap(),
        "-q",
    ]);
    let r = run_ok(["check", baked.to_str().unwrap()]);
    assert!(r.stdout.starts_with("ok   "), "{}", r.stdout);
    let q = run_ok(["check", baked.to_str().unwrap(), "-q"]);
    assert_eq!(
        q.stdout.lines().count(),
        1,
        "quiet: the summary only: {}",
        q.stdout
    );

    // A file whose original is kept next to its baked copy: the copy is checked.
    let kept = dir.join("kept.glb");
    run_ok([
        "bake",
        source.to_str().unwrap(),
        "-o",
        kept.to_str().unwrap(),
        "--keep-original",
        "-q",
    ]);
    let r = run_ok(["check", kept.to_str().unwrap(), "--json"]);
    let v: Value = serde_json::from_str(&r.stdout).unwrap();
    let channels = v["files"][0]["channels"].as_array().unwrap();
    let verdicts: Vec<(&str, &str)> = channels
        .iter()
        .map(|c| {
            (
                c["animation_name"].as_str().unwrap(),
                c["verdict"].as_str().unwrap(),
            )
        })
        .collect();
    assert_eq!(verdicts, [("Patrol", "ignored"), ("Patrol.baked", "pass")]);
    assert_eq!(
        channels[0]["reason"],
        "original kept next to its baked copy"
    );
    assert_eq!(v["totals"]["checked"], 1);
    assert_eq!(v["max_cv"], 0.01);
}

#[test]
fn eased_bakes_pass_against_their_curve() {
    let dir = scratch("check_eased");
    let source = samples().join("cubic_orbit.glb");
    for interpolation in ["linear", "cubic"] {
        let baked = dir.join(format!("orbit_{interpolation}.glb"));
        run_ok([
            "bake",
            source.to_str().unwrap(),
            "-o",
            baked.to_str().unwrap(),
            "--speed",
            "ease-in-out",
            "--interpolation",
            interpolation,
            "--duration",
            "1",
            "-q",
        ]);
        let b = baked.to_str().unwrap();
        // With no flags, each channel is compared with the curve its record names.
        let r = run_ok(["check", b, "--json"]);
        let v: Value = serde_json::from_str(&r.stdout).unwrap();
        assert_eq!(v["files"][0]["channels"][0]["speed"], "ease-in-out");
        // An explicit flag wins over the record.
        let r = run(["check", b, "--speed", "constant"]);
        assert_eq!(
            r.code, 1,
            "an eased motion is not constant speed: {}",
            r.stdout
        );
        assert!(
            r.stderr
                .contains("hint: those were compared with constant speed"),
            "{}",
            r.stderr
        );
        let r = run_ok(["check", b, "--speed", "ease-in-out", "--json"]);
        let v: Value = serde_json::from_str(&r.stdout).unwrap();
        let cv = v["files"][0]["channels"][0]["cv"].as_f64().unwrap();
        assert!(cv < 1e-3, "{interpolation}: {cv}");
        assert_eq!(v["files"][0]["channels"][0]["speed"], "ease-in-out");
        assert_eq!(
            run(["check", b, "--speed", "ease-in"]).code,
            1,
            "the wrong curve fails"
        );
    }
}

#[test]
fn unreadable_files_and_bad_flags_fail_the_gate() {
    let dir = scratch("check_errors");
    let broken = dir.join("broken.glb");
    std::fs::write(&broken, b"glTF").unwrap();
    let good = dir.join("still.gltf");
    sample_scenes::extras_extensions().write_embedded(&good);
    let r = run(["check", broken.to_str().unwrap(), good.to_str().unwrap()]);
    assert_eq!(r.code, 1);
    assert!(
        r.stderr.contains("error: ") && r.stderr.contains("broken.glb: "),
        "{}",
        r.stderr
    );
    assert!(
        r.stdout.contains("1 file could not be read"),
        "{}",
        r.stdout
    );
    assert_eq!(
        run(["check", dir.join("none.glb").to_str().unwrap()]).code,
        1
    );
    assert_eq!(
        run(["check", good.to_str().unwrap(), "--max-cv", "-1"]).code,
        2
    );
    assert_eq!(run(["check"]).code, 2);
}
