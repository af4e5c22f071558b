//! `--keys fit` and the cubic keys at the source's key reach times, measured densely against the
//! exact motion computed here on its own: the point of the source path at arc length `S(τ)·L`
//! (arc length from a 1e-12 table, not the one the bake used).

use glam::{DVec3, Vec3};

use super::*;
use crate::math::spline::catmull_rom;

/// Instants per key interval at which the played motion is compared with the exact one.
const DENSE: usize = 200;

/// 1 unit along x in 2 s, then 2 units along y in 1 s (open, LINEAR, one corner).
fn polyline() -> Track {
    Track::linear(
        vec![0.0, 2.0, 3.0],
        vec![Vec3::ZERO, Vec3::X, Vec3::new(1.0, 2.0, 0.0)],
    )
    .unwrap()
}

/// A closed square of side 2, unevenly timed (LINEAR, four corners).
fn square() -> Track {
    Track::linear(
        vec![0.0, 0.5, 2.0, 2.3, 4.0],
        vec![
            Vec3::ZERO,
            Vec3::new(2.0, 0.0, 0.0),
            Vec3::new(2.0, 0.0, 2.0),
            Vec3::new(0.0, 0.0, 2.0),
            Vec3::ZERO,
        ],
    )
    .unwrap()
}

/// `segments` of a circle of radius 2 (closed when `turn` is 1), as CUBICSPLINE keys 0.4 s and
/// 1.3 s apart in turn, with exact tangents.
fn arc(segments: usize, turn: f32) -> Track {
    let mut times = Vec::new();
    let mut t = 0.0f32;
    for i in 0..=segments {
        times.push(t);
        t += if i % 2 == 0 { 0.4 } else { 1.3 };
    }
    let dtheta = std::f32::consts::TAU * turn / segments as f32;
    let (mut values, mut ins, mut outs) = (Vec::new(), Vec::new(), Vec::new());
    for i in 0..=segments {
        let theta = dtheta * i as f32;
        values.push(Vec3::new(2.0 * theta.cos(), 2.0 * theta.sin(), 0.0));
        let dir = Vec3::new(-theta.sin(), theta.cos(), 0.0) * 2.0 * dtheta;
        let before = if i > 0 { times[i] - times[i - 1] } else { 1.0 };
        let after = if i < segments {
            times[i + 1] - times[i]
        } else {
            1.0
        };
        ins.push(dir / before);
        outs.push(dir / after);
    }
    Track::cubic(times, values, ins, outs).unwrap()
}

/// The largest distance between `baked` as a viewer plays it and the exact motion along
/// `source`'s path under `speed`, at its keys and [`DENSE`] instants inside each interval.
fn dense_error(source: &Track, baked: &Track, speed: &SpeedCurve) -> f64 {
    let path = source.path();
    let table = ArclenTable::new(&path, Method::Gauss, 1e-12);
    let length = table.length();
    let (t0, t1) = (f64::from(baked.start()), f64::from(baked.end()));
    let exact = |t: f64| {
        let tau = ((t - t0) / (t1 - t0)).clamp(0.0, 1.0);
        path.eval(table.inv_arclen(speed.eval(tau) * length))
    };
    let times = baked.times();
    let mut worst: f64 = 0.0;
    for w in times.windows(2) {
        let (a, b) = (f64::from(w[0]), f64::from(w[1]));
        for i in 0..=DENSE {
            let t = (a + (b - a) * i as f64 / DENSE as f64) as f32;
            let shown = baked.sample(t).as_dvec3();
            worst = worst.max(shown.distance(exact(f64::from(t))));
        }
    }
    worst
}

/// The four sources the tolerance tests run on: open and closed, LINEAR and CUBICSPLINE.
fn sources() -> [(&'static str, Track); 4] {
    [
        ("open polyline", polyline()),
        ("closed square", square()),
        ("open arc", arc(5, 0.6)),
        ("closed loop", arc(7, 1.0)),
    ]
}

/// The `f32` rounding of positions of magnitude about 2 (a few ulps).
const QUANTUM: f64 = 1e-6;

fn fitted(
    speed: &str,
    interpolation: OutputInterpolation,
    tolerance: Option<f64>,
) -> ReparamOptions {
    ReparamOptions {
        speed: speed.parse().unwrap(),
        interpolation,
        keys: KeyMode::Fit,
        tolerance,
        ..ReparamOptions::default()
    }
}

#[test]
fn fit_stays_within_the_tolerance_between_keys() {
    let sources = sources();
    for (name, source) in &sources {
        for speed in ["constant", "ease-in-out", "cubic-bezier:0.3,0,0.2,1"] {
            for interpolation in [OutputInterpolation::Linear, OutputInterpolation::Cubic] {
                for fraction in [None, Some(1e-3)] {
                    let grid = reparameterize(
                        source,
                        &ReparamOptions {
                            speed: speed.parse().unwrap(),
                            interpolation,
                            ..ReparamOptions::default()
                        },
                    )
                    .unwrap();
                    let tolerance = fraction.unwrap_or(DEFAULT_FIT_TOLERANCE) * grid.length;
                    let opts = fitted(speed, interpolation, fraction.map(|f| f * grid.length));
                    let out = reparameterize(source, &opts).unwrap();
                    let e = dense_error(source, &out.track, &opts.speed);
                    let label = format!("{name} {speed} {interpolation:?} {fraction:?}");
                    assert!(e <= tolerance + QUANTUM, "{label}: {e:e} > {tolerance:e}");
                    let reported = out.max_error.expect("a fit reports its error");
                    assert!(reported <= tolerance, "{label}: reported {reported:e}");
                    // The report is what a dense measurement finds (before f32 rounding).
                    assert!(
                        (reported - e).abs() <= 0.05 * tolerance + QUANTUM,
                        "{label}: reported {reported:e}, measured {e:e}"
                    );
                    assert!(
                        out.track.len() <= grid.track.len(),
                        "{label}: {} keys, the grid has {}",
                        out.track.len(),
                        grid.track.len()
                    );
                    assert_eq!(out.track.start(), source.start(), "{label}");
                    assert_eq!(out.track.end(), source.end(), "{label}");
                }
            }
        }
    }
}

#[test]
fn a_constant_speed_polyline_is_fitted_by_its_corners_alone() {
    for (source, corners) in [(polyline(), 3), (square(), 5)] {
        for interpolation in [OutputInterpolation::Linear, OutputInterpolation::Cubic] {
            let opts = fitted("constant", interpolation, None);
            let out = reparameterize(&source, &opts).unwrap();
            assert_eq!(out.track.len(), corners, "{interpolation:?}");
            // Each corner exactly as in the source.
            for v in source.values() {
                assert!(out.track.values().contains(v), "{v} lost");
            }
            assert!(dense_error(&source, &out.track, &opts.speed) < QUANTUM);
        }
    }
}

#[test]
fn cubic_fit_at_1e3_needs_at_most_a_third_of_the_grid() {
    for source in [arc(7, 1.0), arc(5, 0.6)] {
        for speed in ["constant", "ease-in-out"] {
            let grid = reparameterize(
                &source,
                &ReparamOptions {
                    speed: speed.parse().unwrap(),
                    interpolation: OutputInterpolation::Cubic,
                    ..ReparamOptions::default()
                },
            )
            .unwrap();
            let opts = fitted(speed, OutputInterpolation::Cubic, Some(1e-3 * grid.length));
            let out = reparameterize(&source, &opts).unwrap();
            assert!(
                out.track.len() * 3 <= grid.track.len(),
                "{speed}: {} keys, grid {}",
                out.track.len(),
                grid.track.len()
            );
        }
    }
}

/// Cubic output gets a key where each source key of a curved path is reached, so the Hermite
/// curves never span a point where the spline is not C2: the grid's cubic output of an
/// unevenly keyed loop stays within [`CUBIC_TOLERANCE`] of the length between keys.
#[test]
fn grid_cubic_output_has_a_key_where_each_source_key_is_reached() {
    let source = arc(7, 1.0);
    for speed in ["constant", "ease-in-out"] {
        for fps in [30.0, 10.0, 4.0] {
            let opts = ReparamOptions {
                speed: speed.parse().unwrap(),
                interpolation: OutputInterpolation::Cubic,
                fps,
                ..ReparamOptions::default()
            };
            let out = reparameterize(&source, &opts).unwrap();
            for v in &source.values()[1..7] {
                assert!(
                    out.track.values().iter().any(|w| w.distance(*v) < 1e-6),
                    "{speed} {fps}: no key at {v}"
                );
            }
            let e = dense_error(&source, &out.track, &opts.speed) / out.length;
            assert!(
                e <= CUBIC_TOLERANCE + QUANTUM,
                "{speed} at {fps} fps: {e:e} of the length"
            );
            // At 4 fps constant speed: 2.6e-6 measured; 1.5e-5 without the keys.
            if fps == 4.0 && speed == "constant" {
                assert!(e <= 5e-6, "{e:e}");
            }
        }
    }
}

#[test]
fn a_tolerance_too_fine_for_the_grid_budget_is_refused_naming_it() {
    let opts = fitted("ease-in-out", OutputInterpolation::Linear, Some(1e-13));
    let skip = reparameterize(&arc(7, 1.0), &opts).unwrap_err();
    assert_eq!(skip, Skip::ToleranceTooFine);
    let why = opts.refusal(skip).unwrap();
    assert!(why.contains("--tolerance 1e-13"), "{why}");
}

/// With 100,000 keys on one path the default accuracy (1e-6 of the length) would be a tenth
/// of the key spacing; held to 1e-4 of the mean spacing as well, the speed of a constant speed
/// bake (each interval's arc length over its stored `f32` duration) varies by at most 2e-4
/// (0.02 %).
#[test]
fn many_keys_on_one_path_are_evenly_spaced() {
    let points: Vec<DVec3> = (0..1000)
        .map(|i| {
            let a = i as f64 * 0.05;
            DVec3::new(
                10.0 * a.cos(),
                (3.0 * a).sin(),
                10.0 * a.sin() + 0.01 * i as f64,
            )
        })
        .collect();
    let path = catmull_rom(&points, false, 0.5, 0.0);
    let reference = ArclenTable::new(&path, Method::Gauss, 1e-13);
    let spread = |o: &ReparamOptions| {
        let out = reparameterize_path(&path, &[], 0.0, o).unwrap();
        let s: Vec<f64> = out.params.iter().map(|&u| reference.arclen(u)).collect();
        let t = out.track.times();
        let steps: Vec<f64> = s
            .windows(2)
            .zip(t.windows(2))
            .map(|(w, t)| (w[1] - w[0]) / f64::from(t[1] - t[0]))
            .collect();
        // The last interval ends at t1 exactly, not on the grid.
        let steps = &steps[..steps.len() - 1];
        let mean = steps.iter().sum::<f64>() / steps.len() as f64;
        let spread = steps
            .iter()
            .map(|d| (d / mean - 1.0).abs())
            .fold(0.0, f64::max);
        (steps.len(), spread)
    };
    // 999 segments over 999 s at 100 keys per second.
    let opts = ReparamOptions {
        fps: 100.0,
        ..ReparamOptions::default()
    };
    let (keys, held) = spread(&opts);
    assert!(keys >= 99_000, "{keys} keys");
    assert!(held <= 2e-4, "speed varies by {held:e}");
    // Without the spacing bound (as with --accuracy 1e-6), it does not hold (6.2e-4 measured).
    let (_, loose) = spread(&ReparamOptions {
        spacing_accuracy: None,
        ..opts
    });
    assert!(loose > 2e-4, "{loose:e} vs {held:e}");
}

/// A corner that turns so little that its vertex lies within the tolerance of its neighbours'
/// chord need not be a key: the fit measures the error where it is reached, so the interval
/// across it is held to the tolerance there too, where a chord strays most.
#[test]
fn shallow_corners_are_measured_not_forced() {
    // 20 keys along x, each 1 unit, with every other one raised by 1e-5: 19 shallow corners.
    let times: Vec<f32> = (0..20).map(|i| i as f32 * 0.25).collect();
    let values: Vec<Vec3> = (0..20)
        .map(|i| Vec3::new(i as f32, if i % 2 == 1 { 1e-5 } else { 0.0 }, 0.0))
        .collect();
    let source = Track::linear(times, values).unwrap();
    let opts = fitted("constant", OutputInterpolation::Linear, Some(1e-4));
    let out = reparameterize(&source, &opts).unwrap();
    assert_eq!(out.track.len(), 2, "{:?}", out.track.times());
    let e = dense_error(&source, &out.track, &opts.speed);
    assert!(e <= 1e-4, "{e:e}");
    // Finer than the corners' 1e-5, every corner is a key again, each exactly.
    let opts = fitted("constant", OutputInterpolation::Linear, Some(1e-6));
    let out = reparameterize(&source, &opts).unwrap();
    assert_eq!(out.track.len(), 20);
    assert_eq!(out.track.values(), source.values());
}

/// The grid reports its error too (whenever speeds are measured, as `reparameterize` does):
/// what a dense measurement of the written track finds, to a few percent of it and the error
/// of the bake's arc-length table (against which it measures); nil for a polyline at constant
/// speed, whose keys at its corners make it exact.
#[test]
fn the_grid_reports_the_error_a_dense_measurement_finds() {
    let sources = sources();
    for (name, source) in &sources {
        for speed in ["constant", "ease-in-out", "cubic-bezier:0.3,0,0.2,1"] {
            for interpolation in [OutputInterpolation::Linear, OutputInterpolation::Cubic] {
                let options = ReparamOptions {
                    speed: speed.parse().unwrap(),
                    interpolation,
                    ..ReparamOptions::default()
                };
                let out = reparameterize(source, &options).unwrap();
                let label = format!("{name} {speed} {interpolation:?}");
                let reported = out.max_error.expect("the grid reports its error");
                let measured = dense_error(source, &out.track, &options.speed);
                let straight = source.interpolation() == Interpolation::Linear;
                if straight && speed == "constant" {
                    assert_eq!(reported, 0.0, "{label}");
                    assert!(measured <= QUANTUM, "{label}: {measured:e}");
                    continue;
                }
                assert!(reported > 0.0, "{label}");
                // The bake measures against its own table, whose error it reports.
                let table = out.arclen_error * out.length;
                assert!(
                    (reported - measured).abs() <= 0.05 * measured + table + QUANTUM,
                    "{label}: reported {reported:e}, measured {measured:e}, table {table:e}"
                );
            }
        }
    }
}

/// Without speed statistics (a bake with neither `--report` nor `-v`) the grid measures
/// nothing, and writes the same track.
#[test]
fn the_grid_measures_its_error_only_with_the_speeds() {
    let options = ReparamOptions {
        speed: SpeedCurve::EaseInOut,
        ..ReparamOptions::default()
    };
    let source = arc(5, 0.6);
    let with = reparameterize_with(&source, &options, true, false).unwrap();
    let without = reparameterize_with(&source, &options, false, false).unwrap();
    assert!(with.max_error.is_some());
    assert_eq!(without.max_error, None);
    assert_eq!(format!("{:?}", with.track), format!("{:?}", without.track));
}
