//! The "Rectangle" tube of csv-compare 2.0.3 with its legacy base, as `tube_compare.py`
//! states it (see the module [`tube`](super) for the definition and the sources).

use super::table::Table;
use super::window::RangeExtrema;

/// Tolerances of the tube comparison.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TubeOptions {
    /// Relative size of the tube: half-width `X = tol·baseX` in time, half-height
    /// `Y = tol·baseY` in value. Default `2e-3`, the `Tolerance: 2e-3` of every MSL
    /// `compare_passed.log`.
    pub tol: f64,
    /// Floor of `baseY`, so that a constant signal still gets a tube. Default `1e-12`
    /// (csv-compare 2.0.x, which judged the MSL v4.0.0 results: an identically zero
    /// signal must then stay within 2e-15); csv-compare ≥ 2.1.0 uses `1e-3`
    /// ([`TubeOptions::csv_compare_2_1`]).
    pub nominal: f64,
}

impl Default for TubeOptions {
    /// `tol = 2e-3`, `nominal = 1e-12`: the check that passed the MSL v4.0.0 references.
    fn default() -> TubeOptions {
        TubeOptions {
            tol: 2e-3,
            nominal: 1e-12,
        }
    }
}

impl TubeOptions {
    /// csv-compare ≥ 2.1.0 (2024): `tol = 2e-3` and the "default nominal value"
    /// `nominal = 1e-3`, which loosens the tubes of near-zero signals.
    pub fn csv_compare_2_1() -> TubeOptions {
        TubeOptions {
            nominal: 1e-3,
            ..TubeOptions::default()
        }
    }
}

/// Why a signal could not be compared at all.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Missing {
    /// The result has no column of that name (a failure, as in `tube_compare.py`).
    InResult,
    /// A signal asked for is not in the reference (a failure here; `tube_compare.py` only
    /// prints a note and counts it as passed).
    InReference,
}

/// The verdict on one signal.
#[derive(Debug, Clone, PartialEq)]
pub struct SignalResult {
    /// The signal's column name (empty when it comes from [`compare_signal`] directly).
    pub name: String,
    /// Set when the signal is missing from one of the tables; nothing was compared then.
    pub missing: Option<Missing>,
    /// The tube's half-width in time, `X = tol·baseX` (NaN without reference samples).
    pub x_halfwidth: f64,
    /// The tube's half-height in value, `Y = tol·baseY` (NaN without reference samples).
    pub y_halfheight: f64,
    /// The result samples outside the tube, in order, as `(t, y, lower, upper)`, the tube
    /// being `[lower, upper]` at `t` (both `Y` included).
    pub outside: Vec<(f64, f64, f64, f64)>,
    /// The largest distance of a sample outside the tube to it (`0` if none is outside,
    /// infinite for a NaN sample or a missing signal).
    pub max_excess: f64,
    /// For information: the largest `|y − ref(t)|` over the checked result samples, `ref`
    /// the piecewise-linear reference held constant outside its time span, and at a repeated
    /// time stamp the distance to the vertical segment (NaN for a missing signal or no
    /// checked samples, infinite for a NaN sample).
    pub max_abs_error: f64,
}

impl SignalResult {
    /// No sample outside the tube and nothing missing.
    pub fn passed(&self) -> bool {
        self.missing.is_none() && self.outside.is_empty()
    }

    pub(super) fn missing(name: &str, why: Missing, (x, y): (f64, f64)) -> SignalResult {
        SignalResult {
            name: name.to_string(),
            missing: Some(why),
            x_halfwidth: x,
            y_halfheight: y,
            outside: Vec::new(),
            max_excess: f64::INFINITY,
            max_abs_error: f64::NAN,
        }
    }
}

/// Checks one result signal against the tube around one reference signal.
///
/// With `baseX = max(t_max − t_min, |t_min|, 1e-12)` over the reference times and
/// `baseY = max(y_max − y_min, |y_min|, nominal)` over its values, the tube has half-width
/// `X = tol·baseX` and half-height `Y = tol·baseY`:
///
/// ```text
/// lower(t) = min { ref(s) : |s − t| ≤ X } − Y,   upper(t) = max { ref(s) : |s − t| ≤ X } + Y
/// ```
///
/// `ref` the piecewise-linear interpolant of the reference samples, held constant outside
/// their span; at a repeated time stamp it is a vertical segment and all its values count.
/// Since `ref` is piecewise linear, its extrema over a window are among the window's end
/// values and the samples inside it; those are found by two binary searches and one
/// range-extrema lookup, so a comparison costs O((n + m) log n) for n reference and m result
/// samples. Each result sample with `t ≤ t_ref_end + X` must satisfy `lower ≤ y ≤ upper`;
/// the first later one ends the check. The arithmetic is that of `tube_compare.py`
/// operation for operation, so the verdicts agree bit for bit; one departure: a NaN result
/// sample counts as outside (the Python comparisons let it pass).
///
/// An empty reference admits nothing: every result sample is outside (bounds NaN).
///
/// # Panics
///
/// If `ref_t` and `ref_y`, or `test_t` and `test_y`, differ in length. `ref_t` must be
/// non-decreasing and the reference values finite, as [`Table`] guarantees for times.
pub fn compare_signal(
    ref_t: &[f64],
    ref_y: &[f64],
    test_t: &[f64],
    test_y: &[f64],
    options: &TubeOptions,
) -> SignalResult {
    assert_eq!(
        ref_t.len(),
        ref_y.len(),
        "reference time and values differ in length"
    );
    assert_eq!(
        test_t.len(),
        test_y.len(),
        "result time and values differ in length"
    );
    let (x, y_half) = half_sizes(ref_t, ref_y, options);
    let mut result = SignalResult {
        name: String::new(),
        missing: None,
        x_halfwidth: x,
        y_halfheight: y_half,
        outside: Vec::new(),
        max_excess: 0.0,
        max_abs_error: f64::NAN,
    };
    let Some(&t_end) = ref_t.last() else {
        result.outside = (test_t.iter().zip(test_y))
            .map(|(&t, &y)| (t, y, f64::NAN, f64::NAN))
            .collect();
        if !result.outside.is_empty() {
            result.max_excess = f64::INFINITY;
        }
        return result;
    };
    let reference = Reference::new(ref_t, ref_y);
    for (&t, &y) in test_t.iter().zip(test_y) {
        if t > t_end + x {
            break;
        }
        let (lo, hi) = reference.window(t - x, t + x);
        let (lower, upper) = (lo - y_half, hi + y_half);
        if !(lower <= y && y <= upper) {
            result.outside.push((t, y, lower, upper));
            let excess = if y.is_nan() {
                f64::INFINITY
            } else {
                (lower - y).max(y - upper)
            };
            result.max_excess = result.max_excess.max(excess);
        }
        let (a, b) = reference.at(t);
        let error = if y.is_nan() {
            f64::INFINITY
        } else {
            (a - y).max(y - b).max(0.0)
        };
        result.max_abs_error = if result.max_abs_error.is_nan() {
            error
        } else {
            result.max_abs_error.max(error)
        };
    }
    result
}

/// Compares the named signals (default: every reference column after the time) of `result`
/// against `reference`, in the order asked, with [`compare_signal`] on each table's time
/// column. A signal missing from either table fails (see [`Missing`]); names are matched
/// exactly, the first column of a repeated name counts.
pub fn compare(
    reference: &Table,
    result: &Table,
    signals: Option<&[&str]>,
    options: &TubeOptions,
) -> Vec<SignalResult> {
    let every: Vec<&str>;
    let names = match signals {
        Some(names) => names,
        None => {
            every = reference.names.iter().skip(1).map(String::as_str).collect();
            &every
        }
    };
    names
        .iter()
        .map(|&name| {
            let Some(ref_y) = reference.column(name) else {
                return SignalResult::missing(name, Missing::InReference, (f64::NAN, f64::NAN));
            };
            let Some(test_y) = result.column(name) else {
                let sizes = half_sizes(reference.time(), ref_y, options);
                return SignalResult::missing(name, Missing::InResult, sizes);
            };
            let mut r = compare_signal(reference.time(), ref_y, result.time(), test_y, options);
            r.name = name.to_string();
            r
        })
        .collect()
}

/// `(X, Y)`, the tube's half-width and half-height (NaN for an empty reference).
fn half_sizes(ref_t: &[f64], ref_y: &[f64], options: &TubeOptions) -> (f64, f64) {
    if ref_t.is_empty() {
        return (f64::NAN, f64::NAN);
    }
    let (t_min, t_max) = extrema(ref_t);
    let (y_min, y_max) = extrema(ref_y);
    let base_x = (t_max - t_min).max(t_min.abs()).max(1e-12);
    let base_y = (y_max - y_min).max(y_min.abs()).max(options.nominal);
    (options.tol * base_x, options.tol * base_y)
}

fn extrema(v: &[f64]) -> (f64, f64) {
    let min = v.iter().copied().fold(f64::INFINITY, f64::min);
    let max = v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    (min, max)
}

/// A non-empty reference signal with its range-extrema table.
struct Reference<'a> {
    t: &'a [f64],
    y: &'a [f64],
    extrema: RangeExtrema,
}

impl<'a> Reference<'a> {
    fn new(t: &'a [f64], y: &'a [f64]) -> Reference<'a> {
        Reference {
            t,
            y,
            extrema: RangeExtrema::new(y),
        }
    }

    /// The interpolant at `t` (`interp` of `tube_compare.py`): constant outside the span;
    /// inside it, on the segment `t[j−1] ≤ t < t[j]`, which has `t[j−1] < t[j]`.
    fn interp(&self, t: f64) -> f64 {
        let n = self.t.len();
        if t <= self.t[0] {
            return self.y[0];
        }
        if t >= self.t[n - 1] {
            return self.y[n - 1];
        }
        let j = self.t.partition_point(|&s| s <= t);
        let (x0, x1, y0, y1) = (self.t[j - 1], self.t[j], self.y[j - 1], self.y[j]);
        y0 + (y1 - y0) * (t - x0) / (x1 - x0)
    }

    /// Min and max of the interpolant on `[t0, t1]` (`window_extrema`): the end values and
    /// every sample with `t0 ≤ t_i ≤ t1`.
    fn window(&self, t0: f64, t1: f64) -> (f64, f64) {
        let (a, b) = (self.interp(t0), self.interp(t1));
        let (lo, hi) = (a.min(b), a.max(b));
        let i0 = self.t.partition_point(|&s| s < t0);
        let i1 = self.t.partition_point(|&s| s <= t1);
        match self.extrema.get(i0, i1) {
            Some((min, max)) => (lo.min(min), hi.max(max)),
            None => (lo, hi),
        }
    }

    /// The range of the reference at `t`: the vertical segment of the samples stamped `t`
    /// if any, else the interpolant's value.
    fn at(&self, t: f64) -> (f64, f64) {
        let i0 = self.t.partition_point(|&s| s < t);
        let i1 = self.t.partition_point(|&s| s <= t);
        self.extrema.get(i0, i1).unwrap_or_else(|| {
            let v = self.interp(t);
            (v, v)
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    const DEFAULT: TubeOptions = TubeOptions {
        tol: 2e-3,
        nominal: 1e-12,
    };

    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() <= 1e-12 * b.abs().max(1.0)
    }

    /// Times at which `r` has samples outside.
    fn outside_at(r: &SignalResult) -> Vec<f64> {
        r.outside.iter().map(|o| o.0).collect()
    }

    #[test]
    fn ramp_tube_is_widened_by_x_and_y() {
        // baseX = baseY = 2, so X = Y = 4e-3; at t the tube is [t − X − Y, t + X + Y].
        let (t, y) = ([0.0, 1.0, 2.0], [0.0, 1.0, 2.0]);
        let big_y = 4e-3;
        let eps = 1e-9 * big_y;
        let test_t = [0.25, 0.5, 1.0, 1.0, 1.0, 1.0];
        let test_y = [
            0.25,
            0.492 - eps,
            1.008 - eps,
            1.008 + eps,
            0.992 + eps,
            0.992 - eps,
        ];
        let r = compare_signal(&t, &y, &test_t, &test_y, &DEFAULT);
        assert!(close(r.x_halfwidth, 4e-3) && close(r.y_halfheight, big_y));
        assert_eq!(outside_at(&r), [0.5, 1.0, 1.0]);
        let (_, _, lo, hi) = r.outside[0];
        assert!(close(lo, 0.492) && close(hi, 0.508), "{lo} {hi}");
        let (_, v, lo, hi) = r.outside[1];
        assert!(v == 1.008 + eps && close(lo, 0.992) && close(hi, 1.008));
        assert_eq!(r.outside[2].1, 0.992 - eps);
        assert!((r.max_excess - eps).abs() < 1e-15, "{}", r.max_excess);
        assert!(close(r.max_abs_error, 0.008 + eps));
        assert!(!r.passed());
    }

    #[test]
    fn a_repeated_time_stamp_is_a_vertical_segment() {
        // A unit step at t = 1 (two rows at t = 1): X = 2e-3·2 = 4e-3, Y = 2e-3·1 = 2e-3.
        let (t, y) = ([0.0, 1.0, 1.0, 2.0], [0.0, 0.0, 1.0, 1.0]);
        let eps = 1e-9 * 2e-3;
        let cases = [
            (0.995, 0.5, false),        // window [0.991, 0.999] misses the step: [−Y, Y]
            (0.997, 0.5, true),         // window reaches t = 1: both values, [−Y, 1 + Y]
            (1.0, 0.5, true),           // on the vertical segment
            (1.0, 1.002 - eps, true),   // just inside its top
            (1.0, 1.002 + eps, false),  // just outside
            (1.0, -0.002 - eps, false), // just below its foot
            (1.003, 0.0, true),         // window [0.999, 1.007] still holds the foot
            (1.005, 0.0, false),        // window [1.001, 1.009]: [1 − Y, 1 + Y]
        ];
        let test_t: Vec<f64> = cases.iter().map(|c| c.0).collect();
        let test_y: Vec<f64> = cases.iter().map(|c| c.1).collect();
        let r = compare_signal(&t, &y, &test_t, &test_y, &DEFAULT);
        assert!(close(r.x_halfwidth, 4e-3) && close(r.y_halfheight, 2e-3));
        let expected: Vec<(f64, f64)> = cases.iter().filter(|c| !c.2).map(|c| (c.0, c.1)).collect();
        let got: Vec<(f64, f64)> = r.outside.iter().map(|o| (o.0, o.1)).collect();
        assert_eq!(got, expected);
        let (_, _, lo, hi) = r.outside[1];
        assert!(close(lo, -0.002) && close(hi, 1.002));
        let (_, _, lo, hi) = r.outside[3];
        assert!(close(lo, 0.998) && close(hi, 1.002));
        // |y − ref| is 0 on the segment; the worst is (1.005, 0) against 1.
        assert!(close(r.max_abs_error, 1.0));
        assert!(close(r.max_excess, 0.998));
    }

    #[test]
    fn an_identically_zero_signal_must_stay_within_2e_15() {
        let t = [0.0, 0.5, 1.0, 1.5, 1.5];
        let y = [0.0; 5];
        let r = compare_signal(&t, &y, &t, &y, &DEFAULT);
        assert!(r.passed() && r.max_excess == 0.0 && r.max_abs_error == 0.0);
        assert_eq!(r.y_halfheight, 2e-3 * 1e-12);
        assert!(close(r.y_halfheight / 2e-15, 1.0));
        let test_y = [0.0, -0.0, 1e-15, 3e-15, -3e-15];
        let r = compare_signal(&t, &y, &t, &test_y, &DEFAULT);
        assert_eq!(outside_at(&r), [1.5, 1.5]);
        // csv-compare ≥ 2.1.0 floors baseY at 1e-3: Y = 2e-6.
        let r = compare_signal(&t, &y, &t, &[1e-6; 5], &TubeOptions::csv_compare_2_1());
        assert!(r.passed() && close(r.y_halfheight, 2e-6));
    }

    #[test]
    fn samples_after_the_end_of_the_tube_are_ignored() {
        // Ramp to (2, 2): X = Y = 4e-3; beyond t = 2 the reference is held at 2.
        let (t, y) = ([0.0, 1.0, 2.0], [0.0, 1.0, 2.0]);
        let x = compare_signal(&t, &y, &[], &[], &DEFAULT).x_halfwidth;
        let test_t = [2.003, 2.0 + x, 2.0 + 1.01 * x, 1.0];
        let r = compare_signal(&t, &y, &test_t, &[2.0, 100.0, 100.0, 100.0], &DEFAULT);
        // (2.003, 2) is inside [1.995, 2.004]; the sample at t_end + X still counts; the
        // first one later ends the check, so the late (1, 100) is not looked at either.
        assert_eq!(outside_at(&r), [2.0 + x]);
    }

    #[test]
    fn a_missing_signal_fails() {
        let names = |n: &[&str]| n.iter().map(|s| s.to_string()).collect::<Vec<_>>();
        let time = vec![0.0, 1.0];
        let reference = Table::new(
            names(&["time", "a", "b"]),
            vec![time.clone(), vec![0.0, 1.0], vec![5.0, 5.0]],
        )
        .unwrap();
        let result = Table::new(names(&["time", "a"]), vec![time, vec![0.0, 1.0]]).unwrap();
        let rs = compare(&reference, &result, None, &DEFAULT);
        assert_eq!(
            rs.iter().map(|r| r.name.as_str()).collect::<Vec<_>>(),
            ["a", "b"]
        );
        assert!(rs[0].passed());
        assert_eq!(rs[1].missing, Some(Missing::InResult));
        assert!(!rs[1].passed() && close(rs[1].y_halfheight, 2e-3 * 5.0));
        let rs = compare(&reference, &result, Some(&["c", "a"]), &DEFAULT);
        assert_eq!(rs[0].missing, Some(Missing::InReference));
        assert!(!rs[0].passed() && rs[1].passed() && rs.len() == 2);
    }

    #[test]
    fn degenerate_inputs() {
        // A NaN result sample is outside (tube_compare.py would let it pass).
        let r = compare_signal(&[0.0, 1.0], &[0.0, 1.0], &[0.5], &[f64::NAN], &DEFAULT);
        assert!(!r.passed() && r.max_excess == f64::INFINITY);
        // An empty reference admits nothing; an empty result passes.
        let r = compare_signal(&[], &[], &[0.0], &[0.0], &DEFAULT);
        assert!(!r.passed() && r.x_halfwidth.is_nan());
        assert!(compare_signal(&[0.0], &[1.0], &[], &[], &DEFAULT).passed());
        // A single reference sample: baseX = 1e-12, the tube is [y − Y, y + Y] up to X.
        let r = compare_signal(&[0.0], &[1.0], &[0.0, 0.0], &[1.001, 1.003], &DEFAULT);
        assert_eq!(outside_at(&r), [0.0]);
    }

    /// `check_signal` of `tube_compare.py`, line for line (slices scanned, no table).
    fn python_check(tr: &[f64], yr: &[f64], tt: &[f64], yt: &[f64], tol: f64) -> Vec<[f64; 4]> {
        let interp = |t: f64| -> Vec<f64> {
            if t <= tr[0] {
                return vec![yr[0]];
            }
            if t >= tr[tr.len() - 1] {
                return vec![yr[yr.len() - 1]];
            }
            let j = tr.partition_point(|&s| s <= t);
            let (x0, x1, y0, y1) = (tr[j - 1], tr[j], yr[j - 1], yr[j]);
            if x1 > x0 {
                vec![y0 + (y1 - y0) * (t - x0) / (x1 - x0)]
            } else {
                vec![y0, y1]
            }
        };
        let min = |v: &[f64]| v.iter().copied().fold(f64::INFINITY, f64::min);
        let max = |v: &[f64]| v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let base_x = (max(tr) - min(tr)).max(min(tr).abs()).max(1e-12);
        let base_y = (max(yr) - min(yr)).max(min(yr).abs()).max(1e-12);
        let (x, y_half) = (tol * base_x, tol * base_y);
        let mut bad = Vec::new();
        for (&t, &y) in tt.iter().zip(yt) {
            if t > tr[tr.len() - 1] + x {
                break;
            }
            let (t0, t1) = (t - x, t + x);
            let mut vals = interp(t0);
            vals.extend(interp(t1));
            let i0 = tr.partition_point(|&s| s < t0);
            let i1 = tr.partition_point(|&s| s <= t1);
            if i1 > i0 {
                vals.push(min(&yr[i0..i1]));
                vals.push(max(&yr[i0..i1]));
            }
            let (lo, hi) = (min(&vals), max(&vals));
            if y < lo - y_half || y > hi + y_half {
                bad.push([t, y, lo - y_half, hi + y_half]);
            }
        }
        bad
    }

    proptest! {
        /// The sparse-table window search gives the Python scan's verdicts and bounds exactly,
        /// on references with repeated time stamps and unsorted result samples.
        #[test]
        fn window_search_equals_the_python_scan(
            steps in prop::collection::vec((0u8..4, 0.01f64..1.0, -10.0f64..10.0), 1..40),
            samples in prop::collection::vec((-0.1f64..1.1, -1.0f64..1.0), 0..60),
            tol in 1e-3f64..0.2,
        ) {
            let mut tr = Vec::new();
            let mut t = 0.3;
            for &(kind, dt, _) in &steps {
                if kind != 0 || tr.is_empty() {
                    t += dt;
                }
                tr.push(t); // kind 0: a repeated time stamp
            }
            let yr: Vec<f64> = steps.iter().map(|s| s.2).collect();
            let (t_first, span) = (tr[0], tr[tr.len() - 1] - tr[0]);
            let tt: Vec<f64> = samples.iter().map(|s| t_first + s.0 * span).collect();
            // Values near the reference, a few tube heights either way.
            let scale = tol * 20.0;
            let yt: Vec<f64> = samples
                .iter()
                .zip(&tt)
                .map(|(s, &t)| yr[tr.partition_point(|&r| r < t).min(yr.len() - 1)] + s.1 * 3.0 * scale)
                .collect();
            let options = TubeOptions { tol, nominal: 1e-12 };
            let r = compare_signal(&tr, &yr, &tt, &yt, &options);
            let ours: Vec<[f64; 4]> = r.outside.iter().map(|o| [o.0, o.1, o.2, o.3]).collect();
            prop_assert_eq!(ours, python_check(&tr, &yr, &tt, &yt, tol));
        }
    }
}
