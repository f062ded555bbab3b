//! Summary statistics of a sample of values: mean, sample standard deviation, extremes and
//! percentiles.
//!
//! **Percentiles** are the linear interpolation between order statistics (R's type 7,
//! NumPy's default, Excel's `PERCENTILE.INC`): with the finite values
//! sorted, `x₍₀₎ ≤ … ≤ x₍ₙ₋₁₎`, the `p`-quantile is `x₍ₖ₎ + (h − k)(x₍ₖ₊₁₎ − x₍ₖ₎)` with
//! `h = (n − 1)p`, `k = ⌊h⌋`. It is `x₍₀₎` at `p = 0`, `x₍ₙ₋₁₎` at `p = 1`, the middle value
//! (or the mean of the two middle ones) at `p = 0.5`.

/// The statistics of one quantity over the samples where it is finite.
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Summary {
    /// Number of finite values the statistics are over.
    pub count: usize,
    /// Mean.
    pub mean: f64,
    /// Sample standard deviation (divisor `n − 1`); NaN for fewer than two values.
    pub std: f64,
    /// Smallest value.
    pub min: f64,
    /// Largest value.
    pub max: f64,
    /// 5th percentile (see the module documentation for the definition).
    pub p5: f64,
    /// Median.
    pub p50: f64,
    /// 95th percentile.
    pub p95: f64,
}

/// The `p`-quantile (`0 ≤ p ≤ 1`) of sorted finite values by linear interpolation between
/// order statistics (R's type 7); NaN for no values.
pub fn percentile(sorted: &[f64], p: f64) -> f64 {
    let n = sorted.len();
    if n == 0 {
        return f64::NAN;
    }
    let (h, k) = rank(n, p);
    if k + 1 >= n {
        return sorted[n - 1];
    }
    between(h, k, sorted[k], sorted[k + 1])
}

/// The fractional rank `h = (n − 1)p` of the `p`-quantile of `n ≥ 1` values and its
/// floor `k` (at most `n − 1`).
fn rank(n: usize, p: f64) -> (f64, usize) {
    let h = (n - 1) as f64 * p.clamp(0.0, 1.0);
    (h, (h.floor() as usize).min(n - 1))
}

/// The interpolation between the order statistics `x₍ₖ₎` and `x₍ₖ₊₁₎` at rank `h`.
fn between(h: f64, k: usize, xk: f64, next: f64) -> f64 {
    xk + (h - k as f64) * (next - xk)
}

impl Summary {
    /// The statistics of the finite values of `values`; NaN values of every statistic (and
    /// `count` 0) when none is finite. The mean and the standard deviation are two-pass
    /// (the mean first, then the squared deviations from it), which keeps a small spread
    /// about a large mean accurate.
    pub fn of(values: impl IntoIterator<Item = f64>) -> Summary {
        let mut v: Vec<f64> = values.into_iter().filter(|x| x.is_finite()).collect();
        Self::of_vec(&mut v)
    }

    /// As [`Summary::of`] on values that are already finite; reorders `v` in place.
    ///
    /// The mean and the deviations are summed in the order of `v`; the extremes and the
    /// percentiles are order statistics found by selection (`select_nth_unstable`, linear
    /// time), not by a sort: they are the sorted values' entries exactly.
    pub fn of_vec(v: &mut [f64]) -> Summary {
        let n = v.len();
        if n == 0 {
            return Summary {
                count: 0,
                mean: f64::NAN,
                std: f64::NAN,
                min: f64::NAN,
                max: f64::NAN,
                p5: f64::NAN,
                p50: f64::NAN,
                p95: f64::NAN,
            };
        }
        let mean = v.iter().sum::<f64>() / n as f64;
        let std = if n > 1 {
            (v.iter().map(|x| (x - mean) * (x - mean)).sum::<f64>() / (n - 1) as f64).sqrt()
        } else {
            f64::NAN
        };
        let (min, max) = v
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &x| {
                (lo.min(x), hi.max(x))
            });
        Summary {
            count: n,
            mean,
            std,
            min,
            max,
            p5: percentile_selected(v, 0.05),
            p50: percentile_selected(v, 0.5),
            p95: percentile_selected(v, 0.95),
        }
    }
}

/// [`percentile`] of unsorted finite values (at least one), the two order statistics it
/// needs found by selection; reorders `v`.
fn percentile_selected(v: &mut [f64], p: f64) -> f64 {
    let (h, k) = rank(v.len(), p);
    let (_, &mut xk, above) = v.select_nth_unstable_by(k, f64::total_cmp);
    match above.iter().copied().min_by(f64::total_cmp) {
        Some(next) => between(h, k, xk, next),
        None => xk,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hand_computed_summary() {
        // 1..=5 with a NaN and an infinity left out: mean 3, std √2.5,
        // p5: h = 0.2 → 1.2; p50 = 3; p95: h = 3.8 → 4.8.
        let s = Summary::of([5.0, 1.0, f64::NAN, 3.0, 2.0, f64::INFINITY, 4.0]);
        assert_eq!(s.count, 5);
        assert_eq!((s.mean, s.min, s.max, s.p50), (3.0, 1.0, 5.0, 3.0));
        assert!((s.std - 2.5f64.sqrt()).abs() < 1e-15);
        assert!((s.p5 - 1.2).abs() < 1e-15 && (s.p95 - 4.8).abs() < 1e-15);
        // An even count: the median is the mean of the middle two.
        assert_eq!(Summary::of([4.0, 1.0, 3.0, 2.0]).p50, 2.5);
        let one = Summary::of([7.0]);
        assert_eq!((one.mean, one.p5, one.p95), (7.0, 7.0, 7.0));
        assert!(one.std.is_nan());
        assert_eq!(Summary::of([f64::NAN]).count, 0);
        assert_eq!(percentile(&[1.0, 2.0], 1.0), 2.0);
    }

    #[test]
    fn selected_percentiles_are_the_sorted_ones() {
        // Against the definition on the sorted values, with ties and every length up to 60.
        let mut rng = crate::montecarlo::rng::SampleRng::for_sample(7, 0);
        for n in 1..=60 {
            let v: Vec<f64> = (0..n).map(|_| (rng.next_u64() % 17) as f64 - 8.0).collect();
            let mut sorted = v.clone();
            sorted.sort_by(f64::total_cmp);
            let sum = Summary::of(v.iter().copied());
            assert_eq!((sum.min, sum.max), (sorted[0], sorted[n - 1]), "n = {n}");
            for (p, got) in [(0.05, sum.p5), (0.5, sum.p50), (0.95, sum.p95)] {
                assert_eq!(got, percentile(&sorted, p), "n = {n}, p = {p}");
            }
        }
    }
}
