//! dopri5 on the reference problems: accuracy, orders, dense output, the stiffness test, errors.

use super::*;
use crate::FnSystem;
use crate::ode::reference_problems as rp;
use nalgebra::{SMatrix, Vector1};

#[test]
fn analytic_problems_within_tolerance() {
    let p = rp::exponential_decay();
    for &(rtol, bound) in &[(1e-4, 1e-4), (1e-7, 1e-7), (1e-10, 1e-10)] {
        let opts = Dopri5Options::with_tolerances(rtol, rtol * 1e-3);
        let sol = dopri5(&p.system, p.t0, p.tf(), p.x0, &opts).unwrap();
        for (t, x) in sol.t.iter().zip(&sol.x) {
            let exact = p.system.exact(*t);
            assert!((x - exact).amax() <= bound * 5.0, "rtol {rtol}, t {t}");
        }
    }
    let p = rp::harmonic_oscillator();
    let sol = dopri5(
        &p.system,
        p.t0,
        p.tf(),
        p.x0,
        &Dopri5Options::with_tolerances(1e-9, 1e-12),
    )
    .unwrap();
    for (t, x) in sol.t.iter().zip(&sol.x) {
        assert!((x - p.system.exact(*t)).amax() < 1e-7, "t {t}");
    }
}

#[test]
fn arenstorf_orbit_closes_and_error_is_proportional_to_tolerance() {
    // Hairer I, §II.0: the orbit is periodic, y(T) = y(0).
    let p = rp::arenstorf();
    let (t_ref, y_ref) = p.reference[0];
    let mut errs = Vec::new();
    let tols = [1e-9, 1e-11, 1e-13];
    for &tol in &tols {
        let opts = Dopri5Options::with_tolerances(tol, tol);
        let sol = dopri5(&p.system, p.t0, t_ref, p.x0, &opts).unwrap();
        let e = (sol.last().unwrap() - y_ref).amax();
        errs.push(e);
    }
    assert!(errs[2] < 1e-8, "{errs:?}");
    // Tolerance proportionality: slope of log(err) against log(tol) near 1.
    for w in errs.windows(2) {
        let slope = (w[0] / w[1]).log10() / 2.0;
        assert!(
            (0.6..1.4).contains(&slope),
            "slope {slope}, errors {errs:?}"
        );
    }
}

#[test]
fn dense_output_matches_analytic_solution_between_steps() {
    let p = rp::harmonic_oscillator();
    let opts = Dopri5Options::with_tolerances(1e-8, 1e-10);
    let sol = dopri5(&p.system, p.t0, p.tf(), p.x0, &opts).unwrap();
    let dense = sol.dense.as_ref().unwrap();
    assert_eq!(dense.len(), sol.stats.steps);
    // At step ends it is the solution itself.
    for (t, x) in sol.t.iter().zip(&sol.x) {
        assert!((dense.eval(*t).unwrap() - x).amax() < 1e-14);
    }
    // Between steps: within a small multiple of the tolerance of the exact solution.
    let mut worst: f64 = 0.0;
    for s in dense.steps() {
        for f in [0.1, 0.37, 0.5, 0.81] {
            let tt = s.t0() + f * s.h();
            worst = worst.max((s.eval(tt) - p.system.exact(tt)).amax());
        }
    }
    assert!(worst < 1e-6, "worst interpolation error {worst:e}");
    assert!(dense.eval(p.tf() + 1.0).is_none());
}

#[test]
fn output_times_are_sampled_exactly() {
    let p = rp::harmonic_oscillator();
    let times: Vec<f64> = vec![0.0, 0.25, 1.0, 1.0, 3.3, p.tf()];
    let opts = Dopri5Options {
        times: Some(times.clone()),
        dense_output: false,
        ..Dopri5Options::with_tolerances(1e-9, 1e-12)
    };
    let sol = dopri5(&p.system, p.t0, p.tf(), p.x0, &opts).unwrap();
    assert_eq!(sol.t, times);
    assert_eq!(sol.stats.points, times.len());
    assert!(sol.dense.is_none());
    for (t, x) in sol.t.iter().zip(&sol.x) {
        assert!((x - p.system.exact(*t)).amax() < 1e-8, "t {t}");
    }
}

#[test]
fn local_order_five_and_embedded_order_four() {
    // One step of y' = −y² from y(0) = 1 (exact 1/(1 + t)): the local error of the
    // fifth-order solution scales like h⁶, the embedded estimate like h⁵.
    let sys = FnSystem {
        f: |_t: f64, y: &Vector1<f64>| Vector1::new(-y[0] * y[0]),
        jac: |_t: f64, y: &Vector1<f64>| SMatrix::<f64, 1, 1>::new(-2.0 * y[0]),
    };
    let y0 = Vector1::new(1.0);
    let f0 = Vector1::new(-1.0);
    let errs = |h: f64| {
        let s = dormand_prince::step(&sys, 0.0, &y0, &f0, h, h, h);
        let local = (s.y_new[0] - 1.0 / (1.0 + h)).abs();
        let est = (s.error_sum()[0] * h).abs();
        (local, est)
    };
    let (l1, e1) = errs(0.025);
    let (l2, e2) = errs(0.0125);
    let p_local = (l1 / l2).log2();
    let p_est = (e1 / e2).log2();
    assert!((5.6..6.5).contains(&p_local), "local order + 1 = {p_local}");
    assert!((4.6..5.5).contains(&p_est), "estimate order + 1 = {p_est}");
}

#[test]
fn fixed_step_global_order_five() {
    // The oscillator on [0, 2] with n equal steps: the global error falls like h⁵
    // (the stability function matches exp(z) through z⁵ only).
    let p = rp::harmonic_oscillator();
    let run = |n: usize| {
        let h = 2.0 / n as f64;
        let (mut t, mut y) = (0.0, p.x0);
        let mut f = p.system.rhs(t, &y);
        for _ in 0..n {
            let s = dormand_prince::step(&p.system, t, &y, &f, h, h, t + h);
            (t, y, f) = (t + h, s.y_new, s.k[6]);
        }
        (y - p.system.exact(2.0)).amax()
    };
    let (e1, e2, e3) = (run(8), run(16), run(32));
    for (a, b) in [(e1, e2), (e2, e3)] {
        let p = (a / b).log2();
        assert!(
            (4.7..5.4).contains(&p),
            "observed order {p} ({e1:e}, {e2:e}, {e3:e})"
        );
    }
}

#[test]
fn stiff_problem_is_reported_not_crawled() {
    let p = rp::van_der_pol();
    let r = dopri5(&p.system, p.t0, p.tf(), p.x0, &Dopri5Options::default());
    match r {
        Err(SolveError::LikelyStiff { steps, t }) => {
            assert!((1000..1100).contains(&steps), "steps {steps}");
            assert!(t > 0.0 && t < p.tf());
            let msg = SolveError::LikelyStiff { t, steps }.to_string();
            assert!(msg.contains("--solver stiff"), "{msg}");
        }
        other => panic!("expected LikelyStiff, got {other:?}"),
    }
    // Switched off, the same run crawls into the step cap instead.
    let opts = Dopri5Options {
        stiffness_check: None,
        max_steps: 3000,
        ..Dopri5Options::default()
    };
    assert!(matches!(
        dopri5(&p.system, p.t0, p.tf(), p.x0, &opts),
        Err(SolveError::MaxSteps { steps: 3000, .. })
    ));
}

#[test]
fn stiffness_check_stays_quiet_on_non_stiff_problems() {
    for tol in [1e-4, 1e-8, 1e-12] {
        let p = rp::arenstorf();
        let opts = Dopri5Options {
            stiffness_check: Some(1),
            ..Dopri5Options::with_tolerances(tol, tol)
        };
        let tf = p.reference[0].0;
        dopri5(&p.system, p.t0, tf, p.x0, &opts).unwrap();
        let p = rp::harmonic_oscillator();
        dopri5(&p.system, p.t0, p.tf(), p.x0, &opts).unwrap();
    }
}

#[test]
fn errors_are_reported_with_context() {
    let p = rp::exponential_decay();
    let nan = FnSystem {
        f: |_t: f64, _y: &Vector1<f64>| Vector1::new(f64::NAN),
        jac: |_t: f64, _y: &Vector1<f64>| SMatrix::<f64, 1, 1>::zeros(),
    };
    assert!(matches!(
        dopri5(&nan, 0.0, 1.0, Vector1::new(1.0), &Dopri5Options::default()),
        Err(SolveError::NonFinite { steps: 0, .. })
    ));
    // NaN appearing later, in the middle of the run.
    let late = FnSystem {
        f: |t: f64, y: &Vector1<f64>| if t > 0.3 { Vector1::new(f64::NAN) } else { -*y },
        jac: |_t: f64, _y: &Vector1<f64>| SMatrix::<f64, 1, 1>::zeros(),
    };
    assert!(matches!(
        dopri5(
            &late,
            0.0,
            1.0,
            Vector1::new(1.0),
            &Dopri5Options::default()
        ),
        Err(SolveError::NonFinite { .. })
    ));
    let opts = Dopri5Options {
        max_steps: 3,
        ..Dopri5Options::with_tolerances(1e-12, 1e-14)
    };
    assert!(matches!(
        dopri5(&p.system, p.t0, p.tf(), p.x0, &opts),
        Err(SolveError::MaxSteps { steps: 3, .. })
    ));
    let bad = [
        Dopri5Options::with_tolerances(0.0, 1e-9),
        Dopri5Options::with_tolerances(1e-6, f64::NAN),
        Dopri5Options {
            beta: 0.3,
            ..Default::default()
        },
        Dopri5Options {
            safety: 1.5,
            ..Default::default()
        },
        Dopri5Options {
            h0: Some(-1.0),
            ..Default::default()
        },
        Dopri5Options {
            stiffness_check: Some(0),
            ..Default::default()
        },
        Dopri5Options {
            times: Some(vec![0.5, 0.2]),
            ..Default::default()
        },
        Dopri5Options {
            times: Some(vec![7.0]),
            ..Default::default()
        },
    ];
    for o in bad {
        let r = dopri5(&p.system, 0.0, 1.0, p.x0, &o);
        assert!(
            matches!(r, Err(SolveError::InvalidInput { .. })),
            "{o:?}: {r:?}"
        );
    }
    assert!(matches!(
        dopri5(&p.system, 1.0, 1.0, p.x0, &Dopri5Options::default()),
        Err(SolveError::InvalidInput { .. })
    ));
}
