//! The fit against independent routes: closed-form linear least squares, a known minimum,
//! the coverage of its intervals over many noisy data sets (here); problems built to be
//! unidentifiable ([`identifiability`]); transforms, failing evaluations and bad inputs
//! ([`robustness`]). The helpers (a seeded noise source, reference problems) are shared.

use nalgebra::{DMatrix, DVector};

use super::*;

mod identifiability;
mod robustness;

/// SplitMix64 (Steele, Lea & Flood, OOPSLA 2014) with Box–Muller normals: a deterministic
/// noise source without a dependency.
pub(super) struct Rng(pub u64);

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
    pub(super) fn normal(&mut self) -> f64 {
        let (u1, u2) = (self.uniform(), self.uniform());
        (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
    }
}

/// `r = X p − y`, `J = X`: linear least squares.
pub(super) fn linear(x: DMatrix<f64>, y: DVector<f64>) -> impl Residuals {
    FnResiduals::new(y.len(), move |p: &[f64]| {
        Ok((&x * DVector::from_column_slice(p) - &y, x.clone()))
    })
}

/// `r_i = a e^{−b t_i} − y_i`; `∂r/∂a = e^{−bt}`, `∂r/∂b = −a t e^{−bt}`.
pub(super) fn decay<'a>(t: &'a [f64], y: &'a [f64]) -> impl Residuals + 'a {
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
pub(super) fn decay_data(seed: u64) -> (Vec<f64>, Vec<f64>) {
    let mut rng = Rng(seed);
    let t: Vec<f64> = (0..30).map(|i| 0.2 * i as f64).collect();
    let y = t
        .iter()
        .map(|&t| 2.0 * (-0.7 * t).exp() + 0.05 * rng.normal())
        .collect();
    (t, y)
}

pub(super) fn close(a: f64, b: f64, rel: f64) -> bool {
    (a - b).abs() <= rel * b.abs().max(1e-300)
}

pub(super) const NONE2: [Transform; 2] = [Transform::None; 2];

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
