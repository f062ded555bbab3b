//! MATLAB's `findpeaks`, the peak finder of the report's metrics and of the Bode peaks.

/// MATLAB's `findpeaks(y)` peak indices (no options): a peak is a sample larger than its
/// neighbours; the first and last samples are never peaks; in a flat run of equal values
/// only its first sample is a candidate, and the run is a peak when the values before and
/// after the run are both lower (a plateau at an end of the data is not a peak).
///
/// This is `findpeaks`'s `findLocalMaxima`: collapse runs of equal values to their first
/// index, then keep the points where the sign of the first difference goes from `+` to `−`.
/// The data must be finite (the caller checks).
pub fn findpeaks(y: &[f64]) -> Vec<usize> {
    // Indices of the first sample of each run of equal values.
    let mut runs: Vec<usize> = Vec::with_capacity(y.len());
    for (i, &v) in y.iter().enumerate() {
        if i == 0 || v != y[i - 1] {
            runs.push(i);
        }
    }
    let mut peaks = Vec::new();
    for w in runs.windows(3) {
        let (a, b, c) = (y[w[0]], y[w[1]], y[w[2]]);
        if b > a && b > c {
            peaks.push(w[1]);
        }
    }
    peaks
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn findpeaks_matlab_semantics() {
        // Strict maxima; endpoints excluded even when they are the largest values.
        assert_eq!(findpeaks(&[5.0, 1.0, 3.0, 2.0, 4.0, 0.0, 6.0]), vec![2, 4]);
        // A flat peak counts once, at its first sample.
        assert_eq!(findpeaks(&[0.0, 1.0, 2.0, 2.0, 2.0, 1.0]), vec![2]);
        // A flat step up then up again is no peak; a plateau at the end is no peak.
        assert_eq!(findpeaks(&[0.0, 1.0, 1.0, 2.0, 1.0]), vec![3]);
        assert_eq!(findpeaks(&[0.0, 1.0, 2.0, 2.0]), Vec::<usize>::new());
        assert_eq!(findpeaks(&[2.0, 2.0, 1.0]), Vec::<usize>::new());
        assert_eq!(findpeaks(&[1.0]), Vec::<usize>::new());
    }
}
