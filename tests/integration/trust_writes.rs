//! Writing only what the user asked for: never over a file the run reads, never turning a
//! device or FIFO into a plain file, ordinary permissions, JSON and sidecar of one run
//! together, clean cancellation, and an outcome that agrees with the disk. One test per item,
//! named after what broke.

use std::os::unix::fs::{FileTypeExt, PermissionsExt};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

use serde_json::{Value, json};

use crate::builder::Builder;
use crate::fleet;
use crate::util::{file_report, out_dir, run, run_ok, scratch};

/// A file with one LINEAR translation channel that bakes (its speed is uneven).
fn scene() -> Builder {
    let mut b = Builder::new("arcbake tests");
    let n = b.node(json!({ "name": "Mover" }));
    let t = b.times(&[0.0, 1.0, 2.0]);
    let p = b.vec3s(&[[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 5.0, 0.0]]);
    b.push(
        "animations",
        json!({ "channels": [{ "sampler": 0, "target": { "node": n, "path": "translation" } }],
        "samplers": [Builder::sampler(t, p, "LINEAR")] }),
    );
    b.scene(&[n]);
    b
}

/// Writes `dir/<name>` as a `.gltf` whose buffer 0 is the file `bin` in the same folder.
fn write_gltf_with_buffer(b: &Builder, dir: &Path, name: &str, bin: &str) {
    let mut doc = b.doc.clone();
    doc["buffers"] = json!([{ "byteLength": b.bin.len(), "uri": bin }]);
    std::fs::write(dir.join(name), serde_json::to_string_pretty(&doc).unwrap()).unwrap();
    std::fs::write(dir.join(bin), &b.bin).unwrap();
}

/// Every file under `dir` (recursively), sorted, as paths relative to it.
fn tree(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap().flatten() {
            let p = e.path();
            if e.file_type().unwrap().is_dir() {
                stack.push(p);
            } else {
                out.push(p.strip_prefix(dir).unwrap().to_path_buf());
            }
        }
    }
    out.sort();
    out
}

fn temporary_files(dir: &Path) -> Vec<PathBuf> {
    tree(dir)
        .into_iter()
        .filter(|p| {
            p.file_name()
                .and_then(|n| n.to_str())
                .is_some_and(|n| n.starts_with(".arcbake-"))
        })
        .collect()
}

fn mode(path: &Path) -> u32 {
    std::fs::metadata(path).unwrap().permissions().mode() & 0o7777
}

fn mkfifo(path: &Path) {
    let ok = Command::new("mkfifo").arg(path).status().unwrap().success();
    assert!(ok, "mkfifo {}", path.display());
}

/// Reads a FIFO to its end on another thread.
fn drain(fifo: &Path) -> std::thread::JoinHandle<Vec<u8>> {
    let fifo = fifo.to_path_buf();
    std::thread::spawn(move || std::fs::read(&fifo).unwrap())
}

/// `-o x.gltf` writes the sidecar `x.bin`. When the input's own buffer (or an image) was the
/// file `x.bin`, the run replaced it with the baked buffer and left the input pointing at bytes
/// that were no longer its own. Now the run is refused before anything is written, naming the
/// file and whose buffer or image it is.
#[test]
fn a_sidecar_over_a_buffer_or_image_of_the_input_is_refused() {
    let dir = scratch("trust_sidecar_over_input");
    let b = scene();
    write_gltf_with_buffer(&b, &dir, "scene.gltf", "x.bin");
    let before = std::fs::read(dir.join("x.bin")).unwrap();
    let r = run([
        "bake",
        dir.join("scene.gltf").to_str().unwrap(),
        "-o",
        dir.join("x.gltf").to_str().unwrap(),
    ]);
    assert_eq!(r.code, 1, "{}", r.stderr);
    assert!(
        r.stderr.contains("x.bin: the sidecar of")
            && r.stderr.contains("would overwrite the file of buffer 0 of"),
        "{}",
        r.stderr
    );
    assert_eq!(std::fs::read(dir.join("x.bin")).unwrap(), before);
    assert_eq!(tree(&dir), [PathBuf::from("scene.gltf"), "x.bin".into()]);

    // An image file that the sidecar would replace.
    let dir = scratch("trust_sidecar_over_image");
    let mut b = scene();
    b.push("images", json!({ "uri": "pic.bin" }));
    b.write_gltf(&dir, "scene");
    std::fs::write(dir.join("pic.bin"), b"an image").unwrap();
    let r = run([
        "bake",
        dir.join("scene.gltf").to_str().unwrap(),
        "-o",
        dir.join("pic.gltf").to_str().unwrap(),
    ]);
    assert_eq!(r.code, 1, "{}", r.stderr);
    assert!(
        r.stderr.contains("would overwrite the file of image 0 of"),
        "{}",
        r.stderr
    );
    assert_eq!(std::fs::read(dir.join("pic.bin")).unwrap(), b"an image");
    assert!(!dir.join("pic.gltf").exists());
}

/// The library's own check: `Asset::save` to `x.gltf` of an asset whose buffer 0 is `x.bin`
/// replaced the input's buffer. Now it is an error naming `x.bin`, and nothing is written.
#[test]
fn saving_a_sidecar_over_the_assets_own_buffer_is_an_error() {
    let dir = scratch("trust_save_sidecar");
    write_gltf_with_buffer(&scene(), &dir, "scene.gltf", "x.bin");
    let before = std::fs::read(dir.join("x.bin")).unwrap();
    let mut asset = arcbake::load(dir.join("scene.gltf")).unwrap();
    arcbake::bake(&mut asset, &arcbake::BakeOptions::default()).unwrap();
    let e = asset
        .save(dir.join("x.gltf"), &arcbake::SaveOptions::default())
        .unwrap_err();
    assert_eq!(e.path(), dir.join("x.bin"));
    assert!(e.to_string().contains("buffer 0"), "{e}");
    assert_eq!(std::fs::read(dir.join("x.bin")).unwrap(), before);
    assert_eq!(tree(&dir), [PathBuf::from("scene.gltf"), "x.bin".into()]);
    // Saved over itself, the sidecar replaces its own buffer: allowed.
    asset
        .save(dir.join("scene.gltf"), &arcbake::SaveOptions::default())
        .unwrap();
    assert!(arcbake::load(dir.join("scene.gltf")).is_ok());
}

/// `--out-dir` naming the input folder (here through a symlink) or a folder inside it wrote
/// the baked files over the inputs or into the tree being read. Now both are refused before
/// anything is written, and the input tree is as it was.
#[test]
fn an_out_dir_that_is_or_lies_in_an_input_folder_is_refused() {
    let dir = scratch("trust_out_dir_in_input");
    let assets = dir.join("assets");
    std::fs::create_dir_all(&assets).unwrap();
    scene().write_glb(&assets.join("a.glb"));
    let before = std::fs::read(assets.join("a.glb")).unwrap();
    std::os::unix::fs::symlink("assets", dir.join("link")).unwrap();
    for out in [dir.join("link"), assets.join("baked"), assets.clone()] {
        let r = run([
            "bake",
            assets.to_str().unwrap(),
            "--out-dir",
            out.to_str().unwrap(),
        ]);
        assert_eq!(r.code, 2, "a usage error: {}: {}", out.display(), r.stderr);
        assert!(
            r.stderr.contains("the output folder is the input folder"),
            "{}",
            r.stderr
        );
        assert_eq!(tree(&assets), [PathBuf::from("a.glb")]);
        assert_eq!(std::fs::read(assets.join("a.glb")).unwrap(), before);
    }
}

/// An output that resolves to another input of the run (through a symlinked folder in the
/// output tree, or because an input folder lies in the output tree) overwrote that input, and a
/// file baked in place whose sidecar is another input's buffer rewrote it under that input. Now
/// the run is refused before anything is written, naming the file and the input it belongs to.
#[test]
fn an_output_onto_another_input_or_its_buffer_is_refused() {
    let dir = scratch("trust_output_onto_input");
    let (src, out) = (dir.join("src"), dir.join("out"));
    std::fs::create_dir_all(src.join("props")).unwrap();
    std::fs::create_dir_all(dir.join("more")).unwrap();
    std::fs::create_dir_all(&out).unwrap();
    scene().write_glb(&src.join("props/a.glb"));
    scene().write_glb(&dir.join("more/a.glb"));
    // out/props is the second input's folder.
    std::os::unix::fs::symlink("../more", out.join("props")).unwrap();
    let before = std::fs::read(dir.join("more/a.glb")).unwrap();
    let r = run([
        "bake",
        src.to_str().unwrap(),
        dir.join("more/a.glb").to_str().unwrap(),
        "--out-dir",
        out.to_str().unwrap(),
    ]);
    assert_eq!(r.code, 1, "{}", r.stderr);
    assert!(
        r.stderr.contains("out/props/a.glb: the output of")
            && r.stderr.contains("would overwrite the input")
            && r.stderr.contains("more/a.glb"),
        "{}",
        r.stderr
    );
    assert_eq!(std::fs::read(dir.join("more/a.glb")).unwrap(), before);
    assert_eq!(tree(&dir.join("more")), [PathBuf::from("a.glb")]);

    // An input folder inside the output tree: `src/sub/x.glb` → `out2/sub/x.glb`, an input.
    let out2 = dir.join("out2");
    std::fs::create_dir_all(src.join("sub")).unwrap();
    std::fs::create_dir_all(out2.join("sub")).unwrap();
    scene().write_glb(&src.join("sub/x.glb"));
    scene().write_glb(&out2.join("sub/x.glb"));
    let r = run([
        "bake",
        src.to_str().unwrap(),
        out2.join("sub").to_str().unwrap(),
        "--out-dir",
        out2.to_str().unwrap(),
    ]);
    assert_eq!(r.code, 1, "{}", r.stderr);
    assert!(
        r.stderr.contains("would overwrite the input"),
        "{}",
        r.stderr
    );
    assert_eq!(tree(&out2), [PathBuf::from("sub/x.glb")]);

    // In place, `a.gltf`'s sidecar `a.bin` is also the buffer of `b.gltf`.
    let dir = scratch("trust_in_place_shared_buffer");
    write_gltf_with_buffer(&scene(), &dir, "a.gltf", "a.bin");
    write_gltf_with_buffer(&scene(), &dir, "b.gltf", "a.bin");
    let files = |d: &Path| ["a.gltf", "b.gltf", "a.bin"].map(|f| std::fs::read(d.join(f)).unwrap());
    let before = files(&dir);
    let r = run([
        "bake",
        dir.join("a.gltf").to_str().unwrap(),
        dir.join("b.gltf").to_str().unwrap(),
        "--in-place",
    ]);
    assert_eq!(r.code, 1, "{}", r.stderr);
    assert!(
        r.stderr.contains("a.bin: the sidecar of")
            && r.stderr.contains("would overwrite the file of buffer 0 of")
            && r.stderr.contains("b.gltf"),
        "{}",
        r.stderr
    );
    assert_eq!(files(&dir), before);
    assert!(temporary_files(&dir).is_empty());
}

/// `--report` naming an input, a buffer of one, or a file the run writes replaced it with JSON
/// after the bake (the input was lost); now the run is refused before anything is written.
#[test]
fn a_report_over_an_input_or_an_output_is_refused() {
    let dir = scratch("trust_report_over_input");
    write_gltf_with_buffer(&scene(), &dir, "a.gltf", "a.bin");
    let files = |d: &Path| ["a.gltf", "a.bin"].map(|f| std::fs::read(d.join(f)).unwrap());
    let before = files(&dir);
    let input = dir.join("a.gltf");
    let out = dir.join("out.gltf");
    for (report, says) in [
        (dir.join("a.gltf"), "the report"),
        (dir.join("a.bin"), "the report"),
        (dir.join("./a.gltf"), "the report"),
        (
            out.clone(),
            "the report would be written over the run's output",
        ),
        (
            dir.join("out.bin"),
            "the report would be written over the run's sidecar",
        ),
    ] {
        let r = run([
            "bake",
            input.to_str().unwrap(),
            "-o",
            out.to_str().unwrap(),
            "--report",
            report.to_str().unwrap(),
        ]);
        assert_ne!(r.code, 0, "--report {}: {}", report.display(), r.stderr);
        assert!(
            r.stderr.starts_with("error: ") && r.stderr.contains(says),
            "--report {}: {}",
            report.display(),
            r.stderr
        );
        assert_eq!(files(&dir), before, "--report {}", report.display());
        assert!(
            !out.exists(),
            "--report {}: an output was written",
            report.display()
        );
        assert_eq!(
            tree(&dir),
            [PathBuf::from("a.bin"), PathBuf::from("a.gltf")]
        );
    }
    // A report elsewhere is written as before.
    run_ok([
        "bake",
        input.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "--report",
        dir.join("report.json").to_str().unwrap(),
    ]);
    let report: Value =
        serde_json::from_slice(&std::fs::read(dir.join("report.json")).unwrap()).unwrap();
    assert_eq!(report["totals"]["baked"], 1, "{report}");
}

/// What stays allowed: `-o` naming the input, and `--in-place`, replace the input (and its own
/// sidecar) by an atomic rename.
#[test]
fn an_output_naming_its_own_input_still_replaces_it() {
    let dir = scratch("trust_own_input");
    scene().write_gltf(&dir, "scene");
    scene().write_glb(&dir.join("other.glb"));
    let gltf = dir.join("scene.gltf");
    run_ok([
        "bake",
        gltf.to_str().unwrap(),
        "-o",
        gltf.to_str().unwrap(),
        "-q",
    ]);
    run_ok([
        "bake",
        gltf.to_str().unwrap(),
        dir.join("other.glb").to_str().unwrap(),
        "--in-place",
        "-q",
    ]);
    for f in ["scene.gltf", "other.glb"] {
        let a = arcbake::load(dir.join(f)).unwrap();
        let ch = &a.channels().unwrap()[0];
        assert!(a.track(ch).unwrap().speed_stats().cv < 1e-3, "{f} is baked");
    }
    assert_eq!(
        tree(&dir),
        [
            PathBuf::from("other.glb"),
            "scene.bin".into(),
            "scene.gltf".into()
        ]
    );
}

/// `--report` onto a device, a FIFO or `/dev/stdout` (a pipe here) was written to a temporary
/// file in the target's folder and renamed over it: the device node or symlink became a plain
/// file. Now such a target is written through and stays what it was; a GLB onto a FIFO is
/// written through too. (The device and `/dev/stdout` are reached through symlinks in a
/// scratch folder, so that a regression replaces the link, not the system's file.)
#[test]
fn a_device_fifo_or_stdout_target_is_written_through_not_replaced() {
    let dir = scratch("trust_write_through");
    let input = dir.join("in.glb");
    scene().write_glb(&input);
    let out = out_dir("trust_write_through").join("out.glb");
    std::os::unix::fs::symlink("/dev/stdout", dir.join("stdout.json")).unwrap();
    std::os::unix::fs::symlink("/dev/null", dir.join("null.json")).unwrap();

    // stdout is a pipe: the report arrives on it.
    let r = run_ok([
        "bake",
        input.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "-q",
        "--report",
        dir.join("stdout.json").to_str().unwrap(),
    ]);
    let v: Value = serde_json::from_str(&r.stdout).expect("the report on stdout");
    assert_eq!(v["tool"], "arcbake");
    assert_eq!(v["files"][0]["status"], "baked");
    assert_eq!(
        std::fs::read_link(dir.join("stdout.json")).unwrap(),
        Path::new("/dev/stdout")
    );

    run_ok([
        "bake",
        input.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "-q",
        "--report",
        dir.join("null.json").to_str().unwrap(),
    ]);
    assert!(
        std::fs::metadata("/dev/null")
            .unwrap()
            .file_type()
            .is_char_device()
    );
    assert!(
        std::fs::symlink_metadata(dir.join("null.json"))
            .unwrap()
            .is_symlink()
    );

    // A FIFO as the report and as the GLB output.
    let (report, glb) = (dir.join("report.fifo"), dir.join("pipe.glb"));
    mkfifo(&report);
    mkfifo(&glb);
    let (report_reader, glb_reader) = (drain(&report), drain(&glb));
    run_ok([
        "bake",
        input.to_str().unwrap(),
        "-o",
        glb.to_str().unwrap(),
        "-q",
        "--report",
        report.to_str().unwrap(),
    ]);
    let v: Value = serde_json::from_slice(&report_reader.join().unwrap()).unwrap();
    assert_eq!(v["files"][0]["status"], "baked");
    let bytes = glb_reader.join().unwrap();
    let asset = arcbake::load_bytes(bytes, &glb).expect("a GLB came through the FIFO");
    assert_eq!(asset.channels().unwrap().len(), 1);
    for f in [&report, &glb] {
        assert!(std::fs::metadata(f).unwrap().file_type().is_fifo());
    }
    assert!(temporary_files(&dir).is_empty());
}

/// New outputs got 0644 whatever the umask (a guess), and a replaced file kept every mode bit,
/// setuid included. Now a new file gets 0666 less the umask, and a replaced one keeps its mode
/// less setuid, setgid and sticky.
#[test]
fn outputs_get_the_umask_and_never_special_bits() {
    let dir = scratch("trust_modes");
    let input = dir.join("in.glb");
    scene().write_glb(&input);
    let out = out_dir("trust_modes");
    let gltf = out.join("new.gltf");
    let report = out.join("report.json");
    let script = format!(
        "umask 027; exec '{}' bake '{}' -o '{}' -q --report '{}'",
        env!("CARGO_BIN_EXE_arcbake"),
        input.display(),
        gltf.display(),
        report.display()
    );
    let ok = Command::new("sh").args(["-c", &script]).status().unwrap();
    assert!(ok.success());
    for f in [&gltf, &out.join("new.bin"), &report] {
        assert_eq!(mode(f), 0o640, "{}", f.display());
    }

    let replaced = out.join("old.glb");
    std::fs::write(&replaced, b"old").unwrap();
    std::fs::set_permissions(&replaced, std::fs::Permissions::from_mode(0o7755)).unwrap();
    run_ok([
        "bake",
        input.to_str().unwrap(),
        "-o",
        replaced.to_str().unwrap(),
        "-q",
    ]);
    assert_eq!(mode(&replaced), 0o755);
    assert!(arcbake::load(&replaced).is_ok());
}

/// A symlinked output took the mode of the file the link pointed at, setuid bit included.
/// Now a symlink (to a regular file) is replaced by a new file with a new file's mode, and the
/// file it pointed at is left as it was; a `.gltf` and its sidecar stay together where they
/// were named, so the output reads back through its path.
#[test]
fn a_symlinked_output_is_replaced_without_the_targets_setuid_bit() {
    let dir = scratch("trust_symlink_out");
    let input = dir.join("in.glb");
    scene().write_glb(&input);
    let out = out_dir("trust_symlink_out");
    let elsewhere = dir.join("elsewhere");
    std::fs::create_dir_all(&elsewhere).unwrap();
    let target = elsewhere.join("target.glb");
    std::fs::write(&target, b"old").unwrap();
    std::fs::set_permissions(&target, std::fs::Permissions::from_mode(0o4755)).unwrap();
    std::os::unix::fs::symlink(&target, out.join("link.glb")).unwrap();
    std::os::unix::fs::symlink(elsewhere.join("scene.gltf"), out.join("link.gltf")).unwrap();
    let script = format!(
        "umask 022; '{exe}' bake '{i}' -o '{o}/link.glb' -q && exec '{exe}' bake '{i}' -o '{o}/link.gltf' -q",
        exe = env!("CARGO_BIN_EXE_arcbake"),
        i = input.display(),
        o = out.display(),
    );
    let ok = Command::new("sh").args(["-c", &script]).status().unwrap();
    assert!(ok.success());
    let link = out.join("link.glb");
    assert!(
        std::fs::symlink_metadata(&link).unwrap().is_file(),
        "the link is replaced"
    );
    assert_eq!(mode(&link), 0o644);
    assert!(arcbake::load(&link).is_ok());
    assert_eq!(std::fs::read(&target).unwrap(), b"old");
    assert_eq!(mode(&target), 0o4755, "the link's target is left alone");
    assert!(arcbake::load(out.join("link.gltf")).is_ok());
    assert!(out.join("link.bin").is_file());
    assert_eq!(tree(&elsewhere), [PathBuf::from("target.glb")]);
}

/// Two runs writing the same `.gltf` + `.bin` at once could leave one run's JSON next to the
/// other run's sidecar (about 1 in 50 pairs). Now a file set is put in place under a lock on
/// its folder: over 100 pairs of runs with different inputs, the JSON and its sidecar always
/// come from the same run.
#[test]
fn two_runs_onto_one_gltf_never_mix_json_and_sidecar() {
    let dir = scratch("trust_concurrent");
    let (a, b) = (dir.join("a.glb"), dir.join("b.glb"));
    fleet::scene(3, 2, 200, false, "A").write_glb(&a);
    fleet::scene(4, 5, 400, true, "B").write_glb(&b);
    let pair = |d: &Path| {
        let json = std::fs::read(d.join("x.gltf")).unwrap();
        let bin = std::fs::read(d.join("x.bin")).unwrap();
        (json, bin)
    };
    let mut expected = Vec::new();
    for (input, name) in [(&a, "ref_a"), (&b, "ref_b")] {
        let d = dir.join(name);
        std::fs::create_dir_all(&d).unwrap();
        run_ok([
            "bake",
            input.to_str().unwrap(),
            "-o",
            d.join("x.gltf").to_str().unwrap(),
            "-q",
        ]);
        expected.push(pair(&d));
    }
    assert_ne!(expected[0].1.len(), expected[1].1.len());
    let out = out_dir("trust_concurrent");
    let target = out.join("x.gltf");
    for i in 0..100 {
        let children: Vec<_> = [&a, &b]
            .iter()
            .map(|input| {
                Command::new(env!("CARGO_BIN_EXE_arcbake"))
                    .args(["bake", input.to_str().unwrap(), "-o"])
                    .arg(&target)
                    .arg("-q")
                    .stdout(Stdio::null())
                    .spawn()
                    .unwrap()
            })
            .collect();
        for mut c in children {
            assert!(c.wait().unwrap().success());
        }
        let got = pair(&out);
        assert!(
            expected.contains(&got),
            "pair {i}: the JSON and the sidecar come from different runs"
        );
    }
    assert!(temporary_files(&out).is_empty());
}

/// Runs a bake of a big folder, sends `signal` once the first output is in place, and checks
/// what a user sees: the exit code, no temporary file, a report that lists the finished files
/// (their outputs on disk) and the cancelled ones (none on disk), and a cache manifest of
/// exactly the finished files.
fn interrupt(signal: &str, code: i32, name: &str) {
    let dir = scratch(name);
    let input = dir.join("assets");
    fleet::write_fleet(&input, 150, 17);
    let out = out_dir(name);
    let (report, cache) = (dir.join("report.json"), dir.join("cache"));
    let mut child = Command::new(env!("CARGO_BIN_EXE_arcbake"))
        .args([
            "bake",
            input.to_str().unwrap(),
            "--out-dir",
            out.to_str().unwrap(),
            "-j",
            "1",
        ])
        .args(["-q", "--report", report.to_str().unwrap(), "--cache"])
        .arg(&cache)
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // Wait (without a time limit of its own) for the first output.
    while tree(&out)
        .iter()
        .all(|p| p.extension().is_none_or(|e| e == "tmp"))
    {
        assert!(
            child.try_wait().unwrap().is_none(),
            "the run ended before any output"
        );
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    let ok = Command::new("kill")
        .args([signal, &child.id().to_string()])
        .status()
        .unwrap();
    assert!(ok.success());
    let result = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&result.stderr);
    assert_eq!(result.status.code(), Some(code), "{stderr}");
    assert!(stderr.contains("interrupted:"), "{stderr}");
    assert!(
        temporary_files(&out).is_empty(),
        "{:?}",
        temporary_files(&out)
    );
    let v: Value = serde_json::from_slice(&std::fs::read(&report).unwrap()).unwrap();
    let files = v["files"].as_array().unwrap();
    assert_eq!(files.len(), 150);
    let (mut baked, mut cancelled) = (Vec::new(), 0);
    for f in files {
        let output = Path::new(f["output"].as_str().unwrap());
        match f["status"].as_str().unwrap() {
            "baked" => {
                assert!(arcbake::load(output).is_ok(), "{}", output.display());
                baked.push(f["input"].as_str().unwrap().to_string());
            }
            "cancelled" => {
                assert!(!output.exists(), "{} was written", output.display());
                cancelled += 1;
            }
            other => panic!("status {other}"),
        }
    }
    assert!(!baked.is_empty() && cancelled > 0, "{} baked", baked.len());
    assert_eq!(v["totals"]["cancelled"], cancelled);
    let manifest: Value =
        serde_json::from_slice(&std::fs::read(cache.join("arcbake-cache.json")).unwrap()).unwrap();
    assert_eq!(
        manifest["entries"].as_object().unwrap().len(),
        baked.len(),
        "the manifest records the finished files"
    );
}

/// SIGINT killed a batch at once: temporary files stayed, and neither the report nor the cache
/// manifest was written. Now the run stops starting files, removes its temporary files, writes
/// both for the files that finished, and exits 130.
#[test]
fn sigint_stops_a_batch_cleanly_and_reports_what_finished() {
    interrupt("-INT", 130, "trust_sigint");
}

/// The same for SIGTERM (what CI runners send on a timeout), which exits 143.
#[test]
fn sigterm_stops_a_batch_cleanly_and_reports_what_finished() {
    interrupt("-TERM", 143, "trust_sigterm");
}

/// A temporary file that a SIGKILL left behind stayed forever (`.arcbake-XXXXXX.tmp` said
/// nothing of its owner). Now it is `.arcbake-<pid>-<random>.tmp`, and the next run writing in
/// that folder removes those whose process is gone, keeping those of live processes and names
/// it did not make.
#[test]
fn stale_temporary_files_of_dead_processes_are_removed() {
    let dir = scratch("trust_stale_tmp");
    let input = dir.join("in.glb");
    scene().write_glb(&input);
    let out = out_dir("trust_stale_tmp");
    let mut gone = Command::new("true").spawn().unwrap();
    gone.wait().unwrap();
    let dead = out.join(format!(".arcbake-{}-AbC123.tmp", gone.id()));
    let live = out.join(format!(".arcbake-{}-AbC123.tmp", std::process::id()));
    let other = out.join(".arcbake-AbC123.tmp");
    for f in [&dead, &live, &other] {
        std::fs::write(f, b"partial").unwrap();
    }
    run_ok([
        "bake",
        input.to_str().unwrap(),
        "-o",
        out.join("out.glb").to_str().unwrap(),
        "-q",
    ]);
    assert!(!dead.exists(), "the dead process's file is removed");
    assert!(live.exists() && other.exists(), "the others are kept");
    for f in [&live, &other] {
        std::fs::remove_file(f).unwrap();
    }
    assert_eq!(tree(&out), [PathBuf::from("out.glb")]);
}

/// With `--plot`, the output was written before the picture was drawn: when drawing failed the
/// file was reported failed while its baked output sat on disk. Now the picture is drawn (and
/// written in full) before anything is put in place: a failure leaves no output, and the report
/// says failed.
#[test]
fn a_picture_that_cannot_be_drawn_leaves_no_output() {
    let dir = scratch("trust_plot_fails");
    let input = dir.join("assets");
    std::fs::create_dir_all(&input).unwrap();
    scene().write_glb(&input.join("a.glb"));
    let plots = dir.join("plots");
    std::fs::write(&plots, b"a file, not a folder").unwrap();
    let out = out_dir("trust_plot_fails");
    let report = dir.join("report.json");
    let r = run([
        "bake",
        input.to_str().unwrap(),
        "--out-dir",
        out.to_str().unwrap(),
        "--plot",
        plots.to_str().unwrap(),
        "--report",
        report.to_str().unwrap(),
    ]);
    assert_eq!(r.code, 1, "{}", r.stderr);
    assert!(
        r.stderr.contains("error:") && r.stderr.contains("plots"),
        "{}",
        r.stderr
    );
    let v: Value = serde_json::from_slice(&std::fs::read(&report).unwrap()).unwrap();
    assert_eq!(v["files"][0]["status"], "failed");
    assert!(tree(&out).is_empty(), "{:?}", tree(&out));
    assert_eq!(std::fs::read(&plots).unwrap(), b"a file, not a folder");
}

/// `--report` in a folder that does not exist yet makes it, as `-o` does; under a file, where no
/// folder can be made, the run is refused before anything is written (it failed after the
/// bake, naming a temporary file).
#[test]
fn a_report_makes_its_folder_or_is_refused_before_the_run() {
    let dir = scratch("trust_report_folder");
    write_gltf_with_buffer(&scene(), &dir, "a.gltf", "a.bin");
    let input = dir.join("a.gltf");
    let out = dir.join("out.gltf");
    let report = dir.join("reports/today/run.json");
    let r = run([
        "bake",
        input.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "--report",
        report.to_str().unwrap(),
    ]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let v = file_report(&report);
    assert_eq!(v["totals"]["baked"], 1, "{v}");
    std::fs::remove_file(&out).unwrap();
    std::fs::remove_file(dir.join("out.bin")).unwrap();
    std::fs::write(dir.join("notes"), "a file").unwrap();
    for under in ["notes/run.json", "notes/deeper/run.json"] {
        let r = run([
            "bake",
            input.to_str().unwrap(),
            "-o",
            out.to_str().unwrap(),
            "--report",
            dir.join(under).to_str().unwrap(),
        ]);
        assert_eq!(r.code, 2, "{under}: {}", r.stderr);
        assert!(
            r.stderr.contains("the report's folder cannot be made")
                && r.stderr.contains("is not a folder"),
            "{under}: {}",
            r.stderr
        );
        assert!(!out.exists(), "{under}: an output was written");
        assert!(temporary_files(&dir).is_empty());
    }
}
