//! Arc-length tables against closed forms and an independent reference, with accuracy sweeps.

use glam::DVec3;

use super::*;
use crate::math::curve::cubic::Cubic;
use crate::math::quadrature::{GL8, integrate};

/// Reference `s(u)`: composite 8-point Gauss–Legendre with a fixed 4096 panels per segment,
/// independent of the adaptive scheme under test.
fn reference_arclen(path: &Path, u: f64) -> f64 {
    let (k, x) = path.locate(u);
    let full: f64 = path.segments()[..k].iter().map(|c| composite(c, 1.0)).sum();
    full + composite(&path.segments()[k], x)
}

fn composite(c: &Cubic, x: f64) -> f64 {
    let q = c.hodograph();
    let m = 4096;
    (0..m)
        .map(|i| {
            let a = x * i as f64 / m as f64;
            let b = x * (i + 1) as f64 / m as f64;
            integrate(&GL8, a, b, |v| q.speed(v))
        })
        .sum()
}

/// The parabola y = x² on [0, 1], whose length is ½√5 + ¼·ln(2 + √5).
fn parabola() -> (Path, f64) {
    let c = Cubic {
        c: [DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::ZERO],
    };
    let l = 0.5 * 5f64.sqrt() + 0.25 * (2.0 + 5f64.sqrt()).ln();
    (Path::new(vec![c]), l)
}

/// A Pythagorean-hodograph cubic: P(t) = (t − t³/3, t², 0) has speed 1 + t², so s(t) = t + t³/3
/// in closed form: a curve with varying speed and an exact inverse to check against.
fn ph_cubic() -> Path {
    Path::new(vec![Cubic {
        c: [
            DVec3::ZERO,
            DVec3::X,
            DVec3::Y,
            DVec3::new(-1.0 / 3.0, 0.0, 0.0),
        ],
    }])
}

/// A circle of radius `r` from `n` cubic Hermite segments with the exact circle tangents.
fn hermite_circle(r: f64, n: usize) -> Path {
    let dtheta = std::f64::consts::TAU / n as f64;
    let p = |t: f64| DVec3::new(r * t.cos(), r * t.sin(), 0.0);
    let d = |t: f64| DVec3::new(-r * t.sin(), r * t.cos(), 0.0) * dtheta;
    Path::new(
        (0..n)
            .map(|i| {
                let (a, b) = (i as f64 * dtheta, (i + 1) as f64 * dtheta);
                Cubic::hermite(p(a), d(a), p(b), d(b))
            })
            .collect(),
    )
}

/// A helix of radius `r` and pitch `c` per radian over `turns`, from Hermite segments.
fn hermite_helix(r: f64, c: f64, turns: f64, n: usize) -> (Path, f64) {
    let total = std::f64::consts::TAU * turns;
    let h = total / n as f64;
    let p = |t: f64| DVec3::new(r * t.cos(), r * t.sin(), c * t);
    let d = |t: f64| DVec3::new(-r * t.sin(), r * t.cos(), c) * h;
    let path = Path::new(
        (0..n)
            .map(|i| {
                let (a, b) = (i as f64 * h, (i + 1) as f64 * h);
                Cubic::hermite(p(a), d(a), p(b), d(b))
            })
            .collect(),
    );
    (path, total * (r * r + c * c).sqrt())
}

/// A cubic Bézier whose first handle is 1e-5 long: the speed is nearly zero at the start.
fn short_handle() -> Path {
    Path::new(vec![Cubic::bezier(
        DVec3::ZERO,
        DVec3::new(1e-5, 0.0, 0.0),
        DVec3::new(1.0, 1.0, 0.0),
        DVec3::new(2.0, 0.0, 0.0),
    )])
}

/// A cusp: P(x) = ((x−½)³, (x−½)², 0) stops dead at x = ½.
fn cusp() -> Path {
    Path::new(vec![Cubic {
        c: [
            DVec3::new(-0.125, 0.25, 0.0),
            DVec3::new(0.75, -1.0, 0.0),
            DVec3::new(-1.5, 1.0, 0.0),
            DVec3::new(1.0, 0.0, 0.0),
        ],
    }])
}

#[test]
fn line_is_exact() {
    let path = Path::polyline(&[
        DVec3::ZERO,
        DVec3::new(1.0, 2.0, 2.0),
        DVec3::new(1.0, 2.0, 7.0),
    ]);
    for method in [
        Method::Gauss,
        Method::Adaptive,
        Method::Uniform { steps: 4 },
    ] {
        let t = ArclenTable::new(&path, method, 1e-6);
        assert!(
            (t.length() - 8.0).abs() < 1e-12,
            "{method:?}: {}",
            t.length()
        );
        assert!((t.inv_arclen(5.5) - 1.5).abs() < 1e-12, "{method:?}");
        assert!((t.arclen(1.5) - 5.5).abs() < 1e-12, "{method:?}");
    }
}

#[test]
fn parabola_length_for_every_accuracy() {
    let (path, want) = parabola();
    for i in 1..=10 {
        let accuracy = 10f64.powi(-i);
        let t = ArclenTable::new(&path, Method::Gauss, accuracy);
        let err = (t.length() - want).abs() / want;
        assert!(
            err < accuracy,
            "accuracy {accuracy:e}: relative error {err:e}"
        );
        assert!(
            t.error() <= accuracy * want * 1.01,
            "estimate {} too loose",
            t.error()
        );
    }
}

#[test]
fn ph_cubic_inverse_matches_closed_form() {
    let path = ph_cubic();
    for i in 1..=10 {
        let accuracy = 10f64.powi(-i);
        let t = ArclenTable::new(&path, Method::Gauss, accuracy);
        let l = 4.0 / 3.0;
        assert!((t.length() - l).abs() < accuracy * l);
        for j in 0..=50 {
            let u = j as f64 / 50.0;
            let s = u + u * u * u / 3.0;
            assert!(
                (t.arclen(u) - s).abs() < accuracy * l,
                "s({u}) at {accuracy:e}"
            );
            // The inverse, measured in length: s_exact(u(s)) − s.
            let back = t.inv_arclen(s);
            let s_back = back + back * back * back / 3.0;
            assert!(
                (s_back - s).abs() < accuracy * l,
                "accuracy {accuracy:e}: u({s}) = {back}, off by {:e} in length",
                s_back - s
            );
        }
    }
}

#[test]
fn hermite_circle_against_reference() {
    for segments in [4, 7, 50] {
        let path = hermite_circle(2.0, segments);
        let reference = reference_arclen(&path, path.end());
        // The Hermite circle is close to the true circle: relative error about h⁴/720 for
        // segments of h radians.
        let circle = std::f64::consts::TAU * 2.0;
        let h = std::f64::consts::TAU / segments as f64;
        assert!((reference - circle).abs() / circle < h.powi(4) / 200.0);
        for i in 2..=10 {
            let accuracy = 10f64.powi(-i);
            let t = ArclenTable::new(&path, Method::Gauss, accuracy);
            let err = (t.length() - reference).abs() / reference;
            assert!(err < accuracy, "{segments} segments, {accuracy:e}: {err:e}");
        }
    }
}

#[test]
fn helix_against_closed_form() {
    let (path, exact) = hermite_helix(1.5, 0.25, 3.0, 96);
    let t = ArclenTable::new(&path, Method::Gauss, 1e-9);
    // Hermite interpolation of the helix is O(h⁴): about h⁴/720 = 2e-6 at 32 segments a turn.
    let h = std::f64::consts::TAU / 32.0;
    assert!(
        (t.length() - exact).abs() / exact < h.powi(4) / 200.0,
        "{} vs {exact}",
        t.length()
    );
    let reference = reference_arclen(&path, path.end());
    assert!((t.length() - reference).abs() / reference < 1e-9);
}

/// Inversion round trip on every test curve, for a sweep of accuracies: the returned `u` has
/// reference arc length within `accuracy × L` of the one asked for.
#[test]
fn inversion_reaches_accuracy_on_hard_curves() {
    let curves = [
        ("parabola", parabola().0),
        ("circle", hermite_circle(1.0, 5)),
        ("short handle", short_handle()),
        ("cusp", cusp()),
        ("helix", hermite_helix(1.0, 0.1, 2.0, 9).0),
    ];
    for (name, path) in &curves {
        let reference_length = reference_arclen(path, path.end());
        for i in [3, 6, 9] {
            let accuracy = 10f64.powi(-i);
            let t = ArclenTable::new(path, Method::Gauss, accuracy);
            let l = t.length();
            assert!(
                (l - reference_length).abs() < accuracy * reference_length,
                "{name} length at {accuracy:e}"
            );
            let mut worst: f64 = 0.0;
            for j in 0..=200 {
                let s = l * j as f64 / 200.0;
                let u = t.inv_arclen(s);
                worst = worst.max((reference_arclen(path, u) - s).abs());
            }
            assert!(
                worst < accuracy * reference_length,
                "{name}: inverse off by {worst:e} at accuracy {accuracy:e}"
            );
        }
    }
}

#[test]
fn chord_tables_converge_but_only_at_second_order() {
    let (path, want) = parabola();
    let coarse = ArclenTable::new(&path, Method::Uniform { steps: 10 }, 0.0);
    let fine = ArclenTable::new(&path, Method::Uniform { steps: 100 }, 0.0);
    let e10 = (coarse.length() - want).abs();
    let e100 = (fine.length() - want).abs();
    // Chords underestimate; ten times the steps gives about a hundred times less error.
    assert!(coarse.length() < want && fine.length() < want);
    assert!(
        e10 / e100 > 80.0 && e10 / e100 < 120.0,
        "ratio {}",
        e10 / e100
    );
    // The Richardson estimate is within a factor of two of the truth.
    assert!(coarse.error() > 0.5 * e10 && coarse.error() < 2.0 * e10);

    let adaptive = ArclenTable::new(&path, Method::Adaptive, 1e-6);
    assert!((adaptive.length() - want).abs() < 1e-6 * want);
}

#[test]
fn holds_and_jumps_do_not_break_the_inversion() {
    // Stationary stretches (repeated points) between moving ones.
    let path = Path::polyline(&[
        DVec3::ZERO,
        DVec3::X,
        DVec3::X,
        DVec3::X,
        DVec3::new(1.0, 1.0, 0.0),
    ]);
    for method in [
        Method::Gauss,
        Method::Adaptive,
        Method::Uniform { steps: 3 },
    ] {
        let t = ArclenTable::new(&path, method, 1e-6);
        assert!((t.length() - 2.0).abs() < 1e-12);
        let mut us = Vec::new();
        let ss: Vec<f64> = (0..=20).map(|i| i as f64 / 10.0).collect();
        t.inv_arclen_all(&ss, &mut us);
        for (&s, &u) in ss.iter().zip(&us) {
            let p = path.eval(u);
            let want = if s <= 1.0 {
                DVec3::new(s, 0.0, 0.0)
            } else {
                DVec3::new(1.0, s - 1.0, 0.0)
            };
            assert!(
                (p - want).length() < 1e-12,
                "{method:?}: s={s} → u={u} → {p}"
            );
        }
    }
    // A path that never moves.
    let still = Path::polyline(&[DVec3::ONE, DVec3::ONE]);
    let t = ArclenTable::new(&still, Method::Gauss, 1e-6);
    assert_eq!(t.length(), 0.0);
    assert!(t.inv_arclen(0.0).is_finite());
}

#[test]
fn sorted_and_unsorted_inversion_agree() {
    let path = hermite_circle(3.0, 11);
    let t = ArclenTable::new(&path, Method::Gauss, 1e-8);
    let l = t.length();
    let sorted: Vec<f64> = (0..=997).map(|i| l * i as f64 / 997.0).collect();
    let mut a = Vec::new();
    t.inv_arclen_all(&sorted, &mut a);
    for (i, &s) in sorted.iter().enumerate().rev() {
        assert_eq!(a[i], t.inv_arclen(s));
    }
}

/// A wandering path of 200 segments with a near-stop in every 17th (as in the arc-length
/// bench): at fine accuracies its near-stops need many panels.
fn wandering(segments: usize) -> Path {
    let mut state = 0x2545_F491_4F6C_DD1Du64;
    let mut rnd = move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    };
    let (mut p, mut m) = (DVec3::ZERO, DVec3::X);
    let mut out = Vec::with_capacity(segments);
    for i in 0..segments {
        let q = p + DVec3::new(1.0 + rnd(), rnd(), 0.5 * rnd());
        let mut n = DVec3::new(1.0 + 0.5 * rnd(), rnd(), rnd());
        if i % 17 == 5 {
            n *= 1e-4;
        }
        out.push(Cubic::hermite(p, m, q, n));
        (p, m) = (q, n);
    }
    Path::new(out)
}

/// The panel budget was fixed per segment, so at 1e-13 it ran out on a path with near-stops:
/// the table was off by 3.3e-7 of its length (worse than at 1e-7) and the arc-length bench's
/// reference with it.
#[test]
fn finer_accuracy_is_never_less_accurate() {
    let path = wandering(200);
    let reference: f64 = (0..path.segment_count())
        .map(|k| composite(&path.segments()[k], 1.0))
        .sum();
    let mut previous = f64::INFINITY;
    for accuracy in [1e-6, 1e-7, 1e-8, 1e-9, 1e-10, 1e-11, 1e-12, 1e-13] {
        let table = GaussTable::new(&path, accuracy);
        let l = table.length();
        let off = (l - reference).abs() / reference;
        assert!(
            off <= accuracy,
            "{accuracy:e}: length off by {off:e} of itself ({} panels)",
            table.panels()
        );
        assert!(
            table.error() / l <= accuracy,
            "{accuracy:e}: {:e}",
            table.error() / l
        );
        assert!(
            off <= previous.max(1e-14),
            "{accuracy:e}: {off:e}, coarser {previous:e}"
        );
        previous = off;
    }
}

/// The adaptive chord table had a fixed budget of 64 entries a segment: past it every later
/// segment kept four chords, so at 1e-5 and 1e-6 it was worse than at 1e-4 (9e-4 of the
/// length against 6e-5 on the bench's wandering path).
#[test]
fn finer_adaptive_chords_are_never_less_accurate() {
    let path = wandering(200);
    let reference = GaussTable::new(&path, 1e-12).length();
    let mut previous = f64::INFINITY;
    for accuracy in [1e-3, 1e-4, 1e-5, 1e-6] {
        let table = ArclenTable::new(&path, Method::Adaptive, accuracy);
        let off = (table.length() - reference).abs() / reference;
        assert!(off <= accuracy, "{accuracy:e}: length off by {off:e}");
        assert!(
            off <= previous,
            "{accuracy:e}: {off:e}, coarser {previous:e}"
        );
        previous = off;
    }
}
