//! Springs whose stiffness is a law of the deflection (a hardening Duffing spring) against
//! closed forms: the stored energy, given or integrated by the macro's quadrature; the
//! energy identity; the period of the free oscillation as a function of its amplitude; the
//! tangent stiffness in the linearisation and the modal analysis.

use gearbox::nalgebra::SVector;
use gearbox::{
    Dopri5Options, EquilibriumOptions, Method, Model, Normalization, ParamSet, Signal, SimOptions,
    energy_residual, equilibrium, jacobian_x, simulate, undamped_modes,
};

use crate::common::assert_close;

gearbox::gear_train! {
    /// A disc on a hardening spring to ground, its energy left to the macro's quadrature.
    pub train duffing {
        param j = 0.05;
        param k = 2000.0;
        param k3 = 4.0e7;
        input t;
        body disc { inertia: j }
        shaft spring: disc -> ground { stiffness: |d| k * d + k3 * d.powi(3) }
        torque t -> disc;
        output twist = deflection(spring);
    }
}

gearbox::gear_train! {
    /// The same with its energy given, and a little damping.
    pub train duffing_energy {
        param j = 0.05;
        param k = 2000.0;
        param k3 = 4.0e7;
        param c = 0.3;
        input t;
        body disc { inertia: j }
        shaft spring: disc -> ground {
            stiffness: |d| k * d + k3 * d.powi(3),
            damping: c,
            energy: |d| 0.5 * k * d * d + 0.25 * k3 * d.powi(4),
        }
        torque t -> disc;
        output twist = deflection(spring);
    }
}

/// ½kd² + ¼k₃d⁴ + ½JΩ².
fn energy_by_hand(j: f64, k: f64, k3: f64, w: f64, d: f64) -> f64 {
    0.5 * k * d * d + 0.25 * k3 * d.powi(4) + 0.5 * j * w * w
}

#[test]
fn stored_energy_is_the_integral_of_the_force_law() {
    let p = duffing::Params::default();
    let q = duffing_energy::Params::default();
    for (w, d) in [(0.0, 0.0), (3.0, 0.01), (-1.5, -0.004), (0.2, 0.03)] {
        let e = energy_by_hand(p.j, p.k, p.k3, w, d);
        // 8-point Gauss–Legendre is exact for the quartic energy of a cubic force.
        let quad = duffing::Default.energy(&p.values(), &[w, d]);
        assert_close(quad, e, 1e-14, e, "quadrature energy");
        let given = duffing_energy::Default.energy(&q.values(), &[w, d]);
        assert_close(given, e, 1e-15, e, "given energy");
    }
}

#[test]
fn energy_identity_holds_for_the_nonlinear_springs() {
    let p = duffing::Params::default().values();
    let q = duffing_energy::Params::default().values();
    for x in [[2.0, 0.01], [-4.0, 0.02], [0.5, -0.015]] {
        let x = SVector::from(x);
        let (r, scale) = energy_residual(&duffing::Default, &p, &x, &[1.5]);
        assert!(r.abs() <= 1e-12 * scale, "quadrature: {r:e} of {scale:e}");
        let (r, scale) = energy_residual(&duffing_energy::Default, &q, &x, &[1.5]);
        assert!(r.abs() <= 1e-12 * scale, "given: {r:e} of {scale:e}");
    }
}

/// The period of the free oscillation from rest at amplitude A. With x = A sin θ the
/// energy balance ½JΩ² = V(A) − V(x) gives
/// T = 4 ∫₀^{π/2} dθ / √((k + ½k₃A²(1 + sin²θ))/J), integrated here by composite Simpson
/// (the integrand is smooth and periodic in θ, so the error is far below 1e-12).
fn duffing_period(j: f64, k: f64, k3: f64, amplitude: f64) -> f64 {
    let n = 2000;
    let h = std::f64::consts::FRAC_PI_2 / n as f64;
    let f = |th: f64| {
        let s = th.sin();
        1.0 / ((k + 0.5 * k3 * amplitude * amplitude * (1.0 + s * s)) / j).sqrt()
    };
    let mut sum = f(0.0) + f(std::f64::consts::FRAC_PI_2);
    for i in 1..n {
        sum += if i % 2 == 1 { 4.0 } else { 2.0 } * f(i as f64 * h);
    }
    4.0 * sum * h / 3.0
}

#[test]
fn the_free_period_grows_stiffer_with_the_amplitude_as_the_closed_form() {
    let p = duffing::Params::default();
    let linear = 2.0 * std::f64::consts::PI * (p.j / p.k).sqrt();
    let opts = SimOptions {
        method: Method::Dopri5(Dopri5Options::with_tolerances(1e-13, 1e-16)),
        ..SimOptions::default()
    };
    let mut last = linear;
    for amplitude in [0.001, 0.01, 0.03] {
        let period = duffing_period(p.j, p.k, p.k3, amplitude);
        // Hardening: shorter than the linear period, more so the larger the swing.
        assert!(period < last, "A = {amplitude}: {period} ≥ {last}");
        last = period;
        let traj = simulate(
            &duffing::Default,
            &p.values(),
            &[Signal::Constant(0.0)],
            0.0,
            3.5 * period,
            SVector::from([0.0, amplitude]),
            &opts,
        )
        .unwrap();
        // The deflection's maxima: the speed crossing zero downwards, located by bisection
        // on the dense output.
        let speed = |t: f64| traj.sample(t).unwrap().0[0];
        let mut maxima = Vec::new();
        for w in traj.t.windows(2) {
            let (mut a, mut b) = (w[0], w[1]);
            if !(speed(a) > 0.0 && speed(b) <= 0.0) {
                continue;
            }
            for _ in 0..80 {
                let m = 0.5 * (a + b);
                if speed(m) > 0.0 { a = m } else { b = m }
            }
            maxima.push(0.5 * (a + b));
        }
        assert!(maxima.len() >= 3, "A = {amplitude}: {maxima:?}");
        for w in maxima.windows(2) {
            assert_close(
                w[1] - w[0],
                period,
                1e-9,
                period,
                &format!("A = {amplitude}: period"),
            );
        }
    }
}

#[test]
fn linearisation_and_modes_use_the_tangent_stiffness() {
    let p = duffing_energy::Params::default();
    let v = p.values();
    let torque = 60.0;
    // The static deflection k d + k₃ d³ = T by bisection (the force law is increasing).
    let (mut lo, mut hi) = (0.0, torque / p.k);
    for _ in 0..200 {
        let m = 0.5 * (lo + hi);
        if p.k * m + p.k3 * m.powi(3) < torque {
            lo = m
        } else {
            hi = m
        }
    }
    let d_star = 0.5 * (lo + hi);
    let eq = equilibrium(
        &duffing_energy::Default,
        &p,
        &[torque],
        &EquilibriumOptions::default(),
    )
    .unwrap();
    assert_close(eq.x[1], d_star, 1e-12, d_star, "static deflection");
    let (_, a) = jacobian_x(&duffing_energy::Default, &v, &eq.x, &[torque]);
    let k_t = p.k + 3.0 * p.k3 * d_star * d_star;
    assert_close(
        a[(0, 1)],
        -k_t / p.j,
        1e-12,
        k_t / p.j,
        "tangent stiffness / J",
    );
    assert_close(a[(0, 0)], -p.c / p.j, 1e-12, p.c / p.j, "damping / J");
    // The undamped structure at zero deflection: ω = √(k/J).
    let modes = undamped_modes(
        &duffing_energy::Default.structure(&v),
        Normalization::MaxAbs,
    )
    .unwrap();
    let w: Vec<f64> = modes
        .modes
        .iter()
        .filter(|m| !m.rigid)
        .map(|m| m.omega)
        .collect();
    assert_eq!(w.len(), 1, "{w:?}");
    assert_close(
        w[0],
        (p.k / p.j).sqrt(),
        1e-12,
        w[0],
        "ω at zero deflection",
    );
}
