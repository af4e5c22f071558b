//! Reading only what a file may reach: URIs inside the input root, regular files only, reads
//! bounded by the document, each folder and file of a walk once. One test per way a file could
//! make arcbake read what it must not, named after what broke.
//!
//! Every run here has a time limit, so that a read that blocks fails the test instead of hanging
//! the suite. FIFOs, sockets and symbolic links make these tests Unix-only.
#![cfg(unix)]

use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use serde_json::{Value, json};

use crate::builder::Builder;
use crate::util::{Run, file_report, out_dir, scratch};

/// Runs `arcbake` with `args` in `cwd` (the test's own folder when `None`), killing it after
/// 20 s and failing the test if it had to.
fn cli<S: AsRef<std::ffi::OsStr>>(args: &[S], cwd: Option<&Path>) -> Run {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_arcbake"));
    cmd.args(args);
    if let Some(d) = cwd {
        cmd.current_dir(d);
    }
    finish(cmd)
}

/// Runs `cmd` (the binary, set up by the caller), killing it after 20 s and failing the test
/// if it had to.
fn finish(mut cmd: Command) -> Run {
    cmd.stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped());
    let mut child = cmd.spawn().expect("the binary runs");
    let drain = |mut pipe: Box<dyn Read + Send>| {
        std::thread::spawn(move || {
            let mut text = Vec::new();
            let _ = pipe.read_to_end(&mut text);
            String::from_utf8_lossy(&text).into_owned()
        })
    };
    let out = drain(Box::new(child.stdout.take().expect("piped")));
    let err = drain(Box::new(child.stderr.take().expect("piped")));
    let started = Instant::now();
    let status = loop {
        if let Some(s) = child.try_wait().expect("wait") {
            break s;
        }
        if started.elapsed() > Duration::from_secs(20) {
            let _ = child.kill();
            let _ = child.wait();
            panic!("{cmd:?} did not end within 20 s");
        }
        std::thread::sleep(Duration::from_millis(20));
    };
    Run {
        code: status.code().unwrap_or(-1),
        stdout: out.join().expect("stdout"),
        stderr: err.join().expect("stderr"),
    }
}

fn s(p: &Path) -> &str {
    p.to_str().expect("UTF-8 test path")
}

/// One node moving along a LINEAR translation channel: a file worth baking.
fn mover() -> Builder {
    let mut b = Builder::new("arcbake tests");
    let n = b.node(json!({ "name": "Box" }));
    let t = b.times(&[0.0, 1.0, 3.0]);
    let p = b.vec3s(&[[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 4.0, 0.0]]);
    b.push(
        "animations",
        json!({ "name": "Move",
        "channels": [{ "sampler": 0, "target": { "node": n, "path": "translation" } }],
        "samplers": [Builder::sampler(t, p, "LINEAR")] }),
    );
    b.scene(&[n]);
    b
}

/// Writes `b` as a `.gltf` whose buffer 0 is `uri` (the caller puts the bytes where it leads).
fn write_with_uri(b: &Builder, path: &Path, uri: &str) {
    let mut doc = b.doc.clone();
    doc["buffers"] = json!([{ "byteLength": b.bin.len(), "uri": uri }]);
    std::fs::write(path, serde_json::to_string_pretty(&doc).unwrap()).unwrap();
}

/// `dir/root/` holding `scene.gltf` whose buffer is `uri`, and `dir/secret.bin` beside the root
/// holding valid animation data (so that reading it would bake without complaint).
fn climbing(test: &str, uri: &str) -> (PathBuf, PathBuf) {
    let dir = scratch(test);
    let root = dir.join("root");
    std::fs::create_dir_all(&root).unwrap();
    let b = mover();
    std::fs::write(dir.join("secret.bin"), &b.bin).unwrap();
    write_with_uri(&b, &root.join("scene.gltf"), uri);
    (dir, root)
}

fn mkfifo(path: &Path) {
    let made = Command::new("mkfifo").arg(path).status().expect("mkfifo");
    assert!(made.success(), "mkfifo {}", path.display());
}

/// The one `error:` line of a run, asserted to name `file` and say `what`.
fn assert_refused(r: &Run, file: &str, what: &[&str]) {
    assert_eq!(r.code, 1, "refused with exit 1: {}", r.stderr);
    assert_error_line(r, file, what);
}

/// As [`assert_refused`] for what the user asked (a setting, a config file, a speed table on
/// the command line): a usage error, exit 2, about the run and not any input.
fn assert_usage(r: &Run, file: &str, what: &[&str]) {
    assert_eq!(r.code, 2, "refused as a usage error: {}", r.stderr);
    assert_error_line(r, file, what);
}

fn assert_error_line(r: &Run, file: &str, what: &[&str]) {
    let line = r
        .stderr
        .lines()
        .find(|l| l.starts_with("error: "))
        .unwrap_or_else(|| panic!("an error: line: {}", r.stderr));
    assert!(line.contains(file), "names {file}: {line}");
    for w in what {
        assert!(line.contains(w), "says {w:?}: {line}");
    }
}

/// A buffer URI that was an absolute path (`/…/secret.bin`) had its file's bytes copied into the
/// output. Now it is refused with the URI in the message, and nothing is written.
#[test]
fn absolute_buffer_uri_was_copied_into_the_output() {
    let dir = scratch("trust_absolute");
    let (outside, root) = (dir.join("outside"), dir.join("root"));
    std::fs::create_dir_all(&outside).unwrap();
    std::fs::create_dir_all(&root).unwrap();
    let b = mover();
    let secret = outside.join("secret.bin");
    std::fs::write(&secret, &b.bin).unwrap();
    write_with_uri(&b, &root.join("scene.gltf"), s(&secret));
    let out = dir.join("out");
    let r = cli(&["bake", s(&root), "--out-dir", s(&out)], None);
    let uri = format!("buffer 0: URI {:?}", s(&secret));
    assert_refused(&r, "scene.gltf", &[&uri, "outside the input root"]);
    assert!(!out.join("scene.gltf").exists() && !out.join("scene.bin").exists());

    write_with_uri(&b, &root.join("scene.gltf"), "/etc/passwd");
    let r = cli(&["bake", s(&root), "--out-dir", s(&out)], None);
    assert_refused(&r, "scene.gltf", &["URI \"/etc/passwd\"", "outside"]);
    assert!(!out.join("scene.gltf").exists());
}

/// A buffer URI `/proc/self/environ` copied the process environment into the output's BIN
/// chunk. Now it is refused and the environment appears nowhere.
#[test]
fn proc_self_environ_was_copied_into_the_output() {
    let dir = scratch("trust_environ");
    let doc = json!({
        "asset": { "version": "2.0" },
        "buffers": [{ "byteLength": 16, "uri": "/proc/self/environ" }]
    });
    let input = dir.join("env.gltf");
    std::fs::write(&input, doc.to_string()).unwrap();
    let out = dir.join("env.glb");
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_arcbake"));
    cmd.args(["bake", s(&input), "-o", s(&out)])
        .env_clear()
        .env("ARCBAKE_SECRET", "hunter2hunter2hunter2");
    let r = finish(cmd);
    let stderr = &r.stderr;
    assert_eq!(r.code, 1, "{stderr}");
    assert!(
        stderr.contains("buffer 0: URI \"/proc/self/environ\"") && stderr.contains("outside"),
        "{stderr}"
    );
    assert!(!stderr.contains("hunter2"), "{stderr}");
    assert!(!out.exists(), "nothing written");
}

/// `../secret.bin` in a file of a folder walk read the file beside the folder. Now the URI is
/// refused: it climbs out of the folder given on the command line.
#[test]
fn climbing_buffer_uri_was_read_outside_the_input_folder() {
    let (dir, root) = climbing("trust_climb", "../secret.bin");
    let out = dir.join("out");
    let r = cli(&["bake", s(&root), "--out-dir", s(&out)], None);
    assert_refused(
        &r,
        "scene.gltf",
        &["buffer 0: URI \"../secret.bin\"", "outside the input root"],
    );
    assert!(!out.join("scene.gltf").exists());
}

/// The same climb written `%2e%2e/secret.bin` (percent-encoded dots) was read too. Now it is
/// decoded first and refused like `../`.
#[test]
fn percent_encoded_climb_was_read_outside_the_input_folder() {
    let (dir, root) = climbing("trust_climb_encoded", "%2e%2e/secret.bin");
    let out = dir.join("out");
    let r = cli(&["bake", s(&root), "--out-dir", s(&out)], None);
    assert_refused(
        &r,
        "scene.gltf",
        &["URI \"%2e%2e/secret.bin\"", "outside the input root"],
    );
    assert!(!out.join("scene.gltf").exists());
}

/// `link/secret.bin`, where `link` is a symbolic link inside the folder to a folder outside it,
/// was followed. Now the URI is resolved to its canonical path and refused.
#[test]
fn symlink_out_of_the_input_folder_was_followed() {
    let (dir, root) = climbing("trust_symlink_uri", "link/secret.bin");
    std::os::unix::fs::symlink(&dir, root.join("link")).unwrap();
    let out = dir.join("out");
    let r = cli(&["bake", s(&root), "--out-dir", s(&out)], None);
    assert_refused(
        &r,
        "scene.gltf",
        &["URI \"link/secret.bin\"", "outside the input root"],
    );
    assert!(!out.join("scene.gltf").exists());
}

/// An image URI that led outside the input folder was accepted (and rewritten into the
/// output), though images are not read. Now it is refused at load whether the image exists
/// or not, while a missing image inside the folder is still no error when it is referenced
/// (`--resources reference`); embedded into a GLB (the default), it is refused by name.
#[test]
fn image_uri_outside_the_input_folder_was_accepted() {
    let dir = scratch("trust_image");
    let root = dir.join("root");
    std::fs::create_dir_all(&root).unwrap();
    let mut b = mover();
    b.push("images", json!({ "uri": "../../elsewhere/tex.png" }));
    b.write_glb(&root.join("far.glb"));
    let out = dir.join("out");
    let r = cli(&["bake", s(&root), "--out-dir", s(&out)], None);
    assert_refused(
        &r,
        "far.glb",
        &["image 0: URI \"../../elsewhere/tex.png\"", "outside"],
    );
    assert!(!out.join("far.glb").exists());

    std::fs::remove_file(root.join("far.glb")).unwrap();
    let mut b = mover();
    b.push("images", json!({ "uri": "textures/missing.png" }));
    b.write_glb(&root.join("near.glb"));
    let r = cli(&["bake", s(&root), "--out-dir", s(&out), "-q"], None);
    assert_refused(&r, "near.glb", &["image 0", "missing.png", "cannot read"]);
    assert!(!out.join("near.glb").exists());
    let r = cli(
        &[
            "bake",
            s(&root),
            "--out-dir",
            s(&out),
            "--resources",
            "reference",
            "-q",
        ],
        None,
    );
    assert_eq!(
        r.code, 0,
        "a missing image inside is no error: {}",
        r.stderr
    );
    assert!(out.join("near.glb").is_file());
}

/// A 1×1 PNG.
fn png(path: &Path) {
    image::RgbaImage::new(1, 1).save(path).unwrap();
}

/// The root of a file given by name is the current folder when the file lies under it, so
/// `models/car.gltf` may use `../buffers/car.bin` and `../textures/car.png`; from inside
/// `models/` the same file's root is `models/` and the climb is refused.
#[test]
fn file_by_name_may_use_its_tree_inside_the_current_folder() {
    let tree = scratch("trust_by_name");
    for d in ["models", "buffers", "textures"] {
        std::fs::create_dir_all(tree.join(d)).unwrap();
    }
    let mut b = mover();
    b.push("images", json!({ "uri": "../textures/car.png" }));
    png(&tree.join("textures/car.png"));
    std::fs::write(tree.join("buffers/car.bin"), &b.bin).unwrap();
    write_with_uri(&b, &tree.join("models/car.gltf"), "../buffers/car.bin");
    let out = out_dir("trust_by_name").join("car.glb");
    let r = cli(
        &["bake", "models/car.gltf", "-o", s(&out), "-q"],
        Some(&tree),
    );
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(out.is_file());

    let again = scratch("trust_by_name_inner").join("car.glb");
    let r = cli(
        &["bake", "car.gltf", "-o", s(&again)],
        Some(&tree.join("models")),
    );
    assert_refused(
        &r,
        "car.gltf",
        &[
            "buffer 0: URI \"../buffers/car.bin\"",
            "outside the input root",
        ],
    );
    assert!(!again.exists());
}

/// There was no way to say that a tree may use files beside it on purpose. Now
/// `--allow-outside DIR` (repeatable) and `allow-outside` in `arcbake.toml` (relative to its
/// folder) widen the root; a DIR that is not a folder is a usage error.
#[test]
fn allow_outside_widens_the_root_on_purpose() {
    let (dir, root) = climbing("trust_allow", "../secret.bin");
    let out = out_dir("trust_allow");
    let r = cli(
        &[
            "bake",
            s(&root),
            "--out-dir",
            s(&out.join("flag")),
            "--allow-outside",
            s(&dir),
            "-q",
        ],
        None,
    );
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(out.join("flag/scene.gltf").is_file());

    std::fs::write(root.join("arcbake.toml"), "allow-outside = [\"..\"]\n").unwrap();
    let r = cli(
        &["bake", s(&root), "--out-dir", s(&out.join("toml")), "-q"],
        None,
    );
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(out.join("toml/scene.gltf").is_file());

    std::fs::write(root.join("arcbake.toml"), "allow-outside = [\"nowhere\"]\n").unwrap();
    let r = cli(&["bake", s(&root), "--out-dir", s(&dir.join("x"))], None);
    assert_usage(&r, "arcbake.toml", &["allow-outside", "is not a folder"]);

    std::fs::remove_file(root.join("arcbake.toml")).unwrap();
    let r = cli(
        &[
            "bake",
            s(&root),
            "--out-dir",
            s(&dir.join("x")),
            "--allow-outside",
            s(&dir.join("nowhere")),
        ],
        None,
    );
    assert_eq!(r.code, 2, "a usage error: {}", r.stderr);
    assert!(r.stderr.contains("is not a folder"), "{}", r.stderr);
}

/// A rail and a camera bound to it whose speed is `speed` (in the camera's extras).
fn follower(speed: &str) -> Builder {
    let mut b = Builder::new("arcbake tests");
    let rail = b.node(json!({ "name": "Rail", "extras": { "path": {
        "type": "catmull-rom", "points": [[0, 0, 0], [2, 0, 1], [4, 1, 0], [6, 0, 0]] } } }));
    let cam = b.node(json!({ "name": "Cam", "extras": {
        "follow_path": { "path": "Rail", "duration": 2, "speed": speed } } }));
    b.scene(&[rail, cam]);
    b
}

const CURVE: &str = "[[0, 0], [0.5, 0.25], [1, 1]]";

/// `extras.follow_path.speed: "table:../curve.json"` read a table outside the folder. Now a
/// table named in a glTF follows the rule of its URIs; inside the folder it is read.
#[test]
fn speed_table_named_in_a_gltf_was_read_outside_its_folder() {
    let dir = scratch("trust_table_gltf");
    let root = dir.join("root");
    std::fs::create_dir_all(&root).unwrap();
    std::fs::write(dir.join("curve.json"), CURVE).unwrap();
    follower("table:../curve.json").write_embedded(&root.join("rail.gltf"));
    let out = out_dir("trust_table_gltf");
    let r = cli(&["bake", s(&root), "--out-dir", s(&out)], None);
    assert_refused(
        &r,
        "rail.gltf",
        &[
            "extras.follow_path",
            "speed table '../curve.json'",
            "outside the input root",
        ],
    );
    assert!(!out.join("rail.gltf").exists());

    std::fs::write(root.join("curve.json"), CURVE).unwrap();
    follower("table:curve.json").write_embedded(&root.join("rail.gltf"));
    let r = cli(&["bake", s(&root), "--out-dir", s(&out), "-q"], None);
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(out.join("rail.gltf").is_file());
}

/// `speed = "table:../curve.json"` in an `arcbake.toml` read a table outside the folder. Now
/// the config is refused, naming itself and the table.
#[test]
fn speed_table_named_in_a_toml_was_read_outside_its_folder() {
    let (dir, root) = climbing("trust_table_toml", "scene.bin");
    std::fs::write(root.join("scene.bin"), mover().bin).unwrap();
    std::fs::write(dir.join("curve.json"), CURVE).unwrap();
    std::fs::write(
        root.join("arcbake.toml"),
        "speed = \"table:../curve.json\"\n",
    )
    .unwrap();
    let out = dir.join("out");
    let r = cli(&["bake", s(&root), "--out-dir", s(&out)], None);
    assert_usage(
        &r,
        "arcbake.toml",
        &["speed table", "curve.json", "outside the input root"],
    );
    assert!(!out.exists());
}

/// Error messages about a speed table quoted its numbers, so a table that is not really a
/// table could leak into logs. Now they name the file and key indices, never a line of it.
#[test]
fn speed_table_contents_were_echoed_in_errors() {
    let (dir, root) = climbing("trust_table_echo", "scene.bin");
    std::fs::write(root.join("scene.bin"), mover().bin).unwrap();
    let tables = [
        "root:x:0:0:root:/root:/bin/bash\nAWS_SECRET=hunter2hunter2\n",
        "[\n[0, 0],\n[0.731337, 0.420042],\n[0.137731, 0.987987],\n[1, 1]\n]\n",
        "[\n[0, 0],\n[0.5, 0.777001],\n[0.6, 0.333001],\n[1, 1]\n]\n",
        "[\n[0, 0.252525],\n[1, 0.757575]\n]\n",
        "[[0, 0], [1, 1], \"hunter2hunter2\"]\n",
    ];
    for (i, text) in tables.iter().enumerate() {
        let table = dir.join(format!("t{i}.json"));
        std::fs::write(&table, text).unwrap();
        let out = dir.join("out.glb");
        let spec = format!("table:{}", s(&table));
        let r = cli(
            &[
                "bake",
                s(&root.join("scene.gltf")),
                "-o",
                s(&out),
                "--speed",
                &spec,
            ],
            None,
        );
        assert_usage(&r, &format!("t{i}.json"), &["speed table"]);
        for line in text.lines().map(str::trim).filter(|l| l.len() > 2) {
            assert!(!r.stderr.contains(line), "quotes {line:?}: {}", r.stderr);
        }
        for word in ["hunter2", "731337", "420042", "777001", "333001", "252525"] {
            assert!(!r.stderr.contains(word), "quotes {word:?}: {}", r.stderr);
        }
        assert!(!out.exists());
    }
}

/// `inspect`, `check` and `plot` read a file's buffers too, and read them from anywhere. Now
/// the same rule applies to them.
#[test]
fn inspect_check_and_plot_read_outside_the_root_too() {
    let (_dir, root) = climbing("trust_other_commands", "../secret.bin");
    let r = cli(&["inspect", "scene.gltf"], Some(&root));
    assert_refused(&r, "scene.gltf", &["URI \"../secret.bin\"", "outside"]);
    let r = cli(&["check", s(&root)], None);
    assert_refused(&r, "scene.gltf", &["URI \"../secret.bin\"", "outside"]);
    let r = cli(&["plot", "scene.gltf", "-o", "plot.png"], Some(&root));
    assert_refused(&r, "scene.gltf", &["URI \"../secret.bin\"", "outside"]);
    assert!(!root.join("plot.png").exists());
    let r = cli(
        &["inspect", "scene.gltf", "--allow-outside", ".."],
        Some(&root),
    );
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(r.stdout.contains("Box"), "{}", r.stdout);
}

/// A FIFO given as the input blocked `inspect` forever, and `bake` and `check` called it "no
/// such file or folder". Now every command refuses it at once, saying what it is.
#[test]
fn fifo_input_blocked_forever() {
    let dir = scratch("trust_fifo_input");
    let fifo = dir.join("x.glb");
    mkfifo(&fifo);
    let out = dir.join("out.glb");
    let r = cli(&["bake", s(&fifo), "-o", s(&out)], None);
    assert_refused(&r, "x.glb", &["is a FIFO"]);
    assert!(!out.exists());
    let r = cli(&["inspect", s(&fifo)], None);
    assert_refused(&r, "x.glb", &["is a FIFO"]);
    let r = cli(&["check", s(&fifo)], None);
    assert_refused(&r, "x.glb", &["is a FIFO"]);
}

/// A Unix socket given as the input was called "no such file or folder". Now it is refused as
/// what it is.
#[test]
fn socket_input_was_called_missing() {
    let dir = scratch("trust_socket_input");
    let sock = dir.join("s.glb");
    let _listener = std::os::unix::net::UnixListener::bind(&sock).unwrap();
    let out = dir.join("out.glb");
    let r = cli(&["bake", s(&sock), "-o", s(&out)], None);
    assert_refused(&r, "s.glb", &["is a socket"]);
    assert!(!out.exists());
}

/// A buffer URI naming a FIFO blocked forever. Now it is refused at once.
#[test]
fn fifo_buffer_blocked_forever() {
    let (dir, root) = climbing("trust_fifo_buffer", "pipe.bin");
    mkfifo(&root.join("pipe.bin"));
    let out = dir.join("out.glb");
    let r = cli(&["bake", s(&root.join("scene.gltf")), "-o", s(&out)], None);
    assert_refused(&r, "scene.gltf", &["buffer 0", "pipe.bin", "is a FIFO"]);
    assert!(!out.exists());
}

/// An image URI naming a FIFO passed (images are not read, but whatever reads the output
/// next would block). Now it is refused at load, without opening it.
#[test]
fn fifo_image_was_accepted() {
    let dir = scratch("trust_fifo_image");
    let mut b = mover();
    b.push("images", json!({ "uri": "tex.png" }));
    b.write_glb(&dir.join("scene.glb"));
    mkfifo(&dir.join("tex.png"));
    let out = dir.join("out.glb");
    let r = cli(&["bake", s(&dir.join("scene.glb")), "-o", s(&out)], None);
    assert_refused(&r, "scene.glb", &["image 0", "tex.png", "is a FIFO"]);
    assert!(!out.exists());
}

/// `--speed table:FIFO`, a FIFO named by a glTF's `follow_path.speed`, and a FIFO as
/// `--config` or as the `arcbake.toml` of a folder blocked forever (the last one was silently
/// skipped). Now each is refused at once.
#[test]
fn fifo_speed_table_and_config_blocked_forever() {
    let (dir, root) = climbing("trust_fifo_table", "scene.bin");
    std::fs::write(root.join("scene.bin"), mover().bin).unwrap();
    let pipe = dir.join("pipe.json");
    mkfifo(&pipe);
    let out = dir.join("out.glb");
    let spec = format!("table:{}", s(&pipe));
    let input = root.join("scene.gltf");
    let r = cli(&["bake", s(&input), "-o", s(&out), "--speed", &spec], None);
    assert_usage(&r, "pipe.json", &["speed table", "is a FIFO"]);

    mkfifo(&root.join("curve.json"));
    follower("table:curve.json").write_embedded(&root.join("rail.gltf"));
    let rail = root.join("rail.gltf");
    let r = cli(&["bake", s(&rail), "-o", s(&out)], None);
    assert_refused(&r, "rail.gltf", &["speed table", "curve.json", "is a FIFO"]);
    std::fs::remove_file(&rail).unwrap();

    let r = cli(
        &["bake", s(&input), "-o", s(&out), "--config", s(&pipe)],
        None,
    );
    assert_refused(&r, "pipe.json", &["is a FIFO"]);
    mkfifo(&root.join("arcbake.toml"));
    let r = cli(&["bake", s(&root), "--out-dir", s(&dir.join("tree"))], None);
    assert_refused(&r, "arcbake.toml", &["is a FIFO"]);
    assert!(!out.exists() && !dir.join("tree").exists());
}

/// `/dev/zero` as the input, as a buffer (with its folder allowed) or as a speed table read
/// until memory ran out. Now it is refused at once as a character device.
#[test]
fn dev_zero_read_until_memory_ran_out() {
    let dir = scratch("trust_dev_zero");
    let out = dir.join("out.glb");
    let r = cli(&["bake", "/dev/zero", "-o", s(&out)], None);
    assert_refused(&r, "/dev/zero", &["is a character device"]);

    let b = mover();
    write_with_uri(&b, &dir.join("zero.gltf"), "/dev/zero");
    let input = dir.join("zero.gltf");
    let r = cli(
        &["bake", s(&input), "-o", s(&out), "--allow-outside", "/dev"],
        None,
    );
    assert_refused(&r, "zero.gltf", &["buffer 0", "is a character device"]);

    std::fs::write(dir.join("zero.bin"), &b.bin).unwrap();
    write_with_uri(&b, &input, "zero.bin");
    let r = cli(
        &[
            "bake",
            s(&input),
            "-o",
            s(&out),
            "--speed",
            "table:/dev/zero",
        ],
        None,
    );
    assert_usage(&r, "/dev/zero", &["speed table", "is a character device"]);
    assert!(!out.exists());
}

/// A FIFO named `x.glb` in a folder hung the whole batch. Now it is one failed file: its
/// `error:` line, exit 1, and the other files baked.
#[test]
fn fifo_in_a_folder_walk_hung_the_batch() {
    let dir = scratch("trust_fifo_walk");
    let root = dir.join("root");
    std::fs::create_dir_all(&root).unwrap();
    mover().write_glb(&root.join("a.glb"));
    mkfifo(&root.join("x.glb"));
    let out = out_dir("trust_fifo_walk");
    let r = cli(&["bake", s(&root), "--out-dir", s(&out)], None);
    assert_refused(&r, "x.glb", &["is a FIFO"]);
    assert!(
        r.stderr
            .contains("2 files: 1 baked, 0 skipped (unchanged), 1 failed"),
        "{}",
        r.stderr
    );
    assert!(out.join("a.glb").is_file());
    assert!(!out.join("x.glb").exists());
}

/// The bytes this thread has read through `read(2)` so far (Linux), to see how much a load
/// reads.
fn bytes_read_by_this_thread() -> Option<u64> {
    let io = std::fs::read_to_string("/proc/thread-self/io").ok()?;
    io.lines()
        .find_map(|l| l.strip_prefix("rchar: "))?
        .trim()
        .parse()
        .ok()
}

/// A 3 GiB sidecar behind `byteLength` of a few bytes was read in full (3 GiB of memory). Now
/// only `byteLength` bytes are read, and a `warning:` line and a note in the report say the
/// file is longer.
#[test]
fn sparse_sidecar_was_read_in_full() {
    let dir = scratch("trust_sparse");
    let b = mover();
    let bin = dir.join("big.bin");
    std::fs::write(&bin, &b.bin).unwrap();
    let big = 3u64 << 30;
    std::fs::File::options()
        .write(true)
        .open(&bin)
        .unwrap()
        .set_len(big)
        .unwrap();
    let input = dir.join("big.gltf");
    write_with_uri(&b, &input, "big.bin");
    let out = out_dir("trust_sparse").join("big.glb");
    let report = dir.join("report.json");
    let r = cli(
        &["bake", s(&input), "-o", s(&out), "--report", s(&report)],
        None,
    );
    assert_eq!(r.code, 0, "{}", r.stderr);
    let warning = format!("has {big} bytes, more than the {}", b.bin.len());
    assert!(
        r.stderr
            .lines()
            .any(|l| l.starts_with("warning: ") && l.contains(&warning)),
        "{}",
        r.stderr
    );
    let notes = file_report(&report)["notes"].clone();
    assert!(
        notes
            .as_array()
            .unwrap()
            .iter()
            .any(|n| n.as_str().unwrap().contains(&warning)),
        "{notes}"
    );
    assert!(std::fs::metadata(&out).unwrap().len() < 1 << 20);

    if let Some(before) = bytes_read_by_this_thread() {
        let asset = arcbake::load(&input).unwrap();
        let read = bytes_read_by_this_thread().unwrap() - before;
        assert!(read < 1 << 20, "read {read} bytes");
        assert_eq!(asset.notes().len(), 1);
    }
    std::fs::remove_file(&bin).unwrap();
}

/// A file named by several buffers was read once per buffer. Now it is read once, up to the
/// longest `byteLength`, and the buffers share its bytes.
#[test]
fn one_file_for_several_buffers_was_read_each_time() {
    let Some(_) = bytes_read_by_this_thread() else {
        eprintln!("NOTE: no /proc/thread-self/io; skipping the read count");
        return;
    };
    let dir = scratch("trust_shared_file");
    let mut b = mover();
    let size = 4 << 20;
    b.bin.resize(size, 0);
    std::fs::write(dir.join("shared.bin"), &b.bin).unwrap();
    let mut doc = b.doc.clone();
    let buffers: Vec<Value> = (0..4)
        .map(|i| json!({ "byteLength": size - i * 1024, "uri": "shared.bin" }))
        .collect();
    doc["buffers"] = Value::Array(buffers);
    let input = dir.join("shared.gltf");
    std::fs::write(&input, doc.to_string()).unwrap();
    let before = bytes_read_by_this_thread().unwrap();
    let asset = arcbake::load(&input).unwrap();
    let read = bytes_read_by_this_thread().unwrap() - before;
    assert!(
        read < 2 * size as u64,
        "read {read} bytes for one file of {size}"
    );
    for i in 0..4 {
        assert_eq!(asset.buffer_bytes(i).unwrap(), b.bin[..size - i * 1024]);
    }
    assert!(asset.notes().is_empty(), "{:?}", asset.notes());
}

/// A symbolic link from a folder to itself made the walk descend until the path was too long.
/// Now every folder is walked once, and the file in it is baked once.
#[test]
fn symlink_loop_in_a_walk_never_ended() {
    let dir = scratch("trust_walk_loop");
    let root = dir.join("root");
    std::fs::create_dir_all(root.join("sub")).unwrap();
    mover().write_glb(&root.join("sub/a.glb"));
    std::os::unix::fs::symlink("..", root.join("sub/up")).unwrap();
    std::os::unix::fs::symlink(".", root.join("loop")).unwrap();
    let out = out_dir("trust_walk_loop");
    let report = dir.join("report.json");
    let r = cli(
        &[
            "bake",
            s(&root),
            "--out-dir",
            s(&out),
            "--report",
            s(&report),
        ],
        None,
    );
    assert_eq!(r.code, 0, "{}", r.stderr);
    let v: Value = serde_json::from_str(&std::fs::read_to_string(&report).unwrap()).unwrap();
    assert_eq!(v["totals"]["files"], 1, "{v}");
    assert!(out.join("sub/a.glb").is_file());
}

/// A file reachable by two paths (its folder and a symbolic link to it) was baked twice. Now
/// the walk follows the link to a folder it has not seen only, and each real file is baked
/// once.
#[test]
fn file_reachable_by_two_paths_was_baked_twice() {
    let dir = scratch("trust_walk_alias");
    let root = dir.join("root");
    std::fs::create_dir_all(root.join("real")).unwrap();
    mover().write_glb(&root.join("real/a.glb"));
    std::os::unix::fs::symlink("real", root.join("alias")).unwrap();
    std::os::unix::fs::symlink("a.glb", root.join("real/b.glb")).unwrap();
    let out = out_dir("trust_walk_alias");
    let report = dir.join("report.json");
    let r = cli(
        &[
            "bake",
            s(&root),
            "--out-dir",
            s(&out),
            "--report",
            s(&report),
        ],
        None,
    );
    assert_eq!(r.code, 0, "{}", r.stderr);
    let v: Value = serde_json::from_str(&std::fs::read_to_string(&report).unwrap()).unwrap();
    let inputs: Vec<&str> = v["files"]
        .as_array()
        .unwrap()
        .iter()
        .map(|f| f["input"].as_str().unwrap())
        .collect();
    assert_eq!(inputs.len(), 1, "{inputs:?}");
    assert!(inputs[0].ends_with("a.glb"), "{inputs:?}");
}
