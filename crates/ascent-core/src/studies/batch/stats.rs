//! Streaming statistics of a campaign in flat memory: exact mean and
//! standard deviation by Welford's update, and percentiles from a sparse
//! logarithmic histogram (docs/equations.md, "Campaign statistics").
//!
//! The histogram puts a value x ≠ 0 in bin ⌈ln|x| / ln γ⌉ (with its sign),
//! γ = (1 + α)/(1 − α), α = [`RELATIVE_ACCURACY`]; each bin (γ^(k−1), γ^k]
//! is reported by 2γ^k/(γ + 1), which is within a relative α of every value
//! in it. |x| below [`ZERO_BAND`] counts as zero. The number of occupied bins
//! is bounded by the spread of the values (ln(max/min)/ln γ per sign), never
//! by their count: 10⁶ flights need no more memory than 10³. Should a
//! quantity spread so widely that more than [`MAX_BINS`] bins fill, adjacent
//! bins are merged in pairs (γ → γ², bin k → ⌈k/2⌉, which nests exactly) and
//! [`Statistics::relative_accuracy`] reports the coarser accuracy.

use std::collections::BTreeMap;

/// Relative accuracy α of a percentile: the reported value is within
/// α·|true value| of the nearest-rank percentile of the values seen (or
/// within [`ZERO_BAND`] of it near zero).
pub const RELATIVE_ACCURACY: f64 = 1e-6;

/// The most histogram bins a [`Statistics`] keeps (about 3 MB) before merging them in pairs.
pub const MAX_BINS: usize = 65_536;

/// Magnitudes below this are counted as exactly zero by the histogram.
pub const ZERO_BAND: f64 = 1e-9;

/// Mean, standard deviation, extremes and percentiles of a stream of numbers.
/// Non-finite values are counted apart ([`Statistics::non_finite`]) and kept out
/// of every statistic.
#[derive(Debug, Clone, PartialEq)]
pub struct Statistics {
    /// ln γ of the bins now (doubles at each merge).
    ln_gamma: f64,
    n: u64,
    mean: f64,
    m2: f64,
    min: f64,
    max: f64,
    non_finite: u64,
    zero: u64,
    positive: BTreeMap<i32, u64>,
    negative: BTreeMap<i32, u64>,
}

impl Default for Statistics {
    fn default() -> Statistics {
        Statistics {
            ln_gamma: 2.0 * RELATIVE_ACCURACY.atanh(),
            n: 0,
            mean: 0.0,
            m2: 0.0,
            min: 0.0,
            max: 0.0,
            non_finite: 0,
            zero: 0,
            positive: BTreeMap::new(),
            negative: BTreeMap::new(),
        }
    }
}

/// The bins merged in pairs: bin k of γ is inside bin ⌈k/2⌉ of γ².
fn merge(bins: &BTreeMap<i32, u64>) -> BTreeMap<i32, u64> {
    let mut out = BTreeMap::new();
    for (&k, &c) in bins {
        *out.entry(k.div_euclid(2) + k.rem_euclid(2)).or_insert(0) += c;
    }
    out
}

impl Statistics {
    /// An empty summary.
    ///
    /// ```
    /// use ascent_core::batch::Statistics;
    /// let mut s = Statistics::new();
    /// for x in [1.0, 2.0, 3.0, 4.0, f64::NAN] {
    ///     s.push(x);
    /// }
    /// assert_eq!((s.count(), s.non_finite()), (4, 1));
    /// assert!((s.mean() - 2.5).abs() < 1e-12 && s.min() == 1.0 && s.max() == 4.0);
    /// ```
    pub fn new() -> Statistics {
        Statistics::default()
    }

    /// The relative accuracy of [`Statistics::percentile`] now:
    /// [`RELATIVE_ACCURACY`] unless bins were merged.
    pub fn relative_accuracy(&self) -> f64 {
        (self.ln_gamma / 2.0).tanh()
    }

    /// Add one value.
    pub fn push(&mut self, x: f64) {
        if !x.is_finite() {
            self.non_finite += 1;
            return;
        }
        // Welford (1962): the running mean and sum of squared deviations.
        self.n += 1;
        if self.n == 1 {
            self.min = x;
            self.max = x;
        } else {
            self.min = self.min.min(x);
            self.max = self.max.max(x);
        }
        let d = x - self.mean;
        self.mean += d / self.n as f64;
        self.m2 += d * (x - self.mean);
        if x.abs() < ZERO_BAND {
            self.zero += 1;
        } else {
            let k = (x.abs().ln() / self.ln_gamma).ceil() as i32;
            let bins = if x > 0.0 { &mut self.positive } else { &mut self.negative };
            *bins.entry(k).or_insert(0) += 1;
            // Bounded: each merge halves the bins, and the bin index of any
            // finite f64 is within ±1e9 at the starting γ (2^31 > 1e9).
            for _ in 0..64 {
                if self.bins() <= MAX_BINS {
                    break;
                }
                self.positive = merge(&self.positive);
                self.negative = merge(&self.negative);
                self.ln_gamma *= 2.0;
            }
        }
    }

    /// How many finite values were added.
    pub fn count(&self) -> u64 {
        self.n
    }

    /// How many non-finite values were left out.
    pub fn non_finite(&self) -> u64 {
        self.non_finite
    }

    /// The mean (NaN when empty).
    pub fn mean(&self) -> f64 {
        if self.n == 0 {
            f64::NAN
        } else {
            self.mean
        }
    }

    /// The sample standard deviation (n − 1 in the denominator; NaN below two values).
    pub fn std_dev(&self) -> f64 {
        if self.n < 2 {
            f64::NAN
        } else {
            (self.m2 / (self.n - 1) as f64).sqrt()
        }
    }

    /// The smallest value (NaN when empty).
    pub fn min(&self) -> f64 {
        if self.n == 0 {
            f64::NAN
        } else {
            self.min
        }
    }

    /// The largest value (NaN when empty).
    pub fn max(&self) -> f64 {
        if self.n == 0 {
            f64::NAN
        } else {
            self.max
        }
    }

    /// Occupied histogram bins (its memory, in entries).
    pub fn bins(&self) -> usize {
        self.positive.len() + self.negative.len() + usize::from(self.zero > 0)
    }

    /// The nearest-rank `p`-th percentile (0 < p ≤ 100): the value of rank
    /// ⌈p·n/100⌉ in sorted order, to [`RELATIVE_ACCURACY`]. NaN when empty.
    pub fn percentile(&self, p: f64) -> f64 {
        if self.n == 0 || !(p > 0.0 && p <= 100.0) {
            return f64::NAN;
        }
        let rank = ((p / 100.0 * self.n as f64).ceil() as u64).clamp(1, self.n);
        let g = self.ln_gamma.exp();
        let value = |k: i32| 2.0 * (f64::from(k) * self.ln_gamma).exp() / (g + 1.0);
        let mut seen = 0u64;
        // Ascending order: the most negative first (largest magnitude bin).
        for (&k, &c) in self.negative.iter().rev() {
            seen += c;
            if seen >= rank {
                return (-value(k)).clamp(self.min, self.max);
            }
        }
        seen += self.zero;
        if seen >= rank {
            return 0f64.clamp(self.min, self.max);
        }
        for (&k, &c) in &self.positive {
            seen += c;
            if seen >= rank {
                return value(k).clamp(self.min, self.max);
            }
        }
        self.max
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn welford_matches_two_pass() {
        let xs: Vec<f64> = (0..1000).map(|i| 80e3 + ((i * 7919) % 1000) as f64 * 0.37).collect();
        let mut s = Statistics::new();
        xs.iter().for_each(|&x| s.push(x));
        let mean = xs.iter().sum::<f64>() / xs.len() as f64;
        let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (xs.len() - 1) as f64;
        assert!((s.mean() - mean).abs() < 1e-9 * mean);
        assert!((s.std_dev() - var.sqrt()).abs() < 1e-9 * var.sqrt());
    }

    #[test]
    fn percentiles_are_within_the_stated_accuracy() {
        let mut xs: Vec<f64> = (0..5000).map(|i| ((i * 104_729) % 5000) as f64 - 1234.5).collect();
        xs.push(0.0);
        let mut s = Statistics::new();
        xs.iter().for_each(|&x| s.push(x));
        xs.sort_by(f64::total_cmp);
        for p in [1.0, 5.0, 50.0, 95.0, 99.0, 100.0] {
            let rank = (p / 100.0 * xs.len() as f64).ceil() as usize;
            let exact = xs[rank - 1];
            let got = s.percentile(p);
            assert!((got - exact).abs() <= RELATIVE_ACCURACY * exact.abs() + ZERO_BAND, "p{p}: {got} vs {exact}");
        }
        assert_eq!(s.relative_accuracy(), (2.0 * RELATIVE_ACCURACY.atanh() / 2.0).tanh());
        s.push(f64::NAN);
        assert_eq!(s.non_finite(), 1);
        assert_eq!(s.count(), 5001);
    }

    #[test]
    fn a_wide_spread_merges_bins_and_reports_the_coarser_accuracy() {
        let mut xs: Vec<f64> = (0..200_000).map(|i| 1.0001f64.powi(i) * if i % 3 == 0 { -1.0 } else { 1.0 }).collect();
        let mut s = Statistics::new();
        xs.iter().for_each(|&x| s.push(x));
        assert!(s.bins() <= MAX_BINS);
        let a = s.relative_accuracy();
        assert!(a > RELATIVE_ACCURACY && a < 1e-3, "{a}");
        xs.sort_by(f64::total_cmp);
        for p in [1.0, 5.0, 50.0, 95.0, 99.0] {
            let exact = xs[(p / 100.0 * xs.len() as f64).ceil() as usize - 1];
            let got = s.percentile(p);
            assert!((got - exact).abs() <= a * exact.abs() * (1.0 + 1e-9), "p{p}: {got} vs {exact}");
        }
    }
}
