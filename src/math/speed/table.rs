//! A user's speed-control curve: `(τ, S)` keys joined by monotone cubic interpolation.
//!
//! Error messages name keys by index and never quote the table's text or numbers: a table may
//! be a file the user did not write, and its contents must not leak into logs.

/// Why a speed table is not usable.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum TableError {
    /// The text is not a JSON array of `[τ, S]` number pairs.
    #[error("expected a JSON array of [t, s] number pairs: {0}")]
    Syntax(String),
    /// Fewer than two keys.
    #[error("needs at least two keys, found {0}")]
    TooFew(usize),
    /// A number is NaN or infinite.
    #[error("key {0} is not finite")]
    NonFinite(usize),
    /// The first key is not `(0, 0)` or the last not `(1, 1)`.
    #[error("must start at [0, 0] and end at [1, 1]")]
    Ends {
        /// τ of the first key.
        start_t: f64,
        /// S of the first key.
        start_s: f64,
        /// τ of the last key.
        end_t: f64,
        /// S of the last key.
        end_s: f64,
    },
    /// τ does not increase strictly.
    #[error("times must increase: key {index} is not after key {}", .index.saturating_sub(1))]
    TimeNotIncreasing {
        /// Key index.
        index: usize,
        /// τ of the key.
        t: f64,
        /// τ of the key before.
        previous: f64,
    },
    /// S decreases.
    #[error("distance must never decrease: key {index} is below key {}", .index.saturating_sub(1))]
    Decreasing {
        /// Key index.
        index: usize,
        /// S of the key.
        s: f64,
        /// S of the key before.
        previous: f64,
    },
}

/// A monotone piecewise-cubic `S(τ)` through user keys (Fritsch–Carlson).
///
/// Tangents start as the average of the neighbouring secants (zero at a local extremum or next
/// to a flat stretch) and are then limited so that `α² + β² ≤ 9` on every interval, which keeps
/// each Hermite piece monotone: F. N. Fritsch and R. E. Carlson, "Monotone Piecewise Cubic
/// Interpolation", *SIAM J. Numer. Anal.* 17(2), 1980. The ends use the one-sided secant.
///
/// # Invariants
///
/// At least two keys, from `(0, 0)` to `(1, 1)`, `τ` strictly increasing, `S` non-decreasing.
#[derive(Clone, Debug, PartialEq)]
pub struct SpeedTable {
    t: Vec<f64>,
    s: Vec<f64>,
    m: Vec<f64>,
}

impl SpeedTable {
    /// Builds the table from `(τ, S)` keys.
    ///
    /// # Errors
    ///
    /// [`TableError`] when the keys break an invariant.
    pub fn new(keys: &[(f64, f64)]) -> Result<Self, TableError> {
        let n = keys.len();
        if n < 2 {
            return Err(TableError::TooFew(n));
        }
        if let Some(i) = keys
            .iter()
            .position(|(t, s)| !t.is_finite() || !s.is_finite())
        {
            return Err(TableError::NonFinite(i));
        }
        let (first, last) = (keys[0], keys[n - 1]);
        if first != (0.0, 0.0) || last != (1.0, 1.0) {
            return Err(TableError::Ends {
                start_t: first.0,
                start_s: first.1,
                end_t: last.0,
                end_s: last.1,
            });
        }
        for i in 1..n {
            let (t, s) = keys[i];
            let (pt, ps) = keys[i - 1];
            if t <= pt {
                return Err(TableError::TimeNotIncreasing {
                    index: i,
                    t,
                    previous: pt,
                });
            }
            if s < ps {
                return Err(TableError::Decreasing {
                    index: i,
                    s,
                    previous: ps,
                });
            }
        }
        let t: Vec<f64> = keys.iter().map(|k| k.0).collect();
        let s: Vec<f64> = keys.iter().map(|k| k.1).collect();
        let delta: Vec<f64> = (0..n - 1)
            .map(|i| (s[i + 1] - s[i]) / (t[i + 1] - t[i]))
            .collect();
        let mut m = vec![0.0; n];
        m[0] = delta[0];
        m[n - 1] = delta[n - 2];
        for i in 1..n - 1 {
            m[i] = if delta[i - 1] == 0.0 || delta[i] == 0.0 {
                0.0
            } else {
                0.5 * (delta[i - 1] + delta[i])
            };
        }
        for i in 0..n - 1 {
            if delta[i] == 0.0 {
                m[i] = 0.0;
                m[i + 1] = 0.0;
                continue;
            }
            let a = m[i] / delta[i];
            let b = m[i + 1] / delta[i];
            let r = a * a + b * b;
            if r > 9.0 {
                let k = 3.0 / r.sqrt();
                m[i] = k * a * delta[i];
                m[i + 1] = k * b * delta[i];
            }
        }
        Ok(SpeedTable { t, s, m })
    }

    /// Parses the JSON file format: an array of `[τ, S]` pairs, e.g. `[[0,0],[0.5,0.8],[1,1]]`.
    ///
    /// # Errors
    ///
    /// [`TableError::Syntax`] for anything but an array of number pairs, then as
    /// [`SpeedTable::new`].
    pub fn from_json(text: &str) -> Result<Self, TableError> {
        let value: serde_json::Value =
            serde_json::from_str(text).map_err(|e| TableError::Syntax(e.to_string()))?;
        let items = value
            .as_array()
            .ok_or_else(|| TableError::Syntax("the top level is not an array".into()))?;
        let mut keys = Vec::with_capacity(items.len());
        for (i, item) in items.iter().enumerate() {
            let pair = item.as_array().filter(|a| a.len() == 2);
            let numbers = pair.and_then(|p| Some((p[0].as_f64()?, p[1].as_f64()?)));
            let Some(key) = numbers else {
                return Err(TableError::Syntax(format!(
                    "item {i} is not a [t, s] number pair"
                )));
            };
            keys.push(key);
        }
        SpeedTable::new(&keys)
    }

    /// The keys, as `(τ, S)` pairs.
    pub fn keys(&self) -> impl Iterator<Item = (f64, f64)> + '_ {
        self.t.iter().copied().zip(self.s.iter().copied())
    }

    fn interval(&self, tau: f64) -> (usize, f64, f64) {
        let n = self.t.len();
        let i = self.t.partition_point(|&t| t <= tau).clamp(1, n - 1) - 1;
        let h = self.t[i + 1] - self.t[i];
        (i, h, (tau - self.t[i]) / h)
    }

    /// `S(τ)`, clamped to `[0, 1]` in `τ`.
    pub fn eval(&self, tau: f64) -> f64 {
        let tau = tau.clamp(0.0, 1.0);
        let (i, h, x) = self.interval(tau);
        let (x2, x3) = (x * x, x * x * x);
        (2.0 * x3 - 3.0 * x2 + 1.0) * self.s[i]
            + (x3 - 2.0 * x2 + x) * h * self.m[i]
            + (-2.0 * x3 + 3.0 * x2) * self.s[i + 1]
            + (x3 - x2) * h * self.m[i + 1]
    }

    /// The smallest `τ` with `S(τ) ≥ σ` (the start of a flat stretch at `σ`).
    pub fn inverse(&self, sigma: f64) -> f64 {
        if sigma.is_nan() || sigma <= 0.0 {
            return 0.0;
        }
        let sigma = sigma.min(1.0);
        // The first key that reaches σ; the curve reaches it inside the interval before it.
        let j = self
            .s
            .partition_point(|&s| s < sigma)
            .clamp(1, self.s.len() - 1);
        if self.s[j - 1] >= sigma {
            return self.t[j - 1];
        }
        super::solve_monotone(
            |t| self.eval(t),
            |t| self.deriv(t),
            sigma,
            self.t[j - 1],
            self.t[j],
        )
    }

    /// `S'(τ)`, clamped to `[0, 1]` in `τ`.
    pub fn deriv(&self, tau: f64) -> f64 {
        let tau = tau.clamp(0.0, 1.0);
        let (i, h, x) = self.interval(tau);
        let x2 = x * x;
        ((6.0 * x2 - 6.0 * x) * self.s[i] + (-6.0 * x2 + 6.0 * x) * self.s[i + 1]) / h
            + (3.0 * x2 - 4.0 * x + 1.0) * self.m[i]
            + (3.0 * x2 - 2.0 * x) * self.m[i + 1]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn refuses_bad_tables() {
        assert_eq!(SpeedTable::new(&[(0.0, 0.0)]), Err(TableError::TooFew(1)));
        assert!(matches!(
            SpeedTable::new(&[(0.0, 0.1), (1.0, 1.0)]),
            Err(TableError::Ends { .. })
        ));
        assert!(matches!(
            SpeedTable::new(&[(0.0, 0.0), (0.5, 0.6), (0.5, 0.7), (1.0, 1.0)]),
            Err(TableError::TimeNotIncreasing { index: 2, .. })
        ));
        assert!(matches!(
            SpeedTable::new(&[(0.0, 0.0), (0.4, 0.6), (0.5, 0.5), (1.0, 1.0)]),
            Err(TableError::Decreasing { index: 2, .. })
        ));
        assert!(matches!(
            SpeedTable::from_json("[[0,0],[0.5],[1,1]]"),
            Err(TableError::Syntax(_))
        ));
        assert!(matches!(
            SpeedTable::from_json("{"),
            Err(TableError::Syntax(_))
        ));
    }

    #[test]
    fn messages_never_quote_the_table() {
        let texts = [
            "root:x:0:0:root:/root:/bin/bash\nSECRET=hunter2\n",
            "[[0, 0],\n [0.123456, 0.654321],\n [0.111111, 0.987654],\n [1, 1]]",
            "[[0, 0],\n [0.5, 0.777777],\n [0.6, 0.333333],\n [1, 1]]",
            "[[0, 0.252525],\n [1, 0.757575]]",
            "[[0, 0], [\"hunter2\", 1]]",
            "{\"$serde_json::private::Number\": \"hunter2\"}",
            "[[0, 0], [1e999, 1]]",
            "\"hunter2\"",
            "[[0,0],[1,1]] hunter2",
            "[[0,0],[1,1],\n hunter2]",
            "[[0,0],[1,1],\n \"hunter2\\q\"]",
            "[[0,0],[1,1], {\"hunter2\": 1}]",
            "[[0, 0], [0.4242, 0.4242]]",
        ];
        for text in texts {
            let err = SpeedTable::from_json(text).unwrap_err().to_string();
            for line in text.lines().map(str::trim).filter(|l| !l.is_empty()) {
                assert!(!err.contains(line), "{err:?} quotes {line:?}");
            }
            for word in [
                "hunter2", "root", "SECRET", "123456", "654321", "111111", "987654", "777777",
                "333333", "252525", "757575", "1e999", "4242",
            ] {
                assert!(!err.contains(word), "{err:?} quotes {word:?}");
            }
        }
    }

    #[test]
    fn passes_through_keys_and_stays_monotone() {
        let t = SpeedTable::from_json("[[0,0],[0.2,0.05],[0.3,0.6],[0.6,0.6],[1,1]]").unwrap();
        for (tau, s) in t.keys() {
            assert!((t.eval(tau) - s).abs() < 1e-15);
        }
        let mut prev = -1.0;
        for i in 0..=10_000 {
            let tau = i as f64 / 10_000.0;
            let s = t.eval(tau);
            assert!(s >= prev - 1e-15, "decreases at {tau}");
            assert!((0.0..=1.0).contains(&s));
            prev = s;
        }
        // The flat stretch stays flat.
        assert!((t.eval(0.45) - 0.6).abs() < 1e-15);
    }

    #[test]
    fn derivative_matches_finite_differences() {
        let t = SpeedTable::from_json("[[0,0],[0.25,0.1],[0.7,0.8],[1,1]]").unwrap();
        let h = 1e-7;
        for i in 1..100 {
            let tau = i as f64 / 100.0;
            let fd = (t.eval(tau + h) - t.eval(tau - h)) / (2.0 * h);
            assert!((fd - t.deriv(tau)).abs() < 1e-6, "at {tau}");
        }
    }
}
