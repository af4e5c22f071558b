//! How many keys a baked motion needs, and how far from the exact motion it is played.
//!
//! `cargo bench --bench keys`. Builds the inputs in a temporary folder:
//!
//! - the repo's `samples/` (a followed mover is not a translation channel of the source and is
//!   not measured);
//! - `constant_polyline.gltf`: a polyline already at constant speed, with corners that turn by
//!   less than a degree (the kind of corner glTF-Transform's `resample` removes);
//! - `eased_polyline.gltf`: a wandering polyline of 200 evenly timed keys, baked with
//!   `--speed ease-in-out`;
//! - `cubic_loop.glb`: a closed CUBICSPLINE loop keyed at uneven times;
//! - `long_channels.glb`: four nodes moving for 60 seconds, 300 keys each (two LINEAR, two
//!   CUBICSPLINE), each with a rotation beside it, like the corpus's exports;
//! - every file of the shared corpus (`../shared/corpus`, or `$ARCBAKE_CORPUS`) with a
//!   translation channel that bakes, when the corpus is there (it says so when it is not).
//!
//! Each is baked by the release binary: `grid` (the default: keys at 30 fps plus corners),
//! `grid → gltf-transform` (the grid output through `node tools/resample.mjs`, glTF-Transform's
//! `resample()` at its default tolerance 1e-4), `fit` (`--keys fit` at its default tolerance),
//! `fit @ gltf-transform` (`--keys fit --tolerance E`, E the largest error glTF-Transform's
//! output was measured at on that file), `grid cubic` (`--interpolation cubic`) and `fit cubic`
//! (`--keys fit --interpolation cubic --tolerance D`, D = 1e-3 of the shortest baked path of the
//! file). `fit` rows say so when the binary has no `--keys`; the glTF-Transform rows when `node`
//! or the package in `tools/node_modules` is missing.
//!
//! Keys are those of the baked translation channels (the `--report`'s `baked` channels),
//! summed over the file. The error is the largest distance, over the file's channels, between
//! the motion as a glTF viewer plays the written sampler (LINEAR lerp, CUBICSPLINE Hermite,
//! at `f32` times) and the exact arc-length motion, at every key and 64 instants inside every
//! key interval of both the output and the grid output: the exact motion is the source's own
//! track at the source time `w(t)` of the bake's time warp ([`arcbake::TimeWarp`]), from
//! [`arcbake::reparameterize`] at arc-length accuracy 1e-10 with the same speed curve.
//!
//! The goals printed at the end: on every file, `fit @ gltf-transform` is within
//! glTF-Transform's error (to one `f32` step at the file's largest coordinate, below which
//! errors are the rounding of stored positions) with fewer keys than it (the same keys is a
//! tie, told apart when it is also the fewest any LINEAR output within that error can have,
//! [`Exact::fewest_keys`], for motion straight at constant speed between corners); and
//! `fit cubic` at 1e-3 of the path length
//! has at most a third of `grid cubic`'s keys. `ARCBAKE_BENCH_KEEP=DIR` keeps the outputs;
//! `ARCBAKE_BENCH_CHANNELS=1` prints every channel's keys and error too.

#[path = "../tests/support/builder.rs"]
mod builder;
#[path = "support/rng.rs"]
mod rng;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;

use arcbake::glam::{DVec3, Vec3};
use arcbake::{Interpolation, OutputInterpolation, ReparamOptions, Track, parse_speed};
use builder::Builder;
use rng::Rng;
use serde_json::{Value, json};

/// Instants measured inside every key interval (besides the keys).
const PER_INTERVAL: usize = 64;

/// Arc-length accuracy of the exact motion the outputs are measured against.
const EXACT_ACCURACY: f64 = 1e-10;

/// One input file and the speed curve it is baked with.
struct Input {
    name: String,
    path: PathBuf,
    speed: &'static str,
}

/// A polyline at constant speed (1.5 units/s) whose 40 corners turn by 0.05° to 0.6°.
fn constant_polyline(dir: &Path) -> PathBuf {
    let mut rng = Rng(0x2545_F491_4F6C_DD1D);
    let mut b = Builder::new("arcbake keys bench");
    let node = b.node(json!({ "name": "walker" }));
    let (mut p, mut heading, mut climb) = (DVec3::ZERO, 0.0f64, 0.0f64);
    let (mut points, mut times, mut t) = (vec![p], vec![0.0f32], 0.0f64);
    for _ in 0..41 {
        let len = 1.0 + 0.8 * f64::from(rng.next());
        let turn = (0.05 + 0.55 * (0.5 + 0.5 * f64::from(rng.next()))).to_radians();
        heading += turn * if rng.next() < 0.0 { -1.0 } else { 1.0 };
        climb += 0.3 * turn * f64::from(rng.next());
        let step = DVec3::new(
            heading.cos() * climb.cos(),
            climb.sin(),
            heading.sin() * climb.cos(),
        );
        p += step * len;
        t += len / 1.5;
        points.push(p);
        times.push(t as f32);
    }
    let values: Vec<[f32; 3]> = points.iter().map(|p| p.as_vec3().to_array()).collect();
    let (input, output) = (b.times(&times), b.vec3s(&values));
    b.push(
        "animations",
        json!({
            "name": "Walk",
            "channels": [{ "sampler": 0, "target": { "node": node, "path": "translation" } }],
            "samplers": [Builder::sampler(input, output, "LINEAR")],
        }),
    );
    b.scene(&[node]);
    b.write_gltf(dir, "constant_polyline");
    dir.join("constant_polyline.gltf")
}

/// 200 keys 0.1 s apart along a wandering path, with uneven steps.
fn eased_polyline(dir: &Path) -> PathBuf {
    let mut rng = Rng(0x9E37_79B9_7F4A_7C15);
    let mut b = Builder::new("arcbake keys bench");
    let node = b.node(json!({ "name": "drone" }));
    let (mut p, mut v) = (Vec3::ZERO, Vec3::X);
    let (mut values, mut times) = (Vec::new(), Vec::new());
    for i in 0..200 {
        values.push(p.to_array());
        times.push(i as f32 * 0.1);
        v = (v + 0.35 * Vec3::new(rng.next(), 0.4 * rng.next(), rng.next())).normalize();
        p += v * (0.3 + 0.25 * rng.next());
    }
    let (input, output) = (b.times(&times), b.vec3s(&values));
    b.push(
        "animations",
        json!({
            "name": "Fly",
            "channels": [{ "sampler": 0, "target": { "node": node, "path": "translation" } }],
            "samplers": [Builder::sampler(input, output, "LINEAR")],
        }),
    );
    b.scene(&[node]);
    b.write_gltf(dir, "eased_polyline");
    dir.join("eased_polyline.gltf")
}

/// A closed loop (an ellipse with a wave in height) in 13 CUBICSPLINE keys at uneven times,
/// along which the source's speed swings too.
fn cubic_loop(dir: &Path) -> PathBuf {
    let mut b = Builder::new("arcbake keys bench");
    let node = b.node(json!({ "name": "orbiter" }));
    let period = 8.0f32;
    let p = |t: f32| {
        let x = t / period;
        let a = std::f32::consts::TAU * (x + 0.12 * (std::f32::consts::TAU * x).sin());
        [4.0 * a.cos(), 0.6 * (3.0 * a).sin(), 2.5 * a.sin()]
    };
    let fractions = [
        0.0, 0.05, 0.17, 0.22, 0.36, 0.41, 0.5, 0.63, 0.7, 0.78, 0.86, 0.95, 1.0,
    ];
    let times: Vec<f32> = fractions.iter().map(|f| f * period).collect();
    let mut outputs = builder::cubic_outputs(&times, p);
    // The last key is the first: the loop closes exactly.
    let n = outputs.len();
    outputs[n - 2] = outputs[1];
    let (input, output) = (b.times(&times), b.vec3s(&outputs));
    b.push(
        "animations",
        json!({
            "name": "Orbit",
            "channels": [{ "sampler": 0, "target": { "node": node, "path": "translation" } }],
            "samplers": [Builder::sampler(input, output, "CUBICSPLINE")],
        }),
    );
    b.scene(&[node]);
    b.write_glb(&dir.join("cubic_loop.glb"));
    dir.join("cubic_loop.glb")
}

/// Four nodes, 60 s of 300 keys each (two LINEAR, two CUBICSPLINE) on smooth wandering paths
/// whose speed swings (by up to a factor of 13), each with a rotation sharing its times.
fn long_channels(dir: &Path) -> PathBuf {
    let mut b = Builder::new("arcbake keys bench");
    let mut rng = Rng(0xD1B5_4A32_D192_ED03);
    let (mut channels, mut samplers, mut roots) = (Vec::new(), Vec::new(), Vec::new());
    let times: Vec<f32> = (0..300).map(|i| i as f32 * 60.0 / 299.0).collect();
    for n in 0..4 {
        let node = b.node(json!({ "name": format!("walker_{n}") }));
        roots.push(node);
        // The speed along the path, rate + 0.225·cos(…), stays positive: no path turns back.
        let (phase, rate) = (rng.next() * 3.0, 0.6 + 0.3 * rng.next());
        let p = move |t: f32| {
            let s = t * rate + 0.25 * (0.9 * t + phase).sin();
            [
                3.0 * (0.31 * s).sin(),
                0.5 * (0.17 * s + phase).cos(),
                2.0 * (0.23 * s).cos(),
            ]
        };
        let cubic = n % 2 == 1;
        let input = b.times(&times);
        let output = if cubic {
            b.vec3s(&builder::cubic_outputs(&times, p))
        } else {
            b.vec3s(&times.iter().map(|&t| p(t)).collect::<Vec<_>>())
        };
        let rotations: Vec<[f32; 4]> = times
            .iter()
            .map(|&t| {
                let a = 0.5 * (t * rate + phase);
                [0.0, a.sin(), 0.0, a.cos()]
            })
            .collect();
        let rot = b.quats(&rotations);
        let interp = if cubic { "CUBICSPLINE" } else { "LINEAR" };
        samplers.push(Builder::sampler(input, output, interp));
        channels.push(json!({ "sampler": samplers.len() - 1, "target": { "node": node, "path": "translation" } }));
        samplers.push(Builder::sampler(input, rot, "LINEAR"));
        channels.push(json!({ "sampler": samplers.len() - 1, "target": { "node": node, "path": "rotation" } }));
    }
    b.push(
        "animations",
        json!({ "name": "Crowd", "channels": channels, "samplers": samplers }),
    );
    b.scene(&roots);
    b.write_glb(&dir.join("long_channels.glb"));
    dir.join("long_channels.glb")
}

/// `*.gltf` and `*.glb` under `dir` (not under a folder named `invalid`), sorted.
fn gltf_files(dir: &Path, out: &mut Vec<PathBuf>) {
    let mut entries: Vec<PathBuf> = std::fs::read_dir(dir)
        .expect("a readable folder")
        .map(|e| e.expect("a folder entry").path())
        .collect();
    entries.sort();
    for path in entries {
        if path.is_dir() {
            if path.file_name().is_some_and(|n| n != "invalid") {
                gltf_files(&path, out);
            }
        } else if path
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("gltf") || e.eq_ignore_ascii_case("glb"))
        {
            out.push(path);
        }
    }
}

/// The inputs: samples, generated files, and the corpus when it is there.
fn inputs(dir: &Path) -> Vec<Input> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut out = Vec::new();
    let mut samples = Vec::new();
    gltf_files(&root.join("samples"), &mut samples);
    for path in samples {
        let name = format!("samples/{}", path.file_name().unwrap().to_string_lossy());
        out.push(Input {
            name,
            path,
            speed: "constant",
        });
    }
    let generated = [
        (constant_polyline(dir), "constant"),
        (eased_polyline(dir), "ease-in-out"),
        (cubic_loop(dir), "constant"),
        (long_channels(dir), "constant"),
    ];
    for (path, speed) in generated {
        let name = path.file_name().unwrap().to_string_lossy().into_owned();
        out.push(Input { name, path, speed });
    }
    let corpus = std::env::var_os("ARCBAKE_CORPUS")
        .map(PathBuf::from)
        .unwrap_or_else(|| root.join("../shared/corpus"));
    if corpus.is_dir() {
        let mut files = Vec::new();
        gltf_files(&corpus, &mut files);
        for path in files {
            let rel = path.strip_prefix(&corpus).unwrap_or(&path);
            out.push(Input {
                name: format!("corpus/{}", rel.display()),
                path,
                speed: "constant",
            });
        }
    } else {
        println!(
            "NOTE: no corpus at {} (set ARCBAKE_CORPUS): only the samples and generated files",
            corpus.display()
        );
    }
    out
}

/// A translation channel the bake changed: `(animation, channel)` indices.
type ChannelId = (usize, usize);

/// What one run of the binary wrote.
struct Baked {
    output: PathBuf,
    /// The report's entry of every baked translation channel.
    channels: BTreeMap<ChannelId, Value>,
}

/// Why a run gave no output.
enum Failed {
    /// The binary refused the flags (exit 2): the option does not exist in this build.
    Unsupported(String),
    /// Anything else.
    Error(String),
}

fn bake(input: &Path, out: &Path, speed: &str, extra: &[String]) -> Result<Baked, Failed> {
    let report = out.with_extension("report.json");
    let run = Command::new(env!("CARGO_BIN_EXE_arcbake"))
        .arg("bake")
        .arg(input)
        .arg("-o")
        .arg(out)
        .args(["--speed", speed, "-q", "--report"])
        .arg(&report)
        .args(extra)
        .output()
        .expect("runs arcbake");
    let stderr = String::from_utf8_lossy(&run.stderr).trim().to_string();
    match run.status.code() {
        Some(0) => {}
        Some(2) => return Err(Failed::Unsupported(stderr)),
        _ => return Err(Failed::Error(stderr)),
    }
    let text = std::fs::read_to_string(&report).expect("the report");
    let report: Value = serde_json::from_str(&text).expect("the report is JSON");
    let mut channels = BTreeMap::new();
    for c in report["files"][0]["channels"]
        .as_array()
        .into_iter()
        .flatten()
    {
        if c["status"] == "baked" && c["target"] == "translation" {
            let id = (
                c["animation"].as_u64().expect("animation") as usize,
                c["channel"].as_u64().expect("channel") as usize,
            );
            channels.insert(id, c.clone());
        }
    }
    Ok(Baked {
        output: out.to_path_buf(),
        channels,
    })
}

/// Every translation channel of a file, read with the `gltf` crate.
fn translation_tracks(path: &Path) -> BTreeMap<ChannelId, Track> {
    let g = gltf::Gltf::open(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let buffers = gltf::import_buffers(&g.document, path.parent(), g.blob.clone())
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut out = BTreeMap::new();
    for (a, anim) in g.document.animations().enumerate() {
        for (c, channel) in anim.channels().enumerate() {
            if channel.target().property() != gltf::animation::Property::Translation {
                continue;
            }
            let reader = channel.reader(|b| Some(&buffers[b.index()]));
            let times: Vec<f32> = reader.read_inputs().expect("times").collect();
            let Some(gltf::animation::util::ReadOutputs::Translations(values)) =
                reader.read_outputs()
            else {
                panic!("{}: translation outputs", path.display());
            };
            let values: Vec<Vec3> = values.map(Vec3::from).collect();
            let interpolation = match channel.sampler().interpolation() {
                gltf::animation::Interpolation::Linear => Interpolation::Linear,
                gltf::animation::Interpolation::Step => Interpolation::Step,
                gltf::animation::Interpolation::CubicSpline => Interpolation::CubicSpline,
            };
            let track = Track::new(interpolation, times, values)
                .unwrap_or_else(|e| panic!("{}: channel {c}: {e}", path.display()));
            out.insert((a, c), track);
        }
    }
    out
}

/// The exact arc-length motion of one baked channel: position at a new time.
struct Exact {
    source: Track,
    path: arcbake::Path,
    warp: arcbake::TimeWarp,
    length: f64,
    /// Baked at constant speed.
    constant: bool,
}

impl Exact {
    fn new(source: Track, speed: &str) -> Option<Exact> {
        let options = ReparamOptions {
            speed: parse_speed(speed).expect("a speed curve"),
            accuracy: EXACT_ACCURACY,
            interpolation: OutputInterpolation::Linear,
            ..ReparamOptions::default()
        };
        let baked = arcbake::reparameterize(&source, &options).ok()?;
        Some(Exact {
            path: source.path(),
            source,
            warp: baked.warp,
            length: baked.length,
            constant: speed == "constant",
        })
    }

    /// A lower bound of the keys of any LINEAR sampler that stays within `d` of this motion at
    /// every time of it, for a motion that is straight at constant speed between the new times
    /// of the source's keys (a LINEAR source at constant speed); `None` for any other motion.
    ///
    /// Each of these needs a key of its own when they are disjoint: the time until the motion
    /// first leaves `2d` of where it starts (before its first key a sampler holds that key's
    /// value, which must be within `d` of every position until then), the same at the end, and
    /// around each corner whose velocity turns by `Δv` the open window of half-width
    /// `τ = 4d/Δv` (no key inside it: the sampler is one straight line there, and the second
    /// difference `f(T-τ) + f(T+τ) - 2f(T) = (v₂ - v₁)τ` is at most `4` times its largest
    /// error). The bound is the most of these that are pairwise disjoint.
    fn fewest_keys(&self, d: f64) -> Option<usize> {
        if !self.constant || self.source.interpolation() != Interpolation::Linear || d <= 0.0 {
            return None;
        }
        let times = self.source.times();
        let t: Vec<f64> = times
            .iter()
            .map(|&x| self.warp.inverse(f64::from(x)))
            .collect();
        if t.len() < 2 || t.windows(2).any(|w| w[1] <= w[0]) {
            return None;
        }
        let p: Vec<DVec3> = t.iter().map(|&x| self.at(x)).collect();
        // Straight at constant speed between the keys, or no claim.
        let off = 1e-10 * self.length.max(1.0);
        for k in 1..t.len() {
            for q in [0.25, 0.5, 0.75] {
                let x = t[k - 1] + q * (t[k] - t[k - 1]);
                if (self.at(x) - p[k - 1].lerp(p[k], q)).length() > off {
                    return None;
                }
            }
        }
        let v: Vec<DVec3> = (1..t.len())
            .map(|k| (p[k] - p[k - 1]) / (t[k] - t[k - 1]))
            .collect();
        // The first (last) time, on a fine grid, at which the motion is further than 2d from
        // its start (end): the true time is no later (earlier), so the interval is a superset.
        let samples: Vec<f64> = (1..t.len())
            .flat_map(|k| (0..64).map(move |i| (k, i)))
            .map(|(k, i)| t[k - 1] + (t[k] - t[k - 1]) * f64::from(i) / 64.0)
            .chain([t[t.len() - 1]])
            .collect();
        let leaves = |from: DVec3, x: f64| (self.at(x) - from).length() > 2.0 * d;
        let start = samples.iter().copied().find(|&x| leaves(p[0], x))?;
        let end = samples
            .iter()
            .rev()
            .copied()
            .find(|&x| leaves(p[p.len() - 1], x))?;
        // (low, high) of every set that needs a key.
        let mut sets = vec![(f64::NEG_INFINITY, start), (end, f64::INFINITY)];
        for k in 1..t.len() - 1 {
            let dv = (v[k] - v[k - 1]).length();
            if dv == 0.0 {
                continue;
            }
            let tau = (4.0 * d + 4.0 * off) / dv * (1.0 + 1e-6);
            if tau < t[k] - t[k - 1] && tau < t[k + 1] - t[k] {
                sets.push((t[k] - tau, t[k] + tau));
            }
        }
        // The most pairwise disjoint ones: earliest end first (strictly apart, to be safe).
        sets.sort_by(|a, b| a.1.total_cmp(&b.1));
        let mut count = 0;
        let mut last = f64::NEG_INFINITY;
        for (lo, hi) in sets {
            if count == 0 || lo > last {
                count += 1;
                last = hi;
            }
        }
        Some(count)
    }

    /// Where the exact motion is at new time `t`: the source at source time `w(t)`, evaluated in
    /// `f64` on the source's path (key `k` at its key time, linear in the key's parameter
    /// between keys, as a sampler moves).
    fn at(&self, t: f64) -> DVec3 {
        let ts = self.warp.eval(t);
        let times = self.source.times();
        let n = times.len();
        let u = if ts <= f64::from(times[0]) {
            0.0
        } else if ts >= f64::from(times[n - 1]) {
            (n - 1) as f64
        } else {
            let k = times.partition_point(|&tk| f64::from(tk) <= ts) - 1;
            let (a, b) = (f64::from(times[k]), f64::from(times[k + 1]));
            k as f64 + if b > a { (ts - a) / (b - a) } else { 0.0 }
        };
        self.path.eval(u)
    }
}

/// `PER_INTERVAL` instants inside every interval of `times`, and its last key.
fn instants(times: &[f32], out: &mut Vec<f32>) {
    for w in times.windows(2) {
        let (a, b) = (f64::from(w[0]), f64::from(w[1]));
        for j in 0..PER_INTERVAL {
            out.push((a + (b - a) * j as f64 / PER_INTERVAL as f64) as f32);
        }
    }
    out.extend(times.last());
}

/// Largest distance between `played` and the exact motion, at every key and `PER_INTERVAL`
/// instants inside every key interval of `played` and of `grid`.
fn max_error(played: &Track, grid: &Track, exact: &Exact) -> f64 {
    let mut ts = Vec::new();
    instants(played.times(), &mut ts);
    instants(grid.times(), &mut ts);
    ts.iter()
        .map(|&t| played.sample(t).as_dvec3().distance(exact.at(f64::from(t))))
        .fold(0.0, f64::max)
}

/// One mode's result on one file.
struct Row {
    keys: usize,
    error: f64,
    /// The report's own `max_error` (largest over channels), when it has one.
    reported: Option<f64>,
}

/// Keys and error of `out` over the file's channels.
fn measure(
    out: &Path,
    channels: &BTreeMap<ChannelId, Exact>,
    grid: &BTreeMap<ChannelId, Track>,
    report: Option<&BTreeMap<ChannelId, Value>>,
) -> Row {
    let tracks = translation_tracks(out);
    let (mut keys, mut error) = (0, 0.0f64);
    let detail = std::env::var_os("ARCBAKE_BENCH_CHANNELS").is_some();
    for (id, exact) in channels {
        let played = tracks
            .get(id)
            .unwrap_or_else(|| panic!("{}: no translation channel {id:?}", out.display()));
        let e = max_error(played, &grid[id], exact);
        if detail {
            println!(
                "    channel {id:?}: {} keys, error {e:.2e}, L = {:.4}",
                played.len(),
                exact.length
            );
        }
        keys += played.len();
        error = error.max(e);
    }
    let reported = report.and_then(|r| {
        r.values()
            .map(|c| c["max_error"].as_f64())
            .try_fold(0.0f64, |m, e| e.map(|e| m.max(e)))
    });
    Row {
        keys,
        error,
        reported,
    }
}

/// Whether `node tools/resample.mjs` can run.
fn transform_available(root: &Path) -> Result<(), String> {
    if !root
        .join("tools/node_modules/@gltf-transform/functions")
        .is_dir()
    {
        return Err(
            "tools/node_modules has no @gltf-transform/functions (cd tools && npm ci)".into(),
        );
    }
    match Command::new("node").arg("--version").output() {
        Ok(o) if o.status.success() => Ok(()),
        _ => Err("no node on PATH".into()),
    }
}

fn resample(root: &Path, input: &Path, out: &Path) -> Result<(), String> {
    let run = Command::new("node")
        .arg(root.join("tools/resample.mjs"))
        .arg(input)
        .arg(out)
        .output()
        .map_err(|e| e.to_string())?;
    if run.status.success() {
        Ok(())
    } else {
        Err(String::from_utf8_lossy(&run.stderr).trim().to_string())
    }
}

fn print_row(mode: &str, row: &Row, length: f64) {
    let reported = row.reported.map_or(String::new(), |r| {
        format!("   (report's max_error {r:.2e})")
    });
    println!(
        "  {mode:<24} {:>7} {:>11.2e} {:>11.2e}{reported}",
        row.keys,
        row.error,
        row.error / length
    );
}

/// How a goal came out on one file.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Verdict {
    Met,
    /// As many keys as the other, within its error, and as few as any LINEAR sampler within
    /// that error can have ([`Exact::fewest_keys`]): none can do better.
    Fewest,
    /// As many keys as the other, within its error: no better, no worse.
    Tie,
    NotMet,
}

/// The goals on one file (`None`: not measured).
struct Goals {
    fewer_than_transform: Option<Verdict>,
    cubic_third: Option<Verdict>,
}

fn main() {
    // `cargo test --benches` runs this with `--test`-like flags; only `cargo bench` measures.
    if !std::env::args().any(|a| a == "--bench") {
        return;
    }
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let dir = tempfile::tempdir().expect("temporary folder");
    let transform = transform_available(root);
    if let Err(why) = &transform {
        println!("NOTE: the glTF-Transform rows are skipped: {why}");
    }
    let mut fit_unsupported: Option<String> = None;
    let mut goals: Vec<(String, Goals)> = Vec::new();

    println!(
        "keys of the baked translation channels and the largest distance from the exact \
         arc-length motion ({PER_INTERVAL} instants per key interval and at the keys)"
    );
    println!(
        "  {:<24} {:>7} {:>11} {:>11}",
        "mode", "keys", "max error", "error / L"
    );
    let mut unbaked = Vec::new();
    for (i, input) in inputs(dir.path()).iter().enumerate() {
        let out = |tag: &str| dir.path().join(format!("{i}_{tag}.glb"));
        let grid = match bake(&input.path, &out("grid"), input.speed, &[]) {
            Ok(b) => b,
            Err(Failed::Unsupported(e) | Failed::Error(e)) => {
                println!("{}: not baked: {e}", input.name);
                continue;
            }
        };
        if grid.channels.is_empty() {
            unbaked.push(input.name.clone());
            continue;
        }
        let sources = translation_tracks(&input.path);
        let exact: BTreeMap<ChannelId, Exact> = grid
            .channels
            .keys()
            .filter_map(|id| {
                let e = Exact::new(sources[id].clone(), input.speed);
                if e.is_none() {
                    println!("{}: channel {id:?}: no exact motion", input.name);
                }
                e.map(|e| (*id, e))
            })
            .collect();
        let length = exact
            .values()
            .map(|e| e.length)
            .fold(f64::INFINITY, f64::min);
        let grid_tracks = translation_tracks(&grid.output);
        let name = if input.speed == "constant" {
            input.name.clone()
        } else {
            format!("{} ({})", input.name, input.speed)
        };
        let file = name.as_str();
        let corners: u64 = grid
            .channels
            .values()
            .map(|c| c["corner_keys"].as_u64().unwrap_or(0))
            .sum();
        println!(
            "{file}: {} baked translation channel{}, shortest L = {length:.4}, {corners} corner keys",
            exact.len(),
            if exact.len() == 1 { "" } else { "s" },
        );
        let row =
            |o: &Path, r: Option<&BTreeMap<ChannelId, Value>>| measure(o, &exact, &grid_tracks, r);
        let ulp = f64::from(f32::EPSILON)
            * f64::from(
                grid_tracks
                    .values()
                    .flat_map(|t| t.values())
                    .map(|v| v.abs().max_element())
                    .fold(0.0f32, f32::max),
            );
        let grid_row = row(&grid.output, None);
        print_row("grid", &grid_row, length);

        let transformed = transform.as_ref().ok().and_then(|()| {
            let o = out("transform");
            match resample(root, &grid.output, &o) {
                Ok(()) => Some(row(&o, None)),
                Err(e) => {
                    println!("  gltf-transform failed: {e}");
                    None
                }
            }
        });
        if let Some(t) = &transformed {
            print_row("grid → gltf-transform", t, length);
        }

        let mut fit = |tag: &str, flags: Vec<String>| -> Option<Row> {
            if fit_unsupported.is_some() {
                return None;
            }
            match bake(&input.path, &out(tag), input.speed, &flags) {
                Ok(b) => Some(row(&b.output, Some(&b.channels))),
                Err(Failed::Unsupported(e)) => {
                    fit_unsupported = Some(e);
                    None
                }
                Err(Failed::Error(e)) => {
                    println!("  {tag} failed: {e}");
                    None
                }
            }
        };
        let fit_flags = |rest: &[&str]| {
            ["--keys", "fit"]
                .iter()
                .chain(rest)
                .map(|s| s.to_string())
                .collect::<Vec<_>>()
        };
        if let Some(r) = fit("fit", fit_flags(&[])) {
            print_row("fit", &r, length);
        }
        let mut fewer_than_transform = None;
        if let Some(t) = &transformed {
            let tolerance = format!("{:e}", t.error.max(f64::MIN_POSITIVE));
            if let Some(r) = fit("fit_at", fit_flags(&["--tolerance", &tolerance])) {
                print_row("fit @ gltf-transform", &r, length);
                // One f32 step at the file's largest coordinate: below it, errors are rounding.
                let within = r.error <= t.error + ulp;
                // The fewest keys any LINEAR output within glTF-Transform's error can have.
                let fewest: Option<usize> = exact
                    .values()
                    .map(|e| e.fewest_keys(t.error))
                    .sum::<Option<usize>>();
                if let Some(n) = fewest {
                    println!(
                        "  fewest keys any LINEAR output within {:.2e} can have: {n}",
                        t.error
                    );
                }
                let verdict = if !within || r.keys > t.keys {
                    Verdict::NotMet
                } else if r.keys == t.keys && fewest == Some(r.keys) {
                    Verdict::Fewest
                } else if r.keys == t.keys {
                    Verdict::Tie
                } else {
                    Verdict::Met
                };
                println!(
                    "  goal: {} keys {} {} of gltf-transform, error {:.2e} {} {:.2e}: {}",
                    r.keys,
                    if r.keys < t.keys {
                        "<"
                    } else if r.keys == t.keys {
                        "="
                    } else {
                        ">"
                    },
                    t.keys,
                    r.error,
                    if r.error <= t.error {
                        "≤"
                    } else if within {
                        "≤ (to one f32 step)"
                    } else {
                        ">"
                    },
                    t.error,
                    match verdict {
                        Verdict::Met => "met",
                        Verdict::Fewest => "the same keys, the fewest possible",
                        Verdict::Tie => "tie (the same keys)",
                        Verdict::NotMet => "NOT met",
                    },
                );
                fewer_than_transform = Some(verdict);
            }
        }
        let cubic = ["--interpolation".to_string(), "cubic".to_string()];
        let grid_cubic = bake(&input.path, &out("grid_cubic"), input.speed, &cubic)
            .ok()
            .map(|b| row(&b.output, None));
        if let Some(g) = &grid_cubic {
            print_row("grid cubic", g, length);
        }
        let tolerance = format!("{:e}", 1e-3 * length);
        let mut cubic_third = None;
        if let Some(r) = fit(
            "fit_cubic",
            fit_flags(&["--interpolation", "cubic", "--tolerance", &tolerance]),
        ) {
            print_row("fit cubic @ 1e-3 L", &r, length);
            if let Some(g) = &grid_cubic {
                let met = 3 * r.keys <= g.keys;
                println!(
                    "  goal: {} keys {} 1/3 of grid cubic's {}: {}",
                    r.keys,
                    if met { "≤" } else { ">" },
                    g.keys,
                    if met { "met" } else { "NOT met" },
                );
                cubic_third = Some(if met { Verdict::Met } else { Verdict::NotMet });
            }
        }
        goals.push((
            name.clone(),
            Goals {
                fewer_than_transform,
                cubic_third,
            },
        ));
    }
    if !unbaked.is_empty() {
        println!(
            "NOTE: no translation channel baked (nothing to measure; a followed mover's source is \
             a spline, not a channel) in {}",
            unbaked.join(", ")
        );
    }
    if let Some(e) = &fit_unsupported {
        println!("NOTE: the fit rows are skipped: this arcbake has no --keys fit ({e})");
    }
    if let Some(keep) = std::env::var_os("ARCBAKE_BENCH_KEEP") {
        for entry in std::fs::read_dir(dir.path()).expect("the outputs") {
            let p = entry.expect("an output").path();
            std::fs::copy(&p, Path::new(&keep).join(p.file_name().unwrap())).expect("keep a copy");
        }
    }

    println!();
    let verdict = |f: fn(&Goals) -> Option<Verdict>| {
        let measured: Vec<_> = goals
            .iter()
            .filter_map(|(n, g)| f(g).map(|v| (n.as_str(), v)))
            .collect();
        let with = |v: Verdict| -> Vec<&str> {
            measured.iter().filter(|m| m.1 == v).map(|m| m.0).collect()
        };
        let (fewest, ties, failed) = (
            with(Verdict::Fewest),
            with(Verdict::Tie),
            with(Verdict::NotMet),
        );
        if measured.is_empty() {
            return "not measured".to_string();
        }
        let mut out = format!(
            "met on {} of {} files",
            with(Verdict::Met).len(),
            measured.len()
        );
        if !fewest.is_empty() {
            out += &format!(
                "; the same keys, the fewest any LINEAR output within that error can have, on \
                 {}: {}",
                fewest.len(),
                fewest.join(", ")
            );
        }
        if !ties.is_empty() {
            out += &format!("; the same keys on {}: {}", ties.len(), ties.join(", "));
        }
        if !failed.is_empty() {
            out += &format!("; NOT met on {}: {}", failed.len(), failed.join(", "));
        }
        out
    };
    println!(
        "goal: fit within glTF-Transform's error with fewer keys than it: {}",
        verdict(|g| g.fewer_than_transform)
    );
    println!(
        "goal: fit cubic at 1e-3 of the path length with at most 1/3 of grid cubic's keys: {}",
        verdict(|g| g.cubic_third)
    );
}
