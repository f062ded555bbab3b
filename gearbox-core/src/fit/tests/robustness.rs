//! Transforms that keep parameters admissible, trial points that fail, inputs that are refused,
//! and the bookkeeping of evaluations.

use nalgebra::{DMatrix, DVector};

use super::*;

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

/// A problem that evaluates only at its start: every trial is rejected until the steps are
/// at rounding level, and the fit reports a stall at the start, not convergence.
#[test]
fn nowhere_evaluable_stalls_at_the_start() {
    let (t, y) = decay_data(1);
    let mut inner = decay(&t, &y);
    let mut problem = FnResiduals::new(t.len(), |p: &[f64]| {
        if p != [1.0, 1.0] {
            return Err("outside the model's domain".into());
        }
        inner.eval(p)
    });
    let fit =
        levenberg_marquardt(&mut problem, &[1.0, 1.0], &NONE2, &LmOptions::default()).unwrap();
    assert_eq!(fit.converged, Convergence::Stalled);
    assert!(!fit.success());
    assert_eq!(fit.p, vec![1.0, 1.0]);
    assert_eq!(fit.iterations, 0);
    assert_eq!(fit.failed_evaluations, fit.evaluations - 1);
    assert!(fit.evaluations < 30, "{} evaluations", fit.evaluations);
}
