//! The fit against independent routes: closed-form linear least squares, a known minimum,
//! the coverage of its intervals over many noisy data sets, and problems built to be
//! unidentifiable.

use nalgebra::{DMatrix, DVector};

use super::*;

/// SplitMix64 (Steele, Lea & Flood, OOPSLA 2014) with Box–Muller normals: a deterministic
/// noise source without a dependency.
struct Rng(u64);

impl Rng {
    fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in (0, 1].
    fn uniform(&mut self) -> f64 {
        ((self.next_u64() >> 11) + 1) as f64 / (1u64 << 53) as f64
    }
    fn normal(&mut self) -> f64 {
        let (u1, u2) = (self.uniform(), self.uniform());
        (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
    }
}

/// `r = X p − y`, `J = X`: linear least squares.
fn linear(x: DMatrix<f64>, y: DVector<f64>) -> impl Residuals {
    FnResiduals::new(y.len(), move |p: &[f64]| {
        Ok((&x * DVector::from_column_slice(p) - &y, x.clone()))
    })
}

/// `r_i = a e^{−b t_i} − y_i`; `∂r/∂a = e^{−bt}`, `∂r/∂b = −a t e^{−bt}`.
fn decay<'a>(t: &'a [f64], y: &'a [f64]) -> impl Residuals + 'a {
    FnResiduals::new(t.len(), move |p: &[f64]| {
        let (a, b) = (p[0], p[1]);
        let r = DVector::from_fn(t.len(), |i, _| a * (-b * t[i]).exp() - y[i]);
        let j = DMatrix::from_fn(t.len(), 2, |i, k| {
            let e = (-b * t[i]).exp();
            if k == 0 { e } else { -a * t[i] * e }
        });
        Ok((r, j))
    })
}

/// Noisy samples of `2 e^{−0.7 t}` at `t = 0, 0.2, …, 5.8`, noise σ = 0.05.
fn decay_data(seed: u64) -> (Vec<f64>, Vec<f64>) {
    let mut rng = Rng(seed);
    let t: Vec<f64> = (0..30).map(|i| 0.2 * i as f64).collect();
    let y = t
        .iter()
        .map(|&t| 2.0 * (-0.7 * t).exp() + 0.05 * rng.normal())
        .collect();
    (t, y)
}

fn close(a: f64, b: f64, rel: f64) -> bool {
    (a - b).abs() <= rel * b.abs().max(1e-300)
}

const NONE2: [Transform; 2] = [Transform::None; 2];

/// A straight line against the textbook formulas: slope `Sxy/Sxx`, intercept `ȳ − b x̄`,
/// `se(b) = s/√Sxx`, `se(a) = s √(1/n + x̄²/Sxx)`, `s² = SSR/(n − 2)`.
#[test]
fn straight_line_matches_the_textbook_formulas() {
    let mut rng = Rng(7);
    let n = 25;
    let x: Vec<f64> = (0..n).map(|i| i as f64 * 0.4 - 3.0).collect();
    let y: Vec<f64> = x
        .iter()
        .map(|&x| 1.5 - 0.8 * x + 0.3 * rng.normal())
        .collect();
    let nf = n as f64;
    let (xm, ym) = (x.iter().sum::<f64>() / nf, y.iter().sum::<f64>() / nf);
    let sxx: f64 = x.iter().map(|v| (v - xm).powi(2)).sum();
    let sxy: f64 = x.iter().zip(&y).map(|(a, b)| (a - xm) * (b - ym)).sum();
    let slope = sxy / sxx;
    let intercept = ym - slope * xm;
    let ssr: f64 = x
        .iter()
        .zip(&y)
        .map(|(a, b)| (b - intercept - slope * a).powi(2))
        .sum();
    let s = (ssr / (nf - 2.0)).sqrt();

    let design = DMatrix::from_fn(n, 2, |i, k| if k == 0 { 1.0 } else { x[i] });
    let mut problem = linear(design, DVector::from_vec(y));
    let fit =
        levenberg_marquardt(&mut problem, &[0.0, 0.0], &NONE2, &LmOptions::default()).unwrap();
    assert!(fit.success(), "{:?} {:?}", fit.converged, fit.warnings);
    assert!(
        close(fit.p[0], intercept, 1e-8) && close(fit.p[1], slope, 1e-8),
        "{:?} vs {intercept}, {slope}: {fit:?}",
        fit.p
    );
    assert!(close(fit.cost, 0.5 * ssr, 1e-12));
    assert!(close(fit.std_errors[1], s / sxx.sqrt(), 1e-8));
    assert!(close(
        fit.std_errors[0],
        s * (1.0 / nf + xm * xm / sxx).sqrt(),
        1e-8
    ));
    // The interval uses t₀.₉₇₅,₂₃ = 2.068658 (table value).
    let half = fit.ci95[1].1 - fit.p[1];
    assert!(close(half, 2.068_658 * fit.std_errors[1], 1e-6));
    // cov(a, b) = −x̄ s²/Sxx.
    assert!(close(fit.covariance[(0, 1)], -xm * s * s / sxx, 1e-8));
}

/// A cubic against the normal equations solved by Cholesky, with the covariance
/// `s² (XᵀX)⁻¹`: a different factorisation from the fit's QR and SVD.
#[test]
fn polynomial_matches_the_normal_equations() {
    let mut rng = Rng(11);
    let m = 14; // ν = 10
    let x: Vec<f64> = (0..m)
        .map(|i| -1.0 + 2.0 * i as f64 / (m - 1) as f64)
        .collect();
    let y = DVector::from_fn(m, |i, _| {
        let t = x[i];
        0.5 + t - 2.0 * t * t + 0.7 * t * t * t + 0.1 * rng.normal()
    });
    let design = DMatrix::from_fn(m, 4, |i, k| x[i].powi(k as i32));
    let xtx = design.transpose() * &design;
    let chol = xtx.clone().cholesky().unwrap();
    let beta = chol.solve(&(design.transpose() * &y));
    let resid = &design * &beta - &y;
    let s2 = resid.norm_squared() / (m - 4) as f64;
    let cov = chol.inverse() * s2;

    let mut problem = linear(design, y);
    let fit = levenberg_marquardt(
        &mut problem,
        &[0.0; 4],
        &[Transform::None; 4],
        &LmOptions::default(),
    )
    .unwrap();
    assert!(fit.success(), "{:?} {:?}", fit.converged, fit.warnings);
    for j in 0..4 {
        assert!(close(fit.p[j], beta[j], 1e-8), "p[{j}]");
        assert!(
            close(fit.std_errors[j], cov[(j, j)].sqrt(), 1e-8),
            "se[{j}]"
        );
        // t₀.₉₇₅,₁₀ = 2.2281 (table value).
        let half = 0.5 * (fit.ci95[j].1 - fit.ci95[j].0);
        assert!((half / fit.std_errors[j] - 2.2281).abs() < 1e-4);
        for k in 0..4 {
            assert!((fit.covariance[(j, k)] - cov[(j, k)]).abs() < 1e-8 * cov[(j, j)]);
        }
    }
    assert_eq!(fit.dof, 10);
    assert!(close(fit.sigma2, s2, 1e-9));
}

/// Rosenbrock's function as residuals `[10(y − x²), 1 − x]` from the classic start
/// (−1.2, 1): the minimum is (1, 1) with zero residual.
#[test]
fn rosenbrock_converges_to_its_minimum() {
    let mut problem = FnResiduals::new(2, |p: &[f64]| {
        let (x, y) = (p[0], p[1]);
        let r = DVector::from_vec(vec![10.0 * (y - x * x), 1.0 - x]);
        let j = DMatrix::from_row_slice(2, 2, &[-20.0 * x, 10.0, -1.0, 0.0]);
        Ok((r, j))
    });
    let fit =
        levenberg_marquardt(&mut problem, &[-1.2, 1.0], &NONE2, &LmOptions::default()).unwrap();
    assert!(fit.converged.is_converged(), "{}", fit.converged);
    assert!(
        (fit.p[0] - 1.0).abs() < 1e-8 && (fit.p[1] - 1.0).abs() < 1e-8,
        "{:?}",
        fit.p
    );
    assert!(fit.cost < 1e-20);
    assert!(fit.iterations < 50, "{} iterations", fit.iterations);
    // m = n: no degrees of freedom, so no standard errors.
    assert_eq!(fit.warnings, vec![Warning::NoDegreesOfFreedom]);
    assert!(fit.std_errors.iter().all(|s| s.is_nan()));
}

#[test]
fn exponential_decay_interval_covers_the_truth() {
    let (t, y) = decay_data(1);
    let mut problem = decay(&t, &y);
    let fit =
        levenberg_marquardt(&mut problem, &[1.0, 1.0], &NONE2, &LmOptions::default()).unwrap();
    assert!(fit.success(), "{:?} {:?}", fit.converged, fit.warnings);
    for (j, truth) in [2.0, 0.7].into_iter().enumerate() {
        let (lo, hi) = fit.ci95[j];
        assert!(
            lo < truth && truth < hi,
            "p[{j}] = {truth} outside ({lo}, {hi})"
        );
    }
    // σ̂ estimates the noise level 0.05.
    assert!(
        (fit.sigma2.sqrt() - 0.05).abs() < 0.015,
        "σ̂ = {}",
        fit.sigma2.sqrt()
    );
}

/// Over 200 noise seeds the 95 % intervals cover the truth in about 95 % of the fits (the
/// binomial standard deviation is 1.5 %).
#[test]
fn exponential_decay_intervals_have_their_coverage() {
    let mut covered = [0usize; 2];
    let runs = 200;
    for seed in 0..runs {
        let (t, y) = decay_data(1000 + seed);
        let mut problem = decay(&t, &y);
        let fit =
            levenberg_marquardt(&mut problem, &[1.0, 1.0], &NONE2, &LmOptions::default()).unwrap();
        assert!(fit.success(), "seed {seed}: {:?}", fit.converged);
        for (j, truth) in [2.0, 0.7].into_iter().enumerate() {
            let (lo, hi) = fit.ci95[j];
            covered[j] += usize::from(lo < truth && truth < hi);
        }
    }
    for (j, c) in covered.iter().enumerate() {
        let rate = *c as f64 / runs as f64;
        assert!((0.88..=0.99).contains(&rate), "p[{j}] coverage {rate}");
    }
}

/// `r = a e^{−bt} + 0·c − y`: `c` is invisible to the data.
#[test]
fn parameter_without_influence_is_unidentifiable() {
    let (t, y) = decay_data(3);
    let mut inner = decay(&t, &y);
    let mut problem = FnResiduals::new(t.len(), |p: &[f64]| {
        let (r, j2) = inner.eval(&p[..2])?;
        let mut j = DMatrix::zeros(t.len(), 3);
        j.columns_mut(0, 2).copy_from(&j2);
        Ok((r, j))
    });
    let fit = levenberg_marquardt(
        &mut problem,
        &[1.0, 1.0, 5.0],
        &[Transform::None; 3],
        &LmOptions::default(),
    )
    .unwrap();
    assert!(fit.converged.is_converged());
    assert!(!fit.identifiable() && !fit.success());
    assert_eq!(fit.unidentifiable(), vec![2]);
    assert!(
        fit.warnings
            .contains(&Warning::ZeroSensitivity { index: 2 })
    );
    assert_eq!(fit.std_errors[2], f64::INFINITY);
    assert_eq!(fit.ci95[2], (f64::NEG_INFINITY, f64::INFINITY));
    assert_eq!(fit.condition, f64::INFINITY);
    assert!(
        (fit.p[2] - 5.0).abs() < 1e-12,
        "the search must not move it"
    );
    // a and b keep their finite errors.
    assert!(
        fit.std_errors[..2]
            .iter()
            .all(|s| s.is_finite() && *s > 0.0)
    );
    let msg = fit.warnings[0].describe(&["a", "b", "c"]);
    assert!(msg.contains("c is not identifiable"), "{msg}");
}

/// `y = a·b·t + c`: only the product `ab` is determined.
#[test]
fn parameters_entering_as_a_product_are_not_separable() {
    let mut rng = Rng(5);
    let t: Vec<f64> = (0..20).map(|i| i as f64 * 0.5).collect();
    let y: Vec<f64> = t
        .iter()
        .map(|&t| 6.0 * t + 1.0 + 0.1 * rng.normal())
        .collect();
    let mut problem = FnResiduals::new(t.len(), |p: &[f64]| {
        let (a, b, c) = (p[0], p[1], p[2]);
        let r = DVector::from_fn(t.len(), |i, _| a * b * t[i] + c - y[i]);
        let j = DMatrix::from_fn(t.len(), 3, |i, k| [b * t[i], a * t[i], 1.0][k]);
        Ok((r, j))
    });
    let fit = levenberg_marquardt(
        &mut problem,
        &[1.0, 2.0, 0.0],
        &[Transform::None; 3],
        &LmOptions::default(),
    )
    .unwrap();
    assert!(fit.converged.is_converged());
    assert!((fit.p[0] * fit.p[1] - 6.0).abs() < 0.1);
    assert!(!fit.identifiable());
    assert_eq!(fit.unidentifiable(), vec![0, 1]);
    assert!(fit.std_errors[0].is_infinite() && fit.std_errors[1].is_infinite());
    assert!(fit.std_errors[2].is_finite());
    let w = fit
        .warnings
        .iter()
        .find(|w| matches!(w, Warning::NearSingular { .. }))
        .unwrap();
    assert!(
        w.describe(&["a", "b", "c"])
            .contains("cannot separate a and b"),
        "{w}"
    );
    assert!(fit.condition > 1e16);
}

/// A line on `x ∈ [100, 101]`: intercept and slope are identifiable but almost perfectly
/// (anti-)correlated, `corr = −x̄/√(x̄² + Sxx/n)`.
#[test]
fn correlated_pair_is_a_warning_not_unidentifiability() {
    let n = 11;
    let x: Vec<f64> = (0..n).map(|i| 100.0 + 0.1 * i as f64).collect();
    let mut rng = Rng(9);
    let y = DVector::from_fn(n, |i, _| 3.0 + 0.5 * x[i] + 0.01 * rng.normal());
    let design = DMatrix::from_fn(n, 2, |i, k| if k == 0 { 1.0 } else { x[i] });
    let mut problem = linear(design, y);
    let fit =
        levenberg_marquardt(&mut problem, &[0.0, 0.0], &NONE2, &LmOptions::default()).unwrap();
    assert!(fit.success(), "{:?}", fit.warnings);
    let xm = x.iter().sum::<f64>() / n as f64;
    let sxx: f64 = x.iter().map(|v| (v - xm).powi(2)).sum();
    let corr = -xm / (xm * xm + sxx / n as f64).sqrt();
    assert!((fit.correlation[(0, 1)] - corr).abs() < 1e-8);
    assert!(matches!(
        fit.warnings.as_slice(),
        [Warning::Correlated { a: 0, b: 1, .. }]
    ));
}

/// `b` searched by its logarithm from 100× too small and 100× too large: every trial point
/// has `b > 0`, and the fit lands where the untransformed one does.
#[test]
fn log_transform_keeps_a_parameter_positive() {
    let (t, y) = decay_data(2);
    let reference = levenberg_marquardt(
        &mut decay(&t, &y),
        &[1.0, 1.0],
        &NONE2,
        &LmOptions::default(),
    )
    .unwrap();
    for b0 in [0.007, 70.0] {
        let mut seen = Vec::new();
        let mut inner = decay(&t, &y);
        let mut problem = FnResiduals::new(t.len(), |p: &[f64]| {
            seen.push(p[1]);
            inner.eval(p)
        });
        let fit = levenberg_marquardt(
            &mut problem,
            &[1.0, b0],
            &[Transform::None, Transform::Log],
            &LmOptions::default(),
        )
        .unwrap();
        assert!(fit.success(), "b0 = {b0}: {fit:?}");
        assert!(seen.iter().all(|&b| b > 0.0), "b0 = {b0}: {seen:?}");
        assert_eq!(seen.len(), fit.evaluations);
        for j in 0..2 {
            assert!(close(fit.p[j], reference.p[j], 1e-7), "b0 = {b0}");
            assert!(close(fit.std_errors[j], reference.std_errors[j], 1e-5));
        }
        // The mapped interval of the log parameter is p·e^{±h/p}.
        let h = fit.ci95[1].1 - fit.p[1];
        let (lo, hi) = fit.ci95_mapped[1];
        assert!(close(lo, fit.p[1] * (-h / fit.p[1]).exp(), 1e-12));
        assert!(close(hi, fit.p[1] * (h / fit.p[1]).exp(), 1e-12));
    }
}

/// Bounds are respected at every trial point: with the slope confined to [0, 1] and the
/// data's slope 2, the fit ends on the upper bound (and says so); with wide bounds it lands
/// on the unconstrained fit.
#[test]
fn bounds_are_respected() {
    let n = 15;
    let x: Vec<f64> = (0..n).map(|i| i as f64).collect();
    let y: Vec<f64> = x.iter().map(|&x| 1.0 + 2.0 * x).collect();
    let design = DMatrix::from_fn(n, 2, |i, k| if k == 0 { 1.0 } else { x[i] });
    let mut seen = Vec::new();
    let mut inner = linear(design.clone(), DVector::from_vec(y.clone()));
    let mut problem = FnResiduals::new(n, |p: &[f64]| {
        seen.push(p[1]);
        inner.eval(p)
    });
    let bounded = [Transform::None, Transform::Bounded { lo: 0.0, hi: 1.0 }];
    let fit =
        levenberg_marquardt(&mut problem, &[0.0, 0.5], &bounded, &LmOptions::default()).unwrap();
    assert!(seen.iter().all(|b| (0.0..=1.0).contains(b)), "{seen:?}");
    assert!((fit.p[1] - 1.0).abs() < 1e-6, "{:?}", fit.p);
    // With the slope at 1 the best intercept is ȳ − x̄ = 1 + (2 − 1)·7 = 8.
    assert!((fit.p[0] - 8.0).abs() < 1e-5, "{:?}", fit.p);
    assert!(fit.warnings.contains(&Warning::AtBound {
        index: 1,
        bound: 1.0
    }));
    assert_eq!(fit.ci95_mapped[1].1, 1.0);

    let wide = [
        Transform::None,
        Transform::Bounded {
            lo: -10.0,
            hi: 10.0,
        },
    ];
    let mut problem = linear(design, DVector::from_vec(y));
    let fit = levenberg_marquardt(&mut problem, &[0.0, 0.5], &wide, &LmOptions::default()).unwrap();
    assert!(fit.converged.is_converged());
    assert!(
        (fit.p[0] - 1.0).abs() < 1e-8 && (fit.p[1] - 2.0).abs() < 1e-8,
        "{:?}",
        fit.p
    );
}

/// Trial points that fail (an error, then a NaN) are rejected steps: the fit recovers and
/// lands where an undisturbed one does.
#[test]
fn failed_trial_evaluations_are_recovered_from() {
    let (t, y) = decay_data(4);
    let reference = levenberg_marquardt(
        &mut decay(&t, &y),
        &[1.0, 1.0],
        &NONE2,
        &LmOptions::default(),
    )
    .unwrap();
    let mut calls = 0;
    let mut inner = decay(&t, &y);
    let mut problem = FnResiduals::new(t.len(), |p: &[f64]| {
        calls += 1;
        match calls {
            2 => Err("the solver failed (simulated)".into()),
            3 => {
                let (mut r, j) = inner.eval(p)?;
                r[4] = f64::NAN;
                Ok((r, j))
            }
            _ => inner.eval(p),
        }
    });
    let fit =
        levenberg_marquardt(&mut problem, &[1.0, 1.0], &NONE2, &LmOptions::default()).unwrap();
    assert!(fit.success(), "{:?}", fit.converged);
    assert_eq!(fit.failed_evaluations, 2);
    assert!(fit.rejected >= 2);
    for j in 0..2 {
        assert!(close(fit.p[j], reference.p[j], 1e-7));
    }

    // A region where the model fails (b > 1), which the first steps from (0.5, 0.5) enter.
    let mut inner = decay(&t, &y);
    let mut problem = FnResiduals::new(t.len(), |p: &[f64]| {
        if p[1] > 1.0 {
            return Err(format!("no solution for b = {}", p[1]).into());
        }
        inner.eval(p)
    });
    let fit =
        levenberg_marquardt(&mut problem, &[0.5, 0.5], &NONE2, &LmOptions::default()).unwrap();
    assert!(fit.success(), "{:?}", fit.converged);
    assert!(fit.failed_evaluations > 0);
    assert!(close(fit.p[1], reference.p[1], 1e-7));
}

/// Absolute standard deviations through `Weighted` with `ErrorScale::Known`: the
/// covariance is `(XᵀWX)⁻¹`, `W = diag(1/σ²)`, with normal-quantile intervals.
#[test]
fn weighted_fit_with_known_sigma() {
    let n = 12;
    let x: Vec<f64> = (0..n).map(|i| i as f64).collect();
    let sigma: Vec<f64> = (0..n).map(|i| 0.1 + 0.05 * i as f64).collect();
    let mut rng = Rng(21);
    let y = DVector::from_fn(n, |i, _| 2.0 - 0.3 * x[i] + sigma[i] * rng.normal());
    let design = DMatrix::from_fn(n, 2, |i, k| if k == 0 { 1.0 } else { x[i] });
    let w = DMatrix::from_diagonal(&DVector::from_fn(n, |i, _| sigma[i].powi(-2)));
    let info = design.transpose() * &w * &design;
    let cov = info.clone().try_inverse().unwrap();
    let beta = &cov * (design.transpose() * &w * &y);

    let mut problem = Weighted::new(linear(design, y), &sigma).unwrap();
    let opts = LmOptions {
        error_scale: ErrorScale::Known,
        ..LmOptions::default()
    };
    let fit = levenberg_marquardt(&mut problem, &[0.0, 0.0], &NONE2, &opts).unwrap();
    assert!(fit.success());
    for j in 0..2 {
        assert!(close(fit.p[j], beta[j], 1e-8));
        assert!(close(fit.std_errors[j], cov[(j, j)].sqrt(), 1e-8));
        let half = fit.ci95[j].1 - fit.p[j];
        assert!(close(half, 1.959_964 * fit.std_errors[j], 1e-6));
    }
    assert_eq!(fit.sigma2, 1.0);

    let e = Weighted::new(linear(DMatrix::zeros(2, 1), DVector::zeros(2)), &[1.0, 0.0]);
    assert!(matches!(e, Err(FitError::InvalidSigma { index: 1, .. })));
    let e = Weighted::new(linear(DMatrix::zeros(2, 1), DVector::zeros(2)), &[1.0]);
    assert!(matches!(
        e,
        Err(FitError::LengthMismatch { what: "sigma", .. })
    ));
}

/// Each bad input is refused with an error naming what and where.
#[test]
fn bad_inputs_are_refused_with_what_and_where() {
    let (t, y) = decay_data(1);
    let o = LmOptions::default();
    let fit = |p0: &[f64], tr: &[Transform], o: &LmOptions| {
        levenberg_marquardt(&mut decay(&t, &y), p0, tr, o)
            .map(|_| ())
            .unwrap_err()
    };
    assert!(matches!(fit(&[], &[], &o), FitError::NoParameters));
    let e = fit(&[1.0, 1.0], &[Transform::None], &o);
    assert!(
        e.to_string()
            .contains("transforms has 1 entries, expected 2"),
        "{e}"
    );
    let e = fit(&[1.0, f64::NAN], &NONE2, &o);
    assert!(
        matches!(e, FitError::NonFiniteStart { index: 1, .. }),
        "{e}"
    );
    let e = fit(&[1.0, -1.0], &[Transform::None, Transform::Log], &o);
    assert!(e.to_string().contains("p0[1] = -1"), "{e}");
    let e = fit(
        &[1.0, 2.0],
        &[Transform::None, Transform::Bounded { lo: 0.0, hi: 1.0 }],
        &o,
    );
    assert!(
        matches!(e, FitError::StartOutsideBounds { index: 1, .. }),
        "{e}"
    );
    let e = fit(
        &[1.0, 1.0],
        &NONE2,
        &LmOptions {
            ftol: -1.0,
            ..o.clone()
        },
    );
    assert!(e.to_string().contains("ftol = -1"), "{e}");

    let mut few = linear(DMatrix::zeros(1, 2), DVector::zeros(1));
    let e = levenberg_marquardt(&mut few, &[0.0, 0.0], &NONE2, &o).unwrap_err();
    assert!(matches!(
        e,
        FitError::TooFewResiduals {
            residuals: 1,
            parameters: 2
        }
    ));

    // The start does not evaluate: the problem's error is the source.
    let mut failing = FnResiduals::new(3, |_: &[f64]| Err("solver diverged".into()));
    let e = levenberg_marquardt(&mut failing, &[0.5], &[Transform::None], &o).unwrap_err();
    assert!(matches!(e, FitError::StartEvaluation { .. }));
    assert!(e.to_string().contains("p = [0.5]") && e.to_string().contains("solver diverged"));
    assert_eq!(
        std::error::Error::source(&e).unwrap().to_string(),
        "solver diverged"
    );

    // A NaN at the start, named by its index.
    let mut nan = FnResiduals::new(3, |_: &[f64]| {
        Ok((
            DVector::from_vec(vec![0.0, f64::NAN, 1.0]),
            DMatrix::zeros(3, 1),
        ))
    });
    let e = levenberg_marquardt(&mut nan, &[0.5], &[Transform::None], &o).unwrap_err();
    assert!(e.to_string().contains("residual r[1]"), "{e}");

    // A wrong shape is a programming error of the problem.
    let mut wrong = FnResiduals::new(3, |_: &[f64]| Ok((DVector::zeros(3), DMatrix::zeros(3, 2))));
    let e = levenberg_marquardt(&mut wrong, &[0.5], &[Transform::None], &o).unwrap_err();
    assert!(
        e.to_string()
            .contains("Jacobian J of shape 3×2, expected 3×1"),
        "{e}"
    );
}

/// The evaluation count is the problem's own count of calls.
#[test]
fn evaluations_are_counted() {
    let (t, y) = decay_data(6);
    let mut calls = 0;
    let mut inner = decay(&t, &y);
    let mut problem = FnResiduals::new(t.len(), |p: &[f64]| {
        calls += 1;
        inner.eval(p)
    });
    let fit =
        levenberg_marquardt(&mut problem, &[0.5, 3.0], &NONE2, &LmOptions::default()).unwrap();
    assert_eq!(calls, fit.evaluations);
    assert_eq!(fit.evaluations, 1 + fit.iterations + fit.rejected);
    let capped = levenberg_marquardt(
        &mut decay(&t, &y),
        &[0.5, 3.0],
        &NONE2,
        &LmOptions {
            max_iter: 2,
            ..LmOptions::default()
        },
    )
    .unwrap();
    assert_eq!(capped.converged, Convergence::MaxIterations);
    assert_eq!(capped.iterations, 2);
    assert!(!capped.success());
}
