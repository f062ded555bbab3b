//! The three kinds of step metrics on hand-made sequences and analytic responses.

use core::f64::consts::PI;

use super::*;
use crate::error::AnalysisError;

/// Reproducible uniform draws in [0, 1), from the project's own sample generator.
fn uniform(seed: u64) -> impl FnMut() -> f64 {
    let mut rng = crate::montecarlo::SampleRng::for_sample(seed, 0);
    move || rng.unit()
}

fn ts(n: usize, dt: f64) -> Vec<f64> {
    (0..n).map(|k| k as f64 * dt).collect()
}

#[test]
fn report_metrics_on_hand_made_sequences() {
    // 12 samples, dt = 0.5; peaks at indices 2 (flat, first of 2..=3) and 7.
    let y = [0.0, 1.0, 3.0, 3.0, 1.0, 0.0, 2.0, 4.0, 2.0, 1.0, 1.0, 1.0];
    let t = ts(12, 0.5);
    let m = report(&t, &y).unwrap();
    assert_eq!(m.peak_times, vec![1.0, 3.5]);
    assert_eq!(m.peak_values, vec![3.0, 4.0]);
    assert_eq!(m.period, 2.5);
    // Steady = mean of the last 11 = (sum − y[0]) / 11.
    let steady = y[1..].iter().sum::<f64>() / 11.0;
    assert_eq!(m.steady_state, steady);
    assert_eq!(m.overshoot, 4.0 - steady);
    // One interior peak → NaN period; the maximum at an endpoint still sets overshoot.
    let y = [0.0, 2.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 5.0];
    let m = report(&t, &y).unwrap();
    assert_eq!(m.peak_times, vec![0.5]);
    assert!(m.period.is_nan());
    assert_eq!(m.overshoot, 5.0 - (2.0 + 9.0 + 5.0) / 11.0);
    // Period is mean(diff(location)) over three peaks with unequal spacing.
    let y = [0.0, 1.0, 0.0, 1.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0];
    assert_eq!(report(&t, &y).unwrap().period, (1.0 + 1.5) / 2.0);
}

#[test]
fn report_metrics_errors() {
    let t = ts(10, 1.0);
    let e = report(&t, &[0.0; 10]).unwrap_err();
    assert!(e.to_string().contains("at least 11"), "{e}");
    let t = ts(12, 1.0);
    let mut y = [0.0; 12];
    y[4] = f64::NAN;
    assert!(matches!(
        report(&t, &y),
        Err(AnalysisError::NonFinite {
            what: "y",
            index: 4,
            ..
        })
    ));
    let mut t2 = t.clone();
    t2[3] = t2[2];
    assert!(matches!(
        report(&t2, &[0.0; 12]),
        Err(AnalysisError::InvalidArgument { .. })
    ));
    assert!(matches!(
        report(&t, &[0.0; 11]),
        Err(AnalysisError::Dimension { .. })
    ));
}

/// Unit-step response of ωn²/(s² + 2ζωn s + ωn²), 0 < ζ < 1.
fn second_order(zeta: f64, wn: f64) -> impl Fn(f64) -> f64 {
    let s = zeta * wn;
    let wd = wn * (1.0 - zeta * zeta).sqrt();
    move |t: f64| 1.0 - (-s * t).exp() * ((wd * t).cos() + s / wd * (wd * t).sin())
}

fn bisect<F: Fn(f64) -> f64>(f: F, mut a: f64, mut b: f64) -> f64 {
    let fa = f(a);
    for _ in 0..200 {
        let m = 0.5 * (a + b);
        if (f(m) > 0.0) == (fa > 0.0) {
            a = m;
        } else {
            b = m;
        }
    }
    0.5 * (a + b)
}

#[test]
fn stepinfo_on_an_analytic_second_order_response() {
    let (zeta, wn) = (0.3_f64, 2.0_f64);
    let y = second_order(zeta, wn);
    let wd = wn * (1.0 - zeta * zeta).sqrt();
    let dt = 1e-4;
    let t = ts(200_001, dt); // 0..20 s
    let ys: Vec<f64> = t.iter().map(|&x| y(x)).collect();
    let info = stepinfo(&t, &ys, 1.0, &StepInfoOptions::default()).unwrap();
    // Closed forms: overshoot exp(−ζπ/√(1−ζ²)), peak time π/ωd.
    let os = 100.0 * (-zeta * PI / (1.0 - zeta * zeta).sqrt()).exp();
    assert!(
        (info.overshoot - os).abs() < 1e-6,
        "{} vs {os}",
        info.overshoot
    );
    assert!((info.peak_time - PI / wd).abs() <= dt);
    assert!((info.peak - (1.0 + os / 100.0)).abs() < 1e-7);
    assert_eq!(info.undershoot.to_bits(), 0.0_f64.to_bits()); // +0, not −0
    // Rise: first crossings of 0.1 and 0.9 (monotone before the first peak), by bisection.
    let t10 = bisect(|x| y(x) - 0.1, 0.0, PI / wd);
    let t90 = bisect(|x| y(x) - 0.9, 0.0, PI / wd);
    assert!(
        (info.rise_time - (t90 - t10)).abs() < 1e-8,
        "{} vs {}",
        info.rise_time,
        t90 - t10
    );
    // Settling: the last time |y − 1| = 0.02. |y − 1| = e^{−σt}|cos(ωd t − φ)|/√(1−ζ²),
    // so the last exit is on the envelope's last touching lobe: search each half period
    // backwards from where the envelope is below the band.
    let env = |x: f64| (-zeta * wn * x).exp() / (1.0 - zeta * zeta).sqrt();
    let t_env = (0.02 * (1.0 - zeta * zeta).sqrt()).ln() / (-zeta * wn);
    // Extrema of y − 1 are at kπ/ωd; the last one with |y − 1| > 0.02 precedes the exit.
    let k_last = (1..200)
        .filter(|&k| (y(k as f64 * PI / wd) - 1.0).abs() > 0.02)
        .max()
        .unwrap();
    let a = k_last as f64 * PI / wd;
    let ts_exact = bisect(|x| (y(x) - 1.0).abs() - 0.02, a, a + PI / wd);
    assert!(ts_exact <= t_env && env(ts_exact) >= 0.02);
    assert!(
        (info.settling_time - ts_exact).abs() < 1e-8,
        "{} vs {ts_exact}",
        info.settling_time
    );
    // Settling min/max after the rise: the first undershoot and the first peak.
    assert!((info.settling_max - info.peak).abs() < 1e-15);
    let first_min = y(2.0 * PI / wd);
    assert!((info.settling_min - first_min).abs() < 1e-7);
    // Transient time: band 2 % of the peak error max|y − yfinal|, which is 1 (at t = 0,
    // larger than the overshoot), so here it equals the settling time.
    let emax = 1.0_f64.max(os / 100.0);
    let k_last = (1..200)
        .filter(|&k| (y(k as f64 * PI / wd) - 1.0).abs() > 0.02 * emax)
        .max()
        .unwrap();
    let a = k_last as f64 * PI / wd;
    let tt = bisect(|x| (y(x) - 1.0).abs() - 0.02 * emax, a, a + PI / wd);
    assert!((info.transient_time - tt).abs() < 1e-8);
}

#[test]
fn stepinfo_errors_and_unsettled() {
    let t = ts(5, 1.0);
    let y = [0.0, 0.5, 0.8, 0.9, 0.95];
    let info = stepinfo(&t, &y, 1.0, &StepInfoOptions::default()).unwrap();
    assert!(info.settling_time.is_nan());
    // 10 % crossed at 0.2 (between 0 and 0.5), 90 % reached exactly at t = 3.
    assert!((info.rise_time - 2.8).abs() < 1e-15, "{}", info.rise_time);
    let e = stepinfo(&t, &y, 0.0, &StepInfoOptions::default()).unwrap_err();
    assert!(e.to_string().contains("no size"), "{e}");
    let o = StepInfoOptions {
        settling_threshold: 1.5,
        ..Default::default()
    };
    assert!(stepinfo(&t, &y, 1.0, &o).is_err());
}

#[test]
fn accurate_metrics_on_a_damped_sinusoid() {
    // Step response of a second-order system: maxima exactly at t = (2m+1)π/ωd, where
    // y = 1 + e^{−σt}; minima at 2mπ/ωd, y = 1 − e^{−σt}. Prominence of the maximum at
    // t_k = kπ/ωd is e^{−σ t_k} + e^{−σ t_{k+1}}.
    let (zeta, wn) = (0.1_f64, 10.0_f64);
    let (sigma, wd) = (zeta * wn, wn * (1.0 - zeta * zeta).sqrt());
    let y = second_order(zeta, wn);
    let grid: Vec<f64> = (0..=1000).map(|k| k as f64 * 0.01).collect(); // 0..10 s
    let tol = 1e-3;
    let opts = AccurateOptions {
        min_prominence: tol,
        ..Default::default()
    };
    let m = accurate(&y, &grid, 1.0, &opts).unwrap();
    let prom = |k: f64| (-sigma * k * PI / wd).exp() + (-sigma * (k + 1.0) * PI / wd).exp();
    let kept = (0..100)
        .map(|m| 2 * m + 1)
        .filter(|&k| (k as f64) * PI / wd < 10.0);
    let n_kept = kept.clone().filter(|&k| prom(k as f64) >= tol).count();
    assert_eq!(m.maxima.len(), n_kept);
    assert_eq!(m.maxima.len() + m.ignored.len(), kept.count());
    for (j, e) in m.maxima.iter().enumerate() {
        let k = (2 * j + 1) as f64;
        assert!(
            (e.t - k * PI / wd).abs() < 1e-9,
            "maximum {j} at {} vs {}",
            e.t,
            k * PI / wd
        );
        assert!(
            (e.y - (1.0 + (-sigma * k * PI / wd).exp())).abs() < 1e-14,
            "{j}: {e:?}"
        );
        assert!((e.prominence - prom(k)).abs() < 1e-12);
    }
    assert!(
        (m.period - 2.0 * PI / wd).abs() < 1e-10,
        "{} vs {}",
        m.period,
        2.0 * PI / wd
    );
    assert!((m.max - (1.0 + (-sigma * PI / wd).exp())).abs() < 1e-14);
    assert!((m.overshoot - (-sigma * PI / wd).exp()).abs() < 1e-14);
    // With the exact slope (∝ e^{−σt} sin ωd t), the same maxima.
    let dy = |t: f64| wn * wn / wd * (-sigma * t).exp() * (wd * t).sin();
    let m2 = accurate_with_slope(&y, dy, &grid, 1.0, &opts).unwrap();
    assert_eq!(m2.maxima.len(), m.maxima.len());
    assert!((m2.period - 2.0 * PI / wd).abs() < 1e-12);
}

#[test]
fn accurate_metrics_monotone_and_errors() {
    // A monotone rise: no interior maximum, the maximum is the end point.
    let y = |t: f64| 1.0 - (-t).exp();
    let grid = refine_grid(&[0.0, 1.0, 2.5, 5.0], 10);
    assert_eq!(grid.len(), 31);
    assert_eq!(grid[10], 1.0);
    let m = accurate(y, &grid, 1.0, &AccurateOptions::default()).unwrap();
    assert!(m.maxima.is_empty() && m.period.is_nan());
    assert_eq!((m.t_max, m.max), (5.0, y(5.0)));
    assert!(accurate(y, &[0.0, 1.0], 1.0, &AccurateOptions::default()).is_err());
    assert!(matches!(
        accurate(y, &grid, f64::NAN, &AccurateOptions::default()),
        Err(AnalysisError::NonFinite { .. })
    ));
}

/// The Monte Carlo sample's allocation-free routes give `report`'s period and `stepinfo`'s
/// metrics bit for bit, on sequences with flat runs, plateaus and endpoint maxima.
#[test]
fn peak_period_and_checked_stepinfo_equal_the_public_routes() {
    let mut next = uniform(0x9E37_79B9_7F4A_7C15);
    for case in 0..300 {
        let n = 11 + case % 40;
        let t: Vec<f64> = (0..n)
            .map(|k| k as f64 * 0.1 + 0.003 * (k * k) as f64)
            .collect();
        let y: Vec<f64> = (0..n)
            .map(|k| {
                let v = (next() * 8.0).floor() / 4.0; // few levels: flat runs are common
                if case % 3 == 0 {
                    v + (k as f64 * 0.7).sin()
                } else {
                    v
                }
            })
            .collect();
        let period = report(&t, &y).unwrap().period;
        let fast = report::peak_period(&t, &y);
        assert!(
            period.to_bits() == fast.to_bits(),
            "case {case}: {period} vs {fast} on {y:?}"
        );
        let y_final = 0.5 + next();
        let o = StepInfoOptions::default();
        let a = stepinfo(&t, &y, y_final, &o).unwrap();
        let b = stepinfo::stepinfo_checked(&t, &y, y_final, &o).unwrap();
        assert_eq!(format!("{a:?}"), format!("{b:?}"), "case {case}");
    }
}

#[test]
fn overshoot_and_undershoot_are_the_extremes_of_the_normalised_output() {
    // By definition, sample by sample: max and min over k of (y_k − y_init)/(y_final −
    // y_init), for upward and downward steps and a nonzero y_init, on irregular sequences.
    let mut next = uniform(0x2545_F491_4F6C_DD1D);
    for case in 0..400 {
        let n = 2 + case % 50;
        let t = ts(n, 0.05);
        let (y_init, y_final) = match case % 4 {
            0 => (0.0, 1.0),
            1 => (0.0, -2.5),
            2 => (0.3, 0.3 + 1e-3),
            _ => (-1.7, -4.1),
        };
        let span = y_final - y_init;
        let y: Vec<f64> = (0..n)
            .map(|_| y_init + span * (1.6 * next() - 0.3))
            .collect();
        let o = StepInfoOptions {
            y_init,
            ..Default::default()
        };
        let info = stepinfo(&t, &y, y_final, &o).unwrap();
        let norm: Vec<f64> = y.iter().map(|v| (v - y_init) / span).collect();
        let max = norm.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let min = norm.iter().copied().fold(f64::INFINITY, f64::min);
        assert_eq!(
            info.overshoot,
            100.0 * (max - 1.0).max(0.0) + 0.0,
            "case {case}"
        );
        assert_eq!(
            info.undershoot,
            100.0 * (-min).max(0.0) + 0.0,
            "case {case}"
        );
    }
}
