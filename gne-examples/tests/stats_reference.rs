//! The study's statistics against independent truth: published Wilson
//! intervals, the score-test equation they invert, exact integer binomial
//! sums, and hand-computed percentiles.

mod support;
use support::*;

use gne_examples::stats::{StatsError, Z_95, mcnemar_exact_p, median, percentile, wilson_interval};

/// Newcombe (1998), "Two-sided confidence intervals for the single
/// proportion", Statistics in Medicine 17, table II, method 3 (score interval
/// without continuity correction), to the four decimals printed there.
#[test]
fn wilson_matches_newcombe_table() {
    let cases = [
        (81, 263, 0.2553, 0.3662),
        (15, 148, 0.0624, 0.1605),
        (0, 20, 0.0, 0.1611),
        (1, 29, 0.0061, 0.1718),
    ];
    for (x, n, lo, hi) in cases {
        let [l, h] = wilson_interval(x, n, Z_95).unwrap();
        assert!((l - lo).abs() < 6e-5, "{x}/{n}: lo {l} vs {lo}");
        assert!((h - hi).abs() < 6e-5, "{x}/{n}: hi {h} vs {hi}");
    }
}

/// Each end of the interval solves the score equation
/// `(p_hat - p)^2 = z^2 p (1 - p) / n`.
#[test]
fn wilson_ends_solve_the_score_equation() {
    for (x, n) in [
        (43u64, 100u64),
        (54, 100),
        (1, 10_000),
        (9_999, 10_000),
        (7, 13),
    ] {
        let p_hat = x as f64 / n as f64;
        for p in wilson_interval(x, n, Z_95).unwrap() {
            let lhs = (p_hat - p).powi(2);
            let rhs = Z_95 * Z_95 * p * (1.0 - p) / n as f64;
            assert!(
                (lhs - rhs).abs() < 1e-14,
                "{x}/{n}: p = {p}: {lhs} vs {rhs}"
            );
        }
    }
}

#[test]
fn wilson_edge_cases() {
    assert_eq!(wilson_interval(0, 0, Z_95).unwrap(), [0.0, 1.0]);
    let [lo, hi] = wilson_interval(20, 20, Z_95).unwrap();
    assert_eq!(hi, 1.0);
    // Mirror of 0/20.
    assert!((lo - (1.0 - 0.1611)).abs() < 6e-5);
    assert!(matches!(
        wilson_interval(3, 2, Z_95),
        Err(StatsError::SuccessesExceedTrials { .. })
    ));
    assert!(matches!(
        wilson_interval(1, 2, f64::NAN),
        Err(StatsError::BadQuantile(_))
    ));
    assert!(matches!(
        wilson_interval(1, 2, -1.0),
        Err(StatsError::BadQuantile(_))
    ));
}

#[test]
fn mcnemar_matches_exact_integer_sums() {
    // Hand check: b = 3, c = 17: 2 (1 + 20 + 190 + 1140) / 2^20 = 0.0025768...
    assert!((mcnemar_exact_p(3, 17) - 2.0 * 1351.0 / 1_048_576.0).abs() < 1e-16);
    for b in 0..40 {
        for c in 0..40 {
            let exact = mcnemar_by_integers(b, c);
            let got = mcnemar_exact_p(b, c);
            assert!(
                (got - exact).abs() <= 1e-12 * exact.max(1e-300),
                "b = {b}, c = {c}: {got} vs {exact}"
            );
            assert_eq!(got, mcnemar_exact_p(c, b), "symmetric in b, c");
        }
    }
    assert_eq!(mcnemar_exact_p(0, 0), 1.0);
    assert_eq!(mcnemar_exact_p(5, 5), 1.0);
}

/// For n up to about 1020, `C(n, k) / 2^n` still fits a double, so a direct
/// product (no logarithms) is an independent computation.
#[test]
fn mcnemar_matches_direct_doubles_at_a_thousand_pairs() {
    let n = 1000u64;
    let direct = |m: u64| -> f64 {
        let mut term = 1.0f64; // C(n, 0)
        let mut tail = 0.0;
        for k in 0..=m {
            tail += term;
            term *= (n - k) as f64 / (k + 1) as f64;
        }
        (2.0 * tail / 2f64.powi(n as i32)).min(1.0)
    };
    for m in [0u64, 1, 100, 440, 470, 480, 499] {
        let got = mcnemar_exact_p(m, n - m);
        let want = direct(m);
        assert!(
            (got - want).abs() <= 1e-11 * want,
            "m = {m}: {got} vs {want}"
        );
    }
}

/// For ten thousand discordant pairs the exact p-value is close to the
/// continuity-corrected normal approximation, and stays finite and in (0, 1].
#[test]
fn mcnemar_is_safe_for_ten_thousand_races() {
    for (b, c) in [
        (4_900u64, 5_100u64),
        (4_950, 5_050),
        (4_800, 5_200),
        (0, 10_000),
    ] {
        let p = mcnemar_exact_p(b, c);
        assert!(p.is_finite() && (0.0..=1.0).contains(&p), "{b}, {c}: {p}");
        let n = (b + c) as f64;
        let z = ((c as f64 - b as f64).abs() - 1.0) / n.sqrt();
        let normal = erfc(z / std::f64::consts::SQRT_2);
        if b > 0 {
            assert!(
                (p - normal).abs() < 0.02 * normal,
                "{b}, {c}: {p} vs normal {normal}"
            );
        } else {
            // 2 / 2^10000 underflows: the answer is 0 to double precision.
            assert_eq!(p, 0.0);
        }
    }
}

/// Complementary error function (Numerical Recipes `erfcc`, relative error
/// below 1.2e-7), to compare against the normal approximation.
fn erfc(x: f64) -> f64 {
    let z = x.abs();
    let t = 1.0 / (1.0 + 0.5 * z);
    let r = t
        * (-z * z - 1.265_512_23
            + t * (1.000_023_68
                + t * (0.374_091_96
                    + t * (0.096_784_18
                        + t * (-0.186_288_06
                            + t * (0.278_868_07
                                + t * (-1.135_203_98
                                    + t * (1.488_515_87
                                        + t * (-0.822_152_23 + t * 0.170_872_77)))))))))
            .exp();
    if x >= 0.0 { r } else { 2.0 - r }
}

#[test]
fn percentiles_by_hand() {
    let v = [4.0, 1.0, 3.0, 2.0];
    // Sorted 1, 2, 3, 4; position q (n - 1) = 3 q.
    assert_eq!(median(&v).unwrap(), 2.5);
    assert!((percentile(&v, 95.0).unwrap() - 3.85).abs() < 1e-12);
    assert_eq!(percentile(&v, 0.0).unwrap(), 1.0);
    assert_eq!(percentile(&v, 100.0).unwrap(), 4.0);
    assert_eq!(median(&[7.0, 1.0, 5.0]).unwrap(), 5.0);
    assert_eq!(percentile(&[3.0], 95.0).unwrap(), 3.0);
    assert_eq!(median(&[]), Err(StatsError::EmptySample));
    assert!(matches!(
        median(&[1.0, f64::NAN]),
        Err(StatsError::NonFiniteValue { index: 1, .. })
    ));
    assert!(matches!(
        percentile(&v, 101.0),
        Err(StatsError::BadLevel(_))
    ));
}
