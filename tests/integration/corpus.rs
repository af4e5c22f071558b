//! Every file of the shared corpus (real exports from Khronos samples and Bevy) bakes, re-reads
//! and follows the requested profile, with everything else unchanged.

use arcbake::SpeedCurve;

use crate::util::{Expect, check_bake, corpus, gltf_files, out_dir, run_ok};

fn bake_all(tag: &str, ext: &str, flags: &[&str], expect: &Expect) -> usize {
    let Some(dir) = corpus() else { return 0 };
    let out = out_dir(&format!("corpus_{tag}"));
    let mut baked = 0;
    for input in gltf_files(&dir) {
        let stem = input.file_stem().unwrap().to_string_lossy().into_owned();
        let output = out.join(format!("{stem}.{ext}"));
        let mut args = vec![
            "bake".to_string(),
            input.display().to_string(),
            "-o".into(),
            output.display().to_string(),
            "-q".into(),
        ];
        args.extend(flags.iter().map(|s| s.to_string()));
        run_ok(&args);
        let c = check_bake(&input, &output, expect);
        eprintln!(
            "{tag}: {stem}: {} channels baked, worst profile error {:.2e}, worst path deviation {:.2e}",
            c.baked, c.worst_profile, c.worst_path
        );
        baked += c.baked;
    }
    baked
}

#[test]
fn corpus_constant_speed_linear_glb() {
    let n = bake_all("constant_linear", "glb", &[], &Expect::default());
    // 5 translation channels of the corpus move as paths of their own; the others are STEP,
    // still, only f32 rounding noise (motion-capture bones), or skin joints (CesiumMan, Fox,
    // FoxRootMotion, the rigged figures), which are skipped: a joint's translation is part of
    // its skeleton's pose.
    assert!(
        n == 0 || n >= 5,
        "expected the corpus's moving translation channels to bake, got {n}"
    );
}

#[test]
fn corpus_ease_in_out_cubic_gltf() {
    let expect = Expect {
        speed: SpeedCurve::EaseInOut,
        cubic: true,
        ..Expect::default()
    };
    bake_all(
        "ease_cubic",
        "gltf",
        &["--speed", "ease-in-out", "--interpolation", "cubic"],
        &expect,
    );
}

#[test]
fn corpus_keep_original_embedded() {
    let expect = Expect {
        speed: SpeedCurve::Smoothstep,
        keep_original: true,
        ..Expect::default()
    };
    bake_all(
        "keep_original",
        "gltf",
        &["--speed", "smoothstep", "--keep-original", "--embed"],
        &expect,
    );
}

/// A `.gltf` baked into another folder used to point back at the corpus's images by rewritten
/// relative URIs; by default its images are now copied next to it (same relative path), and
/// `--resources reference` still writes the rewritten URIs.
#[test]
fn external_images_still_resolve_from_another_folder() {
    let Some(dir) = corpus() else { return };
    let input = dir.join("AnimatedCube/AnimatedCube.gltf");
    let out = out_dir("corpus_moved").join("deeper/still");
    std::fs::create_dir_all(&out).unwrap();
    for (name, flags) in [
        ("cube", &[][..]),
        ("referenced", &["--resources", "reference"][..]),
    ] {
        let output = out.join(format!("{name}.gltf"));
        let mut args = vec![
            "bake",
            input.to_str().unwrap(),
            "-o",
            output.to_str().unwrap(),
            "-q",
        ];
        args.extend(flags);
        run_ok(&args);
        let v: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&output).unwrap()).unwrap();
        for img in v["images"].as_array().unwrap() {
            let uri = img["uri"].as_str().unwrap();
            if name == "cube" {
                assert!(uri.starts_with("AnimatedCube_"), "the same URI: {uri}");
                assert_eq!(
                    std::fs::read(out.join(uri)).unwrap(),
                    std::fs::read(input.parent().unwrap().join(uri)).unwrap(),
                    "{uri} is copied as it is"
                );
            } else {
                assert!(uri.starts_with("../"), "rewritten relative URI: {uri}");
            }
            assert!(
                out.join(uri).exists(),
                "{uri} does not resolve from {}",
                out.display()
            );
        }
        assert_eq!(v["buffers"][0]["uri"], format!("{name}.bin"));
        check_bake(&input, &output, &Expect::default());
    }
}

/// The CI job of the README: the corpus as one folder among broken files, baked with
/// `--out-dir` and `--report`, then gated with `check`.
#[test]
fn the_corpus_bakes_as_one_batch_and_passes_the_gate() {
    let Some(dir) = corpus() else { return };
    let broken = crate::util::scratch("corpus_batch_broken");
    std::fs::write(broken.join("broken.glb"), b"glTF\x02\x00\x00\x00").unwrap();
    // The validator's invalid cases stay out: their outputs are as invalid as their inputs.
    let mut inputs: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .flatten()
        .map(|e| e.path())
        .filter(|p| {
            p.file_name().is_some_and(|n| n != "invalid")
                && (p.is_dir() || p.extension().is_some_and(|e| e == "glb" || e == "gltf"))
        })
        .map(|p| p.display().to_string())
        .collect();
    inputs.sort();
    let models = gltf_files(&dir).len();
    let sources = inputs.clone();
    inputs.push(broken.join("broken.glb").display().to_string());
    let out = out_dir("corpus_batch");
    let report = broken.join("report.json");
    let mut args = vec!["bake".to_string()];
    args.extend(inputs);
    args.extend(
        [
            "--out-dir",
            out.to_str().unwrap(),
            "--report",
            report.to_str().unwrap(),
            "-j",
            "2",
        ]
        .map(String::from),
    );
    let r = crate::util::run(&args);
    assert_eq!(r.code, 1, "one broken file fails the run:\n{}", r.stderr);
    assert!(r.stderr.contains("broken.glb: "), "{}", r.stderr);
    // Files with nothing to bake (only STEP, still or noise channels) are counted apart.
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&report).unwrap()).unwrap();
    let unchanged = v["totals"]["unchanged"].as_u64().unwrap() as usize;
    let apart = if unchanged > 0 {
        format!(", {unchanged} with nothing to bake")
    } else {
        String::new()
    };
    let summary = format!(
        "{} files: {} baked{apart}, 0 skipped (unchanged), 1 failed;",
        models + 1,
        models - unchanged
    );
    assert!(
        r.stderr.lines().last().unwrap().starts_with(&summary),
        "{}",
        r.stderr
    );
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&report).unwrap()).unwrap();
    // Skin joints' translations are no longer baked: 5 channels remain.
    assert!(v["totals"]["channels_baked"].as_u64().unwrap() >= 5);
    // The baked tree holds its own images: it is checked on its own.
    let gate = run_ok(["check", out.to_str().unwrap()]);
    assert!(
        gate.stdout.contains(&format!("checked {models} files")),
        "{}",
        gate.stdout
    );
    let mut args = vec!["check".to_string()];
    args.extend(sources);
    let unbaked = crate::util::run(&args);
    assert_eq!(
        unbaked.code, 1,
        "the unbaked corpus does not pass:\n{}",
        unbaked.stdout
    );
    assert!(
        unbaked.stdout.contains("FAIL ") && !unbaked.stderr.contains("error: "),
        "{}{}",
        unbaked.stdout,
        unbaked.stderr
    );
}
