//! Bounded work and memory, collapsed outputs and messages: one test per way a small hostile
//! file used to make a bake slow, exhaust memory, report nonsense as baked or print a
//! misleading line, named after what broke.

#[path = "../support/hostile.rs"]
mod hostile;

use std::path::Path;

use serde_json::Value;

use crate::util::{file_report, out_dir, run, run_ok, scratch};

/// Bakes `input` to `out` with `--report`, asserting success, and returns the file's report.
fn bake_report(input: &Path, out: &Path, extra: &[&str]) -> Value {
    let report = out.with_extension("json");
    let mut args = vec![
        "bake",
        input.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "-q",
        "--report",
        report.to_str().unwrap(),
    ];
    args.extend(extra);
    run_ok(&args);
    file_report(&report)
}

/// A chain of 300,000 nodes (each the only child of the one before, 14 MB) with a rail at the
/// bottom took 110 s to bake: the cycle check walked every node's whole ancestry, and each world
/// matrix its own. The checks and world matrices now take one pass from the roots down (1.2 s
/// for 300,000 nodes in a release build; `cargo bench --bench large`). Here a chain of 30,000,
/// whose mover must land where the composed transforms put the rail. (The output is not left
/// for the glTF-Validator, which walks the hierarchy recursively and overflows its stack.)
#[test]
fn deep_node_chain_is_checked_in_linear_time() {
    let depth = 30_000;
    let dir = scratch("limits_chain");
    let input = dir.join("chain.glb");
    hostile::node_chain(depth).write_glb(&input);
    let out = dir.join("baked.glb");
    let v = bake_report(&input, &out, &[]);
    assert_eq!(v["follow"][0]["status"], "baked", "{:#}", v["follow"]);
    assert_eq!(v["follow"][0]["mover"], depth + 1);
    let baked = arcbake::load(&out).unwrap();
    let channel = baked
        .channels()
        .unwrap()
        .pop()
        .expect("the mover's channel");
    let track = baked.track(&channel).unwrap();
    // The rail is (depth − 1) × 0.001 further along x than the mover's parent, the first node.
    let x = track.values()[0].x;
    assert!(
        (f64::from(x) - (depth - 1) as f64 * 0.001).abs() < 1e-3,
        "the mover starts at x = {x}"
    );
}

/// Runs `arcbake ARGS` that must fail on `input`: exit 1, exactly one line starting with
/// `error: ` and it names the file, no panic, `out` not written, the input unchanged.
fn refused(input: &Path, out: &Path, args: &[&str]) -> String {
    let before = std::fs::read(input).unwrap();
    let r = run(args);
    assert_eq!(r.code, 1, "{args:?}: {}", r.stderr);
    let errors: Vec<&str> = r
        .stderr
        .lines()
        .filter(|l| l.starts_with("error: "))
        .collect();
    assert_eq!(errors.len(), 1, "one error line: {}", r.stderr);
    let name = input.file_name().unwrap().to_string_lossy();
    assert!(
        errors[0].contains(name.as_ref()),
        "names the file: {}",
        errors[0]
    );
    assert!(!r.stderr.contains("panicked"), "{}", r.stderr);
    assert!(!out.exists(), "{} was written", out.display());
    assert_eq!(std::fs::read(input).unwrap(), before, "the input changed");
    errors[0].to_string()
}

/// The samplers of an animation, as `(input, output)` accessor pairs.
fn sampler_accessors(doc: &Value) -> Vec<(u64, u64)> {
    doc["animations"]
        .as_array()
        .into_iter()
        .flatten()
        .flat_map(|a| a["samplers"].as_array().into_iter().flatten())
        .map(|s| (s["input"].as_u64().unwrap(), s["output"].as_u64().unwrap()))
        .collect()
}

/// 201 samplers over one 1,000,000-key time accessor and one output accessor decoded the
/// accessors and resampled the motion once per sampler, and held 201 results: 54 s and 7.2 GB
/// (an allocation failure at 3.5 GB on a smaller machine). Accessors are now decoded once per
/// bake and identical samplers (same accessors and interpolation) resampled once, every sampler
/// written with the one result: 0.5 s and 464 MB for that file (`cargo bench --bench large`).
/// Here 201 × 20,000 keys: one pair of new accessors serves every sampler.
#[test]
fn samplers_sharing_accessors_are_decoded_and_baked_once() {
    let dir = scratch("limits_shared");
    let input = dir.join("shared.glb");
    hostile::shared_accessors(20_000, 201).write_glb(&input);
    let out = out_dir("limits_shared").join("shared.glb");
    let v = bake_report(&input, &out, &[]);
    assert_eq!(v["totals"]["baked"], 201);
    let keys = v["channels"][0]["keys_out"].as_u64().unwrap();
    for c in v["channels"].as_array().unwrap() {
        assert_eq!(c["status"], "baked");
        assert_eq!(c["keys_out"], keys, "every channel has the one result");
    }
    let baked = arcbake::load(&out).unwrap();
    let pairs = sampler_accessors(&baked.json());
    assert_eq!(pairs.len(), 201);
    assert!(
        pairs.iter().all(|p| *p == pairs[0]),
        "one result: {pairs:?}"
    );
    // The new data is there once: 16 bytes a LINEAR key.
    let bytes = baked.json()["buffers"][0]["byteLength"].as_u64().unwrap();
    assert!(bytes < keys * 16 + 1024, "{bytes} bytes for {keys} keys");
    let source = arcbake::load(&input).unwrap();
    let channels = baked.channels().unwrap();
    let first = source.track(&source.channels().unwrap()[0]).unwrap();
    let track = baked.track(&channels[200]).unwrap();
    assert_eq!((track.start(), track.end()), (first.start(), first.end()));
}

/// 200 movers along a spline for 33,000 s each (a 16 kB file) asked for 200 million keys: the
/// bake ran for 73 s at 6.2 GB (and aborted on a failed allocation at 3.5 GB on a smaller
/// machine). The bake now bounds what it
/// can write from the durations, key rate and path keys before it resamples anything, and
/// refuses the file: the bound, the limit and the largest part are in the message.
#[test]
fn long_motions_are_refused_before_any_resampling() {
    let dir = scratch("limits_movers");
    let input = dir.join("movers.glb");
    hostile::long_movers(200, 33_000.0).write_glb(&input);
    let out = dir.join("out.glb");
    let args = ["bake", input.to_str().unwrap(), "-o", out.to_str().unwrap()];
    let line = refused(&input, &out, &args);
    assert!(
        line.contains("could need up to 5.9 GiB for its new animation data")
            && line.contains("more than the limit of 4.0 GiB (--max-output)")
            && line.contains("node 1 (\"m0\") following node 0 (\"Rail\")"),
        "{line}"
    );
}

/// Nothing bounded the output: now `--max-output SIZE` (and `max-output` in arcbake.toml) set
/// the limit, in binary or decimal units or bytes, and a size that does not parse is a usage
/// error.
#[test]
fn max_output_flag_and_config_key_set_the_limit() {
    let dir = scratch("limits_max_output");
    let input = dir.join("move.glb");
    // 10 s at 30 fps: at most 304 keys of 16 bytes, under 5 kB.
    hostile::one_channel(&[0.0, 10.0], &[[0.0, 0.0, 0.0], [1.0, 0.0, 0.0]]).write_glb(&input);
    let out = dir.join("out.glb");
    let (i, o) = (input.to_str().unwrap(), out.to_str().unwrap());
    let line = refused(&input, &out, &["bake", i, "-o", o, "--max-output", "1KiB"]);
    assert!(
        line.contains("more than the limit of 1.0 KiB")
            && line.contains("animation 0 (\"Move\") channel 0: up to 304 keys"),
        "{line}"
    );
    std::fs::write(dir.join("arcbake.toml"), "max-output = 4000\n").unwrap();
    let line = refused(&input, &out, &["bake", i, "-o", o]);
    assert!(line.contains("more than the limit of 3.9 KiB"), "{line}");
    std::fs::write(dir.join("arcbake.toml"), "max-output = \"1MB\"\n").unwrap();
    let ok = out_dir("limits_max_output").join("move.glb");
    let v = bake_report(&input, &ok, &[]);
    assert_eq!(v["channels"][0]["status"], "baked");
    assert_eq!(v["options"]["max-output"], "1000000");
    let r = run(["bake", i, "-o", o, "--max-output", "4 parsecs"]);
    assert_eq!(r.code, 2, "{}", r.stderr);
    assert!(
        r.stderr.contains("expected a size such as 4GiB"),
        "{}",
        r.stderr
    );
}

/// `--max-output` bounded the keys of baked channels but not those of the channels re-timed by
/// a baked node's warp: a file of many followers could write far more than the limit. The bound
/// now counts them (four times their keys and their driver's source keys, plus 1,024), naming a
/// re-timed channel; `--retime none` leaves them as they are and the bake passes.
#[test]
fn retimed_channels_count_against_the_output_limit() {
    let dir = scratch("limits_retimed");
    let input = dir.join("followers.glb");
    // One driver of 2 keys, at most 304 new keys (16 bytes each, under 5 kB); 50 followers of
    // 2 keys, each of at most 4 × (2 + 2) + 1,024 = 1,040 keys of 20 bytes (21 kB each, 1 MB in
    // all).
    hostile::many_followers(50).write_glb(&input);
    let out = dir.join("out.glb");
    let (i, o) = (input.to_str().unwrap(), out.to_str().unwrap());
    let line = refused(&input, &out, &["bake", i, "-o", o, "--max-output", "1MB"]);
    assert!(
        line.contains("could need up to 1020.4 KiB")
            && line.contains("more than the limit of 976.6 KiB")
            && line.contains("(re-timed): up to 1040 keys"),
        "{line}"
    );
    let ok = out_dir("limits_retimed");
    let v = bake_report(
        &input,
        &ok.join("none.glb"),
        &["--max-output", "1MB", "--retime", "none"],
    );
    assert_eq!(v["channels"][0]["status"], "baked");
    let v = bake_report(&input, &ok.join("subtree.glb"), &["--max-output", "2MB"]);
    assert_eq!(v["channels"][1]["status"], "retimed");
}

/// The re-timed bound counted a follower's own keys only (four times them, plus 4,096), but its
/// warp bends at every key of the driver, and each bend is a key: a 2-key follower of a
/// 6,000-key driver writes about 6,000 keys, past that bound, so the limit did not hold. The
/// bound a refusal names for a re-timed channel now covers the keys the bake writes for it.
#[test]
fn the_retimed_bound_covers_a_driver_of_many_keys() {
    let dir = scratch("limits_retimed_driver");
    let input = dir.join("driver.glb");
    hostile::follower_of_many_keys(6000).write_glb(&input);
    let out = dir.join("out.glb");
    let (i, o) = (input.to_str().unwrap(), out.to_str().unwrap());
    let line = refused(&input, &out, &["bake", i, "-o", o, "--max-output", "1kB"]);
    let bound: usize = line
        .split("(re-timed): up to ")
        .nth(1)
        .and_then(|rest| rest.split(' ').next())
        .and_then(|n| n.parse().ok())
        .unwrap_or_else(|| panic!("a re-timed channel is the largest part: {line}"));
    let ok = out_dir("limits_retimed_driver");
    let v = bake_report(&input, &ok.join("out.glb"), &[]);
    let kid = &v["channels"][1];
    assert_eq!(kid["status"], "retimed", "{kid}");
    let written = kid["keys_out"].as_u64().unwrap() as usize;
    assert!(written > 4 * 2 + 4096, "{written} keys written");
    assert!(written <= bound, "{written} keys written, bound {bound}");
}

/// 2,000 channels over accessors without buffer views (all zeros, 300,000 keys each, in a
/// 0.5 MB file) expanded 2.4 billion zeros and built an arc-length table over each: 110 s. All
/// accessors without buffer views that a bake (or `inspect`, `check`) reads may now together
/// expand to what the file can justify (4 values a byte): the file is refused at once, naming
/// the accessor. The same holds for the line meshes of 2,000 spline nodes.
#[test]
fn accessors_without_buffer_views_are_bounded_in_all() {
    let dir = scratch("limits_viewless");
    let input = dir.join("zeros.glb");
    hostile::viewless_channels(2000, 300_000).write_glb(&input);
    let out = dir.join("out.glb");
    let args = ["bake", input.to_str().unwrap(), "-o", out.to_str().unwrap()];
    let line = refused(&input, &out, &args);
    assert!(
        line.contains("without a bufferView would need 300000 values")
            && line.contains("more than the file can justify"),
        "{line}"
    );
    // Line meshes of spline nodes are read under the same bound, by inspect too.
    let lines = dir.join("lines.glb");
    hostile::viewless_line_meshes(2000, 100_000).write_glb(&lines);
    let line = refused(&lines, &out, &["inspect", lines.to_str().unwrap()]);
    assert!(
        line.contains("line mesh data") && line.contains("more than the file can justify"),
        "{line}"
    );
}

/// Still channels (here 2,000 over small accessors without buffer views) each built a path and
/// an arc-length table before they were found to have zero length. Still and instant tracks are
/// now told from their keys alone; the moving channel beside them is baked.
#[test]
fn many_still_channels_are_skipped_from_their_keys() {
    let dir = scratch("limits_still");
    let input = dir.join("still.glb");
    hostile::viewless_channels(2000, 100).write_glb(&input);
    let out = out_dir("limits_still").join("still.glb");
    let v = bake_report(&input, &out, &[]);
    let channels = v["channels"].as_array().unwrap();
    assert_eq!(channels[0]["status"], "baked");
    assert_eq!(channels.len(), 2001);
    assert!(
        channels[1..].iter().all(|c| c["reason"] == "zero-length"),
        "{:#}",
        channels[1]
    );
}

/// Keys a subnormal `f32` apart (0, 1e-45, 3e-45 s) were resampled into a single key and the
/// channel reported as baked. A motion shorter than 1e-3 of a frame is now skipped as
/// `collapsed` (it is the file's data), and left exactly as it was.
#[test]
fn subnormal_key_times_are_skipped_not_baked_to_one_key() {
    let dir = scratch("limits_subnormal");
    let input = dir.join("tiny.glb");
    let points = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 1.0, 0.0]];
    hostile::one_channel(&[0.0, 1e-45, 3e-45], &points).write_glb(&input);
    let out = out_dir("limits_subnormal").join("tiny.glb");
    let v = bake_report(&input, &out, &[]);
    let c = &v["channels"][0];
    assert_eq!(
        (&c["status"], &c["reason"]),
        (&"skipped".into(), &"collapsed".into())
    );
    assert!(
        c["message"].as_str().unwrap().contains("collapse into one"),
        "{c:#}"
    );
    let (a, b) = (arcbake::load(&input).unwrap(), arcbake::load(&out).unwrap());
    let (ca, cb) = (&a.channels().unwrap()[0], &b.channels().unwrap()[0]);
    assert_eq!(a.channel_data(ca).unwrap(), b.channel_data(cb).unwrap());
}

/// A mover whose `extras.follow_path` asks for 1e-30 s was written as one key at time 0 and
/// reported as followed. It is now skipped with the reason `collapsed` and a `warning:` line
/// that names the file; the file's other content is baked.
#[test]
fn tiny_mover_duration_in_the_file_is_skipped_with_a_reason() {
    let dir = scratch("limits_tiny_mover");
    let input = dir.join("rail.glb");
    hostile::long_movers(1, 1e-30).write_glb(&input);
    let out = out_dir("limits_tiny_mover").join("rail.glb");
    let report = out.with_extension("json");
    let (i, o, rp) = (
        input.to_str().unwrap(),
        out.to_str().unwrap(),
        report.to_str().unwrap(),
    );
    let r = run_ok(["bake", i, "-o", o, "--report", rp]);
    let warning = format!("warning: {i}: m0 cannot follow Rail: the motion lasts less than 1e-3");
    assert!(r.stderr.contains(&warning), "{}", r.stderr);
    let v = file_report(&report);
    assert_eq!(v["follow"][0]["status"], "skipped");
    assert_eq!(v["follow"][0]["reason"], "collapsed");
    assert!(
        arcbake::load(&out)
            .unwrap()
            .json()
            .get("animations")
            .is_none()
    );
}

/// `--duration 1e-30` (or a velocity that makes the motion as short) baked every channel to a
/// single key and reported success. When the user's own option collapses a motion the file is
/// now refused: exit 1, an `error:` line naming the file and the option, nothing written.
#[test]
fn duration_option_that_collapses_the_motion_is_refused() {
    let dir = scratch("limits_duration");
    let channel = dir.join("move.glb");
    let points = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 1.0, 0.0]];
    hostile::one_channel(&[0.0, 1.0, 2.0], &points).write_glb(&channel);
    let movers = dir.join("rail.glb");
    hostile::long_movers(1, 8.0).write_glb(&movers);
    let out = dir.join("out.glb");
    let o = out.to_str().unwrap();
    for (input, flag, value, asked) in [
        (
            &channel,
            "--duration",
            "1e-30",
            "the duration asked for (1e-30 s)",
        ),
        (
            &channel,
            "--velocity",
            "1e30",
            "the velocity asked for (1e30 units/s)",
        ),
        (
            &movers,
            "--duration",
            "1e-30",
            "the duration asked for (1e-30 s)",
        ),
    ] {
        let i = input.to_str().unwrap();
        let line = refused(input, &out, &["bake", i, "-o", o, flag, value]);
        assert!(
            line.contains(asked) && line.contains("would collapse into one"),
            "{line}"
        );
    }
}

/// A spline whose points are near the end of the f64 range (1e300) has an infinite or NaN
/// length, and the mover was skipped because "the path has zero length". It is now skipped as
/// `length-overflow`, which says what happened.
#[test]
fn overflowed_path_is_not_called_zero_length() {
    let dir = scratch("limits_overflow");
    let input = dir.join("far.glb");
    let mut b = hostile::long_movers(1, 2.0);
    b.doc["nodes"][0]["extras"]["path"]["points"] =
        serde_json::json!([[0, 0, 0], [1e300, 0, 0], [1e300, 1e300, 0]]);
    b.write_glb(&input);
    let out = out_dir("limits_overflow").join("far.glb");
    let v = bake_report(&input, &out, &[]);
    let f = &v["follow"][0];
    assert_eq!(
        (&f["status"], &f["reason"]),
        (&"skipped".into(), &"length-overflow".into())
    );
    let message = f["message"].as_str().unwrap();
    assert!(!message.contains("zero length"), "{message}");
    assert!(message.contains("overflows"), "{message}");
}

/// A file named `bad\nerror: forged.glb` printed its name raw, so its one error made two
/// `error:` lines, the second one forged. Every `error:` and `warning:` line of bake, check,
/// inspect and plot now shows names with control characters escaped (`\n`).
#[test]
fn newline_in_a_file_name_cannot_forge_an_error_line() {
    let dir = scratch("limits_newline");
    let broken = dir.join("bad\nerror: forged.glb");
    std::fs::write(&broken, b"glTF").unwrap();
    let b = broken.to_str().unwrap();
    let shown = "bad\\nerror: forged.glb";
    let out = dir.join("out.glb");
    let png = dir.join("p.png");
    let tree = scratch("limits_newline_tree").join("o");
    let (o, d, t, p) = (
        out.to_str().unwrap(),
        dir.to_str().unwrap(),
        tree.to_str().unwrap(),
        png.to_str().unwrap(),
    );
    let commands: [Vec<&str>; 5] = [
        vec!["bake", b, "-o", o],
        vec!["bake", d, "--out-dir", t],
        vec!["check", b],
        vec!["inspect", b],
        vec!["plot", b, "-o", p],
    ];
    for args in commands {
        let r = run(&args);
        assert_eq!(r.code, 1, "{args:?}: {}", r.stderr);
        let errors: Vec<&str> = r
            .stderr
            .lines()
            .filter(|l| l.starts_with("error:"))
            .collect();
        assert_eq!(errors.len(), 1, "{args:?}: {}", r.stderr);
        assert!(errors[0].contains(shown), "{args:?}: {}", errors[0]);
    }
    // A warning names the file the same way.
    let named = dir.join("rail\nerror: x.glb");
    hostile::long_movers(1, 1e-30).write_glb(&named);
    let r = run_ok(["bake", named.to_str().unwrap(), "-o", out.to_str().unwrap()]);
    assert!(
        !r.stderr.lines().any(|l| l.starts_with("error:")),
        "{}",
        r.stderr
    );
    assert!(
        r.stderr
            .lines()
            .any(|l| l.starts_with("warning: ") && l.contains("rail\\nerror: x.glb: m0")),
        "{}",
        r.stderr
    );
}

/// `bake m.glb -o m.glb-out.glb`, where that output is a folder, printed
/// `error: …/m.glb-out.glb: the output is a folder`: the input's name was left out because it
/// occurs inside the message. The line now starts with the input, then the file the message is
/// about.
#[test]
fn input_name_is_kept_when_the_message_contains_it() {
    let dir = scratch("limits_input_name");
    let input = dir.join("m.glb");
    hostile::one_channel(&[0.0, 1.0], &[[0.0, 0.0, 0.0], [1.0, 0.0, 0.0]]).write_glb(&input);
    let out = dir.join("m.glb-out.glb");
    std::fs::create_dir(&out).unwrap();
    let (i, o) = (input.to_str().unwrap(), out.to_str().unwrap());
    let r = run(["bake", i, "-o", o]);
    assert_eq!(r.code, 1);
    let expected = format!("error: {i}: {o}: the output is a folder");
    assert!(r.stderr.lines().any(|l| l == expected), "{}", r.stderr);
    // The report keeps the error as the file it is about and what is wrong.
    let report = dir.join("r.json");
    run([
        "bake",
        i,
        "-o",
        o,
        "-q",
        "--report",
        report.to_str().unwrap(),
    ]);
    let v = file_report(&report);
    assert_eq!(v["error"], format!("{o}: the output is a folder"));
}

/// A time of 3e38 before 1e38 was reported with every digit of both (`300000000000000000…`),
/// `fps = -1e300` in arcbake.toml with 301 digits, and a path of length 2e39 with 40 digits
/// and six decimals. Numbers in messages are now short: `3e38`, `-1e300`, `2.141e39`.
#[test]
fn numbers_in_messages_are_short() {
    let dir = scratch("limits_numbers");
    let input = dir.join("late.glb");
    let points = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0]];
    hostile::one_channel(&[3e38, 1e38], &points).write_glb(&input);
    let out = dir.join("out.glb");
    let (i, o) = (input.to_str().unwrap(), out.to_str().unwrap());
    let line = refused(&input, &out, &["bake", i, "-o", o]);
    assert!(
        line.contains("key times decrease at key 1 (3e38 then 1e38)"),
        "{line}"
    );

    // A usage error about the config, not the input.
    std::fs::write(dir.join("arcbake.toml"), "fps = -1e300\n").unwrap();
    let r = run(["bake", i, "-o", o]);
    assert_eq!(r.code, 2, "{}", r.stderr);
    assert!(
        r.stderr
            .contains("arcbake.toml: line 1, column 7: fps must be positive, found -1e300"),
        "{}",
        r.stderr
    );
    assert!(!out.exists());
    std::fs::remove_file(dir.join("arcbake.toml")).unwrap();

    let far = dir.join("far.glb");
    let m = f32::MAX;
    hostile::one_channel(&[0.0, 1.0, 2.0], &[[-m, -m, -m], [m, m, m], [-m, m, -m]]).write_glb(&far);
    let r = run_ok(["bake", far.to_str().unwrap(), "-o", o, "-v"]);
    assert!(r.stderr.contains("length 2.141e39,"), "{}", r.stderr);
    assert!(r.stderr.lines().all(|l| l.len() < 200), "{}", r.stderr);
}

/// `--method uniform:65536` on a path of 5,000 keys built a chord table of 328 million entries
/// (5.2 GB) without a question. That table now counts against `--max-output` like the output,
/// and the message names it.
#[test]
fn uniform_chord_tables_count_against_the_limit() {
    let dir = scratch("limits_uniform");
    let input = dir.join("long.glb");
    let times: Vec<f32> = (0..5000).map(|i| i as f32 / 30.0).collect();
    let points: Vec<[f32; 3]> = (0..5000).map(|i| [i as f32, (i % 2) as f32, 0.0]).collect();
    hostile::one_channel(&times, &points).write_glb(&input);
    let out = dir.join("out.glb");
    let (i, o) = (input.to_str().unwrap(), out.to_str().unwrap());
    let line = refused(
        &input,
        &out,
        &["bake", i, "-o", o, "--method", "uniform:65536"],
    );
    assert!(
        line.contains("a uniform:65536 table of 327614465 entries"),
        "{line}"
    );
    let ok = out_dir("limits_uniform").join("long.glb");
    let v = bake_report(&input, &ok, &["--method", "uniform:4"]);
    assert_eq!(v["channels"][0]["status"], "baked");
}
