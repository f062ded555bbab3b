//! `gearbox::verify`: hand derivations checked against the generated models, and the
//! checker itself shown to catch one wrong sign, one wrong factor and one wrong Jacobian
//! entry, naming exactly the equation (and variable) that is wrong.

use gearbox::models::oscillator;
use gearbox::models::tiltrotor::{Compliant, Params, Rigid, Slip};
use gearbox::verify::Compared;

use crate::common::tiltrotor::{
    P, compliant_jacobian, compliant_rhs, rigid_jacobian, rigid_rhs, slip_rhs,
};
use gearbox::{Model, ParamSet, VerifyError, VerifyOptions, verify_jacobian, verify_rhs};

/// The report's equations (20)–(22) (`common::tiltrotor::rigid_rhs`), q = (Ω1, θ1 − θ2, Ω3),
/// made wrong on purpose: `sign_20` is the sign of the K1 term (K1/J1) q2 of (20) (−1 is
/// right), `factor_22` multiplies the K1 term K1 R2 R3 / (J2 R3² + J3 R2²) q2 of (22), as if
/// R3 were `factor_22 · R3` in its numerator (1 is right).
fn report_eqs(p: &[f64], q: &[f64; 3], u: &[f64], sign_20: f64, factor_22: f64) -> [f64; 3] {
    let p = P::from(p);
    let mut f = rigid_rhs(&p, *q, u[0]).0;
    let a = rigid_jacobian(&p, *q);
    // a[0][1] q2 = −(K1/J1) q2 and a[2][1] q2 = K1 R2 R3 / den · q2: the two K1 terms.
    f[0] += (-sign_20 - 1.0) * a[0][1] * q[1];
    f[2] += (factor_22 - 1.0) * a[2][1] * q[1];
    f
}

/// ∂f/∂x of (20)–(22), by hand.
fn report_jacobian(p: &[f64], q: &[f64; 3], _u: &[f64]) -> [[f64; 3]; 3] {
    rigid_jacobian(&P::from(p), *q)
}

/// The compliant mesh by hand.
fn compliant_eqs(p: &[f64], x: &[f64; 5], u: &[f64]) -> [f64; 5] {
    compliant_rhs(&P::from(p), *x, u[0]).0
}

/// ∂f/∂x of the compliant variant, by hand.
fn compliant_jac(p: &[f64], x: &[f64; 5], _u: &[f64]) -> [[f64; 5]; 5] {
    compliant_jacobian(&P::from(p), *x)
}

/// The slipping mesh by hand.
fn slip_eqs(p: &[f64], x: &[f64; 4], u: &[f64]) -> [f64; 4] {
    slip_rhs(&P::from(p), *x, u[0]).0
}

fn failing(report: &gearbox::VerifyReport) -> Vec<(&'static str, Option<&'static str>)> {
    report.failures().map(|e| (e.state, e.variable)).collect()
}

#[test]
fn report_equations_20_to_22_pass_for_the_rigid_variant() {
    let opts = VerifyOptions::default();
    let report = verify_rhs(
        &Rigid,
        |p: &[f64], q: &[f64; 3], u: &[f64]| report_eqs(p, q, u, -1.0, 1.0),
        &opts,
    )
    .expect("valid options");
    assert!(report.passed, "{report}");
    assert!(report.ok().is_ok());
    assert_eq!(report.samples, 1000);
    assert_eq!(report.compared, Compared::Rhs);
    let states: Vec<&str> = report.equations.iter().map(|e| e.state).collect();
    assert_eq!(states, Rigid::STATES);
    // Agreement to rounding, far inside the tolerance, and every equation was exercised.
    for e in &report.equations {
        assert!(e.worst_relative < 1e-13, "{report}");
        assert!(e.typical > 0.0, "{report}");
    }
    let shown = report.to_string();
    assert!(shown.contains("tiltrotor/rigid"), "{shown}");
    assert!(shown.contains("PASSED: all 3 equations agree"), "{shown}");
}

#[test]
fn one_wrong_sign_in_equation_20_names_speed_input_and_nothing_else() {
    let report = verify_rhs(
        &Rigid,
        |p: &[f64], q: &[f64; 3], u: &[f64]| report_eqs(p, q, u, 1.0, 1.0), // + K1 q2 in (20)
        &VerifyOptions::default(),
    )
    .expect("valid options");
    assert!(!report.passed);
    assert_eq!(failing(&report), [("speed(input)", None)], "{report}");
    let e = report.check("speed(input)", None).unwrap();
    // The K1 term is typically the largest in (20): the mismatch is of order one.
    assert!(e.worst_relative > 0.5, "{report}");
    let s = &e.worst_sample;
    let want = report_eqs(&s.params, &s.x.clone().try_into().unwrap(), &s.u, -1.0, 1.0)[0];
    assert!((s.generated - want).abs() <= 1e-12 * want.abs().max(e.typical));

    let shown = report.to_string();
    assert!(
        shown.contains("equation for speed(input) differs: worst relative mismatch"),
        "{shown}"
    );
    assert!(shown.contains("FAILED: 1 of 3 differ"), "{shown}");
    assert!(
        !shown.contains("equation for speed(gear3) differs"),
        "{shown}"
    );

    let err = report.clone().into_result().unwrap_err();
    match &err {
        VerifyError::Mismatch {
            state,
            variable,
            failing,
            sample,
            ..
        } => {
            assert_eq!(*state, "speed(input)");
            assert_eq!(*variable, None);
            assert_eq!(*failing, 1);
            assert_eq!(sample.index, e.worst_sample.index);
        }
        other => panic!("expected a mismatch, got {other}"),
    }
    assert!(
        err.to_string()
            .starts_with("tiltrotor/rigid: equation for speed(input) differs"),
        "{err}"
    );
}

#[test]
fn a_wrong_factor_in_equation_22_names_speed_gear3() {
    // R2·R2 instead of R2·R3 in the shaft term of (22): factor R2/R3 = 2 at the defaults.
    let report = verify_rhs(
        &Rigid,
        |p: &[f64], q: &[f64; 3], u: &[f64]| report_eqs(p, q, u, -1.0, p[5] / p[6]),
        &VerifyOptions::default(),
    )
    .expect("valid options");
    assert_eq!(failing(&report), [("speed(gear3)", None)], "{report}");
    let err = report.ok().unwrap_err().to_string();
    assert!(err.contains("equation for speed(gear3) differs"), "{err}");
    // A factor as small as 1 + 1e-6 is still far above the tolerance.
    let report = verify_rhs(
        &Rigid,
        |p: &[f64], q: &[f64; 3], u: &[f64]| report_eqs(p, q, u, -1.0, 1.0 + 1e-6),
        &VerifyOptions::default(),
    )
    .expect("valid options");
    assert_eq!(failing(&report), [("speed(gear3)", None)], "{report}");
    let w = report.check("speed(gear3)", None).unwrap().worst_relative;
    assert!(w > 1e-8 && w < 1e-5, "{report}");
}

#[test]
fn hand_jacobian_of_20_to_22_passes_and_one_wrong_entry_is_named_by_row_and_column() {
    let opts = VerifyOptions::default();
    let report = verify_jacobian(&Rigid, report_jacobian, &opts).expect("valid options");
    assert!(report.passed, "{report}");
    assert_eq!(report.compared, Compared::Jacobian);
    assert_eq!(report.equations.len(), 9);
    assert!(
        report
            .to_string()
            .contains("PASSED: all 9 Jacobian entries agree")
    );

    // ∂(21)/∂q3 with the wrong sign.
    let wrong = |p: &[f64], q: &[f64; 3], u: &[f64]| {
        let mut a = report_jacobian(p, q, u);
        a[1][2] = -a[1][2];
        a
    };
    let report = verify_jacobian(&Rigid, wrong, &opts).expect("valid options");
    assert_eq!(
        failing(&report),
        [("deflection(shaft)", Some("speed(gear3)"))],
        "{report}"
    );
    let e = report
        .check("deflection(shaft)", Some("speed(gear3)"))
        .unwrap();
    assert_eq!((e.row, e.column), (1, Some(2)));
    // −r vs +r: |g − h| / max(|g|, |h|) = 2.
    assert!((e.worst_relative - 2.0).abs() < 1e-12, "{report}");
    let err = report.ok().unwrap_err().to_string();
    assert!(
        err.contains("Jacobian entry ∂(equation for deflection(shaft))/∂speed(gear3) differs"),
        "{err}"
    );

    // A spurious entry where the true derivative is exactly zero: relative mismatch 1.
    let spurious = |p: &[f64], q: &[f64; 3], u: &[f64]| {
        let mut a = report_jacobian(p, q, u);
        a[0][2] = 1e-9;
        a
    };
    let report = verify_jacobian(&Rigid, spurious, &opts).expect("valid options");
    assert_eq!(
        failing(&report),
        [("speed(input)", Some("speed(gear3)"))],
        "{report}"
    );
    // (The floor, an RMS of 1e-9, is 1e-9 to rounding.)
    assert!((report.worst_relative() - 1.0).abs() < 1e-12, "{report}");
}

#[test]
fn hand_derivations_of_the_compliant_and_slip_variants_pass() {
    let opts = VerifyOptions::default();
    let report = verify_rhs(&Compliant, compliant_eqs, &opts).expect("valid options");
    assert!(report.passed, "{report}");
    assert_eq!(report.equations[4].state, "deflection(mesh)");
    let report = verify_jacobian(&Compliant, compliant_jac, &opts).expect("valid options");
    assert!(report.passed, "{report}");
    let report = verify_rhs(&Slip, slip_eqs, &opts).expect("valid options");
    assert!(report.passed, "{report}");

    // A compliant derivation that forgets the mesh damping on gear 3 only.
    let no_damping_on_gear3 = |p: &[f64], x: &[f64; 5], u: &[f64]| {
        let mut f = compliant_eqs(p, x, u);
        let q = P::from(p);
        f[2] -= q.r3 * q.c_mesh * (q.r2 * x[1] - q.r3 * x[2]) / q.j3;
        f
    };
    let report = verify_rhs(&Compliant, no_damping_on_gear3, &opts).expect("valid options");
    assert_eq!(failing(&report), [("speed(gear3)", None)], "{report}");
}

#[test]
fn samples_are_deterministic_in_the_seed_and_respect_the_parameter_kinds() {
    let opts = VerifyOptions {
        samples: 200,
        ..VerifyOptions::default()
    };
    let wrong = |p: &[f64], q: &[f64; 3], u: &[f64]| report_eqs(p, q, u, 1.0, 1.0);
    let a = verify_rhs(&Rigid, wrong, &opts).expect("valid options");
    let b = verify_rhs(&Rigid, wrong, &opts).expect("valid options");
    assert_eq!(a, b);
    let c = verify_rhs(
        &Rigid,
        wrong,
        &VerifyOptions {
            seed: opts.seed + 1,
            ..opts.clone()
        },
    )
    .expect("valid options");
    assert_ne!(a.equations[0].worst_sample, c.equations[0].worst_sample);

    // Every sampled parameter set is valid, factors stay within the spread, and a
    // non-negative parameter with default 0 (the oscillator's damping c) stays ≥ 0.
    let defaults = Params::default().values();
    let spread = opts.param_spread;
    let checked = std::cell::Cell::new(0);
    let report = verify_rhs(
        &Rigid,
        |p: &[f64], q: &[f64; 3], u: &[f64]| {
            assert!(Params::from_values(p).unwrap().validate().is_ok());
            for (v, d) in p.iter().zip(&defaults) {
                let f = v / d;
                assert!(f >= 1.0 / spread * (1.0 - 1e-12) && f <= spread * (1.0 + 1e-12));
            }
            assert!(q.iter().all(|x| x.abs() <= opts.state_range));
            assert!(u[0].abs() <= opts.input_range);
            checked.set(checked.get() + 1);
            report_eqs(p, q, u, -1.0, 1.0)
        },
        &opts,
    )
    .expect("valid options");
    assert!(report.passed);
    assert_eq!(checked.get(), 200);
    let report = verify_rhs(
        &oscillator::Default,
        |p: &[f64], x: &[f64; 2], u: &[f64]| {
            let (j, k, c) = (p[0], p[1], p[2]);
            assert!(j > 0.0 && k > 0.0 && (0.0..1.0).contains(&c), "{p:?}");
            [(u[0] - k * x[1] - c * x[0]) / j, x[0]]
        },
        &opts,
    )
    .expect("valid options");
    assert!(report.passed, "{report}");
    // Mesh deflections (metres) are scaled by length_scale.
    let report = verify_rhs(
        &Compliant,
        |p: &[f64], x: &[f64; 5], u: &[f64]| {
            assert!(x[4].abs() <= opts.state_range * opts.length_scale);
            compliant_eqs(p, x, u)
        },
        &opts,
    )
    .expect("valid options");
    assert!(report.passed, "{report}");
}

#[test]
fn non_finite_hand_values_fail_and_bad_options_are_rejected() {
    let report = verify_rhs(
        &Rigid,
        |p: &[f64], q: &[f64; 3], u: &[f64]| {
            let mut f = report_eqs(p, q, u, -1.0, 1.0);
            f[1] = f64::NAN;
            f
        },
        &VerifyOptions {
            samples: 10,
            ..VerifyOptions::default()
        },
    )
    .expect("valid options");
    assert_eq!(failing(&report), [("deflection(shaft)", None)], "{report}");
    assert_eq!(report.worst_relative(), f64::INFINITY);

    for bad in [
        VerifyOptions {
            samples: 0,
            ..VerifyOptions::default()
        },
        VerifyOptions {
            param_spread: 0.5,
            ..VerifyOptions::default()
        },
        VerifyOptions {
            state_range: f64::NAN,
            ..VerifyOptions::default()
        },
        VerifyOptions {
            tolerance: -1.0,
            ..VerifyOptions::default()
        },
    ] {
        let e = bad.check().unwrap_err();
        assert!(matches!(e, VerifyError::InvalidOptions { .. }), "{e}");
    }
    let bad = verify_rhs(
        &Rigid,
        |p: &[f64], q: &[f64; 3], u: &[f64]| report_eqs(p, q, u, -1.0, 1.0),
        &VerifyOptions {
            samples: 0,
            ..VerifyOptions::default()
        },
    );
    assert!(matches!(bad, Err(VerifyError::InvalidOptions { .. })));
}

#[test]
fn a_hand_derivation_by_parameter_and_state_names() {
    // (20)–(22) with the typed parameters and the generated index constants, as a user
    // writes them from the report's page: no positional p[8] or x[2].
    let (w1, tw, w3, tm) = (
        Rigid::SPEED_INPUT,
        Rigid::DEFLECTION_SHAFT,
        Rigid::SPEED_GEAR3,
        Rigid::INPUT_TM,
    );
    assert_eq!([w1, tw, w3, tm], [0, 1, 2, 0]);
    assert_eq!(Rigid::OUTPUT_TWIST, 0);
    let by_name = |p: &Params, x: &[f64; 3], u: &[f64]| {
        let mut f = [0.0; 3];
        f[w1] = (u[tm] - p.k1 * x[tw] - p.b1 * x[w1]) / p.j1;
        f[tw] = x[w1] - (p.r3 / p.r2) * x[w3];
        f[w3] = (p.k1 * p.r2 * p.r3 * x[tw]
            - p.r2 * p.r2 * (p.c3 * x[w3] + p.beta * x[w3].powi(3)))
            / (p.j2 * p.r3 * p.r3 + p.j3 * p.r2 * p.r2);
        f
    };
    let opts = VerifyOptions::default();
    let r = verify_rhs(&Rigid, by_name, &opts).unwrap();
    assert!(r.passed, "{r}");
    // The by-name form equals the fixture's positional one at any point.
    let (p, x, u) = (Params::default(), [0.3, -0.002, 1.1], [2.0]);
    let f = by_name(&p, &x, &u);
    let g = report_eqs(&p.values(), &x, &u, -1.0, 1.0);
    for i in 0..3 {
        assert!(
            (f[i] - g[i]).abs() <= 1e-14 * g[i].abs().max(1.0),
            "{f:?} vs {g:?}"
        );
    }
    // A wrong sign by name is named like one by position.
    let wrong = |p: &Params, x: &[f64; 3], u: &[f64]| {
        let mut f = by_name(p, x, u);
        f[w1] += 2.0 * p.k1 * x[tw] / p.j1;
        f
    };
    let r = verify_rhs(&Rigid, wrong, &opts).unwrap();
    assert_eq!(failing(&r), [("speed(input)", None)]);
    // And a typed hand Jacobian.
    let jac = |p: &Params, x: &[f64; 3], _u: &[f64]| {
        let d = p.j2 * p.r3 * p.r3 + p.j3 * p.r2 * p.r2;
        let mut a = [[0.0; 3]; 3];
        a[w1][w1] = -p.b1 / p.j1;
        a[w1][tw] = -p.k1 / p.j1;
        a[tw][w1] = 1.0;
        a[tw][w3] = -p.r3 / p.r2;
        a[w3][tw] = p.k1 * p.r2 * p.r3 / d;
        a[w3][w3] = -p.r2 * p.r2 * (p.c3 + 3.0 * p.beta * x[w3] * x[w3]) / d;
        a
    };
    assert!(verify_jacobian(&Rigid, jac, &opts).unwrap().passed);
}
