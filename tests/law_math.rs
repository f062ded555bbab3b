//! Laws that never turn NaN: a car whose rolling resistance is regularised by `tanh` finds
//! its equilibrium at 100–400 rad/s (where num-dual's own `tanh` has a NaN derivative) in
//! agreement with the torque balance solved by bisection, and the stiff solver reaches it;
//! `abs`, `signum`, `min`, `max` and a Hertzian `powf(1.5)` in a spring law, against the
//! force and its slope by hand; a law that is NaN or ∞ is named in the equilibrium's error.

use gearbox::nalgebra::SVector;
use gearbox::{
    AnalysisError, EquilibriumOptions, Model, ParamSet, Plant, RodasOptions, equilibrium,
    jacobian_x, linearize, rodas,
};

use crate::common::assert_close;

gearbox::gear_train! {
    /// A car on its driven wheels: the engine through a fixed gear to the wheel, whose
    /// inertia holds the vehicle's; Coulomb rolling resistance regularised by tanh over
    /// `w_eps`, and aerodynamic drag.
    pub train car {
        param j_e = 0.2;
        param j_v = 80.0;
        param r_e = 0.05;
        param r_w = 0.2;
        param c_r = 20.0;
        param w_eps = 0.1;
        param c_a = 0.005;
        input t;
        body engine { inertia: j_e }
        body wheel { inertia: j_v }
        mesh gear: engine(r_e) -> wheel(r_w);
        friction roll: wheel = |w| c_r * (w / w_eps).tanh() + c_a * w * w.abs();
        torque t -> engine;
        output wheel_speed = speed(wheel);
    }
}

/// The wheel speed where `t·r_w/r_e = c_r·tanh(w/w_eps) + c_a·w·|w|`, by bisection (the
/// right side increases with w).
fn balance(p: &car::Params, t: f64) -> f64 {
    let g = |w: f64| p.c_r * (w / p.w_eps).tanh() + p.c_a * w * w.abs() - t * p.r_w / p.r_e;
    let (mut lo, mut hi) = (0.0, 1e4);
    assert!(g(lo) < 0.0 && g(hi) > 0.0);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if g(mid) > 0.0 {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    0.5 * (lo + hi)
}

#[test]
fn car_with_tanh_rolling_resistance_finds_its_equilibrium_at_speed() {
    let p = car::Params::default();
    let m = car::Rigid;
    let rho = p.r_e / p.r_w; // wheel speed per engine speed
    let j = p.j_e + rho * rho * p.j_v; // inertia reflected to the engine
    for w_target in [100.0, 200.0, 400.0] {
        // The torque that holds the wheel at w_target: |w/w_eps| = 1000 … 4000.
        let t = (p.c_r + p.c_a * w_target * w_target) * rho;
        let w = balance(&p, t);
        assert_close(w, w_target, 1e-12, w_target, "bisection");
        let eq = equilibrium(&m, &p, &[t], &EquilibriumOptions::default())
            .unwrap_or_else(|e| panic!("at {w_target} rad/s: {e}"));
        let wheel = m.output(0, &p.values(), &eq.x.data.0[0]);
        assert_close(wheel, w, 1e-10, w, "equilibrium wheel speed");
        // ∂(engine acceleration)/∂(engine speed) = −ρ²·F′(w)/J, F′ = c_r/w_eps·sech²(w/w_eps)
        // + 2c_a|w|: the tanh term's slope is exactly 0 here.
        let (f, jac) = jacobian_x(&m, &p.values(), &eq.x, &[t]);
        assert!(f[0].abs() < 1e-9, "residual {}", f[0]);
        let want = -rho * rho * (2.0 * p.c_a * w) / j;
        assert_close(jac[(0, 0)], want, 1e-12, want, "Jacobian");
        let ss = linearize(&m, &p, &eq.x, &[t], "wheel_speed").unwrap();
        assert_close(ss.a[(0, 0)], want, 1e-12, want, "linearised A");
    }
}

#[test]
fn stiff_solver_drives_the_car_to_its_equilibrium() {
    let p = car::Params::default();
    let rho = p.r_e / p.r_w;
    let t = (p.c_r + p.c_a * 300.0 * 300.0) * rho;
    let plant = Plant::new(car::Rigid, p.values(), vec![t]);
    // Time constant J/(ρ²·2c_a·w) ≈ 28 s at 300 rad/s; 1500 s is more than 50 of them.
    let sol = rodas(
        &plant,
        0.0,
        1500.0,
        SVector::zeros(),
        &RodasOptions::with_tolerances(1e-8, 1e-10),
    )
    .unwrap();
    let last = sol.x.last().unwrap();
    assert_close(
        last[0] * rho,
        balance(&p, t),
        1e-6,
        300.0,
        "final wheel speed",
    );
}

gearbox::gear_train! {
    /// A disc on a spring whose law uses abs, signum, min, max and a Hertzian contact.
    pub train contact {
        param j = 0.01;
        param k = 1000.0;
        param k3 = 2.0e5;
        param k_h = 1.0e6;
        param f0 = 0.5;
        param d0 = 1.0e-3;
        param e0 = 3.0e4;
        input t;
        body disc { inertia: j }
        shaft s: disc -> ground {
            stiffness: |d| k * d + k3 * d * d.abs() + k_h * d.max(0.0).powf(1.5)
                + f0 * (d / d0).min(1.0).max(-1.0) + e0 * d.signum() * d * d,
        }
        torque t -> disc;
        output twist = deflection(s);
    }
}

/// The spring force and its slope by hand.
fn contact_force(p: &contact::Params, d: f64) -> (f64, f64) {
    let sign = if d > 0.0 {
        1.0
    } else if d < 0.0 {
        -1.0
    } else {
        0.0
    };
    let clamp = (d / p.d0).clamp(-1.0, 1.0);
    let force = p.k * d
        + p.k3 * d * d.abs()
        + p.k_h * d.max(0.0).powf(1.5)
        + p.f0 * clamp
        + p.e0 * sign * d * d;
    let slope = p.k
        + 2.0 * p.k3 * d.abs()
        + 1.5 * p.k_h * d.max(0.0).sqrt()
        + if d.abs() < p.d0 { p.f0 / p.d0 } else { 0.0 }
        + 2.0 * p.e0 * d.abs();
    (force, slope)
}

#[test]
fn abs_signum_min_max_and_a_hertzian_contact_in_a_spring_law() {
    let p = contact::Params::default();
    let m = contact::Default;
    assert_eq!(contact::Default::STATES, ["speed(disc)", "deflection(s)"]);
    let t = 0.3;
    for d in [0.0, 1e-4, -1e-4, 5e-3, -5e-3, 0.02, -0.02] {
        let (force, slope) = contact_force(&p, d);
        let x = SVector::from([0.0, d]);
        let (f, jac) = jacobian_x(&m, &p.values(), &x, &[t]);
        assert_close(
            f[0],
            (t - force) / p.j,
            1e-13,
            (t + force.abs()) / p.j,
            "acceleration",
        );
        assert_close(
            jac[(0, 1)],
            -slope / p.j,
            1e-13,
            slope / p.j,
            "∂acceleration/∂d",
        );
        assert!(jac.iter().all(|v| v.is_finite()), "d = {d}: {jac}");
    }
    // signum(−0) = 0 in the f64 code as in the dual pass.
    let pv = p.values();
    assert_eq!(
        m.rhs(&pv, &[0.0, -0.0], &[t]),
        m.rhs(&pv, &[0.0, 0.0], &[t])
    );
    // From the default guess (rest, where x^1.5 used to be NaN): the static deflection.
    let eq = equilibrium(&m, &p, &[t], &EquilibriumOptions::default()).unwrap();
    let (force, _) = contact_force(&p, eq.x[1]);
    assert_close(force, t, 1e-12, t, "static balance");
    // The modal structure evaluates the law's tangent at zero deflection on a dual number.
    let _ = m.structure(&pv);
}

gearbox::gear_train! {
    /// Drag laws that leave their domain: √w at a standstill (infinite slope) and
    /// ln w (NaN for w < 0).
    pub train bad_laws {
        param j = 1.0;
        param c = 2.0;
        input t;
        body disc { inertia: j }
        body wheel { inertia: j }
        friction root: disc = |w| c * w.sqrt();
        friction log: wheel = |w| c * w.ln();
        torque t -> disc;
        torque t -> wheel;
    }
}

#[test]
fn a_law_that_is_not_finite_is_named_in_the_error() {
    let p = bad_laws::Params::default();
    // A braking torque: √w ≥ 0 cannot balance it; every Newton start fails, and the first,
    // at rest, meets √w's infinite slope and ln 0 = −∞.
    let e = equilibrium(
        &bad_laws::Default,
        &p,
        &[-1.0],
        &EquilibriumOptions::default(),
    )
    .unwrap_err();
    let m = e.to_string();
    assert!(matches!(e, AnalysisError::NotFiniteEquations { .. }), "{m}");
    for part in [
        "friction law `root`",
        "sqrt",
        "is not finite at speed(disc) = 0",
        "friction law `log`",
        "the equation of speed(disc)",
        "not finite",
    ] {
        assert!(m.contains(part), "`{part}` missing in: {m}");
    }
    assert!(!m.contains("singular"), "{m}");
    // The laws one by one at a negative speed: ln's value is NaN, √'s too.
    let laws = bad_laws::Default.laws(&p.values(), &[-1.0, -1.0], &[-1.0]);
    assert_eq!(laws.len(), 2);
    assert!(laws.iter().all(|l| l.value.is_nan()), "{laws:?}");
    assert_eq!(
        (laws[0].name, laws[0].kind, laws[0].argument),
        ("root", "friction law", "speed(disc)")
    );
}
