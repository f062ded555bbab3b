//! ode45 against MATLAB's numbers (the report's Table 2, pinned step statistics) and analytic
//! solutions.

use super::*;
use crate::FnSystem;
use nalgebra::{SMatrix, Vector1, Vector2, Vector3};

/// The report's rigid tiltrotor, equations (20)–(22), written as Listing 1's
/// `nonlinear_model` (same grouping of operations).
fn tiltrotor(tm: f64) -> impl OdeSystem<3> {
    let (j1, j2, j3, k1, b1, r2, r3, beta) = (2.0, 1.0, 0.5, 1000.0, 10.0, 0.5, 0.25, 5.0);
    FnSystem {
        f: move |_t: f64, q: &Vector3<f64>| {
            let (q1, q2, q3) = (q[0], q[1], q[2]);
            let t_nld = 1.5 * q3 + beta * (q3 * q3 * q3);
            let den = j2 * r3 * r3 + j3 * r2 * r2;
            Vector3::new(
                (1.0 / j1) * (tm - k1 * q2 - b1 * q1),
                q1 - r3 / r2 * q3,
                (k1 * r2 * r3 / den) * q2 - (r2 * r2 / den) * t_nld,
            )
        },
        jac: |_t: f64, _q: &Vector3<f64>| SMatrix::<f64, 3, 3>::zeros(),
    }
}

/// The report's `compute_metrics` (Listing 1): steady = mean of the last 11 samples,
/// overshoot = max − steady, period = mean spacing of MATLAB-`findpeaks` peaks (strict
/// local maxima, endpoints excluded, a plateau counted at its first sample).
fn report_metrics(t: &[f64], y: &[f64]) -> (f64, f64, f64) {
    let n = y.len();
    let steady = y[n - 11..].iter().sum::<f64>() / 11.0;
    let max = y.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
    let mut locs = Vec::new();
    let mut i = 1;
    while i + 1 < n {
        if y[i] > y[i - 1] {
            let mut j = i + 1;
            while j < n && y[j] == y[i] {
                j += 1;
            }
            if j < n && y[j] < y[i] {
                locs.push(t[i]);
            }
            i = j;
        } else {
            i += 1;
        }
    }
    let period = if locs.len() > 1 {
        locs.windows(2).map(|w| w[1] - w[0]).sum::<f64>() / (locs.len() - 1) as f64
    } else {
        f64::NAN
    };
    (steady, max - steady, period)
}

/// Rounds like MATLAB's `%.5f`.
fn five(x: f64) -> String {
    format!("{x:.5}")
}

#[test]
fn matlab_eps_matches_known_values() {
    // eps(1) = 2^-52, eps(0) = 2^-1074, eps(5) = 2^-50 (5 is in [4, 8)).
    assert_eq!(matlab_eps(1.0), f64::EPSILON);
    assert_eq!(matlab_eps(0.0), f64::from_bits(1));
    assert_eq!(matlab_eps(5.0), 2f64.powi(-50));
    assert_eq!(matlab_eps(-5.0), 2f64.powi(-50));
    assert!(matlab_eps(f64::INFINITY).is_nan());
}

#[test]
fn tiltrotor_tm2_matches_report_table2_and_pinned_stats() {
    let sol = ode45(
        &tiltrotor(2.0),
        0.0,
        5.0,
        Vector3::zeros(),
        &Ode45Options::matlab(),
    )
    .unwrap();
    // Pinned against MATLAB ode45 (defaults) on the report's model.
    assert_eq!(sol.stats.steps, 89);
    assert_eq!(sol.stats.rejected, 13);
    assert_eq!(sol.stats.points, 357);
    assert_eq!(sol.t.len(), 1 + 4 * sol.stats.steps);
    assert_eq!(sol.stats.rhs_evals, 1 + 6 * (89 + 13));
    assert_eq!(*sol.t.last().unwrap(), 5.0);
    let (s, o, p) = report_metrics(&sol.t, &sol.component(1));
    // Report, Table 2, column Tm = 2 N·m.
    assert_eq!(
        (five(s), five(o), five(p)),
        ("0.00083".into(), "0.00122".into(), "0.21635".into())
    );
}

#[test]
fn tiltrotor_tm30_matches_report_table2_and_pinned_stats() {
    let sol = ode45(
        &tiltrotor(30.0),
        0.0,
        5.0,
        Vector3::zeros(),
        &Ode45Options::matlab(),
    )
    .unwrap();
    assert_eq!(sol.stats.steps, 61);
    assert_eq!(sol.stats.rejected, 0);
    assert_eq!(sol.stats.points, 245);
    let (s, o, p) = report_metrics(&sol.t, &sol.component(1));
    // Report, Table 2, column Tm = 30 N·m.
    assert_eq!(
        (five(s), five(o), five(p)),
        ("0.02371".into(), "0.00771".into(), "0.21886".into())
    );
}

fn decay() -> impl OdeSystem<1> {
    FnSystem {
        f: |_t: f64, y: &Vector1<f64>| -*y,
        jac: |_t: f64, _y: &Vector1<f64>| SMatrix::<f64, 1, 1>::new(-1.0),
    }
}

fn oscillator() -> impl OdeSystem<2> {
    FnSystem {
        f: |_t: f64, y: &Vector2<f64>| Vector2::new(y[1], -y[0]),
        jac: |_t: f64, _y: &Vector2<f64>| SMatrix::<f64, 2, 2>::new(0.0, 1.0, -1.0, 0.0),
    }
}

#[test]
fn exponential_decay_within_tolerance_at_every_output_point() {
    for (rtol, atol, bound) in [
        (1e-3, 1e-6, 2e-4),
        (1e-6, 1e-9, 3e-7),
        (1e-10, 1e-13, 3e-11),
    ] {
        let opts = Ode45Options {
            rtol,
            atol,
            ..Default::default()
        };
        let sol = ode45(&decay(), 0.0, 5.0, Vector1::new(1.0), &opts).unwrap();
        assert_eq!(sol.stats.points, 1 + 4 * sol.stats.steps);
        for (t, x) in sol.t.iter().zip(&sol.x) {
            let err = (x[0] - (-t).exp()).abs();
            assert!(
                err <= bound,
                "rtol {rtol}: |y({t}) − e^-t| = {err:e} > {bound:e}"
            );
        }
    }
}

#[test]
fn harmonic_oscillator_conserves_phase_and_amplitude() {
    // x = cos t, v = −sin t over five periods.
    let tf = 10.0 * std::f64::consts::PI;
    let opts = Ode45Options {
        rtol: 1e-8,
        atol: 1e-10,
        ..Default::default()
    };
    let sol = ode45(&oscillator(), 0.0, tf, Vector2::new(1.0, 0.0), &opts).unwrap();
    let mut worst = 0.0_f64;
    for (t, x) in sol.t.iter().zip(&sol.x) {
        worst = worst
            .max((x[0] - t.cos()).abs())
            .max((x[1] + t.sin()).abs());
    }
    assert!(worst < 1e-6, "max error {worst:e}");
    // Default tolerances still keep the amplitude within a few RelTol.
    let sol = ode45(
        &oscillator(),
        0.0,
        tf,
        Vector2::new(1.0, 0.0),
        &Ode45Options::default(),
    )
    .unwrap();
    let x = sol.last().unwrap();
    assert!((x[0] - 1.0).abs() < 2e-2 && x[1].abs() < 2e-2, "{x:?}");
}

#[test]
fn backward_integration_and_refine_one() {
    // From y(1) = e^-1 back to t = 0 must give 1.
    let opts = Ode45Options {
        rtol: 1e-9,
        atol: 1e-12,
        refine: 1,
        ..Default::default()
    };
    let sol = ode45(&decay(), 1.0, 0.0, Vector1::new((-1.0f64).exp()), &opts).unwrap();
    assert_eq!(sol.stats.points, sol.stats.steps + 1);
    assert_eq!(*sol.t.last().unwrap(), 0.0);
    assert!(sol.t.windows(2).all(|w| w[1] < w[0]));
    assert!((sol.last().unwrap()[0] - 1.0).abs() < 1e-8);
}

#[test]
fn dense_output_reproduces_refined_points() {
    let opts = Ode45Options {
        dense_output: true,
        ..Default::default()
    };
    let sol = ode45(&tiltrotor(2.0), 0.0, 5.0, Vector3::zeros(), &opts).unwrap();
    let dense = sol.dense.as_ref().unwrap();
    assert_eq!(dense.len(), sol.stats.steps);
    for (t, x) in sol.t.iter().zip(&sol.x) {
        let d = dense.eval(*t).unwrap();
        assert!((d - x).amax() <= 1e-15 * (1.0 + x.amax()), "t = {t}");
    }
    assert!(dense.eval(5.0 + 1e-9).is_none());
}

#[test]
fn errors_are_reported_with_context() {
    let opts = Ode45Options::default();
    // NaN right-hand side.
    let nan = FnSystem {
        f: |t: f64, y: &Vector1<f64>| if t > 0.5 { Vector1::new(f64::NAN) } else { -*y },
        jac: |_t: f64, _y: &Vector1<f64>| SMatrix::<f64, 1, 1>::zeros(),
    };
    match ode45(&nan, 0.0, 1.0, Vector1::new(1.0), &opts) {
        Err(SolveError::NonFinite { t, .. }) => assert!(t <= 0.5 + 1e-12 && t > 0.0),
        other => panic!("expected NonFinite, got {other:?}"),
    }
    // Step cap.
    let capped = Ode45Options {
        max_steps: 5,
        ..Default::default()
    };
    assert!(matches!(
        ode45(&tiltrotor(2.0), 0.0, 5.0, Vector3::zeros(), &capped),
        Err(SolveError::MaxSteps { steps: 5, .. })
    ));
    // y' = y², y(0) = 1 blows up at t = 1: MATLAB's "unable to meet integration
    // tolerances without reducing the step size below the smallest value allowed".
    let blowup = FnSystem {
        f: |_t: f64, y: &Vector1<f64>| Vector1::new(y[0] * y[0]),
        jac: |_t: f64, y: &Vector1<f64>| SMatrix::<f64, 1, 1>::new(2.0 * y[0]),
    };
    match ode45(&blowup, 0.0, 2.0, Vector1::new(1.0), &opts) {
        Err(SolveError::StepSizeTooSmall { t, h }) => {
            assert!((t - 1.0).abs() < 1e-3, "t = {t}");
            assert!(h <= 16.0 * matlab_eps(t) * 1.0001);
        }
        other => panic!("expected StepSizeTooSmall, got {other:?}"),
    }
    // Invalid input.
    for (t0, tf, o) in [
        (0.0, 0.0, Ode45Options::default()),
        (0.0, f64::INFINITY, Ode45Options::default()),
        (
            0.0,
            1.0,
            Ode45Options {
                rtol: 0.0,
                ..Default::default()
            },
        ),
        (
            0.0,
            1.0,
            Ode45Options {
                atol: -1e-6,
                ..Default::default()
            },
        ),
        (
            0.0,
            1.0,
            Ode45Options {
                max_step: Some(0.0),
                ..Default::default()
            },
        ),
        (
            0.0,
            1.0,
            Ode45Options {
                initial_step: Some(f64::NAN),
                ..Default::default()
            },
        ),
    ] {
        let r = ode45(&decay(), t0, tf, Vector1::new(1.0), &o);
        assert!(
            matches!(r, Err(SolveError::InvalidInput { .. })),
            "{t0} {tf} {o:?}: {r:?}"
        );
    }
    let r = ode45(&decay(), 0.0, 1.0, Vector1::new(f64::NAN), &opts);
    assert!(matches!(r, Err(SolveError::InvalidInput { .. })));
}

#[test]
fn a_reused_solution_gives_exactly_the_fresh_run() {
    // The buffers of a longer run (Tm = 30, more points than Tm = 2's) and of a shorter one
    // (Refine 1) are reused: the output is ode45's, point for point, and nothing is left over.
    let o = Ode45Options::matlab();
    let fresh = ode45(&tiltrotor(2.0), 0.0, 5.0, Vector3::zeros(), &o).unwrap();
    let one = Ode45Options {
        refine: 1,
        ..o.clone()
    };
    for earlier in [
        ode45(&tiltrotor(30.0), 0.0, 5.0, Vector3::zeros(), &o).unwrap(),
        ode45(&tiltrotor(2.0), 0.0, 1.0, Vector3::zeros(), &one).unwrap(),
    ] {
        let again =
            ode45_reusing(&tiltrotor(2.0), 0.0, 5.0, Vector3::zeros(), &o, earlier).unwrap();
        assert_eq!(again.t, fresh.t);
        assert_eq!(again.x, fresh.x);
        assert_eq!(again.stats, fresh.stats);
    }
}
