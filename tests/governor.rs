//! The governor element on one inertia, against its hand design: the closed-loop poles of
//! J·ω̇ = τ − c·ω under PI (with droop, and with a filtered derivative) are the roots of the
//! characteristic polynomials derived below; the anti-windup's fixed point; its energy
//! bookkeeping; the generated equation text; the derived sparsity pattern.

use gearbox::nalgebra::SVector;
use gearbox::{
    EquilibriumOptions, Model, ParamSet, energy_residual, equilibrium, jacobian_x, linearize,
};

gearbox::gear_train! {
    /// One rotor with linear drag, governed.
    pub train one_pi {
        param j = 2.0;
        param c = 0.5;
        param kp = 8.0;
        param ki = 20.0;
        param droop = 0.0;
        param w_ref = 40.0;
        input avail;
        body rotor { inertia: j }
        friction drag: rotor = |w| c * w;
        governor gov: rotor { reference: w_ref, kp: kp, ki: ki, droop: droop, min: 0.0, max: 400.0, availability: avail }
        output speed = speed(rotor);
        output t_gov = torque(gov);
    }
}

gearbox::gear_train! {
    /// The same with a derivative on the measured speed through a first-order filter.
    pub train one_pid {
        param j = 2.0;
        param c = 0.5;
        param kp = 8.0;
        param ki = 20.0;
        param kd = 1.5;
        param tf = 0.05;
        param w_ref = 40.0;
        input load;
        body rotor { inertia: j }
        friction drag: rotor = |w| c * w;
        governor gov: rotor { reference: w_ref, kp: kp, ki: ki, kd: kd, filter: tf }
        torque load -> rotor;
        output speed = speed(rotor);
    }
}

gearbox::gear_train! {
    /// A motor driving a rotor through a rigid reduction; the governor on the motor measures
    /// the rotor (`speed:`) and has its own tracking time constant.
    pub train geared_pi {
        param j_m = 0.5;
        param j_r = 8.0;
        param r_m = 0.05;
        param r_r = 0.2;
        param c = 0.5;
        param kp = 6.0;
        param ki = 15.0;
        param tt = 0.1;
        param w_ref = 10.0;
        body motor { inertia: j_m }
        body rotor { inertia: j_r }
        mesh m: motor(r_m) -> rotor(r_r);
        friction drag: rotor = |w| c * w;
        governor gov: motor { reference: w_ref, kp: kp, ki: ki, speed: rotor, min: 0.0, max: 20.0, tracking: tt }
        output speed = speed(rotor);
        output t_gov = torque(gov);
    }
}

/// Roots of a real polynomial `a[0]·s^n + … + a[n]` (degree ≤ 3 here), by the companion
/// matrix's eigenvalues, sorted by (re, im).
fn roots(a: &[f64]) -> Vec<(f64, f64)> {
    let n = a.len() - 1;
    let mut m = gearbox::nalgebra::DMatrix::<f64>::zeros(n, n);
    for k in 0..n {
        m[(0, k)] = -a[k + 1] / a[0];
        if k + 1 < n {
            m[(k + 1, k)] = 1.0;
        }
    }
    let mut r: Vec<(f64, f64)> = m
        .complex_eigenvalues()
        .iter()
        .map(|z| (z.re, z.im))
        .collect();
    r.sort_by(|x, y| x.partial_cmp(y).unwrap());
    r
}

fn poles<M: Model<N>, const N: usize>(
    m: &M,
    p: &M::Params,
    u: &[f64],
    guess: [f64; N],
) -> Vec<(f64, f64)> {
    let eq = equilibrium(
        m,
        p,
        u,
        &EquilibriumOptions::from_guess(SVector::from(guess)),
    )
    .expect("the governed rotor has an equilibrium");
    let ss = linearize(m, p, &eq.x, u, "speed").unwrap();
    let mut r: Vec<(f64, f64)> = ss.poles().unwrap().iter().map(|z| (z.re, z.im)).collect();
    r.sort_by(|x, y| x.partial_cmp(y).unwrap());
    r
}

fn assert_close(a: &[(f64, f64)], b: &[(f64, f64)]) {
    assert_eq!(a.len(), b.len());
    for (x, y) in a.iter().zip(b) {
        let scale = x.0.hypot(x.1).max(1.0);
        assert!(
            (x.0 - y.0).abs() <= 1e-9 * scale && (x.1 - y.1).abs() <= 1e-9 * scale,
            "{a:?} vs {b:?}"
        );
    }
}

#[test]
fn pi_closed_loop_poles_are_the_roots_of_j_s2_plus_c_plus_kp_s_plus_ki() {
    // J ω̇ = kp (r − ω) + I − c ω, İ = ki (r − ω): J s² + (c + kp) s + ki.
    let p = one_pi::Params::default();
    let got = poles(&one_pi::Default, &p, &[1.0], [40.0, 20.0]);
    assert_close(&got, &roots(&[2.0, 0.5 + 8.0, 20.0]));
    // The equilibrium: ω = r, I = c·r (the governor holds the drag).
    let eq = equilibrium(
        &one_pi::Default,
        &p,
        &[1.0],
        &EquilibriumOptions::from_guess(SVector::from([30.0, 0.0])),
    )
    .unwrap();
    assert!((eq.x[0] - 40.0).abs() < 1e-9 && (eq.x[1] - 20.0).abs() < 1e-9);
    // Other gains, overdamped: still the hand polynomial.
    let p2 = one_pi::Params {
        kp: 30.0,
        ki: 5.0,
        ..p
    };
    assert_close(
        &poles(&one_pi::Default, &p2, &[1.0], [40.0, 20.0]),
        &roots(&[2.0, 30.5, 5.0]),
    );
}

#[test]
fn droop_adds_j_d_ki_to_the_damping_and_settles_at_r_minus_d_tau() {
    // e = r − ω − D·I: A = [[−(kp + c)/J, (1 − kp·D)/J], [−ki, −ki·D]], so
    // J s² + (kp + c + J·D·ki) s + ki·(1 + c·D); the steady speed solves ω = r − D·c·ω.
    let d = 0.01;
    let p = one_pi::Params {
        droop: d,
        ..one_pi::Params::default()
    };
    let got = poles(&one_pi::Default, &p, &[1.0], [40.0, 20.0]);
    assert_close(
        &got,
        &roots(&[2.0, 8.0 + 0.5 + 2.0 * d * 20.0, 20.0 * (1.0 + 0.5 * d)]),
    );
    let eq = equilibrium(
        &one_pi::Default,
        &p,
        &[1.0],
        &EquilibriumOptions::from_guess(SVector::from([40.0, 20.0])),
    )
    .unwrap();
    let w = 40.0 / (1.0 + d * 0.5);
    assert!((eq.x[0] - w).abs() < 1e-9, "{}", eq.x[0]);
}

#[test]
fn pid_with_filter_poles_are_the_roots_of_the_cubic() {
    // τ = kp e + I − kd (ω − y)/Tf, ẏ = (ω − y)/Tf: Ω·[J s + c + kp + kd s/(Tf s + 1) + ki/s] = 0,
    // times s (Tf s + 1): J Tf s³ + (J + (c + kp) Tf + kd) s² + (c + kp + ki Tf) s + ki.
    let (j, c, kp, ki, kd, tf) = (2.0, 0.5, 8.0, 20.0, 1.5, 0.05);
    let p = one_pid::Params::default();
    assert_eq!(
        one_pid::Default::STATES,
        ["speed(rotor)", "integral(gov)", "filter(gov)"]
    );
    let got = poles(&one_pid::Default, &p, &[0.0], [40.0, 20.0, 40.0]);
    let want = roots(&[j * tf, j + (c + kp) * tf + kd, c + kp + ki * tf, ki]);
    assert_close(&got, &want);
}

#[test]
fn the_integral_does_not_wind_up_past_the_limit() {
    // Saturated at the upper limit with e > 0: İ = ki·e + (hi − kp·e − I)·ki/kp vanishes at
    // I = hi, is negative above, positive below: the integral settles at the limit.
    let p = one_pi::Params::default().values();
    let m = one_pi::Default;
    let at = |i: f64| m.rhs(&p, &[10.0, i], &[1.0])[1];
    assert!(at(400.0).abs() < 1e-12, "{}", at(400.0));
    assert!(at(600.0) < 0.0 && at(399.0) > 0.0);
    // The torque is the limit: J·ω̇ = 400 − c·ω.
    let f = m.rhs(&p, &[10.0, 400.0], &[1.0]);
    assert!((f[0] - (400.0 - 5.0) / 2.0).abs() < 1e-12);
    // Below the lower limit (0): no torque, and the integral is pulled up to 0.
    let f = m.rhs(&p, &[60.0, -50.0], &[1.0]);
    assert!((f[0] + 30.0 / 2.0).abs() < 1e-12);
    let want = 20.0 * (40.0 - 60.0) + (0.0 - (8.0 * (40.0 - 60.0) - 50.0)) * 20.0 / 8.0;
    assert!((f[1] - want).abs() < 1e-9, "{} vs {want}", f[1]);
}

#[test]
fn availability_scales_the_torque_and_its_power_is_input_power() {
    let p = one_pi::Params::default().values();
    let m = one_pi::Default;
    for &(w, i, a) in &[
        (39.0, 20.0, 1.0),
        (39.0, 20.0, 0.5),
        (39.0, 20.0, 0.0),
        (10.0, 600.0, 0.3),
    ] {
        let x = SVector::from([w, i]);
        let tau = m.output_in(1, &p, &[w, i], &[a], &gearbox::SwitchMode::new(0));
        let cmd: f64 = 8.0 * (40.0 - w) + i;
        assert!((tau - a * cmd.clamp(0.0, 400.0)).abs() < 1e-12, "{tau}");
        let pw = m.power(&p, &[w, i], &[a]);
        assert!((pw.input - tau * w).abs() < 1e-12 * (tau * w).abs().max(1.0));
        let (res, scale) = energy_residual(&m, &p, &x, &[a]);
        assert!(res.abs() <= 1e-12 * scale.max(1.0), "{res} {scale}");
    }
}

#[test]
fn equations_name_the_governor_and_its_state() {
    let eq = one_pid::Default.equations();
    let defs = eq.definitions.join("\n");
    assert!(defs.contains("e_gov = w_ref - q1"), "{defs}");
    assert!(defs.contains("tau_gov"), "{defs}");
    let d = eq.derivatives.join("\n");
    assert!(d.contains("tau_gov"), "{d}");
    assert!(eq.states.iter().any(|(_, m)| m.contains("integral(gov)")));
}

#[test]
fn the_derived_pattern_covers_the_dense_jacobian() {
    // Every nonzero of the exact Jacobian, at a state off every limit, is in SPARSITY.
    fn check<M: Model<N>, const N: usize>(m: M, p: &[f64], x: [f64; N], u: &[f64]) {
        let s = M::SPARSITY.expect("a pattern");
        let a = jacobian_x(&m, p, &SVector::from(x), u).1;
        for r in 0..N {
            let cols = &s.cols[s.row_start[r] as usize..s.row_start[r + 1] as usize];
            for c in 0..N {
                if a[(r, c)] != 0.0 {
                    assert!(
                        cols.contains(&(c as u32)),
                        "{}: ({r}, {c}) = {}",
                        M::TRAIN,
                        a[(r, c)]
                    );
                }
            }
        }
    }
    check(
        one_pi::Default,
        &one_pi::Params::default().values(),
        [39.0, 20.0],
        &[0.7],
    );
    check(
        one_pid::Default,
        &one_pid::Params::default().values(),
        [39.0, 20.0, 38.0],
        &[1.0],
    );
}

#[test]
fn a_governor_measuring_another_body_holds_that_body_at_the_reference() {
    // ρ = r_m/r_r = 1/4: the rotor turns at ρ·Ω_m. The governor on the motor measures the
    // rotor, so at the equilibrium the rotor (not the motor) runs at w_ref, and the integral
    // holds the drag reflected to the motor, I = ρ·c·w_ref. Reflected to the motor,
    // J_eq·Ω̇_m = kp·(r − ρΩ_m) + I − ρ²·c·Ω_m, İ = ki·(r − ρΩ_m), J_eq = J_m + ρ²·J_r:
    // J_eq s² + (ρ²c + ρ·kp) s + ρ·ki.
    let (j_m, j_r, rho, c, kp, ki, w_ref) = (0.5, 8.0, 0.25, 0.5, 6.0, 15.0, 10.0);
    let p = geared_pi::Params::default();
    let m = geared_pi::Rigid;
    let eq = equilibrium(
        &m,
        &p,
        &[],
        &EquilibriumOptions::from_guess(SVector::from([30.0, 0.0])),
    )
    .unwrap();
    let (pv, x) = (p.values(), [eq.x[0], eq.x[1]]);
    let speed = m.output_in(0, &pv, &x, &[], &gearbox::SwitchMode::new(0));
    let torque = m.output_in(1, &pv, &x, &[], &gearbox::SwitchMode::new(0));
    assert!((speed - w_ref).abs() < 1e-9, "rotor at {speed}");
    assert!(
        (torque - rho * c * w_ref).abs() < 1e-9,
        "governor torque {torque}"
    );
    let j_eq = j_m + rho * rho * j_r;
    let got = poles(&m, &p, &[], [w_ref / rho, rho * c * w_ref]);
    assert_close(&got, &roots(&[j_eq, rho * rho * c + rho * kp, rho * ki]));
}

#[test]
fn tracking_sets_the_back_calculation_time_constant() {
    // Saturated at max = 20 N·m: İ = ki·e + (20 − c_cmd)/tt with c_cmd = kp·e + I, whatever
    // kp/ki is (kp/ki = 0.4 s here, tt = 0.1 s).
    let p = geared_pi::Params::default().values();
    let m = geared_pi::Rigid;
    let (kp, ki, tt, rho, w_ref) = (6.0, 15.0, 0.1, 0.25, 10.0);
    assert_eq!(geared_pi::Rigid::STATES, ["speed(motor)", "integral(gov)"]);
    for &(wm, i) in &[(8.0, 30.0), (20.0, 25.0), (4.0, 50.0)] {
        let e = w_ref - rho * wm;
        let cmd: f64 = kp * e + i;
        assert!(cmd > 20.0, "the case must saturate: {cmd}");
        let f = m.rhs(&p, &[wm, i], &[]);
        let want = ki * e + (20.0 - cmd) / tt;
        assert!(
            (f[1] - want).abs() < 1e-9 * want.abs().max(1.0),
            "{} vs {want}",
            f[1]
        );
    }
    // Unsaturated, the tracking term vanishes: İ = ki·e.
    let f = m.rhs(&p, &[38.0, 1.0], &[]);
    let e = w_ref - rho * 38.0;
    assert!((f[1] - ki * e).abs() < 1e-12, "{} vs {}", f[1], ki * e);
}
