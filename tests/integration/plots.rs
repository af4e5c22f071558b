//! Before/after pictures: decoded and looked at the way a reader would, in numbers.

use std::path::Path;

use arcbake::{AFTER_COLOR, BEFORE_COLOR, PLOT_SIZE};
use image::RgbImage;

use crate::fleet;
use crate::util::{out_dir, run, run_ok, samples, scratch};

fn open(path: &Path) -> RgbImage {
    image::open(path)
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
        .to_rgb8()
}

fn near(p: &image::Rgb<u8>, c: [u8; 3]) -> bool {
    p.0.iter().zip(c).all(|(&a, b)| a.abs_diff(b) <= 12)
}

/// Pixels of colour `c` in the box `x0..x1 × y0..y1` (fractions of the page).
fn count(img: &RgbImage, c: [u8; 3], (x0, x1): (f64, f64), (y0, y1): (f64, f64)) -> usize {
    let (w, h) = (f64::from(img.width()), f64::from(img.height()));
    let mut n = 0;
    for y in (y0 * h) as u32..(y1 * h) as u32 {
        for x in (x0 * w) as u32..(x1 * w) as u32 {
            n += usize::from(near(img.get_pixel(x, y), c));
        }
    }
    n
}

/// Rows of the box holding a pixel of colour `c`.
fn rows(img: &RgbImage, c: [u8; 3], (x0, x1): (f64, f64), (y0, y1): (f64, f64)) -> usize {
    let (w, h) = (f64::from(img.width()), f64::from(img.height()));
    ((y0 * h) as u32..(y1 * h) as u32)
        .filter(|&y| ((x0 * w) as u32..(x1 * w) as u32).any(|x| near(img.get_pixel(x, y), c)))
        .count()
}

#[test]
fn a_png_shows_before_and_after_where_the_timing_changed() {
    let dir = out_dir("plot_png");
    let source = samples().join("uneven_linear.gltf");
    let png = dir.join("patrol.png");
    let r = run_ok([
        "plot",
        source.to_str().unwrap(),
        "-o",
        png.to_str().unwrap(),
    ]);
    assert!(r.stderr.contains("patrol.png"), "{}", r.stderr);
    let img = open(&png);
    assert_eq!((img.width(), img.height()), PLOT_SIZE);
    let white = img.pixels().filter(|p| p.0 == [255, 255, 255]).count();
    let total = (img.width() * img.height()) as usize;
    assert!(
        white < total * 97 / 100,
        "not blank: {white} of {total} white"
    );
    assert!(white > total / 2, "mostly background");
    // One channel fills the page: three panels side by side, left to right speed, distance,
    // the path from above. Their right parts hold no legend.
    let speed = ((0.2, 0.32), (0.08, 0.9));
    let distance = ((0.53, 0.65), (0.08, 0.9));
    let plan = ((0.67, 1.0), (0.05, 0.95));
    // Speed: before jumps between levels (many rows), after is one flat line.
    let (b, a) = (
        rows(&img, BEFORE_COLOR, speed.0, speed.1),
        rows(&img, AFTER_COLOR, speed.0, speed.1),
    );
    assert!(
        b > 40 && a > 0 && a < 6,
        "speed rows: before {b}, after {a}"
    );
    // Distance: both curves rise through the panel, apart from each other.
    let (b, a) = (
        count(&img, BEFORE_COLOR, distance.0, distance.1),
        count(&img, AFTER_COLOR, distance.0, distance.1),
    );
    assert!(b > 100 && a > 100, "distance pixels: before {b}, after {a}");
    // Path from above: dots of both.
    assert!(count(&img, BEFORE_COLOR, plan.0, plan.1) > 300);
    assert!(count(&img, AFTER_COLOR, plan.0, plan.1) > 200);

    // The file against itself: nothing changed, nothing drawn in either colour.
    let same = dir.join("same.png");
    run_ok([
        "plot",
        source.to_str().unwrap(),
        source.to_str().unwrap(),
        "-o",
        same.to_str().unwrap(),
    ]);
    let img = open(&same);
    assert_eq!((img.width(), img.height()), PLOT_SIZE);
    assert_eq!(count(&img, BEFORE_COLOR, (0.0, 1.0), (0.0, 1.0)), 0);
    assert_eq!(count(&img, AFTER_COLOR, (0.0, 1.0), (0.0, 1.0)), 0);

    // The file against its bake: as when baked in memory.
    let baked = dir.join("patrol.glb");
    run_ok([
        "bake",
        source.to_str().unwrap(),
        "-o",
        baked.to_str().unwrap(),
        "-q",
    ]);
    let given = dir.join("given.png");
    run_ok([
        "plot",
        source.to_str().unwrap(),
        baked.to_str().unwrap(),
        "-o",
        given.to_str().unwrap(),
    ]);
    let (a, b) = (open(&png), open(&given));
    let differ = a.pixels().zip(b.pixels()).filter(|(p, q)| p != q).count();
    assert!(
        differ < total / 100,
        "{differ} pixels differ (the heading names the file)"
    );
}

#[test]
fn svg_and_pages() {
    let dir = scratch("plot_svg");
    let source = samples().join("cubic_orbit.glb");
    let svg = dir.join("orbit.svg");
    run_ok([
        "plot",
        source.to_str().unwrap(),
        "-o",
        svg.to_str().unwrap(),
        "--speed",
        "ease-in-out",
    ]);
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(
        text.starts_with("<svg")
            && text.contains("width=\"1200\"")
            && text.contains("height=\"800\"")
    );
    for label in [
        "speed (units/s)",
        "time (s)",
        "target S(τ)",
        "before",
        "after",
        "ease-in-out",
    ] {
        assert!(text.contains(label), "the SVG has no {label:?}");
    }
    let hex = |c: [u8; 3]| format!("#{:02X}{:02X}{:02X}", c[0], c[1], c[2]);
    assert!(
        text.to_uppercase().contains(&hex(BEFORE_COLOR))
            && text.to_uppercase().contains(&hex(AFTER_COLOR))
    );

    // Five channels: two a page, three pages.
    let many = dir.join("five.glb");
    fleet::scene(9, 5, 120, false, "Five").write_glb(&many);
    let png = dir.join("five.png");
    let r = run_ok(["plot", many.to_str().unwrap(), "-o", png.to_str().unwrap()]);
    for page in ["five.png", "five-2.png", "five-3.png"] {
        let p = dir.join(page);
        assert!(r.stderr.contains(page), "{}", r.stderr);
        let img = open(&p);
        assert_eq!((img.width(), img.height()), PLOT_SIZE);
        assert!(
            count(&img, AFTER_COLOR, (0.0, 1.0), (0.0, 1.0)) > 500,
            "{page} has curves"
        );
    }
    assert!(!dir.join("five-4.png").exists());

    // A picture must be .png or .svg; bad inputs fail; nothing written.
    let r = run([
        "plot",
        source.to_str().unwrap(),
        "-o",
        dir.join("x.jpg").to_str().unwrap(),
    ]);
    assert_eq!(r.code, 2, "a usage error");
    assert!(
        r.stderr.contains("x.jpg") && r.stderr.contains(".png or .svg"),
        "{}",
        r.stderr
    );
    let broken = dir.join("broken.gltf");
    std::fs::write(&broken, "[").unwrap();
    let r = run([
        "plot",
        broken.to_str().unwrap(),
        "-o",
        dir.join("y.png").to_str().unwrap(),
    ]);
    assert_eq!(r.code, 1);
    assert!(r.stderr.contains("broken.gltf"), "{}", r.stderr);
    assert!(!dir.join("x.jpg").exists() && !dir.join("y.png").exists());
}

#[test]
fn bake_plot_draws_one_picture_per_baked_file() {
    let dir = scratch("plot_batch");
    let input = dir.join("assets");
    fleet::write_fleet(&input, 4, 21);
    std::fs::write(input.join("props/small/broken.glb"), b"nope").unwrap();
    let out = out_dir("plot_batch");
    let plots = dir.join("plots");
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
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&report).unwrap()).unwrap();
    let mut pictures = 0;
    for f in v["files"].as_array().unwrap() {
        let listed = f["plots"].as_array().unwrap();
        if f["status"] == "failed" {
            assert!(listed.is_empty());
            continue;
        }
        let rel = Path::new(f["input"].as_str().unwrap())
            .strip_prefix(&input)
            .unwrap()
            .to_path_buf();
        let expected = plots.join(format!("{}.png", rel.display()));
        assert_eq!(listed[0].as_str().unwrap(), expected.to_str().unwrap());
        for p in listed {
            let img = open(Path::new(p.as_str().unwrap()));
            assert_eq!((img.width(), img.height()), PLOT_SIZE);
            pictures += 1;
        }
    }
    assert!(pictures >= 4, "{pictures}");
    assert!(!plots.join("props/small/broken.glb.png").exists());
}
