//! Small, exact statistics for the Monte Carlo study: the Wilson score
//! interval of a win rate, the exact McNemar test of two paired win rates,
//! and percentiles of solve times.
//!
//! ```
//! use gne_examples::stats::{mcnemar_exact_p, percentile, wilson_interval, Z_95};
//!
//! let [lo, hi] = wilson_interval(43, 100, Z_95).unwrap();
//! assert!(lo < 0.43 && 0.43 < hi);
//! // 1 race won only in A, 6 won only in B: p = 2 * (1 + 7) / 2^7.
//! assert!((mcnemar_exact_p(1, 6) - 0.125).abs() < 1e-15);
//! assert_eq!(percentile(&[4.0, 1.0, 3.0, 2.0], 50.0).unwrap(), 2.5);
//! ```

use thiserror::Error;

/// The standard normal quantile of 0.975: the `z` of a two-sided 95% interval.
pub const Z_95: f64 = 1.959_963_984_540_054;

/// What is wrong with the input of a statistic.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum StatsError {
    /// More successes than trials.
    #[error("{successes} successes out of {trials} trials: successes cannot exceed trials")]
    SuccessesExceedTrials {
        /// Successes given.
        successes: u64,
        /// Trials given.
        trials: u64,
    },
    /// The normal quantile is not a finite positive number.
    #[error("z = {0} is not a finite positive normal quantile (use Z_95 for a 95% interval)")]
    BadQuantile(f64),
    /// A percentile of no values was asked for.
    #[error("a percentile of an empty sample is undefined: pass at least one value")]
    EmptySample,
    /// A value of the sample is NaN or infinite.
    #[error("sample value {value} at index {index} is not finite")]
    NonFiniteValue {
        /// Position in the sample.
        index: usize,
        /// The value.
        value: f64,
    },
    /// The percentile level is outside `[0, 100]`.
    #[error("percentile level {0} is outside [0, 100]")]
    BadLevel(f64),
}

/// The Wilson score interval `[lo, hi]` for a binomial proportion
/// `successes / trials` at normal quantile `z` (use [`Z_95`]).
///
/// It is the set of proportions `p` that the score test does not reject:
/// `(p_hat - p)^2 <= z^2 p (1 - p) / n`. Unlike the Wald interval it stays in
/// `[0, 1]` and is sensible at 0 or `n` successes. With no trials nothing is
/// known, and the interval is `[0, 1]`.
pub fn wilson_interval(successes: u64, trials: u64, z: f64) -> Result<[f64; 2], StatsError> {
    if successes > trials {
        return Err(StatsError::SuccessesExceedTrials { successes, trials });
    }
    if !(z.is_finite() && z > 0.0) {
        return Err(StatsError::BadQuantile(z));
    }
    if trials == 0 {
        return Ok([0.0, 1.0]);
    }
    let n = trials as f64;
    let p = successes as f64 / n;
    let z2 = z * z;
    let denom = 1.0 + z2 / n;
    let centre = (p + z2 / (2.0 * n)) / denom;
    let half = z / denom * (p * (1.0 - p) / n + z2 / (4.0 * n * n)).sqrt();
    // At 0 or n successes one end is exactly 0 or 1; rounding must not move it.
    let lo = if successes == 0 { 0.0 } else { centre - half };
    let hi = if successes == trials {
        1.0
    } else {
        centre + half
    };
    Ok([lo.max(0.0), hi.min(1.0)])
}

/// The exact two-sided McNemar p-value from the discordant pairs: `only_a`
/// races won in scenario A only, `only_b` in scenario B only.
///
/// Under the null hypothesis (no difference) each discordant pair falls
/// either way with probability 1/2, so with `n = only_a + only_b` and
/// `m = min(only_a, only_b)`, `p = min(1, 2 P(Bin(n, 1/2) <= m))`. The sum is
/// accumulated in log space, so it stays accurate for tens of thousands of
/// races where `2^n` overflows. No discordant pairs gives `p = 1`.
pub fn mcnemar_exact_p(only_a: u64, only_b: u64) -> f64 {
    let n = only_a + only_b;
    let m = only_a.min(only_b);
    if n == 0 || 2 * m == n {
        // Balanced (or empty): the lower tail already holds half the mass.
        return 1.0;
    }
    let log_cdf = log_binomial_half_cdf(n, m);
    (2.0 * log_cdf.exp()).min(1.0)
}

/// `ln P(Bin(n, 1/2) <= m)`, summing the terms `C(n, k) 2^-n` in log space.
fn log_binomial_half_cdf(n: u64, m: u64) -> f64 {
    // ln of term k, updated by the ratio C(n, k+1) / C(n, k) = (n - k) / (k + 1).
    let mut log_term = -(n as f64) * std::f64::consts::LN_2;
    // Terms grow with k up to m < n/2, so the last is the largest: scale by it.
    let mut log_terms = Vec::with_capacity(m as usize + 1);
    for k in 0..=m {
        log_terms.push(log_term);
        log_term += ((n - k) as f64).ln() - ((k + 1) as f64).ln();
    }
    let largest = log_terms.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let sum: f64 = log_terms.iter().map(|t| (t - largest).exp()).sum();
    largest + sum.ln()
}

/// The `level`-th percentile (`0..=100`) of `values`, interpolating linearly
/// between order statistics (the common "type 7" definition: position
/// `level / 100 * (n - 1)` in the sorted sample).
pub fn percentile(values: &[f64], level: f64) -> Result<f64, StatsError> {
    let sorted = sorted_finite(values)?;
    percentile_of_sorted(&sorted, level)
}

/// The median of `values` (the 50th [`percentile`]).
pub fn median(values: &[f64]) -> Result<f64, StatsError> {
    percentile(values, 50.0)
}

/// The `level`-th percentile of a sample already sorted ascending and
/// checked finite (see [`sorted_finite`]), so that several levels of one
/// sample sort it only once.
pub fn percentile_of_sorted(sorted: &[f64], level: f64) -> Result<f64, StatsError> {
    if !(0.0..=100.0).contains(&level) {
        return Err(StatsError::BadLevel(level));
    }
    let Some(&last) = sorted.last() else {
        return Err(StatsError::EmptySample);
    };
    let position = level / 100.0 * (sorted.len() - 1) as f64;
    let below = position.floor() as usize;
    if below + 1 >= sorted.len() {
        return Ok(last);
    }
    let fraction = position - below as f64;
    Ok(sorted[below] + fraction * (sorted[below + 1] - sorted[below]))
}

/// A sorted copy of `values`, after checking that every value is finite.
pub fn sorted_finite(values: &[f64]) -> Result<Vec<f64>, StatsError> {
    if let Some((index, &value)) = values.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        return Err(StatsError::NonFiniteValue { index, value });
    }
    let mut sorted = values.to_vec();
    sorted.sort_by(f64::total_cmp);
    Ok(sorted)
}
