//! Arc-length tables against closed forms and an independent reference, with accuracy sweeps.

use glam::DVec3;

use super::*;
use crate::math::curve::cubic::Cubic;
use crate::math::quadrature::{GL8, integrate};

/// Reference `s(u)`: composite 8-point Gauss–Legendre on a fixed 4096 panels per segment,
/// independent of the adaptive scheme under test. The panel sums are tabulated once, so that a
/// query costs one 8-point rule over the part of a panel it ends in.
struct Reference {
    path: Path,
    panels: usize,
    /// Per segment, the arc length from the path start to each of its panel boundaries.
    cumulative: Vec<Vec<f64>>,
}

impl Reference {
    fn new(path: &Path) -> Self {
        Reference::with_panels(path, 4096)
    }

    fn with_panels(path: &Path, panels: usize) -> Self {
        let mut start = 0.0;
        let cumulative = path
            .segments()
            .iter()
            .map(|c| {
                let q = c.hodograph();
                let m = panels as f64;
                let mut row = Vec::with_capacity(panels + 1);
                row.push(start);
                for i in 0..panels {
                    let (a, b) = (i as f64 / m, (i + 1) as f64 / m);
                    start += integrate(&GL8, a, b, |v| q.speed(v));
                    row.push(start);
                }
                row
            })
            .collect();
        Reference {
            path: path.clone(),
            panels,
            cumulative,
        }
    }

    fn length(&self) -> f64 {
        *self
            .cumulative
            .last()
            .and_then(|r| r.last())
            .unwrap_or(&0.0)
    }

    fn arclen(&self, u: f64) -> f64 {
        let (k, x) = self.path.locate(u);
        let m = self.panels;
        let i = ((x * m as f64).floor() as usize).min(m - 1);
        let a = i as f64 / m as f64;
        let q = self.path.segments()[k].hodograph();
        self.cumulative[k][i] + integrate(&GL8, a, x, |v| q.speed(v))
    }
}

fn reference_arclen(path: &Path, u: f64) -> f64 {
    Reference::new(path).arclen(u)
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
        let reference = Reference::new(path);
        let reference_length = reference.length();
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
                worst = worst.max((reference.arclen(u) - s).abs());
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

/// Lengths in three orders (rising, falling, and a permutation that jumps back and forth by
/// hundreds of panels), each inverted in one call: every result is the one a lone
/// `inv_arclen` gives, and so is the residual's bound.
#[test]
fn sorted_and_unsorted_inversion_agree() {
    // Uneven segments and near-stops give the table many panels of unequal length.
    let mut segments: Vec<Cubic> = hermite_circle(3.0, 11).segments().to_vec();
    segments.extend(short_handle().segments().iter().copied());
    segments.extend(cusp().segments().iter().copied());
    let path = Path::new(segments);
    let t = ArclenTable::new(&path, Method::Gauss, 1e-8);
    let ArclenTable::Gauss(g) = &t else {
        unreachable!()
    };
    assert!(g.panels() >= 30, "{} panels", g.panels());
    let l = t.length();
    let rising: Vec<f64> = (0..=997).map(|i| l * i as f64 / 997.0).collect();
    let falling: Vec<f64> = rising.iter().rev().copied().collect();
    // 389 is prime to 998: every length once, in an order far from sorted.
    let shuffled: Vec<f64> = (0..998).map(|i| rising[(i * 389) % 998]).collect();
    assert!(shuffled.windows(2).filter(|w| w[1] < w[0]).count() > 300);
    for (name, lengths) in [
        ("rising", &rising),
        ("falling", &falling),
        ("shuffled", &shuffled),
    ] {
        let mut us = Vec::new();
        let residual = t.inv_arclen_all(lengths, &mut us);
        assert_eq!(us.len(), lengths.len(), "{name}");
        let mut worst: f64 = 0.0;
        for (&s, &u) in lengths.iter().zip(&us) {
            assert_eq!(u, t.inv_arclen(s), "{name}: s = {s}");
            worst = worst.max((t.arclen(u) - s).abs());
        }
        assert!(residual <= g.inversion_tolerance(), "{name}: {residual:e}");
        // The table's own s(u) at the returned parameters agrees to the tolerance too.
        assert!(worst <= 2.0 * g.inversion_tolerance(), "{name}: {worst:e}");
    }
}

/// The panel search from a hint past the length asked for (the falling branch), from a hint
/// beyond the last panel, and forward by more than its short walk: each lands on the panel
/// that holds the length, so the inverse is the same as without a hint.
#[test]
fn panel_search_is_correct_from_any_hint() {
    let mut segments: Vec<Cubic> = hermite_circle(1.0, 9).segments().to_vec();
    segments.extend(short_handle().segments().iter().copied());
    let path = Path::new(segments);
    let g = GaussTable::new(&path, 1e-9);
    let panels = g.panels();
    assert!(panels > 20, "{panels} panels");
    let l = g.length();
    for j in 1..200 {
        let s = l * j as f64 / 200.0;
        let want = g.inv_arclen(s);
        for hint in [
            0,
            1,
            panels / 3,
            panels / 2,
            panels - 2,
            panels - 1,
            panels + 7,
        ] {
            let mut h = hint;
            let (u, _) = g.inv_arclen_hinted(s, &mut h);
            assert_eq!(u, want, "s = {s} from hint {hint}");
            // The hint is left at the panel found: a second search from it finds it again.
            let found = h;
            assert!(found < panels);
            assert_eq!(g.inv_arclen_hinted(s, &mut h).0, want);
            assert_eq!(h, found, "s = {s} from hint {hint}");
        }
    }
}

/// Out-of-range input is clamped: a negative or NaN parameter has length 0 and one past the
/// end the whole length; a negative or NaN length is at the start and one past the whole
/// length at the end. For every method.
#[test]
fn negative_nan_and_past_the_end_input_is_clamped() {
    let path = hermite_circle(2.0, 5);
    let n = path.end();
    for method in [
        Method::Gauss,
        Method::Adaptive,
        Method::Uniform { steps: 8 },
    ] {
        let t = ArclenTable::new(&path, method, 1e-6);
        let l = t.length();
        assert!(l > 12.0, "{method:?}: {l}");
        for u in [-1.0, -1e-300, -0.0, f64::NAN, f64::NEG_INFINITY] {
            assert_eq!(t.arclen(u), 0.0, "{method:?}: s({u})");
        }
        for u in [n, n + 1e-9, n + 3.0, f64::INFINITY] {
            assert_eq!(t.arclen(u), l, "{method:?}: s({u})");
        }
        for s in [-1.0, -1e-300, -0.0, f64::NAN, f64::NEG_INFINITY] {
            assert_eq!(t.inv_arclen(s), 0.0, "{method:?}: u({s})");
        }
        for s in [l, l * (1.0 + 1e-12), 2.0 * l, f64::INFINITY] {
            assert_eq!(t.inv_arclen(s), n, "{method:?}: u({s})");
        }
        // Inside, both are strictly increasing and invert each other.
        let mut us = Vec::new();
        let lengths = [f64::NAN, -3.0, 0.25 * l, 0.5 * l, 3.0 * l];
        t.inv_arclen_all(&lengths, &mut us);
        assert_eq!(us[..2], [0.0, 0.0], "{method:?}");
        assert_eq!(us[4], n, "{method:?}");
        assert!(
            0.0 < us[2] && us[2] < us[3] && us[3] < n,
            "{method:?}: {us:?}"
        );
        assert!((t.arclen(us[2]) - 0.25 * l).abs() < 1e-6 * l, "{method:?}");
    }
    let g = GaussTable::new(&path, 1e-6);
    for s in [-1.0, f64::NAN] {
        let mut hint = 3;
        assert_eq!(g.inv_arclen_hinted(s, &mut hint), (0.0, 0.0));
        assert_eq!(hint, 0);
    }
    let mut hint = 0;
    assert_eq!(g.inv_arclen_hinted(2.0 * g.length(), &mut hint), (n, 0.0));
    assert_eq!(hint, g.panels() - 1);
}

/// The keyed path of `cargo bench --bench arclen`: Hermite segments through pseudo-random
/// points with pseudo-random tangents; every 17th segment has a nearly zero tangent at one end.
fn wandering(segments: usize) -> Path {
    let mut uniform = crate::math::test_rng::uniform(0x2545_F491_4F6C_DD1D);
    let mut rnd = move || uniform() * 2.0 - 1.0;
    let mut p = DVec3::ZERO;
    let mut m = DVec3::new(1.0, 0.0, 0.0);
    let mut out = Vec::with_capacity(segments);
    for i in 0..segments {
        let q = p + DVec3::new(1.0 + rnd(), rnd(), 0.5 * rnd());
        let mut n = DVec3::new(1.0 + 0.5 * rnd(), rnd(), rnd());
        if i % 17 == 5 {
            n *= 1e-4;
        }
        out.push(Cubic::hermite(p, m, q, n));
        p = q;
        m = n;
    }
    Path::new(out)
}

/// The per-frame path of the bench: a smooth Lissajous curve as exact CUBICSPLINE keys at 30
/// keys per second.
fn per_frame(keys: usize) -> Path {
    let p = |t: f64| {
        DVec3::new(
            3.0 * (0.7 * t).sin(),
            2.0 * (1.1 * t).sin(),
            1.5 * (0.3 * t).cos(),
        )
    };
    let d = |t: f64| {
        DVec3::new(
            2.1 * (0.7 * t).cos(),
            2.2 * (1.1 * t).cos(),
            -0.45 * (0.3 * t).sin(),
        )
    };
    let h = 1.0 / 30.0;
    Path::new(
        (0..keys)
            .map(|i| {
                let (a, b) = (i as f64 * h, (i + 1) as f64 * h);
                Cubic::hermite(p(a), d(a) * h, p(b), d(b) * h)
            })
            .collect(),
    )
}

/// The worst `|s_ref(u(s)) − s| / L` over `per_segment` lengths per segment of the path,
/// evenly spaced in length (the bench's samples and the lengths between them).
fn worst_inverse_error(
    reference: &Reference,
    method: Method,
    accuracy: f64,
    per_segment: usize,
) -> f64 {
    let path = &reference.path;
    let table = ArclenTable::new(path, method, accuracy);
    let (lt, l) = (table.length(), reference.length());
    let n = path.segment_count() * per_segment;
    let mut us = Vec::new();
    let fractions: Vec<f64> = (0..=n).map(|i| i as f64 / n as f64).collect();
    let targets: Vec<f64> = fractions.iter().map(|f| f * lt).collect();
    table.inv_arclen_all(&targets, &mut us);
    fractions
        .iter()
        .zip(&us)
        .map(|(f, &u)| (reference.arclen(u) - f * l).abs() / l)
        .fold(0.0, f64::max)
}

/// The README's "worst arc-length error / L" column (`cargo bench --bench arclen`), measured
/// at 50 lengths in every segment (between the bench's 30) against the independent reference:
/// each method reaches the number the README gives, and the Gauss table its accuracy.
#[test]
fn bench_paths_reach_the_readme_error_column() {
    let keyed = Reference::new(&wandering(200));
    for (label, method, accuracy, readme) in [
        ("gauss 1e-6", Method::Gauss, 1e-6, 5.2e-7),
        ("gauss 1e-9", Method::Gauss, 1e-9, 5.1e-10),
        ("uniform 64", Method::Uniform { steps: 64 }, 0.0, 5.0e-6),
        ("uniform 256", Method::Uniform { steps: 256 }, 0.0, 3.2e-7),
    ] {
        let e = worst_inverse_error(&keyed, method, accuracy, 50);
        assert!(e <= readme, "keyed, {label}: {e:e} > {readme:e}");
        // Not far below it either: the column says what the method gives.
        assert!(e >= 0.8 * readme, "keyed, {label}: {e:e} ≪ {readme:e}");
    }
    // Adaptive chords at 1e-6 grow past the 1e-4 budget (64 a segment plus 4096: there they
    // stalled at 5.5e-4), but their inverse is first-order: they stall at 6.1e-5, far from the
    // accuracy asked for.
    let ArclenTable::Chord(chords) = ArclenTable::new(&keyed.path, Method::Adaptive, 1e-6) else {
        unreachable!()
    };
    assert!(chords.entries() >= 200 * 64 + 4096, "{}", chords.entries());
    let e = worst_inverse_error(&keyed, Method::Adaptive, 1e-6, 50);
    assert!(
        (0.8 * 6.1e-5..=6.1e-5).contains(&e),
        "keyed, adaptive 1e-6: {e:e}"
    );
    // The stress case: one sample per segment of the keyed path.
    let e = worst_inverse_error(&keyed, Method::Gauss, 1e-6, 1);
    assert!((4.0e-7..=5.2e-7).contains(&e), "wiggly, gauss 1e-6: {e:e}");
    let frame = Reference::with_panels(&per_frame(6000), 32);
    for (label, method, accuracy, readme) in [
        ("gauss 1e-6", Method::Gauss, 1e-6, 4.7e-9),
        ("uniform 4", Method::Uniform { steps: 4 }, 0.0, 3.6e-8),
        ("uniform 16", Method::Uniform { steps: 16 }, 0.0, 2.3e-9),
    ] {
        let e = worst_inverse_error(&frame, method, accuracy, 50);
        assert!(
            (0.8 * readme..=readme).contains(&e),
            "per-frame, {label}: {e:e} against {readme:e}"
        );
    }
}

/// The panel budget was fixed per segment, so at 1e-13 it ran out on a path with near-stops:
/// the table was off by 3.3e-7 of its length (worse than at 1e-7) and the arc-length bench's
/// reference with it.
#[test]
fn finer_accuracy_is_never_less_accurate() {
    let path = wandering(200);
    let reference = Reference::new(&path).length();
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
