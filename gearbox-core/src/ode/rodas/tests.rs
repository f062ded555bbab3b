//! Rodas4 on the stiff tiltrotor and the reference problems: accuracy, orders, the time derivative,
//! dense output, the heap factorisation, errors.

use super::*;
use crate::FnSystem;
use crate::ode::Stats;
use crate::ode::dopri5::{Dopri5Options, dopri5};
use crate::ode::reference_problems as rp;
use nalgebra::{SMatrix, SVector, Vector1};

/// The compliant-mesh tiltrotor, derived by hand: states
/// `x = [Ω1, Ω2, Ω3, q = θ1 − θ2, δ = R2θ2 − R3θ3]`, mesh force
/// `F = k δ + c (R2Ω2 − R3Ω3)`:
///
/// ```text
/// J1 Ω̇1 = Tm − K1 q − B1 Ω1
/// J2 Ω̇2 = K1 q − R2 F
/// J3 Ω̇3 = R3 F − (1.5 Ω3 + β Ω3³)
/// q̇ = Ω1 − Ω2,   δ̇ = R2 Ω2 − R3 Ω3
/// ```
#[derive(Clone, Copy)]
struct Compliant {
    tm: f64,
    k: f64,
    c: f64,
}

const J1: f64 = 2.0;
const J2: f64 = 1.0;
const J3: f64 = 0.5;
const K1: f64 = 1000.0;
const B1: f64 = 10.0;
const R2: f64 = 0.5;
const R3: f64 = 0.25;
const BETA: f64 = 5.0;

impl Compliant {
    fn new(tm: f64, k_mesh: f64) -> Self {
        let m_eff = 1.0 / (R2 * R2 / J2 + R3 * R3 / J3);
        Self {
            tm,
            k: k_mesh,
            c: 0.1 * (k_mesh * m_eff).sqrt(),
        }
    }
}

impl OdeSystem<5> for Compliant {
    fn rhs(&self, _t: f64, x: &SVector<f64, 5>) -> SVector<f64, 5> {
        let (w1, w2, w3, q, d) = (x[0], x[1], x[2], x[3], x[4]);
        let f = self.k * d + self.c * (R2 * w2 - R3 * w3);
        SVector::<f64, 5>::from([
            (self.tm - K1 * q - B1 * w1) / J1,
            (K1 * q - R2 * f) / J2,
            (R3 * f - (1.5 * w3 + BETA * w3 * w3 * w3)) / J3,
            w1 - w2,
            R2 * w2 - R3 * w3,
        ])
    }
    fn jacobian(&self, _t: f64, x: &SVector<f64, 5>) -> SMatrix<f64, 5, 5> {
        let (k, c, w3) = (self.k, self.c, x[2]);
        #[rustfmt::skip]
        let j = SMatrix::<f64, 5, 5>::from_row_slice(&[
            -B1 / J1, 0.0, 0.0, -K1 / J1, 0.0,
            0.0, -R2 * c * R2 / J2, R2 * c * R3 / J2, K1 / J2, -R2 * k / J2,
            0.0, R3 * c * R2 / J3, -(R3 * c * R3 + 1.5 + 3.0 * BETA * w3 * w3) / J3, 0.0, R3 * k / J3,
            1.0, -1.0, 0.0, 0.0, 0.0,
            0.0, R2, -R3, 0.0, 0.0,
        ]);
        j
    }
}

#[test]
fn compliant_jacobian_matches_central_differences() {
    let sys = Compliant::new(30.0, 1e8);
    let x = SVector::<f64, 5>::from([3.0, 1.4, 2.9, 0.02, 3e-7]);
    let j = sys.jacobian(0.0, &x);
    for col in 0..5 {
        let d = 1e-7 * x[col].abs().max(1e-9);
        let (mut xp, mut xm) = (x, x);
        xp[col] += d;
        xm[col] -= d;
        let fd = (sys.rhs(0.0, &xp) - sys.rhs(0.0, &xm)) / (2.0 * d);
        for row in 0..5 {
            let scale = j[(row, col)].abs().max(1e-6);
            assert!(
                (fd[row] - j[(row, col)]).abs() <= 1e-5 * scale,
                "J[{row},{col}]"
            );
        }
    }
}

/// The acceptance case of the stiff solver: compliant tiltrotor at k_mesh = 1e8,
/// Tm = 30, [0, 5], rtol 1e-6, atol 1e-10, against a tight dopri5 run.
#[test]
fn compliant_tiltrotor_stiff_case() {
    let sys = Compliant::new(30.0, 1e8);
    let x0 = SVector::<f64, 5>::zeros();
    let times: Vec<f64> = (1..=10).map(|i| 0.5 * i as f64).collect();
    let opts = RodasOptions {
        times: Some(times.clone()),
        ..RodasOptions::with_tolerances(1e-6, 1e-10)
    };
    let sol = rodas(&sys, 0.0, 5.0, x0, &opts).unwrap();
    assert!(sol.stats.steps < 500, "{:?}", sol.stats);
    // One Jacobian per accepted step (none after the last), one LU per attempt.
    assert_eq!(sol.stats.jacobian_evals, sol.stats.steps);
    assert_eq!(
        sol.stats.lu_decompositions,
        sol.stats.steps + sol.stats.rejected
    );

    let reference = dopri5(
        &sys,
        0.0,
        5.0,
        x0,
        &Dopri5Options {
            times: Some(times.clone()),
            stiffness_check: None,
            max_steps: 1_000_000,
            dense_output: false,
            ..Dopri5Options::with_tolerances(1e-10, 1e-14)
        },
    )
    .unwrap();
    for (k, (xr, xs)) in reference.x.iter().zip(&sol.x).enumerate() {
        for i in 0..5 {
            let rel = (xs[i] - xr[i]).abs() / xr[i].abs();
            assert!(
                rel < 1e-6,
                "t = {}, x[{i}]: rodas {} vs ref {} (rel {rel:e})",
                times[k],
                xs[i],
                xr[i]
            );
        }
    }
    eprintln!(
        "rodas {:?}\nreference dopri5 {:?}",
        sol.stats, reference.stats
    );
}

#[test]
fn dopri5_on_the_stiff_case_crawls_or_reports_stiffness() {
    let sys = Compliant::new(30.0, 1e8);
    let x0 = SVector::<f64, 5>::zeros();
    let opts = Dopri5Options {
        stiffness_check: None,
        dense_output: false,
        ..Dopri5Options::with_tolerances(1e-6, 1e-10)
    };
    let sol = dopri5(&sys, 0.0, 5.0, x0, &opts).unwrap();
    eprintln!("dopri5 stiff case {:?}", sol.stats);
    // Dormand–Prince needs about 12,700 steps here: its step size is held at the stability
    // boundary by the stiff mesh mode, not by the tolerance.
    assert!(
        (11_000..14_500).contains(&sol.stats.steps),
        "{:?}",
        sol.stats
    );
    // With the stiffness test on (the default) it stops early and says so.
    let r = dopri5(
        &sys,
        0.0,
        5.0,
        x0,
        &Dopri5Options::with_tolerances(1e-6, 1e-10),
    );
    assert!(matches!(r, Err(SolveError::LikelyStiff { .. })), "{r:?}");
}

#[test]
fn van_der_pol_reference() {
    let p = rp::van_der_pol();
    let (tf, y_ref) = p.reference[0];
    let mut errs = Vec::new();
    for tol in [1e-5, 1e-7, 1e-9] {
        let opts = RodasOptions::with_tolerances(tol, tol);
        let sol = rodas(&p.system, p.t0, tf, p.x0, &opts).unwrap();
        let e = ((sol.last().unwrap() - y_ref).component_div(&y_ref)).amax();
        eprintln!("vdpol tol {tol:e}: rel err {e:e}, {:?}", sol.stats);
        errs.push(e);
    }
    assert!(errs[2] < 1e-6, "{errs:?}");
    // The error falls with the tolerance, roughly in proportion (slope near 1).
    for w in errs.windows(2) {
        let slope = (w[0] / w[1]).log10() / 2.0;
        assert!(
            (0.7..1.5).contains(&slope),
            "slope {slope}, errors {errs:?}"
        );
    }
}

#[test]
fn robertson_reference() {
    let p = rp::robertson();
    let (tf, y_ref) = p.reference[0];
    let opts = RodasOptions::with_tolerances(1e-8, 1e-14);
    let sol = rodas(&p.system, p.t0, tf, p.x0, &opts).unwrap();
    let y = sol.last().unwrap();
    eprintln!("robertson {:?}: {y:?}", sol.stats);
    for i in 0..3 {
        let rel = (y[i] - y_ref[i]).abs() / y_ref[i].abs();
        assert!(rel < 1e-4, "y{i}: {} vs {} (rel {rel:e})", y[i], y_ref[i]);
    }
    // Mass is conserved by the method (linear invariant): y1 + y2 + y3 = 1.
    assert!((y.sum() - 1.0).abs() < 1e-12);
}

#[test]
fn non_stiff_references_too() {
    let p = rp::harmonic_oscillator();
    let sol = rodas(
        &p.system,
        p.t0,
        p.tf(),
        p.x0,
        &RodasOptions::with_tolerances(1e-9, 1e-12),
    )
    .unwrap();
    for (t, x) in sol.t.iter().zip(&sol.x) {
        assert!((x - p.system.exact(*t)).amax() < 1e-6, "t {t}");
    }
    let p = rp::exponential_decay();
    let sol = rodas(&p.system, p.t0, p.tf(), p.x0, &RodasOptions::default()).unwrap();
    assert!((sol.last().unwrap() - p.system.exact(p.tf())).amax() < 1e-7);
}

#[test]
fn local_order_four_and_embedded_order_three() {
    // y' = −y², y(0) = 1, exact 1/(1 + t): local error ∝ h⁵, estimate ∝ h⁴.
    let sys = FnSystem {
        f: |_t: f64, y: &Vector1<f64>| Vector1::new(-y[0] * y[0]),
        jac: |_t: f64, y: &Vector1<f64>| SMatrix::<f64, 1, 1>::new(-2.0 * y[0]),
    };
    let y0 = Vector1::new(1.0);
    let f0 = sys.rhs(0.0, &y0);
    let jac = sys.jacobian(0.0, &y0);
    let errs = |h: f64| {
        let s = step(&sys, 0.0, &y0, &f0, &jac, None, h).unwrap();
        ((s.y_new[0] - 1.0 / (1.0 + h)).abs(), s.err[0].abs())
    };
    let (l1, e1) = errs(0.04);
    let (l2, e2) = errs(0.02);
    let p_local = (l1 / l2).log2();
    let p_est = (e1 / e2).log2();
    assert!((4.6..5.5).contains(&p_local), "local order + 1 = {p_local}");
    assert!((3.6..4.5).contains(&p_est), "estimate order + 1 = {p_est}");
}

#[test]
fn fixed_step_global_order_four() {
    // y' = −y² on [0, 1] with n equal steps: the global error at t = 1 falls like h⁴.
    let sys = FnSystem {
        f: |_t: f64, y: &Vector1<f64>| Vector1::new(-y[0] * y[0]),
        jac: |_t: f64, y: &Vector1<f64>| SMatrix::<f64, 1, 1>::new(-2.0 * y[0]),
    };
    let run = |n: usize| {
        let h = 1.0 / n as f64;
        let (mut t, mut y) = (0.0, Vector1::new(1.0));
        for _ in 0..n {
            let f = sys.rhs(t, &y);
            let s = step(&sys, t, &y, &f, &sys.jacobian(t, &y), None, h).unwrap();
            (t, y) = (t + h, s.y_new);
        }
        (y[0] - 0.5).abs()
    };
    let (e1, e2, e3) = (run(8), run(16), run(32));
    for (a, b) in [(e1, e2), (e2, e3)] {
        let p = (a / b).log2();
        assert!(
            (3.7..4.4).contains(&p),
            "observed order {p} ({e1:e}, {e2:e}, {e3:e})"
        );
    }
}

/// `y' = cos t`, `y(0) = 0` (exact `sin t`), with its exact `∂f/∂t = −sin t` (calls
/// counted) or, with `exact: false`, without (the default `None`).
struct Cosine {
    exact: bool,
    calls: std::cell::Cell<usize>,
}

impl OdeSystem<1> for Cosine {
    fn rhs(&self, t: f64, _y: &Vector1<f64>) -> Vector1<f64> {
        Vector1::new(t.cos())
    }
    fn jacobian(&self, _t: f64, _y: &Vector1<f64>) -> SMatrix<f64, 1, 1> {
        SMatrix::zeros()
    }
    fn time_derivative(&self, t: f64, _y: &Vector1<f64>) -> Option<Vector1<f64>> {
        self.calls.set(self.calls.get() + 1);
        self.exact.then(|| Vector1::new(-t.sin()))
    }
}

#[test]
fn non_autonomous_time_derivative_exact_or_by_difference() {
    let run = |exact: bool, autonomous: bool| {
        let sys = Cosine {
            exact,
            calls: Default::default(),
        };
        let opts = RodasOptions {
            autonomous,
            times: Some((0..=30).map(|i| 0.1 * i as f64).collect()),
            ..RodasOptions::with_tolerances(1e-8, 1e-10)
        };
        let sol = rodas(&sys, 0.0, 3.0, Vector1::zeros(), &opts).unwrap();
        (sol, sys.calls.get())
    };
    let (fd, fd_calls) = run(false, false);
    let (ex, ex_calls) = run(true, false);
    for sol in [&fd, &ex] {
        assert!((sol.last().unwrap()[0] - 3f64.sin()).abs() < 1e-6);
    }
    // Asked once per Jacobian in both runs; only the difference spends an evaluation.
    assert_eq!(fd_calls, fd.stats.jacobian_evals);
    assert_eq!(ex_calls, ex.stats.jacobian_evals);
    // What each run evaluated: f(t0), HINIT's trial, five stages per attempt, f(t1, y1)
    // per accepted step, plus one per Jacobian for the forward difference only.
    let fd_count = |s: &Stats| s.rhs_evals - (2 + 5 * (s.steps + s.rejected) + s.steps);
    assert_eq!(fd_count(&fd.stats), fd.stats.jacobian_evals);
    assert_eq!(fd_count(&ex.stats), 0);
    // The difference is −sin t to about sqrt(eps): the same solution to well within
    // the tolerance, and (here) the same number of accepted steps.
    assert_eq!(ex.stats.steps, fd.stats.steps);
    for ((t, a), b) in fd.t.iter().zip(&fd.x).zip(&ex.x) {
        assert!((a - b).amax() < 1e-8, "t = {t}: {a} vs {b}");
    }
    // `autonomous: true` asks for neither (and is wrong here: ∂f/∂t is not 0).
    let (au, au_calls) = run(true, true);
    assert_eq!(au_calls, 0);
    assert_eq!(fd_count(&au.stats), 0);
}

#[test]
fn dense_output_accuracy() {
    let p = rp::harmonic_oscillator();
    let sol = rodas(
        &p.system,
        p.t0,
        p.tf(),
        p.x0,
        &RodasOptions::with_tolerances(1e-8, 1e-10),
    )
    .unwrap();
    let dense = sol.dense.as_ref().unwrap();
    for (t, x) in sol.t.iter().zip(&sol.x) {
        assert!((dense.eval(*t).unwrap() - x).amax() < 1e-14);
    }
    let mut worst: f64 = 0.0;
    for s in dense.steps() {
        for f in [0.2, 0.5, 0.9] {
            let tt = s.t0() + f * s.h();
            worst = worst.max((s.eval(tt) - p.system.exact(tt)).amax());
        }
    }
    assert!(worst < 1e-5, "worst {worst:e}");
}

#[test]
fn a_step_above_the_stack_limit_solves_a_linear_system_exactly() {
    // ẏ = J y, J = −diag(1, …, 40) plus 0.5 on the superdiagonal: `step` (heap
    // factorisation, N = 40 > STACK_LU_MAX) against the stages on the stack factors.
    const N: usize = 40;
    let jac = SMatrix::<f64, N, N>::from_fn(|i, j| {
        if i == j {
            -(i as f64 + 1.0)
        } else if i + 1 == j {
            0.5
        } else {
            0.0
        }
    });
    let sys = FnSystem {
        f: move |_t: f64, y: &SVector<f64, N>| jac * y,
        jac: move |_t: f64, _y: &SVector<f64, N>| jac,
    };
    let y0 = SVector::<f64, N>::repeat(1.0);
    let f0 = sys.rhs(0.0, &y0);
    let h = 0.1;
    let heap = step(&sys, 0.0, &y0, &f0, &jac, None, h).unwrap();
    let lu = Lu::factor(iteration_matrix(&jac, h)).unwrap();
    let stack = stages(&sys, 0.0, &y0, &f0, None, &lu, h);
    assert_eq!(heap.y_new, stack.y_new);
    assert_eq!(heap.err, stack.err);
    // And it is a fourth-order step: its local error against the exact exp(hJ)·y0
    // falls like h⁵.
    let local = |h: f64| {
        let s = step(&sys, 0.0, &y0, &f0, &jac, None, h).unwrap();
        (s.y_new - (jac * h).exp() * y0).amax()
    };
    let p = (local(0.01) / local(0.005)).log2();
    assert!((4.5..5.5).contains(&p), "local order + 1 = {p}");
}

#[test]
fn errors_are_reported_with_context() {
    // J = diag(4, 8, …, 128) with h0 = 1: I/(γh) − J has a zero on the diagonal for
    // h = 1, 1/2, 1/4, 1/8, 1/16, so every retry is singular.
    let sing = FnSystem {
        f: |_t: f64, x: &SVector<f64, 6>| x * 0.0,
        jac: |_t: f64, _x: &SVector<f64, 6>| {
            SMatrix::<f64, 6, 6>::from_diagonal(&SVector::<f64, 6>::from([
                4.0, 8.0, 16.0, 32.0, 64.0, 128.0,
            ]))
        },
    };
    let opts = RodasOptions {
        h0: Some(1.0),
        ..Default::default()
    };
    match rodas(&sing, 0.0, 10.0, SVector::<f64, 6>::repeat(1.0), &opts) {
        Err(SolveError::SingularMatrix { t, h }) => {
            assert_eq!(t, 0.0);
            assert_eq!(h, 1.0 / 16.0);
        }
        other => panic!("expected SingularMatrix, got {other:?}"),
    }
    let nan = FnSystem {
        f: |_t: f64, _y: &Vector1<f64>| Vector1::new(f64::NAN),
        jac: |_t: f64, _y: &Vector1<f64>| SMatrix::<f64, 1, 1>::zeros(),
    };
    assert!(matches!(
        rodas(&nan, 0.0, 1.0, Vector1::new(1.0), &RodasOptions::default()),
        Err(SolveError::NonFinite { steps: 0, .. })
    ));
    let p = rp::robertson();
    let capped = RodasOptions {
        max_steps: 10,
        ..Default::default()
    };
    assert!(matches!(
        rodas(&p.system, p.t0, p.tf(), p.x0, &capped),
        Err(SolveError::MaxSteps { steps: 10, .. })
    ));
    for o in [
        RodasOptions::with_tolerances(-1.0, 1e-9),
        RodasOptions {
            fac_max: 0.5,
            ..Default::default()
        },
        RodasOptions {
            max_step: Some(f64::INFINITY),
            ..Default::default()
        },
        RodasOptions {
            times: Some(vec![-1.0]),
            ..Default::default()
        },
    ] {
        let r = rodas(&p.system, 0.0, 1.0, p.x0, &o);
        assert!(
            matches!(r, Err(SolveError::InvalidInput { .. })),
            "{o:?}: {r:?}"
        );
    }
}
