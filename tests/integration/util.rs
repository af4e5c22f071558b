//! Test harness: run the real binary in scratch folders, find the corpus, and check a baked
//! file against its source the way a user would.

use std::ffi::OsStr;
use std::path::{Path, PathBuf};
use std::process::Command;

use arcbake::{Asset, ChannelInfo, SpeedCurve, Target, Track};
use serde_json::Value;

/// The outcome of one run of the binary.
pub(crate) struct Run {
    pub code: i32,
    pub stdout: String,
    pub stderr: String,
}

/// Runs `arcbake` with `args`.
pub(crate) fn run<I, S>(args: I) -> Run
where
    I: IntoIterator<Item = S>,
    S: AsRef<OsStr>,
{
    let out = Command::new(env!("CARGO_BIN_EXE_arcbake"))
        .args(args)
        .output()
        .expect("the binary runs");
    Run {
        code: out.status.code().unwrap_or(-1),
        stdout: String::from_utf8_lossy(&out.stdout).into_owned(),
        stderr: String::from_utf8_lossy(&out.stderr).into_owned(),
    }
}

/// Runs `arcbake` and asserts it succeeds.
pub(crate) fn run_ok<I, S>(args: I) -> Run
where
    I: IntoIterator<Item = S>,
    S: AsRef<OsStr>,
{
    let args: Vec<S> = args.into_iter().collect();
    let shown: Vec<String> = args
        .iter()
        .map(|a| a.as_ref().to_string_lossy().into_owned())
        .collect();
    let r = run(args);
    assert_eq!(
        r.code,
        0,
        "arcbake {} failed:\n{}",
        shown.join(" "),
        r.stderr
    );
    r
}

/// A fresh folder for a test's outputs under `target/tmp/outputs/`. CI runs the Khronos
/// validator over everything in there.
pub(crate) fn out_dir(test: &str) -> PathBuf {
    fresh(
        Path::new(env!("CARGO_TARGET_TMPDIR"))
            .join("outputs")
            .join(test),
    )
}

/// A fresh scratch folder for inputs a test writes (not validated: they may be broken on
/// purpose).
pub(crate) fn scratch(test: &str) -> PathBuf {
    fresh(
        Path::new(env!("CARGO_TARGET_TMPDIR"))
            .join("scratch")
            .join(test),
    )
}

fn fresh(dir: PathBuf) -> PathBuf {
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("create test folder");
    dir
}

/// The project's `samples/` folder.
pub(crate) fn samples() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("samples")
}

/// The shared corpus: `$ARCBAKE_CORPUS`, else `../shared/corpus` next to the project. When it is
/// absent the calling test says so and passes, unless `ARCBAKE_REQUIRE_CORPUS=1` (set by CI
/// where the corpus exists), which makes it fail.
pub(crate) fn corpus() -> Option<PathBuf> {
    let dir = std::env::var_os("ARCBAKE_CORPUS")
        .map(PathBuf::from)
        .unwrap_or_else(|| Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/corpus"));
    if dir.is_dir() {
        return Some(dir);
    }
    if std::env::var("ARCBAKE_REQUIRE_CORPUS").as_deref() == Ok("1") {
        panic!("the corpus is required but absent at {}", dir.display());
    }
    eprintln!(
        "NOTE: corpus absent at {} (set ARCBAKE_CORPUS); skipping the corpus checks",
        dir.display()
    );
    None
}

/// A tool or folder a test needs is missing. Where `scripts/test` found it, it set `var`
/// (`ARCBAKE_REQUIRE_CORPUS`, `ARCBAKE_REQUIRE_NODE_TOOLS`, `ARCBAKE_REQUIRE_SCRIPT`, …) to `1`,
/// and the test fails naming `what`; else it prints a note, and the caller skips.
pub(crate) fn missing(var: &str, what: &str) {
    if std::env::var(var).as_deref() == Ok("1") {
        panic!("{what} is required ({var}=1) but missing");
    }
    eprintln!("NOTE: {what} is missing; skipping");
}

/// Every `.gltf`/`.glb` under `dir` (recursively), sorted, except `invalid/`.
pub(crate) fn gltf_files(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).expect("read dir").flatten() {
            let p = e.path();
            if p.is_dir() {
                if p.file_name() != Some(OsStr::new("invalid")) {
                    stack.push(p);
                }
            } else if matches!(
                p.extension().and_then(OsStr::to_str),
                Some("gltf") | Some("glb")
            ) {
                out.push(p);
            }
        }
    }
    out.sort();
    out
}

/// What a bake was asked to do, for [`check_bake`].
pub(crate) struct Expect {
    pub speed: SpeedCurve,
    pub cubic: bool,
    /// Expected end time per baked channel, if not the source's.
    pub duration: Option<f32>,
    pub keep_original: bool,
}

impl Default for Expect {
    fn default() -> Self {
        Expect {
            speed: SpeedCurve::Constant,
            cubic: false,
            duration: None,
            keep_original: false,
        }
    }
}

/// Summary of what [`check_bake`] saw.
#[derive(Debug, Default)]
pub(crate) struct Checked {
    /// Channels re-timed with a baked node.
    pub retimed: usize,
    pub baked: usize,
    pub worst_profile: f64,
    pub worst_path: f64,
}

fn translation_tracks(asset: &Asset) -> Vec<(ChannelInfo, Option<Track>)> {
    asset
        .channels()
        .expect("channels")
        .into_iter()
        .map(|c| {
            let t =
                (c.target == Target::Translation).then(|| asset.track(&c).expect("track reads"));
            (c, t)
        })
        .collect()
}

/// Checks `output` against `input` as a user would:
///
/// - the output re-reads, with arcbake and independently with the `gltf` crate;
/// - every top-level part other than animations, accessors, buffer views and buffers is
///   value-equal (image URIs may be rewritten when the output is in another folder);
/// - accessors used by meshes and skins hold the same bytes;
/// - channels that are not baked read back with the same keys, or, when they move with a baked
///   node (`--retime subtree`, the default), are re-timed: same interpolation and width,
///   strictly increasing times, the source's first and last values;
/// - baked channels start and end at the source's times and positions, and their normalized
///   distance along the source path follows `S(τ)` within 1e-3 (LINEAR, 30 fps) or 1e-4
///   (CUBICSPLINE), while staying on the path.
pub(crate) fn check_bake(input: &Path, output: &Path, expect: &Expect) -> Checked {
    let a = arcbake::load(input).expect("input loads");
    // The output's relative URIs lead back to the input's folder when it is elsewhere.
    let access = arcbake::Access::for_file(output).allow(input.parent());
    let b = arcbake::load_with(output, &access)
        .unwrap_or_else(|e| panic!("output does not re-read: {e}"));
    reread_with_gltf_crate(output);
    let (ja, jb) = (a.json(), b.json());
    let same_dir = input.parent().map(std::path::absolute).transpose().ok()
        == output.parent().map(std::path::absolute).transpose().ok();
    for (k, v) in ja.as_object().expect("object") {
        if matches!(
            k.as_str(),
            "animations" | "accessors" | "bufferViews" | "buffers"
        ) {
            continue;
        }
        let gltf_output = output.extension().is_some_and(|e| e == "gltf");
        if k == "images" && !(same_dir && gltf_output) {
            // Images may be rewritten, copied, or embedded into a GLB (a buffer view, with the
            // mimeType the bytes show): nothing else of them changes.
            let strip = |v: &Value, source: &Value| -> Vec<Value> {
                v.as_array()
                    .into_iter()
                    .flatten()
                    .zip(source.as_array().into_iter().flatten())
                    .map(|(i, s)| {
                        let mut i = i.clone();
                        if let Some(m) = i.as_object_mut() {
                            m.shift_remove("uri");
                            if s.get("bufferView").is_none() {
                                m.shift_remove("bufferView");
                            }
                            if s.get("mimeType").is_none() {
                                m.shift_remove("mimeType");
                            }
                        }
                        i
                    })
                    .collect()
            };
            assert_eq!(
                strip(v, v),
                strip(&jb[k], v),
                "images changed beyond their URIs"
            );
            continue;
        }
        assert_eq!(Some(v), jb.get(k), "top-level '{k}' changed");
    }
    for k in jb.as_object().expect("object").keys() {
        assert!(ja.get(k).is_some(), "output has a new top-level '{k}'");
    }
    check_mesh_data(&a, &b);

    let before = translation_tracks(&a);
    let after = b.channels().expect("output channels");
    let na = before.len();
    let mut checked = Checked::default();
    let drivers = drivers(&a, &b, &before, &after, expect.keep_original);
    // The channels of the original animations keep their positions in the output.
    for (i, (ca, track)) in before.iter().enumerate() {
        let cb = &after[i];
        assert_eq!(
            (ca.animation, ca.channel, ca.node),
            (cb.animation, cb.channel, cb.node)
        );
        let baked_channel = if expect.keep_original {
            let copy = match &ca.animation_name {
                Some(n) => format!("{n}.baked"),
                None => format!("animation_{}.baked", ca.animation),
            };
            after[na..].iter().find(|c| {
                c.animation_name.as_deref() == Some(copy.as_str()) && c.channel == ca.channel
            })
        } else {
            Some(cb)
        };
        let source_data = a.channel_data(ca).expect("source data");
        let changed =
            baked_channel.is_some_and(|c| b.channel_data(c).expect("data") != source_data);
        let moved = changed && drivers.contains(&i);
        if changed && !moved {
            let data = b
                .channel_data(baked_channel.expect("changed"))
                .expect("data");
            retimed_like(&source_data, &data, &ca.place());
            checked.retimed += 1;
            continue;
        }
        if !moved {
            if !expect.keep_original {
                assert_eq!(
                    source_data,
                    b.channel_data(cb).expect("output data"),
                    "{} ({}) changed though it was not baked",
                    ca.place(),
                    ca.target.name()
                );
            }
            continue;
        }
        if expect.keep_original {
            assert_eq!(
                source_data,
                b.channel_data(cb).expect("data"),
                "the original changed"
            );
        }
        let source = track.as_ref().expect("translation");
        let baked = b.track(baked_channel.expect("baked")).expect("baked track");
        assert_eq!(baked.start(), source.start(), "{}: start time", ca.place());
        let end = expect.duration.map_or(source.end(), |d| source.start() + d);
        assert_eq!(baked.end(), end, "{}: end time", ca.place());
        assert_eq!(
            baked.values()[0],
            source.values()[0],
            "{}: start position",
            ca.place()
        );
        assert_eq!(
            baked.values().last(),
            source.values().last(),
            "{}: end position",
            ca.place()
        );
        let d = moving_deviation(source, &baked, &expect.speed);
        // Rounding positions to f32 alone can cause `quantization`; it is far below the
        // tolerance for real motion (paths under 1024 ulps are skipped as noise).
        let tol = if expect.cubic { 1e-4 } else { 1e-3 } + d.quantization;
        assert!(
            d.profile < tol,
            "{}: distance along the path is off S(τ) by {:e} (tolerance {tol:e})",
            ca.place(),
            d.profile
        );
        if expect.cubic || source.interpolation() == arcbake::Interpolation::Linear {
            assert!(
                d.path < 1e-4,
                "{}: left the path by {:e} of its length",
                ca.place(),
                d.path
            );
        }
        checked.baked += 1;
        checked.worst_profile = checked.worst_profile.max(d.profile);
        checked.worst_path = checked.worst_path.max(d.path);
    }
    checked
}

/// The indices (into `before`) of the translation channels baked as drivers: those that changed
/// and have no ancestor whose translation changed in the same animation, and are not skin
/// joints (whose translations move with a driver above them, or not at all).
fn drivers(
    a: &Asset,
    b: &Asset,
    before: &[(ChannelInfo, Option<Track>)],
    after: &[ChannelInfo],
    keep_original: bool,
) -> std::collections::BTreeSet<usize> {
    let json = a.json();
    let nodes = json["nodes"].as_array().map_or(0, Vec::len);
    let mut parent = vec![None; nodes];
    for (i, n) in json["nodes"].as_array().into_iter().flatten().enumerate() {
        for c in n["children"].as_array().into_iter().flatten() {
            if let Some(c) = c.as_u64() {
                parent[c as usize] = Some(i);
            }
        }
    }
    let mut joint = vec![false; nodes];
    for skin in json["skins"].as_array().into_iter().flatten() {
        for j in skin["joints"].as_array().into_iter().flatten() {
            if let Some(j) = j.as_u64() {
                joint[j as usize] = true;
            }
        }
    }
    let na = before.len();
    let changed: Vec<bool> = before
        .iter()
        .enumerate()
        .map(|(i, (ca, _))| {
            if ca.target != Target::Translation {
                return false;
            }
            let out = if keep_original {
                let copy = match &ca.animation_name {
                    Some(n) => format!("{n}.baked"),
                    None => format!("animation_{}.baked", ca.animation),
                };
                after[na..].iter().find(|c| {
                    c.animation_name.as_deref() == Some(copy.as_str()) && c.channel == ca.channel
                })
            } else {
                Some(&after[i])
            };
            out.is_some_and(|c| {
                b.channel_data(c).expect("data") != a.channel_data(ca).expect("data")
            })
        })
        .collect();
    (0..na)
        .filter(|&i| {
            let ca = &before[i].0;
            let Some(node) = ca.node else { return false };
            if !changed[i] || joint[node] {
                return false;
            }
            let mut up = parent[node];
            while let Some(p) = up {
                let above = (0..na).any(|j| {
                    changed[j]
                        && before[j].0.animation == ca.animation
                        && before[j].0.node == Some(p)
                });
                if above {
                    return false;
                }
                up = parent[p];
            }
            true
        })
        .collect()
}

/// A re-timed channel: same interpolation and width, strictly increasing times, and the
/// source's first and last values.
fn retimed_like(source: &arcbake::ChannelData, out: &arcbake::ChannelData, place: &str) {
    assert_eq!(
        source.interpolation, out.interpolation,
        "{place}: interpolation"
    );
    assert_eq!(source.components, out.components, "{place}: components");
    assert!(
        out.times.windows(2).all(|p| p[0] < p[1]),
        "{place}: re-timed times not strictly increasing"
    );
    let per = |d: &arcbake::ChannelData| {
        let k = if d.interpolation == arcbake::Interpolation::CubicSpline {
            3
        } else {
            1
        };
        d.values.len() / (d.times.len() * k)
    };
    let width = per(source);
    assert_eq!(width, per(out), "{place}: values per key");
    let value = |d: &arcbake::ChannelData, k: usize| {
        let cubic = usize::from(d.interpolation == arcbake::Interpolation::CubicSpline);
        let start = (k * (1 + 2 * cubic) + cubic) * width;
        d.values[start..start + width].to_vec()
    };
    // Source keys the warp sends to one stored time (the last of them stays) may change which
    // value comes first or last only when they share a time; the ends are kept otherwise.
    assert_eq!(value(source, 0), value(out, 0), "{place}: first value");
    let (ns, no) = (source.times.len(), out.times.len());
    assert_eq!(
        value(source, ns - 1),
        value(out, no - 1),
        "{place}: last value"
    );
}

/// Accessors that meshes and skins use must hold the same bytes and JSON (but the buffer view
/// index and offset, which may move when replaced data is cut out).
fn check_mesh_data(a: &Asset, b: &Asset) {
    let mut used = Vec::new();
    for mesh in a.json()["meshes"].as_array().into_iter().flatten() {
        for prim in mesh["primitives"].as_array().into_iter().flatten() {
            if let Some(attrs) = prim["attributes"].as_object() {
                used.extend(attrs.values().filter_map(Value::as_u64));
            }
            used.extend(prim["indices"].as_u64());
            for t in prim["targets"].as_array().into_iter().flatten() {
                used.extend(
                    t.as_object()
                        .into_iter()
                        .flatten()
                        .filter_map(|(_, v)| v.as_u64()),
                );
            }
        }
    }
    for skin in a.json()["skins"].as_array().into_iter().flatten() {
        used.extend(skin["inverseBindMatrices"].as_u64());
    }
    let (ja, jb) = (a.json(), b.json());
    for i in used {
        let i = i as usize;
        let (xa, xb) = (&ja["accessors"][i], &jb["accessors"][i]);
        let strip = |v: &Value| {
            let mut v = v.clone();
            v.as_object_mut().map(|m| m.shift_remove("bufferView"));
            v
        };
        assert_eq!(
            strip(xa),
            strip(xb),
            "accessor {i} (mesh or skin data) changed"
        );
        assert_eq!(
            view_bytes(a, xa),
            view_bytes(b, xb),
            "accessor {i}'s bytes changed"
        );
    }
}

fn view_bytes(asset: &Asset, acc: &Value) -> Option<Vec<u8>> {
    let v = &asset.json()["bufferViews"][acc["bufferView"].as_u64()? as usize];
    let data = asset.buffer_bytes(v["buffer"].as_u64()? as usize)?;
    let off = v["byteOffset"].as_u64().unwrap_or(0) as usize;
    let len = v["byteLength"].as_u64()? as usize;
    Some(data[off..off + len].to_vec())
}

/// Reads the file with the `gltf` crate, an independent reader, and decodes every animation
/// sampler (translation, rotation, scale and weights). Files the crate refuses by design are
/// skipped: those with `extensionsRequired` outside its short list or with
/// `KHR_animation_pointer` channels (design.md §2).
pub(crate) fn reread_with_gltf_crate(path: &Path) {
    // Only the document is wanted: any URI may lead anywhere.
    let doc = arcbake::load_with(path, &arcbake::Access::new("/"))
        .expect("loads")
        .json()
        .clone();
    let required = doc["extensionsRequired"]
        .as_array()
        .is_some_and(|r| !r.is_empty());
    let pointer = doc["extensionsUsed"]
        .as_array()
        .is_some_and(|u| u.iter().any(|e| e == "KHR_animation_pointer"));
    if required || pointer {
        return;
    }
    let g =
        gltf::Gltf::open(path).unwrap_or_else(|e| panic!("gltf crate: {}: {e}", path.display()));
    let buffers = gltf::import_buffers(&g.document, path.parent(), g.blob.clone())
        .unwrap_or_else(|e| panic!("gltf crate buffers: {}: {e}", path.display()));
    for anim in g.document.animations() {
        for ch in anim.channels() {
            let r = ch.reader(|b| Some(&buffers[b.index()].0[..]));
            let n = r.read_inputs().expect("inputs").count();
            let outputs = r.read_outputs().expect("outputs");
            let m = match outputs {
                gltf::animation::util::ReadOutputs::Translations(t) => t.count(),
                gltf::animation::util::ReadOutputs::Rotations(r) => r.into_f32().count(),
                gltf::animation::util::ReadOutputs::Scales(s) => s.count(),
                gltf::animation::util::ReadOutputs::MorphTargetWeights(w) => w.into_f32().count(),
            };
            assert!(n > 0 && m > 0, "{}: empty sampler", path.display());
        }
    }
}

/// The one file's entry of a `--report` written by a single-input bake (the report's
/// `files[0]`, with the tool and version of the whole report checked).
pub(crate) fn file_report(path: &Path) -> Value {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let v: Value = serde_json::from_str(&text).expect("the report is JSON");
    assert_eq!(v["tool"], "arcbake");
    let files = v["files"].as_array().expect("files");
    assert_eq!(files.len(), 1, "one file in the report");
    files[0].clone()
}

/// The moving stretches of `track` between its holds (two or more equal consecutive keys over a
/// positive time, with nil tangents for CUBICSPLINE), as `(first, last)` keys.
pub(crate) fn moving_stretches(track: &arcbake::Track) -> Vec<(usize, usize)> {
    let (t, v) = (track.times(), track.values());
    let cubic = track.interpolation() == arcbake::Interpolation::CubicSpline;
    let still = |k: usize| {
        v[k] == v[k + 1]
            && (!cubic
                || (track.out_tangents()[k] == glam::Vec3::ZERO
                    && track.in_tangents()[k + 1] == glam::Vec3::ZERO))
    };
    let mut out = Vec::new();
    let mut k = 0;
    let mut from = 0;
    while k + 1 < t.len() {
        if still(k) {
            let a = k;
            while k + 1 < t.len() && still(k) {
                k += 1;
            }
            if t[k] > t[a] {
                if a > from {
                    out.push((from, a));
                }
                from = k;
            }
        } else {
            k += 1;
        }
    }
    if from + 1 < t.len() {
        out.push((from, t.len() - 1));
    }
    out
}

/// The largest coefficient of variation of the speed of `track`'s moving stretches (its holds
/// are not motion).
pub(crate) fn moving_cv(track: &arcbake::Track) -> f64 {
    moving_stretches(track)
        .into_iter()
        .map(|(a, b)| track.keys_between(a, b).speed_stats().cv)
        .fold(0.0, f64::max)
}

/// The deviation of `baked` from `source` under `speed`, measured on each moving stretch on its
/// own when the bake kept the source's holds (as many stretches in both), on the whole track
/// when it dropped them: the worst of each measure.
fn moving_deviation(
    source: &arcbake::Track,
    baked: &arcbake::Track,
    speed: &arcbake::SpeedCurve,
) -> arcbake::Deviation {
    let (from, to) = (moving_stretches(source), moving_stretches(baked));
    if from.len() < 2 || from.len() != to.len() {
        return arcbake::deviation(source, baked, speed, 8).expect("a path with duration");
    }
    let mut worst = arcbake::Deviation::default();
    for (&(a, b), &(c, d)) in from.iter().zip(&to) {
        let part = arcbake::deviation(
            &source.keys_between(a, b),
            &baked.keys_between(c, d),
            speed,
            8,
        )
        .expect("a stretch with duration");
        worst.profile = worst.profile.max(part.profile);
        worst.path = worst.path.max(part.path);
        worst.quantization = worst.quantization.max(part.quantization);
        worst.samples += part.samples;
    }
    worst
}
