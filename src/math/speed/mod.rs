//! Speed curves `S(τ)`: the fraction of the path length travelled at normalized time `τ`.
//!
//! Every curve maps `[0, 1]` onto `[0, 1]`, starts at `S(0) = 0`, ends at `S(1) = 1` and never
//! decreases. Constant speed is `S(τ) = τ`. The formulas are the contract (see the README):
//!
//! | spec | `S(τ)` |
//! | --- | --- |
//! | `constant` | `τ` |
//! | `ease-in` | `1 − cos(πτ/2)` |
//! | `ease-out` | `sin(πτ/2)` |
//! | `ease-in-out` | `(1 − cos πτ)/2` |
//! | `smoothstep` | `3τ² − 2τ³` |
//! | `smootherstep` | `6τ⁵ − 15τ⁴ + 10τ³` |
//! | `trapezoid:A,B` | constant acceleration on `[0,A]`, constant speed on `[A,B]`, constant deceleration on `[B,1]` |
//! | `sine-ramp:A,B` | speed rising as a quarter sine on `[0,A]`, constant on `[A,B]`, falling as a quarter sine on `[B,1]` |
//! | `cubic-bezier:X1,Y1,X2,Y2` | the CSS `cubic-bezier()` timing function |
//! | `table:FILE` | user keys `[τ, S]`, monotone cubic interpolation |
//!
//! ```
//! use arcbake::SpeedCurve;
//! let s: SpeedCurve = "ease-in-out".parse().unwrap();
//! assert!((s.eval(0.5) - 0.5).abs() < 1e-15);
//! assert!((s.eval(0.25) - (1.0 - (std::f64::consts::PI / 4.0).cos()) / 2.0).abs() < 1e-15);
//! ```

mod bezier;
mod table;

use std::f64::consts::{FRAC_PI_2, PI};
use std::fmt;
use std::str::FromStr;

pub use bezier::CubicBezier;
pub use table::{SpeedTable, TableError};

/// A speed-control curve. See the module documentation for the formulas.
#[derive(Clone, Debug, Default, PartialEq)]
pub enum SpeedCurve {
    /// `S(τ) = τ`.
    #[default]
    Constant,
    /// `S(τ) = 1 − cos(πτ/2)`: starts at rest.
    EaseIn,
    /// `S(τ) = sin(πτ/2)`: ends at rest.
    EaseOut,
    /// `S(τ) = (1 − cos πτ)/2`: starts and ends at rest.
    EaseInOut,
    /// `S(τ) = 3τ² − 2τ³`.
    Smoothstep,
    /// `S(τ) = 6τ⁵ − 15τ⁴ + 10τ³`.
    Smootherstep,
    /// Constant acceleration on `[0, a]`, constant speed on `[a, b]`, constant deceleration on
    /// `[b, 1]`: the peak speed is `v = 2/(1 + b − a)` (Parent, *Computer Animation*, §3.2,
    /// "ease-in/ease-out by constant acceleration").
    Trapezoid {
        /// End of the acceleration phase, `0 ≤ a ≤ b`.
        a: f64,
        /// Start of the deceleration phase, `a ≤ b ≤ 1`.
        b: f64,
    },
    /// Speed rising as a quarter sine wave on `[0, a]`, constant on `[a, b]`, falling as a
    /// quarter sine on `[b, 1]` (Parent's sinusoidal ease-in/ease-out with a constant middle).
    SineRamp {
        /// End of the ease-in, `0 ≤ a ≤ b`.
        a: f64,
        /// Start of the ease-out, `a ≤ b ≤ 1`.
        b: f64,
    },
    /// The CSS `cubic-bezier()` timing function.
    CubicBezier(CubicBezier),
    /// A user table of `(τ, S)` keys.
    Table(SpeedTable),
}

/// Why a speed spec does not parse.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum SpeedError {
    /// An unknown name.
    #[error(
        "unknown speed curve '{0}' (expected constant, ease-in, ease-out, ease-in-out, smoothstep, \
         smootherstep, trapezoid:A,B, sine-ramp:A,B, cubic-bezier:X1,Y1,X2,Y2 or table:FILE)"
    )]
    Unknown(String),
    /// Wrong number or form of parameters.
    #[error("'{spec}': {problem}")]
    Parameters {
        /// The spec as given.
        spec: String,
        /// What is wrong.
        problem: String,
    },
    /// `table:FILE` given where no file can be read; load it with [`SpeedCurve::table`].
    #[error("'{0}': a table curve is read from its file by the caller")]
    TableNeedsFile(String),
}

impl SpeedCurve {
    /// A table curve from the JSON text of a `table:FILE` (see [`SpeedTable::from_json`]).
    ///
    /// # Errors
    ///
    /// [`TableError`] when the text is not a valid table.
    pub fn table(json: &str) -> Result<Self, TableError> {
        SpeedTable::from_json(json).map(SpeedCurve::Table)
    }

    /// `S(τ)`, with `τ` clamped to `[0, 1]`.
    pub fn eval(&self, tau: f64) -> f64 {
        let t = if tau.is_nan() {
            0.0
        } else {
            tau.clamp(0.0, 1.0)
        };
        match self {
            SpeedCurve::Constant => t,
            SpeedCurve::EaseIn => 1.0 - (FRAC_PI_2 * t).cos(),
            SpeedCurve::EaseOut => (FRAC_PI_2 * t).sin(),
            SpeedCurve::EaseInOut => 0.5 * (1.0 - (PI * t).cos()),
            SpeedCurve::Smoothstep => t * t * (3.0 - 2.0 * t),
            SpeedCurve::Smootherstep => t * t * t * (t * (6.0 * t - 15.0) + 10.0),
            SpeedCurve::Trapezoid { a, b } => trapezoid(*a, *b, t).0,
            SpeedCurve::SineRamp { a, b } => sine_ramp(*a, *b, t).0,
            SpeedCurve::CubicBezier(c) => c.eval(t),
            SpeedCurve::Table(table) => table.eval(t),
        }
        .clamp(0.0, 1.0)
    }

    /// `S'(τ)`, the speed relative to the mean speed, with `τ` clamped to `[0, 1]`. May be
    /// infinite for a `cubic-bezier` that starts or ends vertically.
    pub fn deriv(&self, tau: f64) -> f64 {
        let t = if tau.is_nan() {
            0.0
        } else {
            tau.clamp(0.0, 1.0)
        };
        match self {
            SpeedCurve::Constant => 1.0,
            SpeedCurve::EaseIn => FRAC_PI_2 * (FRAC_PI_2 * t).sin(),
            SpeedCurve::EaseOut => FRAC_PI_2 * (FRAC_PI_2 * t).cos(),
            SpeedCurve::EaseInOut => 0.5 * PI * (PI * t).sin(),
            SpeedCurve::Smoothstep => 6.0 * t * (1.0 - t),
            SpeedCurve::Smootherstep => 30.0 * t * t * (t - 1.0) * (t - 1.0),
            SpeedCurve::Trapezoid { a, b } => trapezoid(*a, *b, t).1,
            SpeedCurve::SineRamp { a, b } => sine_ramp(*a, *b, t).1,
            SpeedCurve::CubicBezier(c) => c.deriv(t),
            SpeedCurve::Table(table) => table.deriv(t),
        }
        .max(0.0)
    }

    /// The smallest `τ ∈ [0, 1]` with `S(τ) ≥ σ`: when the motion reaches the fraction `σ` of
    /// the path. Closed forms where the curve has one (written to stay well conditioned near
    /// both ends), polished by safeguarded Newton steps; accurate to a few `f64` ulps in `S`.
    /// Flat stretches of a table give their first time.
    pub fn inverse(&self, sigma: f64) -> f64 {
        if sigma.is_nan() || sigma <= 0.0 {
            return 0.0;
        }
        let sigma = sigma.min(1.0);
        let guess = match self {
            SpeedCurve::Constant => return sigma,
            SpeedCurve::Table(t) => return t.inverse(sigma),
            SpeedCurve::CubicBezier(c) => return c.inverse(sigma),
            SpeedCurve::EaseIn => ease_in_inverse(sigma),
            SpeedCurve::EaseOut => 1.0 - ease_in_inverse(1.0 - sigma),
            SpeedCurve::EaseInOut => {
                // S = sin²(πτ/2), symmetric about (½, ½).
                let half = |s: f64| (s.sqrt()).asin() * 2.0 / PI;
                if sigma <= 0.5 {
                    half(sigma)
                } else {
                    1.0 - half(1.0 - sigma)
                }
            }
            SpeedCurve::Smoothstep => {
                // τ = ½ − sin(asin(1 − 2σ)/3).
                0.5 - ((1.0 - 2.0 * sigma).asin() / 3.0).sin()
            }
            SpeedCurve::Smootherstep => {
                return solve_monotone(|t| self.eval(t), |t| self.deriv(t), sigma, 0.0, 1.0);
            }
            SpeedCurve::Trapezoid { a, b } => trapezoid_inverse(*a, *b, sigma),
            SpeedCurve::SineRamp { a, b } => sine_ramp_inverse(*a, *b, sigma),
        };
        polish(
            |t| self.eval(t),
            |t| self.deriv(t),
            sigma,
            guess.clamp(0.0, 1.0),
        )
    }
}

/// Inverse of `1 − cos(πτ/2) = 2 sin²(πτ/4)`.
fn ease_in_inverse(sigma: f64) -> f64 {
    (0.5 * sigma).sqrt().asin() * 4.0 / PI
}

fn trapezoid_inverse(a: f64, b: f64, sigma: f64) -> f64 {
    let v = 2.0 / (1.0 + b - a);
    let at_a = 0.5 * v * a;
    let at_b = v * (0.5 * a + (b - a));
    if sigma < at_a {
        (2.0 * a * sigma / v).sqrt()
    } else if sigma <= at_b || b >= 1.0 {
        a + sigma / v - 0.5 * a
    } else {
        // v·(d − d²/(2r)) = σ − S(b), solved for the root d ∈ [0, r].
        let r = 1.0 - b;
        let c = (sigma - at_b) / v;
        let disc = (1.0 - 2.0 * c / r).max(0.0);
        b + 2.0 * c / (1.0 + disc.sqrt())
    }
}

fn sine_ramp_inverse(a: f64, b: f64, sigma: f64) -> f64 {
    let f = a * 2.0 / PI + (b - a) + (1.0 - b) * 2.0 / PI;
    let at_a = a * 2.0 / PI / f;
    let at_b = (a * 2.0 / PI + (b - a)) / f;
    if sigma < at_a && a > 0.0 {
        // σf = (2a/π)(1 − cos x) = (4a/π) sin²(x/2), τ = 2ax/π.
        let x = 2.0 * (sigma * f * PI / (4.0 * a)).sqrt().min(1.0).asin();
        2.0 * a * x / PI
    } else if sigma <= at_b || b >= 1.0 {
        sigma * f - a * 2.0 / PI + a
    } else {
        let y = ((sigma * f - a * 2.0 / PI - (b - a)) * PI / (2.0 * (1.0 - b))).clamp(0.0, 1.0);
        b + 2.0 * (1.0 - b) * y.asin() / PI
    }
}

/// A few safeguarded Newton steps on `S(τ) = σ` from `guess`, keeping the best iterate.
pub(crate) fn polish(
    s: impl Fn(f64) -> f64,
    ds: impl Fn(f64) -> f64,
    sigma: f64,
    guess: f64,
) -> f64 {
    let mut tau = guess;
    let mut err = s(tau) - sigma;
    for _ in 0..4 {
        if err == 0.0 {
            break;
        }
        let d = ds(tau);
        if !(d > 1e-300) || !d.is_finite() {
            break;
        }
        let next = (tau - err / d).clamp(0.0, 1.0);
        let next_err = s(next) - sigma;
        if next_err.abs() >= err.abs() {
            break;
        }
        tau = next;
        err = next_err;
    }
    tau
}

/// The smallest `τ` in `[lo, hi]` with `f(τ) ≥ σ` for a non-decreasing `f`, by bisection with
/// Newton steps where they stay inside the bracket. Requires `f(lo) < σ ≤ f(hi)`.
pub(crate) fn solve_monotone(
    f: impl Fn(f64) -> f64,
    df: impl Fn(f64) -> f64,
    sigma: f64,
    mut lo: f64,
    mut hi: f64,
) -> f64 {
    let mut t = 0.5 * (lo + hi);
    for _ in 0..100 {
        let v = f(t) - sigma;
        if v >= 0.0 {
            hi = t;
        } else {
            lo = t;
        }
        if v == 0.0 || hi - lo <= 2.0 * f64::EPSILON * hi.abs().max(1e-300) {
            break;
        }
        let d = df(t);
        let next = t - v / d;
        t = if d > 0.0 && next > lo && next < hi {
            next
        } else {
            0.5 * (lo + hi)
        };
    }
    if f(lo) >= sigma { lo } else { hi }
}

/// `(S, S')` of the constant-acceleration trapezoid.
fn trapezoid(a: f64, b: f64, t: f64) -> (f64, f64) {
    let v = 2.0 / (1.0 + b - a);
    if t < a {
        (v * t * t / (2.0 * a), v * t / a)
    } else if t <= b {
        (v * (0.5 * a + (t - a)), v)
    } else {
        let d = t - b;
        let r = 1.0 - b;
        (
            v * (0.5 * a + (b - a) + d - d * d / (2.0 * r)),
            v * (1.0 - d / r),
        )
    }
}

/// `(S, S')` of the sine ramp: Parent's `ease(t)` with `k1 = a`, `k2 = b`, normalized by
/// `f = 2a/π + (b − a) + 2(1 − b)/π`.
fn sine_ramp(a: f64, b: f64, t: f64) -> (f64, f64) {
    let f = a * 2.0 / PI + (b - a) + (1.0 - b) * 2.0 / PI;
    if t < a {
        let x = FRAC_PI_2 * t / a;
        (a * 2.0 / PI * (1.0 - x.cos()) / f, x.sin() / f)
    } else if t <= b {
        ((a * 2.0 / PI + (t - a)) / f, 1.0 / f)
    } else {
        let x = FRAC_PI_2 * (t - b) / (1.0 - b);
        (
            (a * 2.0 / PI + (b - a) + (1.0 - b) * 2.0 / PI * x.sin()) / f,
            x.cos() / f,
        )
    }
}

fn parameters(spec: &str, body: &str, count: usize) -> Result<Vec<f64>, SpeedError> {
    let problem = |p: String| SpeedError::Parameters {
        spec: spec.to_string(),
        problem: p,
    };
    let values: Vec<f64> = body
        .split(',')
        .map(|v| v.trim().parse::<f64>())
        .collect::<Result<_, _>>()
        .map_err(|_| problem(format!("expected {count} comma-separated numbers")))?;
    if values.len() != count {
        return Err(problem(format!(
            "expected {count} comma-separated numbers, found {}",
            values.len()
        )));
    }
    if values.iter().any(|v| !v.is_finite()) {
        return Err(problem("parameters must be finite".into()));
    }
    Ok(values)
}

fn phases(spec: &str, body: &str) -> Result<(f64, f64), SpeedError> {
    let v = parameters(spec, body, 2)?;
    let (a, b) = (v[0], v[1]);
    if !(0.0 <= a && a <= b && b <= 1.0) {
        return Err(SpeedError::Parameters {
            spec: spec.to_string(),
            problem: format!(
                "needs 0 ≤ A ≤ B ≤ 1, found A = {}, B = {}",
                crate::text::short_number(a),
                crate::text::short_number(b)
            ),
        });
    }
    Ok((a, b))
}

impl FromStr for SpeedCurve {
    type Err = SpeedError;

    /// Parses every spec but `table:FILE` (which needs its file read: see [`SpeedCurve::table`]).
    fn from_str(spec: &str) -> Result<Self, SpeedError> {
        let (name, body) = match spec.split_once(':') {
            Some((n, b)) => (n, Some(b)),
            None => (spec, None),
        };
        let simple = |curve: SpeedCurve| match body {
            None => Ok(curve),
            Some(_) => Err(SpeedError::Parameters {
                spec: spec.to_string(),
                problem: format!("'{name}' takes no parameters"),
            }),
        };
        let needs = |what: &str| SpeedError::Parameters {
            spec: spec.to_string(),
            problem: format!("expected {name}:{what}"),
        };
        match name {
            "constant" | "linear" => simple(SpeedCurve::Constant),
            "ease-in" => simple(SpeedCurve::EaseIn),
            "ease-out" => simple(SpeedCurve::EaseOut),
            "ease-in-out" => simple(SpeedCurve::EaseInOut),
            "smoothstep" => simple(SpeedCurve::Smoothstep),
            "smootherstep" => simple(SpeedCurve::Smootherstep),
            "trapezoid" => {
                let (a, b) = phases(spec, body.ok_or_else(|| needs("A,B"))?)?;
                Ok(SpeedCurve::Trapezoid { a, b })
            }
            "sine-ramp" => {
                let (a, b) = phases(spec, body.ok_or_else(|| needs("A,B"))?)?;
                Ok(SpeedCurve::SineRamp { a, b })
            }
            "cubic-bezier" => {
                let v = parameters(spec, body.ok_or_else(|| needs("X1,Y1,X2,Y2"))?, 4)?;
                CubicBezier::new(v[0], v[1], v[2], v[3])
                    .map(SpeedCurve::CubicBezier)
                    .ok_or_else(|| SpeedError::Parameters {
                        spec: spec.to_string(),
                        problem: "all four coordinates must be in [0, 1] so that the curve \
                                  never leaves [0, 1] or goes back"
                            .into(),
                    })
            }
            "table" => Err(SpeedError::TableNeedsFile(spec.to_string())),
            _ => Err(SpeedError::Unknown(spec.to_string())),
        }
    }
}

impl fmt::Display for SpeedCurve {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SpeedCurve::Constant => f.write_str("constant"),
            SpeedCurve::EaseIn => f.write_str("ease-in"),
            SpeedCurve::EaseOut => f.write_str("ease-out"),
            SpeedCurve::EaseInOut => f.write_str("ease-in-out"),
            SpeedCurve::Smoothstep => f.write_str("smoothstep"),
            SpeedCurve::Smootherstep => f.write_str("smootherstep"),
            SpeedCurve::Trapezoid { a, b } => write!(f, "trapezoid:{a},{b}"),
            SpeedCurve::SineRamp { a, b } => write!(f, "sine-ramp:{a},{b}"),
            SpeedCurve::CubicBezier(c) => {
                let (x1, y1, x2, y2) = c.control_points();
                write!(f, "cubic-bezier:{x1},{y1},{x2},{y2}")
            }
            SpeedCurve::Table(t) => write!(f, "table({} keys)", t.keys().count()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn all() -> Vec<SpeedCurve> {
        let mut v: Vec<SpeedCurve> = [
            "constant",
            "ease-in",
            "ease-out",
            "ease-in-out",
            "smoothstep",
            "smootherstep",
            "trapezoid:0.2,0.7",
            "trapezoid:0,1",
            "trapezoid:0.5,0.5",
            "trapezoid:0,0.3",
            "sine-ramp:0.3,0.6",
            "sine-ramp:0,1",
            "sine-ramp:0.4,1",
            "cubic-bezier:0.42,0,0.58,1",
            "cubic-bezier:0,0,1,1",
        ]
        .iter()
        .map(|s| s.parse().unwrap())
        .collect();
        v.push(SpeedCurve::table("[[0,0],[0.3,0.1],[0.6,0.9],[1,1]]").unwrap());
        v
    }

    #[test]
    fn every_curve_is_a_speed_curve() {
        for c in all() {
            assert_eq!(c.eval(0.0), 0.0, "{c}");
            assert!(
                (c.eval(1.0) - 1.0).abs() < 1e-12,
                "{c}: S(1) = {}",
                c.eval(1.0)
            );
            let mut prev = 0.0;
            for i in 0..=1000 {
                let t = i as f64 / 1000.0;
                let s = c.eval(t);
                assert!(s >= prev - 1e-15 && s <= 1.0, "{c} at {t}");
                prev = s;
            }
        }
    }

    #[test]
    fn derivatives_match_finite_differences() {
        for c in all() {
            let h = 1e-6;
            for i in 1..200 {
                let t = i as f64 / 200.0;
                let fd = (c.eval(t + h) - c.eval(t - h)) / (2.0 * h);
                assert!(
                    (fd - c.deriv(t)).abs() < 1e-4 * (1.0 + fd.abs()),
                    "{c} at {t}: {fd} vs {}",
                    c.deriv(t)
                );
            }
        }
    }

    #[test]
    fn closed_forms() {
        let pi = std::f64::consts::PI;
        for i in 0..=20 {
            let t = i as f64 / 20.0;
            let e = |s: &str| s.parse::<SpeedCurve>().unwrap().eval(t);
            assert!((e("ease-in") - (1.0 - (pi * t / 2.0).cos())).abs() < 1e-15);
            assert!((e("ease-out") - (pi * t / 2.0).sin()).abs() < 1e-15);
            assert!((e("smoothstep") - (3.0 * t * t - 2.0 * t * t * t)).abs() < 1e-15);
            let t3 = t * t * t;
            let ss = 6.0 * t3 * t * t - 15.0 * t3 * t + 10.0 * t3;
            assert!((e("smootherstep") - ss).abs() < 1e-14);
        }
        // Trapezoid 0.25, 0.75: v = 2/1.5 = 4/3; at τ = 0.25, S = v·A/2 = 1/6.
        let tr: SpeedCurve = "trapezoid:0.25,0.75".parse().unwrap();
        assert!((tr.eval(0.25) - 1.0 / 6.0).abs() < 1e-15);
        assert!((tr.deriv(0.5) - 4.0 / 3.0).abs() < 1e-15);
        assert!(tr.deriv(0.0).abs() < 1e-15 && tr.deriv(1.0).abs() < 1e-15);
        // Sine ramp speeds are continuous and zero at the ends.
        let sr: SpeedCurve = "sine-ramp:0.2,0.9".parse().unwrap();
        assert!(sr.deriv(0.0).abs() < 1e-15 && sr.deriv(1.0).abs() < 1e-15);
        assert!((sr.deriv(0.2 - 1e-12) - sr.deriv(0.2 + 1e-12)).abs() < 1e-9);
    }

    #[test]
    fn inverse_finds_the_time_a_fraction_is_reached() {
        for c in all() {
            for i in 0..=40 {
                let sigma = i as f64 / 40.0;
                let tau = c.inverse(sigma);
                assert!(
                    (c.eval(tau) - sigma).abs() < 1e-12,
                    "{c}: σ={sigma} τ={tau}"
                );
            }
        }
        // A flat stretch: the first time the fraction is reached. S arrives at the flat with
        // zero slope, so in f64 it equals 0.5 from a few 1e-10 before τ = 0.2.
        let flat = SpeedCurve::table("[[0,0],[0.2,0.5],[0.8,0.5],[1,1]]").unwrap();
        assert!(
            (flat.inverse(0.5) - 0.2).abs() < 1e-8,
            "{}",
            flat.inverse(0.5)
        );
    }

    #[test]
    fn parse_errors_name_the_problem() {
        let err = |s: &str| s.parse::<SpeedCurve>().unwrap_err().to_string();
        assert!(err("zoom").contains("unknown speed curve 'zoom'"));
        assert!(err("trapezoid:0.8,0.2").contains("0 ≤ A ≤ B ≤ 1"));
        assert!(err("trapezoid:0.1").contains("expected 2"));
        assert!(err("trapezoid").contains("trapezoid:A,B"));
        assert!(err("cubic-bezier:0.5,-1,0.5,2").contains("[0, 1]"));
        assert!(err("ease-in:3").contains("takes no parameters"));
        assert!(matches!(
            "table:x.json".parse::<SpeedCurve>(),
            Err(SpeedError::TableNeedsFile(_))
        ));
        for c in all() {
            if !matches!(c, SpeedCurve::Table(_)) {
                assert_eq!(c.to_string().parse::<SpeedCurve>().unwrap(), c);
            }
        }
    }
}
