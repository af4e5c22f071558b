//! `--keys fit`: the fewest keys within `--tolerance` of the exact motion at every time, as a
//! user runs it on files: the report's achieved error and keys, the record, `check`, the
//! usage errors. The played output is measured here on its own against the exact motion along
//! the source path (arc length from a 1e-12 table) at 200 instants per key interval.

use std::path::{Path, PathBuf};

use arcbake::{ArclenTable, Method, SpeedCurve, Track};
use serde_json::{Value, json};

use crate::builder::Builder;
use crate::util::{file_report, out_dir, run, run_ok, samples, scratch};

/// An open uneven LINEAR polyline (a corner at each key) and a closed CUBICSPLINE loop with
/// uneven key times, in one file.
fn paths(test: &str) -> PathBuf {
    let mut b = Builder::new("arcbake keys tests");
    let open = b.node(json!({ "name": "Open" }));
    let closed = b.node(json!({ "name": "Closed" }));
    b.scene(&[open, closed]);
    let t_open = b.times(&[0.0, 0.3, 1.9, 2.4, 4.0]);
    let p_open = b.vec3s(&[
        [0.0, 0.0, 0.0],
        [3.0, 0.0, 0.0],
        [3.0, 1.0, 2.0],
        [0.5, 1.0, 2.5],
        [0.0, 0.0, 6.0],
    ]);
    let times = [0.0f32, 0.4, 1.7, 2.1, 3.4, 3.8, 5.1, 5.5];
    let n = times.len() - 1;
    let dtheta = std::f32::consts::TAU / n as f32;
    let mut outputs = Vec::new();
    for (i, _) in times.iter().enumerate() {
        let th = dtheta * i as f32;
        let dir = [-th.sin() * 2.0 * dtheta, 0.0, th.cos() * 2.0 * dtheta];
        let before = if i > 0 { times[i] - times[i - 1] } else { 1.0 };
        let after = if i < n { times[i + 1] - times[i] } else { 1.0 };
        outputs.push(dir.map(|d| d / before));
        outputs.push([2.0 * th.cos(), 0.5, 2.0 * th.sin()]);
        outputs.push(dir.map(|d| d / after));
    }
    let t_loop = b.times(&times);
    let p_loop = b.vec3s(&outputs);
    b.push(
        "animations",
        json!({ "name": "Move",
            "samplers": [Builder::sampler(t_open, p_open, "LINEAR"),
                         Builder::sampler(t_loop, p_loop, "CUBICSPLINE")],
            "channels": [
                { "sampler": 0, "target": { "node": open, "path": "translation" } },
                { "sampler": 1, "target": { "node": closed, "path": "translation" } },
            ] }),
    );
    let dir = scratch(test);
    b.write_gltf(&dir, "paths");
    dir.join("paths.gltf")
}

/// Bakes `input` with `args` into its own output folder (validated with the rest); returns the
/// output and the report's file entry.
fn bake(input: &Path, test: &str, args: &[&str]) -> (PathBuf, Value) {
    let dir = out_dir(test);
    let out = dir.join("out.gltf");
    let report = scratch(&format!("{test}_report")).join("report.json");
    let mut all: Vec<String> = vec![
        "bake".into(),
        input.display().to_string(),
        "-o".into(),
        out.display().to_string(),
        "-q".into(),
        "--report".into(),
        report.display().to_string(),
    ];
    all.extend(args.iter().map(|a| a.to_string()));
    run_ok(&all);
    (out, file_report(&report))
}

fn track(path: &Path, node: &str) -> Track {
    let asset = arcbake::load(path).unwrap();
    let ch = asset
        .channels()
        .unwrap()
        .into_iter()
        .find(|c| c.target.name() == "translation" && c.node_name.as_deref() == Some(node))
        .unwrap();
    asset.track(&ch).unwrap()
}

/// The baked channel of `node` in a report.
fn line<'a>(report: &'a Value, node: &str) -> &'a Value {
    report["channels"]
        .as_array()
        .unwrap()
        .iter()
        .find(|c| c["node_name"] == node && c["status"] == "baked")
        .unwrap_or_else(|| panic!("{node} not baked: {report}"))
}

/// The largest distance between `baked` as played and the exact motion along `source`'s path.
fn dense_error(source: &Track, baked: &Track, speed: &SpeedCurve) -> f64 {
    let path = source.path();
    let table = ArclenTable::new(&path, Method::Gauss, 1e-12);
    let length = table.length();
    let (t0, t1) = (f64::from(baked.start()), f64::from(baked.end()));
    let times = baked.times();
    let mut worst: f64 = 0.0;
    for w in times.windows(2) {
        let (a, b) = (f64::from(w[0]), f64::from(w[1]));
        for i in 0..=200 {
            let t = (a + (b - a) * f64::from(i) / 200.0) as f32;
            let tau = ((f64::from(t) - t0) / (t1 - t0)).clamp(0.0, 1.0);
            let exact = path.eval(table.inv_arclen(speed.eval(tau) * length));
            worst = worst.max(baked.sample(t).as_dvec3().distance(exact));
        }
    }
    worst
}

#[test]
fn fit_stays_within_its_tolerance_with_fewer_keys_than_the_grid() {
    let input = paths("keys_fit");
    for speed in ["constant", "ease-in-out"] {
        for interpolation in ["linear", "cubic"] {
            let stem = format!("keys_fit_{speed}_{interpolation}");
            let common = ["--speed", speed, "--interpolation", interpolation];
            let (grid_out, grid) = bake(&input, &format!("{stem}_grid"), &common);
            let mut args = common.to_vec();
            args.extend(["--keys", "fit"]);
            let (out, fit) = bake(&input, &stem, &args);
            let curve: SpeedCurve = speed.parse().unwrap();
            for node in ["Open", "Closed"] {
                let (g, f) = (line(&grid, node), line(&fit, node));
                let length = f["path_length"].as_f64().unwrap();
                let tolerance = 1e-4 * length;
                let reported = f["max_error"].as_f64().expect("max_error");
                assert!(reported <= tolerance, "{stem} {node}: {reported}");
                // The grid's error as reported is what a dense measurement of its output finds
                // (to a few percent, and its table's error, against which the bake measures).
                let grid_reported = g["max_error"].as_f64().expect("the grid reports its error");
                let grid_measured =
                    dense_error(&track(&input, node), &track(&grid_out, node), &curve);
                let table = g["arclen_error"].as_f64().unwrap() * length;
                assert!(
                    (grid_reported - grid_measured).abs() <= 0.05 * grid_measured + table + 2e-6,
                    "{stem} {node} grid: reported {grid_reported:e}, measured {grid_measured:e}"
                );
                let measured = dense_error(&track(&input, node), &track(&out, node), &curve);
                assert!(
                    measured <= tolerance + 2e-6,
                    "{stem} {node}: {measured:e} > {tolerance:e}"
                );
                let (kg, kf) = (
                    g["keys_out"].as_u64().unwrap(),
                    f["keys_out"].as_u64().unwrap(),
                );
                assert!(kf < kg, "{stem} {node}: fit {kf} keys, grid {kg}");
            }
            // The whole file's largest error is in the totals.
            assert!(fit["totals"]["max_error"].as_f64().unwrap() > 0.0);
            // check passes what fit wrote, from its record alone.
            let r = run(["check".to_string(), out.display().to_string(), "-q".into()]);
            assert_eq!(r.code, 0, "{stem}: check failed:\n{}{}", r.stdout, r.stderr);
        }
    }
}

#[test]
fn fit_keeps_only_the_corners_of_a_constant_speed_polyline() {
    let input = paths("keys_corners");
    let (out, report) = bake(&input, "keys_corners", &["--keys", "fit"]);
    assert_eq!(line(&report, "Open")["keys_out"], 5);
    let baked = track(&out, "Open");
    let source = track(&input, "Open");
    assert_eq!(baked.values(), source.values(), "the corners as they were");
    assert!(dense_error(&source, &baked, &SpeedCurve::Constant) < 2e-6);
}

#[test]
fn a_coarser_tolerance_writes_fewer_keys_and_is_recorded() {
    let input = paths("keys_tolerance");
    let args = ["--keys", "fit", "--speed", "ease-in-out"];
    let (_, fine) = bake(&input, "keys_tolerance_default", &args);
    let mut coarse_args = args.to_vec();
    coarse_args.extend(["--tolerance", "0.01"]);
    let (out, coarse) = bake(&input, "keys_tolerance_coarse", &coarse_args);
    for node in ["Open", "Closed"] {
        let (a, b) = (line(&fine, node), line(&coarse, node));
        assert!(b["max_error"].as_f64().unwrap() <= 0.01);
        assert!(
            b["keys_out"].as_u64() < a["keys_out"].as_u64(),
            "{node}: {} vs {}",
            b["keys_out"],
            a["keys_out"]
        );
    }
    // The record on the sampler says how the keys were made.
    let doc: Value = serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    let record = &doc["animations"][0]["samplers"][0]["extras"]["arcbake"];
    assert_eq!(record["keys"], "fit", "{record}");
    assert_eq!(record["tolerance"], 0.01, "{record}");
    // The same from arcbake.toml.
    let dir = scratch("keys_tolerance_toml");
    std::fs::copy(&input, dir.join("paths.gltf")).unwrap();
    std::fs::copy(input.with_file_name("paths.bin"), dir.join("paths.bin")).unwrap();
    std::fs::write(
        dir.join("arcbake.toml"),
        "keys = \"fit\"\ntolerance = 0.01\nspeed = \"ease-in-out\"\n",
    )
    .unwrap();
    let (_, toml) = bake(&dir.join("paths.gltf"), "keys_tolerance_toml", &[]);
    for node in ["Open", "Closed"] {
        assert_eq!(
            line(&toml, node)["keys_out"],
            line(&coarse, node)["keys_out"]
        );
    }
}

#[test]
fn tolerance_without_fit_and_a_tolerance_too_fine_are_refused() {
    let input = paths("keys_refused");
    let out = scratch("keys_refused_out").join("out.glb");
    let r = run([
        "bake",
        &input.display().to_string(),
        "-o",
        &out.display().to_string(),
        "--tolerance",
        "0.01",
    ]);
    assert_eq!(r.code, 2, "{}", r.stderr);
    assert!(r.stderr.contains("--tolerance"), "{}", r.stderr);
    assert!(r.stderr.contains("--keys fit"), "{}", r.stderr);
    assert!(!out.exists());
    let r = run([
        "bake",
        &input.display().to_string(),
        "-o",
        &out.display().to_string(),
        "--keys",
        "fit",
        "--tolerance",
        "1e-12",
        "--speed",
        "ease-in-out",
    ]);
    assert_eq!(r.code, 1, "{}", r.stderr);
    assert!(r.stderr.contains("--tolerance 1e-12"), "{}", r.stderr);
    assert!(!out.exists(), "no partial output");
}

#[test]
fn fit_on_the_samples_passes_check_and_the_validator() {
    for (sample, node) in [
        ("uneven_linear.gltf", "Mover"),
        ("cubic_orbit.glb", "Satellite"),
    ] {
        for interpolation in ["linear", "cubic"] {
            let stem = format!("keys_sample_{}_{interpolation}", sample.replace('.', "_"));
            let input = samples().join(sample);
            let args = ["--keys", "fit", "--interpolation", interpolation];
            let (out, report) = bake(&input, &stem, &args);
            let (_, grid) = bake(
                &input,
                &format!("{stem}_grid"),
                &["--interpolation", interpolation],
            );
            let f = line(&report, node);
            let g = line(&grid, node);
            assert!(f["keys_out"].as_u64() < g["keys_out"].as_u64(), "{stem}");
            assert!(f["max_error"].as_f64().unwrap() <= 1e-4 * f["path_length"].as_f64().unwrap());
            let r = run(["check".to_string(), out.display().to_string(), "-q".into()]);
            assert_eq!(r.code, 0, "{stem}: {}{}", r.stdout, r.stderr);
        }
    }
}
