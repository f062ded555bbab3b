//! Problems built so that the data cannot determine some parameters.

use nalgebra::{DMatrix, DVector};

use super::*;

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
