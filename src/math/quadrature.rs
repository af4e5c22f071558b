//! Gauss–Legendre quadrature rules on `[0, 1]`.
//!
//! An `n`-point rule integrates polynomials of degree `2n − 1` exactly. Nodes and weights were
//! computed at 40 digits (roots of the Legendre polynomial `P_n`, weights
//! `2 / ((1 − ξ²) P_n'(ξ)²)`, mapped from `[−1, 1]` to `[0, 1]`); see Abramowitz & Stegun,
//! *Handbook of Mathematical Functions*, table 25.4.

/// 5-point rule: `(node, weight)` on `[0, 1]`.
pub(crate) const GL5: [(f64, f64); 5] = [
    (0.046_910_077_030_668_004, 0.118_463_442_528_094_54),
    (0.230_765_344_947_158_45, 0.239_314_335_249_683_23),
    (0.5, 0.284_444_444_444_444_44),
    (0.769_234_655_052_841_55, 0.239_314_335_249_683_23),
    (0.953_089_922_969_331_99, 0.118_463_442_528_094_54),
];

/// 8-point rule: `(node, weight)` on `[0, 1]` (the tests' reference integrals use it).
#[cfg(test)]
pub(crate) const GL8: [(f64, f64); 8] = [
    (0.019_855_071_751_231_884, 0.050_614_268_145_188_13),
    (0.101_666_761_293_186_63, 0.111_190_517_226_687_24),
    (0.237_233_795_041_835_51, 0.156_853_322_938_943_64),
    (0.408_282_678_752_175_1, 0.181_341_891_689_180_99),
    (0.591_717_321_247_824_9, 0.181_341_891_689_180_99),
    (0.762_766_204_958_164_5, 0.156_853_322_938_943_64),
    (0.898_333_238_706_813_4, 0.111_190_517_226_687_24),
    (0.980_144_928_248_768_1, 0.050_614_268_145_188_13),
];

/// `∫_a^b f` by the given rule.
#[inline]
#[cfg_attr(
    not(test),
    allow(dead_code, reason = "the hot paths unroll the 5-point rule")
)]
pub(crate) fn integrate<const N: usize>(
    rule: &[(f64, f64); N],
    a: f64,
    b: f64,
    f: impl Fn(f64) -> f64,
) -> f64 {
    let h = b - a;
    let mut sum = 0.0;
    for &(x, w) in rule {
        sum += w * f(a + h * x);
    }
    sum * h
}

#[cfg(test)]
mod tests {
    use super::*;

    fn exact_up_to<const N: usize>(rule: &[(f64, f64); N]) {
        let w: f64 = rule.iter().map(|r| r.1).sum();
        assert!((w - 1.0).abs() < 1e-15, "weights sum to {w}");
        for degree in 0..2 * N as i32 {
            let got = integrate(rule, 0.5, 2.0, |x| x.powi(degree));
            let want = (2f64.powi(degree + 1) - 0.5f64.powi(degree + 1)) / f64::from(degree + 1);
            assert!(
                (got - want).abs() < 1e-13 * want.abs().max(1.0),
                "{N}-point rule, degree {degree}: {got} vs {want}"
            );
        }
    }

    #[test]
    fn rules_are_exact_for_their_degree() {
        exact_up_to(&GL5);
        exact_up_to(&GL8);
    }
}
