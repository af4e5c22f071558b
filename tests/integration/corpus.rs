//! Every file of the shared corpus (real exports from Khronos samples and Bevy) bakes, re-reads
//! and follows the requested profile, with everything else unchanged.

use std::collections::BTreeMap;

use arcbake::SpeedCurve;

use crate::util::{Expect, check_bake, corpus, file_report, gltf_files, out_dir, run_ok};

/// What a corpus file must give, whatever the speed curve and output interpolation: how many
/// translation channels are baked, why each of the others is left as it was (the report's
/// `reason`), and the `.baked` copies that `--keep-original` adds, by name.
struct Want {
    file: &'static str,
    baked: usize,
    skipped: &'static [(&'static str, usize)],
    copies: &'static [&'static str],
}

/// Every file of the corpus. 5 translation channels move as paths of their own and are baked;
/// the channels that move with them are re-timed (`retimed`, `--retime subtree`); the others
/// are rotations, scales and weights, STEP, or translations of skin joints (`skin-joint`: part
/// of a skeleton's pose, baked only when `--node` names the joint).
const CORPUS: [Want; 14] = [
    Want {
        file: "AnimatedCube/AnimatedCube.gltf",
        baked: 0,
        skipped: &[("not-translation", 1)],
        copies: &[],
    },
    Want {
        file: "AnimatedMorphCube.glb",
        baked: 0,
        skipped: &[("not-translation", 1)],
        copies: &[],
    },
    Want {
        file: "AnimatedTriangle.gltf",
        baked: 0,
        skipped: &[("not-translation", 1)],
        copies: &[],
    },
    Want {
        file: "BoxAnimated.glb",
        baked: 1,
        skipped: &[("retimed", 1)],
        copies: &["animation_0.baked"],
    },
    Want {
        file: "CesiumMan.glb",
        baked: 0,
        skipped: &[("not-translation", 38), ("skin-joint", 19)],
        copies: &[],
    },
    Want {
        file: "Fox.glb",
        baked: 0,
        skipped: &[("not-translation", 60), ("skin-joint", 3)],
        copies: &[],
    },
    Want {
        file: "InterpolationTest.glb",
        baked: 2,
        skipped: &[("not-translation", 6), ("step", 1)],
        copies: &["CubicSpline Translation.baked", "Linear Translation.baked"],
    },
    Want {
        file: "RecursiveSkeletons.glb",
        baked: 0,
        skipped: &[("not-translation", 840)],
        copies: &[],
    },
    Want {
        file: "RiggedFigure.glb",
        baked: 0,
        skipped: &[("not-translation", 38), ("skin-joint", 19)],
        copies: &[],
    },
    Want {
        file: "RiggedSimple.glb",
        baked: 0,
        skipped: &[("not-translation", 2), ("skin-joint", 1)],
        copies: &[],
    },
    Want {
        file: "SimpleMorph.gltf",
        baked: 0,
        skipped: &[("not-translation", 1)],
        copies: &[],
    },
    Want {
        file: "SimpleSkin.gltf",
        baked: 0,
        skipped: &[("not-translation", 1)],
        copies: &[],
    },
    Want {
        file: "bevy_FoxRootMotion.glb",
        baked: 0,
        skipped: &[("not-translation", 150), ("skin-joint", 72), ("step", 3)],
        copies: &[],
    },
    Want {
        file: "bevy_animations.gltf",
        baked: 2,
        skipped: &[("not-translation", 2), ("retimed", 2)],
        copies: &["MoveThemAll.baked"],
    },
];

/// Channels baked over the whole corpus.
const CORPUS_BAKED: usize = 5;

/// Bakes every corpus file with `flags`, checks each output against its source as a user would
/// ([`check_bake`]), and asserts what each must give ([`CORPUS`]): the channels baked (in the
/// report and in the output), the reasons for the others, and with `--keep-original` the copies
/// present. Returns the channels baked in all, or `None` when the corpus is absent (and not
/// required: see [`corpus`]).
fn bake_all(tag: &str, ext: &str, flags: &[&str], expect: &Expect) -> Option<usize> {
    let dir = corpus()?;
    let out = out_dir(&format!("corpus_{tag}"));
    let files = gltf_files(&dir);
    let names: Vec<String> = files
        .iter()
        .map(|f| {
            let rel = f.strip_prefix(&dir).unwrap();
            rel.to_string_lossy().replace('\\', "/")
        })
        .collect();
    let listed: Vec<&str> = CORPUS.iter().map(|w| w.file).collect();
    let mut sorted = listed.clone();
    sorted.sort();
    assert_eq!(names, sorted, "the corpus holds the files listed in CORPUS");
    let mut baked = 0;
    for (input, name) in files.iter().zip(&names) {
        let want = CORPUS.iter().find(|w| w.file == name).expect("listed");
        let stem = input.file_stem().unwrap().to_string_lossy().into_owned();
        let output = out.join(format!("{stem}.{ext}"));
        let report = out.join(format!("{stem}.report.json"));
        let mut args = vec![
            "bake".to_string(),
            input.display().to_string(),
            "-o".into(),
            output.display().to_string(),
            "-q".into(),
            "--report".into(),
            report.display().to_string(),
        ];
        args.extend(flags.iter().map(|s| s.to_string()));
        run_ok(&args);
        let v = file_report(&report);
        std::fs::remove_file(&report).unwrap();
        let mut reasons: BTreeMap<String, usize> = BTreeMap::new();
        let mut reported = 0;
        for c in v["channels"].as_array().unwrap() {
            if c["status"] == "baked" {
                reported += 1;
            } else {
                // A skipped channel by its reason; one re-timed with a baked node as `retimed`.
                let why = c["reason"].as_str().or(c["status"].as_str()).unwrap();
                *reasons.entry(why.to_string()).or_default() += 1;
            }
        }
        let want_reasons: BTreeMap<String, usize> = want
            .skipped
            .iter()
            .map(|&(r, n)| (r.to_string(), n))
            .collect();
        assert_eq!(
            reported, want.baked,
            "{tag}: {name}: channels reported baked"
        );
        assert_eq!(
            reasons, want_reasons,
            "{tag}: {name}: channels left as they were"
        );
        let c = check_bake(input, &output, expect);
        eprintln!(
            "{tag}: {stem}: {} channels baked, worst profile error {:.2e}, worst path deviation {:.2e}",
            c.baked, c.worst_profile, c.worst_path
        );
        assert_eq!(
            c.baked, want.baked,
            "{tag}: {name}: channels that moved in the output"
        );
        // The output's relative URIs lead back to the corpus.
        let access = arcbake::Access::for_file(&output).allow(input.parent());
        let result = arcbake::load_with(&output, &access).unwrap();
        let copies: Vec<String> = result.json()["animations"]
            .as_array()
            .into_iter()
            .flatten()
            .filter_map(|a| a["name"].as_str())
            .filter(|n| n.ends_with(".baked"))
            .map(String::from)
            .collect();
        let want_copies: &[&str] = if expect.keep_original {
            want.copies
        } else {
            &[]
        };
        assert_eq!(copies, want_copies, "{tag}: {name}: the .baked copies");
        baked += c.baked;
    }
    Some(baked)
}

#[test]
fn corpus_constant_speed_linear_glb() {
    let n = bake_all("constant_linear", "glb", &[], &Expect::default());
    assert!(n.is_none_or(|n| n == CORPUS_BAKED), "{n:?} channels baked");
}

#[test]
fn corpus_ease_in_out_cubic_gltf() {
    let expect = Expect {
        speed: SpeedCurve::EaseInOut,
        cubic: true,
        ..Expect::default()
    };
    let n = bake_all(
        "ease_cubic",
        "gltf",
        &["--speed", "ease-in-out", "--interpolation", "cubic"],
        &expect,
    );
    assert!(n.is_none_or(|n| n == CORPUS_BAKED), "{n:?} channels baked");
}

#[test]
fn corpus_keep_original_embedded() {
    let expect = Expect {
        speed: SpeedCurve::Smoothstep,
        keep_original: true,
        ..Expect::default()
    };
    let n = bake_all(
        "keep_original",
        "gltf",
        &["--speed", "smoothstep", "--keep-original", "--embed"],
        &expect,
    );
    assert!(n.is_none_or(|n| n == CORPUS_BAKED), "{n:?} channels baked");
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
    assert_eq!(
        v["totals"]["channels_baked"].as_u64(),
        Some(CORPUS_BAKED as u64)
    );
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
