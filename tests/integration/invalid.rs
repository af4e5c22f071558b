//! The Khronos glTF-Validator's own negative cases (`../shared/corpus/invalid`): arcbake never
//! crashes on them, and where it writes an output, that output has no more validator errors
//! than its input.

use std::path::{Path, PathBuf};
use std::process::Command;

use serde_json::Value;

use crate::util::{corpus, run, scratch};

/// The validator's error count for `file`, or `None` when the validator is not installed
/// (`scripts/test` installs it; with `ARCBAKE_REQUIRE_NODE_TOOLS=1` its absence fails the test).
fn validator_errors(file: &Path) -> Option<u64> {
    let tools = Path::new(env!("CARGO_MANIFEST_DIR")).join("tools");
    let present = tools.join("node_modules/gltf-validator").is_dir();
    if !present {
        if std::env::var("ARCBAKE_REQUIRE_NODE_TOOLS").as_deref() == Ok("1") {
            panic!(
                "the validator is required but not installed in {}",
                tools.display()
            );
        }
        return None;
    }
    let out = Command::new("node")
        .arg(tools.join("validate.mjs"))
        .arg("--json")
        .arg(file)
        .output()
        .expect("node runs");
    let line = String::from_utf8_lossy(&out.stdout);
    let v: Value = serde_json::from_str(line.trim())
        .unwrap_or_else(|e| panic!("validator output {line:?}: {e}"));
    v["errors"].as_u64()
}

fn gltf_under(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap().flatten() {
            let p = e.path();
            if p.is_dir() {
                stack.push(p);
            } else if p.extension().is_some_and(|x| x == "gltf" || x == "glb") {
                out.push(p);
            }
        }
    }
    out.sort();
    out
}

#[test]
fn validator_negative_cases_never_crash_nor_get_worse() {
    let Some(dir) = corpus() else { return };
    let invalid = dir.join("invalid");
    if !invalid.is_dir() {
        crate::util::missing(
            "ARCBAKE_REQUIRE_CORPUS",
            &format!("the validator's negative cases ({})", invalid.display()),
        );
        return;
    }
    let validator = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tools/node_modules/gltf-validator")
        .is_dir();
    let out = scratch("invalid_corpus");
    let (mut baked, mut refused) = (0, 0);
    let mut compared = 0;
    for (i, input) in gltf_under(&invalid).iter().enumerate() {
        let output = out.join(format!("{i}.gltf"));
        let r = run([
            "bake",
            input.to_str().unwrap(),
            "-o",
            output.to_str().unwrap(),
            "-q",
        ]);
        assert!(
            r.code == 0 || r.code == 1,
            "{}: exit {} (a crash?)\n{}",
            input.display(),
            r.code,
            r.stderr
        );
        assert!(
            !r.stderr.contains("panicked"),
            "{}: {}",
            input.display(),
            r.stderr
        );
        if r.code == 1 {
            assert!(r.stderr.starts_with("error: "), "{}", r.stderr);
            assert!(!output.exists());
            refused += 1;
            continue;
        }
        baked += 1;
        if let (Some(before), Some(after)) = (validator_errors(input), validator_errors(&output)) {
            assert!(
                after <= before,
                "{}: {after} validator errors after the bake, {before} before",
                input.display()
            );
            compared += 1;
        }
    }
    eprintln!(
        "invalid corpus: {baked} baked, {refused} refused, {compared} compared with the validator"
    );
    assert!(baked > 0 && refused > 0, "{baked} baked, {refused} refused");
    if validator {
        assert_eq!(compared, baked, "every output compared with its input");
    }
}
