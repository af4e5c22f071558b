//! The JSON is read exactly: integer fields must be integers, no key may appear twice, and
//! what arcbake does not edit comes out with the text it went in with.

use std::path::{Path, PathBuf};

use serde_json::json;

use crate::builder::Builder;
use crate::util::{out_dir, run, run_ok, scratch};

/// A `.gltf` + `.bin` with one animated node (three LINEAR keys) and a still node whose
/// extras hold the text `"@EXTRAS@"`, for the tests to replace.
fn scene(dir: &Path) -> PathBuf {
    let mut b = Builder::new("arcbake tests");
    let mover = b.node(json!({ "name": "Mover" }));
    let still = b.node(json!({ "name": "Still", "extras": { "numbers": "@EXTRAS@" } }));
    let t = b.times(&[0.0, 0.5, 2.0]);
    let p = b.vec3s(&[[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 2.0, 0.0]]);
    b.push(
        "animations",
        json!({ "name": "Move",
                "channels": [{ "sampler": 0, "target": { "node": mover, "path": "translation" } }],
                "samplers": [Builder::sampler(t, p, "LINEAR")] }),
    );
    b.scene(&[mover, still]);
    b.write_gltf(dir, "scene");
    dir.join("scene.gltf")
}

/// Rewrites the text of `file` with `edit`.
fn edit_text(file: &Path, edit: impl FnOnce(String) -> String) {
    let text = std::fs::read_to_string(file).unwrap();
    std::fs::write(file, edit(text)).unwrap();
}

/// `byteOffset: "4"`, `-4`, `4.5`, `1e2` and `2^64` used to be read as absent, so the accessor
/// was read from offset 0 and the bake went on with the wrong data. Each is now refused, with
/// the field's JSON pointer, and nothing is written.
#[test]
fn integer_fields_that_are_not_integers_are_refused_not_read_as_zero() {
    for (n, bad) in ["\"4\"", "-4", "4.5", "1e2", "18446744073709551616"]
        .iter()
        .enumerate()
    {
        let dir = scratch(&format!("trust_json_int_{n}"));
        let input = scene(&dir);
        edit_text(&input, |t| {
            let mut v: serde_json::Value = serde_json::from_str(&t).unwrap();
            v["accessors"][1]["byteOffset"] = json!("@BAD@");
            serde_json::to_string_pretty(&v)
                .unwrap()
                .replace("\"@BAD@\"", bad)
        });
        let before = std::fs::read(&input).unwrap();
        let out = dir.join("out.glb");
        let r = run(["bake", input.to_str().unwrap(), "-o", out.to_str().unwrap()]);
        assert_eq!(r.code, 1, "{bad}: {}", r.stderr);
        assert!(
            r.stderr.contains("error: ")
                && r.stderr.contains("scene.gltf")
                && r.stderr.contains("/accessors/1/byteOffset is ")
                && r.stderr.contains("not a non-negative integer"),
            "{bad}: {}",
            r.stderr
        );
        assert!(!out.exists(), "{bad}: nothing is written");
        assert_eq!(std::fs::read(&input).unwrap(), before, "input untouched");
    }
}

/// A second `"animations": []` at the end of the document used to win silently, so the bake
/// saw no animation at all and wrote the file without its motion. A key that appears twice in
/// any object is now refused, naming the object by its JSON pointer.
#[test]
fn a_key_repeated_in_an_object_is_refused_with_its_pointer() {
    let dir = scratch("trust_json_dup");
    let input = scene(&dir);
    let out = dir.join("out.glb");
    edit_text(&input, |t| {
        let end = t.rfind('}').unwrap();
        format!("{},\n  \"animations\": []\n}}\n", t[..end].trim_end())
    });
    let r = run(["bake", input.to_str().unwrap(), "-o", out.to_str().unwrap()]);
    assert_eq!(r.code, 1, "{}", r.stderr);
    assert!(
        r.stderr.contains("scene.gltf")
            && r.stderr
                .contains("the key \"animations\" appears twice in the object at /"),
        "{}",
        r.stderr
    );
    assert!(!out.exists());

    // Deeper down, the pointer says where.
    let input = scene(&dir);
    edit_text(&input, |t| {
        t.replace(
            "\"numbers\": \"@EXTRAS@\"",
            "\"numbers\": {\"a\": 1, \"a\": 2}",
        )
    });
    let r = run(["inspect", input.to_str().unwrap()]);
    assert_eq!(r.code, 1, "{}", r.stderr);
    assert!(
        r.stderr
            .contains("the key \"a\" appears twice in the object at /nodes/1/extras/numbers"),
        "{}",
        r.stderr
    );
}

/// Number text such as `1E5`, `0e0`, `1.50`, `-0.0` and integers wider than 64 bits used to be
/// rewritten (`1E5` became `1e+5`). Everything arcbake does not edit now comes out with the
/// text it went in with, in `.gltf` and `.glb` output alike, while the motion is baked.
#[test]
fn number_text_of_untouched_parts_comes_out_exactly() {
    let dir = scratch("trust_json_text");
    let input = scene(&dir);
    let numbers = "[1E5, 0e0, 1.50, -0.0, 123456789012345678901234567890, 2.5E-3]";
    edit_text(&input, |t| {
        t.replace("\"@EXTRAS@\"", numbers).replace(
            "\"name\": \"Still\"",
            "\"name\": \"Still\", \"scale\": [1E0, 1.0e0, 10E-1]",
        )
    });
    let out = out_dir("trust_json_text");
    for name in ["scene.gltf", "scene.glb"] {
        let target = out.join(name);
        run_ok([
            "bake",
            input.to_str().unwrap(),
            "-o",
            target.to_str().unwrap(),
            "-q",
        ]);
        let asset = arcbake::load(&target).unwrap();
        let json = String::from_utf8(if name.ends_with(".glb") {
            let bytes = std::fs::read(&target).unwrap();
            let len = u32::from_le_bytes(bytes[12..16].try_into().unwrap()) as usize;
            bytes[20..20 + len].to_vec()
        } else {
            std::fs::read(&target).unwrap()
        })
        .unwrap();
        let compact: String = json.split_whitespace().collect();
        assert!(
            compact.contains("[1E5,0e0,1.50,-0.0,123456789012345678901234567890,2.5E-3]"),
            "{name}: {json}"
        );
        assert!(compact.contains("[1E0,1.0e0,10E-1]"), "{name}: {json}");
        // The motion was baked: 2 seconds at 30 fps, plus the corner.
        let ch = &asset.channels().unwrap()[0];
        assert!(asset.track(ch).unwrap().len() > 60, "{name}");
    }
}
