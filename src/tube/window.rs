//! Minimum and maximum of any index range of a fixed sequence in O(1) after an O(n log n)
//! set-up: a sparse table (Bender & Farach-Colton, "The LCA problem revisited", 2000, §3).
//! Level k holds the extrema of every run of 2^k consecutive values; a range [i0, i1) is
//! covered by two (overlapping) runs of the largest 2^k ≤ i1 − i0. Overlap is harmless for
//! min and max, and the answer is one of the values, so no rounding is involved.

/// The extrema of every power-of-two run of a sequence.
pub(super) struct RangeExtrema {
    /// `levels[k][i]` = (min, max) of `y[i..i + 2^k]`.
    levels: Vec<Vec<(f64, f64)>>,
}

fn combine(a: (f64, f64), b: (f64, f64)) -> (f64, f64) {
    (a.0.min(b.0), a.1.max(b.1))
}

impl RangeExtrema {
    /// The table of `y` (n·⌈log₂ n⌉ pairs).
    pub(super) fn new(y: &[f64]) -> RangeExtrema {
        let mut levels = vec![y.iter().map(|&v| (v, v)).collect::<Vec<_>>()];
        let mut run = 1;
        while 2 * run <= y.len() {
            let below = &levels[levels.len() - 1];
            let level = (0..=y.len() - 2 * run)
                .map(|i| combine(below[i], below[i + run]))
                .collect();
            levels.push(level);
            run *= 2;
        }
        RangeExtrema { levels }
    }

    /// (min, max) of `y[i0..i1]`, `None` for an empty range.
    pub(super) fn get(&self, i0: usize, i1: usize) -> Option<(f64, f64)> {
        if i1 <= i0 {
            return None;
        }
        let k = (usize::BITS - 1 - (i1 - i0).leading_zeros()) as usize;
        let level = &self.levels[k];
        Some(combine(level[i0], level[i1 - (1 << k)]))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_range_matches_a_scan() {
        let y: Vec<f64> = (0..37).map(|i| ((i * 7919) % 23) as f64 - 11.0).collect();
        let table = RangeExtrema::new(&y);
        for i0 in 0..=y.len() {
            for i1 in 0..=y.len() {
                let scan = (i0 < i1).then(|| {
                    let s = &y[i0..i1];
                    let min = s.iter().copied().fold(f64::INFINITY, f64::min);
                    let max = s.iter().copied().fold(f64::NEG_INFINITY, f64::max);
                    (min, max)
                });
                assert_eq!(table.get(i0, i1), scan, "[{i0}, {i1})");
            }
        }
        assert_eq!(RangeExtrema::new(&[]).get(0, 0), None);
    }
}
